// bs_cell_accumulator: C++ twin of rtl/bs_cell_accumulator.v. Per-cell sums over the 4 lines of
// a cell row in a bs_sdp_ram line buffer; emits completed cells and the frame events to the
// labeler (docs/architecture.md 2.1).
#pragma once

#include <cstdint>

#include "blinkspot/model/bs_binarize.hpp"
#include "blinkspot/model/bs_sdp_ram.hpp"

namespace blinkspot::model {

class bs_cell_accumulator {
 public:
  struct Inputs {
    TaggedBeat beat;  // from bs_binarize (data and first unused)
    bool rec_sof = false;
    bool rec_abort = false;
    FrameDescriptor frame;
  };
  struct Outputs {
    bool sof = false;
    FrameDescriptor frame;
    bool cell_valid = false;
    std::uint32_t cell_m00 = 0;
    std::uint32_t cell_sx = 0;
    std::uint32_t cell_sy = 0;
    bool cell_eof = false;
    bool abort = false;
  };

  explicit bs_cell_accumulator(int col_width);
  void reset();
  Outputs outputs() const;
  void step(const Inputs& in);
  // Instrumentation (not in the RTL): stage-1 beats of lines 1..3 whose registered read (lb_q)
  // missed a write to their column (the write landed with or after the read: the registered
  // write is one clock later), which the stream rules exclude (the FORMAL assertion of
  // rtl/bs_cell_accumulator.v); the co-simulation checks that it stays 0.
  std::uint64_t stale_reads() const { return stale_reads_; }

 private:
  // line buffer word: {sy, sx, m00} (kCellSyBits, kCellSxBits, kCellM00Bits)
  bs_sdp_ram<std::uint32_t> line_buffer_;
  std::uint32_t col_mask_;
  std::uint32_t next_col_q = 0;  // the column of the next beat (read one clock ahead)
  std::uint32_t lb_q = 0;        // the line buffer's read data, registered
  bool lb_we_q = false;          // the write, one clock after stage 1
  std::uint32_t lb_waddr_q = 0;
  std::uint32_t lb_wdata_q = 0;
  bool s1_valid_q = false;
  std::uint32_t s1_m00_q = 0;
  std::uint32_t s1_sx_q = 0;
  std::uint32_t s1_sy_q = 0;
  std::uint32_t s1_line_q = 0;
  std::uint32_t s1_col_q = 0;
  bool s1_eof_q = false;
  bool s1_sof_q = false;
  bool s1_abort_q = false;
  FrameDescriptor s1_frame_q;
  Outputs out_q;
  // the stale-read check: the read issued in the clock before (address, a write missed so far),
  // then the one in lb_q
  std::uint32_t rd_addr_ = 0;
  bool rd_miss_ = false;
  std::uint32_t lb_addr_ = 0;
  bool lb_miss_ = false;
  std::uint64_t stale_reads_ = 0;
};

}  // namespace blinkspot::model
