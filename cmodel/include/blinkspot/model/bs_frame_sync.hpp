// bs_frame_sync: C++ twin of rtl/bs_frame_sync.v. Latches the configuration at start of frame,
// counts beats and lines, enforces the malformed-frame rules (docs/interfaces.md section 1) and
// tags each beat with its position.
#pragma once

#include <cstdint>

#include "blinkspot/model/bs_binarize.hpp"

namespace blinkspot::model {

class bs_frame_sync {
 public:
  enum State : std::uint32_t { ST_WAIT = 0, ST_FRAME = 1, ST_DONE = 2 };

  struct Config {
    bool enable = false;
    std::uint32_t mode = 0;
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::uint32_t theta_b = 0;
    std::uint32_t theta_l = 0;
  };
  struct Inputs {
    std::uint32_t s_tdata = 0;
    bool s_tvalid = false;
    bool s_tuser = false;
    bool s_tlast = false;
    Config cfg;
    bool clear_counters = false;
  };
  struct Outputs {
    TaggedBeat beat;
    bool rec_sof = false;
    bool rec_abort = false;
    bool img_abort = false;
    FrameDescriptor frame;
    std::uint32_t frame_count = 0;
    bool malformed = false;
    bool in_frame = false;
    bool active_enable = false;
  };

  explicit bs_frame_sync(int col_width);
  void reset();
  Outputs outputs() const;
  void step(const Inputs& in);

 private:
  std::uint32_t col_mask_;
  std::uint32_t state_q = ST_WAIT;
  std::uint32_t mode_q = 0;
  std::uint32_t col_q = 0;
  std::uint32_t line_q = 0;
  std::uint32_t last_col_q = 0;
  std::uint32_t last_line_q = 0;
  bool abort_pend_q = false;
  bool abort_pend_img_q = false;
  TaggedBeat beat_q;  // beat_*_o (mode is mode_q)
  bool rec_sof_q = false;
  bool rec_abort_q = false;
  bool img_abort_q = false;
  FrameDescriptor frame_q;
  std::uint32_t frame_count_q = 0;
  bool malformed_q = false;
  bool active_enable_q = false;
};

}  // namespace blinkspot::model
