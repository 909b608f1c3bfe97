// Random co-simulation (the CI subset of scripts/regress.sh): 750 random frames in 4 runs.
#include <catch2/catch.hpp>

#include "random_scenario.hpp"

using namespace blinkspot;
using namespace blinkspot::cosim;
using namespace blinkspot::cosim::test;

TEST_CASE(
    "750 random frames with bubbles, backpressure, mid-frame writes and malformed input: "
    "RTL equals model every clock, complete records equal the fast path",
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
  INFO("frames " << st.frames << " records " << st.records << " exact " << st.exact);
  REQUIRE(st.frames == kRuns * kFramesPerRun);
  REQUIRE(st.exact > st.frames / 2);
}
