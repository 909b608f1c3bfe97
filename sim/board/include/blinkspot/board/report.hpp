// report.hpp: the measurements of a board run as a printed summary, a per-frame CSV and a JSON
// document (docs/board.md lists the fields). Latency is from the end of a frame's exposure to
// its record's last byte in host memory, and to the host library's results for it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "blinkspot/board/board.hpp"

namespace blinkspot::board {

struct LatencyStats {
  std::size_t count = 0;
  double min_us = 0, median_us = 0, p90_us = 0, p99_us = 0, max_us = 0, mean_us = 0;
};

// Over the frames whose record arrived; points: to "3D points ready" instead.
LatencyStats latency_stats(const BoardResult& r, bool points);
// Every arrived frame's latency in microseconds, in frame order.
std::vector<double> latencies_us(const BoardResult& r, bool points);

// What BoardResult::host_points counts: "3d_points", "identified_spots" or "regions".
const char* host_results_name(const BoardResult& r);

std::string summary_text(const BoardConfig& cfg, const BoardResult& r,
                         const std::string& input_description);
// Throw std::runtime_error on I/O failure.
void write_frames_csv(const std::string& path, const BoardResult& r);
void write_json(const std::string& path, const BoardConfig& cfg, const BoardResult& r,
                const std::string& input_description);
void write_fifo_trace_csv(const std::string& path, const BoardResult& r);

}  // namespace blinkspot::board
