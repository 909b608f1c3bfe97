// triangulation.hpp: 3D points from a camera pixel and a projector pixel (seed Eq. 3.8-3.9):
// the four linear equations of P_c and P_p in (x, y, z), solved by least squares.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "blinkspot/host/calibration.hpp"

namespace blinkspot::host {

// The two equations a projector pixel contributes (rows of A and b in A [x y z]^T = b) and
// their share of the normal equations; precomputed once per spot ID.
struct ProjectorRows {
  double a[2][3];
  double b[2];
  double ata[6];  // upper triangle of a^T a: 00 01 02 11 12 22
  double atb[3];
};

class Triangulator {
 public:
  // Undistortion stops after `iterations` steps or a step below `tolerance` (normalized units).
  explicit Triangulator(const Calibration& c, double tolerance = 1e-10, int iterations = 20);
  // Removes lens distortion: measured camera pixel -> ideal (pinhole) camera pixel.
  cv::Point2d undistort(cv::Point2d measured) const;
  // Point from an ideal camera pixel and a projector pixel; returns the RMS reprojection error
  // over the four image coordinates (pixels). False if the rays are degenerate.
  bool triangulate(cv::Point2d camera, cv::Point2d projector, cv::Vec3d& point,
                   double& residual) const;
  // The same with the projector's equations prepared beforehand (the per-frame path).
  ProjectorRows prepare(cv::Point2d projector) const;
  bool triangulate(cv::Point2d camera, const ProjectorRows& rows, cv::Vec3d& point,
                   double& residual) const;
  // Ideal camera pixel of a world point (no distortion).
  cv::Point2d project_camera(const cv::Vec3d& point) const;
  cv::Point2d project_projector(const cv::Vec3d& point) const;
  // Applies the lens distortion to an ideal pixel (inverse of undistort): for simulators.
  cv::Point2d distort(cv::Point2d ideal) const;

 private:
  cv::Matx34d pc_;
  cv::Matx34d pp_;
  cv::Matx33d k_;
  cv::Vec<double, 5> dist_;
  bool has_distortion_ = false;
  double tolerance_;
  int iterations_;
  // Undistorted normalized coordinates on a grid of camera pixels: the starting point of the
  // iteration, which then converges in one or two steps instead of five to ten.
  int grid_step_ = 0;
  int grid_w_ = 0, grid_h_ = 0;
  std::vector<double> grid_;  // (x, y) per node, row-major
  void undistort_normalized(double x0, double y0, double& x, double& y) const;
};

}  // namespace blinkspot::host
