// frame_timing.cpp: blanking for a target frame rate (frame_timing.hpp).
#include "blinkspot/board/frame_timing.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "blinkspot/params.hpp"

namespace blinkspot::board {

namespace {

// printf-formatted number for the messages below ("%.6g": 151.2, 128; "%.2f": 1736.11).
std::string format(const char* spec, double v) {
  char b[64];
  std::snprintf(b, sizeof b, spec, v);
  return b;
}

}  // namespace

FrameTiming frame_timing(int width, int height, double fps, double pixel_clock_hz,
                         int line_blanking) {
  if (width <= 0 || height <= 0 || width % kPixelsPerBeat != 0)
    throw std::invalid_argument("frame size " + std::to_string(width) + "x" +
                                std::to_string(height) + ": width must be a multiple of 4");
  if (!(fps > 0) || !(pixel_clock_hz > 0) || line_blanking < 0)
    throw std::invalid_argument("frame rate, pixel clock must be > 0, line blanking >= 0");
  FrameTiming t;
  t.beats_per_line = width / kPixelsPerBeat;
  t.lines = height;
  t.line_blanking = line_blanking;
  t.line_clocks = static_cast<std::uint64_t>(t.beats_per_line + line_blanking);
  t.clocks_per_frame = static_cast<std::uint64_t>(std::llround(pixel_clock_hz / fps));
  const std::uint64_t readout = t.line_clocks * static_cast<std::uint64_t>(height);
  if (readout > t.clocks_per_frame) {
    const double max_fps = pixel_clock_hz / static_cast<double>(readout);
    throw std::invalid_argument(std::to_string(width) + "x" + std::to_string(height) +
                                " frames need " + std::to_string(readout) + " clocks each (with " +
                                std::to_string(line_blanking) + " clocks of line blanking); at " +
                                format("%.6g", pixel_clock_hz / 1e6) +
                                " MHz a frame period holds " + std::to_string(t.clocks_per_frame) +
                                ": the frame rate must be at most " +
                                // rounded down: the figure is a bound the rate must not exceed
                                format("%.2f", std::floor(max_fps * 100.0) / 100.0) + " fps");
  }
  t.frame_blanking = t.clocks_per_frame - readout;
  t.clock_period_ps = 1e12 / pixel_clock_hz;
  return t;
}

}  // namespace blinkspot::board
