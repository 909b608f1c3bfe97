// bs_record_builder: C++ twin of rtl/bs_record_builder.v. Queues the labeler's items in an item
// FIFO (dropping regions, or whole frames, when it is full), serializes header / regions /
// trailer into record words with the CRC (bs_crc32) and applies the output drop policy of
// docs/interfaces.md 2.1.
#pragma once

#include <cstdint>

#include "blinkspot/model/bs_crc32.hpp"
#include "blinkspot/model/bs_fifo.hpp"

namespace blinkspot::model {

// One labeler item (docs/architecture.md 2.2) as stored in the item FIFO. The RTL packs the
// kind-specific fields into one 123-bit payload; only the fields of the item's kind are used.
struct RecordItem {
  std::uint32_t kind = 0;
  // HEADER
  std::uint32_t frame_index = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t theta_b = 0;
  std::uint32_t theta_l = 0;
  // REGION
  std::uint32_t m00 = 0;
  std::uint32_t m10 = 0;
  std::uint32_t m01 = 0;
  std::uint32_t cell_x0 = 0;
  std::uint32_t cell_y0 = 0;
  std::uint32_t cell_x1 = 0;
  std::uint32_t cell_y1 = 0;
  // TRAILER: flags (bit 2 = dropped at the queue) and regions dropped at the queue
  std::uint32_t flags = 0;
  std::uint32_t dropped = 0;
};

class bs_record_builder {
 public:
  struct Inputs {
    bool item_valid = false;
    RecordItem item;  // from the labeler's item_* (flags bit 2 ignored; dropped unused)
    std::uint32_t fifo_free = 0;
    bool sel_valid = false;
    bool sel_ready = false;
    bool hold = false;
  };
  struct Outputs {
    bool out_valid = false;
    std::uint32_t out_data = 0;
    bool out_last = false;
    bool busy = false;
    std::uint32_t rec_drop = 0;
    std::uint32_t region_drop = 0;
    bool record_done = false;
    std::uint32_t record_flags = 0;
  };

  explicit bs_record_builder(int item_fifo_depth);
  void reset();
  Outputs outputs() const;
  void step(const Inputs& in);
  // The item FIFO, for tests.
  const bs_fifo<RecordItem>& item_fifo() const { return item_fifo_; }
  const bs_crc32& crc() const { return crc_; }

 private:
  bs_fifo<RecordItem> item_fifo_;
  bs_crc32 crc_;
  bool in_drop_frame_q = false;
  std::uint32_t in_dropped_q = 0;
  bool in_drop_flag_q = false;
  bool seq_active_q = false;
  std::uint32_t seq_kind_q = 0;
  std::uint32_t wcnt_q = 0;
  RecordItem cur_q;
  bool in_record_q = false;
  bool rec_drop_q = false;
  // owed + out_valid + need (+ 1 for sel_valid): the room thresholds, as the RTL's thr_*_q
  std::uint32_t thr_hdr_q = 0;
  std::uint32_t thr_hdr_sv_q = 0;
  std::uint32_t thr_reg_q = 0;
  std::uint32_t thr_reg_sv_q = 0;
  std::uint32_t region_count_q = 0;
  // the room tests of the clock before (R >= 0 and R >= 1), as the RTL's room_*_q
  bool room_hdr_q = false;
  bool room_hdr_m1_q = false;
  bool room_reg_q = false;
  bool room_reg_m1_q = false;
  bool out_accept_q = false;  // the selector took a word in the clock before
  std::uint32_t drop_count_q = 0;
  bool drop_flag_q = false;
  std::uint32_t drop_total_q = 0;  // dropped_regions of the trailer (registered)
  bool crc_init_q = false;         // out_data was just loaded with H0
  bool crc_en_q = false;           // out_data was just loaded with H0 .. T2: fold it
  bool out_valid_q = false;
  std::uint32_t out_data_q = 0;
  bool out_last_q = false;
  std::uint32_t rec_drop_q_evt = 0;  // rec_drop_o
  std::uint32_t region_drop_q = 0;   // region_drop_o
  bool record_done_q = false;
  std::uint32_t record_flags_q = 0;
};

}  // namespace blinkspot::model
