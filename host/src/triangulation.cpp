#include "blinkspot/host/triangulation.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace blinkspot::host {

Triangulator::Triangulator(const Calibration& c, double tolerance, int iterations, int grid)
    : pc_(c.camera_projection()),
      pp_(c.projector_projection()),
      k_(c.camera_matrix),
      dist_(c.camera_distortion),
      tolerance_(tolerance),
      iterations_(iterations) {
  for (int i = 0; i < 5; ++i) has_distortion_ = has_distortion_ || dist_(i) != 0.0;
  if (!has_distortion_ || grid <= 0 || c.camera_size.width <= 0 || c.camera_size.height <= 0)
    return;
  grid_step_ = grid;
  grid_inv_ = 1.0 / grid;
  // One node beyond the last pixel on each side, so every pixel has four nodes around it.
  grid_w_ = (c.camera_size.width - 1) / grid + 2;
  grid_h_ = (c.camera_size.height - 1) / grid + 2;
  grid_.resize(static_cast<std::size_t>(2 * grid_w_ * grid_h_));
  for (int gy = 0; gy < grid_h_; ++gy) {
    for (int gx = 0; gx < grid_w_; ++gx) {
      const cv::Point2d m(gx * grid, gy * grid);
      const cv::Point2d u = undistort(m);
      float* node = &grid_[static_cast<std::size_t>(2 * (gy * grid_w_ + gx))];
      node[0] = static_cast<float>(u.x - m.x);
      node[1] = static_cast<float>(u.y - m.y);
    }
  }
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
  undistort_normalized(x0, y0, x, y);
  return {fx * x + skew * y + cx, fy * y + cy};
}

cv::Point2d Triangulator::undistort_fast(cv::Point2d measured) const {
  if (!has_distortion_) return measured;
  const double gu = measured.x * grid_inv_, gv = measured.y * grid_inv_;
  if (!(grid_step_ > 0 && gu >= 0 && gv >= 0 && gu < grid_w_ - 1 && gv < grid_h_ - 1))
    return undistort(measured);
  const int iu = static_cast<int>(gu), iv = static_cast<int>(gv);
  const double fu = gu - iu, fv = gv - iv;
  const float* n00 = &grid_[static_cast<std::size_t>(2 * (iv * grid_w_ + iu))];
  const float* n10 = n00 + 2 * grid_w_;
  const double w00 = (1 - fu) * (1 - fv), w01 = fu * (1 - fv), w10 = (1 - fu) * fv, w11 = fu * fv;
  return {measured.x + w00 * n00[0] + w01 * n00[2] + w10 * n10[0] + w11 * n10[2],
          measured.y + w00 * n00[1] + w01 * n00[3] + w10 * n10[1] + w11 * n10[3]};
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

// |det A^T A| below this fraction of the diagonal's product: rays (nearly) parallel.
constexpr double kSingular = 1e-12;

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
  using Eigen::Vector3d;
  const Vector3d p1(pc_(0, 0), pc_(0, 1), pc_(0, 2)), p2(pc_(1, 0), pc_(1, 1), pc_(1, 2)),
      p3(pc_(2, 0), pc_(2, 1), pc_(2, 2));
  const Vector3d a1 = camera.x * p3 - p1, a2 = camera.y * p3 - p2;
  const double b1 = pc_(0, 3) - camera.x * pc_(2, 3), b2 = pc_(1, 3) - camera.y * pc_(2, 3);
  const Vector3d q1(pr.a[0][0], pr.a[0][1], pr.a[0][2]), q2(pr.a[1][0], pr.a[1][1], pr.a[1][2]);
  Eigen::Matrix3d ata;
  ata << pr.ata[0], pr.ata[1], pr.ata[2], pr.ata[1], pr.ata[3], pr.ata[4], pr.ata[2], pr.ata[4],
      pr.ata[5];
  ata.noalias() += a1 * a1.transpose() + a2 * a2.transpose();
  const Vector3d atb = Vector3d(pr.atb[0], pr.atb[1], pr.atb[2]) + b1 * a1 + b2 * a2;
  // Cofactors of the symmetric A^T A: one division for the solve.
  const double c00 = ata(1, 1) * ata(2, 2) - ata(1, 2) * ata(1, 2);
  const double c01 = ata(0, 2) * ata(1, 2) - ata(0, 1) * ata(2, 2);
  const double c02 = ata(0, 1) * ata(1, 2) - ata(0, 2) * ata(1, 1);
  const double c11 = ata(0, 0) * ata(2, 2) - ata(0, 2) * ata(0, 2);
  const double c12 = ata(0, 1) * ata(0, 2) - ata(0, 0) * ata(1, 2);
  const double c22 = ata(0, 0) * ata(1, 1) - ata(0, 1) * ata(0, 1);
  const double det = ata(0, 0) * c00 + ata(0, 1) * c01 + ata(0, 2) * c02;
  // Parallel rays (or garbage input) leave A^T A singular: no point. (For a symmetric positive
  // semi-definite matrix det <= a00 a11 a22, with equality for a diagonal one.)
  if (!(std::fabs(det) > kSingular * ata(0, 0) * ata(1, 1) * ata(2, 2))) return false;
  Eigen::Matrix3d adj;
  adj << c00, c01, c02, c01, c11, c12, c02, c12, c22;
  const Vector3d x = adj * atb * (1.0 / det);
  if (!x.allFinite()) return false;
  point = cv::Vec3d(x(0), x(1), x(2));
  // Each row's residual is its device's depth times that coordinate's reprojection error.
  const double wc = p3.dot(x) + pc_(2, 3);
  const double wp = pp_(2, 0) * x(0) + pp_(2, 1) * x(1) + pp_(2, 2) * x(2) + pp_(2, 3);
  const double e1 = a1.dot(x) - b1, e2 = a2.dot(x) - b2;
  const double e3 = q1.dot(x) - pr.b[0], e4 = q2.dot(x) - pr.b[1];
  const double inv = 1.0 / (wc * wp), iwc = wp * inv, iwp = wc * inv;
  residual = std::sqrt(((e1 * e1 + e2 * e2) * iwc * iwc + (e3 * e3 + e4 * e4) * iwp * iwp) / 4.0);
  return std::isfinite(residual);
}

}  // namespace blinkspot::host
