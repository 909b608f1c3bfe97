// scene_reference_check: how far the renderer's fast image formation (corner rays on a 4-pixel
// grid, interpolation inside one surface, blocks and pixels settled as uniform, 8 x 8 area
// samples at pattern edges, 4 x 4 ray casts at silhouettes) is from the area integral it stands
// for. For each chosen frame it renders the frame as usual and again with
// Renderer::render_reference (every pixel ray cast at S x S sub-samples), and compares the two
// noise-free radiance images: the DN differences, and the pixels whose binary value at the
// pipeline's theta_B differs, since those are what move a spot's binary centroid
// (docs/scene.md, "Reference rendering"; docs/results/renderer.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "blinkspot/host/args.hpp"
#include "blinkspot/params.hpp"
#include "blinkspot/scene/patterns.hpp"
#include "blinkspot/scene/renderer.hpp"
#include "blinkspot/scene/scene.hpp"

namespace {

using namespace blinkspot;

constexpr const char* kUsage =
    "usage: scene_reference_check --scene FILE|NAME --frames K[,K...] [--samples S]\n"
    "                             [--roi X,Y,W,H] [--speed M/S] [--threads N] [--theta-b N]\n"
    "                             [--dump]\n"
    "  Renders each frame K of the scene with the normal renderer and with the reference\n"
    "  (every pixel ray cast at S x S sub-samples, default 16) and prints, per frame and in\n"
    "  total, the radiance differences in DN (mean |d|, RMS, p99, max, pixels over 2 DN) and\n"
    "  the pixels whose binary value at theta_B (default the pipeline's 50) differs.\n"
    "  --dump also prints every pixel of the region as FAST/REFERENCE (use a small --roi).\n";

constexpr int kDefaultSamples = 16;
constexpr double kLargeDn = 2.0;  // "over 2 DN": beyond the read noise's 1.5 DN sigma

struct Stats {
  std::vector<float> abs_diff;
  double sum_sq = 0;
  long over = 0;
  long binary = 0;
  int max_x = -1, max_y = -1, max_k = -1;
  float max = 0, max_ref = 0, max_fast = 0;
  void add(int k, int x, int y, float fast, float ref, double theta_b) {
    const float d = std::abs(fast - ref);
    abs_diff.push_back(d);
    sum_sq += static_cast<double>(d) * d;
    if (d > kLargeDn) ++over;
    // The pipeline compares the 8-bit pixel with theta_B (I > theta_B); noise aside, the
    // rounded radiance is that pixel.
    if ((std::lround(fast) > theta_b) != (std::lround(ref) > theta_b)) ++binary;
    if (d > max) max = d, max_x = x, max_y = y, max_k = k, max_ref = ref, max_fast = fast;
  }
  void print(const char* what) {
    if (abs_diff.empty()) return;
    std::vector<float> v = abs_diff;
    const size_t n = v.size();
    const size_t p99 = std::min(n - 1, n * 99 / 100);
    std::nth_element(v.begin(), v.begin() + static_cast<long>(p99), v.end());
    double sum = 0;
    for (float d : abs_diff) sum += d;
    std::printf(
        "%s: %zu pixels, mean |d| %.4f DN, RMS %.4f DN, p99 %.3f DN, max %.2f DN (frame %d, "
        "pixel %d,%d: fast %.2f, reference %.2f), over %.0f DN: %ld (%.4f %%), binary value "
        "differs: %ld (%.4f %%)\n",
        what, n, sum / n, std::sqrt(sum_sq / n), static_cast<double>(v[p99]), max, max_k, max_x,
        max_y, max_fast, max_ref, kLargeDn, over, 100.0 * over / n, binary, 100.0 * binary / n);
  }
};

std::vector<int> parse_list(const std::string& s, const char* what) {
  std::vector<int> out;
  size_t pos = 0;
  while (pos <= s.size()) {
    const size_t comma = std::min(s.find(',', pos), s.size());
    out.push_back(host::parse_int(what, s.substr(pos, comma - pos), 0, 1 << 30));
    pos = comma + 1;
  }
  return out;
}

int run(int argc, char** argv) {
  std::string scene_arg;
  std::vector<int> frames, roi;
  int samples = kDefaultSamples, threads = 1;
  bool dump = false;
  double speed = std::nan("");
  double theta_b = kDefaultThetaB;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw host::UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--scene") {
      scene_arg = value();
    } else if (a == "--frames") {
      frames = parse_list(value(), "--frames");
    } else if (a == "--samples") {
      samples = host::parse_int("--samples", value(), 1, 64);
    } else if (a == "--roi") {
      roi = parse_list(value(), "--roi");
      if (roi.size() != 4) throw host::UsageError("--roi needs X,Y,W,H");
    } else if (a == "--speed") {
      speed = host::parse_number("--speed", value(), 0.0, 100.0);
    } else if (a == "--threads") {
      threads = host::parse_int("--threads", value(), 1, 64);
    } else if (a == "--dump") {
      dump = true;
    } else if (a == "--theta-b") {
      theta_b = host::parse_int("--theta-b", value(), 0, 255);
    } else {
      throw host::UsageError("unknown argument " + a);
    }
  }
  if (scene_arg.empty() || frames.empty()) throw host::UsageError("need --scene and --frames");
  scene::Scene s = scene::resolve_scene(scene_arg);
  if (!std::isnan(speed)) s.set_speed(speed);
  s.render.threads = threads;
  const std::vector<cv::Mat> seq = scene::pattern_sequence(s, s.pattern.type);
  scene::Renderer r(s);
  const cv::Rect area = roi.empty()
                            ? cv::Rect(0, 0, r.module().camera.width, r.module().camera.height)
                            : cv::Rect(roi[0], roi[1], roi[2], roi[3]);
  const cv::Rect image(0, 0, r.module().camera.width, r.module().camera.height);
  if (area.width <= 0 || area.height <= 0 || (area & image) != area)
    throw host::UsageError("--roi must be a non-empty part of the " + std::to_string(image.width) +
                           "x" + std::to_string(image.height) + " image");
  Stats total;
  cv::Mat img;
  for (int k : frames) {
    if (k >= s.frames)
      throw host::UsageError("frame " + std::to_string(k) + " is past the scene's " +
                             std::to_string(s.frames) + " frames");
    const cv::Mat& pattern = seq[static_cast<size_t>(k) % seq.size()];
    r.render(k, pattern, img);
    const cv::Mat fast = r.last_radiance()(area).clone();
    const auto t0 = std::chrono::steady_clock::now();
    const cv::Mat ref = r.render_reference(k, pattern, area, samples);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Stats frame;
    if (dump)
      for (int y = 0; y < area.height; ++y) {
        for (int x = 0; x < area.width; ++x)
          std::printf("%6.1f/%-6.1f", fast.at<float>(y, x), ref.at<float>(y, x));
        std::printf("\n");
      }
    for (int y = 0; y < area.height; ++y)
      for (int x = 0; x < area.width; ++x) {
        const float f = fast.at<float>(y, x), g = ref.at<float>(y, x);
        frame.add(k, area.x + x, area.y + y, f, g, theta_b);
        total.add(k, area.x + x, area.y + y, f, g, theta_b);
      }
    const std::string what = "frame " + std::to_string(k) + " (reference " +
                             std::to_string(samples) + "x" + std::to_string(samples) + ", " +
                             std::to_string(static_cast<int>(secs)) + " s)";
    frame.print(what.c_str());
    std::fflush(stdout);
  }
  if (frames.size() > 1) total.print("all frames");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const host::UsageError& e) {
    std::fprintf(stderr, "scene_reference_check: %s\n\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene_reference_check: %s\n", e.what());
    return 1;
  }
}
