// renderer.hpp: what the HFR camera captures of a scene lit by the projector, frame by frame,
// and the ground truth behind it.
//
// Image formation per pixel (docs/scene.md): I = albedo * (ambient + gain * P(u_p, v_p) / 255 *
// cos(theta_p) * (d_0 / d)^2) averaged over the pixel's area, then optional Gaussian defocus,
// Gaussian read noise, rounding and clipping to 8 bits. P is the projector image, (u_p, v_p)
// the projector pixel that lights the surface point, theta_p the incidence angle, d its distance
// from the projector (d_0 the nominal distance to the level plane). A point the projector cannot
// see (another surface is in the way) gets ambient light only.
//
// Area integration: rays are cast through every pixel corner. A pixel whose four corners lie on
// one surface and whose projector footprint is uniform in the pattern takes the value directly;
// one whose footprint crosses a pattern edge is sampled S x S times with (u_p, v_p) interpolated
// between the corners (exact to second order inside one surface); one whose corners lie on
// different surfaces, straddle a depth step or a shadow edge is ray cast S x S times.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "blinkspot/scene/scene.hpp"

namespace blinkspot::scene {

// A projected spot to report ground truth for: its ID and its centre in projector pixels.
struct SpotDef {
  int xi = 0;
  int eta = 0;
  double u = 0;
  double v = 0;
};

struct SpotTruth {
  SpotDef spot;
  bool lit = false;           // the projector ray hits the scene inside the pattern
  bool visible = false;       // ... and the camera sees that point, inside the image
  Vec2 image = Vec2::Zero();  // true image position of the spot centre (pixels)
  Vec3 point = Vec3::Zero();  // true 3D point in the module (calibration) frame, mm
};

class Renderer {
 public:
  explicit Renderer(const Scene& scene);
  const Module& module() const { return module_; }
  const Scene& scene() const { return scene_; }
  // Module offset in the world at frame k (time k / fps).
  Vec3 offset(int k) const;
  // Renders frame k lit by `pattern` (CV_8UC1 of the projector's size) into `out` (CV_8UC1).
  void render(int k, const cv::Mat& pattern, cv::Mat& out);
  // The radiance of the last render() (DN, CV_32F, after the optional blur, before noise and
  // quantisation): what render_reference() is compared with.
  const cv::Mat& last_radiance() const { return image_; }
  // The reference image of frame k over `roi` (docs/scene.md, "Reference rendering"): every
  // pixel ray cast at samples x samples sub-samples, nothing interpolated, nothing settled per
  // block, no blur or noise. It answers how far render()'s shortcuts are from the area integral
  // (samples^2 full ray casts per pixel: for checking, not for sequences). Radiance in DN,
  // CV_32F, roi-sized. Throws std::invalid_argument on a bad pattern, roi or sample count.
  cv::Mat render_reference(int k, const cv::Mat& pattern, const cv::Rect& roi, int samples) const;
  // Ground truth at frame k: the height (world z, mm) of the surface seen at each pixel centre
  // (CV_32F), its distance along the camera's optical axis if `axial_depth` is given.
  cv::Mat height_map(int k, cv::Mat* axial_depth = nullptr) const;
  // Height of the surface the camera sees at image point (u, v) in frame k (NaN if none).
  double height_at(int k, double u, double v) const;
  std::vector<SpotTruth> spot_truth(int k, const std::vector<SpotDef>& spots) const;
  // Per pixel centre at frame k: height (CV_32F, NaN: nothing), whether the projector lights
  // that point (CV_8U 0/1), and the projector pixel lighting it (CV_32FC2, NaN if unlit).
  void truth_maps(int k, cv::Mat& height, cv::Mat& lit, cv::Mat& projector) const;
  // The surface point (module frame) seen at image point (u, v) in frame k; false if none.
  bool surface_point(int k, double u, double v, Vec3& point) const;
  // How many pixels of the last frame were interpolated or ray cast per sub-sample (profiling).
  int last_interpolated() const { return stat_interp_; }
  int last_cast() const { return stat_cast_; }

 private:
  struct Sample {  // what one camera ray sees
    int surface = -1;
    float height = 0;
    float up = 0, vp = 0;  // projector coordinates
    float shade = 0;       // albedo * cos * falloff, 0 if the projector cannot see it
    float albedo = 0;
    bool lit = false;
  };
  // An object's projected convex hull grown by a margin: edges as n . p <= c.
  struct Hull {
    double u0 = 0, v0 = 0, u1 = 0, v1 = 0;  // bounding box
    std::vector<double> nx, ny, c;
    bool everywhere = false;  // the object reaches behind the device: never culled
    bool contains(double u, double v) const {
      if (everywhere) return true;
      if (u < u0 || u > u1 || v < v0 || v > v1) return false;
      for (size_t i = 0; i < c.size(); ++i)
        if (nx[i] * u + ny[i] * v > c[i]) return false;
      return true;
    }
  };
  struct Culling {  // per frame: each object's hull in camera and projector image space
    std::vector<Hull> cam, proj;
  };
  void prepare(int k, Culling& c) const;
  void trace_corners(const Vec3& off, const Culling& c);
  static constexpr int kBlock = 4;
  static constexpr int kUniformRadius = 2;  // window of the fast uniform-footprint test  //
                                            // corner-grid block size (pixels) for interpolation
  bool cast(const Vec3& o, const Vec3& d, const std::vector<Hull>& hulls, double u, double v,
            Hit& hit) const;
  bool occluded(const Vec3& from, const Vec3& to, const Culling& c, double up, double vp) const;
  Sample trace(const Vec3& off, const Culling& c, double u, double v) const;
  // Pixel (x, y) ray cast at samples x samples sub-samples.
  double shade_pixel_cast(const Vec3& off, const Culling& c, int x, int y, const cv::Mat& pattern,
                          int samples) const;

  Scene scene_;
  Module module_;
  Mat3 cam_inv_;  // (K_c R_c)^-1: image point -> world direction
  Vec3 cam_centre_, proj_centre_;
  double d0_;  // nominal projector distance to the level plane
  std::vector<Sample> corners_;
  std::vector<Sample> coarse_;  // block-corner rays of the last frame
  bool corners_valid_ = false;
  Vec3 corners_offset_ = Vec3::Zero();       // module offset the corner rays were traced for
  std::vector<std::uint8_t> block_exact_;    // blocks traced corner by corner
  std::vector<std::uint32_t> corner_stamp_;  // per corner: the last stamp_ it was traced in
  std::uint32_t stamp_ = 0;                  // counts trace_corners calls
  std::vector<float> noise_table_;
  // Per-frame work buffers of render(), kept to reuse their memory: the pattern's summed-area
  // tables, its max/min-filtered copies, each block's uniform pattern value, the float image.
  cv::Mat pattern_sum_, pattern_sq_, pattern_max_, pattern_min_, image_;
  std::vector<float> block_p_;
  int stat_interp_ = 0, stat_cast_ = 0;
};

}  // namespace blinkspot::scene
