// bench_fastpath: times the fast path against OpenCV on rendered blink-spot frames.
//
//   bench_fastpath [--reps N] [--warmup N] [--size N] [--fast-only]
//
// For each pattern (a 16x16 and a 32x32 grid of Gaussian spots, small and large spots mixed as
// in a blink-spot frame, on a dark noisy background) it reports the time per frame of
//   fast         blinkspot::fast::Extractor::extract (Record, CRC included)
//   fast_words   blinkspot::fast::Extractor::extract_words (the record's words)
//   cv_thresh    cv::threshold alone (I > theta_B -> 255)
//   cv_ccl       cv::threshold + cv::connectedComponentsWithStats (4-connectivity, CV_32S,
//                CCL_DEFAULT: Spaghetti4C in OpenCV 4.6), OpenCV limited to one thread
//   cv_ccl_wu    the same with CCL_WU (SAUF)
// and the ratios cv_ccl / fast and cv_thresh / fast: the median and minimum of the wall time and
// the median of the thread's CPU time (which leaves out preemption on a shared machine). Every
// repetition runs all methods on the same frame in a random order, so that each sees on average
// the same cache state. --fast-only times the fast path alone (warm caches).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "blinkspot/fast_path.hpp"
#include "blinkspot/params.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  int reps = 2000;
  int warmup = 200;
  int size = blinkspot::kDefaultSize;
  bool fast_only = false;  // time the fast path alone (no OpenCV in between: warm caches)
};

// The look of a blink-spot frame (camera view of the projected spots): a grid of n x n spots over
// the frame, each a Gaussian whose sigma is small or large (the "blink", 50 % each), jittered by
// up to a quarter of the pitch, on a noisy dark background.
struct SpotLook {
  double background_lo = 8, background_hi = 20;  // uniform noise, grey levels
  double peak_lo = 170, peak_hi = 230;           // spot peak above background
  double pitch_per_small_sigma = 12;             // sigma = pitch / this
  double pitch_per_large_sigma = 7;
  double jitter_per_pitch = 0.25;
  double extent_sigmas = 4;  // rendered out to this many sigmas
};

cv::Mat render_spots(int size, int n, std::uint32_t seed, const SpotLook& look = SpotLook{}) {
  std::mt19937 rng(seed);
  cv::Mat img(size, size, CV_32FC1);
  cv::randu(img, cv::Scalar(look.background_lo), cv::Scalar(look.background_hi));
  const double pitch = static_cast<double>(size) / n;
  const double jit = pitch * look.jitter_per_pitch;
  std::uniform_real_distribution<double> jitter(-jit, jit), peak(look.peak_lo, look.peak_hi);
  std::bernoulli_distribution large(0.5);
  const double s_small = pitch / look.pitch_per_small_sigma;
  const double s_large = pitch / look.pitch_per_large_sigma;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double cx = (i + 0.5) * pitch + jitter(rng), cy = (j + 0.5) * pitch + jitter(rng);
      const double s = large(rng) ? s_large : s_small, a = peak(rng);
      const int r = static_cast<int>(std::ceil(look.extent_sigmas * s));
      for (int y = std::max(0, static_cast<int>(cy) - r);
           y <= std::min(size - 1, static_cast<int>(cy) + r); ++y)
        for (int x = std::max(0, static_cast<int>(cx) - r);
             x <= std::min(size - 1, static_cast<int>(cx) + r); ++x) {
          const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
          img.at<float>(y, x) += static_cast<float>(a * std::exp(-d2 / (2 * s * s)));
        }
    }
  }
  cv::Mat out;
  img.convertTo(out, CV_8UC1);  // rounds and saturates
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Timing {
  double wall_us;
  double cpu_us;  // this thread's CPU time: excludes time the thread was preempted
};

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

template <class F>
Timing time_us(F&& f) {
  const double c0 = thread_cpu_us();
  const auto t0 = Clock::now();
  f();
  const auto t1 = Clock::now();
  const double c1 = thread_cpu_us();
  return {std::chrono::duration<double, std::micro>(t1 - t0).count(), c1 - c0};
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--fast-only") {
      opt.fast_only = true;
    } else if ((a == "--reps" || a == "--warmup" || a == "--size") && i + 1 < argc) {
      const int v = std::atoi(argv[++i]);
      (a == "--reps" ? opt.reps : a == "--warmup" ? opt.warmup : opt.size) = v;
    } else {
      std::fprintf(stderr,
                   "usage: bench_fastpath [--reps N] [--warmup N] [--size N] [--fast-only]\n");
      return 2;
    }
  }
  opt.reps = std::max(1, opt.reps);
  cv::setNumThreads(1);
  const int theta_b = blinkspot::kDefaultThetaB, theta_l = blinkspot::kDefaultThetaL;
  std::printf(
      "bench_fastpath: %dx%d frames, theta_b %d, theta_l %d, %d repetitions (+%d warm-up)\n",
      opt.size, opt.size, theta_b, theta_l, opt.reps, opt.warmup);
  std::printf(
      "OpenCV %s, cv::getNumThreads() = %d; connectedComponentsWithStats(connectivity 4, "
      "CV_32S, CCL_DEFAULT = Spaghetti4C in OpenCV 4.6, sequential with one thread)\n",
      CV_VERSION, cv::getNumThreads());
  std::printf(
      "microseconds per frame: median and minimum of wall time, median of the thread's CPU time\n"
      "(on a shared machine the CPU time leaves out the time the process was preempted)\n");
  std::printf("%-14s %6s %8s %9s %10s %10s %10s %10s %10s %9s %9s\n", "pattern", "runs", "regions",
              "cv_labels", "fast", "fast_words", "cv_thresh", "cv_ccl", "cv_ccl_wu", "ccl/fast",
              "thr/fast");
  blinkspot::fast::Extractor ex;
  for (int n : {16, 32}) {
    const cv::Mat img = render_spots(opt.size, n, 1000u + static_cast<std::uint32_t>(n));
    std::vector<std::uint32_t> words;
    cv::Mat bin, labels, stats, centroids;
    std::size_t regions = 0;
    blinkspot::Record rec;
    int cv_labels = 0;
    // The methods, run in a new random order in every repetition so that each is measured as
    // often after each other one (the caches hold whatever the previous method left).
    const std::function<void()> methods[] = {
        [&] {
          rec = ex.extract(img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step[0]),
                           theta_b, theta_l, 0);
          regions = rec.regions.size();
        },
        [&] {
          words.clear();
          ex.extract_words(img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step[0]),
                           theta_b, theta_l, 0, words);
        },
        [&] { cv::threshold(img, bin, theta_b, 255, cv::THRESH_BINARY); },
        [&] {
          cv::threshold(img, bin, theta_b, 255, cv::THRESH_BINARY);
          cv_labels = cv::connectedComponentsWithStats(bin, labels, stats, centroids, 4, CV_32S);
        },
        [&] {
          cv::threshold(img, bin, theta_b, 255, cv::THRESH_BINARY);
          cv::connectedComponentsWithStats(bin, labels, stats, centroids, 4, CV_32S, cv::CCL_WU);
        }};
    constexpr int kMethods = static_cast<int>(std::size(methods));
    std::vector<double> wall[kMethods], cpu[kMethods];
    const int count = opt.fast_only ? 2 : kMethods;
    std::mt19937 shuffle_rng(7);
    std::vector<int> perm(static_cast<std::size_t>(count));
    for (int r = 0; r < opt.warmup + opt.reps; ++r) {
      for (int k = 0; k < count; ++k) perm[static_cast<std::size_t>(k)] = k;
      std::shuffle(perm.begin(), perm.end(), shuffle_rng);
      for (int k = 0; k < count; ++k) {
        const int m = perm[static_cast<std::size_t>(k)];
        const Timing t = time_us(methods[m]);
        if (r >= opt.warmup) {
          wall[m].push_back(t.wall_us);
          cpu[m].push_back(t.cpu_us);
        }
      }
    }
    auto minimum = [](std::vector<double> v) { return *std::min_element(v.begin(), v.end()); };
    const std::string name = std::to_string(n) + "x" + std::to_string(n);
    const char* kinds[] = {" wall median", " wall min", " cpu median"};
    for (int kind = 0; kind < 3; ++kind) {
      double v[kMethods] = {};
      for (int m = 0; m < count; ++m)
        v[m] = kind == 1 ? minimum(wall[m]) : median(kind == 0 ? wall[m] : cpu[m]);
      if (kind == 0)
        std::printf("%-14s %6zu %8zu %9d", (name + kinds[kind]).c_str(), ex.last_run_count(),
                    regions, cv_labels - 1);
      else
        std::printf("%-14s %6s %8s %9s", (name + kinds[kind]).c_str(), "", "", "");
      for (int m = 0; m < kMethods; ++m) std::printf(" %10.2f", v[m]);
      if (!opt.fast_only) std::printf(" %9.1f %9.2f", v[3] / v[0], v[2] / v[0]);
      std::printf("\n");
    }
  }
  return 0;
}
