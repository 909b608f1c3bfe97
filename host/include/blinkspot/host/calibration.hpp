// calibration.hpp: the calibrated camera-projector pair (docs/interfaces.md section 4.4), read
// from and written to OpenCV FileStorage YAML, and the projection matrices of Eq. 3.8-3.9.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace blinkspot::host {

struct Calibration {
  cv::Size camera_size;                                 // camera_image_size
  cv::Matx33d camera_matrix;                            // K_c
  cv::Vec<double, 5> camera_distortion;                 // k1, k2, p1, p2, k3
  cv::Matx33d camera_rotation = cv::Matx33d::eye();     // R_c: world -> camera
  cv::Vec3d camera_translation;                         // t_c (mm)
  cv::Size projector_size;                              // projector_image_size
  cv::Matx33d projector_matrix;                         // K_p
  cv::Matx33d projector_rotation = cv::Matx33d::eye();  // R_p: world -> projector
  cv::Vec3d projector_translation;                      // t_p (mm)

  // P_c = K_c [R_c | t_c] and P_p = K_p [R_p | t_p].
  cv::Matx34d camera_projection() const;
  cv::Matx34d projector_projection() const;
  // Optical centres in world coordinates (-R^T t).
  cv::Vec3d camera_center() const;
  cv::Vec3d projector_center() const;
};

// Throws std::runtime_error naming the file and the missing or malformed key.
Calibration read_calibration(const std::string& path);
void write_calibration(const std::string& path, const Calibration& c);

}  // namespace blinkspot::host
