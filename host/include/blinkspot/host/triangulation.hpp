// triangulation.hpp: 3D points from a camera pixel and a projector pixel (seed Eq. 3.8-3.9):
// the four linear equations of P_c and P_p in (x, y, z), solved by least squares.
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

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
  // grid > 0 also builds the interpolation table of undistort_fast with nodes `grid` pixels
  // apart over the camera image.
  explicit Triangulator(const Calibration& c, double tolerance = 1e-12, int iterations = 50,
                        int grid = 0);
  // Removes lens distortion: measured camera pixel -> ideal (pinhole) camera pixel, iterated
  // to convergence.
  cv::Point2d undistort(cv::Point2d measured) const;
  // The same by bilinear interpolation in the table (undistort() outside it or without one).
  cv::Point2d undistort_fast(cv::Point2d measured) const;
  // Point from an ideal camera pixel and a projector pixel; returns the RMS reprojection error
  // over the four image coordinates (pixels). False if the rays are degenerate.
  bool triangulate(cv::Point2d camera, cv::Point2d projector, cv::Vec3d& point,
                   double& residual) const;
  // The same with the projector's equations prepared beforehand (the per-frame path).
  ProjectorRows prepare(cv::Point2d projector) const;
  bool triangulate(cv::Point2d camera, const ProjectorRows& rows, cv::Vec3d& point,
                   double& residual) const;
  // Batch forms for all spots of a frame (structure of arrays, no allocation, vectorizable).
  // undistort_fast: the arithmetic of the per-point function above in the same order, so the
  // results are bitwise its (tested); (x, y) measured -> (ux, uy) ideal, the outputs may alias
  // the inputs. triangulate: the per-point least squares solved in the camera's coordinates,
  // with fused multiply-adds where the CPU has them: the per-point results within rounding
  // (tested: 1e-9 mm and px).
  void undistort_fast(std::size_t n, const double* x, const double* y, double* ux,
                      double* uy) const;
  // n points from ideal camera pixels (cam_x, cam_y) and projector pixels (proj_x, proj_y):
  // ok[i] = 0 where the per-point triangulate() returns false (then the point is undefined).
  void triangulate(std::size_t n, const double* cam_x, const double* cam_y, const double* proj_x,
                   const double* proj_y, double* px, double* py, double* pz, double* residual,
                   std::uint8_t* ok) const;
  // Ideal camera pixel of a world point (no distortion).
  cv::Point2d project_camera(const cv::Vec3d& point) const;
  cv::Point2d project_projector(const cv::Vec3d& point) const;
  // Applies the lens distortion to an ideal pixel (inverse of undistort): for simulators.
  cv::Point2d distort(cv::Point2d ideal) const;

 private:
  cv::Matx34d pc_;
  cv::Matx34d pp_;
  // The batch triangulation's camera coordinates Y = M_c X + p_c (P_c = [M_c | p_c]): P_p in
  // them, and the way back to X.
  cv::Matx34d proj_in_camera_;
  cv::Matx34d camera_to_world_;
  cv::Matx33d k_;
  cv::Vec<double, 5> dist_;
  bool has_distortion_ = false;
  double tolerance_;
  int iterations_;
  // Ideal minus measured pixel position at nodes `grid_step_` pixels apart, row-major.
  int grid_step_ = 0;
  int grid_w_ = 0, grid_h_ = 0;
  double grid_inv_ = 0.0;
  std::vector<float> grid_;  // (dx, dy) per node
  void undistort_normalized(double x0, double y0, double& x, double& y) const;
};

}  // namespace blinkspot::host
