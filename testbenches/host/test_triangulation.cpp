// Triangulation (seed Eq. 3.8-3.9) against exact synthetic geometry and against OpenCV's
// cv::triangulatePoints on the same data; undistortion against cv::undistortPoints; the
// calibration file (docs/interfaces.md 4.4).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <random>

#include "blinkspot/host/calibration.hpp"
#include "blinkspot/host/triangulation.hpp"
#include "synthetic.hpp"

using namespace blinkspot::host;

namespace {

// A general rig: rotated projector, baseline with X, Y and Z parts, distorted camera.
Calibration oblique_rig() {
  Calibration c = synth::make_rig().calib;
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(0.12, -0.05, 0.02), r);
  c.projector_rotation = r;
  c.projector_translation = cv::Vec3d(8, 45, -5);
  cv::Rodrigues(cv::Vec3d(-0.02, 0.03, 0.01), r);
  c.camera_rotation = r;
  c.camera_translation = cv::Vec3d(1, -2, 3);
  return c;
}

}  // namespace

TEST_CASE("P = K [R | t] for both devices (Eq. 3.8-3.9)") {
  const Calibration c = oblique_rig();
  const cv::Matx34d p = c.camera_projection();
  const cv::Vec3d X(10, -20, 350);
  const cv::Vec3d cam = c.camera_matrix * (c.camera_rotation * X + c.camera_translation);
  const cv::Vec3d viaP = p * cv::Vec4d(X(0), X(1), X(2), 1);
  REQUIRE(cv::norm(cam - viaP) < 1e-9);
  REQUIRE(cv::norm(c.camera_rotation * c.camera_center() + c.camera_translation) < 1e-9);
  REQUIRE(cv::norm(c.projector_rotation * c.projector_center() + c.projector_translation) < 1e-9);
}

TEST_CASE("triangulation recovers exact synthetic points with zero residual") {
  const Calibration c = oblique_rig();
  const Triangulator t(c);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-40, 40), uz(300, 400);
  for (int i = 0; i < 500; ++i) {
    const cv::Vec3d X(ux(rng), ux(rng), uz(rng));
    cv::Vec3d got;
    double res = -1;
    REQUIRE(t.triangulate(t.project_camera(X), t.project_projector(X), got, res));
    REQUIRE(cv::norm(got - X) < 1e-7);
    REQUIRE(res < 1e-7);
  }
}

TEST_CASE("triangulation equals cv::triangulatePoints on exact data and agrees within noise") {
  const Calibration c = oblique_rig();
  const Triangulator t(c);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> ux(-40, 40), uz(300, 400), noise(-0.5, 0.5);
  const int n = 300;
  for (double amp : {0.0, 1.0}) {
    cv::Mat cam(2, n, CV_64F), prj(2, n, CV_64F), out;
    std::vector<cv::Vec3d> ours(n), truth(n);
    std::vector<double> residuals(n);
    for (int i = 0; i < n; ++i) {
      truth[i] = cv::Vec3d(ux(rng), ux(rng), uz(rng));
      const cv::Point2d a =
          t.project_camera(truth[i]) + cv::Point2d(amp * noise(rng), amp * noise(rng));
      const cv::Point2d b =
          t.project_projector(truth[i]) + cv::Point2d(amp * noise(rng), amp * noise(rng));
      cam.at<double>(0, i) = a.x;
      cam.at<double>(1, i) = a.y;
      prj.at<double>(0, i) = b.x;
      prj.at<double>(1, i) = b.y;
      REQUIRE(t.triangulate(a, b, ours[i], residuals[i]));
    }
    cv::triangulatePoints(cv::Mat(c.camera_projection()), cv::Mat(c.projector_projection()), cam,
                          prj, out);
    double worst = 0, worst_truth_ours = 0, worst_truth_cv = 0;
    for (int i = 0; i < n; ++i) {
      const cv::Vec3d cvp(out.at<double>(0, i) / out.at<double>(3, i),
                          out.at<double>(1, i) / out.at<double>(3, i),
                          out.at<double>(2, i) / out.at<double>(3, i));
      worst = std::max(worst, cv::norm(cvp - ours[i]));
      worst_truth_ours = std::max(worst_truth_ours, cv::norm(ours[i] - truth[i]));
      worst_truth_cv = std::max(worst_truth_cv, cv::norm(cvp - truth[i]));
    }
    INFO("noise amplitude " << amp << " px: max |ours - OpenCV| = " << worst << " mm");
    if (amp == 0.0) {
      REQUIRE(worst < 1e-6);
    } else {
      // Both solve the same four equations (ours inhomogeneous, OpenCV's by SVD): with noise
      // they differ by far less than either differs from the truth.
      REQUIRE(worst < 0.2 * worst_truth_cv);
      REQUIRE(worst_truth_ours < 1.2 * worst_truth_cv);
    }
  }
}

TEST_CASE("the residual is the RMS reprojection error over the four image coordinates") {
  const Calibration c = synth::make_rig(PatternParams(), false).calib;
  const Triangulator t(c);
  const cv::Vec3d X(5, 5, 340);
  cv::Vec3d got;
  double res = 0;
  // Moving the camera point along X only (the baseline is along Y, so X is over-determined).
  REQUIRE(t.triangulate(t.project_camera(X) + cv::Point2d(2, 0), t.project_projector(X), got, res));
  const cv::Point2d ec = t.project_camera(got) - (t.project_camera(X) + cv::Point2d(2, 0));
  const cv::Point2d ep = t.project_projector(got) - t.project_projector(X);
  REQUIRE(res == Approx(std::sqrt((ec.dot(ec) + ep.dot(ep)) / 4)).epsilon(1e-9));
  REQUIRE(res > 0.3);
}

TEST_CASE("undistortion matches cv::undistortPoints and inverts the distortion model") {
  const Calibration c = oblique_rig();
  const Triangulator t(c);
  std::vector<cv::Point2d> pts;
  for (int y = 0; y < 512; y += 37)
    for (int x = 0; x < 512; x += 41) pts.emplace_back(x, y);
  std::vector<cv::Point2d> ref;
  cv::undistortPoints(
      pts, ref, cv::Mat(c.camera_matrix), cv::Mat(c.camera_distortion), cv::noArray(),
      cv::Mat(c.camera_matrix),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const cv::Point2d u = t.undistort(pts[i]);
    REQUIRE(cv::norm(u - ref[i]) < 1e-6);
    REQUIRE(cv::norm(t.distort(u) - pts[i]) < 1e-6);
  }
}

TEST_CASE(
    "batch triangulation gives the per-point points and residuals within rounding, and its "
    "failures") {
  const Calibration c = oblique_rig();
  const Triangulator t(c);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-40, 40), uz(300, 400), noise(-2.0, 2.0);
  // 8 k + 7: the eight-lane loop (two groups of four interleaved), then one group of four, one
  // pair and one point alone all run.
  const std::size_t n = 1015;
  std::vector<double> cx(n), cy(n), sx(n), sy(n), px(n), py(n), pz(n), res(n);
  std::vector<std::uint8_t> ok(n);
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Vec3d X(ux(rng), ux(rng), uz(rng));
    const cv::Point2d a = t.project_camera(X), b = t.project_projector(X);
    cx[i] = a.x + noise(rng);
    cy[i] = a.y + noise(rng);
    sx[i] = b.x + noise(rng);
    sy[i] = b.y + noise(rng);
  }
  // Failures must agree too: a non-finite camera pixel, in each of the four loops (in both
  // groups of the eight-lane one).
  cx[3] = std::numeric_limits<double>::quiet_NaN();
  cy[13] = std::numeric_limits<double>::infinity();
  cx[n - 6] = std::numeric_limits<double>::quiet_NaN();
  cx[n - 2] = std::numeric_limits<double>::quiet_NaN();
  cy[n - 1] = std::numeric_limits<double>::infinity();
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  WARN("AVX-512 batch path " << (__builtin_cpu_supports("avx512f") ? "runs" : "does not run")
                             << " here");
#endif
  // Also n - 1 and n - 7 points: where the CPU has AVX-512, groups of eight run, the last one
  // masked to 6, 6 and no lanes, and a last odd point alone in double (n, n - 7).
  for (const std::size_t m : {n, n - 1, n - 7}) {
    t.triangulate(m, cx.data(), cy.data(), sx.data(), sy.data(), px.data(), py.data(), pz.data(),
                  res.data(), ok.data());
    // The batch solves the same least squares in the camera's coordinates (and with fused
    // multiply-adds where the CPU has them): the same point but for the rounding.
    std::size_t failed = 0;
    double max_point = 0, max_residual = 0;
    for (std::size_t i = 0; i < m; ++i) {
      cv::Vec3d X;
      double r = 0;
      const bool good = t.triangulate(cv::Point2d(cx[i], cy[i]), cv::Point2d(sx[i], sy[i]), X, r);
      INFO("batch of " << m << ", point " << i);
      REQUIRE(good == (ok[i] != 0));
      if (!good) {
        ++failed;
        continue;
      }
      max_point = std::max(
          {max_point, std::fabs(px[i] - X(0)), std::fabs(py[i] - X(1)), std::fabs(pz[i] - X(2))});
      max_residual = std::max(max_residual, std::fabs(res[i] - r));
    }
    INFO("batch of " << m << ": largest difference: point " << max_point << " mm, residual "
                     << max_residual << " px");
    WARN("batch of " << m << ": largest difference: point " << max_point << " mm, residual "
                     << max_residual << " px");
    REQUIRE(max_point < 1e-9);
    REQUIRE(max_residual < 1e-9);
    REQUIRE(failed == (m == n ? 5u : m == n - 1 ? 4u : 2u));
  }
}

TEST_CASE("batch undistortion: bitwise the per-point table lookup, within 1e-3 px of OpenCV") {
  const Calibration c = oblique_rig();
  const Triangulator t(c, 1e-12, 50, 4);
  std::mt19937 rng(6);
  // Inside the table, on its last cells and outside it (the iterated fallback); odd, so that the
  // batch's pairs (both inside, or one of them outside) and a last point alone all run. Where
  // the CPU has AVX-512 groups of eight run first, where it has AVX2 groups of four (all inside,
  // or one of them outside) after them, and the batches of n - 3, n - 2, n - 1 and 3 points
  // below leave tails of 6, 7, 0 and 3 points after the groups of eight, 2, 3, 0 and 3 after
  // those of four. (Under valgrind, which has no AVX-512, the groups of four do it all.)
  std::uniform_real_distribution<double> u(-3.0, 515.0);
  const std::size_t n = 2001;
  std::vector<cv::Point2d> pts(n);
  std::vector<double> x(n), y(n), bx(n), by(n);
  for (std::size_t i = 0; i < n; ++i) {
    pts[i] = {u(rng), u(rng)};
    x[i] = pts[i].x;
    y[i] = pts[i].y;
  }
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  WARN("AVX-512 batch path " << (__builtin_cpu_supports("avx512f") ? "runs" : "does not run")
                             << " here, AVX2 "
                             << (__builtin_cpu_supports("avx2") ? "runs" : "does not run"));
#endif
  for (std::size_t m : {n - 3, n - 2, n - 1, std::size_t(3)}) {
    std::vector<double> mx(m), my(m);
    t.undistort_fast(m, x.data(), y.data(), mx.data(), my.data());
    for (std::size_t i = 0; i < m; ++i) {
      const cv::Point2d one = t.undistort_fast(pts[i]);
      INFO("batch of " << m << ", point " << i);
      REQUIRE(mx[i] == one.x);
      REQUIRE(my[i] == one.y);
    }
  }
  t.undistort_fast(n, x.data(), y.data(), bx.data(), by.data());
  std::vector<cv::Point2d> ref;
  cv::undistortPoints(
      pts, ref, cv::Mat(c.camera_matrix), cv::Mat(c.camera_distortion), cv::noArray(),
      cv::Mat(c.camera_matrix),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point2d one = t.undistort_fast(pts[i]);
    REQUIRE(bx[i] == one.x);
    REQUIRE(by[i] == one.y);
    worst = std::max(worst, cv::norm(cv::Point2d(bx[i], by[i]) - ref[i]));
  }
  INFO("max |batch - cv::undistortPoints| = " << worst << " px");
  REQUIRE(worst < 1e-3);
}

TEST_CASE("calibration YAML: written and read back with the keys of docs/interfaces.md 4.4") {
  const Calibration c = oblique_rig();
  const std::string path = "test_calibration_tmp.yaml";
  write_calibration(path, c);
  std::ifstream f(path);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (const char* key : {"camera_image_size", "camera_matrix", "camera_distortion",
                          "camera_rotation", "camera_translation", "projector_image_size",
                          "projector_matrix", "projector_rotation", "projector_translation"})
    REQUIRE(text.find(std::string(key) + ": !!opencv-matrix") != std::string::npos);
  const Calibration r = read_calibration(path);
  REQUIRE(r.camera_size == c.camera_size);
  REQUIRE(cv::norm(r.camera_matrix - c.camera_matrix) < 1e-9);
  REQUIRE(cv::norm(r.camera_distortion - c.camera_distortion) < 1e-12);
  REQUIRE(cv::norm(r.projector_rotation - c.projector_rotation) < 1e-12);
  REQUIRE(cv::norm(r.projector_translation - c.projector_translation) < 1e-12);
  std::remove(path.c_str());
}

TEST_CASE("calibration YAML: missing keys and wrong shapes are named in the error") {
  const std::string path = "test_calibration_bad.yaml";
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "camera_image_size" << cv::Mat(cv::Matx12d(512, 512));
    fs << "camera_matrix" << cv::Mat(cv::Matx22d(1, 0, 0, 1));
  }
  REQUIRE_THROWS_WITH(read_calibration(path), Catch::Contains("'camera_matrix' must be 3x3"));
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "camera_image_size" << cv::Mat(cv::Matx12d(512, 512));
  }
  REQUIRE_THROWS_WITH(read_calibration(path), Catch::Contains("'camera_matrix' is missing"));
  std::remove(path.c_str());
  REQUIRE_THROWS_WITH(read_calibration("/nonexistent.yaml"), Catch::Contains("/nonexistent.yaml"));
}

TEST_CASE("calibration YAML: a rotation key that is not a rotation is an error naming the key") {
  const std::string path = "test_calibration_rot.yaml";
  Calibration c = oblique_rig();
  c.projector_rotation = c.projector_rotation * 1.01;  // scaled: not orthonormal
  write_calibration(path, c);
  REQUIRE_THROWS_WITH(read_calibration(path), Catch::Contains(path) &&
                                                  Catch::Contains("'projector_rotation'") &&
                                                  Catch::Contains("not a rotation"));
  c = oblique_rig();
  c.camera_rotation = c.camera_rotation * -1.0;  // orthonormal but a reflection (det -1)
  write_calibration(path, c);
  REQUIRE_THROWS_WITH(read_calibration(path), Catch::Contains("'camera_rotation'"));
  std::remove(path.c_str());
}

TEST_CASE("calibration YAML: a key written twice is an error naming the key") {
  const std::string path = "test_calibration_twice.yaml";
  write_calibration(path, oblique_rig());
  {
    std::ofstream f(path, std::ios::app);
    f << "camera_image_size: [ 640, 480 ]\n";  // a second size: which one is meant?
  }
  REQUIRE_THROWS_WITH(
      read_calibration(path),
      Catch::Contains(path) && Catch::Contains("'camera_image_size' appears twice"));
  std::remove(path.c_str());
}

TEST_CASE("columns and row order derived from the calibration match the projected spots") {
  const synth::Rig rig = synth::make_rig();
  const Reconstructor rec(synth::config_for(rig), rig.calib);
  REQUIRE(rec.row_order() == 1);
  const Triangulator t(rig.calib);
  for (int xi = 0; xi < rig.pattern.spots_x; ++xi) {
    for (double z : {320.0, 340.0, 360.0}) {
      const cv::Point2d p = t.project_camera(synth::spot_on_plane(rig, xi, 7, z));
      REQUIRE(rec.column_x(xi, p.y) == Approx(p.x).margin(1e-6));
    }
  }
}

TEST_CASE("a calibration with the baseline along X_c is rejected: columns would not separate") {
  synth::Rig rig = synth::make_rig();
  rig.calib.projector_translation = cv::Vec3d(-50, 0, 0);
  REQUIRE_THROWS_WITH(Reconstructor(synth::config_for(rig), rig.calib),
                      Catch::Contains("baseline along Y_c"));
}
