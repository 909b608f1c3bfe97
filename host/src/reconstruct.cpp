#include "blinkspot/host/reconstruct.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <stdexcept>

#include "blinkspot/host/decode.hpp"
#include "blinkspot/host/patterns.hpp"
#include "blinkspot/host/triangulation.hpp"

namespace blinkspot::host {
namespace {

constexpr int kNone = -1;  // φ: no column, no track, no blink state, no ID
// A region whose blink state cannot be checked (no reference sizes yet, or τ unknown).
constexpr int kNoCheck = -2;
// Smaller than the track's small reference by more than θ_I: a fragment (T13).
constexpr int kTooSmall = -3;
constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min() / 4;
// Blink words have at most this many bits (64 rows).
constexpr int kMaxIdBits = 6;
// A frame_index jump beyond this is a restarted stream (counters cleared), not dropped frames.
constexpr std::int64_t kMaxFrameGap = 1 << 20;
// A column's camera line a x + b y + c = 0 must be steeper than 30 degrees from horizontal
// (|a| >= 0.5 |(a, b)|) for X to tell the columns apart.
constexpr double kMinColumnSteepness = 0.5;
// Camera and projector axes closer to parallel than this (squared sine): no closest point.
constexpr double kParallelAxes = 1e-12;
// Then the row order is probed at this many baselines in front of the projector.
constexpr double kFallbackDepthPerBaseline = 10.0;

// The temporal mode filter of Eq. 4.23 over one track: the q'' votes of the last `capacity`
// frames in a ring indexed by frame, with a histogram so that each frame costs O(1) (a rescan
// of the L_Y counters only when the current mode loses a vote).
class ModeWindow {
 public:
  void reset(int values, int capacity) {
    counts_.assign(static_cast<std::size_t>(values), 0);
    ring_.assign(static_cast<std::size_t>(capacity), kNone);
    last_ = kNever;
    clear_counts();
  }
  // Moves the window's end to frame k, dropping the votes that fall out of it.
  void advance(std::int64_t k) {
    const std::int64_t cap = static_cast<std::int64_t>(ring_.size());
    if (last_ == kNever || k - last_ >= cap) {
      std::fill(ring_.begin(), ring_.end(), kNone);
      std::fill(counts_.begin(), counts_.end(), 0);
      clear_counts();
      last_ = k;
      head_ = 0;
      return;
    }
    // head_ is the slot of frame last_; a cursor instead of k % cap (a 64-bit division).
    for (; last_ < k; ++last_) {
      if (++head_ == ring_.size()) head_ = 0;
      int& slot = ring_[head_];
      if (slot != kNone) bump(slot, -1);
      slot = kNone;
    }
  }
  // The vote of frame k (the newest frame).
  void add(std::int64_t k, int id) {
    advance(k);
    ring_[head_] = id;
    bump(id, 1);
  }
  int mode() {
    if (bound_ > mode_count_) rescan();
    return mode_count_ > 0 ? mode_ : kNone;
  }

 private:
  void clear_counts() {
    mode_ = kNone;
    mode_count_ = 0;
    bound_ = 0;
  }
  // bound_ is an upper bound on every other value's count, so the mode needs a rescan only
  // when it may have been overtaken, not each time the window slides past one of its votes.
  void bump(int id, int delta) {
    const int c = counts_[static_cast<std::size_t>(id)] += delta;
    if (id == mode_)
      mode_count_ = c;
    else if (c > bound_)
      bound_ = c;
  }
  void rescan() {
    // Ties keep the previous mode (hysteresis), else the smaller ID.
    int best = kNone, best_count = 0;
    if (mode_ != kNone) {
      best = mode_;
      best_count = counts_[static_cast<std::size_t>(mode_)];
    }
    for (std::size_t v = 0; v < counts_.size(); ++v) {
      if (counts_[v] > best_count) {
        best = static_cast<int>(v);
        best_count = counts_[v];
      }
    }
    int second = 0;
    for (std::size_t v = 0; v < counts_.size(); ++v)
      if (static_cast<int>(v) != best && counts_[v] > second) second = counts_[v];
    mode_ = best;
    mode_count_ = best_count;
    bound_ = second;
  }

  std::vector<std::uint8_t> counts_;
  std::vector<int> ring_;
  std::int64_t last_ = kNever;
  std::size_t head_ = 0;
  int mode_ = kNone;
  int mode_count_ = 0;
  int bound_ = 0;
};

struct Track {
  int column = kNone;
  double y = 0.0;   // last undistorted Y
  double vy = 0.0;  // velocity along the column, pixels per frame
  std::int64_t last_frame = kNever;
  double last_size = 0.0;
  // The observation before the current one (to pick up the end-bit size retroactively).
  std::int64_t prev_frame = kNever;
  double prev_size = 0.0;
  bool live = false;
  // Reference sizes at the latest start-bit and end-bit frames (Eq. 4.18).
  double small_ref = 0.0;
  std::int64_t small_frame = kNever;
  double large_ref = 0.0;
  std::int64_t large_frame = kNever;
  // Blink state per frame order τ = 1..Q-2 and the frame it was seen in.
  std::array<int, kMaxIdBits + 2> bit{};
  std::array<std::int64_t, kMaxIdBits + 2> bit_frame{};
  ModeWindow votes;
};

struct WorkSpot {
  int region = kNone;
  double ux = 0.0, uy = 0.0;  // undistorted centroid
  double size = 0.0;
  int column = kNone;
  int track = kNone;
  int near = kNone;    // nearest track slot during matching
  int q = kNone;       // Eq. 4.19-4.20
  int q1 = kNone;      // q' (Eq. 4.21)
  int q2 = kNone;      // q'' (Eq. 4.22)
  int obs = kNoCheck;  // observed blink state for the consistency check (T13)
};

struct Pending {
  FrameResult result;
  std::int64_t k = 0;
  std::vector<int> track;  // per spot of result.spots
  std::vector<double> ux, uy;
  std::vector<int> q2;                  // q'' of each spot in its own frame
  std::vector<int> obs;                 // observed blink state of each spot (T13)
  double med_small = 0, med_large = 0;  // typical small and large spot sizes (T14)
};

}  // namespace

Spot spot_from_region(const Region& r) {
  Spot s;
  s.size = r.m00;
  if (r.m00 > 0) {
    const double inv = 1.0 / r.m00;
    s.x = static_cast<double>(r.m10) * inv;
    s.y = static_cast<double>(r.m01) * inv;
  }
  return s;
}

std::size_t FrameResult::identified_count() const {
  std::size_t n = 0;
  for (const auto& s : spots) n += s.identified() ? 1 : 0;
  return n;
}

struct Reconstructor::Impl {
  HostConfig cfg;
  int q_count = 0;  // Q
  int bits = 0;     // Q - 2
  int lx = 0, ly = 0;
  int max_gap = 0;
  std::optional<Triangulator> tri;
  // Column model: X_c^xi(y) = col_x[xi] + col_slope[xi] (y - y_ref), monotone in xi.
  std::vector<double> col_x, col_slope;
  double y_ref = 0.0;
  double mean_pitch = 1.0;
  double inv_pitch = 1.0;
  int order = 1;
  std::vector<cv::Point2d> proj;         // projector centre of spot (xi, eta), index eta * lx + xi
  std::vector<ProjectorRows> proj_rows;  // its triangulation equations, same index

  // Stream state.
  bool started = false;
  std::uint32_t last_index = 0;
  std::int64_t k = 0;  // unwrapped frame counter
  int tau = kNone;
  int missed_in_row = 0;
  double last_total = 0.0;
  bool last_complete = false;
  // T14: median region size of the latest start-bit (all small) and end-bit (all large) frames.
  double med_small = 0.0, med_large = 0.0;
  std::vector<double> size_scratch;

  std::vector<Track> tracks;
  std::vector<int> free_tracks;
  std::vector<std::vector<int>> column_tracks;  // live tracks per column, sorted by y
  std::deque<Pending> pending;
  ReconstructStats stats;

  // Scratch, reused frame to frame.
  std::vector<WorkSpot> work;
  std::vector<std::vector<int>> column_spots;
  std::vector<int> claim;
  std::vector<double> claim_d;
  std::vector<int> seq;
  std::vector<Spot> spot_buffer;
  // Duplicate-ID detection without clearing a table per frame.
  std::uint64_t serial = 0;
  std::vector<std::uint64_t> id_stamp;
  std::vector<int> id_count, id_voters, id_owner;

  void init(const HostConfig& c, const Calibration* calib) {
    validate(c);
    cfg = c;
    const PatternParams& p = cfg.pattern;
    q_count = pattern_count(p);
    bits = q_count - 2;
    lx = p.spots_x;
    ly = p.spots_y;
    max_gap = cfg.tracking.max_track_gap > 0 ? cfg.tracking.max_track_gap : q_count - 1;
    proj.resize(static_cast<std::size_t>(lx * ly));
    for (int eta = 0; eta < ly; ++eta)
      for (int xi = 0; xi < lx; ++xi) proj[eta * lx + xi] = spot_center(p, xi, eta);
    col_x.assign(lx, 0.0);
    col_slope.assign(lx, 0.0);
    if (calib) {
      tri.emplace(*calib, cfg.tracking.undistort_tolerance, cfg.tracking.undistort_iterations,
                  cfg.tracking.undistort_grid);
      proj_rows.reserve(proj.size());
      for (const cv::Point2d& pp : proj) proj_rows.push_back(tri->prepare(pp));
    }
    if (cfg.tracking.column_pitch > 0) {
      for (int xi = 0; xi < lx; ++xi)
        col_x[xi] = cfg.tracking.column_x0 + cfg.tracking.column_pitch * xi;
    } else {
      if (!calib)
        throw std::invalid_argument(
            "tracking.column_pitch = 0 derives the columns from a calibration, but none was "
            "given: set tracking.column_x0 and tracking.column_pitch");
      derive_columns(*calib);
    }
    if (lx > 1) {
      mean_pitch = (col_x[lx - 1] - col_x[0]) / (lx - 1);
      inv_pitch = 1.0 / mean_pitch;
      for (int xi = 1; xi < lx; ++xi)
        if ((col_x[xi] - col_x[xi - 1]) * mean_pitch <= 0)
          throw std::invalid_argument("camera columns X_c^xi are not monotone in xi (column " +
                                      std::to_string(xi) + ")");
    }
    order = cfg.tracking.row_order;
    if (order == 0) {
      if (!calib)
        throw std::invalid_argument(
            "tracking.row_order = 0 derives the row order from a calibration, but none was "
            "given: set tracking.row_order to 1 or -1");
      order = derive_row_order(*calib);
    }
    id_stamp.assign(static_cast<std::size_t>(lx * ly), 0);
    id_count.assign(id_stamp.size(), 0);
    id_voters.assign(id_stamp.size(), 0);
    id_owner.assign(id_stamp.size(), kNone);
    column_tracks.assign(lx, {});
    column_spots.assign(lx, {});
  }

  // Each column's camera line is the epipolar line of its middle spot (the thesis's columns
  // "parallel to the Y_c-axis independent of the 3D shape", Eq. 4.13).
  void derive_columns(const Calibration& c) {
    const cv::Matx34d pc = c.camera_projection();
    const cv::Vec3d cp = c.projector_center();
    const cv::Matx33d kpi = c.projector_matrix.inv();
    const cv::Matx33d rpt = c.projector_rotation.t();
    const cv::Vec4d e4(cp(0), cp(1), cp(2), 1.0);
    const cv::Vec3d epipole = pc * e4;
    y_ref = (c.camera_size.height - 1) / 2.0;
    for (int xi = 0; xi < lx; ++xi) {
      const cv::Point2d s = proj[(ly / 2) * lx + xi];
      const cv::Vec3d d = rpt * (kpi * cv::Vec3d(s.x, s.y, 1.0));
      const cv::Vec3d vanish = pc * cv::Vec4d(d(0), d(1), d(2), 0.0);
      const cv::Vec3d line = epipole.cross(vanish);
      const double norm = std::hypot(line(0), line(1));
      // |a| small: the line runs along X, and X no longer tells the columns apart.
      if (norm == 0 || std::fabs(line(0)) < kMinColumnSteepness * norm)
        throw std::invalid_argument(
            "the calibration puts the projector's columns on camera lines closer to horizontal "
            "than 30 degrees: blink-spot columns need a camera-projector baseline along Y_c");
      col_x[xi] = -(line(1) * y_ref + line(2)) / line(0);
      col_slope[xi] = -line(1) / line(0);
    }
  }

  // Whether row IDs grow with Y_c: both end spots of the middle column, at the depth where the
  // projector's middle ray passes closest to the camera's optical axis.
  int derive_row_order(const Calibration& c) const {
    const cv::Vec3d cc = c.camera_center(), cp = c.projector_center();
    const cv::Vec3d axis = c.camera_rotation.t() * cv::Vec3d(0, 0, 1);
    const cv::Matx33d kpi = c.projector_matrix.inv();
    const cv::Matx33d rpt = c.projector_rotation.t();
    auto ray = [&](int eta) {
      const cv::Point2d s = proj[eta * lx + lx / 2];
      return rpt * (kpi * cv::Vec3d(s.x, s.y, 1.0));
    };
    const cv::Vec3d dm = ray(ly / 2);
    // Closest approach of cp + s dm and cc + t axis.
    const cv::Vec3d w = cp - cc;
    const double a = dm.dot(dm), b = dm.dot(axis), cc2 = axis.dot(axis), d = dm.dot(w),
                 e = axis.dot(w);
    const double den = a * cc2 - b * b;
    double s = den > kParallelAxes ? (b * e - cc2 * d) / den : 0.0;
    if (!(s > 0)) s = kFallbackDepthPerBaseline * cv::norm(w) / std::sqrt(a);
    const Triangulator t(c);
    const cv::Vec3d d0 = ray(0), d1 = ray(ly - 1);
    // Same depth along the projector axis for both rays.
    const cv::Vec3d zp = rpt * cv::Vec3d(0, 0, 1);
    const double depth = s * dm.dot(zp);
    const cv::Vec3d x0 = cp + d0 * (depth / d0.dot(zp));
    const cv::Vec3d x1 = cp + d1 * (depth / d1.dot(zp));
    return t.project_camera(x1).y >= t.project_camera(x0).y ? 1 : -1;
  }

  double column_x(int xi, double y) const { return col_x[xi] + col_slope[xi] * (y - y_ref); }

  // Eq. 4.13: the nearest column within θ_D, or kNone.
  int assign_column(double x, double y) const {
    if (lx == 1) return std::fabs(x - column_x(0, y)) <= cfg.tracking.theta_d ? 0 : kNone;
    const double guess = (x - column_x(0, y)) * inv_pitch;
    if (!(guess > -1.5 && guess < lx + 0.5)) return kNone;
    int best = kNone;
    double best_d = cfg.tracking.theta_d;
    const int g = static_cast<int>(std::floor(guess + 0.5));
    for (int xi = std::max(0, g - 1); xi <= std::min(lx - 1, g + 1); ++xi) {
      const double d = std::fabs(x - column_x(xi, y));
      if (d <= best_d) {
        best_d = d;
        best = xi;
      }
    }
    return best;
  }

  int new_track(int column) {
    int id;
    if (!free_tracks.empty()) {
      id = free_tracks.back();
      free_tracks.pop_back();
    } else {
      id = static_cast<int>(tracks.size());
      tracks.emplace_back();
    }
    Track& t = tracks[id];
    t.column = column;
    t.vy = 0.0;
    t.last_frame = t.prev_frame = kNever;
    t.live = true;
    t.small_frame = t.large_frame = kNever;
    t.bit.fill(kNone);
    t.bit_frame.fill(kNever);
    t.votes.reset(ly, cfg.tracking.k_p + cfg.tracking.k_f + 1);
    return id;
  }

  double predicted_y(const Track& t) const {
    return cfg.tracking.predict_motion ? t.y + t.vy * static_cast<double>(k - t.last_frame) : t.y;
  }

  // Frame order τ(k) (Eq. 4.17): acquire the phase from the area ratio, then keep it from the
  // projector's period; two missed start-bit frames in a row drop the lock.
  void update_tau(std::int64_t gap, double total, bool complete) {
    const bool ratio_start = started && complete && last_complete && last_total > 0 &&
                             total / last_total < cfg.tracking.theta_s;
    if (tau == kNone) {
      if (ratio_start) tau = 0;
    } else {
      const int predicted = static_cast<int>((tau + gap) % q_count);
      const bool start_due = tau + gap >= q_count;
      tau = predicted;
      if (predicted == 0 && gap == 1) {
        if (ratio_start) {
          missed_in_row = 0;
        } else {
          ++stats.missed_starts;
          if (++missed_in_row >= 2) tau = kNone;
        }
      } else if (start_due && ratio_start) {
        // A dropped frame moved the start: trust the measurement.
        tau = 0;
      }
    }
    if (tau == 0) ++stats.start_frames;
  }

  // Whether the track has the reference sizes of Eq. 4.18 for this frame.
  bool refs_valid(const Track& t) const {
    return t.small_frame >= k - tau - q_count && t.large_frame >= k - tau - 1 - q_count;
  }
  // Eq. 4.18, against the start-bit frame of this cycle and the end-bit frame before it (or,
  // when the track missed those, the ones a cycle earlier).
  int blink_state(const Track& t, double size) const {
    if (!refs_valid(t)) return kNone;
    return bsp::blink_state(size, t.small_ref, t.large_ref, cfg.tracking.theta_i);
  }
  // T13: the region's blink state against the track's references from before this frame (at
  // the start and end bits, the previous cycle's); kNoCheck when there are none.
  int observed_state(const Track& t, double size) const {
    if (tau == kNone || cfg.tracking.check_blink_state == 0) return kNoCheck;
    if (tau == 0) {
      if (t.small_frame != k - q_count || t.large_frame < k - 1 - q_count) return kNoCheck;
    } else if (tau == q_count - 1) {
      if (t.small_frame != k - tau || t.large_frame != k - q_count) return kNoCheck;
    } else if (!refs_valid(t)) {
      return kNoCheck;
    }
    const int b = bsp::blink_state(size, t.small_ref, t.large_ref, cfg.tracking.theta_i);
    return b == kNone && size < t.small_ref - cfg.tracking.theta_i ? kTooSmall : b;
  }

  // Eq. 4.19-4.20 with L(): the blink states of the last Q frames, as one odd-inverted Gray
  // word, back to the row. One unknown bit is resolved by the track's current mode.
  int decode(Track& t) {
    std::uint32_t word = 0;
    int unknown = kNone, unknown_count = 0;
    for (int slot = 1; slot <= bits; ++slot) {
      const int b = (t.bit_frame[slot] > k - q_count) ? t.bit[slot] : kNone;
      if (b == kNone) {
        unknown = slot;
        ++unknown_count;
        continue;
      }
      word |= static_cast<std::uint32_t>(b) << (bits - slot);
    }
    if (unknown_count == 0) return decode_blink_word(word, bits, ly);
    if (unknown_count > 1) return kNone;
    const int a = decode_blink_word(word, bits, ly);
    const int b = decode_blink_word(word | (1u << (bits - unknown)), bits, ly);
    if (a == kNone || b == kNone) return a == kNone ? b : a;
    const int m = t.votes.mode();
    return (m == a || m == b) ? m : kNone;
  }

  // Matches the spots of one column (sorted by y) to its live tracks (Eq. 4.15-4.16, run along
  // the column: Y, not X), one to one, nearest predicted position first.
  void match_column(int col) {
    std::vector<int>& spots = column_spots[col];
    std::vector<int>& list = column_tracks[col];
    const std::int64_t keep = std::max<std::int64_t>(max_gap, cfg.tracking.k_f);
    // Forget tracks gone for longer than any pending frame or match can reach back.
    std::size_t w = 0;
    for (int id : list) {
      Track& t = tracks[id];
      if (k - t.last_frame > keep) {
        t.live = false;
        free_tracks.push_back(id);
      } else {
        list[w++] = id;
      }
    }
    list.resize(w);
    // Candidates: tracks seen within the last max_gap frames (Eq. 4.15: i = 1..Q-1).
    cand.clear();
    cand_y.clear();
    cand_gate.clear();
    for (int id : list) {
      const Track& t = tracks[id];
      if (k - t.last_frame <= max_gap) {
        cand.push_back(id);
        cand_y.push_back(predicted_y(t));
        // θ_J (docs/host.md T12): a spot further than θ_J from an established track's prediction
        // has jumped at a depth edge and starts a track of its own rather than risk continuing
        // the neighbouring row's. A track seen once has no velocity yet: θ_G.
        const bool established = t.prev_frame != kNever;
        cand_gate.push_back(established && cfg.tracking.theta_j > 0
                                ? std::min(cfg.tracking.theta_g, cfg.tracking.theta_j)
                                : cfg.tracking.theta_g);
      }
    }
    const std::size_t nt = cand.size();
    claim.assign(nt, kNone);
    claim_d.assign(nt, 0.0);
    const double tg = cfg.tracking.theta_g;
    std::size_t j = 0;
    for (int si : spots) {
      WorkSpot& s = work[si];
      s.track = kNone;
      s.near = kNone;
      if (nt == 0) continue;
      while (j + 1 < nt && std::fabs(cand_y[j + 1] - s.uy) <= std::fabs(cand_y[j] - s.uy)) ++j;
      // Predictions may cross by a little: look one further on each side.
      std::size_t best = j;
      double bd = std::fabs(cand_y[j] - s.uy);
      const std::size_t lo = j > 0 ? j - 1 : 0, hi = std::min(nt, j + 2);
      for (std::size_t c = lo; c < hi; ++c) {
        const double d = std::fabs(cand_y[c] - s.uy);
        if (d < bd) {
          bd = d;
          best = c;
        }
      }
      s.near = static_cast<int>(best);
      if (bd >= cand_gate[best]) continue;
      if (claim[best] == kNone || bd < claim_d[best]) {
        if (claim[best] != kNone) work[claim[best]].track = kNone;
        claim[best] = si;
        claim_d[best] = bd;
        s.track = static_cast<int>(best);
      }
    }
    // Losers (two spots nearest to one track: a split ghost, or a spot entering the column)
    // take an unclaimed track next to their nearest within θ_G, else start one of their own.
    for (int si : spots) {
      WorkSpot& s = work[si];
      if (s.track != kNone || s.near == kNone) continue;
      const std::size_t lo = s.near > 0 ? static_cast<std::size_t>(s.near - 1) : 0;
      const std::size_t hi = std::min(nt, static_cast<std::size_t>(s.near + 2));
      double bd = tg;
      for (std::size_t c = lo; c < hi; ++c) {
        const double d = std::fabs(cand_y[c] - s.uy);
        if (claim[c] == kNone && d < bd && d < cand_gate[c]) {
          bd = d;
          s.track = static_cast<int>(c);
        }
      }
      if (s.track != kNone) claim[static_cast<std::size_t>(s.track)] = si;
    }
    for (int si : spots) {
      WorkSpot& s = work[si];
      if (s.track != kNone) {
        s.track = cand[static_cast<std::size_t>(s.track)];
      } else {
        s.track = new_track(col);
        list.push_back(s.track);
      }
      Track& t = tracks[s.track];
      if (t.last_frame != kNever) {
        const std::int64_t dt = k - t.last_frame;
        const double step = dt == 1 ? s.uy - t.y : (s.uy - t.y) / static_cast<double>(dt);
        t.vy += cfg.tracking.velocity_gain * (step - t.vy);
      }
      t.y = s.uy;
      t.prev_frame = t.last_frame;
      t.prev_size = t.last_size;
      t.last_frame = k;
      t.last_size = s.size;
    }
    // Insertion sort by y: the order changes little from frame to frame.
    for (std::size_t a = 1; a < list.size(); ++a) {
      const int id = list[a];
      const double y = tracks[id].y;
      std::size_t b = a;
      while (b > 0 && tracks[list[b - 1]].y > y) {
        list[b] = list[b - 1];
        --b;
      }
      list[b] = id;
    }
  }
  std::vector<int> cand;
  std::vector<double> cand_y, cand_gate;

  // Eq. 4.21-4.22 over one column, spots in Y order.
  void check_column(const std::vector<int>& spots) {
    col_q.resize(spots.size());
    for (std::size_t j = 0; j < spots.size(); ++j) col_q[j] = work[spots[j]].q;
    bsp::space_check(col_q, order, col_q1);
    bsp::interpolate(col_q1, order, ly, col_q2);
    for (std::size_t j = 0; j < spots.size(); ++j) {
      work[spots[j]].q1 = col_q1[j];
      work[spots[j]].q2 = col_q2[j];
    }
  }
  std::vector<int> col_q, col_q1, col_q2;

  void triangulate(SpotResult& r, double ux, double uy) {
    if (!tri || !r.identified()) return;
    double res = 0;
    if (tri->triangulate({ux, uy}, proj_rows[static_cast<std::size_t>(r.eta * lx + r.xi)], r.point,
                         res)) {
      if (cfg.output.max_residual > 0 && res > cfg.output.max_residual) return;
      r.has_point = true;
      r.residual = res;
    }
  }

  // Eq. 4.23 for the oldest pending frame, then duplicates and triangulation.
  void finalize(Pending& pf, std::vector<FrameResult>& out) {
    FrameResult& fr = pf.result;
    const std::size_t n = fr.spots.size();
    for (std::size_t i = 0; i < n; ++i) {
      SpotResult& r = fr.spots[i];
      if (pf.track[i] == kNone || r.xi == kNone) continue;
      Track& t = tracks[pf.track[i]];
      t.votes.advance(k);
      r.eta = t.votes.mode();
      // T13: a region whose size contradicts the blink state of its ID in its frame (a fragment
      // cut by a depth edge, or a neighbouring row's spot continuing the track) loses the ID.
      const int obs = pf.obs[i];
      if (r.eta != kNone && fr.tau != kNone) {
        const int expected = host::blink_state(cfg.pattern, fr.tau, r.eta);
        const double med = expected ? pf.med_large : pf.med_small;
        // T14: a fragment, smaller than spots in its expected state are.
        const bool fragment = cfg.tracking.min_size_ratio > 0 && med > 0 &&
                              r.size < cfg.tracking.min_size_ratio * med;
        // Level 1: only a definite contradiction; level 2: also a size of neither state.
        const bool contradicts =
            obs >= 0 ? obs != expected : obs != kNoCheck && cfg.tracking.check_blink_state >= 2;
        if (contradicts || fragment) {
          ++stats.inconsistent_ids;
          r.eta = kNone;
        }
      }
    }
    // Two regions with one ID (a split spot, a ghost): keep the one whose own frame voted for
    // that ID (q'' = q*) if there is exactly one such, else withdraw the ID from all of them.
    ++serial;
    for (std::size_t i = 0; i < n; ++i) {
      const SpotResult& r = fr.spots[i];
      if (!r.identified()) continue;
      const std::size_t id = static_cast<std::size_t>(r.eta * lx + r.xi);
      if (id_stamp[id] != serial) {
        id_stamp[id] = serial;
        id_count[id] = 0;
        id_voters[id] = 0;
      }
      ++id_count[id];
      if (pf.q2[i] == r.eta) {
        ++id_voters[id];
        id_owner[id] = static_cast<int>(i);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      SpotResult& r = fr.spots[i];
      if (!r.identified()) continue;
      const std::size_t id = static_cast<std::size_t>(r.eta * lx + r.xi);
      if (id_count[id] > 1 && !(id_voters[id] == 1 && id_owner[id] == static_cast<int>(i))) {
        ++stats.duplicate_ids;
        r.eta = kNone;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      SpotResult& r = fr.spots[i];
      if (!r.identified()) continue;
      ++stats.identified;
      triangulate(r, pf.ux[i], pf.uy[i]);
      if (r.has_point) ++stats.points;
    }
    out.push_back(std::move(fr));
  }

  void push_spots(std::uint32_t index, const std::vector<Spot>& spots, bool complete,
                  std::vector<FrameResult>& out) {
    std::int64_t gap = 1;
    if (started) {
      gap = static_cast<std::int64_t>(static_cast<std::uint32_t>(index - last_index));
      if (gap <= 0 || gap > kMaxFrameGap) {
        // The counter restarted: a new stream.
        flush(out);
        reset_stream();
        gap = 1;
      }
    }
    if (started && gap > 1) stats.dropped_frames += static_cast<std::uint64_t>(gap - 1);
    k += gap;
    double total = 0;
    for (const Spot& s : spots) total += s.size;
    update_tau(gap, total, complete);
    started = true;
    last_index = index;
    last_total = total;
    last_complete = complete;
    ++stats.frames;
    stats.regions += spots.size();

    if (tau == 0 || tau == q_count - 1) {
      size_scratch.clear();
      for (const Spot& s : spots)
        if (s.size > 0) size_scratch.push_back(s.size);
      if (!size_scratch.empty()) {
        auto mid = size_scratch.begin() + static_cast<std::ptrdiff_t>(size_scratch.size() / 2);
        std::nth_element(size_scratch.begin(), mid, size_scratch.end());
        (tau == 0 ? med_small : med_large) = *mid;
      }
    }
    // Undistort, assign columns, bucket.
    work.resize(spots.size());
    for (auto& c : column_spots) c.clear();
    for (std::size_t i = 0; i < spots.size(); ++i) {
      WorkSpot& w = work[i];
      w = WorkSpot{};
      w.region = static_cast<int>(i);
      w.size = spots[i].size;
      if (!(spots[i].size > 0)) continue;
      cv::Point2d u(spots[i].x, spots[i].y);
      if (tri) u = tri->undistort_fast(u);
      w.ux = u.x;
      w.uy = u.y;
      w.column = assign_column(u.x, u.y);
      if (w.column != kNone) column_spots[w.column].push_back(static_cast<int>(i));
    }
    for (int col = 0; col < lx; ++col) {
      std::vector<int>& cs = column_spots[col];
      // Eq. 4.14: order along the column by Y.
      for (std::size_t a = 1; a < cs.size(); ++a) {
        const int id = cs[a];
        std::size_t b = a;
        while (b > 0 && work[cs[b - 1]].uy > work[id].uy) {
          cs[b] = cs[b - 1];
          --b;
        }
        cs[b] = id;
      }
      match_column(col);
      for (int si : cs) {
        WorkSpot& s = work[si];
        Track& t = tracks[s.track];
        s.obs = observed_state(t, s.size);
        if (tau == 0) {
          t.small_ref = s.size;
          t.small_frame = k;
          // The frame before a start bit is an end bit, also when τ was only now acquired.
          if (t.prev_frame == k - 1 && t.large_frame != k - 1) {
            t.large_ref = t.prev_size;
            t.large_frame = k - 1;
          }
        } else if (tau == q_count - 1) {
          t.large_ref = s.size;
          t.large_frame = k;
        } else if (tau > 0) {
          t.bit[tau] = s.obs >= 0 ? s.obs : s.obs == kNoCheck ? blink_state(t, s.size) : kNone;
          t.bit_frame[tau] = k;
        }
        s.q = tau == kNone ? kNone : decode(t);
      }
      check_column(cs);
      for (int si : cs) {
        const WorkSpot& s = work[si];
        if (s.q2 != kNone)
          tracks[s.track].votes.add(k, s.q2);
        else
          tracks[s.track].votes.advance(k);
      }
    }

    Pending pf;
    pf.k = k;
    pf.result.frame_index = index;
    pf.result.tau = tau;
    pf.result.complete = complete;
    pf.result.spots.resize(spots.size());
    pf.track.resize(spots.size());
    pf.ux.resize(spots.size());
    pf.uy.resize(spots.size());
    pf.q2.resize(spots.size());
    pf.obs.resize(spots.size());
    for (std::size_t i = 0; i < spots.size(); ++i) {
      SpotResult& r = pf.result.spots[i];
      const WorkSpot& w = work[i];
      r.region = static_cast<int>(i);
      r.x_c = spots[i].x;
      r.y_c = spots[i].y;
      r.size = spots[i].size;
      r.xi = w.column;
      pf.track[i] = w.column == kNone ? kNone : w.track;
      pf.ux[i] = w.ux;
      pf.uy[i] = w.uy;
      pf.q2[i] = w.column == kNone ? kNone : w.q2;
      pf.obs[i] = w.column == kNone ? kNoCheck : w.obs;
    }
    pf.med_small = med_small;
    pf.med_large = med_large;
    pending.push_back(std::move(pf));
    while (!pending.empty() && pending.front().k <= k - cfg.tracking.k_f) {
      finalize(pending.front(), out);
      pending.pop_front();
    }
  }

  void flush(std::vector<FrameResult>& out) {
    while (!pending.empty()) {
      finalize(pending.front(), out);
      pending.pop_front();
    }
  }

  void reset_stream() {
    started = false;
    tau = kNone;
    missed_in_row = 0;
    last_total = 0;
    med_small = med_large = 0;
    for (auto& l : column_tracks) {
      for (int id : l) {
        tracks[id].live = false;
        free_tracks.push_back(id);
      }
      l.clear();
    }
  }
};

Reconstructor::Reconstructor(const HostConfig& config, const Calibration& calibration)
    : impl_(std::make_unique<Impl>()) {
  impl_->init(config, &calibration);
}
Reconstructor::Reconstructor(const HostConfig& config) : impl_(std::make_unique<Impl>()) {
  impl_->init(config, nullptr);
}
Reconstructor::~Reconstructor() = default;
Reconstructor::Reconstructor(Reconstructor&&) noexcept = default;
Reconstructor& Reconstructor::operator=(Reconstructor&&) noexcept = default;

void Reconstructor::push(const Record& record, std::vector<FrameResult>& out) {
  std::vector<Spot>& spots = impl_->spot_buffer;
  spots.resize(record.regions.size());
  for (std::size_t i = 0; i < spots.size(); ++i) spots[i] = spot_from_region(record.regions[i]);
  impl_->push_spots(record.frame_index, spots, record.complete(), out);
}
void Reconstructor::push_spots(std::uint32_t frame_index, const std::vector<Spot>& spots,
                               bool complete, std::vector<FrameResult>& out) {
  impl_->push_spots(frame_index, spots, complete, out);
}
void Reconstructor::flush(std::vector<FrameResult>& out) { impl_->flush(out); }
double Reconstructor::column_x(int xi, double y) const { return impl_->column_x(xi, y); }
int Reconstructor::row_order() const { return impl_->order; }
int Reconstructor::latency_frames() const { return impl_->cfg.tracking.k_f; }
const ReconstructStats& Reconstructor::stats() const { return impl_->stats; }

}  // namespace blinkspot::host
