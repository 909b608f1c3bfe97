// geometry.hpp: the simulated 3D module (camera + projector, rigidly mounted) and its exact
// calibration in the host's YAML format (docs/interfaces.md section 4.4).
//
// Frames: the *world* is fixed to the ground, z up, the level plane at z = 0. The *module frame*
// is the calibration's world frame: the world frame translated with the module, its origin on
// the level plane right below the camera when the module is at rest. The module only translates
// (seed 4.3: the manipulator moves it horizontally), so heights in the module frame are world
// heights.
#pragma once

#include <Eigen/Dense>
#include <string>

namespace blinkspot::scene {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// A pinhole model: x_img = K (R X + t), pixel (i, j) centred on integer coordinates (i, j)
// (docs/interfaces.md: centroids are means of integer pixel indices).
struct Pinhole {
  int width = 0;
  int height = 0;
  Mat3 K = Mat3::Identity();
  Mat3 R = Mat3::Identity();  // module frame -> device
  Vec3 t = Vec3::Zero();      // module frame -> device

  Vec3 centre() const { return -R.transpose() * t; }  // optical centre in the module frame
  // Image coordinates of a module-frame point; false behind the device.
  bool project(const Vec3& p, Vec2& uv) const;
  // Unit direction, in the module frame, of the ray through image point (u, v).
  Vec3 ray(double u, double v) const;
};

struct ModuleParams {
  int camera_width;
  int camera_height;
  double camera_focal_mm;
  double camera_pixel_mm;
  int projector_width;
  int projector_height;
  double projector_fx;  // pixels
  double projector_fy;  // pixels
  double height_mm;     // camera above the level plane
  double baseline_mm;   // projector offset along the camera's Y axis
  double axial_mm;      // projector offset along the optical axis, towards the scene
  ModuleParams();       // the thesis geometry of defaults.hpp
};

struct Module {
  ModuleParams params;
  Pinhole camera;
  Pinhole projector;
  explicit Module(const ModuleParams& p = ModuleParams());
};

// Writes the module's calibration (docs/interfaces.md 4.4). Throws on I/O failure.
void write_calibration(const Module& m, const std::string& path);

}  // namespace blinkspot::scene
