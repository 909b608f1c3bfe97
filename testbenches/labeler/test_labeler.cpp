// test_labeler: bs_labeler (default build: MAX_WIDTH 512, MAX_HEIGHT 512, MAX_LABELS 2048)
// co-simulated against its C++ twin every clock, and its REGION items checked against an
// OpenCV 4-connected component oracle.
#include <catch2/catch.hpp>
#include <iostream>

#include "labeler_bench.hpp"
#include "patterns.hpp"
#ifdef LABELER_WITH_RTL
// Verilator's own headers are not -Wextra clean.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include "Vbs_labeler.h"
#include "rtl_dut.hpp"
#pragma GCC diagnostic pop
#endif

using namespace labeler_tb;

namespace {

constexpr int kMaxW = blinkspot::kDefaultMaxWidth;
constexpr int kMaxH = blinkspot::kDefaultMaxHeight;
constexpr int kMaxL = blinkspot::kDefaultMaxLabels;
constexpr std::uint32_t kFlagMalformed = 1u << blinkspot::kFlagMalformed;
constexpr std::uint32_t kFlagOverrun = 1u << blinkspot::kFlagLabelerOverrun;

std::unique_ptr<Dut> make_rtl() {
#ifdef LABELER_WITH_RTL
  return std::make_unique<RtlDut<Vbs_labeler>>();
#else
  return nullptr;
#endif
}

RunResult run_frames(const std::vector<FrameSpec>& frames, const Timing& tm, std::mt19937& rng) {
  const Schedule s = make_schedule(frames, tm, rng);
  auto rtl = make_rtl();
  return run(s, kMaxW, kMaxH, kMaxL, rtl.get());
}

FrameSpec frame_of(const cv::Mat& flags, std::uint32_t index, int theta_l, std::mt19937& rng) {
  FrameSpec f;
  f.img = cells_from_flags(flags, theta_l, rng);
  f.index = index;
  f.theta_l = static_cast<std::uint32_t>(theta_l);
  f.theta_b = 40 + index % 50;
  return f;
}

// The common checks: RTL == model, protocol, two-hop argument, header fields, flags, and the
// regions of every well-formed frame equal to the oracle.
void check_run(const RunResult& r, const std::vector<FrameSpec>& frames,
               const std::vector<std::uint32_t>& flags = {}) {
  REQUIRE(run_failure(r, frames.size()) == std::string());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const FrameSpec& f = frames[i];
    const FrameItems& it = r.frames[i];
    INFO("frame " << i);
    REQUIRE(it.have_trailer);
    CHECK(it.header.item_frame_index == f.index);
    CHECK(it.header.item_theta_b == f.theta_b);
    CHECK(it.header.item_theta_l == f.theta_l);
    const std::uint32_t want_flags =
        i < flags.size() ? flags[i] : (f.abort_after >= 0 ? kFlagMalformed : 0u);
    REQUIRE(it.trailer.item_flags == want_flags);
    if (want_flags == kFlagMalformed && f.abort_after >= 0) {
      // Aborted: the rows received whole are labeled (the timing here lets the labeler keep
      // up), so the regions that ended before the last of them are reported, in order.
      const int rows = f.abort_after / f.img.wc;
      REQUIRE(it.regions == oracle_regions(f.img, static_cast<int>(f.theta_l), rows, rows - 2));
    }
    if (want_flags == 0) {
      const auto want = oracle_regions(f.img, static_cast<int>(f.theta_l));
      REQUIRE(it.regions.size() == want.size());
      for (std::size_t k = 0; k < want.size(); ++k) {
        INFO("region " << k << " expected " << to_string(want[k]) << " got "
                       << to_string(it.regions[k]));
        REQUIRE(it.regions[k] == want[k]);
      }
    }
  }
}

}  // namespace

TEST_CASE(
    "random blob frames of random sizes and theta_L: RTL equals the twin every clock and "
    "the regions equal OpenCV's 4-connected components") {
  std::mt19937 rng(1234);
  std::vector<FrameSpec> frames;
  std::uniform_int_distribution<int> uw(4, 128), uh(1, 96), ul(1, 16), un(0, 40), ur(0, 6);
  std::uniform_real_distribution<double> up(0.0, 0.5);
  for (int i = 0; i < 24; ++i) {
    const int wc = uw(rng), hc = uh(rng);
    const cv::Mat f = random_blobs(wc, hc, un(rng), ur(rng), up(rng), rng);
    frames.push_back(frame_of(f, static_cast<std::uint32_t>(i), ul(rng), rng));
  }
  Timing tm;
  tm.gap_prob = 0.2;
  check_run(run_frames(frames, tm, rng), frames);
}

TEST_CASE("gray images binarized by theta_B give the same regions as OpenCV on the flag map") {
  std::mt19937 rng(77);
  std::vector<FrameSpec> frames;
  for (int i = 0; i < 4; ++i) {
    cv::Mat g(128, 192, CV_8U);
    cv::randu(g, 0, 256);
    cv::GaussianBlur(g, g, cv::Size(9, 9), 3.0);
    FrameSpec f;
    f.theta_b = 120 + 4 * static_cast<std::uint32_t>(i);
    f.theta_l = 1 + 5 * static_cast<std::uint32_t>(i);
    f.img = cells_from_gray(g, static_cast<std::uint8_t>(f.theta_b));
    f.index = 100 + static_cast<std::uint32_t>(i);
    frames.push_back(f);
  }
  check_run(run_frames(frames, Timing{}, rng), frames);
}

TEST_CASE("checkerboard 512x512 yields 8192 exact regions") {
  std::mt19937 rng(5);
  std::vector<FrameSpec> frames{frame_of(checkerboard(128, 128), 7, 1, rng)};
  const RunResult r = run_frames(frames, Timing{}, rng);
  check_run(r, frames);
  REQUIRE(r.frames[0].regions.size() == 8192);
  CHECK(r.max_row_cycles < 512);
}

TEST_CASE("all black frame has no regions, all white frame is one region spanning the frame") {
  std::mt19937 rng(6);
  cv::Mat white = cv::Mat::ones(128, 128, CV_8U);
  std::vector<FrameSpec> frames{frame_of(blank(128, 128), 1, 1, rng), frame_of(white, 2, 1, rng),
                                frame_of(blank(5, 3), 3, 16, rng)};
  const RunResult r = run_frames(frames, Timing{}, rng);
  check_run(r, frames);
  REQUIRE(r.frames[0].regions.empty());
  REQUIRE(r.frames[1].regions.size() == 1);
  const Region& w = r.frames[1].regions[0];
  CHECK(w.x0 == 0);
  CHECK(w.y0 == 0);
  CHECK(w.x1 == 127);
  CHECK(w.y1 == 127);
}

TEST_CASE("single active cells at the corners and on the edges are exact regions") {
  std::mt19937 rng(8);
  std::vector<FrameSpec> frames;
  const int wc = 37, hc = 23;
  const int pts[][2] = {{0, 0},  {wc - 1, 0}, {0, hc - 1}, {wc - 1, hc - 1},
                        {17, 0}, {0, 11},     {wc - 1, 9}, {20, hc - 1}};
  std::uint32_t idx = 0;
  for (const auto& p : pts) {
    cv::Mat f = blank(wc, hc);
    set(f, p[0], p[1]);
    frames.push_back(frame_of(f, idx++, 1, rng));
  }
  cv::Mat all = blank(wc, hc);
  for (const auto& p : pts) set(all, p[0], p[1]);
  frames.push_back(frame_of(all, idx++, 1, rng));
  cv::Mat tiny = blank(4, 1);  // the smallest frame: 16 x 4 pixels
  set(tiny, 0, 0);
  set(tiny, 3, 0);
  frames.push_back(frame_of(tiny, idx++, 1, rng));
  check_run(run_frames(frames, Timing{}, rng), frames);
}

TEST_CASE(
    "directed shapes (stripes, combs, staircases, spirals, U's, nested U's, bricks) are "
    "exact and each row's labeling takes fewer than W clocks") {
  std::mt19937 rng(9);
  const int wc = 128, hc = 64;
  std::vector<std::pair<std::string, cv::Mat>> pats = {
      {"vertical stripes", vertical_stripes(wc, hc)},
      {"combs", combs(wc, hc)},
      {"combs, 3 rows of teeth", combs(wc, hc, 3)},
      {"inverted comb", inverted_comb(wc, hc)},
      {"staircases", staircases(wc, hc)},
      {"staircases (left)", staircases_left(wc, hc)},
      {"dense staircases", staircases(wc, hc, 3)},
      {"spiral", spiral(wc, hc)},
      {"U shapes", u_shapes(wc, hc)},
      {"nested U's", nested_us(wc, hc)},
      {"rows of nested U's", nested_u_rows(wc, hc)},
      {"bricks", bricks(wc, hc)},
  };
  for (const auto& p : pats) {
    INFO(p.first);
    std::vector<FrameSpec> frames{frame_of(p.second, 1, 4, rng)};
    const RunResult r = run_frames(frames, Timing{}, rng);
    check_run(r, frames);
    CHECK(r.max_row_cycles < static_cast<std::uint64_t>(wc * 4));
  }
}

TEST_CASE(
    "aborted frames: TRAILER with MALFORMED, only regions completed before the abort, "
    "and the next frame is exact") {
  std::mt19937 rng(10);
  const int wc = 64, hc = 40;
  const cv::Mat f0 = random_blobs(wc, hc, 30, 4, 0.1, rng);
  std::vector<FrameSpec> frames;
  frames.push_back(frame_of(f0, 0, 1, rng));
  frames.back().abort_after = wc * 20 + 17;  // mid-row
  frames.push_back(frame_of(f0, 1, 1, rng));
  frames.back().abort_after = wc * 10;  // right after a row
  frames.push_back(frame_of(f0, 2, 1, rng));
  frames.back().abort_after = 3;  // in the first row
  frames.push_back(frame_of(f0, 3, 1, rng));
  const RunResult r = run_frames(frames, Timing{}, rng);
  check_run(r, frames, {kFlagMalformed, kFlagMalformed, kFlagMalformed, 0});
  // Rows fully received before the abort are labeled; the regions that ended before the last
  // of them are reported (the labeler keeps up with this timing).
  for (int i = 0; i < 3; ++i) {
    const int rows = frames[static_cast<std::size_t>(i)].abort_after / wc;
    const auto want = oracle_regions(frames[static_cast<std::size_t>(i)].img, 1, rows, rows - 2);
    INFO("aborted frame " << i);
    REQUIRE(r.frames[static_cast<std::size_t>(i)].regions == want);
  }
}

TEST_CASE("back-to-back frames without blanking, an abort in the same clock as the next sof") {
  std::mt19937 rng(11);
  std::vector<FrameSpec> frames;
  for (int i = 0; i < 6; ++i)
    frames.push_back(
        frame_of(random_blobs(48, 12, 10, 3, 0.05, rng), static_cast<std::uint32_t>(i), 2, rng));
  frames[2].abort_after = 48 * 5 + 7;
  Timing tm;
  tm.vblank = 0;
  const Schedule s = make_schedule(frames, tm, rng);
  auto rtl = make_rtl();
  const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
  check_run(r, frames, {0, 0, kFlagMalformed, 0, 0, 0});
  // A frame queued behind another one gets its HEADER in the clock after the previous TRAILER.
  std::size_t queued = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    std::size_t sof = 0, seen = 0;
    for (std::size_t c = 0; c < s.clocks.size(); ++c)
      if (s.clocks[c].sof && seen++ == i) {
        sof = c;
        break;
      }
    if (sof + 2 <= r.frames[i - 1].trailer_clock) {
      ++queued;
      CHECK(r.frames[i].header_clock == r.frames[i - 1].trailer_clock + 1);
    }
  }
  CHECK(queued > 0);
}

TEST_CASE(
    "cells faster than the envelope overflow the cell FIFO: LABELER_OVERRUN, HEADER and "
    "TRAILER still emitted, the next frame is exact") {
  std::mt19937 rng(12);
  std::vector<FrameSpec> frames{frame_of(checkerboard(128, 64), 0, 1, rng),
                                frame_of(random_blobs(128, 32, 20, 3, 0.1, rng), 1, 1, rng)};
  // Frame 0 arrives with no idle lines and no blanking: W/4 clocks per cell row.
  Timing fast;
  fast.idle_lines = 0;
  fast.hblank = 0;
  Schedule s0 = make_schedule({frames[0]}, fast, rng);
  Schedule s1 = make_schedule({frames[1]}, Timing{}, rng);
  s0.clocks.insert(s0.clocks.end(), s1.clocks.begin(), s1.clocks.end());
  auto rtl = make_rtl();
  const RunResult r = run(s0, kMaxW, kMaxH, kMaxL, rtl.get());
  check_run(r, frames, {kFlagOverrun, 0});
}

TEST_CASE("a frame size outside the build's range gives HEADER and a MALFORMED TRAILER") {
  std::mt19937 rng(13);
  std::vector<FrameSpec> frames{frame_of(blank(8, 2), 0, 1, rng), frame_of(blank(8, 2), 1, 1, rng),
                                frame_of(random_blobs(8, 2, 3, 1, 0.2, rng), 2, 1, rng)};
  frames[0].width_override = kMaxW + 4;
  frames[1].height_override = 0;
  check_run(run_frames(frames, Timing{}, rng), frames, {kFlagMalformed, kFlagMalformed, 0});
}

TEST_CASE(
    "measured cycles per row, region latency and trailer latency on 512-pixel-wide "
    "worst cases (printed for docs/labeler.md)") {
  std::mt19937 rng(14);
  const int wc = 128, hc = 128;
  std::vector<std::pair<std::string, cv::Mat>> pats = {
      {"all black", blank(wc, hc)},
      {"all white", cv::Mat::ones(hc, wc, CV_8U)},
      {"checkerboard", checkerboard(wc, hc)},
      {"vertical stripes", vertical_stripes(wc, hc)},
      {"combs (teeth, spine, blank)", combs(wc, hc)},
      {"inverted comb", inverted_comb(wc, hc)},
      {"staircases pitch 3", staircases(wc, hc, 3)},
      {"spiral", spiral(wc, hc)},
      {"rows of nested U's", nested_u_rows(wc, hc)},
      {"bricks", bricks(wc, hc)},
      {"random blobs", random_blobs(wc, hc, 200, 5, 0.05, rng)},
  };
  // Latencies in clocks from the input cycle to the output cycle (sof_i in cycle n, HEADER's
  // item_valid_o in cycle n + latency).
  std::cout << "\n| pattern (512x512) | regions | max clocks/row | HEADER after sof_i | max REGION "
               "after its last row's last cell | max REGION after the next row's last cell | "
               "TRAILER after the last cell |\n|---|---|---|---|---|---|---|\n";
  for (const auto& p : pats) {
    INFO(p.first);
    std::vector<FrameSpec> frames{frame_of(p.second, 1, 1, rng)};
    Timing tm;
    const Schedule s = make_schedule(frames, tm, rng);
    auto rtl = make_rtl();
    const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
    check_run(r, frames);
    REQUIRE(r.max_row_cycles < static_cast<std::uint64_t>(wc * 4));
    const FrameItems& it = r.frames[0];
    std::size_t lat = 0, lat_next = 0;
    const auto& rows = s.row_last_clock[0];
    for (std::size_t k = 0; k < it.regions.size(); ++k) {
      const std::size_t y1 = it.regions[k].y1;
      lat = std::max(lat, it.region_clock[k] + 1 - rows[y1]);
      const std::size_t next = y1 + 1 < rows.size() ? rows[y1 + 1] : rows.back();
      lat_next = std::max(lat_next, it.region_clock[k] + 1 - next);
    }
    std::cout << "| " << p.first << " | " << it.regions.size() << " | " << r.max_row_cycles << " | "
              << it.header_clock + 1 << " | " << lat << " | " << lat_next << " | "
              << it.trailer_clock + 1 - s.frame_end_clock[0] << " |\n";
  }
}

TEST_CASE(
    "stress: many random frames of every pattern kind, some aborted at random cells, back "
    "to back with random gaps") {
  std::mt19937 rng(15);
  std::vector<FrameSpec> frames;
  std::uniform_int_distribution<int> uw(4, 128), uh(1, 48), ul(1, 16), ukind(0, 5);
  std::uniform_real_distribution<double> up(0.0, 0.7);
  for (int i = 0; i < 60; ++i) {
    const int wc = uw(rng), hc = uh(rng);
    cv::Mat f;
    switch (ukind(rng)) {
      case 0:
        f = random_blobs(wc, hc, 5, 8, up(rng), rng);
        break;
      case 1:
        f = random_blobs(wc, hc, 0, 0, up(rng), rng);
        break;
      case 2:
        f = checkerboard(wc, hc);
        break;
      case 3:
        f = combs(wc, hc, 1 + i % 3);
        break;
      case 4:
        f = nested_u_rows(wc, hc, 1 + i % 4);
        break;
      default:
        f = staircases_left(wc, hc, 2 + i % 5);
        break;
    }
    frames.push_back(frame_of(f, static_cast<std::uint32_t>(i), 1, rng));
    if (i % 7 == 3)
      frames.back().abort_after = std::uniform_int_distribution<int>(0, wc * hc - 1)(rng);
  }
  Timing tm;
  tm.gap_prob = 0.1;
  tm.vblank = 4;
  check_run(run_frames(frames, tm, rng), frames);
}

TEST_CASE(
    "model: 2048-pixel-wide worst cases never exhaust MAX_LABELS = 2048 (labels in use stay "
    "within 3 * ceil(W / 8))") {
  std::mt19937 rng(16);
  const int wmax = blinkspot::kLargestMaxWidth, wc = wmax / 4, hc = 24;
  std::vector<FrameSpec> frames{frame_of(checkerboard(wc, hc), 0, 1, rng),
                                frame_of(vertical_stripes(wc, hc), 1, 1, rng),
                                frame_of(combs(wc, hc), 2, 1, rng),
                                frame_of(inverted_comb(wc, hc), 3, 1, rng),
                                frame_of(random_blobs(wc, hc, 0, 0, 0.5, rng), 4, 1, rng),
                                frame_of(staircases_left(wc, hc, 2), 5, 1, rng)};
  const Schedule s = make_schedule(frames, Timing{}, rng);
  const RunResult r = run(s, wmax, blinkspot::kLargestMaxHeight, kMaxL, nullptr);
  check_run(r, frames);
  std::cout << "max labels in use at W = 2048: " << r.max_labels_in_use
            << ", max clocks per row: " << r.max_row_cycles << "\n";
  REQUIRE(r.max_labels_in_use <= 3u * (static_cast<unsigned>(wc) + 1) / 2);
  REQUIRE(r.max_row_cycles < static_cast<std::uint64_t>(wmax));
}

TEST_CASE("throughput envelope: gapless input (no horizontal blanking) on worst-case patterns",
          "[envelope]") {
  std::mt19937 rng(17);
  std::cout
      << "\n| width | pattern | max clocks/row | row period (clocks) | trailer flags (3 frames) |\n"
         "|---|---|---|---|---|\n";
  for (int w : {16, 32, 48, 64, 128, 512}) {
    const int wc = w / 4, hc = kMaxH / 4;
    std::vector<std::pair<std::string, cv::Mat>> pats = {{"checkerboard", checkerboard(wc, hc)},
                                                         {"combs", combs(wc, hc)}};
    for (const auto& p : pats) {
      // Three full-height frames back to back, no horizontal or vertical blanking: the
      // fastest input the accumulator can produce.
      std::vector<FrameSpec> frames{frame_of(p.second, 0, 1, rng), frame_of(p.second, 1, 1, rng),
                                    frame_of(p.second, 2, 1, rng)};
      Timing tm;
      tm.hblank = 0;
      tm.vblank = 0;
      const RunResult r = run_frames(frames, tm, rng);
      REQUIRE(r.mismatch.empty());
      REQUIRE(r.frames.size() == 3);
      std::uint32_t flags = 0;
      for (const auto& it : r.frames) flags |= it.trailer.item_flags;
      std::cout << "| " << w << " | " << p.first << " | " << r.max_row_cycles << " | " << w << " | "
                << flags << " |\n";
      if (w >= 32) {
        // Inside the envelope (W >= 80; docs/labeler.md 4) no overrun and exact regions; from 32
        // to 76 pixels the cell FIFO absorbs the rows that cost more than their period, for
        // these three frames (measured, not guaranteed).
        REQUIRE(flags == 0);
        for (std::size_t i = 0; i < frames.size(); ++i)
          REQUIRE(r.frames[i].regions == oracle_regions(frames[i].img, 1));
      }
    }
  }
}

TEST_CASE("long random regression (not in CI: run with [.long])", "[.long]") {
  std::mt19937 rng(1000);
  std::uniform_int_distribution<int> uw(4, 128), uh(1, 32), ul(1, 16), ukind(0, 3);
  std::uniform_real_distribution<double> up(0.0, 0.8);
  for (int batch = 0; batch < 200; ++batch) {
    std::vector<FrameSpec> frames;
    for (int i = 0; i < 30; ++i) {
      const int wc = uw(rng), hc = uh(rng);
      cv::Mat f;
      switch (ukind(rng)) {
        case 0:
          f = random_blobs(wc, hc, 8, 6, up(rng), rng);
          break;
        case 1:
          f = random_blobs(wc, hc, 0, 0, up(rng), rng);
          break;
        case 2:
          f = random_blobs(wc, hc, 40, 2, 0.0, rng);
          break;
        default:
          f = random_blobs(wc, hc, 3, 20, up(rng) * 0.3, rng);
          break;
      }
      frames.push_back(frame_of(f, static_cast<std::uint32_t>(i), ul(rng), rng));
      if (i % 5 == 2)
        frames.back().abort_after = std::uniform_int_distribution<int>(0, wc * hc - 1)(rng);
    }
    Timing tm;
    tm.gap_prob = up(rng) * 0.3;
    tm.vblank = batch % 3 == 0 ? 0 : 16;
    INFO("batch " << batch);
    check_run(run_frames(frames, tm, rng), frames);
  }
}

TEST_CASE("busy_o is high from the clock after sof_i until the TRAILER clock, low when idle") {
  std::mt19937 rng(18);
  std::vector<FrameSpec> frames{frame_of(random_blobs(20, 6, 4, 2, 0.1, rng), 0, 1, rng),
                                frame_of(random_blobs(20, 6, 4, 2, 0.1, rng), 1, 1, rng)};
  Timing tm;
  tm.vblank = 300;
  const Schedule s = make_schedule(frames, tm, rng);
  auto rtl = make_rtl();
  const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
  check_run(r, frames);
  std::size_t sof_clock = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    while (!s.clocks[sof_clock].sof) ++sof_clock;
    const FrameItems& it = r.frames[i];
    // The HEADER leaves 2 clocks after sof_i when the labeler is idle.
    CHECK(it.header_clock == sof_clock + 2);
    for (std::size_t c = sof_clock; c <= it.trailer_clock; ++c) REQUIRE(r.busy[c] == 1);
    REQUIRE(r.busy[it.trailer_clock + 1] == 0);
    ++sof_clock;
  }
}

TEST_CASE(
    "more than 4 frames queued (outside the envelope): the frames that find the queue full "
    "are dropped whole, the others are exact") {
  std::mt19937 rng(19);
  std::vector<FrameSpec> frames;
  for (int i = 0; i < 12; ++i)
    frames.push_back(
        frame_of(random_blobs(4, 1, 2, 1, 0.3, rng), static_cast<std::uint32_t>(i), 1, rng));
  Timing tm;
  tm.idle_lines = 0;
  tm.hblank = 0;
  tm.vblank = 0;
  const Schedule s = make_schedule(frames, tm, rng);
  auto rtl = make_rtl();
  const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
  INFO("first mismatch: " << r.mismatch);
  REQUIRE(r.mismatch.empty());
  REQUIRE(r.protocol_error.empty());
  REQUIRE(r.frames.size() < frames.size());
  REQUIRE(r.frames.size() >= 5);
  std::uint32_t last = 0;
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    const FrameItems& it = r.frames[i];
    const std::uint32_t idx = it.header.item_frame_index;
    REQUIRE((i == 0 || idx > last));
    last = idx;
    REQUIRE(it.trailer.item_flags == 0);
    REQUIRE(it.regions == oracle_regions(frames[idx].img, 1));
  }
}

TEST_CASE(
    "a sof_i inside a frame without abort_i (outside the contract) ends that frame as "
    "MALFORMED and starts the new one") {
  std::mt19937 rng(20);
  std::vector<FrameSpec> frames{frame_of(random_blobs(32, 16, 8, 2, 0.1, rng), 0, 1, rng),
                                frame_of(random_blobs(32, 16, 8, 2, 0.1, rng), 1, 1, rng)};
  frames[0].abort_after = 32 * 9 + 5;
  Timing tm;
  tm.vblank = 0;  // the abort coincides with the next sof ...
  Schedule s = make_schedule(frames, tm, rng);
  for (auto& c : s.clocks)
    if (c.abort) c.abort = false;  // ... and is removed
  auto rtl = make_rtl();
  const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
  check_run(r, frames, {kFlagMalformed, 0});
}

namespace {

// Every flag map of wc x hc cells (2^(wc*hc) of them), batched into back-to-back schedules.
void exhaustive(int wc, int hc, bool with_rtl) {
  std::mt19937 rng(40);
  const std::uint32_t n = 1u << (wc * hc);
  const std::uint32_t batch = 512;
  Timing tm;
  tm.hblank = 2;
  // Frames this small are far outside the throughput envelope (docs/labeler.md 4): vertical
  // blanking above a frame's deficit (rows costing up to wc + 3n + 29 clocks against 4 lines of
  // wc + hblank beats, plus the final completion: under 100 clocks at 5 x 4 cells), so that the
  // 4-frame queue never fills and every map is labeled.
  tm.vblank = 128;
  for (std::uint32_t base = 0; base < n; base += batch) {
    std::vector<FrameSpec> frames;
    for (std::uint32_t m = base; m < base + batch && m < n; ++m) {
      cv::Mat f = blank(wc, hc);
      for (int k = 0; k < wc * hc; ++k)
        if (m & (1u << k)) set(f, k % wc, k / wc);
      frames.push_back(frame_of(f, m, 1, rng));
    }
    const Schedule s = make_schedule(frames, tm, rng);
    auto rtl = with_rtl ? make_rtl() : nullptr;
    const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
    INFO("maps from " << base);
    check_run(r, frames);
  }
}

}  // namespace

TEST_CASE(
    "exhaustive: every 4x4-cell flag map (65536 frames of 16x16 pixels) is exact, RTL equal "
    "to the twin") {
  exhaustive(4, 4, true);
}

TEST_CASE("exhaustive: every 5x4- and 4x5-cell flag map on the twin (not in CI: [.long])",
          "[.long]") {
  exhaustive(5, 4, false);
  exhaustive(4, 5, false);
}
