// camera_head.cpp: the camera head's readout (camera_head.hpp). The position in the frame
// period is kept as a running counter so that each clock costs a compare or two; the pixel
// words are packed on the fly from the frame in memory.
#include "blinkspot/board/camera_head.hpp"

#include <unistd.h>

#include <cstdio>

#include "blinkspot/params.hpp"

namespace blinkspot::board {

camera_head::camera_head(sc_core::sc_module_name name, const std::vector<host::Frame>& frames,
                         int frame_count, const FrameTiming& timing, std::uint64_t start_clock,
                         std::int64_t readout_delay_ps, Probe& probe)
    : sc_module(name),
      frames_(frames),
      frame_count_(frame_count),
      timing_(timing),
      start_clock_(start_clock),
      readout_delay_ps_(readout_delay_ps),
      probe_(probe) {
  SC_HAS_PROCESS(camera_head);
  SC_METHOD(on_clock);
  sensitive << clk.pos();
  dont_initialize();
}

std::uint32_t camera_head::beat(const host::Frame& f, int line, int b) const {
  const std::uint8_t* p = f.pixels.data() + static_cast<std::size_t>(line) * f.width +
                          static_cast<std::size_t>(b) * kPixelsPerBeat;
  // docs/interfaces.md section 1: the leftmost pixel in bits 7:0.
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

void camera_head::report_progress() const {
  // A terminal gets one line updated every frame; a log one line per tenth of the run.
  constexpr int kLogSteps = 10;
  const double ms = sc_core::sc_time_stamp().to_seconds() * 1e3;
  if (isatty(fileno(stderr))) {
    std::fprintf(stderr, "\rboard: frame %d/%d streamed, %.3f ms simulated%s", frame_, frame_count_,
                 ms, frame_ == frame_count_ ? "\n" : "");
  } else if (frame_ * kLogSteps / frame_count_ != (frame_ - 1) * kLogSteps / frame_count_) {
    std::fprintf(stderr, "board: frame %d/%d streamed, %.3f ms simulated\n", frame_, frame_count_,
                 ms);
  }
}

void camera_head::on_clock() {
  ++clock_;
  // Outputs written at this edge are seen by the DUT at the next one.
  if (clock_ + 1 < start_clock_ || frame_ >= frame_count_) return;
  const std::uint64_t line = pos_ / timing_.line_clocks;
  const std::uint64_t col = pos_ % timing_.line_clocks;
  const bool active = line < static_cast<std::uint64_t>(timing_.lines) &&
                      col < static_cast<std::uint64_t>(timing_.beats_per_line);
  if (active) {
    const host::Frame& f = frames_[static_cast<std::size_t>(frame_) % frames_.size()];
    tdata.write(beat(f, static_cast<int>(line), static_cast<int>(col)));
    tvalid.write(true);
    const bool first = line == 0 && col == 0;
    tuser.write(first);
    tlast.write(col + 1 == static_cast<std::uint64_t>(timing_.beats_per_line));
    if (first) {
      // The beat is on the pins from the next rising edge on: that edge is its time.
      const std::int64_t sof = static_cast<std::int64_t>(sc_core::sc_time_stamp().value()) +
                               static_cast<std::int64_t>(timing_.clock_period_ps + 0.5);
      FrameMeasure& m = probe_.frames[static_cast<std::size_t>(frame_)];
      m.index = static_cast<std::uint32_t>(frame_);
      m.sof_ps = sof;
      m.exposure_end_ps = sof - readout_delay_ps_;
    }
  } else {
    tvalid.write(false);
    tuser.write(false);
    tlast.write(false);
  }
  if (++pos_ == timing_.clocks_per_frame) {
    pos_ = 0;
    ++frame_;
    if (probe_.progress) report_progress();
    if (frame_ == frame_count_) {
      probe_.camera_done = true;
      done_.notify(sc_core::SC_ZERO_TIME);
    }
  }
}

}  // namespace blinkspot::board
