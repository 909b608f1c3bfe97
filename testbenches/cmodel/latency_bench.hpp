// latency_bench: the bound of docs/pipeline.md ("Latency bound") as functions, and a bench that
// runs frames through blinkspot_top at the pins (the cycle model, or the model in lockstep with
// the Verilated RTL), records the clock of every input beat and output handshake, and checks each
// region's words and each trailer against the bound (test_latency_bound.cpp,
// testbenches/cosim/test_latency_bound_rtl.cpp).
#pragma once

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "blinkspot/model/top_driver.hpp"
#include "blinkspot/params.hpp"
#include "patterns.hpp"

namespace latency_tb {

using blinkspot::kCellSize;
using blinkspot::kPixelsPerBeat;
using blinkspot::kRegionWords;
using blinkspot::kTrailerWords;
using blinkspot::model::blinkspot_top;
using blinkspot::model::frame_beats;
using blinkspot::model::ModelPinTarget;
using blinkspot::model::OutWord;
using blinkspot::model::PinTarget;
using blinkspot::model::TopDriver;
using blinkspot::model::TopInputs;
using blinkspot::model::TopOutputs;
using blinkspot::model::TopParams;

// ---- The bound (docs/pipeline.md, "Latency bound"; every constant is derived there).
// n = ceil(wc / 2): the most runs (and so live-list entries, merges, completed regions) of a row.
inline long runs_max(long wc) { return (wc + 1) / 2; }
// The fixed parts of the pipeline, in clocks:
// input beat in cycle t -> the labeler's SCAN of that row starts in cycle t + 6;
constexpr long kBeatToScan = 6;
// scan: wc cells + the end-of-row item, then the 8-clock drain of S1..S7;
constexpr long kScanExtra = 1 + 8;
// labeler item visible in cycle e -> the record builder takes it in e + 3 at the earliest;
constexpr long kItemToTake = 3;
// a complete-phase entry issued in cycle c -> its REGION item is visible in c + 9 (S7 in c + 7,
// emit_q, the item register);
constexpr long kCompToItem = 9;
// taken in cycle c -> first word's handshake on m_axis in c + 6 (load c + 1, data selector,
// output FIFO 3);
constexpr long kTakeToFirstWord = 6;
// a REGION occupies the serializer 6 clocks (5 words + the next take);
constexpr long kRegionSerialize = kRegionWords + 1;
// taken in cycle c -> T3's handshake in c + 11 (T3 waits two clocks for the CRC of T2:
// bs_crc32 takes it a clock after its load and folds it a clock later).
constexpr long kTakeToT3 = kTakeToFirstWord + kTrailerWords + 1;
// the drains of the flatten and complete phases, of the free phase, and NEXT + ROW.
constexpr long kPhaseDrain = 8;
constexpr long kFreeDrain = 2;
constexpr long kNextAndRow = 2;

// The content terms, from the counting facts of docs/pipeline.md (M + E <= N <= n, k <= j <=
// N - 1; F = M + kPhaseDrain when the row has merges, else 0). Each takes the larger of the
// no-merge case and the case with merges (which leaves room for one region fewer).
// F + j + 5k for the k-th region of a complete phase:
inline long flat_entry_queue(long n, long k) {
  const long queue = (kRegionSerialize - 1) * k;
  const long no_merge = (n - 1) + queue;
  if (k > n - 2) return no_merge;  // k = n - 1: every run of the row above completes
  return std::max(no_merge, (n - k - 1) + kPhaseDrain + (n - 1) + queue);
}
// F + N_a + 5 E_a: the flatten and the whole complete phase of the last real row.
inline long flat_phase_burst(long n) {
  return std::max(n + (kRegionSerialize - 1) * n,
                  kPhaseDrain + 2 * n + (kRegionSerialize - 2) * (n - 1));
}
// F + N_a + 5 E_a + 6 E_f with R = E_a + E_f regions ending in the last two rows.
inline long flat_phase_bursts(long n, long r_end) {
  return std::min(kPhaseDrain + 2 * n + kRegionSerialize * r_end,
                  flat_phase_burst(n) + kRegionSerialize * n);
}
// F + C + Fr of the last row: each phase at most n entries plus its drain.
inline long last_row_phases(long n) {
  return (n + kPhaseDrain) + (n + kPhaseDrain) + (n + kFreeDrain);
}

// The row's scan starts kBeatToScan after its reference beat and its complete phase at pre + F.
inline long pre_comp(long wc) { return kBeatToScan + wc + kScanExtra; }
// A complete-phase entry issued in cycle c: the first word of its REGION leaves in c + 18
// when the serializer is free.
constexpr long kEntryToFirstWord = kCompToItem + kItemToTake + kTakeToFirstWord;

// A mid-frame region (its last cell row y1 is not the frame's last), the k-th (0-based) of the
// regions ending in row y1: first word's handshake - the beat completing row y1 + 1 is at most
//   wc + 33 + F + j + 5k <= wc + 2n + 39 + 4k (k <= n - 2), wc + 6n + 27 (k = n - 1).
inline long mid_region_first(long wc, long k) {
  return pre_comp(wc) + kEntryToFirstWord + flat_entry_queue(runs_max(wc), k);
}
// Same, over every k: the largest of the above (wc + 6n + 31).
inline long mid_region_first_w(long wc) {
  const long n = runs_max(wc);
  return std::max(mid_region_first(wc, std::max(0L, n - 2)), mid_region_first(wc, n - 1));
}

// A region of the frame's last cell row, the k-th of them: first word - the frame's last beat
//   <= wc + max(6n + 37 + 6k, 4n + 52 + 5k).
inline long last_region_first(long wc, long k) {
  const long n = runs_max(wc);
  // queued behind the whole complete phase of the last real row (the E_a regions of row y1 - 1)
  const long behind = pre_comp(wc) + flat_phase_burst(n) + kEntryToFirstWord + kRegionSerialize * k;
  // or from its own entry j <= N_f - 1 of the final complete phase
  const long own = pre_comp(wc) + last_row_phases(n) + kNextAndRow + (n - 1) + kEntryToFirstWord +
                   (kRegionSerialize - 1) * k;
  return std::max(behind, own);
}
inline long last_region_first_w(long wc) { return last_region_first(wc, runs_max(wc) - 1); }

// The trailer: T3's handshake - the frame's last beat, with R = the regions ending in the last
// two cell rows:
//   wc + max(min(2n + 46 + 6R, 12n + 42), 4n + 58 + 5 min(R, n)).
inline long trailer_bound(long wc, long r_end) {
  const long n = runs_max(wc);
  const long to_t3 = kCompToItem + kItemToTake + kTakeToT3;
  // behind every region of both complete phases
  const long behind = pre_comp(wc) + flat_phase_bursts(n, r_end) + to_t3;
  // or behind the final complete phase alone: N_f entries and its E_f <= min(R, n) regions
  const long own = pre_comp(wc) + last_row_phases(n) + kNextAndRow + n +
                   (kRegionSerialize - 1) * std::min(r_end, n) + to_t3;
  return std::max(behind, own);
}
inline long trailer_bound_w(long wc) { return trailer_bound(wc, 2 * runs_max(wc)); }

// Below 80 pixels a cell row can cost the labeler more than the W clocks the input needs for
// it, and the labeler falls behind by at most this many clocks per row: the row bound
// wc + 3n + 29 (ROW, scan and its drain, three phases' drains, NEXT) minus W.
constexpr long kRowFixed = 1 + kScanExtra + kPhaseDrain + kPhaseDrain + kFreeDrain + 1;
inline long lateness_per_row(long wc) {
  const long n = runs_max(wc);
  return std::max(0L, wc + 3 * n + kRowFixed - kCellSize * wc);
}

// ---- The bench: the model at the pins, with the clock of every input beat.
// The device under test: pins, and the cycle model whose output FIFO tells when it is empty
// (the model alone, or the model in lockstep with the Verilated RTL).
class Dut {
 public:
  virtual ~Dut() = default;
  virtual PinTarget& pins() = 0;
  virtual const blinkspot_top& model() const = 0;
  // The first pin mismatch between RTL and model, empty when there is none (or no RTL).
  virtual std::string mismatch() const { return {}; }
};
using DutFactory = std::function<std::unique_ptr<Dut>(const TopParams&)>;

class ModelDut : public Dut {
 public:
  explicit ModelDut(const TopParams& p) : m_(p) {}
  PinTarget& pins() override { return m_; }
  const blinkspot_top& model() const override { return m_.top(); }

 private:
  ModelPinTarget m_;
};

inline std::unique_ptr<Dut> make_model_dut(const TopParams& p) {
  return std::make_unique<ModelDut>(p);
}

// The DUT's pins, with the clock of every input beat, the m_axis_tready-low clocks and the
// output FIFO's emptiness per clock.
class BeatClockTarget : public PinTarget {
 public:
  explicit BeatClockTarget(Dut& dut) : dut_(dut) {}
  TopOutputs outputs() override { return dut_.pins().outputs(); }
  void step(const TopInputs& in) override {
    // s_axis_tready is always 1: a beat is taken in every clock with tvalid
    if (in.rst_n && in.s_axis_tvalid) beat_clock.push_back(clock_);
    ready_low_before.push_back(ready_low_);
    if (!in.m_axis_tready) ++ready_low_;
    out_fifo_empty.push_back(!dut_.model().out_fifo().outputs().nonempty);
    dut_.pins().step(in);
    ++clock_;
  }
  // Clocks with m_axis_tready low in [from, to] (both clocks already stepped).
  std::uint64_t ready_low(std::uint64_t from, std::uint64_t to) const {
    const std::uint64_t end =
        to + 1 < ready_low_before.size() ? ready_low_before[to + 1] : ready_low_;
    return end - ready_low_before[from];
  }
  // The last clock at or before c in which the output FIFO held no word.
  std::uint64_t last_empty(std::uint64_t c) const {
    while (c > 0 && !out_fifo_empty[c]) --c;
    return c;
  }
  std::vector<std::uint64_t> beat_clock;

 private:
  Dut& dut_;
  std::uint64_t clock_ = 0;
  std::uint64_t ready_low_ = 0;
  std::vector<std::uint64_t> ready_low_before;  // per clock: tready-low clocks before it
  std::vector<bool> out_fifo_empty;             // per clock
};

constexpr std::uint8_t kOn = 255;  // far above the default theta_B
constexpr std::uint32_t kControlEnableRecords = 1;

struct PixelFrame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> px;
};

// A flag map (one byte per cell) as pixels: an active cell is 16 bright pixels.
inline PixelFrame from_cells(const cv::Mat& cells) {
  PixelFrame f;
  f.width = cells.cols * kCellSize;
  f.height = cells.rows * kCellSize;
  f.px.assign(static_cast<std::size_t>(f.width) * f.height, 0);
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x)
      if (cells.at<std::uint8_t>(y / kCellSize, x / kCellSize))
        f.px[static_cast<std::size_t>(y) * f.width + x] = kOn;
  return f;
}

// Random pixels: bright with probability p, so cells are partly lit and runs vary.
inline PixelFrame random_pixels(int w, int h, double p, std::mt19937& rng) {
  PixelFrame f;
  f.width = w;
  f.height = h;
  f.px.resize(static_cast<std::size_t>(w) * h);
  std::bernoulli_distribution lit(p);
  for (auto& v : f.px) v = lit(rng) ? kOn : 0;
  return f;
}

struct Worst {
  double region = 0;   // max measured / bound over the regions' last words (k-form)
  double trailer = 0;  // max measured / bound over the trailers (R-form)
  long region_clocks = 0, region_bound = 0;    // the largest region latency (last word), its bound
  long trailer_clocks = 0, trailer_bound = 0;  // the largest trailer latency, its bound
  long regions = 0;
  long frames = 0;
};

// How the input is sent. Back to back: every beat queued at once (frames follow each other
// without a gap). Otherwise each frame waits until the previous record has left (the bound
// below 80 pixels assumes that the frame finds the pipeline idle). tvalid is high with
// in_valid_prob while beats wait; after a line, with pause_prob, the input stops for up to
// pause_max clocks.
// With out_ready_prob < 1 (and stalls) the sink applies backpressure: each word's bound then
// grows by the clocks with m_axis_tready low since the output FIFO was last empty before the
// reference beat.
struct Stim {
  bool back_to_back = true;
  double in_valid_prob = 1.0;
  double pause_prob = 0.0;
  int pause_max = 0;
  double out_ready_prob = 1.0;
  double stall_start_prob = 0.0;
  std::uint32_t stall_max = 0;
};

// Runs the frames (same size) through one model, parses every record and checks each region's
// first and last word and each trailer against the bound.
inline Worst run_and_check(const std::vector<PixelFrame>& frames, const Stim& stim,
                           std::uint64_t seed, const DutFactory& make_dut = make_model_dut) {
  REQUIRE(!frames.empty());
  const int w = frames[0].width, h = frames[0].height;
  // the default build, or the largest one (the rtl engine's) for wider frames
  TopParams p;
  if (w > blinkspot::kDefaultMaxWidth || h > blinkspot::kDefaultMaxHeight) {
    p.max_width = blinkspot::kLargestMaxWidth;
    p.max_height = blinkspot::kLargestMaxHeight;
  }
  const std::unique_ptr<Dut> dut = make_dut(p);
  BeatClockTarget target(*dut);
  TopDriver d(target, seed);
  d.reset();
  d.write(blinkspot::kRegWidth, static_cast<std::uint32_t>(w));
  d.write(blinkspot::kRegHeight, static_cast<std::uint32_t>(h));
  d.write(blinkspot::kRegControl, kControlEnableRecords);
  d.timing.in_valid_prob = stim.in_valid_prob;
  d.timing.out_ready_prob = stim.out_ready_prob;
  d.timing.stall_start_prob = stim.stall_start_prob;
  d.timing.stall_max = stim.stall_max;
  const std::size_t beats_per_frame = static_cast<std::size_t>(w / kPixelsPerBeat) * h;
  const std::uint64_t limit = 64ull * beats_per_frame * frames.size() + 100000;
  std::mt19937 pause_rng(static_cast<std::uint32_t>(seed));
  std::bernoulli_distribution pause(stim.pause_prob);
  std::uniform_int_distribution<int> pause_len(0, stim.pause_max);
  auto records_received = [&] {
    std::size_t n = 0;
    for (const auto& o : d.received) n += o.last ? 1 : 0;
    return n;
  };
  for (std::size_t fi = 0; fi < frames.size(); ++fi) {
    const auto& f = frames[fi];
    REQUIRE(f.width == w);
    REQUIRE(f.height == h);
    if (!stim.back_to_back) REQUIRE(d.run_until([&] { return records_received() == fi; }, limit));
    const auto beats = frame_beats(f.px.data(), w, h);
    const std::size_t wb = static_cast<std::size_t>(w / kPixelsPerBeat);
    for (std::size_t line = 0; line < static_cast<std::size_t>(h); ++line) {
      d.queue_beats(std::vector<blinkspot::model::StreamBeat>(
          beats.begin() + static_cast<std::ptrdiff_t>(line * wb),
          beats.begin() + static_cast<std::ptrdiff_t>((line + 1) * wb)));
      if (pause(pause_rng)) {
        // tvalid low for a while after this line (the driver has no idle beats)
        REQUIRE(d.run_until([&] { return d.beats_pending() == 0; }, limit));
        d.run(static_cast<std::uint64_t>(pause_len(pause_rng)));
      }
    }
  }
  REQUIRE(d.run_until([&] { return d.beats_pending() == 0 && records_received() == frames.size(); },
                      limit));
  REQUIRE(target.beat_clock.size() == beats_per_frame * frames.size());
  // the bubbles and pauses did happen (the input then spans more clocks than beats)
  if (stim.in_valid_prob < 1.0 || stim.pause_prob > 0.0)
    REQUIRE(target.beat_clock.back() - target.beat_clock.front() + 1 > target.beat_clock.size());

  const long wc = w / kCellSize, hc = h / kCellSize, wb = w / kPixelsPerBeat;
  const long lines_per_row = kCellSize;
  // the labeler's lateness at the reference row (0 from 80 pixels on); assumes an idle start
  const long late = lateness_per_row(wc);
  if (late > 0) REQUIRE(!stim.back_to_back);
  Worst worst;
  std::size_t pos = 0;
  const auto& rx = d.received;
  for (std::size_t fi = 0; fi < frames.size(); ++fi) {
    INFO("frame " << fi << " of " << frames.size() << ", " << w << " x " << h);
    const std::size_t beat0 = fi * beats_per_frame;
    // The beat that completes cell row r: the last beat of its 4th line.
    auto row_beat = [&](long r) {
      return target.beat_clock[beat0 + static_cast<std::size_t>((r + 1) * lines_per_row * wb - 1)];
    };
    const std::uint64_t last_beat = target.beat_clock[beat0 + beats_per_frame - 1];
    REQUIRE(rx.at(pos).data == blinkspot::kSyncHeader);
    std::size_t i = pos + blinkspot::kHeaderWords;
    std::map<long, long> per_row;  // regions seen so far per last cell row: k of the next
    long r_end = 0;
    while (rx.at(i).data != blinkspot::kSyncTrailer) {
      const long y1 =
          static_cast<long>(rx.at(i + kRegionWords - 1).data >> blinkspot::kHalfWordBits);
      const long k = per_row[y1]++;
      const bool last_row = y1 == hc - 1;
      // The region is known complete only once row y1 + 1 is scanned; the last row's regions
      // at the frame's end.
      const long ref_row = last_row ? hc - 1 : y1 + 1;
      const std::uint64_t ref = last_row ? last_beat : row_beat(ref_row);
      const long first = static_cast<long>(rx[i].cycle - ref);
      const long last = static_cast<long>(rx[i + kRegionWords - 1].cycle - ref);
      const std::uint64_t empty = target.last_empty(ref);
      const long stall_first = static_cast<long>(target.ready_low(empty, rx[i].cycle));
      const long stall_last =
          static_cast<long>(target.ready_low(empty, rx[i + kRegionWords - 1].cycle));
      const long bk =
          (last_row ? last_region_first(wc, k) : mid_region_first(wc, k)) + ref_row * late;
      const long bw =
          (last_row ? last_region_first_w(wc) : mid_region_first_w(wc)) + ref_row * late;
      INFO("region y1 = " << y1 << ", k = " << k << ": first word " << first
                          << " clocks after its reference beat, bound " << bk << " (any k: " << bw
                          << ")");
      REQUIRE(first <= bk + stall_first);
      REQUIRE(first <= bw + stall_first);
      // the five words leave on consecutive clocks but for the stalls between them
      REQUIRE(last <= first + kRegionWords - 1 + (stall_last - stall_first));
      if (stall_last == stall_first) REQUIRE(last == first + kRegionWords - 1);
      const long bl = bk + kRegionWords - 1 + stall_last;
      worst.region = std::max(worst.region, static_cast<double>(last) / bl);
      if (last > worst.region_clocks) {
        worst.region_clocks = last;
        worst.region_bound = bl;
      }
      if (y1 >= hc - 2) ++r_end;
      ++worst.regions;
      i += kRegionWords;
    }
    const std::size_t t3 = i + kTrailerWords - 1;
    REQUIRE(rx.at(t3).last);
    // flags 0: the record holds every region (nothing dropped or cut short)
    REQUIRE((rx.at(i + 2).data & ((1u << blinkspot::kTrailerFlagsBits) - 1)) == 0);
    const long lat = static_cast<long>(rx[t3].cycle - last_beat);
    const long stall =
        static_cast<long>(target.ready_low(target.last_empty(last_beat), rx[t3].cycle));
    const long bt = trailer_bound(wc, r_end) + (hc - 1) * late + stall;
    const long btw = trailer_bound_w(wc) + (hc - 1) * late + stall;
    INFO("trailer: T3 " << lat << " clocks after the last beat, " << r_end
                        << " regions end in the last two rows, bound " << bt
                        << " (any content: " << btw << ")");
    REQUIRE(lat <= bt);
    REQUIRE(lat <= btw);
    worst.trailer = std::max(worst.trailer, static_cast<double>(lat) / bt);
    if (lat > worst.trailer_clocks) {
      worst.trailer_clocks = lat;
      worst.trailer_bound = bt;
    }
    ++worst.frames;
    pos = t3 + 1;
  }
  REQUIRE(pos == rx.size());
  REQUIRE(dut->mismatch().empty());
  return worst;
}

inline void report(const std::string& what, int w, const Worst& r) {
  std::cout << "| " << what << " | " << w << " | " << r.frames << " | " << r.regions << " | "
            << std::fixed << std::setprecision(3) << r.region << " | " << r.region_clocks << " / "
            << r.region_bound << " | " << r.trailer << " | " << r.trailer_clocks << " / "
            << r.trailer_bound << " |\n";
}

// The table head of report().
inline void report_head(const std::string& what) {
  std::cout << "\n| " << what
            << " | width | frames | regions | worst region ratio | longest region (last word) / "
               "its bound | worst trailer ratio | longest trailer / its bound |\n"
               "|---|---|---|---|---|---|---|---|\n";
}

// Directed patterns of labeler_tb (flag maps in cells) at width w, hc cell rows.
inline std::vector<std::pair<std::string, cv::Mat>> directed(int wc, int hc, std::mt19937& rng) {
  using namespace labeler_tb;
  cv::Mat corners = blank(wc, hc);
  for (int y : {0, hc - 1})
    for (int x : {0, wc - 1}) set(corners, x, y);
  cv::Mat edges = blank(wc, hc);
  for (int x = 1; x + 1 < wc; x += 3) {
    set(edges, x, 0);
    set(edges, x, hc - 1);
  }
  for (int y = 1; y + 1 < hc; y += 3) {
    set(edges, 0, y);
    set(edges, wc - 1, y);
  }
  cv::Mat hstripes = blank(wc, hc);
  for (int y = 0; y < hc; y += 2)
    for (int x = 0; x < wc; ++x) set(hstripes, x, y);
  return {{"all white", cv::Mat::ones(hc, wc, CV_8U)},
          {"checkerboard", checkerboard(wc, hc)},
          {"vertical stripes", vertical_stripes(wc, hc)},
          {"horizontal stripes", hstripes},
          {"combs", combs(wc, hc)},
          {"combs, 3 teeth rows", combs(wc, hc, 3)},
          {"inverted comb", inverted_comb(wc, hc)},
          {"staircases", staircases(wc, hc, 3)},
          {"staircases left", staircases_left(wc, hc, 2)},
          {"spiral", spiral(wc, hc)},
          {"U's", u_shapes(wc, hc)},
          {"nested U's", nested_us(wc, hc)},
          {"rows of nested U's", nested_u_rows(wc, hc)},
          {"bricks", bricks(wc, hc)},
          {"random blobs", random_blobs(wc, hc, wc / 2, 4, 0.05, rng)},
          {"corner cells", corners},
          {"edge cells", edges}};
}

}  // namespace latency_tb
