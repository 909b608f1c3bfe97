// bench_host [FRAMES]: per-frame cost of the host pipeline (tracking, ID decoding,
// triangulation: Reconstructor::push on a record) at 16x16, 32x32 and 64x64 spots, on the
// synthetic moving-plane scene of synthetic.hpp with the thesis's parameters (K_p = K_f = 18).
// bench_host [FRAMES [SPOTS]] runs one case only. Prints the median and the 90th percentile of
// the per-frame time over FRAMES frames, after a warm-up, and first what the clock reads add to
// each frame's figure; beside them the thread's CPU time over all FRAMES frames, per frame (a
// mean, read once around the whole run: what other processes' turns cannot inflate). Results are
// handed back with Reconstructor::recycle(), as a streaming caller does. Not a test:
// docs/results/performance.md quotes its output.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "synthetic.hpp"

namespace {

struct Case {
  int spots;
  int camera_px;
  int interval;
  int projector;  // square projector side, 0: the LightCrafter's 608 x 684
  double fov;     // projector image width = height at z0 (mm); 0: the thesis's 188 x 106
};

// Thread CPU time: on a shared machine, wall time also counts other processes' turns, but this
// clock is a system call (0.5 us here), too slow to read around each frame.
double cpu_us() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace synth;
  using Clock = std::chrono::steady_clock;
  const int frames = argc > 1 ? std::atoi(argv[1]) : 3000;
  // Optional: only the case with this many spots per axis.
  const int only = argc > 2 ? std::atoi(argv[2]) : 0;
  const Case cases[] = {{16, 512, 7, 0, 0}, {32, 1024, 8, 0, 100}, {64, 2048, 8, 1140, 100}};
  {
    // What the timing itself adds to each frame's figure: the two steady-clock reads (vDSO, no
    // system call) around an empty interval. Printed, not subtracted.
    std::vector<double> empty;
    for (int i = 0; i < 10000; ++i) {
      const auto t0 = Clock::now();
      const auto t1 = Clock::now();
      empty.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    std::sort(empty.begin(), empty.end());
    std::printf("# timer: an empty interval measures %.3f us (median of 10000)\n",
                empty[empty.size() / 2]);
  }
  std::printf("%-8s %8s %10s %10s %10s %12s %12s %7s\n", "spots", "regions", "med_us", "p90_us",
              "ns/spot", "cpu_mean_us", "identified", "frames");
  for (const Case& c : cases) {
    if (only && c.spots != only) continue;
    PatternParams p;
    p.spots_x = p.spots_y = c.spots;
    p.interval_x = p.interval_y = c.interval;
    if (c.spots == 16) p.interval_y = 26;
    if (c.projector) p.projector_width = p.projector_height = c.projector;
    const Rig rig = c.fov > 0 ? make_rig(p, true, c.camera_px, c.fov, c.fov) : make_rig(p);
    HostConfig cfg = config_for(rig);
    Motion m;
    m.amplitude = 10;
    m.period = 150;
    Faults f;
    f.missing = 0.01;
    f.xy_jitter = 0.2;
    f.size_jitter = 3;
    Generator gen(rig, m, f, 11);
    const int warm = 200;
    std::vector<blinkspot::Record> recs;
    for (int k = 0; k < warm + frames; ++k)
      recs.push_back(Generator::to_record(gen.frame(k), c.camera_px));
    Reconstructor rec(cfg, rig.calib);
    std::vector<FrameResult> out;
    out.reserve(64);
    std::vector<double> us;
    std::size_t regions = 0;
    double cpu_timed = 0;
    // The record a stream reader has just written (RecordReader::next() into the caller's
    // Record): copied from the pre-generated ones outside the timed call, so that it is as warm
    // in the cache as a freshly parsed record, not one of FRAMES records megabytes apart.
    blinkspot::Record current;
    for (int k = 0; k < warm + frames; ++k) {
      if (k == warm) cpu_timed = -cpu_us();
      current = recs[static_cast<std::size_t>(k)];
      const auto t0 = Clock::now();
      rec.push(current, out);
      const auto t1 = Clock::now();
      if (k >= warm) {
        us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
        regions += current.regions.size();
      }
      rec.recycle(out);  // (outside the timed call: what a streaming caller does)
    }
    cpu_timed += cpu_us();  // (includes the copies, the recycle() calls and the clock reads)
    std::sort(us.begin(), us.end());
    const double median = us[us.size() / 2], p90 = us[us.size() * 9 / 10];
    const double per_frame_regions = static_cast<double>(regions) / frames;
    const auto& st = rec.stats();
    std::printf(
        "%2dx%-5d %8.0f %10.2f %10.2f %10.1f %12.2f %11.1f%% %7d\n", c.spots, c.spots,
        per_frame_regions, median, p90, 1000.0 * median / per_frame_regions, cpu_timed / frames,
        100.0 * static_cast<double>(st.identified) / static_cast<double>(st.regions), frames);
  }
  return 0;
}
