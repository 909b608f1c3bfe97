// frame_timing.hpp: the camera head's readout schedule. A frame is `height` lines of width/4
// beats (4 pixels per clock), each line followed by a fixed horizontal blanking; what is left
// of the frame period (pixel clock / fps, rounded to whole clocks) is vertical blanking after
// the last line. Throws when the frame does not fit the period at that clock.
#pragma once

#include <cstdint>

namespace blinkspot::board {

struct FrameTiming {
  int beats_per_line = 0;
  int lines = 0;
  int line_blanking = 0;
  std::uint64_t line_clocks = 0;       // beats + blanking
  std::uint64_t clocks_per_frame = 0;  // the frame period in clocks
  std::uint64_t frame_blanking = 0;    // after the last line's blanking
  double clock_period_ps = 0;          // nominal
};

FrameTiming frame_timing(int width, int height, double fps, double pixel_clock_hz,
                         int line_blanking);

}  // namespace blinkspot::board
