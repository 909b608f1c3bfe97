// cell_math.hpp: the arithmetic of binarization, cell moments and cell activity (seed Eq. 4.6,
// 4.7, 4.9), shared by the cycle model (bs_binarize, bs_cell_accumulator, bs_labeler twins)
// and the fast path, so that the two faces of the model cannot disagree on it.
#pragma once

#include <cstdint>

#include "blinkspot/params.hpp"

namespace blinkspot::cell_math {

// Eq. 4.6: a pixel is set when its intensity is strictly above theta_B.
constexpr bool pixel_set(std::uint8_t intensity, std::uint8_t theta_b) {
  return intensity > theta_b;
}

// The set bits of one 32-bit beat: bit i for pixel i (leftmost pixel in tdata[7:0] is bit 0).
constexpr unsigned beat_mask(std::uint32_t tdata, std::uint8_t theta_b) {
  unsigned m = 0;
  for (int i = 0; i < kPixelsPerBeat; ++i)
    if (pixel_set(static_cast<std::uint8_t>(tdata >> (kPixelBits * i)), theta_b)) m |= 1u << i;
  return m;
}

// Sums of one cell, local to the cell: what bs_cell_accumulator sends to the labeler.
struct CellSums {
  std::uint32_t m00 = 0;  // set pixels, 0..16
  std::uint32_t sx = 0;   // sum of (x mod 4) over set pixels, 0..24
  std::uint32_t sy = 0;   // sum of (y mod 4) over set pixels, 0..24
};

// Adds one beat (the 4 pixels of one cell on line y mod 4 == line_in_cell) to a cell's sums.
constexpr void add_beat(CellSums& c, unsigned mask, unsigned line_in_cell) {
  for (unsigned i = 0; i < static_cast<unsigned>(kPixelsPerBeat); ++i) {
    if (mask & (1u << i)) {
      c.m00 += 1;
      c.sx += i;
      c.sy += line_in_cell;
    }
  }
}

// Eq. 4.9: a cell is active when its pixel count reaches theta_L.
constexpr bool cell_active(std::uint32_t m00, std::uint32_t theta_l) { return m00 >= theta_l; }

// Eq. 4.7 in full-frame coordinates for cell (cx, cy).
constexpr std::uint32_t cell_m10(const CellSums& c, std::uint32_t cx) {
  return static_cast<std::uint32_t>(kCellSize) * cx * c.m00 + c.sx;
}
constexpr std::uint32_t cell_m01(const CellSums& c, std::uint32_t cy) {
  return static_cast<std::uint32_t>(kCellSize) * cy * c.m00 + c.sy;
}

}  // namespace blinkspot::cell_math
