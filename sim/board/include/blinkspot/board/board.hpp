// board.hpp: the public face of the virtual board (docs/board.md). A BoardConfig says what is on
// the board and how the host behaves; run_board() elaborates the SystemC model, simulates the
// frames and returns the measurements. SystemC allows one simulation per process, so every run
// happens in a forked child process; callers may run any number of boards one after another.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "blinkspot/board/defaults.hpp"
#include "blinkspot/board/stall_model.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/host/frame_source.hpp"

namespace blinkspot::board {

enum class DutKind { kRtl, kModel };
const char* dut_name(DutKind k);

struct BoardConfig {
  DutKind dut = DutKind::kRtl;
  // Camera head.
  double pixel_clock_hz = defaults::kPixelClockHz;
  double fps = defaults::kFps;
  int line_blanking = defaults::kLineBlankingClocks;
  double exposure_us = defaults::kExposureUs;
  double readout_delay_us = defaults::kReadoutDelayUs;
  int frames = 0;  // frames the camera streams (inputs repeat); 0: one pass over the inputs
  // Pipeline registers.
  int theta_b = 50;
  int theta_l = 1;
  // Board FIFO and DMA engine.
  int fifo_depth = defaults::kFifoDepthWords;
  double dma_mbps = defaults::kDmaMBps;
  int dma_burst_bytes = defaults::kDmaBurstBytes;
  double dma_latency_us = defaults::kDmaLatencyUs;
  // Host.
  StallSpec stall;
  double host_ns_per_region = defaults::kHostNsPerRegion;
  double host_ns_per_frame = defaults::kHostNsPerFrame;
  double drain_timeout_ms = defaults::kDrainTimeoutMs;
  // Measurement detail (costs memory on long runs).
  bool keep_words = false;       // keep every record word that lands in host memory
  bool keep_fifo_trace = false;  // keep the board FIFO occupancy trace (not only its hash)
  bool progress = false;         // report streamed frames on standard error
};

// Checks every field; throws std::invalid_argument naming the first bad one.
void validate(const BoardConfig& c);
// validate() but for the exposure against the frame period: a frame rate the camera cannot
// reach for the frame size (frame_rate_problem) is the better message, and needs the size.
void validate_settings(const BoardConfig& c);
// Why the camera cannot stream width x height frames at c.fps ("... the frame rate must be at
// most N fps"), or "" when it can.
std::string frame_rate_problem(const BoardConfig& c, int width, int height);

// Why the board's pipeline build cannot take width x height frames ("frame size 4100x4 is not
// taken by the board's pipeline build (multiples of 4, 16x4 .. 512x512)"), or "" when it can.
std::string frame_size_problem(int width, int height);

// What the host library does with the records besides parsing them.
struct HostSetup {
  bool reconstruct = false;  // run host::Reconstructor (needs config + calibration or IDs-only)
  host::HostConfig config;
  // `config` came from a file (board --config): a scene input keeps its tracking.k_f instead
  // of the board's causal K_f = 0 (docs/board.md "Host").
  bool config_from_file = false;
  bool have_calibration = false;
  std::string calibration_path;
};

// The frames the camera streams, all of one size.
struct FrameSet {
  std::vector<host::Frame> frames;
  std::string description;
};

// How one camera frame fared.
enum class FrameFate : std::uint8_t {
  kExact,      // its record arrived complete and equal to the fast path's
  kTruncated,  // its record arrived with a trailer flag; its entries exact
  kLost,       // no record arrived (dropped whole)
  kWrong,      // a record arrived that differs from the fast path's in a way no flag explains
};
const char* fate_name(FrameFate f);

struct FrameMeasure {
  std::uint32_t index = 0;
  std::int64_t exposure_end_ps = 0;  // end of exposure
  std::int64_t sof_ps = 0;           // first beat on s_axis
  std::int64_t arrival_ps = -1;      // the record's last byte visible in host memory; -1: lost
  std::int64_t points_ps = -1;       // the host library's results for it ready
  std::uint32_t regions_expected = 0;
  std::uint32_t regions_received = 0;
  std::uint16_t flags = 0;
  std::uint16_t dropped_regions = 0;
  std::uint32_t points = 0;  // what BoardResult::host_results says: 3D points, IDs or regions
  FrameFate fate = FrameFate::kLost;
  bool host_noticed = false;  // for a lost or truncated frame: the host flagged it
};

// The pipeline's status registers as the host driver read them at the end of the run.
struct Counters {
  std::uint32_t status = 0;
  std::uint32_t frame_count = 0;
  std::uint32_t malformed_count = 0;
  std::uint32_t dropped_records = 0;
  std::uint32_t exhausted_count = 0;
  std::uint32_t dropped_regions = 0;
  std::uint32_t record_count = 0;
};

struct BoardResult {
  // Timing actually simulated.
  double clock_period_ps = 0;
  std::uint64_t clocks_per_frame = 0;
  std::uint64_t frame_blanking = 0;
  std::uint64_t clocks_simulated = 0;
  double wall_seconds = 0;
  int width = 0;
  int height = 0;
  std::vector<FrameMeasure> frames;
  Counters counters;
  // Board FIFO.
  std::uint32_t fifo_high_water = 0;
  std::uint64_t fifo_trace_hash = 0;  // FNV-1a over (clock, occupancy) at every change
  std::uint64_t fifo_trace_changes = 0;
  std::vector<std::uint64_t> fifo_trace;  // (clock << 32 | occupancy), keep_fifo_trace only
  std::uint64_t tready_low_clocks = 0;    // clocks the board FIFO held m_axis_tready low
  // DMA.
  std::uint64_t dma_bursts = 0;
  std::uint64_t dma_bytes = 0;
  // Host.
  std::uint64_t words_hash = 0;  // FNV-1a over every record word in host memory, in order
  std::uint64_t words_received = 0;
  std::vector<std::uint32_t> words;  // keep_words only
  std::uint64_t host_records = 0;
  std::uint64_t host_gap_frames = 0;       // frames the host saw missing (frame_index gaps)
  std::uint64_t host_truncated = 0;        // records with a trailer flag
  std::uint64_t host_dropped_regions = 0;  // sum of the trailers' dropped_regions
  std::uint64_t host_parse_errors = 0;     // CRC / framing errors of the record reader
  std::uint64_t host_points = 0;           // summed FrameMeasure::points: see host_results
  // What the host library produced, and so what `points` counts: regions parsed (no
  // reconstruction), identified spots (reconstruction without a calibration: IDs only) or 3D
  // points (with a calibration). Set by run_board() from the HostSetup.
  enum class HostResults : std::uint8_t { kRegions, kIdentifiedSpots, kPoints };
  HostResults host_results = HostResults::kRegions;
  int host_k_f = -1;  // the reconstructor's K_f (tracking.k_f); -1: no reconstruction
  bool counters_consistent = false;  // the registers agree with what the host saw
  bool every_loss_noticed = false;   // every lost or truncated frame was flagged by the host
  // Derived.
  std::uint64_t frames_exact() const;
  std::uint64_t frames_with(FrameFate f) const;
  bool zero_loss() const;
  std::string error;  // non-empty: the run failed (the message says why)
};

// Runs one board in a child process. Throws std::runtime_error if the child dies.
BoardResult run_board(const BoardConfig& cfg, const FrameSet& frames, const HostSetup& host);
// The same in this process; at most once per process (SystemC's rule). For tools that need it.
BoardResult run_board_here(const BoardConfig& cfg, const FrameSet& frames, const HostSetup& host);

}  // namespace blinkspot::board
