// reconstruct.hpp: the host pipeline of seed section 4.2.1 (3), frame by frame: column
// assignment, tracking, frame order, blink states, ID decoding, space- and time-domain checks,
// triangulation. Feed records (or spot lists) in frame order; each frame comes back once its
// IDs are final, K_f frames later (K_f = 0: at once).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "blinkspot/host/calibration.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/record.hpp"

namespace blinkspot::host {

// One region as the tracker sees it: centroid (Eq. 4.12) as measured, in camera pixels
// (distorted), size S = M00 (Eq. 4.11), and the number of cell rows (4 pixels each) its cell
// bounding box spans along Y, cell_y1 - cell_y0 + 1 (0: unknown, e.g. a hand-made spot list).
struct Spot {
  double x = 0.0;
  double y = 0.0;
  double size = 0.0;
  int cell_rows = 0;
};

// Spot from a record entry: (m10 / m00, m01 / m00), m00, cell_y1 - cell_y0 + 1.
Spot spot_from_region(const Region& r);
// spot_from_region() for regions[0 .. n): the spots' x, y, size and cell_rows into four arrays
// of n; returns the sum of the sizes (exact: integers below 2^53). Eight regions per step with
// AVX-512F where the CPU has it, else two with SSE2, bit for bit spot_from_region()'s results.
double spots_from_regions(const Region* regions, std::size_t n, double* x, double* y, double* size,
                          int* cell_rows);
// spots_from_regions()'s paths, widest last: one region at a time, two per step, eight.
enum class SpotPath { kScalar, kSse2, kAvx512 };
// The widest path this CPU runs (the one spots_from_regions() takes).
SpotPath spots_from_regions_path();
// spots_from_regions() on `path`, or on the widest this CPU runs if that is narrower (for the
// tests of each path).
double spots_from_regions_on(SpotPath path, const Region* regions, std::size_t n, double* x,
                             double* y, double* size, int* cell_rows);

struct SpotResult {
  int region = -1;   // index of the region in its frame's record (or spot list)
  double x_c = 0.0;  // measured centroid, camera pixels
  double y_c = 0.0;
  double size = 0.0;  // S (m00)
  int xi = -1;        // column (Eq. 4.13); -1: in no column
  int eta = -1;       // row ID q* (Eq. 4.23); -1: not identified
  bool has_point = false;
  cv::Vec3d point;        // (x, y, z) in mm, calibration world frame
  double residual = 0.0;  // RMS reprojection error of the point, pixels
  bool identified() const { return xi >= 0 && eta >= 0; }
};

struct FrameResult {
  std::uint32_t frame_index = 0;
  int tau = -1;          // frame order τ(k) (Eq. 4.17); -1 before the first start-bit frame
  bool complete = true;  // the record had no trailer flag
  std::vector<SpotResult> spots;  // every region of the frame, in record order
  std::size_t identified_count() const;
};

struct ReconstructStats {
  std::uint64_t frames = 0;
  std::uint64_t regions = 0;
  std::uint64_t identified = 0;      // regions with an ID
  std::uint64_t points = 0;          // of those, triangulated
  std::uint64_t dropped_frames = 0;  // gaps in frame_index
  std::uint64_t start_frames = 0;    // start-bit frames detected (Eq. 4.17)
  std::uint64_t missed_starts = 0;   // cycles whose start-bit frame was not detected
  std::uint64_t duplicate_ids = 0;   // IDs withdrawn because two regions claimed them
  // IDs withdrawn because the region's size contradicts the blink state its ID expects in its
  // frame (a fragment cut by a depth edge, a neighbour's spot on the track; docs/host.md T13),
  // or by the other region tests T14, T16, T17, T19, T20 and T22 (off its spot's epipolar line)
  std::uint64_t inconsistent_ids = 0;
};

class Reconstructor {
 public:
  // Full pipeline with triangulation. Columns and row order come from the configuration, or
  // from the calibration where the configuration says "derive" (column_pitch = 0, row_order =
  // 0). Throws std::invalid_argument on an inconsistent configuration.
  Reconstructor(const HostConfig& config, const Calibration& calibration);
  // IDs only (no 3D points): needs column_pitch > 0 and row_order != 0 in the configuration.
  explicit Reconstructor(const HostConfig& config);
  ~Reconstructor();
  Reconstructor(Reconstructor&&) noexcept;
  Reconstructor& operator=(Reconstructor&&) noexcept;

  // Appends to `out` the frames whose IDs are now final (none, one, or several after a gap).
  void push(const Record& record, std::vector<FrameResult>& out);
  void push_spots(std::uint32_t frame_index, const std::vector<Spot>& spots, bool complete,
                  std::vector<FrameResult>& out);
  // End of stream: the frames still waiting for their future frames, with what there is.
  void flush(std::vector<FrameResult>& out);
  // Empties `done` (results the caller has finished with), keeping their spot arrays for later
  // frames: a caller that hands its results back instead of clearing them makes a steady stream
  // allocate nothing per frame. Optional; any results may be handed back, in any order.
  void recycle(std::vector<FrameResult>& done);

  // X_c^xi of every column at camera row y (undistorted pixels).
  double column_x(int xi, double y) const;
  int row_order() const;
  int latency_frames() const;
  const ReconstructStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace blinkspot::host
