#include "blinkspot/host/output.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "blinkspot/params.hpp"

namespace blinkspot::host {

PointCsvWriter::PointCsvWriter(const std::string& path) : f_(path, OutputFile::Mode::replace) {
  f_.printf("%s\n", kPointCsvHeader);
}

PointCsvWriter::~PointCsvWriter() = default;

void PointCsvWriter::write(const FrameResult& frame) {
  for (const SpotResult& s : frame.spots) {
    if (!s.identified() || !s.has_point) continue;
    // %.17g would round-trip doubles, but micrometres and millipixels are far below the
    // measurement's noise, so the file stays readable.
    f_.printf("%u,%d,%d,%.4f,%.4f,%.0f,%.4f,%.4f,%.4f,%.5f\n", frame.frame_index, s.xi, s.eta,
              s.x_c, s.y_c, s.size, s.point(0), s.point(1), s.point(2), s.residual);
  }
}

void PointCsvWriter::close() { f_.close(); }

void append_ply_points(const FrameResult& frame, std::vector<PlyPoint>& points) {
  for (const SpotResult& s : frame.spots) {
    if (!s.identified() || !s.has_point) continue;
    points.push_back(
        PlyPoint{cv::Vec3f(static_cast<float>(s.point(0)), static_cast<float>(s.point(1)),
                           static_cast<float>(s.point(2))),
                 frame.frame_index, static_cast<std::uint8_t>(s.xi),
                 static_cast<std::uint8_t>(s.eta), static_cast<float>(s.residual)});
  }
}

namespace {

template <typename T>
void put(std::string& out, T v) {
  // PLY binary_little_endian; every supported host is little-endian (x86-64, AArch64).
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  out.append(b, sizeof v);
}

}  // namespace

void write_ply(const std::string& path, const std::vector<PlyPoint>& points) {
  char header[512];
  std::snprintf(header, sizeof header,
                "ply\nformat binary_little_endian 1.0\ncomment blinkspot reconstruct, mm\n"
                "element vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
                "property uint frame\nproperty uchar xi\nproperty uchar eta\n"
                "property float residual\nend_header\n",
                points.size());
  std::string out = header;
  constexpr std::size_t kVertexBytes = 4 * 3 + 4 + 1 + 1 + 4;
  out.reserve(out.size() + points.size() * kVertexBytes);
  for (const PlyPoint& p : points) {
    put(out, p.p(0));
    put(out, p.p(1));
    put(out, p.p(2));
    put(out, p.frame);
    put(out, p.xi);
    put(out, p.eta);
    put(out, p.residual);
  }
  write_file(path, out);
}

cv::Mat draw_overlay(const cv::Mat& frame, cv::Size size, const FrameResult& result,
                     const Record* record) {
  cv::Mat bgr;
  if (frame.empty()) {
    bgr = cv::Mat(size, CV_8UC3, cv::Scalar::all(0));
  } else if (frame.channels() == 1) {
    cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = frame.clone();
  }
  const cv::Scalar identified(0, 255, 0), column_only(0, 200, 255), stray(0, 0, 255);
  for (const SpotResult& s : result.spots) {
    const cv::Scalar colour = s.identified() ? identified : (s.xi >= 0 ? column_only : stray);
    if (record && s.region >= 0 && static_cast<std::size_t>(s.region) < record->regions.size()) {
      const Region& g = record->regions[static_cast<std::size_t>(s.region)];
      cv::rectangle(bgr, cv::Point(g.cell_x0 * kCellSize, g.cell_y0 * kCellSize),
                    cv::Point((g.cell_x1 + 1) * kCellSize - 1, (g.cell_y1 + 1) * kCellSize - 1),
                    colour, 1);
    }
    const cv::Point c(static_cast<int>(std::lround(s.x_c)), static_cast<int>(std::lround(s.y_c)));
    cv::drawMarker(bgr, c, colour, cv::MARKER_CROSS, 5, 1);
    if (s.identified())
      cv::putText(bgr, std::to_string(s.xi) + "," + std::to_string(s.eta), c + cv::Point(4, -3),
                  cv::FONT_HERSHEY_PLAIN, 0.7, identified, 1, cv::LINE_AA);
  }
  cv::putText(
      bgr, "frame " + std::to_string(result.frame_index) + " tau " + std::to_string(result.tau),
      cv::Point(4, 12), cv::FONT_HERSHEY_PLAIN, 0.9, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return bgr;
}

}  // namespace blinkspot::host
