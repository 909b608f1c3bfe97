#include "blinkspot/host/triangulation.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace blinkspot::host {

namespace {

// Grid spacing of the undistortion start table: the bilinear guess is then within about
// 1e-3 px for the distortion of a 16 mm-class lens, and one iteration takes it below 1e-5 px.
constexpr int kGridStepPixels = 8;
// Nodes are solved once, to the floating-point limit.
constexpr int kGridIterations = 100;

}  // namespace

Triangulator::Triangulator(const Calibration& c, double tolerance, int iterations)
    : pc_(c.camera_projection()),
      pp_(c.projector_projection()),
      k_(c.camera_matrix),
      dist_(c.camera_distortion),
      tolerance_(tolerance),
      iterations_(iterations) {
  for (int i = 0; i < 5; ++i) has_distortion_ = has_distortion_ || dist_(i) != 0.0;
  if (!has_distortion_ || c.camera_size.width <= 0 || c.camera_size.height <= 0) return;
  grid_step_ = kGridStepPixels;
  grid_w_ = c.camera_size.width / grid_step_ + 2;
  grid_h_ = c.camera_size.height / grid_step_ + 2;
  grid_.resize(static_cast<std::size_t>(2 * grid_w_ * grid_h_));
  const double fx = k_(0, 0), fy = k_(1, 1), cx = k_(0, 2), cy = k_(1, 2), skew = k_(0, 1);
  const int keep_iterations = iterations_;
  const double keep_tolerance = tolerance_;
  iterations_ = kGridIterations;
  tolerance_ = 0.0;
  for (int gy = 0; gy < grid_h_; ++gy) {
    for (int gx = 0; gx < grid_w_; ++gx) {
      const double v = gy * grid_step_, u = gx * grid_step_;
      const double y0 = (v - cy) / fy;
      const double x0 = (u - cx - skew * y0) / fx;
      double* node = &grid_[static_cast<std::size_t>(2 * (gy * grid_w_ + gx))];
      node[0] = x0;
      node[1] = y0;
      undistort_normalized(x0, y0, node[0], node[1]);
    }
  }
  iterations_ = keep_iterations;
  tolerance_ = keep_tolerance;
}

// The fixed-point iteration of cv::undistortPoints, from the start in (x, y), to convergence.
void Triangulator::undistort_normalized(double x0, double y0, double& x, double& y) const {
  const double k1 = dist_(0), k2 = dist_(1), p1 = dist_(2), p2 = dist_(3), k3 = dist_(4);
  for (int it = 0; it < iterations_; ++it) {
    const double r2 = x * x + y * y;
    const double icdist = 1.0 / (1.0 + ((k3 * r2 + k2) * r2 + k1) * r2);
    const double dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const double dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    const double nx = (x0 - dx) * icdist;
    const double ny = (y0 - dy) * icdist;
    const double step = std::fabs(nx - x) + std::fabs(ny - y);
    x = nx;
    y = ny;
    if (!(step >= tolerance_)) break;  // also stops on NaN
  }
}

cv::Point2d Triangulator::undistort(cv::Point2d measured) const {
  if (!has_distortion_) return measured;
  const double fx = k_(0, 0), fy = k_(1, 1), cx = k_(0, 2), cy = k_(1, 2), skew = k_(0, 1);
  const double y0 = (measured.y - cy) / fy;
  const double x0 = (measured.x - cx - skew * y0) / fx;
  double x = x0, y = y0;
  const double gu = measured.x / grid_step_, gv = measured.y / grid_step_;
  if (grid_step_ > 0 && gu >= 0 && gv >= 0 && gu < grid_w_ - 1 && gv < grid_h_ - 1) {
    const int iu = static_cast<int>(gu), iv = static_cast<int>(gv);
    const double fu = gu - iu, fv = gv - iv;
    const double* n00 = &grid_[static_cast<std::size_t>(2 * (iv * grid_w_ + iu))];
    const double* n01 = n00 + 2;
    const double* n10 = n00 + 2 * grid_w_;
    const double* n11 = n10 + 2;
    for (int c = 0; c < 2; ++c) {
      const double top = n00[c] + fu * (n01[c] - n00[c]);
      const double bottom = n10[c] + fu * (n11[c] - n10[c]);
      (c == 0 ? x : y) = top + fv * (bottom - top);
    }
  }
  undistort_normalized(x0, y0, x, y);
  return {fx * x + skew * y + cx, fy * y + cy};
}

cv::Point2d Triangulator::distort(cv::Point2d ideal) const {
  if (!has_distortion_) return ideal;
  const double fx = k_(0, 0), fy = k_(1, 1), cx = k_(0, 2), cy = k_(1, 2), skew = k_(0, 1);
  const double k1 = dist_(0), k2 = dist_(1), p1 = dist_(2), p2 = dist_(3), k3 = dist_(4);
  const double y = (ideal.y - cy) / fy;
  const double x = (ideal.x - cx - skew * y) / fx;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + ((k3 * r2 + k2) * r2 + k1) * r2;
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  return {fx * xd + skew * yd + cx, fy * yd + cy};
}

namespace {

cv::Point2d project(const cv::Matx34d& p, const cv::Vec3d& X) {
  const double w = p(2, 0) * X(0) + p(2, 1) * X(1) + p(2, 2) * X(2) + p(2, 3);
  return {(p(0, 0) * X(0) + p(0, 1) * X(1) + p(0, 2) * X(2) + p(0, 3)) / w,
          (p(1, 0) * X(0) + p(1, 1) * X(1) + p(1, 2) * X(2) + p(1, 3)) / w};
}

}  // namespace

cv::Point2d Triangulator::project_camera(const cv::Vec3d& point) const {
  return project(pc_, point);
}
cv::Point2d Triangulator::project_projector(const cv::Vec3d& point) const {
  return project(pp_, point);
}

ProjectorRows Triangulator::prepare(cv::Point2d projector) const {
  ProjectorRows r{};
  const double uv[2] = {projector.x, projector.y};
  for (int row = 0; row < 2; ++row) {
    for (int j = 0; j < 3; ++j) r.a[row][j] = uv[row] * pp_(2, j) - pp_(row, j);
    r.b[row] = pp_(row, 3) - uv[row] * pp_(2, 3);
  }
  int n = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) r.ata[n++] = r.a[0][i] * r.a[0][j] + r.a[1][i] * r.a[1][j];
  for (int i = 0; i < 3; ++i) r.atb[i] = r.a[0][i] * r.b[0] + r.a[1][i] * r.b[1];
  return r;
}

bool Triangulator::triangulate(cv::Point2d camera, cv::Point2d projector, cv::Vec3d& point,
                               double& residual) const {
  return triangulate(camera, prepare(projector), point, residual);
}

bool Triangulator::triangulate(cv::Point2d camera, const ProjectorRows& pr, cv::Vec3d& point,
                               double& residual) const {
  // Eq. 3.8-3.9 with H eliminated: u (P row 3) - (P row 1) = 0 and v (P row 3) - (P row 2) = 0
  // for each device, four equations A [x y z]^T = b in three unknowns, solved through the
  // normal equations (A^T A is 3x3 and well conditioned for a camera-projector baseline).
  Eigen::Matrix<double, 2, 3> ac;
  Eigen::Vector2d bc;
  const double uv[2] = {camera.x, camera.y};
  for (int row = 0; row < 2; ++row) {
    for (int j = 0; j < 3; ++j) ac(row, j) = uv[row] * pc_(2, j) - pc_(row, j);
    bc(row) = pc_(row, 3) - uv[row] * pc_(2, 3);
  }
  Eigen::Matrix3d ata = ac.transpose() * ac;
  Eigen::Vector3d atb = ac.transpose() * bc;
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    atb(i) += pr.atb[i];
    for (int j = i; j < 3; ++j) {
      ata(i, j) += pr.ata[n++];
      ata(j, i) = ata(i, j);
    }
  }
  Eigen::Matrix3d inv;
  double det = 0;
  bool ok = false;
  ata.computeInverseAndDetWithCheck(inv, det, ok, 1e-12 * ata.squaredNorm());
  if (!ok) return false;
  const Eigen::Vector3d x = inv * atb;
  if (!x.allFinite()) return false;
  point = cv::Vec3d(x(0), x(1), x(2));
  // Each row's residual is its device's depth times that coordinate's reprojection error.
  const double wc = pc_(2, 0) * x(0) + pc_(2, 1) * x(1) + pc_(2, 2) * x(2) + pc_(2, 3);
  const double wp = pp_(2, 0) * x(0) + pp_(2, 1) * x(1) + pp_(2, 2) * x(2) + pp_(2, 3);
  const Eigen::Vector2d rc = (ac * x - bc) / wc;
  const double rp0 = (pr.a[0][0] * x(0) + pr.a[0][1] * x(1) + pr.a[0][2] * x(2) - pr.b[0]) / wp;
  const double rp1 = (pr.a[1][0] * x(0) + pr.a[1][1] * x(1) + pr.a[1][2] * x(2) - pr.b[1]) / wp;
  residual = std::sqrt((rc.squaredNorm() + rp0 * rp0 + rp1 * rp1) / 4.0);
  return std::isfinite(residual);
}

}  // namespace blinkspot::host
