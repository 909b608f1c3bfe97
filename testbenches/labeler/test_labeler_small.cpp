// test_labeler_small: a small bs_labeler build (MAX_WIDTH 128, MAX_HEIGHT 64, MAX_LABELS 16),
// co-simulated against its twin, for label exhaustion and for a non-default parameter set.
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

constexpr int kMaxW = 128;  // must match the VERILATOR_ARGS in CMakeLists.txt
constexpr int kMaxH = 64;
constexpr int kMaxL = 16;
constexpr std::uint32_t kFlagExhausted = 1u << blinkspot::kFlagLabelsExhausted;

std::unique_ptr<Dut> make_rtl() {
#ifdef LABELER_WITH_RTL
  return std::make_unique<RtlDut<Vbs_labeler>>();
#else
  return nullptr;
#endif
}

FrameSpec frame_of(const cv::Mat& flags, std::uint32_t index, int theta_l, std::mt19937& rng) {
  FrameSpec f;
  f.img = cells_from_flags(flags, theta_l, rng);
  f.index = index;
  f.theta_l = static_cast<std::uint32_t>(theta_l);
  return f;
}

}  // namespace

TEST_CASE(
    "small build: label exhaustion sets LABELS_EXHAUSTED, the entries before it are the "
    "exact first entries, and the next frame is exact") {
  std::mt19937 rng(21);
  // Rows 0..9: a few small blobs that complete; rows 10..15: a checkerboard of 32 cells per
  // row needs 16 fresh labels per row while the 16 of the row above are still open.
  cv::Mat f = blank(32, 16);
  for (int k = 0; k < 4; ++k) {
    set(f, 3 + 7 * k, 1);
    set(f, 4 + 7 * k, 1);
    set(f, 4 + 7 * k, 2);
    set(f, 2 + 7 * k, 5 + (k & 1));
  }
  for (int y = 10; y < 16; ++y)
    for (int x = (y & 1); x < 32; x += 2) set(f, x, y);
  std::vector<FrameSpec> frames{frame_of(f, 0, 1, rng),
                                frame_of(random_blobs(32, 16, 6, 2, 0.0, rng), 1, 1, rng),
                                frame_of(f, 2, 1, rng)};
  const Schedule s = make_schedule(frames, Timing{}, rng);
  auto rtl = make_rtl();
  const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
  REQUIRE(run_failure(r, 3) == std::string());
  for (std::size_t i : {std::size_t{0}, std::size_t{2}}) {
    const FrameItems& it = r.frames[i];
    REQUIRE(it.trailer.item_flags == kFlagExhausted);
    const auto want = oracle_regions(frames[i].img, 1);
    REQUIRE(it.regions.size() == 8);  // the blobs of rows 0..9
    REQUIRE(it.regions.size() < want.size());
    for (std::size_t k = 0; k < it.regions.size(); ++k) REQUIRE(it.regions[k] == want[k]);
  }
  REQUIRE(r.frames[1].trailer.item_flags == 0);
  REQUIRE(r.frames[1].regions == oracle_regions(frames[1].img, 1));
}

TEST_CASE(
    "small build: random frames up to the build's maximum size are exact when the labels "
    "suffice") {
  std::mt19937 rng(22);
  std::vector<FrameSpec> frames;
  std::uniform_int_distribution<int> uw(4, 32), uh(1, 16);
  for (int i = 0; i < 20; ++i)
    frames.push_back(frame_of(random_blobs(uw(rng), uh(rng), 4, 3, 0.0, rng),
                              static_cast<std::uint32_t>(i), 1 + i % 16, rng));
  Timing tm;
  tm.gap_prob = 0.3;
  const Schedule s = make_schedule(frames, tm, rng);
  auto rtl = make_rtl();
  const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
  INFO("first mismatch: " << r.mismatch);
  REQUIRE(r.mismatch.empty());
  REQUIRE(r.protocol_error.empty());
  REQUIRE(r.frames.size() == frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    INFO("frame " << i);
    if (r.frames[i].trailer.item_flags != 0) continue;  // exhausted: covered above
    REQUIRE(r.frames[i].regions ==
            oracle_regions(frames[i].img, static_cast<int>(frames[i].theta_l)));
  }
}

namespace {

// Dense random frames that often exhaust 16 labels, some aborted: every record is exact when
// its flags are 0, and otherwise its REGIONs are the exact first entries of the full record.
void random_exhaustion_batches(int batches, int frames_per_batch, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> uw(4, kMaxW / 4), uh(1, kMaxH / 4), ul(1, 16);
  std::uniform_real_distribution<double> up(0.15, 0.5);  // salt: many small regions
  int exhausted = 0;
  for (int b = 0; b < batches; ++b) {
    std::vector<FrameSpec> frames;
    for (int i = 0; i < frames_per_batch; ++i) {
      const int wc = uw(rng), hc = uh(rng);
      cv::Mat f = random_blobs(wc, hc, 3, 3, up(rng), rng);
      if (i % 2) {
        // Isolated cells on the checkerboard lattice: one label each, many open at once.
        const double p = 0.5 + up(rng);
        std::bernoulli_distribution on(p > 1.0 ? 1.0 : p);
        f = blank(wc, hc);
        for (int y = 0; y < hc; ++y)
          for (int x = (y & 1); x < wc; x += 2)
            if (on(rng)) set(f, x, y);
      }
      frames.push_back(frame_of(f, static_cast<std::uint32_t>(i), 1 + ul(rng) % 4, rng));
      if (i % 6 == 5)
        frames.back().abort_after = std::uniform_int_distribution<int>(0, wc * hc - 1)(rng);
    }
    Timing tm;
    tm.gap_prob = up(rng) * 0.3;
    tm.vblank = b % 2 ? 0 : 12;
    const Schedule s = make_schedule(frames, tm, rng);
    auto rtl = make_rtl();
    const RunResult r = run(s, kMaxW, kMaxH, kMaxL, rtl.get());
    INFO("batch " << b);
    REQUIRE(run_failure(r, frames.size()) == std::string());
    for (std::size_t i = 0; i < frames.size(); ++i) {
      INFO("frame " << i);
      const auto want = oracle_regions(frames[i].img, static_cast<int>(frames[i].theta_l));
      const auto& got = r.frames[i].regions;
      const std::uint32_t fl = r.frames[i].trailer.item_flags;
      if (fl & kFlagExhausted) ++exhausted;
      if (frames[i].abort_after < 0 && !(fl & kFlagExhausted)) {
        REQUIRE(fl == 0);
        REQUIRE(got == want);
      } else {
        REQUIRE(got.size() <= want.size());
        for (std::size_t k = 0; k < got.size(); ++k) REQUIRE(got[k] == want[k]);
      }
    }
  }
  INFO("exhausted frames: " << exhausted);
  CHECK(exhausted > batches);
}

}  // namespace

TEST_CASE(
    "small build: dense random frames (often exhausted, some aborted) give exact records "
    "or exact first entries") {
  random_exhaustion_batches(4, 25, 23);
}

TEST_CASE("small build: long random exhaustion regression (not in CI: run with [.long])",
          "[.long]") {
  random_exhaustion_batches(300, 25, 24);
}
