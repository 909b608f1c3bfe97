// The documented latency bound of early emission (docs/pipeline.md, "Latency bound"): every
// region's words and every trailer leave m_axis within the derived number of clocks of their
// reference input beat, on the cycle model (cycle-exact with the RTL by co-simulation; a few of
// these cases also run on the RTL, testbenches/cosim/test_latency_bound_rtl.cpp), with
// m_axis_tready held 1 or with the stalls added. The bench is latency_bench.hpp.
#include <catch2/catch.hpp>
#include <random>
#include <string>
#include <vector>

#include "latency_bench.hpp"

using namespace latency_tb;

TEST_CASE(
    "every region and trailer of the directed patterns leaves m_axis within the documented "
    "latency bound at widths 80 to 2048 (worst ratios printed)") {
  std::mt19937 rng(31);
  report_head("pattern");
  // hc cell rows per width: enough rows for the mid-frame case, few at 2048 (runtime)
  for (const auto& [w, hc] :
       std::vector<std::pair<int, int>>{{80, 24}, {128, 32}, {512, 32}, {2048, 8}}) {
    for (const auto& [name, cells] : directed(w / kCellSize, hc, rng)) {
      INFO(name << " at " << w);
      report(name, w, run_and_check({from_cells(cells)}, Stim{}, 1));
    }
  }
  // The largest record of the default build: 8192 regions, 40,968 words.
  const int full = blinkspot::kDefaultMaxWidth / kCellSize;
  report("checkerboard 512 x 512", blinkspot::kDefaultMaxWidth,
         run_and_check({from_cells(labeler_tb::checkerboard(full, full))}, Stim{}, 1));
  // The figures docs/pipeline.md quotes for whole frames: all black (the trailer alone) at 64 x 64
  // and 512 x 512, one all-white region at 512 x 512.
  // (64 pixels are below the envelope of back-to-back frames: a frame that finds the pipeline idle)
  const int small = 64 / kCellSize;
  Stim idle;
  idle.back_to_back = false;
  report("all black 64 x 64", 64,
         run_and_check({from_cells(labeler_tb::blank(small, small))}, idle, 1));
  report("all black 512 x 512", blinkspot::kDefaultMaxWidth,
         run_and_check({from_cells(labeler_tb::blank(full, full))}, Stim{}, 1));
  cv::Mat white = labeler_tb::blank(full, full);
  white.setTo(1);
  report("all white 512 x 512", blinkspot::kDefaultMaxWidth,
         run_and_check({from_cells(white)}, Stim{}, 1));
}

TEST_CASE(
    "regions and trailers of random frames back to back, with and without input bubbles and "
    "output backpressure, stay within the documented latency bound (plus the stalls) at widths 80 "
    "to 2048") {
  std::mt19937 rng(32);
  report_head("random frames");
  struct Case {
    int w, h, frames;
  };
  for (const Case c : {Case{80, 64, 12}, Case{128, 96, 8}, Case{512, 64, 4}, Case{2048, 16, 2}}) {
    std::vector<PixelFrame> frames;
    std::uniform_real_distribution<double> density(0.005, 0.15);
    for (int i = 0; i < c.frames; ++i) frames.push_back(random_pixels(c.w, c.h, density(rng), rng));
    report("gapless, back to back", c.w, run_and_check(frames, Stim{}, 2));
    Stim bubbly;
    bubbly.in_valid_prob = 0.7;
    bubbly.pause_prob = 0.05;
    bubbly.pause_max = 8 * c.w;
    report("tvalid 70 %, pauses, back to back", c.w, run_and_check(frames, bubbly, 3));
    Stim sink = bubbly;
    sink.out_ready_prob = 0.8;
    sink.stall_start_prob = 0.002;
    sink.stall_max = 200;
    report("tvalid 70 %, pauses, tready 80 % and stalls", c.w, run_and_check(frames, sink, 4));
  }
}

TEST_CASE(
    "below 80 pixels, regions and trailers of frames that start on an idle pipeline stay within "
    "the bound plus the labeler's lateness per row (directed and random frames, 16 to 76 wide)") {
  std::mt19937 rng(33);
  report_head("narrow frames");
  Stim idle;
  idle.back_to_back = false;
  // 32 cell rows: the lateness stays far below what the default cell FIFO (256 cells) absorbs
  const int hc = 32;
  for (const int w : {16, 32, 48, 64, 76}) {
    for (const auto& [name, cells] : directed(w / kCellSize, hc, rng)) {
      INFO(name << " at " << w);
      report(name, w, run_and_check({from_cells(cells)}, idle, 4));
    }
    std::vector<PixelFrame> frames;
    std::uniform_real_distribution<double> density(0.005, 0.2);
    for (int i = 0; i < 8; ++i)
      frames.push_back(random_pixels(w, hc * kCellSize, density(rng), rng));
    report("random frames", w, run_and_check(frames, idle, 5));
  }
}
