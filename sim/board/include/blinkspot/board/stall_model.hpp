// stall_model.hpp: when the host does not run. A steady reader never stalls; a periodic one
// stops for N us every M ms (an OS that does not service the DMA); a trace-driven one follows a
// file of stall windows. While the host is stalled the DMA engine starts no burst and the host
// consumer computes nothing (docs/board.md). Times are picoseconds from the camera's first beat.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace blinkspot::board {

struct StallWindow {
  std::int64_t start_ps = 0;
  std::int64_t end_ps = 0;  // exclusive
};

struct StallSpec {
  enum class Kind { kSteady, kPeriodic, kTrace } kind = Kind::kSteady;
  double stall_us = 0;               // periodic: length of each stall
  double every_ms = 0;               // periodic: period
  double phase_us = -1;              // periodic: start of the first stall; < 0: one frame period
  std::string trace_path;            // trace: the file the windows came from (for reports)
  std::vector<StallWindow> windows;  // trace: sorted, disjoint
  std::string describe() const;
};

// Reads a stall trace: one window per line, "START_US LENGTH_US" (start from the camera's first
// beat), '#' comments and blank lines allowed, starts increasing, windows disjoint. Throws
// std::runtime_error naming the file and line.
std::vector<StallWindow> read_stall_trace(const std::string& path);

class StallModel {
 public:
  // frame_period_ps: for the default phase of periodic stalls.
  StallModel(const StallSpec& spec, std::int64_t frame_period_ps);
  // The first time >= t at which the host runs.
  std::int64_t run_time(std::int64_t t) const;
  // When `work_ps` of host time started at t ends, stalls excluded.
  std::int64_t finish_time(std::int64_t t, std::int64_t work_ps) const;
  // Total stalled time in [0, t).
  std::int64_t stalled_before(std::int64_t t) const;

 private:
  // The first window that ends after t (windows_ for traces, computed for periodic stalls).
  bool window_after(std::int64_t t, StallWindow& w) const;

  StallSpec::Kind kind_;
  std::int64_t period_ = 0;
  std::int64_t length_ = 0;
  std::int64_t phase_ = 0;
  std::vector<StallWindow> windows_;
};

}  // namespace blinkspot::board
