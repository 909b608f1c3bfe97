#include "blinkspot/model/bs_binarize.hpp"

#include "blinkspot/cell_math.hpp"

namespace blinkspot::model {

void bs_binarize::reset() {
  beat_q = TaggedBeat{};
  rec_sof_q = rec_abort_q = img_abort_q = false;
  frame_q = FrameDescriptor{};
}

bs_binarize::Outputs bs_binarize::outputs() const {
  Outputs o;
  o.beat = beat_q;
  o.rec_sof = rec_sof_q;
  o.rec_abort = rec_abort_q;
  o.img_abort = img_abort_q;
  o.frame = frame_q;
  return o;
}

void bs_binarize::step(const Inputs& in) {
  beat_q = in.beat;
  beat_q.mask = cell_math::beat_mask(in.beat.data, static_cast<std::uint8_t>(in.theta_b));
  rec_sof_q = in.rec_sof;
  rec_abort_q = in.rec_abort;
  img_abort_q = in.img_abort;
  if (in.rec_sof) {
    frame_q = in.frame;
    frame_q.theta_b = in.theta_b;
  }
}

}  // namespace blinkspot::model
