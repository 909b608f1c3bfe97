// plot.cpp: minimal x-y plots drawn with OpenCV, for docs/results (no plotting stack needed).
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "blinkspot/host/output_file.hpp"
#include "blinkspot/scene/evaluate.hpp"

namespace blinkspot::scene {
namespace {

// Canvas layout in pixels.
constexpr int kW = 900, kH = 580, kLeft = 80, kRight = 200, kTop = 70, kBottom = 60;
constexpr int kTicks = 6;
const cv::Scalar kInk(0, 0, 0), kGrid(225, 225, 225), kPaper(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.5;

// A "nice" tick step (1, 2 or 5 times a power of ten) for the range.
double nice_step(double range) {
  const double raw = range / kTicks, mag = std::pow(10, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
  return b;
}

}  // namespace

void write_plot(const std::string& path, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<PlotSeries>& series) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series)
    for (const auto& p : s.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
    }
  if (!(x0 <= x1)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-9) x1 = x0 + 1;
  if (y1 - y0 < 1e-9) y1 = y0 + 1;
  const double xs = nice_step(x1 - x0), ys = nice_step(y1 - y0);
  x0 = std::floor(x0 / xs) * xs, x1 = std::ceil(x1 / xs) * xs;
  y0 = std::floor(y0 / ys) * ys, y1 = std::ceil(y1 / ys) * ys;
  cv::Mat img(kH, kW, CV_8UC3, kPaper);
  const int pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  auto px = [&](const cv::Point2d& p) {
    return cv::Point(kLeft + static_cast<int>(std::lround((p.x - x0) / (x1 - x0) * pw)),
                     kTop + ph - static_cast<int>(std::lround((p.y - y0) / (y1 - y0) * ph)));
  };
  for (double x = x0; x <= x1 + xs / 2; x += xs) {
    const cv::Point a = px({x, y0}), b = px({x, y1});
    cv::line(img, a, b, kGrid);
    cv::putText(img, fmt(x), a + cv::Point(-12, 20), kFont, kFontScale, kInk);
  }
  for (double y = y0; y <= y1 + ys / 2; y += ys) {
    const cv::Point a = px({x0, y}), b = px({x1, y});
    cv::line(img, a, b, kGrid);
    cv::putText(img, fmt(y), a + cv::Point(-50, 5), kFont, kFontScale, kInk);
  }
  cv::rectangle(img, cv::Point(kLeft, kTop), cv::Point(kLeft + pw, kTop + ph), kInk);
  cv::putText(img, title, cv::Point(kLeft, kTop - 40), kFont, 0.6, kInk, 1, cv::LINE_AA);
  cv::putText(img, x_label, cv::Point(kLeft + pw / 2 - 60, kH - 15), kFont, kFontScale, kInk, 1,
              cv::LINE_AA);
  cv::putText(img, y_label, cv::Point(8, kTop - 12), kFont, kFontScale, kInk, 1, cv::LINE_AA);
  int legend_y = kTop + 10;
  for (const auto& s : series) {
    std::vector<cv::Point> pts;
    for (const auto& p : s.points)
      if (std::isfinite(p.x) && std::isfinite(p.y)) pts.push_back(px(p));
    if (s.line)
      for (size_t i = 1; i < pts.size(); ++i) {
        if (!s.dashed) {
          cv::line(img, pts[i - 1], pts[i], s.colour, 2, cv::LINE_AA);
          continue;
        }
        const cv::Point2d a = pts[i - 1], b = pts[i];
        const double len = cv::norm(b - a);
        constexpr double kDash = 8;
        for (double t = 0; t < len; t += 2 * kDash) {
          const double t2 = std::min(len, t + kDash);
          cv::line(img, a + (b - a) * (t / len), a + (b - a) * (t2 / len), s.colour, 2,
                   cv::LINE_AA);
        }
      }
    if (s.markers)
      for (const auto& p : pts) cv::circle(img, p, s.marker, s.colour, cv::FILLED, cv::LINE_AA);
    const cv::Point l(kLeft + pw + 15, legend_y);
    if (s.dashed) {
      cv::line(img, l, l + cv::Point(8, 0), s.colour, 2, cv::LINE_AA);
      cv::line(img, l + cv::Point(16, 0), l + cv::Point(25, 0), s.colour, 2, cv::LINE_AA);
    } else if (s.line) {
      cv::line(img, l, l + cv::Point(25, 0), s.colour, 2, cv::LINE_AA);
    }
    if (s.markers) cv::circle(img, l + cv::Point(12, 0), 3, s.colour, cv::FILLED);
    cv::putText(img, s.name, l + cv::Point(32, 5), kFont, kFontScale, kInk, 1, cv::LINE_AA);
    legend_y += 22;
  }
  host::write_image_file(path, img);
}

}  // namespace blinkspot::scene
