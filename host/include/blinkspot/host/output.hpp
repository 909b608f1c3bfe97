// output.hpp: the files `blinkspot reconstruct` writes: the point CSV (docs/interfaces.md
// section 4.3), PLY point clouds and overlay images.
#pragma once

#include <cstdio>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "blinkspot/host/output_file.hpp"
#include "blinkspot/host/reconstruct.hpp"

namespace blinkspot::host {

inline constexpr const char* kPointCsvHeader = "frame,xi,eta,x_c,y_c,size,x,y,z,residual";

// Streams identified spots to a CSV file, header first. Every write and close() is checked
// (output_file.hpp): errors name the file and the system's reason. The file is written as
// PATH.partial and renamed over PATH only by a close() that succeeds (OutputFile::Mode::replace):
// a writer destroyed unclosed (a failed run) leaves an earlier PATH as it was.
class PointCsvWriter {
 public:
  explicit PointCsvWriter(const std::string& path);  // throws std::runtime_error
  ~PointCsvWriter();
  PointCsvWriter(const PointCsvWriter&) = delete;
  PointCsvWriter& operator=(const PointCsvWriter&) = delete;
  // One line per identified spot with a point (docs/interfaces.md section 4.3).
  void write(const FrameResult& frame);
  void close();

 private:
  OutputFile f_;
};

struct PlyPoint {
  cv::Vec3f p;
  std::uint32_t frame;
  std::uint8_t xi;
  std::uint8_t eta;
  float residual;
};

// Binary little-endian PLY: float x, y, z, then uint frame, uchar xi, eta, float residual as
// extra vertex properties (MeshLab, CloudCompare and Open3D read them or skip them). Checked
// like write_file (output_file.hpp).
void write_ply(const std::string& path, const std::vector<PlyPoint>& points);
void append_ply_points(const FrameResult& frame, std::vector<PlyPoint>& points);

// The camera frame (8-bit gray, or empty: a black image of `size`) with each region's box
// and centroid drawn, identified ones labelled "xi,eta".
cv::Mat draw_overlay(const cv::Mat& frame, cv::Size size, const FrameResult& result,
                     const blinkspot::Record* record);

}  // namespace blinkspot::host
