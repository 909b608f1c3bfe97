// The C++ twin refuses the build parameters that blinkspot_top.v's initial block (and its
// modules' checks) refuse, so that a model run cannot stand for a design that does not exist.
#include <catch2/catch.hpp>
#include <stdexcept>

#include "blinkspot/model/blinkspot_top.hpp"
#include "blinkspot/params.hpp"

using blinkspot::model::blinkspot_top;
using blinkspot::model::TopParams;

namespace {
TopParams with_out_depth(int d) {
  TopParams p;
  p.out_fifo_depth = d;
  return p;
}
}  // namespace

TEST_CASE(
    "the twin accepts OUT_FIFO_DEPTH powers of two in 16..2^19 and refuses the rest, as the RTL") {
  for (int d : {blinkspot::kMinOutFifoDepth, 1024, blinkspot::kLargestOutFifoDepth})
    REQUIRE_NOTHROW(blinkspot_top(with_out_depth(d)));
  for (int d : {4, 8, 15, 24, 1000, 2 * blinkspot::kLargestOutFifoDepth})
    REQUIRE_THROWS_WITH(blinkspot_top(with_out_depth(d)), Catch::Contains("OUT_FIFO_DEPTH"));
}

TEST_CASE("the twin refuses MAX_WIDTH values that are not multiples of 4 in 16..2048") {
  for (int w : {12, 18, 2052}) {
    TopParams p;
    p.max_width = w;
    REQUIRE_THROWS_AS(blinkspot_top(p), std::invalid_argument);
  }
}
