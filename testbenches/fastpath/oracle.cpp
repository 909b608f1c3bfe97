#include "oracle.hpp"

#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace blinkspot::test {
namespace {

struct Acc {
  std::uint64_t m00 = 0, m10 = 0, m01 = 0;
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max();
  int x1 = -1, y1 = -1;
  int key_x = std::numeric_limits<int>::max();  // leftmost cell in row y1
};

std::uint32_t narrow(std::uint64_t v) {
  if (v > std::numeric_limits<std::uint32_t>::max())
    throw std::overflow_error("oracle: a moment does not fit 32 bits");
  return static_cast<std::uint32_t>(v);
}

}  // namespace

Record oracle_record(const cv::Mat& frame, int theta_b, int theta_l, std::uint32_t frame_index) {
  const int cw = frame.cols / kCellSize;
  const int ch = frame.rows / kCellSize;
  std::vector<std::uint64_t> m00(static_cast<std::size_t>(cw) * ch), m10(m00.size()),
      m01(m00.size());
  cv::Mat active(ch, cw, CV_8UC1, cv::Scalar(0));
  for (int cy = 0; cy < ch; ++cy) {
    for (int cx = 0; cx < cw; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy) * cw + cx;
      for (int y = cy * kCellSize; y < (cy + 1) * kCellSize; ++y) {
        for (int x = cx * kCellSize; x < (cx + 1) * kCellSize; ++x) {
          if (frame.at<std::uint8_t>(y, x) > theta_b) {
            m00[c] += 1;
            m10[c] += static_cast<std::uint64_t>(x);
            m01[c] += static_cast<std::uint64_t>(y);
          }
        }
      }
      if (m00[c] >= static_cast<std::uint64_t>(theta_l)) active.at<std::uint8_t>(cy, cx) = 1;
    }
  }
  cv::Mat labels;
  const int n = cv::connectedComponents(active, labels, 4, CV_32S);
  std::vector<Acc> acc(static_cast<std::size_t>(n));
  for (int cy = 0; cy < ch; ++cy) {
    for (int cx = 0; cx < cw; ++cx) {
      const int l = labels.at<int>(cy, cx);
      if (l == 0) continue;
      const std::size_t c = static_cast<std::size_t>(cy) * cw + cx;
      Acc& a = acc[l];
      a.m00 += m00[c];
      a.m10 += m10[c];
      a.m01 += m01[c];
      a.x0 = std::min(a.x0, cx);
      a.x1 = std::max(a.x1, cx);
      a.y0 = std::min(a.y0, cy);
      if (cy > a.y1) {
        a.y1 = cy;
        a.key_x = cx;
      } else if (cy == a.y1) {
        a.key_x = std::min(a.key_x, cx);
      }
    }
  }
  std::vector<int> order;
  for (int l = 1; l < n; ++l) order.push_back(l);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(acc[a].y1, acc[a].key_x) < std::tie(acc[b].y1, acc[b].key_x);
  });
  Record r;
  r.frame_index = frame_index;
  r.width = static_cast<std::uint16_t>(frame.cols);
  r.height = static_cast<std::uint16_t>(frame.rows);
  r.theta_b = static_cast<std::uint8_t>(theta_b);
  r.theta_l = static_cast<std::uint8_t>(theta_l);
  for (int l : order) {
    const Acc& a = acc[l];
    Region g;
    g.m00 = narrow(a.m00);
    g.m10 = narrow(a.m10);
    g.m01 = narrow(a.m01);
    g.cell_x0 = static_cast<std::uint16_t>(a.x0);
    g.cell_y0 = static_cast<std::uint16_t>(a.y0);
    g.cell_x1 = static_cast<std::uint16_t>(a.x1);
    g.cell_y1 = static_cast<std::uint16_t>(a.y1);
    r.regions.push_back(g);
  }
  const auto w = serialize_words(r);
  r.crc = w.back();
  return r;
}

}  // namespace blinkspot::test
