// camera_head.hpp: the high-frame-rate camera head. Streams frames 4 pixels per clock on the
// pipeline's s_axis (tuser on a frame's first beat, tlast on each line's last beat) to the
// readout schedule of frame_timing.hpp: a global-shutter camera whose readout of frame k
// starts `readout_delay` after its exposure ends, one frame period after frame k-1's. A camera
// cannot be stalled: s_axis_tready is ignored (docs/interfaces.md section 1). One SC_METHOD
// per rising edge; it records each frame's exposure end and first beat in the probe.
#pragma once

#include <cstdint>
#include <systemc>
#include <vector>

#include "blinkspot/board/frame_timing.hpp"
#include "blinkspot/board/probe.hpp"
#include "blinkspot/host/frame_source.hpp"

namespace blinkspot::board {

class camera_head : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"};
  sc_core::sc_out<std::uint32_t> tdata{"tdata"};
  sc_core::sc_out<bool> tvalid{"tvalid"};
  sc_core::sc_out<bool> tuser{"tuser"};
  sc_core::sc_out<bool> tlast{"tlast"};

  // `frames` repeat until `frame_count` frames are sent; the first beat is on rising edge
  // `start_clock` (counted from 1).
  camera_head(sc_core::sc_module_name name, const std::vector<host::Frame>& frames, int frame_count,
              const FrameTiming& timing, std::uint64_t start_clock, std::int64_t readout_delay_ps,
              Probe& probe);

  // Notified after the last beat of the last frame.
  const sc_core::sc_event& done_event() const { return done_; }
  std::uint64_t start_clock() const { return start_clock_; }

 private:
  void on_clock();
  void report_progress() const;
  // Beat b of line l of the current frame's pixels.
  std::uint32_t beat(const host::Frame& f, int line, int b) const;

  const std::vector<host::Frame>& frames_;
  const int frame_count_;
  const FrameTiming timing_;
  const std::uint64_t start_clock_;
  const std::int64_t readout_delay_ps_;
  Probe& probe_;
  std::uint64_t clock_ = 0;  // rising edges so far
  int frame_ = 0;            // frame being sent
  std::uint64_t pos_ = 0;    // clock within the frame period
  sc_core::sc_event done_;
};

}  // namespace blinkspot::board
