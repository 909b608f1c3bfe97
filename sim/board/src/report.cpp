// report.cpp: summary, CSV and JSON of a board run (report.hpp).
#include "blinkspot/board/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "blinkspot/host/output_file.hpp"

namespace blinkspot::board {
namespace {

constexpr double kPsPerUs = 1e6;
constexpr double kPercentMedian = 0.5;
constexpr double kPercent90 = 0.9;
constexpr double kPercent99 = 0.99;

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const std::size_t i = static_cast<std::size_t>(
      std::min<double>(sorted.size() - 1, std::ceil(q * sorted.size()) - 1));
  return sorted[i];
}

std::string fmt(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
      continue;
    }
    o += c;
  }
  return o;
}

void stats_json(std::ostream& o, const LatencyStats& s) {
  o << "{\"count\": " << s.count << ", \"min_us\": " << fmt(s.min_us)
    << ", \"median_us\": " << fmt(s.median_us) << ", \"p90_us\": " << fmt(s.p90_us)
    << ", \"p99_us\": " << fmt(s.p99_us) << ", \"max_us\": " << fmt(s.max_us)
    << ", \"mean_us\": " << fmt(s.mean_us) << "}";
}

}  // namespace

const char* host_results_name(const BoardResult& r) {
  switch (r.host_results) {
    case BoardResult::HostResults::kPoints:
      return "3d_points";
    case BoardResult::HostResults::kIdentifiedSpots:
      return "identified_spots";
    case BoardResult::HostResults::kRegions:
      break;
  }
  return "regions";
}

std::vector<double> latencies_us(const BoardResult& r, bool points) {
  std::vector<double> v;
  for (const FrameMeasure& m : r.frames) {
    const std::int64_t t = points ? m.points_ps : m.arrival_ps;
    if (m.arrival_ps < 0 || t < 0) continue;
    v.push_back(static_cast<double>(t - m.exposure_end_ps) / kPsPerUs);
  }
  return v;
}

LatencyStats latency_stats(const BoardResult& r, bool points) {
  std::vector<double> v = latencies_us(r, points);
  LatencyStats s;
  s.count = v.size();
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  std::sort(v.begin(), v.end());
  s.min_us = v.front();
  s.max_us = v.back();
  s.median_us = quantile(v, kPercentMedian);
  s.p90_us = quantile(v, kPercent90);
  s.p99_us = quantile(v, kPercent99);
  s.mean_us = sum / static_cast<double>(v.size());
  return s;
}

std::string summary_text(const BoardConfig& cfg, const BoardResult& r,
                         const std::string& input_description) {
  std::ostringstream o;
  const double clk_mhz = 1e6 / r.clock_period_ps;
  o << "board: " << dut_name(cfg.dut) << " DUT, " << input_description << "\n";
  o << "  camera      " << r.width << "x" << r.height << " at " << cfg.fps << " fps, pixel clock "
    << fmt(clk_mhz, 3) << " MHz: " << r.clocks_per_frame << " clocks per frame ("
    << cfg.line_blanking << " per line and " << r.frame_blanking << " of frame blanking), "
    << r.frames.size() << " frames\n";
  o << "  board FIFO  " << cfg.fifo_depth << " words (+ the core's own output FIFO); high-water "
    << r.fifo_high_water << " words; m_axis_tready low " << r.tready_low_clocks << " clocks\n";
  o << "  DMA         " << cfg.dma_mbps << " MB/s, " << cfg.dma_burst_bytes << "-byte bursts, "
    << cfg.dma_latency_us << " us latency: " << r.dma_bursts << " bursts, " << r.dma_bytes
    << " bytes\n";
  o << "  host        " << cfg.stall.describe() << "; compute " << cfg.host_ns_per_frame
    << " ns/frame + " << cfg.host_ns_per_region << " ns/region\n";
  o << "  frames      " << r.frames_exact() << " exact, " << r.frames_with(FrameFate::kTruncated)
    << " truncated, " << r.frames_with(FrameFate::kLost) << " lost, "
    << r.frames_with(FrameFate::kWrong) << " wrong\n";
  o << "  registers   FRAME_COUNT " << r.counters.frame_count << ", RECORD_COUNT "
    << r.counters.record_count << ", DROPPED_RECORDS " << r.counters.dropped_records
    << ", DROPPED_REGIONS " << r.counters.dropped_regions << ", STATUS 0x" << std::hex
    << r.counters.status << std::dec << "\n";
  o << "  host saw    " << r.host_records << " records, " << r.host_gap_frames
    << " frames missing, " << r.host_truncated << " truncated records, " << r.host_dropped_regions
    << " dropped regions, " << r.host_parse_errors << " parse errors\n";
  // What the host library made of them: the figure and its latency count only that.
  const char* what = "regions parsed";
  const char* ready = "regions parsed";
  switch (r.host_results) {
    case BoardResult::HostResults::kPoints:
      what = "3D points";
      ready = "3D points ready";
      break;
    case BoardResult::HostResults::kIdentifiedSpots:
      what = "identified spots (IDs only: no calibration, no 3D points)";
      ready = "IDs ready";
      break;
    case BoardResult::HostResults::kRegions:
      break;
  }
  o << "  host results " << r.host_points << " " << what;
  if (r.host_k_f >= 0)
    o << "; reconstruction with K_f = " << r.host_k_f
      << (r.host_k_f == 0 ? " (causal: results as each frame arrives)" : " frames of delay");
  else
    o << " (no reconstruction: give --calibration, or a scene as INPUT)";
  o << "\n";
  o << "  every loss noticed by the host: " << (r.every_loss_noticed ? "yes" : "NO")
    << " (registers " << (r.counters_consistent ? "agree" : "DISAGREE") << ")\n";
  for (bool points : {false, true}) {
    const LatencyStats s = latency_stats(r, points);
    o << (points ? std::string("  latency to ") + ready + " (us): "
                 : std::string("  latency to record in host (us): "))
      << "median " << fmt(s.median_us, 1) << ", p99 " << fmt(s.p99_us, 1) << ", min "
      << fmt(s.min_us, 1) << ", max " << fmt(s.max_us, 1) << " over " << s.count << " frames\n";
  }
  o << "  one frame period (the thesis's output delay): " << fmt(1e6 / cfg.fps, 1) << " us\n";
  o << "  simulated " << r.clocks_simulated << " clocks in " << fmt(r.wall_seconds, 2) << " s\n";
  if (!r.error.empty()) o << "  ERROR: " << r.error << "\n";
  return o.str();
}

void write_frames_csv(const std::string& path, const BoardResult& r) {
  std::ostringstream f;
  f << "frame,fate,exposure_end_us,sof_us,record_us,points_us,latency_record_us,"
       "latency_points_us,regions_expected,regions_received,flags,dropped_regions,points,"
       "host_noticed\n";
  auto us = [](std::int64_t ps) { return ps < 0 ? std::string() : fmt(ps / kPsPerUs, 4); };
  for (const FrameMeasure& m : r.frames) {
    f << m.index << ',' << fate_name(m.fate) << ',' << us(m.exposure_end_ps) << ',' << us(m.sof_ps)
      << ',' << us(m.arrival_ps) << ',' << us(m.points_ps) << ','
      << (m.arrival_ps < 0 ? std::string() : us(m.arrival_ps - m.exposure_end_ps)) << ','
      << (m.points_ps < 0 ? std::string() : us(m.points_ps - m.exposure_end_ps)) << ','
      << m.regions_expected << ',' << m.regions_received << ',' << m.flags << ','
      << m.dropped_regions << ',' << m.points << ',' << (m.host_noticed ? 1 : 0) << '\n';
  }
  host::write_file(path, f.str());
}

void write_fifo_trace_csv(const std::string& path, const BoardResult& r) {
  // Streamed: the trace can hold millions of changes.
  host::OutputFile f(path);
  f.write("clock,occupancy\n");
  constexpr std::uint64_t kLow32 = 0xFFFFFFFFull;
  for (std::uint64_t e : r.fifo_trace)
    f.printf("%llu,%llu\n", static_cast<unsigned long long>(e >> 32),
             static_cast<unsigned long long>(e & kLow32));
  f.close();
}

void write_json(const std::string& path, const BoardConfig& cfg, const BoardResult& r,
                const std::string& input_description) {
  std::ostringstream o;
  o << "{\n  \"input\": \"" << json_escape(input_description) << "\",\n";
  o << "  \"config\": {\"dut\": \"" << dut_name(cfg.dut) << "\", \"fps\": " << cfg.fps
    << ", \"pixel_clock_mhz\": " << fmt(cfg.pixel_clock_hz / 1e6, 4)
    << ", \"line_blanking\": " << cfg.line_blanking << ", \"exposure_us\": " << cfg.exposure_us
    << ", \"readout_delay_us\": " << cfg.readout_delay_us
    << ", \"fifo_depth_words\": " << cfg.fifo_depth << ", \"dma_mbps\": " << cfg.dma_mbps
    << ", \"dma_burst_bytes\": " << cfg.dma_burst_bytes
    << ", \"dma_latency_us\": " << cfg.dma_latency_us << ", \"stall\": \""
    << json_escape(cfg.stall.describe()) << "\", \"host_ns_per_region\": " << cfg.host_ns_per_region
    << ", \"host_ns_per_frame\": " << cfg.host_ns_per_frame << "},\n";
  o << "  \"timing\": {\"clock_period_ps\": " << r.clock_period_ps
    << ", \"clocks_per_frame\": " << r.clocks_per_frame
    << ", \"frame_blanking\": " << r.frame_blanking << ", \"width\": " << r.width
    << ", \"height\": " << r.height << "},\n";
  o << "  \"frames\": {\"total\": " << r.frames.size() << ", \"exact\": " << r.frames_exact()
    << ", \"truncated\": " << r.frames_with(FrameFate::kTruncated)
    << ", \"lost\": " << r.frames_with(FrameFate::kLost)
    << ", \"wrong\": " << r.frames_with(FrameFate::kWrong) << "},\n";
  o << "  \"registers\": {\"status\": " << r.counters.status
    << ", \"frame_count\": " << r.counters.frame_count
    << ", \"record_count\": " << r.counters.record_count
    << ", \"dropped_records\": " << r.counters.dropped_records
    << ", \"dropped_regions\": " << r.counters.dropped_regions
    << ", \"malformed_count\": " << r.counters.malformed_count
    << ", \"exhausted_count\": " << r.counters.exhausted_count << "},\n";
  o << "  \"host\": {\"records\": " << r.host_records
    << ", \"frames_missing\": " << r.host_gap_frames << ", \"truncated\": " << r.host_truncated
    << ", \"dropped_regions\": " << r.host_dropped_regions
    << ", \"parse_errors\": " << r.host_parse_errors << ", \"points\": " << r.host_points
    << ", \"points_are\": \"" << host_results_name(r) << "\", \"k_f\": " << r.host_k_f
    << ", \"every_loss_noticed\": " << (r.every_loss_noticed ? "true" : "false")
    << ", \"registers_agree\": " << (r.counters_consistent ? "true" : "false") << "},\n";
  o << "  \"fifo\": {\"high_water_words\": " << r.fifo_high_water
    << ", \"tready_low_clocks\": " << r.tready_low_clocks
    << ", \"trace_changes\": " << r.fifo_trace_changes << ", \"trace_hash\": \"" << std::hex
    << r.fifo_trace_hash << std::dec << "\"},\n";
  o << "  \"dma\": {\"bursts\": " << r.dma_bursts << ", \"bytes\": " << r.dma_bytes << "},\n";
  o << "  \"latency_record\": ";
  stats_json(o, latency_stats(r, false));
  o << ",\n  \"latency_points\": ";
  stats_json(o, latency_stats(r, true));
  o << ",\n  \"frame_period_us\": " << fmt(1e6 / cfg.fps) << ",\n";
  o << "  \"simulated_clocks\": " << r.clocks_simulated
    << ", \"wall_seconds\": " << fmt(r.wall_seconds) << ",\n";
  o << "  \"error\": \"" << json_escape(r.error) << "\"\n}\n";
  host::write_file(path, o.str());
}

}  // namespace blinkspot::board
