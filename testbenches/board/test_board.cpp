// test_board.cpp: the virtual board end to end (each test runs whole board simulations, each in
// its own child process). A 128 x 128 camera at 8000 fps keeps the runs short; a host stall of
// 500 us against a 64-word board FIFO overflows the board FIFO, then the core's own output FIFO,
// so that the pipeline's documented loss (truncated records, whole records dropped) happens.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "../cli_run.hpp"
#include "blinkspot/board/board.hpp"
#include "blinkspot/board/frame_input.hpp"
#include "blinkspot/board/report.hpp"
#include "blinkspot/host/frame_source.hpp"
#include "blinkspot/params.hpp"

using namespace blinkspot;
using namespace blinkspot::board;

namespace {

constexpr int kSize = 128;
constexpr double kFps = 8000;
constexpr int kFrames = 10;
constexpr int kSmallFifo = 64;
constexpr double kStallUs = 500;
constexpr double kPsPerUs = 1e6;
// Frames from this one on come after the stall and its backlog: they must be exact.
constexpr std::uint32_t kFirstFrameAfterStall = 6;

// Two different frames (256 and 64 spots), alternating.
FrameSet frames() {
  FrameSet s;
  s.frames.push_back(grid_frame(16, 16, kSize, kSize));
  s.frames.push_back(grid_frame(8, 8, kSize, kSize));
  s.description = "test grids";
  return s;
}

BoardConfig lossy(DutKind dut) {
  BoardConfig c;
  c.dut = dut;
  c.fps = kFps;
  c.frames = kFrames;
  c.fifo_depth = kSmallFifo;
  c.stall.kind = StallSpec::Kind::kPeriodic;
  c.stall.stall_us = kStallUs;
  c.stall.every_ms = 100;
  c.keep_words = true;
  c.keep_fifo_trace = true;
  return c;
}

void require_same_frames(const BoardResult& a, const BoardResult& b) {
  REQUIRE(a.frames.size() == b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    INFO("frame " << k);
    const FrameMeasure &x = a.frames[k], &y = b.frames[k];
    REQUIRE(x.sof_ps == y.sof_ps);
    REQUIRE(x.arrival_ps == y.arrival_ps);
    REQUIRE(x.points_ps == y.points_ps);
    REQUIRE(x.fate == y.fate);
    REQUIRE(x.flags == y.flags);
    REQUIRE(x.dropped_regions == y.dropped_regions);
    REQUIRE(x.regions_received == y.regions_received);
  }
}

void require_same_counters(const Counters& a, const Counters& b) {
  REQUIRE(a.status == b.status);
  REQUIRE(a.frame_count == b.frame_count);
  REQUIRE(a.record_count == b.record_count);
  REQUIRE(a.dropped_records == b.dropped_records);
  REQUIRE(a.dropped_regions == b.dropped_regions);
}

// Runs `blinkspot board ARGS`; returns its exit status, its stdout+stderr in `out`.
int run_cli(const std::string& args, std::string& out) {
  return blinkspot::test::run_command(std::string(BLINKSPOT_EXE) + " board", args, out);
}

using blinkspot::test::run_command;
using blinkspot::test::slurp;

}  // namespace

TEST_CASE("rtl_and_model_duts_give_identical_records_and_fifo_traces_under_stalls", "[board]") {
  const FrameSet set = frames();
  const BoardResult rtl = run_board(lossy(DutKind::kRtl), set, HostSetup{});
  const BoardResult model = run_board(lossy(DutKind::kModel), set, HostSetup{});
  INFO(rtl.error << model.error);
  REQUIRE(rtl.error.empty());
  REQUIRE(model.error.empty());
  // The scenario really exercises backpressure and loss.
  REQUIRE(rtl.tready_low_clocks > 0);
  REQUIRE(rtl.frames_exact() < rtl.frames.size());
  REQUIRE(rtl.words.size() == rtl.words_received);
  REQUIRE(rtl.words.size() > 0);
  REQUIRE(rtl.words == model.words);
  REQUIRE(rtl.fifo_trace.size() > 0);
  REQUIRE(rtl.fifo_trace == model.fifo_trace);
  REQUIRE(rtl.fifo_high_water == model.fifo_high_water);
  REQUIRE(rtl.tready_low_clocks == model.tready_low_clocks);
  require_same_counters(rtl.counters, model.counters);
  require_same_frames(rtl, model);
}

TEST_CASE("fifo_too_small_for_stall_loses_as_documented_host_notices_later_frames_exact",
          "[board]") {
  const BoardResult r = run_board(lossy(DutKind::kRtl), frames(), HostSetup{});
  INFO(r.error);
  REQUIRE(r.error.empty());
  const std::uint64_t lost = r.frames_with(FrameFate::kLost);
  const std::uint64_t truncated = r.frames_with(FrameFate::kTruncated);
  REQUIRE(lost + truncated > 0);
  REQUIRE(r.frames_with(FrameFate::kWrong) == 0);
  // Registers (docs/interfaces.md 2.1, 3): whole records dropped counted in DROPPED_RECORDS,
  // dropped entries of the records sent in DROPPED_REGIONS, the sticky STATUS bits set.
  REQUIRE(r.counters.frame_count == kFrames);
  REQUIRE(r.counters.dropped_records == lost);
  REQUIRE(r.counters.record_count == kFrames - lost);
  REQUIRE(r.counters.dropped_regions == r.host_dropped_regions);
  REQUIRE(((r.counters.status >> kStatusRecordDropped) & 1u) == (lost > 0 ? 1u : 0u));
  REQUIRE(((r.counters.status >> kStatusRegionsDropped) & 1u) == (truncated > 0 ? 1u : 0u));
  std::uint64_t dropped_entries = 0;
  for (const FrameMeasure& m : r.frames) {
    INFO("frame " << m.index << " " << fate_name(m.fate));
    if (m.fate == FrameFate::kTruncated) {
      // Flag REGIONS_DROPPED, the entries sent exact (checked against the fast path), the
      // trailer's count accounting for every missing entry.
      REQUIRE(((m.flags >> kFlagRegionsDropped) & 1u) == 1u);
      REQUIRE(m.regions_received + m.dropped_regions == m.regions_expected);
      dropped_entries += m.dropped_regions;
    }
    if (m.fate != FrameFate::kExact) REQUIRE(m.host_noticed);
    if (m.index >= kFirstFrameAfterStall) REQUIRE(m.fate == FrameFate::kExact);
  }
  REQUIRE(dropped_entries == r.counters.dropped_regions);
  // The host saw each lost frame as a frame_index gap and each truncated record by its flags.
  REQUIRE(r.host_gap_frames == lost);
  REQUIRE(r.host_truncated == truncated);
  REQUIRE(r.counters_consistent);
  REQUIRE(r.every_loss_noticed);
}

TEST_CASE("same_inputs_and_settings_give_the_same_traces", "[board]") {
  const FrameSet set = frames();
  const BoardResult a = run_board(lossy(DutKind::kRtl), set, HostSetup{});
  const BoardResult b = run_board(lossy(DutKind::kRtl), set, HostSetup{});
  REQUIRE(a.error.empty());
  REQUIRE(a.fifo_trace_hash == b.fifo_trace_hash);
  REQUIRE(a.fifo_trace == b.fifo_trace);
  REQUIRE(a.words_hash == b.words_hash);
  REQUIRE(a.words == b.words);
  REQUIRE(a.dma_bursts == b.dma_bursts);
  require_same_counters(a.counters, b.counters);
  require_same_frames(a, b);
}

TEST_CASE("stall_trace_file_drives_the_same_stall_as_the_periodic_pattern", "[board]") {
  const FrameSet set = frames();
  BoardConfig periodic = lossy(DutKind::kModel);
  BoardConfig traced = periodic;
  const double period_us = 1e6 / kFps;
  const std::string path = "/tmp/blinkspot_board_test_trace.txt";
  std::ofstream(path) << "# the periodic pattern's first (and only) stall\n"
                      << period_us << " " << kStallUs << "\n";
  traced.stall = StallSpec{};
  traced.stall.kind = StallSpec::Kind::kTrace;
  traced.stall.windows = read_stall_trace(path);
  const BoardResult a = run_board(periodic, set, HostSetup{});
  const BoardResult b = run_board(traced, set, HostSetup{});
  REQUIRE(a.error.empty());
  REQUIRE(b.error.empty());
  REQUIRE(a.tready_low_clocks > 0);
  REQUIRE(a.fifo_trace == b.fifo_trace);
  REQUIRE(a.words == b.words);
  // And without the stall, nothing is lost.
  BoardConfig steady = periodic;
  steady.stall = StallSpec{};
  const BoardResult c = run_board(steady, set, HostSetup{});
  REQUIRE(c.zero_loss());
  REQUIRE(c.fifo_trace != a.fifo_trace);
}

TEST_CASE("steady_host_deep_fifo_zero_loss_and_latency_is_readout_plus_pipeline", "[board]") {
  BoardConfig c;
  c.dut = DutKind::kRtl;
  c.fps = kFps;
  c.frames = 4;
  const BoardResult r = run_board(c, frames(), HostSetup{});
  REQUIRE(r.zero_loss());
  REQUIRE(r.every_loss_noticed);
  REQUIRE(r.tready_low_clocks == 0);
  const double readout_us =
      static_cast<double>(kSize * (kSize / 4 + c.line_blanking)) * r.clock_period_ps / kPsPerUs;
  for (const FrameMeasure& m : r.frames) {
    INFO("frame " << m.index);
    const double rec_us = static_cast<double>(m.arrival_ps - m.exposure_end_ps) / kPsPerUs;
    REQUIRE(rec_us > readout_us);
    // Pipeline drain (a few hundred clocks), one DMA burst and its 1 us latency.
    REQUIRE(rec_us < readout_us + 10.0);
    // An idle host starts on the record at once and needs 256 ns per region.
    const double compute_ns = static_cast<double>(m.points_ps - m.arrival_ps) / 1e3;
    REQUIRE(compute_ns == Approx(c.host_ns_per_region * m.regions_received).margin(1.0));
  }
}

TEST_CASE("dma_bandwidth_bounds_the_record_arrival", "[board]") {
  BoardConfig c;
  c.dut = DutKind::kModel;
  c.fps = 500;
  c.frames = 2;
  c.dma_mbps = 20;  // 1288 words = 5152 bytes take 257.6 us
  const BoardResult r = run_board(c, frames(), HostSetup{});
  REQUIRE(r.zero_loss());
  const FrameMeasure& m = r.frames[0];
  const double bytes = static_cast<double>(4 * (8 + 5 * m.regions_expected));
  const double wire_us = bytes / c.dma_mbps;
  REQUIRE(static_cast<double>(m.arrival_ps - m.sof_ps) / kPsPerUs >= wire_us);
}

TEST_CASE("scene_input_runs_the_host_reconstruction_to_3d_points", "[board]") {
  InputSpec in;
  in.input = "cuboid";
  in.frames = 14;
  HostSetup host;
  const FrameSet set = load_frames(in, host);
  REQUIRE(host.reconstruct);
  REQUIRE(host.have_calibration);
  BoardConfig c;
  c.dut = DutKind::kRtl;
  const BoardResult r = run_board(c, set, host);
  INFO(r.error);
  REQUIRE(r.zero_loss());
  REQUIRE(r.host_points > 0);
  for (const FrameMeasure& m : r.frames) REQUIRE(m.points_ps >= m.arrival_ps);
  std::remove(host.calibration_path.c_str());
}

TEST_CASE("board_command_rejects_bad_arguments_with_clear_errors", "[board]") {
  std::string out;
  REQUIRE(run_cli("--help", out) == 0);
  REQUIRE_THAT(out, Catch::Contains("--stall-every-ms") && Catch::Contains("--fifo-depth"));
  REQUIRE(run_cli("--stall-us 100 grid:16x16", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("--stall-us needs --stall-every-ms"));
  REQUIRE(run_cli("--stall-every-ms 1 grid:16x16", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("--stall-every-ms needs --stall-us"));
  REQUIRE(run_cli("--stall-us 10 --stall-every-ms 1 --stall-trace x grid:16x16", out) == 2);
  REQUIRE(run_cli("--fifo-depth 0 grid:16x16", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("--fifo-depth"));
  REQUIRE(run_cli("--dut vhdl grid:16x16", out) == 2);
  REQUIRE(run_cli("--fps 2000", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("no INPUT"));
  REQUIRE(run_cli("--frobnicate grid:16x16", out) == 2);
  REQUIRE(run_cli("--stall-us 2000 --stall-every-ms 1 grid:16x16", out) == 2);
  REQUIRE(run_cli("/nonexistent/frames", out) == 1);
  REQUIRE_THAT(out, Catch::Contains("/nonexistent/frames"));
  REQUIRE(run_cli("--stall-trace /nonexistent/trace grid:16x16", out) == 1);
  REQUIRE_THAT(out, Catch::Contains("/nonexistent/trace"));
  REQUIRE(run_cli("--fps 4000 grid:16x16", out) == 2);  // a bad argument for the frame size
  REQUIRE_THAT(out, Catch::Contains("frame rate must be at most"));
}

TEST_CASE("board_command_an_unreachable_fps_is_a_usage_error_naming_the_highest_rate", "[board]") {
  std::string out;
  // Beyond one frame period of exposure too: the frame rate is the message that helps.
  REQUIRE(run_cli("--fps 1000000 --frames 1 grid:4x4", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("the frame rate must be at most") &&
                        Catch::Contains("--fps 1e+06") && !Catch::Contains("exposure"));
  REQUIRE(run_cli("--fps 3000 --frames 1 grid:4x4", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("the frame rate must be at most"));
  // A reachable rate with too long an exposure: still a usage error, about the exposure.
  REQUIRE(run_cli("--size 128x128 --fps 8000 --exposure-us 200 --frames 1 grid:4x4", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("exposure"));
}

TEST_CASE("board_command_parses_with_args_a_missing_value_and_name_equals_value", "[board]") {
  std::string out;
  REQUIRE(run_cli("--csv --quiet grid:4x4", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("'--csv' needs a value"));
  REQUIRE(run_cli("--dut=model --size=128x128 --fps=8000 --frames=1 --quiet grid:4x4", out) == 0);
  REQUIRE_THAT(out, Catch::Contains("1 exact"));
}

TEST_CASE("board_command_summary_says_what_the_host_counted", "[board]") {
  std::string out;
  // No reconstruction: regions, not points.
  REQUIRE(run_cli("--dut model --size 128x128 --fps 8000 --frames 1 --quiet grid:4x4", out) == 0);
  REQUIRE_THAT(out, Catch::Contains("host results 16 regions parsed") &&
                        Catch::Contains("latency to regions parsed") &&
                        !Catch::Contains("3D points"));
  // A scene: 3D points, with the causal K_f the board uses.
  REQUIRE(run_cli("--dut model --frames 2 --quiet cuboid", out) == 0);
  REQUIRE_THAT(out, Catch::Contains("3D points; reconstruction with K_f = 0") &&
                        Catch::Contains("latency to 3D points ready"));
}

TEST_CASE("board_command_names_frame_size_limits_and_the_real_fps_range", "[board]") {
  std::string out;
  REQUIRE(run_cli("--raw 4100x4 /nonexistent.raw", out) == 2);
  REQUIRE_THAT(
      out, Catch::Contains("frame size 4100x4 is not taken") && Catch::Contains("16x4 .. 512x512"));
  REQUIRE_THAT(out, !Catch::Contains("pixel clock"));
  REQUIRE(run_cli("--size 4100x4 grid:2x2", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("frame size 4100x4") && !Catch::Contains("does not fit"));
  REQUIRE(run_cli("--size 18x4 grid:2x2", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("multiples of 4"));
  REQUIRE(run_cli("--dut model --size 16x4 grid:1x1", out) == 1);
  REQUIRE_THAT(out, Catch::Contains("too small for a grid") && !Catch::Contains("512x0"));
  REQUIRE(run_cli("--fps 0 grid:2x2", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("above 0 and at most 1e+06") && !Catch::Contains("0.000000"));
}

TEST_CASE("board_command_prints_no_summary_when_the_run_failed", "[board]") {
  const std::string img = "/tmp/blinkspot_board_wide_" + std::to_string(::getpid()) + ".pgm";
  {
    std::ofstream o(img, std::ios::binary);
    o << "P5\n1000 8\n255\n" << std::string(8000, '\0');
  }
  std::string out;
  REQUIRE(run_cli("--dut model --quiet " + img, out) == 1);
  REQUIRE_THAT(out, Catch::Contains("frame size 1000x8 is not taken"));
  REQUIRE_THAT(out, !Catch::Contains("camera ") && !Catch::Contains("pixel clock"));
  std::remove(img.c_str());
}

TEST_CASE("board_command_writes_summary_csv_and_json", "[board]") {
  const std::string csv = "/tmp/blinkspot_board_cmd.csv", json = "/tmp/blinkspot_board_cmd.json";
  std::string out;
  REQUIRE(run_cli("--dut model --size 128x128 --fps 8000 --frames 3 --quiet --csv " + csv +
                      " --json " + json + " grid:16x16",
                  out) == 0);
  REQUIRE_THAT(out, Catch::Contains("3 exact, 0 truncated, 0 lost"));
  REQUIRE_THAT(out, Catch::Contains("every loss noticed by the host: yes"));
  const std::string c = slurp(csv);
  REQUIRE_THAT(c, Catch::StartsWith("frame,fate,exposure_end_us"));
  REQUIRE(std::count(c.begin(), c.end(), '\n') == 4);
  REQUIRE_THAT(slurp(json), Catch::Contains("\"every_loss_noticed\": true"));
  std::remove(csv.c_str());
  std::remove(json.c_str());
}

TEST_CASE("board_command_streams_image_folders_and_raw_recordings", "[board]") {
  const std::string dir = "/tmp/blinkspot_board_frames_" + std::to_string(::getpid());
  REQUIRE(std::system(("mkdir -p " + dir).c_str()) == 0);
  const FrameSet set = frames();
  std::ofstream raw(dir + ".raw", std::ios::binary);
  for (std::size_t k = 0; k < set.frames.size(); ++k) {
    host::write_image(dir + "/frame_" + std::to_string(k) + ".pgm", set.frames[k]);
    raw.write(reinterpret_cast<const char*>(set.frames[k].pixels.data()),
              static_cast<std::streamsize>(set.frames[k].pixels.size()));
  }
  raw.close();
  std::string out;
  REQUIRE(run_cli("--dut model --fps 8000 --quiet " + dir, out) == 0);
  REQUIRE_THAT(out, Catch::Contains("2 exact, 0 truncated, 0 lost"));
  REQUIRE(run_cli("--dut rtl --fps 8000 --frames 4 --quiet --raw 128x128 " + dir + ".raw", out) ==
          0);
  REQUIRE_THAT(out, Catch::Contains("4 exact, 0 truncated, 0 lost"));
  // A raw file that is not a whole number of frames is bad input.
  REQUIRE(run_cli("--quiet --raw 128x120 " + dir + ".raw", out) == 1);
  REQUIRE(std::system(("rm -rf " + dir + " " + dir + ".raw").c_str()) == 0);
}

TEST_CASE("board_study_rejects_bad_arguments_and_unreachable_rates_before_simulating", "[board]") {
  std::string out;
  const std::string study = BOARD_STUDY_EXE;
  const std::string dir = "/tmp/board_study_args_" + std::to_string(::getpid());
  REQUIRE(run_command(study, "--help", out) == 0);
  REQUIRE_THAT(out, Catch::Contains("--pixel-clock-mhz") && Catch::Contains("--fps"));
  REQUIRE(run_command(study, "--quick", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("OUTDIR is missing"));
  REQUIRE(run_command(study, dir + " --jobs abc", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("--jobs 'abc'"));
  REQUIRE(run_command(study, dir + " --dut vhdl", out) == 2);
  REQUIRE(run_command(study, dir + " --fps 500,x", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("--fps 'x'"));
  // 2000 fps needs 73,728 clocks per 512 x 512 frame with 16 clocks of line blanking; 128 MHz
  // gives 64,000 per period: refused at once, naming the highest rate (rounded down).
  REQUIRE(run_command(study, dir + " --pixel-clock-mhz 128", out) == 2);
  REQUIRE_THAT(out, Catch::Contains("at 128 MHz") &&
                        Catch::Contains("the frame rate must be at most 1736.11 fps"));
  REQUIRE(run_command(study, "/proc/no_such_dir/study --quick", out) == 1);
  REQUIRE_THAT(out, Catch::Contains("/proc/no_such_dir/study"));
  std::system(("rm -rf '" + dir + "'").c_str());
}
