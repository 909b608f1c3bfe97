// blinkspot board: the SystemC virtual board (sim/board, docs/board.md). Streams INPUT from a
// camera head through the pipeline (Verilated RTL or cycle model) into a board FIFO, a DMA
// engine and the host library, in simulated time, and reports per-frame latency, the FIFO's
// high-water mark and every record lost or truncated (and whether the host noticed).
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.hpp"

#ifdef HAVE_BLINKSPOT_BOARD
#include "blinkspot/board/board.hpp"
#include "blinkspot/board/frame_input.hpp"
#include "blinkspot/board/report.hpp"
#include "blinkspot/host/args.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/host/frame_source.hpp"
#include "blinkspot/params.hpp"
#endif

namespace blinkspot::cli {
namespace {

constexpr const char* kUsage =
    "usage: blinkspot board [--dut rtl|model] [--fps N] [--fifo-depth WORDS] [--dma-mbps N]\n"
    "                       [--stall-us N --stall-every-ms M | --stall-trace FILE]\n"
    "                       [--frames N] [options] INPUT\n"
    "\n"
    "Simulates the FPGA board in SystemC: a camera head streams INPUT 4 pixels per clock into\n"
    "the pipeline, whose records go through a board FIFO and a DMA engine into host memory,\n"
    "where the host library reads them. Prints per-frame latency, the FIFO's high-water mark\n"
    "and every record dropped or truncated, and whether the host noticed each loss.\n"
    "\n"
    "  INPUT               a folder of PGM/PNG images (or one image); a raw recording (with\n"
    "                      --raw); a scene (built-in name, see 'blinkspot scenes', or a\n"
    "                      JSON/YAML scene file) rendered in process; or grid:LXxLY, a\n"
    "                      synthetic grid of LX x LY spots (--size, default 512x512)\n"
    "  --dut D             rtl (Verilated RTL, default) or model (C++ cycle model)\n"
    "  --fps N             camera frame rate (default 2000); blanking fills the period\n"
    "  --fifo-depth WORDS  board FIFO depth in 32-bit words (default 4096), in front of the\n"
    "                      pipeline's own 1024-word output FIFO\n"
    "  --dma-mbps N        DMA bandwidth in 10^6 bytes/s (default 800)\n"
    "  --stall-us N        the host stops servicing the DMA for N us ...\n"
    "  --stall-every-ms M  ... every M ms (both needed; first stall one frame period in)\n"
    "  --stall-phase-us T  start of the first periodic stall (default: one frame period)\n"
    "  --stall-trace FILE  stall windows from FILE: 'START_US LENGTH_US' per line\n"
    "  --frames N          frames to stream (inputs repeat; default: each input once; a scene\n"
    "                      renders N frames)\n"
    "  --raw WxH           INPUT is a raw recording of W x H 8-bit frames\n"
    "  --size WxH          frame size of grid:... inputs (default 512x512)\n"
    "  --burst-bytes N     DMA burst size (default 256)\n"
    "  --dma-latency-us N  DMA write latency to host memory (default 1)\n"
    "  --pixel-clock-mhz N camera pixel clock (default 151.2)\n"
    "  --line-blanking N   clocks of blanking after each line (default 16)\n"
    "  --exposure-us N     exposure time (default 100; reported only)\n"
    "  --readout-delay-us N  end of exposure to the first beat (default 0)\n"
    "  --host-ns-per-region N, --host-ns-per-frame N\n"
    "                      modelled host compute time (default 256 and 0)\n"
    "  --theta-b N, --theta-l N  pipeline thresholds (default 50, 1)\n"
    "  --config FILE       host configuration (docs/interfaces.md 4.5) for reconstruction\n"
    "  --calibration FILE  calibration for 3D points (images and raw inputs; scenes bring\n"
    "                      their own)\n"
    "  --csv FILE          per-frame measurements\n"
    "  --json FILE         summary as JSON\n"
    "  --fifo-trace FILE   board FIFO occupancy at every change (clock,occupancy)\n"
    "  --quiet             no progress\n"
    "  -h, --help          this help\n"
    "\n"
    "Exit status: 0 ok, 1 bad input, I/O or simulation error, 2 bad arguments.\n";

#ifdef HAVE_BLINKSPOT_BOARD
using host::parse_int;
using host::parse_number;
using host::UsageError;

struct Options {
  board::BoardConfig cfg;
  board::InputSpec input;
  bool have_stall_us = false, have_stall_every = false, have_phase = false;
  std::string config_path, calibration_path, csv, json, fifo_trace;
  bool quiet = false;
};

constexpr int kMaxInt = std::numeric_limits<int>::max();
constexpr double kMaxMhz = 2000.0;
constexpr double kMaxFps = 1e6;
constexpr double kMaxUs = 1e9;

// Returns false for --help.
bool parse(const std::vector<std::string>& args, Options& o) {
  const std::vector<std::string> with_value = {"--dut",
                                               "--fps",
                                               "--fifo-depth",
                                               "--dma-mbps",
                                               "--stall-us",
                                               "--stall-every-ms",
                                               "--stall-phase-us",
                                               "--stall-trace",
                                               "--frames",
                                               "--raw",
                                               "--size",
                                               "--burst-bytes",
                                               "--dma-latency-us",
                                               "--pixel-clock-mhz",
                                               "--line-blanking",
                                               "--exposure-us",
                                               "--readout-delay-us",
                                               "--host-ns-per-region",
                                               "--host-ns-per-frame",
                                               "--theta-b",
                                               "--theta-l",
                                               "--config",
                                               "--calibration",
                                               "--csv",
                                               "--json",
                                               "--fifo-trace"};
  // host::Args takes options only: INPUT (an argument that is neither an option nor an
  // option's value) is set aside first.
  host::Args parser("blinkspot board [options] INPUT", "");
  for (const auto& w : with_value) parser.option(w.substr(2), "V", "");
  parser.flag("quiet", "");
  std::vector<std::string> inputs, options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.empty() || a[0] != '-') {
      inputs.push_back(a);
      continue;
    }
    options.push_back(a);
    if (a.rfind("--", 0) != 0 || a.find('=') != std::string::npos) continue;
    bool takes_value = false;
    for (const auto& w : with_value) takes_value |= a == w;
    if (!takes_value || i + 1 >= args.size()) continue;
    // A value that is itself an option: the value is missing (`--csv --quiet`).
    if (host::is_option(args[i + 1])) throw UsageError("option '" + a + "' needs a value");
    options.push_back(args[++i]);
  }
  parser.parse(options);
  if (parser.help_requested()) return false;
  o.quiet = parser.has("quiet");
  for (const std::string& a : with_value) {
    const std::optional<std::string> value = parser.get(a.substr(2));
    if (!value) continue;
    const std::string& v = *value;
    board::BoardConfig& c = o.cfg;
    if (a == "--dut") {
      if (v != "rtl" && v != "model") throw UsageError("--dut '" + v + "' is not rtl or model");
      c.dut = v == "rtl" ? board::DutKind::kRtl : board::DutKind::kModel;
    } else if (a == "--fps") {
      c.fps = parse_number(a, v, std::numeric_limits<double>::min(), kMaxFps);
    } else if (a == "--fifo-depth") {
      c.fifo_depth = parse_int(a, v, 1, kMaxInt);
    } else if (a == "--dma-mbps") {
      c.dma_mbps = parse_number(a, v, std::numeric_limits<double>::min(), kMaxUs);
    } else if (a == "--stall-us") {
      c.stall.stall_us = parse_number(a, v, std::numeric_limits<double>::min(), kMaxUs);
      o.have_stall_us = true;
    } else if (a == "--stall-every-ms") {
      c.stall.every_ms = parse_number(a, v, std::numeric_limits<double>::min(), kMaxUs);
      o.have_stall_every = true;
    } else if (a == "--stall-phase-us") {
      c.stall.phase_us = parse_number(a, v, 0, kMaxUs);
      o.have_phase = true;
    } else if (a == "--stall-trace") {
      if (v.empty()) throw UsageError("--stall-trace needs a file name");
      c.stall.kind = board::StallSpec::Kind::kTrace;
      c.stall.trace_path = v;
    } else if (a == "--frames") {
      c.frames = parse_int(a, v, 1, kMaxInt);
      o.input.frames = c.frames;
    } else if (a == "--raw" || a == "--size") {
      int w = 0, h = 0;
      try {
        host::parse_size(v, w, h);
      } catch (const host::FrameSourceError& e) {
        throw UsageError(a + ": " + e.what());
      }
      // Checked here, before any frame is read or simulated: the run would fail anyway.
      const std::string size_problem = board::frame_size_problem(w, h);
      if (!size_problem.empty()) throw UsageError(a + " " + v + ": " + size_problem);
      if (a == "--raw") {
        o.input.raw = true;
        o.input.raw_width = w;
        o.input.raw_height = h;
      } else {
        o.input.grid_width = w;
        o.input.grid_height = h;
      }
    } else if (a == "--burst-bytes") {
      c.dma_burst_bytes = parse_int(a, v, 1, kMaxInt);
    } else if (a == "--dma-latency-us") {
      c.dma_latency_us = parse_number(a, v, 0, kMaxUs);
    } else if (a == "--pixel-clock-mhz") {
      c.pixel_clock_hz = parse_number(a, v, std::numeric_limits<double>::min(), kMaxMhz) * 1e6;
    } else if (a == "--line-blanking") {
      c.line_blanking = parse_int(a, v, 0, kMaxInt);
    } else if (a == "--exposure-us") {
      c.exposure_us = parse_number(a, v, 0, kMaxUs);
    } else if (a == "--readout-delay-us") {
      c.readout_delay_us = parse_number(a, v, 0, kMaxUs);
    } else if (a == "--host-ns-per-region") {
      c.host_ns_per_region = parse_number(a, v, 0, kMaxUs);
    } else if (a == "--host-ns-per-frame") {
      c.host_ns_per_frame = parse_number(a, v, 0, kMaxUs);
    } else if (a == "--theta-b") {
      c.theta_b = parse_int(a, v, 0, std::numeric_limits<std::uint8_t>::max());
    } else if (a == "--theta-l") {
      c.theta_l = parse_int(a, v, 1, kMaxThetaL);
    } else if (a == "--config") {
      o.config_path = v;
    } else if (a == "--calibration") {
      o.calibration_path = v;
    } else if (a == "--csv") {
      o.csv = v;
    } else if (a == "--json") {
      o.json = v;
    } else if (a == "--fifo-trace") {
      o.fifo_trace = v;
    }
  }
  if (inputs.empty()) throw UsageError("no INPUT given");
  if (inputs.size() > 1) throw UsageError("one INPUT only (a folder holds many frames)");
  o.input.input = inputs.front();
  board::StallSpec& s = o.cfg.stall;
  if (s.kind == board::StallSpec::Kind::kTrace && (o.have_stall_us || o.have_stall_every))
    throw UsageError("--stall-trace excludes --stall-us and --stall-every-ms");
  if (o.have_stall_us != o.have_stall_every)
    throw UsageError(o.have_stall_us ? "--stall-us needs --stall-every-ms"
                                     : "--stall-every-ms needs --stall-us");
  if (o.have_phase && !o.have_stall_us)
    throw UsageError("--stall-phase-us needs --stall-us and --stall-every-ms");
  if (o.have_stall_us) {
    s.kind = board::StallSpec::Kind::kPeriodic;
    if (s.stall_us >= s.every_ms * 1e3)
      throw UsageError("--stall-us must be shorter than the period --stall-every-ms");
  }
  if (o.cfg.dma_burst_bytes % 4 != 0) throw UsageError("--burst-bytes must be a multiple of 4");
  if (o.input.raw && board::is_grid_input(o.input.input))
    throw UsageError("--raw does not apply to grid:... inputs");
  return true;
}

int run_board_cmd(const std::vector<std::string>& args) {
  Options o;
  try {
    if (!parse(args, o)) {
      std::fputs(kUsage, stdout);
      return kExitOk;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blinkspot board: %s\n(see 'blinkspot board --help')\n", e.what());
    return kExitUsage;
  }
  // A missing or bad trace file is bad input (1), not a bad argument.
  if (o.cfg.stall.kind == board::StallSpec::Kind::kTrace) {
    try {
      o.cfg.stall.windows = board::read_stall_trace(o.cfg.stall.trace_path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "blinkspot board: error: %s\n", e.what());
      return kExitFailure;
    }
  }
  try {
    board::validate_settings(o.cfg);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blinkspot board: %s\n(see 'blinkspot board --help')\n", e.what());
    return kExitUsage;
  }
  try {
    board::HostSetup host;
    if (!o.config_path.empty()) {
      // Before the frames: a scene input then keeps the file's tracking (K_f) and output
      // sections; its pattern is always the scene's.
      host.config = host::load_checked_config(o.config_path);  // a bad value: exit 1
      host.config_from_file = true;
      host.reconstruct = true;
    }
    const board::FrameSet set = board::load_frames(o.input, host);
    // The frame rate against the frame size (known now), then the exposure against the
    // period: bad arguments, reported before anything is simulated.
    if (!set.frames.empty()) {
      std::string problem =
          board::frame_rate_problem(o.cfg, set.frames.front().width, set.frames.front().height);
      if (!problem.empty()) {
        char fps[32];
        std::snprintf(fps, sizeof fps, "%g", o.cfg.fps);
        problem = std::string("--fps ") + fps + ": " + problem;
      } else {
        try {
          board::validate(o.cfg);
        } catch (const std::exception& e) {
          problem = e.what();
        }
      }
      if (!problem.empty()) {
        std::fprintf(stderr, "blinkspot board: %s\n(see 'blinkspot board --help')\n",
                     problem.c_str());
        return kExitUsage;
      }
    }
    if (!o.calibration_path.empty()) {
      host.have_calibration = true;
      host.calibration_path = o.calibration_path;
      host.reconstruct = true;
    }
    if (host.reconstruct && !host.have_calibration &&
        (host.config.tracking.column_pitch <= 0 || host.config.tracking.row_order == 0))
      throw std::runtime_error(
          "reconstruction without --calibration needs tracking.column_pitch and "
          "tracking.row_order in --config");
    o.cfg.progress = !o.quiet;
    o.cfg.keep_fifo_trace = !o.fifo_trace.empty();
    const board::BoardResult r = board::run_board(o.cfg, set, host);
    // A run that failed before it simulated anything (a frame size the pipeline does not take,
    // say) has no measurements: its summary would show made-up figures (camera 0x0, pixel
    // clock inf), so only the error is reported. --json still records the error.
    const bool simulated = r.clocks_simulated > 0;
    if (r.error.empty() || simulated)
      std::fputs(board::summary_text(o.cfg, r, set.description).c_str(), stdout);
    if (!o.csv.empty() && (r.error.empty() || simulated)) board::write_frames_csv(o.csv, r);
    if (!o.json.empty()) board::write_json(o.json, o.cfg, r, set.description);
    if (!o.fifo_trace.empty() && (r.error.empty() || simulated))
      board::write_fifo_trace_csv(o.fifo_trace, r);
    if (!r.error.empty()) {
      std::fprintf(stderr, "blinkspot board: error: %s\n", r.error.c_str());
      return kExitFailure;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blinkspot board: error: %s\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}
#else
int run_board_cmd(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    }
  std::fprintf(stderr,
               "blinkspot board: built without the virtual board (needs BLINKSPOT_WITH_RTL=ON "
               "and SystemC, libsystemc-dev)\n");
  return kExitFailure;
}
#endif

}  // namespace

BLINKSPOT_COMMAND(board, "simulate the FPGA board in SystemC: FIFO, DMA, host stalls, latency",
                  run_board_cmd);

}  // namespace blinkspot::cli
