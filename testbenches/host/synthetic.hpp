// synthetic.hpp: a camera-projector rig with known geometry and a generator of per-frame spot
// lists (or records) with known IDs, motion along the columns and injected faults. Shared by
// the round-trip tests and the benchmark.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "blinkspot/host/calibration.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/host/patterns.hpp"
#include "blinkspot/host/reconstruct.hpp"
#include "blinkspot/host/triangulation.hpp"
#include "blinkspot/params.hpp"
#include "blinkspot/record.hpp"

namespace synth {

using namespace blinkspot;
using namespace blinkspot::host;

// The thesis's module (seed, section 4.2.2): 512 x 512 camera seeing 106 mm at 340 mm, a
// 608 x 684 DLP whose rows are half as tall as its columns are wide (188 x 106 mm), here with
// the baseline along the camera's Y so that projector columns stay on camera columns.
struct Rig {
  Calibration calib;
  PatternParams pattern;
  double baseline = 50.0;  // mm, projector centre at (0, -baseline, 0)
  double z0 = 340.0;       // mm, working distance
};

// `camera_px` square camera pixels see 106 mm at z0; the projector's image spans fov_x x fov_y
// mm there (the thesis's 188 x 106 by default; larger grids in the benchmark use other values).
inline Rig make_rig(const PatternParams& p = PatternParams(), bool distortion = true,
                    int camera_px = 512, double fov_x = 188.0, double fov_y = 106.0) {
  Rig r;
  r.pattern = p;
  Calibration& c = r.calib;
  const double fc = camera_px / 106.0 * r.z0;
  const double cc = (camera_px - 1) / 2.0;
  c.camera_size = {camera_px, camera_px};
  c.camera_matrix = cv::Matx33d(fc, 0, cc, 0, fc, cc, 0, 0, 1);
  if (distortion) c.camera_distortion = cv::Vec<double, 5>(-0.08, 0.05, 4e-4, -3e-4, 0.0);
  c.projector_size = {p.projector_width, p.projector_height};
  const double fx = p.projector_width / fov_x * r.z0;
  const double fy = p.projector_height / fov_y * r.z0;
  const double cx = (p.projector_width - 1) / 2.0;
  // Off-axis projection (as DLPs do): the pattern's middle row lands mid-image at z0.
  const double cy = (p.projector_height - 1) / 2.0 - fy * r.baseline / r.z0;
  c.projector_matrix = cv::Matx33d(fx, 0, cx, 0, fy, cy, 0, 0, 1);
  c.projector_translation = cv::Vec3d(0, r.baseline, 0);
  return r;
}

// World point of spot (xi, eta) on the plane z = z0 + ax x + ay y.
inline cv::Vec3d spot_on_plane(const Rig& r, int xi, int eta, double z0, double ax = 0,
                               double ay = 0) {
  const cv::Point2d s = spot_center(r.pattern, xi, eta);
  const cv::Matx33d& k = r.calib.projector_matrix;
  const cv::Vec3d d((s.x - k(0, 2)) / k(0, 0), (s.y - k(1, 2)) / k(1, 1), 1.0);
  const cv::Vec3d c = r.calib.projector_center();
  // (c + t d).z = z0 + ax (c + t d).x + ay (c + t d).y
  const double t = (z0 + ax * c(0) + ay * c(1) - c(2)) / (d(2) - ax * d(0) - ay * d(1));
  return c + t * d;
}

struct Faults {
  double missing = 0.0;      // probability a spot is missing in a frame
  double split = 0.0;        // probability a spot splits into two ghosts
  double strays = 0.0;       // expected stray regions per frame (reflections)
  double size_jitter = 0.0;  // uniform +- this, pixels of area
  double xy_jitter = 0.0;    // uniform +- this, pixels
  // Occlusion: spots in this box of columns and rows are gone for these frames.
  int occ_xi0 = 0, occ_xi1 = -1, occ_eta0 = 0, occ_eta1 = -1, occ_k0 = 0, occ_k1 = -1;
  std::set<int> dropped_frames;
};

struct Truth {
  int xi = -1, eta = -1;  // -1: a stray
  bool split = false;
  cv::Vec3d point;
};

struct Frame {
  std::uint32_t index = 0;
  std::vector<Spot> spots;
  std::vector<Truth> truth;
  bool dropped = false;
};

// Depth of the (fronto-parallel, moving) surface at frame k: z0 + amplitude sin(2 pi k / period).
struct Motion {
  double amplitude = 0.0;  // mm
  double period = 200.0;   // frames
  double tilt_x = 0.0, tilt_y = 0.0;
  double z(const Rig& r, int k) const {
    return r.z0 + amplitude * std::sin(2.0 * M_PI * k / period);
  }
};

class Generator {
 public:
  Generator(const Rig& rig, const Motion& motion, const Faults& faults, unsigned seed = 1)
      : rig_(rig), motion_(motion), faults_(faults), rng_(seed), tri_(rig.calib) {}

  // Frame k (projecting pattern k mod Q); faults applied; spots in the camera's raster order.
  Frame frame(int k) {
    const PatternParams& p = rig_.pattern;
    const int q = pattern_count(p);
    Frame f;
    f.index = static_cast<std::uint32_t>(k);
    f.dropped = faults_.dropped_frames.count(k) > 0;
    const cv::Matx33d& kc = rig_.calib.camera_matrix;
    const cv::Matx33d& kp = rig_.calib.projector_matrix;
    // Camera pixels per projector pixel, for a surface facing both devices.
    const double area_scale = (kc(0, 0) / kp(0, 0)) * (kc(1, 1) / kp(1, 1));
    std::uniform_real_distribution<double> u01(0.0, 1.0), uj(-1.0, 1.0);
    const double z = motion_.z(rig_, k);
    for (int eta = 0; eta < p.spots_y; ++eta) {
      for (int xi = 0; xi < p.spots_x; ++xi) {
        const double roll_missing = u01(rng_), roll_split = u01(rng_);
        const double jx = uj(rng_), jy = uj(rng_), js = uj(rng_);
        if (roll_missing < faults_.missing) continue;
        if (xi >= faults_.occ_xi0 && xi <= faults_.occ_xi1 && eta >= faults_.occ_eta0 &&
            eta <= faults_.occ_eta1 && k >= faults_.occ_k0 && k <= faults_.occ_k1)
          continue;
        const cv::Vec3d X = spot_on_plane(rig_, xi, eta, z, motion_.tilt_x, motion_.tilt_y);
        const cv::Point2d ideal = tri_.project_camera(X);
        const cv::Point2d seen = tri_.distort(ideal);
        const int w = spot_half_size(p, k % q, eta);
        const double size = (2 * w + 1) * (2 * w + 1) * area_scale + faults_.size_jitter * js;
        Truth t{xi, eta, false, X};
        const double x = seen.x + faults_.xy_jitter * jx, y = seen.y + faults_.xy_jitter * jy;
        if (roll_split < faults_.split) {
          // The two halves of a spot cut by an edge: half the area each, apart along Y.
          t.split = true;
          const double dy = 0.25 * (2 * w + 1) * kc(1, 1) / kp(1, 1);
          f.spots.push_back({x, y - dy, size / 2});
          f.truth.push_back(t);
          f.spots.push_back({x, y + dy, size / 2});
          f.truth.push_back(t);
        } else {
          f.spots.push_back({x, y, size});
          f.truth.push_back(t);
        }
      }
    }
    std::poisson_distribution<int> strays(faults_.strays);
    const int n = faults_.strays > 0 ? strays(rng_) : 0;
    for (int i = 0; i < n; ++i) {
      const double side = rig_.calib.camera_size.width;
      f.spots.push_back(
          {side * (0.04 + 0.92 * u01(rng_)), side * (0.04 + 0.92 * u01(rng_)), 5 + 80 * u01(rng_)});
      f.truth.push_back(Truth{});
    }
    sort_raster(f);
    return f;
  }

  // The frame as the pipeline's record (docs/interfaces.md 2.1), entries in record order.
  static Record to_record(const Frame& f, int side = 512) {
    Record r;
    r.frame_index = f.index;
    r.width = static_cast<std::uint16_t>(side);
    r.height = static_cast<std::uint16_t>(side);
    r.theta_b = static_cast<std::uint8_t>(kDefaultThetaB);
    r.theta_l = static_cast<std::uint8_t>(kDefaultThetaL);
    for (const Spot& s : f.spots) {
      Region g;
      g.m00 = static_cast<std::uint32_t>(std::max(1.0, std::round(s.size)));
      g.m10 = static_cast<std::uint32_t>(std::lround(s.x * g.m00));
      g.m01 = static_cast<std::uint32_t>(std::lround(s.y * g.m00));
      const double half = std::sqrt(s.size) / 2;
      auto cell = [side](double v) {
        return static_cast<std::uint16_t>(std::clamp(v, 0.0, side - 1.0) / kCellSize);
      };
      g.cell_x0 = cell(s.x - half);
      g.cell_x1 = cell(s.x + half);
      g.cell_y0 = cell(s.y - half);
      g.cell_y1 = cell(s.y + half);
      r.regions.push_back(g);
    }
    return r;
  }

 private:
  // Record order: by the last cell row, then by X (docs/interfaces.md 2.1).
  static void sort_raster(Frame& f) {
    std::vector<std::size_t> idx(f.spots.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
      const int ya = static_cast<int>(f.spots[a].y) / kCellSize;
      const int yb = static_cast<int>(f.spots[b].y) / kCellSize;
      return ya != yb ? ya < yb : f.spots[a].x < f.spots[b].x;
    });
    Frame g;
    for (std::size_t i : idx) {
      g.spots.push_back(f.spots[i]);
      g.truth.push_back(f.truth[i]);
    }
    f.spots.swap(g.spots);
    f.truth.swap(g.truth);
  }

  Rig rig_;
  Motion motion_;
  Faults faults_;
  std::mt19937 rng_;
  Triangulator tri_;
};

struct Score {
  std::size_t true_spots = 0;  // unsplit spot observations, after warm-up
  std::size_t identified_correct = 0;
  std::size_t identified = 0;  // all identified regions (incl. strays and split halves)
  std::size_t wrong = 0;       // identified with a wrong ID (or a stray identified)
  std::size_t wrong_stray = 0, wrong_split = 0;  // of those: strays, split halves
  std::vector<double> errors_mm;                 // 3D error of correctly identified unsplit spots
  double identification_rate() const {
    return true_spots ? static_cast<double>(identified_correct) / true_spots : 0.0;
  }
  double wrong_rate() const { return identified ? static_cast<double>(wrong) / identified : 0.0; }
  double median_error() {
    if (errors_mm.empty()) return 0.0;
    std::nth_element(errors_mm.begin(), errors_mm.begin() + errors_mm.size() / 2, errors_mm.end());
    return errors_mm[errors_mm.size() / 2];
  }
};

// Runs `frames` frames through a Reconstructor (as records when `as_records`) and scores the
// IDs against the truth, ignoring the first `warmup` frames.
inline Score run(const Rig& rig, const HostConfig& cfg, const Motion& motion, const Faults& faults,
                 int frames, int warmup, bool as_records, unsigned seed = 1) {
  Generator gen(rig, motion, faults, seed);
  Reconstructor rec(cfg, rig.calib);
  std::vector<Frame> kept;  // frames by index, for scoring when their results come back
  std::vector<FrameResult> out;
  Score score;
  auto score_frames = [&]() {
    for (const FrameResult& fr : out) {
      const Frame& f = kept[fr.frame_index];
      if (static_cast<int>(fr.frame_index) < warmup) continue;
      for (std::size_t i = 0; i < fr.spots.size(); ++i) {
        const SpotResult& s = fr.spots[i];
        const Truth& t = f.truth[i];
        const bool real = t.xi >= 0 && !t.split;
        if (real) ++score.true_spots;
        if (!s.identified()) continue;
        ++score.identified;
        const bool right = t.xi == s.xi && t.eta == s.eta;
        if (!right) {
          ++score.wrong;
          if (t.xi < 0) ++score.wrong_stray;
          if (t.split) ++score.wrong_split;
        }
        if (right && real) {
          ++score.identified_correct;
          if (s.has_point) score.errors_mm.push_back(cv::norm(s.point - t.point));
        }
      }
    }
    out.clear();
  };
  for (int k = 0; k < frames; ++k) {
    kept.push_back(gen.frame(k));
    const Frame& f = kept.back();
    if (f.dropped) continue;
    if (as_records)
      rec.push(Generator::to_record(f), out);
    else
      rec.push_spots(f.index, f.spots, true, out);
    score_frames();
  }
  rec.flush(out);
  score_frames();
  return score;
}

// The configuration that matches a rig: thesis defaults, columns and row order derived from
// the calibration.
inline HostConfig config_for(const Rig& rig) {
  HostConfig c;
  c.pattern = rig.pattern;
  return c;
}

}  // namespace synth
