#include "blinkspot/scene/patterns.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <utility>

namespace blinkspot::scene {

namespace {
constexpr std::uint8_t kLit = 255;
}

host::PatternParams host_pattern_params(const Scene& s) {
  host::PatternParams p;
  p.spots_x = s.pattern.spots_x;
  p.spots_y = s.pattern.spots_y;
  p.w_small = s.pattern.w_small;
  p.w_large = s.pattern.w_large;
  p.interval_x = s.pattern.interval_x;
  p.interval_y = s.pattern.interval_y;
  p.projector_width = s.module.projector_width;
  p.projector_height = s.module.projector_height;
  host::validate(p);
  return p;
}

std::string pattern_mismatch(const Scene& s, const host::PatternParams& config) {
  const host::PatternParams p = host_pattern_params(s);
  const std::pair<const char*, std::pair<int, int>> fields[] = {
      {"pattern.spots_x", {p.spots_x, config.spots_x}},
      {"pattern.spots_y", {p.spots_y, config.spots_y}},
      {"pattern.w_small", {p.w_small, config.w_small}},
      {"pattern.w_large", {p.w_large, config.w_large}},
      {"pattern.interval_x", {p.interval_x, config.interval_x}},
      {"pattern.interval_y", {p.interval_y, config.interval_y}},
      {"pattern.projector_width", {p.projector_width, config.projector_width}},
      {"pattern.projector_height", {p.projector_height, config.projector_height}}};
  for (const auto& [name, v] : fields)
    if (v.first != v.second)
      return std::string(name) + " is " + std::to_string(v.second) + ", the scene's " +
             std::to_string(v.first);
  // The scene's grid is centred; the configuration may place it explicitly at the same spot.
  const cv::Point a = host::first_spot_center(p), b = host::first_spot_center(config);
  if (a != b)
    return "pattern.first_x/first_y put spot (0, 0) at (" + std::to_string(b.x) + ", " +
           std::to_string(b.y) + "), the scene's at (" + std::to_string(a.x) + ", " +
           std::to_string(a.y) + ")";
  return "";
}

std::vector<SpotDef> spot_defs(const Scene& s) {
  const host::PatternParams p = host_pattern_params(s);
  std::vector<SpotDef> out;
  for (int eta = 0; eta < p.spots_y; ++eta)
    for (int xi = 0; xi < p.spots_x; ++xi) {
      const cv::Point2d c = host::spot_center(p, xi, eta);
      out.push_back(SpotDef{xi, eta, c.x, c.y});
    }
  return out;
}

cv::Mat msp_pattern(const Scene& s) {
  const int w = s.pattern.w_small;
  cv::Mat img = cv::Mat::zeros(s.module.projector_height, s.module.projector_width, CV_8UC1);
  for (const SpotDef& d : spot_defs(s)) {
    const int x = static_cast<int>(d.u), y = static_cast<int>(d.v);
    cv::rectangle(img, cv::Point(x - w, y - w), cv::Point(x + w, y + w), cv::Scalar(kLit),
                  cv::FILLED);
  }
  return img;
}

std::vector<cv::Mat> gray_patterns(const Scene& s) {
  const int bits = s.pattern.gray_bits;
  if (bits < 1 || (1 << bits) < s.module.projector_height)
    throw std::invalid_argument("gray_bits too small to code every projector row");
  std::vector<cv::Mat> out;
  for (int i = 0; i < bits; ++i) {
    cv::Mat img(s.module.projector_height, s.module.projector_width, CV_8UC1);
    for (int v = 0; v < img.rows; ++v) {
      const unsigned g = host::gray_encode(static_cast<unsigned>(v));
      img.row(v).setTo(((g >> (bits - 1 - i)) & 1u) ? kLit : 0);
    }
    out.push_back(img);
  }
  return out;
}

std::vector<cv::Mat> pattern_sequence(const Scene& s, const std::string& method) {
  if (method == "bsp") return host::render_patterns(host_pattern_params(s));
  if (method == "msp") return {msp_pattern(s)};
  if (method == "gs") return gray_patterns(s);
  throw std::invalid_argument("unknown pattern type '" + method + "' (bsp, msp, gs)");
}

}  // namespace blinkspot::scene
