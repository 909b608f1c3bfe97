// The latency bound of docs/pipeline.md ("Latency bound") on the Verilated RTL: a few of
// test_latency_bound's cases with the RTL and the model in lockstep (every output pin compared
// every clock), so the bound is checked on the RTL's own handshakes, not only through the
// co-simulation's equivalence.
#include <catch2/catch.hpp>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "blinkspot/cosim/lockstep.hpp"
#include "latency_bench.hpp"

using namespace latency_tb;

namespace {

class LockstepDut : public Dut {
 public:
  explicit LockstepDut(const TopParams& p)
      : ls_(p.max_width > blinkspot::kDefaultMaxWidth ? blinkspot::cosim::Build::Max2k
                                                      : blinkspot::cosim::Build::Default) {}
  PinTarget& pins() override { return ls_; }
  const blinkspot_top& model() const override { return ls_.model(); }
  std::string mismatch() const override {
    return ls_.mismatch() ? ls_.mismatch()->describe() : std::string();
  }

 private:
  blinkspot::cosim::Lockstep ls_;
};

std::unique_ptr<Dut> make_lockstep_dut(const TopParams& p) {
  return std::make_unique<LockstepDut>(p);
}

}  // namespace

TEST_CASE(
    "rtl: regions and trailers of the directed patterns, the 512 x 512 checkerboard and random "
    "frames under backpressure leave the Verilated RTL within the documented latency bound") {
  std::mt19937 rng(41);
  report_head("rtl: pattern");
  for (const auto& [w, hc] : std::vector<std::pair<int, int>>{{80, 16}, {512, 16}}) {
    for (const auto& [name, cells] : directed(w / kCellSize, hc, rng)) {
      INFO(name << " at " << w);
      report(name, w, run_and_check({from_cells(cells)}, Stim{}, 1, make_lockstep_dut));
    }
  }
  const int full = blinkspot::kDefaultMaxWidth / kCellSize;
  report("checkerboard 512 x 512", blinkspot::kDefaultMaxWidth,
         run_and_check({from_cells(labeler_tb::checkerboard(full, full))}, Stim{}, 1,
                       make_lockstep_dut));
  const int wide = blinkspot::kLargestMaxWidth / kCellSize;
  report(
      "checkerboard", blinkspot::kLargestMaxWidth,
      run_and_check({from_cells(labeler_tb::checkerboard(wide, 4))}, Stim{}, 1, make_lockstep_dut));
  std::vector<PixelFrame> frames;
  std::uniform_real_distribution<double> density(0.005, 0.15);
  for (int i = 0; i < 4; ++i) frames.push_back(random_pixels(128, 64, density(rng), rng));
  Stim sink;
  sink.in_valid_prob = 0.7;
  sink.pause_prob = 0.05;
  sink.pause_max = 1024;
  sink.out_ready_prob = 0.8;
  sink.stall_start_prob = 0.002;
  sink.stall_max = 200;
  report("random frames, bubbles, pauses, backpressure", 128,
         run_and_check(frames, sink, 2, make_lockstep_dut));
}
