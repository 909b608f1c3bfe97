// probe.hpp: the measurement store the board's modules write into while the simulation runs
// (times in picoseconds of simulated time). Kept apart from the modules so that each module
// only records what it alone can observe: the camera its frames' timing, the FIFO its
// occupancy, the host its records. Assembled into a BoardResult at the end of the run.
#pragma once

#include <cstdint>
#include <vector>

#include "blinkspot/board/board.hpp"

namespace blinkspot::board {

// FNV-1a, 64 bit: a cheap, order-sensitive fingerprint of long traces.
inline constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;
inline constexpr std::uint64_t kFnvPrime = 0x100000001b3ull;
inline void fnv_mix(std::uint64_t& h, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) {
    h ^= (v >> (8 * i)) & 0xFFu;
    h *= kFnvPrime;
  }
}

struct Probe {
  std::vector<FrameMeasure> frames;  // by camera frame number; filled by camera and host
  BoardResult* result = nullptr;     // scalar counters written directly
  bool camera_done = false;
  bool progress = false;  // the camera reports its frames on standard error
};

}  // namespace blinkspot::board
