#include "blinkspot/host/calibration.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "blinkspot/host/file_storage.hpp"
#include "blinkspot/host/output_file.hpp"

namespace blinkspot::host {
namespace {

cv::Matx34d projection(const cv::Matx33d& k, const cv::Matx33d& r, const cv::Vec3d& t) {
  cv::Matx34d rt;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rt(i, j) = r(i, j);
    rt(i, 3) = t(i);
  }
  return k * rt;
}

// Reads key `key` as a rows x cols matrix of doubles into `out` (row-major).
void read_matrix(const cv::FileStorage& fs, const std::string& path, const char* key, int rows,
                 int cols, double* out) {
  const cv::FileNode n = fs[key];
  if (n.empty()) throw std::runtime_error(path + ": calibration key '" + key + "' is missing");
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception&) {
    m.release();
  }
  if (m.empty())
    throw std::runtime_error(path + ": calibration key '" + key + "' is not an opencv-matrix");
  if (m.total() != static_cast<std::size_t>(rows * cols) || m.channels() != 1)
    throw std::runtime_error(path + ": calibration key '" + key + "' must be " +
                             std::to_string(rows) + "x" + std::to_string(cols) + ", found " +
                             std::to_string(m.rows) + "x" + std::to_string(m.cols));
  m.convertTo(m, CV_64F);
  m = m.reshape(1, 1);
  for (int i = 0; i < rows * cols; ++i) {
    out[i] = m.at<double>(0, i);
    if (!std::isfinite(out[i]))
      throw std::runtime_error(path + ": calibration key '" + key + "' holds a non-finite value");
  }
}

cv::Size read_size(const cv::FileStorage& fs, const std::string& path, const char* key) {
  double v[2];
  read_matrix(fs, path, key, 1, 2, v);
  if (v[0] < 1 || v[1] < 1)
    throw std::runtime_error(path + ": calibration key '" + key + "' must be positive");
  return {static_cast<int>(v[0]), static_cast<int>(v[1])};
}

cv::Mat as_mat(const double* v, int rows, int cols) {
  return cv::Mat(rows, cols, CV_64F, const_cast<double*>(v)).clone();
}

}  // namespace

cv::Matx34d Calibration::camera_projection() const {
  return projection(camera_matrix, camera_rotation, camera_translation);
}
cv::Matx34d Calibration::projector_projection() const {
  return projection(projector_matrix, projector_rotation, projector_translation);
}
cv::Vec3d Calibration::camera_center() const { return -(camera_rotation.t() * camera_translation); }
cv::Vec3d Calibration::projector_center() const {
  return -(projector_rotation.t() * projector_translation);
}

namespace {
// A rotation matrix: orthonormal with determinant +1 (a calibration tool writes it from a
// Rodrigues vector, exact to ~1e-15). Anything else (a typo, a matrix in the wrong key, a
// mirrored axis) would give wrong points with no other sign; the tolerance allows for values
// printed with a few digits.
constexpr double kRotationTolerance = 1e-6;
void check_rotation(const std::string& path, const std::string& key, const cv::Matx33d& r) {
  const cv::Matx33d e = r.t() * r - cv::Matx33d::eye();
  double worst = 0;
  for (int i = 0; i < 9; ++i) worst = std::max(worst, std::abs(e.val[i]));
  if (worst > kRotationTolerance || cv::determinant(r) <= 0)
    throw std::runtime_error(path + ": calibration key '" + key +
                             "' is not a rotation (orthonormal, determinant +1)");
}
}  // namespace

Calibration read_calibration(const std::string& path) {
  cv::FileStorage fs = open_file_storage(path, "OpenCV FileStorage file");
  Calibration c;
  c.camera_size = read_size(fs, path, "camera_image_size");
  read_matrix(fs, path, "camera_matrix", 3, 3, c.camera_matrix.val);
  read_matrix(fs, path, "camera_distortion", 1, 5, c.camera_distortion.val);
  read_matrix(fs, path, "camera_rotation", 3, 3, c.camera_rotation.val);
  read_matrix(fs, path, "camera_translation", 3, 1, c.camera_translation.val);
  c.projector_size = read_size(fs, path, "projector_image_size");
  read_matrix(fs, path, "projector_matrix", 3, 3, c.projector_matrix.val);
  read_matrix(fs, path, "projector_rotation", 3, 3, c.projector_rotation.val);
  read_matrix(fs, path, "projector_translation", 3, 1, c.projector_translation.val);
  if (c.camera_matrix(0, 0) <= 0 || c.camera_matrix(1, 1) <= 0 || c.projector_matrix(0, 0) <= 0 ||
      c.projector_matrix(1, 1) <= 0)
    throw std::runtime_error(path +
                             ": focal lengths in camera_matrix/projector_matrix must be "
                             "positive");
  check_rotation(path, "camera_rotation", c.camera_rotation);
  check_rotation(path, "projector_rotation", c.projector_rotation);
  return c;
}

void write_calibration(const std::string& path, const Calibration& c) {
  const double cs[2] = {static_cast<double>(c.camera_size.width),
                        static_cast<double>(c.camera_size.height)};
  const double ps[2] = {static_cast<double>(c.projector_size.width),
                        static_cast<double>(c.projector_size.height)};
  write_file_storage(path, [&](cv::FileStorage& fs) {
    fs << "camera_image_size" << as_mat(cs, 1, 2);
    fs << "camera_matrix" << as_mat(c.camera_matrix.val, 3, 3);
    fs << "camera_distortion" << as_mat(c.camera_distortion.val, 1, 5);
    fs << "camera_rotation" << as_mat(c.camera_rotation.val, 3, 3);
    fs << "camera_translation" << as_mat(c.camera_translation.val, 3, 1);
    fs << "projector_image_size" << as_mat(ps, 1, 2);
    fs << "projector_matrix" << as_mat(c.projector_matrix.val, 3, 3);
    fs << "projector_rotation" << as_mat(c.projector_rotation.val, 3, 3);
    fs << "projector_translation" << as_mat(c.projector_translation.val, 3, 1);
  });
}

}  // namespace blinkspot::host
