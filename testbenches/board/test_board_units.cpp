// test_board_units.cpp: the board's pure parts without a simulation: the host stall model
// (periodic windows, traces and their file errors, compute time across stalls), the camera's
// blanking for a frame rate, the synthetic grid, and that SystemC is compiled as C++17.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <string>
#include <systemc>

#include "blinkspot/board/board.hpp"
#include "blinkspot/board/frame_input.hpp"
#include "blinkspot/board/frame_timing.hpp"
#include "blinkspot/board/stall_model.hpp"
#include "blinkspot/fast_path.hpp"

using namespace blinkspot;
using namespace blinkspot::board;

namespace {
constexpr std::int64_t kUs = 1000000;  // ps
constexpr std::int64_t kMs = 1000 * kUs;

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/blinkspot_board_test_" + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("systemc_is_compiled_as_cplusplus17", "[board]") {
  STATIC_REQUIRE(__cplusplus == 201703L);
  STATIC_REQUIRE(SC_CPLUSPLUS == 201703L);
  // Linking at all proves the library's API version matches: sc_api_version_2_3_4_cxx201703L.
  REQUIRE(std::string(sc_core::sc_release()).rfind("2.3.4", 0) == 0);
}

TEST_CASE("periodic_stalls_repeat_and_block_host_compute", "[board]") {
  StallSpec s;
  s.kind = StallSpec::Kind::kPeriodic;
  s.stall_us = 100;
  s.every_ms = 1;
  s.phase_us = 500;
  const StallModel m(s, 0);
  REQUIRE(m.run_time(0) == 0);
  REQUIRE(m.run_time(500 * kUs) == 600 * kUs);
  REQUIRE(m.run_time(599 * kUs) == 600 * kUs);
  REQUIRE(m.run_time(600 * kUs) == 600 * kUs);
  REQUIRE(m.run_time(1550 * kUs) == 1600 * kUs);
  // 450 us of work from t = 100 us: runs 400 us, sleeps 100 us, runs 50 us.
  REQUIRE(m.finish_time(100 * kUs, 450 * kUs) == 650 * kUs);
  REQUIRE(m.stalled_before(3 * kMs) == 300 * kUs);
}

TEST_CASE("default_stall_phase_is_one_frame_period", "[board]") {
  StallSpec s;
  s.kind = StallSpec::Kind::kPeriodic;
  s.stall_us = 10;
  s.every_ms = 2;
  const StallModel m(s, 500 * kUs);
  REQUIRE(m.run_time(499 * kUs) == 499 * kUs);
  REQUIRE(m.run_time(500 * kUs) == 510 * kUs);
}

TEST_CASE("stall_trace_file_is_read_and_bad_lines_are_named", "[board]") {
  const std::string good = write_temp("good.txt", "# start length\n10 5\n\n100 20 # late\n");
  const std::vector<StallWindow> w = read_stall_trace(good);
  REQUIRE(w.size() == 2);
  REQUIRE(w[1].start_ps == 100 * kUs);
  REQUIRE(w[1].end_ps == 120 * kUs);
  StallSpec s;
  s.kind = StallSpec::Kind::kTrace;
  s.windows = w;
  const StallModel m(s, 0);
  REQUIRE(m.run_time(12 * kUs) == 15 * kUs);
  REQUIRE(m.run_time(50 * kUs) == 50 * kUs);
  REQUIRE(m.run_time(200 * kUs) == 200 * kUs);

  const std::string overlap = write_temp("overlap.txt", "10 50\n40 5\n");
  REQUIRE_THROWS_WITH(read_stall_trace(overlap), Catch::Contains(":2:"));
  const std::string junk = write_temp("junk.txt", "10 five\n");
  REQUIRE_THROWS_WITH(read_stall_trace(junk), Catch::Contains(":1:"));
  REQUIRE_THROWS_WITH(read_stall_trace("/nonexistent/trace"), Catch::Contains("cannot open"));
  const std::string empty = write_temp("empty.txt", "# nothing\n");
  REQUIRE_THROWS(read_stall_trace(empty));
}

TEST_CASE("frame_timing_fills_the_period_with_blanking", "[board]") {
  const FrameTiming t = frame_timing(512, 512, 2000, 151.2e6, 16);
  REQUIRE(t.clocks_per_frame == 75600);
  REQUIRE(t.line_clocks == 144);
  REQUIRE(t.frame_blanking == 75600 - 512 * 144);
  REQUIRE(frame_timing(512, 512, 500, 151.2e6, 16).clocks_per_frame == 302400);
  // 512 x 512 at 4 pixels per clock cannot reach 3000 fps at 151.2 MHz.
  REQUIRE_THROWS_WITH(frame_timing(512, 512, 3000, 151.2e6, 16), Catch::Contains("at most"));
}

TEST_CASE("grid_input_gives_one_region_per_spot", "[board]") {
  for (int n : {16, 32, 64}) {
    const host::Frame f = grid_frame(n, n, 512, 512);
    const Record r = fast::extract_frame(f.pixels.data(), f.width, f.height, f.width, 50, 1, 0);
    REQUIRE(r.regions.size() == static_cast<std::size_t>(n * n));
  }
  REQUIRE_THROWS_WITH(grid_frame(65, 64, 512, 512), Catch::Contains("does not fit"));
}

TEST_CASE("grid_and_frame_size_errors_name_the_frame_size_limits", "[board]") {
  REQUIRE(frame_size_problem(512, 512).empty());
  REQUIRE(frame_size_problem(16, 4).empty());
  REQUIRE_THAT(frame_size_problem(4100, 4),
               Catch::Contains("4100x4") && Catch::Contains("16x4 .. 512x512"));
  REQUIRE_THAT(frame_size_problem(18, 4), Catch::Contains("multiples of 4"));
  REQUIRE_THROWS_WITH(grid_frame(1, 1, 4100, 4), Catch::Contains("frame size 4100x4"));
  REQUIRE_THROWS_WITH(grid_frame(1, 1, 16, 4), Catch::Contains("too small for a grid"));
  REQUIRE_NOTHROW(grid_frame(2, 1, 16, 8));
}

TEST_CASE("board_config_rejects_bad_settings", "[board]") {
  BoardConfig c;
  c.fifo_depth = 0;
  REQUIRE_THROWS_WITH(validate(c), Catch::Contains("FIFO depth"));
  c = BoardConfig{};
  c.dma_burst_bytes = 6;
  REQUIRE_THROWS_WITH(validate(c), Catch::Contains("burst"));
  c = BoardConfig{};
  c.stall.kind = StallSpec::Kind::kPeriodic;
  c.stall.stall_us = 2000;
  c.stall.every_ms = 1;
  REQUIRE_THROWS_WITH(validate(c), Catch::Contains("shorter than its period"));
}
