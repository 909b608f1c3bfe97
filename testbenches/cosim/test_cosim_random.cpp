// Random co-simulation (the CI subset of scripts/regress.sh): 750 random frames in 5 runs, plus
// the frames of the bursts of tiny back-to-back frames the scenario inserts.
#include <catch2/catch.hpp>

#include "random_scenario.hpp"

using namespace blinkspot;
using namespace blinkspot::cosim;
using namespace blinkspot::cosim::test;

TEST_CASE(
    "750 random frames with bubbles, backpressure, mid-frame writes, malformed input and bursts "
    "of tiny frames: RTL equals model every clock, complete records equal the fast path",
    "[cosim][random]") {
  constexpr int kRuns = 5;  // the last one on the build with tiny FIFOs
  constexpr int kFramesPerRun = 150;
  RandomStats st;
  for (int run = 0; run < kRuns; ++run) {
    const std::uint64_t seed = 1000 + static_cast<std::uint64_t>(run);
    const Build b = run == kRuns - 1 ? Build::SmallFifos : Build::Default;
    const ScenarioResult r = run_lockstep("random_" + std::to_string(seed), b, seed,
                                          [&](model::TopDriver& d, Lockstep& ls) {
                                            return random_scenario(d, ls, kFramesPerRun, seed, st);
                                          });
    INFO("seed " << seed << ": " << r.message << " " << r.trace_path);
    REQUIRE(r.ok);
  }
  INFO("frames " << st.frames << " records " << st.records << " exact " << st.exact
                 << " tiny burst frames " << st.tiny_burst_frames << " dropped "
                 << st.tiny_burst_drops);
  REQUIRE(st.frames - st.tiny_burst_frames == kRuns * kFramesPerRun);
  // the bursts did overrun the labeler's descriptor queue (and each burst's records and drops
  // added up to its frames, checked in random_scenario)
  REQUIRE(st.tiny_burst_drops > 0);
  REQUIRE(st.exact > st.frames / 2);
}
