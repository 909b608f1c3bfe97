#include "blinkspot/model/bs_data_selector.hpp"

#include "blinkspot/params.hpp"

namespace blinkspot::model {

namespace {
constexpr std::uint32_t kPixelOn = (1u << kPixelBits) - 1u;  // binary image: a set pixel
}  // namespace

void bs_data_selector::reset() {
  img_active_q = false;
  out_valid_q = false;
  out_data_q = 0;
  out_last_q = false;
  out_user_q = false;
  rec_ready_q = true;
  img_drop_q = false;
}

bs_data_selector::Outputs bs_data_selector::outputs() const {
  Outputs o;
  o.out_valid = out_valid_q;
  o.out_data = out_data_q;
  o.out_last = out_last_q;
  o.out_user = out_user_q;
  o.rec_ready = rec_ready_q;
  o.hold = img_active_q;
  o.img_drop = img_drop_q;
  return o;
}

void bs_data_selector::step(const Inputs& in) {
  const bool is_image = in.beat.valid && in.beat.mode != static_cast<std::uint32_t>(kModeRecords);
  const bool active = img_active_q && !in.img_abort;
  const bool room = in.fifo_free > (out_valid_q ? 1u : 0u);
  const bool rec_pending = in.rec_busy || in.lab_busy || in.rec_valid;
  const bool first_ok = is_image && in.beat.first && !rec_pending && room;
  const bool first_drop = is_image && in.beat.first && !first_ok;
  const bool cont = is_image && !in.beat.first && active;
  const bool cont_ok = cont && room;
  const bool cont_drop = cont && !room;
  const bool img_write = first_ok || cont_ok;
  const bool rec_take = rec_ready_q && in.rec_valid;

  std::uint32_t binary = 0;
  for (int i = 0; i < kPixelsPerBeat; ++i)
    if (in.beat.mask & (1u << i)) binary |= kPixelOn << (kPixelBits * i);

  bool active_d = active;
  if (first_ok)
    active_d = !in.beat.eof;
  else if (first_drop)
    active_d = false;
  else if (cont_ok && in.beat.eof)
    active_d = false;
  else if (cont_drop)
    active_d = false;

  img_active_q = active_d;
  rec_ready_q = !active_d;
  img_drop_q = first_drop || cont_drop;
  out_valid_q = img_write || rec_take;
  // loaded in every clock, as the RTL (the FIFO stores it only with out_valid_q)
  if (rec_take) {
    out_data_q = in.rec_data;
    out_last_q = in.rec_last;
    out_user_q = false;
  } else {
    out_data_q = in.beat.mode == static_cast<std::uint32_t>(kModeBinary) ? binary : in.beat.data;
    out_last_q = in.beat.last_col;
    out_user_q = in.beat.first;
  }
}

}  // namespace blinkspot::model
