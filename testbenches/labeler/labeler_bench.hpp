// labeler_bench.hpp: module-level testbench of bs_labeler.
//  - CellImage: per-cell sums of a frame, made from an 8-bit image (cell_math) or from a flag
//    map (random pixel masks whose count is above / below theta_L).
//  - make_schedule(): the clock-by-clock input of bs_labeler for a list of frames, with the
//    timing of bs_cell_accumulator: a cell row's cells one per clock during the 4th line of the
//    row (random gaps allowed), nothing during the 3 lines before.
//  - Bench: drives the C++ twin and (if given) the Verilated RTL with the same inputs, compares
//    every output every clock, collects the items per frame and timing statistics.
//  - oracle_regions(): OpenCV connectedComponentsWithStats (4-connectivity) on the flag map,
//    per-cell moments summed per component, sorted into the documented record order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "blinkspot/cell_math.hpp"
#include "blinkspot/model/bs_labeler.hpp"
#include "blinkspot/params.hpp"

namespace labeler_tb {

using blinkspot::model::bs_labeler;
using Inputs = bs_labeler::Inputs;
using Outputs = bs_labeler::Outputs;
using blinkspot::cell_math::CellSums;

constexpr int kPixelsPerCell = blinkspot::kCellSize * blinkspot::kCellSize;
constexpr int kLinesPerCellRow = blinkspot::kCellSize;

struct CellImage {
  int wc = 0, hc = 0;  // cells
  std::vector<CellSums> cells;
  CellSums& at(int x, int y) { return cells[static_cast<std::size_t>(y) * wc + x]; }
  const CellSums& at(int x, int y) const { return cells[static_cast<std::size_t>(y) * wc + x]; }
};

// Cell sums of an 8-bit image (width, height multiples of 4), exactly as the accumulator does.
inline CellImage cells_from_gray(const cv::Mat& gray, std::uint8_t theta_b) {
  CellImage ci;
  ci.wc = gray.cols / blinkspot::kCellSize;
  ci.hc = gray.rows / blinkspot::kCellSize;
  ci.cells.assign(static_cast<std::size_t>(ci.wc) * ci.hc, CellSums{});
  for (int y = 0; y < gray.rows; ++y)
    for (int cx = 0; cx < ci.wc; ++cx) {
      std::uint32_t beat = 0;
      for (int i = 0; i < blinkspot::kPixelsPerBeat; ++i)
        beat |= static_cast<std::uint32_t>(gray.at<std::uint8_t>(y, cx * 4 + i)) << (8 * i);
      blinkspot::cell_math::add_beat(ci.at(cx, y / 4),
                                     blinkspot::cell_math::beat_mask(beat, theta_b),
                                     static_cast<unsigned>(y % 4));
    }
  return ci;
}

// A random 4x4 pixel mask with a pixel count in [lo, hi], as cell sums.
inline CellSums random_cell(std::mt19937& rng, int lo, int hi) {
  std::uniform_int_distribution<int> cnt(lo, hi);
  const int n = cnt(rng);
  std::vector<int> idx(kPixelsPerCell);
  for (int i = 0; i < kPixelsPerCell; ++i) idx[i] = i;
  std::shuffle(idx.begin(), idx.end(), rng);
  CellSums c;
  for (int k = 0; k < n; ++k) {
    c.m00 += 1;
    c.sx += static_cast<std::uint32_t>(idx[k] % 4);
    c.sy += static_cast<std::uint32_t>(idx[k] / 4);
  }
  return c;
}

// Cell sums from a flag map (CV_8U, hc x wc, nonzero = active) for threshold theta_l.
inline CellImage cells_from_flags(const cv::Mat& flags, int theta_l, std::mt19937& rng) {
  CellImage ci;
  ci.wc = flags.cols;
  ci.hc = flags.rows;
  ci.cells.resize(static_cast<std::size_t>(ci.wc) * ci.hc);
  for (int y = 0; y < ci.hc; ++y)
    for (int x = 0; x < ci.wc; ++x)
      ci.at(x, y) = flags.at<std::uint8_t>(y, x) ? random_cell(rng, std::max(theta_l, 1), 16)
                                                 : random_cell(rng, 0, std::max(theta_l - 1, 0));
  return ci;
}

inline cv::Mat flag_map(const CellImage& ci, int theta_l) {
  cv::Mat f(ci.hc, ci.wc, CV_8U);
  for (int y = 0; y < ci.hc; ++y)
    for (int x = 0; x < ci.wc; ++x)
      f.at<std::uint8_t>(y, x) =
          blinkspot::cell_math::cell_active(ci.at(x, y).m00, static_cast<std::uint32_t>(theta_l))
              ? 1
              : 0;
  return f;
}

struct Region {
  std::uint32_t m00 = 0, m10 = 0, m01 = 0, x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool operator==(const Region& o) const {
    return m00 == o.m00 && m10 == o.m10 && m01 == o.m01 && x0 == o.x0 && y0 == o.y0 && x1 == o.x1 &&
           y1 == o.y1;
  }
};

inline std::string to_string(const Region& r) {
  std::ostringstream s;
  s << "{m00 " << r.m00 << " m10 " << r.m10 << " m01 " << r.m01 << " bbox " << r.x0 << "," << r.y0
    << ".." << r.x1 << "," << r.y1 << "}";
  return s.str();
}

// The oracle: OpenCV 4-connected components of the flag map, in record order. rows_limit
// keeps only the first rows (aborted frames); regions with cell_y1 > y1_max are dropped.
inline std::vector<Region> oracle_regions(const CellImage& ci, int theta_l, int rows_limit = -1,
                                          int y1_max = 1 << 30) {
  cv::Mat f = flag_map(ci, theta_l);
  if (rows_limit >= 0) f = f.rowRange(0, rows_limit).clone();
  if (f.rows == 0) return {};
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(f, labels, stats, centroids, 4, CV_32S);
  std::vector<Region> regs(static_cast<std::size_t>(n));
  std::vector<int> key_col(static_cast<std::size_t>(n), -1);
  for (int i = 1; i < n; ++i) {
    Region& r = regs[static_cast<std::size_t>(i)];
    r.x0 = static_cast<std::uint32_t>(stats.at<int>(i, cv::CC_STAT_LEFT));
    r.y0 = static_cast<std::uint32_t>(stats.at<int>(i, cv::CC_STAT_TOP));
    r.x1 = r.x0 + static_cast<std::uint32_t>(stats.at<int>(i, cv::CC_STAT_WIDTH)) - 1;
    r.y1 = r.y0 + static_cast<std::uint32_t>(stats.at<int>(i, cv::CC_STAT_HEIGHT)) - 1;
  }
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const int l = labels.at<int>(y, x);
      if (l == 0) continue;
      Region& r = regs[static_cast<std::size_t>(l)];
      const CellSums& c = ci.at(x, y);
      r.m00 += c.m00;
      r.m10 += blinkspot::cell_math::cell_m10(c, static_cast<std::uint32_t>(x));
      r.m01 += blinkspot::cell_math::cell_m01(c, static_cast<std::uint32_t>(y));
      if (y == static_cast<int>(r.y1) && key_col[static_cast<std::size_t>(l)] < 0)
        key_col[static_cast<std::size_t>(l)] = x;
    }
  std::vector<int> order;
  for (int i = 1; i < n; ++i)
    if (static_cast<int>(regs[static_cast<std::size_t>(i)].y1) <= y1_max) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto& ra = regs[static_cast<std::size_t>(a)];
    const auto& rb = regs[static_cast<std::size_t>(b)];
    if (ra.y1 != rb.y1) return ra.y1 < rb.y1;
    return key_col[static_cast<std::size_t>(a)] < key_col[static_cast<std::size_t>(b)];
  });
  std::vector<Region> out;
  for (int i : order) out.push_back(regs[static_cast<std::size_t>(i)]);
  return out;
}

// ---- stimulus timing
struct Timing {
  int hblank = 8;         // idle clocks after each line
  int idle_lines = 3;     // lines before a cell row's cells (3 in the real pipeline)
  double gap_prob = 0.0;  // probability of an idle clock before each cell
  int vblank = 64;        // idle clocks after a frame
};

struct FrameSpec {
  CellImage img;
  std::uint32_t index = 0;
  std::uint32_t theta_b = 50;
  std::uint32_t theta_l = 1;
  int abort_after = -1;                           // abort after this many cells (-1: well-formed)
  int width_override = -1, height_override = -1;  // descriptor sizes (defaults: from img)
};

struct Schedule {
  std::vector<Inputs> clocks;
  // Per frame: the clock of each cell row's last cell and of the frame's last input event.
  std::vector<std::vector<std::size_t>> row_last_clock;
  std::vector<std::size_t> frame_end_clock;
};

inline Schedule make_schedule(const std::vector<FrameSpec>& frames, const Timing& tm,
                              std::mt19937& rng) {
  Schedule s;
  std::bernoulli_distribution gap(tm.gap_prob);
  auto idle = [&](int n) {
    for (int i = 0; i < n; ++i) s.clocks.push_back(Inputs{});
  };
  for (std::size_t fi = 0; fi < frames.size(); ++fi) {
    const FrameSpec& f = frames[fi];
    const int wc = f.img.wc, hc = f.img.hc;
    Inputs sof;
    sof.sof = true;
    sof.frame_index = f.index;
    sof.frame_width = static_cast<std::uint32_t>(f.width_override >= 0 ? f.width_override : wc * 4);
    sof.frame_height =
        static_cast<std::uint32_t>(f.height_override >= 0 ? f.height_override : hc * 4);
    sof.frame_theta_b = f.theta_b;
    sof.frame_theta_l = f.theta_l;
    // An abort of the previous frame coincides with this sof (allowed by the contract).
    if (!s.clocks.empty() && fi > 0 && frames[fi - 1].abort_after >= 0 && s.clocks.back().abort) {
      s.clocks.back().sof = true;
      s.clocks.back().frame_index = sof.frame_index;
      s.clocks.back().frame_width = sof.frame_width;
      s.clocks.back().frame_height = sof.frame_height;
      s.clocks.back().frame_theta_b = sof.frame_theta_b;
      s.clocks.back().frame_theta_l = sof.frame_theta_l;
    } else {
      s.clocks.push_back(sof);
    }
    s.row_last_clock.emplace_back();
    int sent = 0;
    bool aborted = false;
    for (int y = 0; y < hc && !aborted; ++y) {
      idle(tm.idle_lines * (wc + tm.hblank));
      for (int x = 0; x < wc; ++x) {
        if (f.abort_after >= 0 && sent == f.abort_after) {
          aborted = true;
          break;
        }
        while (gap(rng)) idle(1);
        Inputs c;
        c.cell_valid = true;
        const CellSums& cs = f.img.at(x, y);
        c.cell_m00 = cs.m00;
        c.cell_sx = cs.sx;
        c.cell_sy = cs.sy;
        c.cell_eof = (x == wc - 1 && y == hc - 1);
        s.clocks.push_back(c);
        ++sent;
      }
      if (!aborted) {
        s.row_last_clock.back().push_back(s.clocks.size() - 1);
        idle(tm.hblank);
      }
    }
    if (f.abort_after >= 0) {
      if (!aborted) throw std::logic_error("abort_after beyond the frame");
      idle(tm.hblank);
      Inputs a;
      a.abort = true;
      s.clocks.push_back(a);
    }
    s.frame_end_clock.push_back(s.clocks.size() - 1);
    // The next frame may start right away (vblank 0) or, after an abort, in the same clock.
    if (!(f.abort_after >= 0 && tm.vblank == 0)) idle(tm.vblank);
  }
  return s;
}

// ---- the device under test besides the model
class Dut {
 public:
  virtual ~Dut() = default;
  virtual void reset() = 0;
  virtual void step(const Inputs& in) = 0;
  virtual Outputs outputs() const = 0;
};

struct FrameItems {
  bool have_header = false, have_trailer = false;
  Outputs header, trailer;
  std::vector<Region> regions;
  std::vector<std::size_t> region_clock;
  std::size_t header_clock = 0, trailer_clock = 0;
};

struct RunResult {
  std::vector<FrameItems> frames;
  std::size_t clocks = 0;
  std::string mismatch;  // empty: RTL and model agreed on every output every clock
  std::uint64_t two_hop_violations = 0;
  std::uint64_t timing_form_mismatches = 0;  // the twin's checks of the RTL's timing forms
  std::uint64_t prefetch_violations = 0;     // the twin's free-FIFO head check
  std::uint64_t max_row_cycles = 0;
  std::uint64_t max_labels_in_use = 0;
  std::string protocol_error;      // item stream not HEADER, REGION*, TRAILER
  std::vector<std::uint8_t> busy;  // busy_o after each clock
};

// What every run must satisfy whatever its frames: RTL == model on every clock, a well-formed
// item stream, no breach of the design arguments the twin checks (two reads of P, the RTL's
// timing forms, the prefetched free-FIFO head), and one item list per frame. Empty, or the first
// failure.
inline std::string run_failure(const RunResult& r, std::size_t frames) {
  if (!r.mismatch.empty()) return "RTL and model differ: " + r.mismatch;
  if (!r.protocol_error.empty()) return "protocol: " + r.protocol_error;
  if (r.two_hop_violations != 0)
    return std::to_string(r.two_hop_violations) + " two-hop violations";
  if (r.timing_form_mismatches != 0)
    return std::to_string(r.timing_form_mismatches) + " timing-form mismatches";
  if (r.prefetch_violations != 0)
    return std::to_string(r.prefetch_violations) + " free-FIFO prefetch violations";
  if (r.frames.size() != frames)
    return std::to_string(r.frames.size()) + " frames of items, expected " + std::to_string(frames);
  return {};
}

inline std::string compare_outputs(const Outputs& e, const Outputs& a) {
  std::ostringstream s;
  auto chk = [&](const char* name, std::uint64_t ev, std::uint64_t av) {
    if (ev != av && s.tellp() == 0)
      s << "field " << name << " expected (model) " << ev << " actual (RTL) " << av;
  };
  chk("item_valid", e.item_valid, a.item_valid);
  chk("item_kind", e.item_kind, a.item_kind);
  chk("item_frame_index", e.item_frame_index, a.item_frame_index);
  chk("item_width", e.item_width, a.item_width);
  chk("item_height", e.item_height, a.item_height);
  chk("item_theta_b", e.item_theta_b, a.item_theta_b);
  chk("item_theta_l", e.item_theta_l, a.item_theta_l);
  chk("item_m00", e.item_m00, a.item_m00);
  chk("item_m10", e.item_m10, a.item_m10);
  chk("item_m01", e.item_m01, a.item_m01);
  chk("item_cell_x0", e.item_cell_x0, a.item_cell_x0);
  chk("item_cell_y0", e.item_cell_y0, a.item_cell_y0);
  chk("item_cell_x1", e.item_cell_x1, a.item_cell_x1);
  chk("item_cell_y1", e.item_cell_y1, a.item_cell_y1);
  chk("item_flags", e.item_flags, a.item_flags);
  chk("busy", e.busy, a.busy);
  chk("frame_drop", e.frame_drop, a.frame_drop);
  return s.str();
}

// Runs a schedule on the model (and the RTL if given) from reset, then idles until the
// labeler is no longer busy.
inline RunResult run(const Schedule& sch, int max_w, int max_h, int max_labels, Dut* rtl,
                     std::size_t drain_limit = 2000000) {
  RunResult r;
  bs_labeler model(max_w, max_h, max_labels);
  model.reset();
  if (rtl) rtl->reset();
  std::size_t clk = 0;
  int frame = -1;
  auto observe = [&](const Outputs& o) {
    if (!o.item_valid) return;
    if (o.item_kind == static_cast<std::uint32_t>(blinkspot::kItemHeader)) {
      if (frame >= 0 && !r.frames[static_cast<std::size_t>(frame)].have_trailer &&
          r.protocol_error.empty())
        r.protocol_error = "HEADER before TRAILER at clock " + std::to_string(clk);
      r.frames.emplace_back();
      ++frame;
      r.frames.back().have_header = true;
      r.frames.back().header = o;
      r.frames.back().header_clock = clk;
      return;
    }
    if (frame < 0 || r.frames.back().have_trailer) {
      if (r.protocol_error.empty())
        r.protocol_error = "item outside a frame at clock " + std::to_string(clk);
      return;
    }
    if (o.item_kind == static_cast<std::uint32_t>(blinkspot::kItemRegion)) {
      r.frames.back().regions.push_back(Region{o.item_m00, o.item_m10, o.item_m01, o.item_cell_x0,
                                               o.item_cell_y0, o.item_cell_x1, o.item_cell_y1});
      r.frames.back().region_clock.push_back(clk);
    } else if (o.item_kind == static_cast<std::uint32_t>(blinkspot::kItemTrailer)) {
      r.frames.back().have_trailer = true;
      r.frames.back().trailer = o;
      r.frames.back().trailer_clock = clk;
    } else if (r.protocol_error.empty()) {
      r.protocol_error = "bad item kind at clock " + std::to_string(clk);
    }
  };
  auto one = [&](const Inputs& in) {
    model.step(in);
    if (rtl) {
      rtl->step(in);
      if (r.mismatch.empty()) {
        const std::string m = compare_outputs(model.outputs(), rtl->outputs());
        if (!m.empty())
          r.mismatch =
              "frame " + std::to_string(frame) + " clock " + std::to_string(clk) + ": " + m;
      }
    }
    observe(model.outputs());
    r.busy.push_back(model.outputs().busy ? 1 : 0);
    ++clk;
  };
  for (const Inputs& in : sch.clocks) one(in);
  const Inputs none{};
  std::size_t extra = 0;
  while ((model.outputs().busy || extra < 8) && extra < drain_limit) {
    one(none);
    ++extra;
  }
  r.clocks = clk;
  r.two_hop_violations = model.two_hop_violations();
  r.timing_form_mismatches = model.timing_form_mismatches();
  r.prefetch_violations = model.prefetch_violations();
  r.max_row_cycles = model.max_row_cycles();
  r.max_labels_in_use = model.max_labels_in_use();
  return r;
}

}  // namespace labeler_tb
