// test_labeler_wide: the largest bs_labeler build (MAX_WIDTH 2048, MAX_HEIGHT 2048, MAX_LABELS
// 2048) co-simulated against its twin: the label bound and the moment widths at full size.
#include <catch2/catch.hpp>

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

constexpr int kMaxW = blinkspot::kLargestMaxWidth;  // must match VERILATOR_ARGS in CMakeLists
constexpr int kMaxH = blinkspot::kLargestMaxHeight;
constexpr int kMaxL = blinkspot::kDefaultMaxLabels;

std::unique_ptr<Dut> make_rtl() {
#ifdef LABELER_WITH_RTL
  return std::make_unique<RtlDut<Vbs_labeler>>();
#else
  return nullptr;
#endif
}

FrameSpec frame_of(const cv::Mat& flags, std::uint32_t index, std::mt19937& rng) {
  FrameSpec f;
  f.img = cells_from_flags(flags, 1, rng);
  f.index = index;
  return f;
}

void check_exact(const RunResult& r, const std::vector<FrameSpec>& frames) {
  REQUIRE(run_failure(r, frames.size()) == std::string());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    INFO("frame " << i);
    REQUIRE(r.frames[i].trailer.item_flags == 0);
    REQUIRE(r.frames[i].regions == oracle_regions(frames[i].img, 1));
  }
}

}  // namespace

TEST_CASE("2048 build: 2048-pixel-wide worst cases are exact and never exhaust 2048 labels") {
  std::mt19937 rng(31);
  const int wc = kMaxW / 4, hc = 12;
  std::vector<FrameSpec> frames{frame_of(checkerboard(wc, hc), 0, rng),
                                frame_of(combs(wc, hc), 1, rng),
                                frame_of(random_blobs(wc, hc, 0, 0, 0.5, rng), 2, rng),
                                frame_of(staircases_left(wc, hc, 2), 3, rng)};
  const Schedule s = make_schedule(frames, Timing{}, rng);
  auto rtl = make_rtl();
  const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
  check_exact(r, frames);
  REQUIRE(r.max_labels_in_use <= 3u * (static_cast<unsigned>(wc) + 1) / 2);
  REQUIRE(r.max_row_cycles < static_cast<std::uint64_t>(kMaxW));
}

TEST_CASE(
    "2048 build: an all-white 2048x2048 frame is one region with m00 = 2^22 and the full "
    "32-bit m10, m01") {
  std::mt19937 rng(32);
  cv::Mat g(kMaxH, kMaxW, CV_8U, cv::Scalar(255));
  FrameSpec f;
  f.img = cells_from_gray(g, 50);
  std::vector<FrameSpec> frames{f};
  Timing tm;
  tm.hblank = 2;
  tm.vblank = 8;
  const Schedule s = make_schedule(frames, tm, rng);
  auto rtl = make_rtl();
  const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
  check_exact(r, frames);
  REQUIRE(r.frames[0].regions.size() == 1);
  CHECK(r.frames[0].regions[0].m00 == blinkspot::kMaxM00);
  // Sum of x over 2048 rows of 0..2047.
  CHECK(r.frames[0].regions[0].m10 == 2048u * (2047u * 2048u / 2u));
  CHECK(r.frames[0].regions[0].x1 == 511);
  CHECK(r.frames[0].regions[0].y1 == 511);
}
