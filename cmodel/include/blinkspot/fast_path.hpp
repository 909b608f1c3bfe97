// fast_path.hpp: the frame-level fast path. Takes a whole 8-bit frame and gives the frame record
// that the pipeline (RTL and cycle model) emits for it, byte for byte: the same cell arithmetic
// (cell_math.hpp), 4-connected regions of active cells, the region order of
// docs/interfaces.md section 2.1, the record layout of record.hpp. Never sets a trailer flag: it
// has no label limit, no output FIFO and no throughput envelope.
//
// Written for speed: per cell row, one pass over its 4 pixel lines (AVX2 32 pixels at a time
// without a branch, or SSE2 16 pixels at a time with dark groups skipped) gives the
// per-pixel-column sums and the active-cell bitmap; the runs of active cells are read from the
// bitmap (starts and ends in one loop per bitmap word), and each run is joined to the previous
// row's runs it touches (found by popcount on that row's run starts and ends) with a union-find
// over runs (a class's root is its first run; merged classes fold their sums into the winner),
// its moments (SAD over the column sums) added to its root at once: an add of the sums and a
// max of the bounds, which also keeps the region's key run (its leftmost run in its last row).
// After the last row the key runs are flagged, and the regions listed in key order, which is the
// record order, without a sort.
// CRC by carry-less multiply where the CPU has it (table otherwise).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "blinkspot/record.hpp"

namespace blinkspot::fast {

// Throws std::invalid_argument naming the bad value unless: width a multiple of 4 in
// kMinWidth .. kLargestMaxWidth, height a multiple of 4 in kMinHeight .. kLargestMaxHeight,
// |stride| >= width, theta_b 0..255, theta_l 1..kMaxThetaL.
void validate_frame_args(int width, int height, std::ptrdiff_t stride, int theta_b, int theta_l);

// Reusable scratch memory: an Extractor allocates on its first frames only. Not thread-safe; use
// one per thread. The free functions below use a thread-local one.
class Extractor {
 public:
  Extractor();
  ~Extractor();
  Extractor(const Extractor&) = delete;
  Extractor& operator=(const Extractor&) = delete;

  // Row y of the frame starts at pixels + y * stride. The record's frame_index is `frame_index`;
  // its `crc` is the CRC word the trailer carries.
  Record extract(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride,
                 int theta_b, int theta_l, std::uint32_t frame_index);
  // The same record as words (header, entries, trailer with CRC), appended to `out`.
  void extract_words(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride,
                     int theta_b, int theta_l, std::uint32_t frame_index,
                     std::vector<std::uint32_t>& out);

  // Runs of active cells in the last frame (a measure of its labeling work).
  std::size_t last_run_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The record of one frame (see Extractor::extract).
Record extract_frame(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride,
                     int theta_b, int theta_l, std::uint32_t frame_index);

// The record of one frame as words, appended to `out` (see Extractor::extract_words).
void extract_frame_words(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride,
                         int theta_b, int theta_l, std::uint32_t frame_index,
                         std::vector<std::uint32_t>& out);

// CRC-32 register update over `n` words taken as little-endian bytes: the same value as
// crc32_update_word applied word by word (record.hpp), computed 8 bytes per step.
std::uint32_t crc32_update_words(std::uint32_t crc, const std::uint32_t* words, std::size_t n);

}  // namespace blinkspot::fast
