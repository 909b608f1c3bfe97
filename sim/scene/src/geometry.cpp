#include "blinkspot/scene/geometry.hpp"

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <stdexcept>

#include "blinkspot/host/output_file.hpp"
#include "blinkspot/scene/defaults.hpp"

namespace blinkspot::scene {

bool Pinhole::project(const Vec3& p, Vec2& uv) const {
  const Vec3 q = K * (R * p + t);
  if (q.z() <= 0) return false;
  uv = Vec2(q.x() / q.z(), q.y() / q.z());
  return true;
}

Vec3 Pinhole::ray(double u, double v) const {
  const Vec3 d = K.inverse() * Vec3(u, v, 1.0);
  return (R.transpose() * d).normalized();
}

ModuleParams::ModuleParams()
    : camera_width(defaults::kCameraWidth),
      camera_height(defaults::kCameraHeight),
      camera_focal_mm(defaults::kCameraFocalMm),
      camera_pixel_mm(defaults::kCameraPixelMm),
      projector_width(defaults::kProjectorWidth),
      projector_height(defaults::kProjectorHeight),
      projector_fx(defaults::kProjectorWidth * defaults::kProjectorFootprintDistanceMm /
                   defaults::kProjectorFootprintWidthMm),
      projector_fy(defaults::kProjectorHeight * defaults::kProjectorFootprintDistanceMm /
                   defaults::kProjectorFootprintHeightMm),
      height_mm(defaults::kModuleHeightMm),
      baseline_mm(defaults::kBaselineMm),
      axial_mm(defaults::kAxialOffsetMm) {}

Module::Module(const ModuleParams& p) : params(p) {
  // Both devices look straight down: device x = world x, device y = -world y, device z = -world
  // z (right-handed, image y growing away from the projector side).
  Mat3 down;
  down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const double f = p.camera_focal_mm / p.camera_pixel_mm;
  camera.width = p.camera_width;
  camera.height = p.camera_height;
  // Principal point at the geometric centre of the pixel array (pixel centres are integers).
  camera.K << f, 0, (p.camera_width - 1) / 2.0, 0, f, (p.camera_height - 1) / 2.0, 0, 0, 1;
  camera.R = down;
  const Vec3 cam_centre(0, 0, p.height_mm);
  camera.t = -down * cam_centre;

  // Projector centre: baseline along the camera's +Y (world -y), axial offset towards the scene.
  const Vec3 proj_centre(0, -p.baseline_mm, p.height_mm - p.axial_mm);
  projector.width = p.projector_width;
  projector.height = p.projector_height;
  projector.R = down;
  projector.t = -down * proj_centre;
  // Principal point chosen so that the pattern centre lands on the camera's image centre on the
  // level plane (the world origin).
  const Vec3 o = down * (Vec3(0, 0, 0) - proj_centre);
  const double cx = (p.projector_width - 1) / 2.0 - p.projector_fx * o.x() / o.z();
  const double cy = (p.projector_height - 1) / 2.0 - p.projector_fy * o.y() / o.z();
  projector.K << p.projector_fx, 0, cx, 0, p.projector_fy, cy, 0, 0, 1;
}

void write_calibration(const Module& m, const std::string& path) {
  auto mat = [](const auto& e) {
    cv::Mat out;
    cv::eigen2cv(Eigen::MatrixXd(e), out);
    return out;
  };
  host::write_file_storage(path, [&](cv::FileStorage& fs) {
    fs << "camera_image_size" << (cv::Mat_<double>(1, 2) << m.camera.width, m.camera.height);
    fs << "camera_matrix" << mat(m.camera.K);
    fs << "camera_distortion" << cv::Mat(cv::Mat::zeros(1, 5, CV_64F));
    fs << "camera_rotation" << mat(m.camera.R);
    fs << "camera_translation" << mat(m.camera.t);
    fs << "projector_image_size"
       << (cv::Mat_<double>(1, 2) << m.projector.width, m.projector.height);
    fs << "projector_matrix" << mat(m.projector.K);
    fs << "projector_rotation" << mat(m.projector.R);
    fs << "projector_translation" << mat(m.projector.t);
  });
}

}  // namespace blinkspot::scene
