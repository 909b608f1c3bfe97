#include "blinkspot/model/bs_record_builder.hpp"

#include "blinkspot/params.hpp"

namespace blinkspot::model {

namespace {
constexpr std::uint32_t kDropMax = (1u << kDroppedCountBits) - 1;  // dropped_regions saturates
constexpr std::uint32_t kLabelerFlagsMask =
    (1u << kFlagMalformed) | (1u << kFlagLabelsExhausted) | (1u << kFlagLabelerOverrun);
constexpr std::uint32_t kHeaderLastWord = kHeaderWords - 1;
constexpr std::uint32_t kRegionLastWord = kRegionWords - 1;
constexpr std::uint32_t kTrailerLastWord = kTrailerWords - 1;
constexpr int kHalfShift = kHalfWordBits;                 // the high half-word of a record word
constexpr int kThetaBShift = kRecordVersionBits;          // H3[15:8]
constexpr int kThetaLShift = kThetaBShift + kThetaBBits;  // H3[20:16]
constexpr std::uint32_t kM00Mask = (1u << kM00Bits) - 1;  // item_m00 is kM00Bits wide
}  // namespace

bs_record_builder::bs_record_builder(int item_fifo_depth) : item_fifo_(item_fifo_depth) { reset(); }

void bs_record_builder::reset() {
  item_fifo_.reset();
  crc_.reset();
  in_drop_frame_q = false;
  in_dropped_q = 0;
  in_drop_flag_q = false;
  seq_active_q = false;
  seq_kind_q = kItemHeader;
  wcnt_q = 0;
  cur_q = RecordItem{};
  in_record_q = false;
  rec_drop_q = false;
  thr_hdr_q = kHeaderWords + kTrailerWords;
  thr_hdr_sv_q = kHeaderWords + kTrailerWords + 1;
  thr_reg_q = kRegionWords;
  thr_reg_sv_q = kRegionWords + 1;
  region_count_q = 0;
  room_hdr_q = room_hdr_m1_q = room_reg_q = room_reg_m1_q = false;
  out_accept_q = false;
  drop_count_q = 0;
  drop_flag_q = false;
  drop_total_q = 0;
  crc_init_q = false;
  crc_en_q = false;
  out_valid_q = false;
  out_data_q = 0;
  out_last_q = false;
  rec_drop_q_evt = 0;
  region_drop_q = 0;
  record_done_q = false;
  record_flags_q = 0;
}

bs_record_builder::Outputs bs_record_builder::outputs() const {
  Outputs o;
  o.out_valid = out_valid_q;
  o.out_data = out_data_q;
  o.out_last = out_last_q;
  o.busy = in_record_q || out_valid_q || item_fifo_.outputs().nonempty;
  o.rec_drop = rec_drop_q_evt;
  o.region_drop = region_drop_q;
  o.record_done = record_done_q;
  o.record_flags = record_flags_q;
  return o;
}

void bs_record_builder::step(const Inputs& in) {
  const auto fo = item_fifo_.outputs();
  const std::uint32_t crc = crc_.outputs().crc;
  const std::uint32_t kind = in.item.kind;

  // enqueue side
  const bool room2 = fo.room2;  // free >= 2, the FIFO's register (the RTL's room2_o)
  bool push = false;
  RecordItem push_item = in.item;
  if (in.item_valid) {
    if (kind == kItemHeader) {
      push = room2;
    } else if (kind == kItemRegion) {
      push = !in_drop_frame_q && room2;
    } else if (kind == kItemTrailer) {
      push = !in_drop_frame_q;
      push_item.flags =
          (in.item.flags & kLabelerFlagsMask) | (in_drop_flag_q ? 1u << kFlagRegionsDropped : 0u);
      push_item.dropped = in_dropped_q;
    }
  }
  push_item.m00 &= kM00Mask;
  const bool in_hdr_drop = in.item_valid && kind == kItemHeader && !room2;
  const bool in_reg_drop = in.item_valid && kind == kItemRegion && !in_drop_frame_q && !room2;

  // serializer
  const RecordItem& head = fo.out_data;
  const bool can_take = !seq_active_q && fo.out_valid && !in.hold;
  // room = fifo_free >= owed + out_valid + sel_valid + need, from the threshold registers,
  // tested a clock ahead (the RTL's room_*_q; one word less after an image beat entered the
  // selector, which this clock's test would have seen)
  const bool room_hdr_now = in.fifo_free >= (in.sel_valid ? thr_hdr_sv_q : thr_hdr_q);
  const bool room_reg_now = in.fifo_free >= (in.sel_valid ? thr_reg_sv_q : thr_reg_q);
  const bool room_hdr_m1_now = in.fifo_free >= (in.sel_valid ? thr_hdr_sv_q + 1 : thr_hdr_sv_q);
  const bool room_reg_m1_now = in.fifo_free >= (in.sel_valid ? thr_reg_sv_q + 1 : thr_reg_sv_q);
  const bool img_beat_before = in.sel_valid && !out_accept_q;
  const bool room_hdr = img_beat_before ? room_hdr_m1_q : room_hdr_q;
  const bool room_reg = img_beat_before ? room_reg_m1_q : room_reg_q;
  const bool take_hdr = can_take && head.kind == kItemHeader;
  const bool take_reg = can_take && head.kind == kItemRegion;
  const bool take_trl = can_take && head.kind == kItemTrailer;
  const bool take_other = can_take && head.kind > kItemTrailer;
  const bool commit_hdr = take_hdr && room_hdr;
  const bool commit_reg = take_reg && !rec_drop_q && in_record_q && room_reg;
  const bool out_reg_drop = take_reg && !rec_drop_q && in_record_q && !room_reg;
  const bool commit_trl = take_trl && !rec_drop_q && in_record_q;
  const bool pop_item = take_hdr || take_reg || take_trl || take_other;

  const bool out_accept = out_valid_q && in.sel_ready;
  const bool is_t3 = seq_kind_q == kItemTrailer && wcnt_q == kTrailerLastWord;
  // T3 waits while the CRC fold of T2 is pending: the CRC takes the output register one clock
  // after the load (crc_en_q) and folds it a clock later (bs_crc32's busy)
  const bool crc_busy = crc_.outputs().busy;
  const bool load =
      seq_active_q && (!out_valid_q || out_accept) && !(is_t3 && (crc_en_q || crc_busy));

  const std::uint32_t drop_sum = cur_q.dropped + drop_count_q;
  const std::uint32_t trl_flags = cur_q.flags | (drop_flag_q ? 1u << kFlagRegionsDropped : 0u);

  std::uint32_t word = 0;
  bool last_of_item = false;
  if (seq_kind_q == kItemHeader) {
    last_of_item = wcnt_q == kHeaderLastWord;
    switch (wcnt_q) {
      case 0:
        word = kSyncHeader;
        break;
      case 1:
        word = cur_q.frame_index;
        break;
      case 2:
        word = cur_q.width | (cur_q.height << kHalfShift);
        break;
      default:
        word = kRecordVersion | (cur_q.theta_b << kThetaBShift) | (cur_q.theta_l << kThetaLShift);
    }
  } else if (seq_kind_q == kItemRegion) {
    last_of_item = wcnt_q == kRegionLastWord;
    switch (wcnt_q) {
      case 0:
        word = cur_q.m00;
        break;
      case 1:
        word = cur_q.m10;
        break;
      case 2:
        word = cur_q.m01;
        break;
      case 3:
        word = cur_q.cell_x0 | (cur_q.cell_y0 << kHalfShift);
        break;
      default:
        word = cur_q.cell_x1 | (cur_q.cell_y1 << kHalfShift);
    }
  } else {
    last_of_item = wcnt_q == kTrailerLastWord;
    switch (wcnt_q) {
      case 0:
        word = kSyncTrailer;
        break;
      case 1:
        word = region_count_q;
        break;
      case 2:
        word = trl_flags | (drop_total_q << kHalfShift);
        break;
      default:
        word = crc ^ kCrcXorout;
    }
  }

  // submodules
  bs_fifo<RecordItem>::Inputs fi;
  fi.push = push;
  fi.push_data = push_item;
  fi.pop = pop_item;
  item_fifo_.step(fi);
  bs_crc32::Inputs ci;
  ci.init = crc_init_q;
  ci.en = crc_en_q;
  ci.data = out_data_q;  // the word loaded in the clock before
  crc_.step(ci);
  crc_init_q = load && seq_kind_q == kItemHeader && wcnt_q == 0;
  crc_en_q = load && !is_t3;
  drop_total_q = drop_sum > kDropMax ? kDropMax : drop_sum;

  // registers (all right-hand sides above read the state before this edge)
  if (in.item_valid && kind == kItemHeader) {
    in_drop_frame_q = !room2;
    in_dropped_q = 0;
    in_drop_flag_q = false;
  } else if (in_reg_drop) {
    if (in_dropped_q != kDropMax) in_dropped_q += 1;
    in_drop_flag_q = true;
  } else if (in.item_valid && kind == kItemTrailer) {
    in_drop_frame_q = false;
  }

  const std::uint32_t wcnt_old = wcnt_q;
  const std::uint32_t drop_count_old = drop_count_q;
  const std::uint32_t region_count_old = region_count_q;
  // the item is loaded whenever one is taken (as the RTL: the room decision does not drive the
  // payload register's enable)
  if (can_take) {
    seq_kind_q = head.kind;
    wcnt_q = 0;
    cur_q = head;
  }
  if (commit_hdr) {
    seq_active_q = true;
    in_record_q = true;
    rec_drop_q = false;
    region_count_q = 0;
    drop_count_q = 0;
    drop_flag_q = false;
  } else if (take_hdr) {
    rec_drop_q = true;
    in_record_q = false;
  }
  if (commit_reg) {
    seq_active_q = true;
    region_count_q = region_count_old + 1;
  }
  if (out_reg_drop) {
    if (drop_count_old != kDropMax) drop_count_q = drop_count_old + 1;
    drop_flag_q = true;
  }
  if (commit_trl) {
    seq_active_q = true;
  } else if (take_trl) {
    rec_drop_q = false;
  }
  room_hdr_q = room_hdr_now;
  room_hdr_m1_q = room_hdr_m1_now;
  room_reg_q = room_reg_now;
  room_reg_m1_q = room_reg_m1_now;
  out_accept_q = out_accept;
  // committed words: reserved at commit, leave when the selector takes them
  const std::uint32_t add = commit_hdr   ? kHeaderWords + kTrailerWords
                            : commit_reg ? kRegionWords
                                         : 0u;
  const std::uint32_t dec = out_accept ? 1u : 0u;
  thr_hdr_q = thr_hdr_q + add - dec;
  thr_hdr_sv_q = thr_hdr_sv_q + add - dec;
  thr_reg_q = thr_reg_q + add - dec;
  thr_reg_sv_q = thr_reg_sv_q + add - dec;
  const bool out_valid_old = out_valid_q;
  if (load) {
    out_valid_q = true;
    out_data_q = word;
    out_last_q = is_t3;
    wcnt_q = wcnt_old + 1;
    if (last_of_item) seq_active_q = false;
    if (is_t3) in_record_q = false;
  } else if (out_accept && out_valid_old) {
    out_valid_q = false;
  }
  rec_drop_q_evt = (in_hdr_drop ? 1u : 0u) + (take_hdr && !room_hdr ? 1u : 0u);
  region_drop_q = (in_reg_drop ? 1u : 0u) + (out_reg_drop ? 1u : 0u);
  record_done_q = load && is_t3;
  record_flags_q = trl_flags;
}

}  // namespace blinkspot::model
