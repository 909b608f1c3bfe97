// targets: the Verilated builds of blinkspot_top, as PinTargets, without Verilator headers.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "blinkspot/model/top_driver.hpp"

namespace blinkspot::cosim {

// A Verilated build that can also dump an FST trace of a window of clocks.
class TraceableTarget : public model::PinTarget {
 public:
  virtual void open_trace(const std::string& path, std::uint64_t from, std::uint64_t to) = 0;
  virtual void close_trace() = 0;
};

// The builds and their blinkspot_top parameters.
enum class Build {
  Default,      // MAX 512 x 512, MAX_LABELS 2048, OUT_FIFO_DEPTH 1024
  SmallLabels,  // MAX 512 x 512, MAX_LABELS kSmallMaxLabels (label exhaustion tests)
  Max2k,        // MAX 2048 x 2048, MAX_LABELS 2048 (the rtl engine)
  SmallFifos,   // MAX 512 x 512, OUT_FIFO_DEPTH kSmallOutFifo, ITEM_FIFO_DEPTH kSmallItemFifo
};
inline constexpr int kSmallMaxLabels = 8;
inline constexpr int kSmallOutFifo = 16;
inline constexpr int kSmallItemFifo = 4;

model::TopParams build_params(Build b);
std::unique_ptr<TraceableTarget> make_rtl_target(Build b);

// A factory of RTL targets, so that a harness can run with another Verilated build (coverage).
using RtlFactory = std::unique_ptr<TraceableTarget> (*)(Build);

}  // namespace blinkspot::cosim
