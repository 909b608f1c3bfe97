#include "blinkspot/model/bs_frame_sync.hpp"

#include "blinkspot/params.hpp"

namespace blinkspot::model {

namespace {
constexpr std::uint32_t kLineMask = (1u << kImageSizeBits) - 1u;  // line_q is kImageSizeBits wide
constexpr std::uint32_t kLineInCellMask = kCellSize - 1;
}  // namespace

bs_frame_sync::bs_frame_sync(int col_width) : col_mask_((1u << col_width) - 1u) { reset(); }

void bs_frame_sync::reset() {
  state_q = ST_WAIT;
  mode_q = kModeRecords;
  col_q = line_q = last_col_q = last_line_q = 0;
  abort_pend_q = abort_pend_img_q = false;
  beat_q = TaggedBeat{};
  rec_sof_q = rec_abort_q = img_abort_q = false;
  frame_q = FrameDescriptor{};
  frame_count_q = 0;
  malformed_q = false;
  active_enable_q = false;
}

bs_frame_sync::Outputs bs_frame_sync::outputs() const {
  Outputs o;
  o.beat = beat_q;
  o.beat.mode = mode_q;
  o.beat.mask = 0;
  o.rec_sof = rec_sof_q;
  o.rec_abort = rec_abort_q;
  o.img_abort = img_abort_q;
  o.frame = frame_q;
  o.frame_count = frame_count_q;
  o.malformed = malformed_q;
  o.in_frame = state_q == ST_FRAME;
  o.active_enable = active_enable_q;
  return o;
}

void bs_frame_sync::step(const Inputs& in) {
  // All right-hand sides below read the registers before this edge (copied first).
  const bs_frame_sync q = *this;
  const bool at_last_col = q.col_q == q.last_col_q;
  const bool at_last_line = q.line_q == q.last_line_q;
  const bool cfg_records = in.cfg.mode == static_cast<std::uint32_t>(kModeRecords);
  const bool cur_records = q.mode_q == static_cast<std::uint32_t>(kModeRecords);
  const std::uint32_t cfg_last_col = ((in.cfg.width >> 2) - 1u) & col_mask_;
  const std::uint32_t count_base = in.clear_counters ? 0u : q.frame_count_q;

  beat_q.valid = false;
  rec_sof_q = false;
  rec_abort_q = q.abort_pend_q && !q.abort_pend_img_q;
  img_abort_q = q.abort_pend_q && q.abort_pend_img_q;
  malformed_q = q.abort_pend_q;
  abort_pend_q = false;
  if (in.clear_counters) frame_count_q = 0;
  if (in.s_tvalid) {
    if (q.state_q == ST_FRAME && (in.s_tuser || in.s_tlast != at_last_col)) {
      rec_abort_q = cur_records;
      img_abort_q = !cur_records;
      malformed_q = true;
      state_q = ST_WAIT;
    } else if (q.state_q == ST_FRAME) {
      beat_q.valid = true;
      beat_q.data = in.s_tdata;
      beat_q.first = false;
      beat_q.last_col = at_last_col;
      beat_q.eof = at_last_col && at_last_line;
      beat_q.line = q.line_q & kLineInCellMask;
      beat_q.col = q.col_q;
      if (at_last_col) {
        col_q = 0;
        line_q = (q.line_q + 1) & kLineMask;
        if (at_last_line) state_q = ST_DONE;
      } else {
        col_q = (q.col_q + 1) & col_mask_;
      }
    } else if (!in.s_tuser) {
      if (q.state_q == ST_DONE) {
        malformed_q = true;
        state_q = ST_WAIT;
      }
    }
    if (in.s_tuser) {
      active_enable_q = in.cfg.enable;
      if (!in.cfg.enable) {
        state_q = ST_WAIT;
      } else {
        mode_q = in.cfg.mode;
        last_col_q = cfg_last_col;
        last_line_q = (in.cfg.height - 1u) & kLineMask;
        frame_q.frame_index = count_base;
        frame_count_q = count_base + 1u;
        frame_q.width = in.cfg.width;
        frame_q.height = in.cfg.height;
        frame_q.theta_b = in.cfg.theta_b;
        frame_q.theta_l = in.cfg.theta_l;
        rec_sof_q = cfg_records;
        line_q = 0;
        if (in.s_tlast) {
          abort_pend_q = true;
          abort_pend_img_q = !cfg_records;
          state_q = ST_WAIT;
          col_q = 0;
        } else {
          state_q = ST_FRAME;
          col_q = 1u & col_mask_;
          beat_q.valid = true;
          beat_q.data = in.s_tdata;
          beat_q.first = true;
          beat_q.last_col = false;
          beat_q.eof = false;
          beat_q.line = 0;
          beat_q.col = 0;
        }
      }
    }
  }
}

}  // namespace blinkspot::model
