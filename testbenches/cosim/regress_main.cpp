// cosim_regress FRAMES SEED [--speed]: the long random lockstep regression of
// scripts/regress.sh, in runs of kFramesPerRun frames (seed SEED*100000 + run; every 4th run on
// the build with a 16-word output FIFO and a 4-item item FIFO). With --speed it
// instead measures the Verilated RTL alone (clocks per second on one core) on 512x512 frames.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "random_scenario.hpp"

using namespace blinkspot;
using namespace blinkspot::cosim;
using namespace blinkspot::cosim::test;

namespace {

constexpr int kFramesPerRun = 250;
constexpr std::uint64_t kSeedStride = 100000;
constexpr int kSpeedSpots = 256;  // spots per frame of the --speed measurement

int speed() {
  auto t = make_rtl_target(Build::Default);
  model::TopDriver d(*t, 1);
  d.reset();
  Config c;
  c.width = kDefaultMaxWidth;
  c.height = kDefaultMaxHeight;
  program(d, c);
  // Stimulus is generated before the clock starts: the figure is the simulator's, not the
  // random frame generator's.
  constexpr int kFrames = 20;
  std::mt19937_64 rng(1);
  std::vector<Frame> frames;
  for (int i = 0; i < kFrames; ++i)
    frames.push_back(random_spots(rng, c.width, c.height, kSpeedSpots));
  const std::uint64_t c0 = d.cycle();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t k0 = std::clock();
  for (const Frame& f : frames) model::run_record_frame(d, f.px.data(), f.width, f.height);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double ks = static_cast<double>(std::clock() - k0) / CLOCKS_PER_SEC;
  const double clocks = static_cast<double>(d.cycle() - c0);
  std::printf(
      "verilated RTL: %d frames of 512x512, %.0f clocks in %.2f s wall / %.2f s CPU: %.0f "
      "clocks/s wall, %.0f clocks per CPU second\n",
      kFrames, clocks, s, ks, clocks / s, clocks / ks);
  // the model alone, for comparison
  model::ModelPinTarget m(model::TopParams{});
  model::TopDriver dm(m, 1);
  dm.reset();
  program(dm, c);
  const std::uint64_t m0 = dm.cycle();
  const auto u0 = std::chrono::steady_clock::now();
  const std::clock_t j0 = std::clock();
  for (const Frame& f : frames) model::run_record_frame(dm, f.px.data(), f.width, f.height);
  const double sm = std::chrono::duration<double>(std::chrono::steady_clock::now() - u0).count();
  const double js = static_cast<double>(std::clock() - j0) / CLOCKS_PER_SEC;
  const double cm = static_cast<double>(dm.cycle() - m0);
  std::printf(
      "C++ model:     %d frames of 512x512, %.0f clocks in %.2f s wall / %.2f s CPU: %.0f "
      "clocks/s wall, %.0f clocks per CPU second\n",
      kFrames, cm, sm, js, cm / sm, cm / js);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "--speed") return speed();
  if (argc < 3) {
    std::fprintf(stderr, "usage: cosim_regress FRAMES SEED | --speed\n");
    return 2;
  }
  const long frames = std::atol(argv[1]);
  const std::uint64_t seed = std::strtoull(argv[2], nullptr, 10);
  RandomStats st;
  const auto t0 = std::chrono::steady_clock::now();
  int runs = 0;
  for (long done = 0; done < frames; done += kFramesPerRun, ++runs) {
    const int n = static_cast<int>(std::min<long>(kFramesPerRun, frames - done));
    const std::uint64_t s = seed * kSeedStride + static_cast<std::uint64_t>(runs);
    // every 4th run on the build with tiny output and item FIFOs (drops at both levels)
    const Build b = runs % 4 == 3 ? Build::SmallFifos : Build::Default;
    const ScenarioResult r = run_lockstep(
        "regress_" + std::to_string(s), b, s,
        [&](model::TopDriver& d, Lockstep& ls) { return random_scenario(d, ls, n, s, st); });
    if (!r.ok) {
      std::printf("FAIL seed %llu: %s\n  trace: %s\n", static_cast<unsigned long long>(s),
                  r.message.c_str(), r.trace_path.empty() ? "(none)" : r.trace_path.c_str());
      return 1;
    }
    if (runs % 8 == 7)
      std::printf("  %llu frames ok\n", static_cast<unsigned long long>(st.frames));
    std::fflush(stdout);
  }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "PASS: %llu frames (%llu image, %llu malformed, %llu in back-to-back bursts of tiny "
      "frames, %llu of those dropped and counted), %llu records (%llu exact vs the fast path, %llu "
      "incomplete), %llu clocks in "
      "lockstep, %.0f s\n",
      static_cast<unsigned long long>(st.frames), static_cast<unsigned long long>(st.image_frames),
      static_cast<unsigned long long>(st.malformed),
      static_cast<unsigned long long>(st.tiny_burst_frames),
      static_cast<unsigned long long>(st.tiny_burst_drops),
      static_cast<unsigned long long>(st.records), static_cast<unsigned long long>(st.exact),
      static_cast<unsigned long long>(st.incomplete), static_cast<unsigned long long>(st.cycles),
      sec);
  return 0;
}
