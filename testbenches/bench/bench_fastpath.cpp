// bench_fastpath: times the fast path against OpenCV on rendered blink-spot frames.
//
//   bench_fastpath [--reps N] [--warmup N] [--size N] [--fast-only]
//
// For each pattern (a 16x16 and a 32x32 grid of Gaussian spots, small and large spots mixed as
// in a blink-spot frame, on a dark noisy background) it reports the median time per frame of
//   fast         blinkspot::fast::Extractor::extract (Record, CRC included)
//   fast_words   blinkspot::fast::Extractor::extract_words (the record's words)
//   cv_thresh    cv::threshold alone (I > theta_B -> 255)
//   cv_ccl       cv::threshold + cv::connectedComponentsWithStats (4-connectivity, CV_32S,
//                CCL_DEFAULT: Spaghetti4C in OpenCV 4.6), OpenCV limited to one thread
//   cv_ccl_wu    the same with CCL_WU (SAUF)
// and the ratio cv_ccl / fast. Every repetition runs all of them on the same frame, interleaved,
// so that the machine's state is the same for each.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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

// Spots of the blink-spot pattern seen by the camera: a grid of n x n spots over the frame,
// each a Gaussian of peak ~200 with a small or a large sigma (the "blink"), jittered by up to a
// quarter of the pitch, on a background of 8..20 with noise.
cv::Mat render_spots(int size, int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  cv::Mat img(size, size, CV_32FC1);
  cv::randu(img, cv::Scalar(8), cv::Scalar(20));
  const double pitch = static_cast<double>(size) / n;
  std::uniform_real_distribution<double> jitter(-pitch / 4, pitch / 4), peak(170, 230);
  std::bernoulli_distribution large(0.5);
  const double s_small = pitch / 12, s_large = pitch / 7;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double cx = (i + 0.5) * pitch + jitter(rng), cy = (j + 0.5) * pitch + jitter(rng);
      const double s = large(rng) ? s_large : s_small, a = peak(rng);
      const int r = static_cast<int>(std::ceil(4 * s));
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
  img.convertTo(out, CV_8UC1);  // saturates
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <class F>
double time_us(F&& f) {
  const auto t0 = Clock::now();
  f();
  const auto t1 = Clock::now();
  return std::chrono::duration<double, std::micro>(t1 - t0).count();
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
  std::printf("medians in microseconds per frame\n");
  std::printf("%-8s %8s %9s %10s %10s %10s %10s %10s %9s %9s\n", "pattern", "regions", "cv_labels",
              "fast", "fast_words", "cv_thresh", "cv_ccl", "cv_ccl_wu", "ccl/fast", "thr/fast");
  blinkspot::fast::Extractor ex;
  for (int n : {16, 32}) {
    const cv::Mat img = render_spots(opt.size, n, 1000u + static_cast<std::uint32_t>(n));
    std::vector<double> t_fast, t_words, t_thr, t_ccl, t_wu;
    std::vector<std::uint32_t> words;
    cv::Mat bin, labels, stats, centroids;
    std::size_t regions = 0;
    int cv_labels = 0;
    for (int r = 0; r < opt.warmup + opt.reps; ++r) {
      const bool keep = r >= opt.warmup;
      const double a = time_us([&] {
        regions = ex.extract(img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step[0]),
                             theta_b, theta_l, 0)
                      .regions.size();
      });
      const double b = time_us([&] {
        words.clear();
        ex.extract_words(img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step[0]),
                         theta_b, theta_l, 0, words);
      });
      if (opt.fast_only) {
        if (keep) {
          t_fast.push_back(a);
          t_words.push_back(b);
        }
        continue;
      }
      const double c = time_us([&] { cv::threshold(img, bin, theta_b, 255, cv::THRESH_BINARY); });
      const double d = time_us([&] {
        cv::threshold(img, bin, theta_b, 255, cv::THRESH_BINARY);
        cv_labels = cv::connectedComponentsWithStats(bin, labels, stats, centroids, 4, CV_32S);
      });
      const double e = time_us([&] {
        cv::threshold(img, bin, theta_b, 255, cv::THRESH_BINARY);
        cv::connectedComponentsWithStats(bin, labels, stats, centroids, 4, CV_32S, cv::CCL_WU);
      });
      if (keep) {
        t_fast.push_back(a);
        t_words.push_back(b);
        t_thr.push_back(c);
        t_ccl.push_back(d);
        t_wu.push_back(e);
      }
    }
    const double mf = median(t_fast), mw = median(t_words);
    const double mt = opt.fast_only ? 0 : median(t_thr), mc = opt.fast_only ? 0 : median(t_ccl),
                 mu = opt.fast_only ? 0 : median(t_wu);
    const std::string name = std::to_string(n) + "x" + std::to_string(n);
    std::printf("%-8s %8zu %9d %10.2f %10.2f %10.2f %10.2f %10.2f %9.1f %9.2f\n", name.c_str(),
                regions, cv_labels - 1, mf, mw, mt, mc, mu, mc / mf, mt / mf);
    // Minima: the least disturbed repetition (for comparing builds on a shared machine).
    auto mn = [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); };
    std::printf("%-8s %8s %9s %10.2f %10.2f", (name + " min").c_str(), "", "", mn(t_fast),
                mn(t_words));
    if (!opt.fast_only) std::printf(" %10.2f %10.2f %10.2f", mn(t_thr), mn(t_ccl), mn(t_wu));
    std::printf("\n");
  }
  return 0;
}
