// bs_binarize: C++ twin of rtl/bs_binarize.v. The 4 comparisons I > theta_B of one beat per
// clock (cell_math::beat_mask), registered together with the beat's tags and frame events.
#pragma once

#include <cstdint>

namespace blinkspot::model {

// A beat with its position tags, as bs_frame_sync emits it and bs_binarize forwards it.
struct TaggedBeat {
  bool valid = false;
  std::uint32_t data = 0;
  std::uint32_t mask = 0;  // set pixels (bs_binarize output only)
  bool first = false;
  bool last_col = false;
  bool eof = false;
  std::uint32_t line = 0;  // line mod 4
  std::uint32_t col = 0;   // beat (cell column) index
  std::uint32_t mode = 0;  // the frame's CONTROL.MODE
};

// The frame descriptor latched at start of frame.
struct FrameDescriptor {
  std::uint32_t frame_index = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t theta_b = 0;
  std::uint32_t theta_l = 0;
};

class bs_binarize {
 public:
  struct Inputs {
    TaggedBeat beat;  // mask ignored
    std::uint32_t theta_b = 0;
    bool rec_sof = false;
    bool rec_abort = false;
    bool img_abort = false;
    FrameDescriptor frame;  // theta_b ignored: theta_b above is the frame's
  };
  struct Outputs {
    TaggedBeat beat;
    bool rec_sof = false;
    bool rec_abort = false;
    bool img_abort = false;
    FrameDescriptor frame;
  };

  bs_binarize() { reset(); }
  void reset();
  Outputs outputs() const;
  void step(const Inputs& in);

 private:
  TaggedBeat beat_q;
  bool rec_sof_q = false;
  bool rec_abort_q = false;
  bool img_abort_q = false;
  FrameDescriptor frame_q;
};

}  // namespace blinkspot::model
