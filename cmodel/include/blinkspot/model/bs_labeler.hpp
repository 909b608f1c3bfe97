// bs_labeler: C++ twin of rtl/bs_labeler.v, written by hand from the same design: 4-connected
// labeling of active cells with label-domain moment sums, completion detection and label
// recycling. Same registers (same names), same RAMs (bs_sdp_ram), same clock-by-clock outputs.
// The design, its pipeline and the two-hop argument are described in the RTL header and in
// docs/labeler.md.
#pragma once

#include <cstdint>

#include "blinkspot/model/bs_sdp_ram.hpp"

namespace blinkspot::model {

class bs_labeler {
 public:
  struct Inputs {
    bool sof = false;
    std::uint32_t frame_index = 0;
    std::uint32_t frame_width = 0;  // kImageSizeBits bits (params.hpp), as frame_height
    std::uint32_t frame_height = 0;
    std::uint32_t frame_theta_b = 0;
    std::uint32_t frame_theta_l = 0;
    bool cell_valid = false;
    std::uint32_t cell_m00 = 0;
    std::uint32_t cell_sx = 0;
    std::uint32_t cell_sy = 0;
    bool cell_eof = false;
    bool abort = false;
  };

  struct Outputs {
    bool item_valid = false;
    std::uint32_t item_kind = 0;
    std::uint32_t item_frame_index = 0;
    std::uint32_t item_width = 0;
    std::uint32_t item_height = 0;
    std::uint32_t item_theta_b = 0;
    std::uint32_t item_theta_l = 0;
    std::uint32_t item_m00 = 0;
    std::uint32_t item_m10 = 0;
    std::uint32_t item_m01 = 0;
    std::uint32_t item_cell_x0 = 0;
    std::uint32_t item_cell_y0 = 0;
    std::uint32_t item_cell_x1 = 0;
    std::uint32_t item_cell_y1 = 0;
    std::uint32_t item_flags = 0;
    bool busy = false;
    // One clock after a sof that found the descriptor queue full (that frame gets no record).
    bool frame_drop = false;
  };

  bs_labeler(int max_width, int max_height, int max_labels);

  // The output registers.
  const Outputs& outputs() const { return out_; }
  // One rising clock edge.
  void step(const Inputs& in);
  // Synchronous reset (as rst_n low for one clock): every register to its reset value.
  void reset();

  // Instrumentation for tests (not part of the RTL).
  // Scans whose root v = P[P[l]] was not a root in P (the two-hop argument; must stay 0).
  std::uint64_t two_hop_violations() const { return two_hop_violations_; }
  // Clocks where a comparison or test that the RTL makes a clock early, or in a cheaper form, for
  // timing disagreed with the direct value it stands for (the RTL asserts the same under FORMAL
  // and stops on it under BS_LABELER_CHECKS; must stay 0).
  std::uint64_t timing_form_mismatches() const { return timing_form_mismatches_; }
  // Allocations where the registered free-FIFO head was not the FIFO's head, or the registered
  // allocator flags were not the allocator's current state (must be 0).
  std::uint64_t prefetch_violations() const { return prefetch_violations_; }
  // Most clocks spent between two row starts (row boundary to row boundary) so far.
  std::uint64_t max_row_cycles() const { return max_row_cycles_; }
  // The frame FSM state (ST_* of the RTL).
  std::uint32_t state() const { return state_q; }
  // Labels in use at most (allocated and not yet back in the free FIFO), this model's life.
  std::uint64_t max_labels_in_use() const { return max_in_use_; }

 private:
  struct Desc {
    std::uint32_t index = 0, width = 0, height = 0, theta_b = 0, theta_l = 0;
  };
  struct Acc {
    std::uint32_t m00 = 0, m10 = 0, m01 = 0, x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };

  // Sizes (derived from the parameters exactly as in the RTL).
  int max_width_, max_height_, max_labels_;
  int lb_, cb_, xb_, yb_, rb_, fa_;
  std::uint32_t lmask_, cmask_, xmask_, ymask_, rmask_, fmask_, qmask_, lpmask_;

  // Input side.
  bool in_frame_q = false;
  bool in_overrun_q = false;
  std::uint32_t cell_wr_ptr_q = 0;
  std::uint32_t desc_wr_ptr_q = 0;
  std::uint32_t end_wr_ptr_q = 0;
  // Frame being labeled.
  std::uint32_t state_q = 0;
  std::uint32_t cur_ptr_q = 0;
  bool desc_seen_q = false;
  bool end_seen_q = false;
  std::uint32_t cell_rd_ptr_q = 0;
  std::uint32_t rd_wc_q = 0;  // cell_rd_ptr_q + fr_wc_q, one clock old (the ROW test)
  std::uint32_t fr_theta_l_q = 0;
  std::uint32_t fr_wc_q = 0;
  std::uint32_t fr_rows_q = 0;
  bool malformed_q = false;
  bool exhausted_q = false;
  std::uint32_t row_q = 0;
  std::uint32_t idx_q = 0;
  std::uint32_t live_cnt_cur_q = 0, live_cnt_prev_q = 0;
  std::uint32_t merge_cnt_cur_q = 0, merge_cnt_prev_q = 0;
  std::uint32_t alloc_new_q = 0;
  std::uint32_t free_wr_q = 0, free_rd_q = 0;
  std::uint32_t free_head_q = 0;  // the free FIFO's head, one clock after its read data
  bool alloc_ok_q = true;         // a label is available for the next allocation
  bool alloc_pop_q = false;       // ... and it comes from the free FIFO
  // Pipeline.
  bool s1_v_q = false, s2_v_q = false, s3_v_q = false, s4_v_q = false, s5_v_q = false,
       s6_v_q = false, s7_v_q = false;
  std::uint32_t s1_op_q = 0, s2_op_q = 0, s3_op_q = 0, s4_op_q = 0, s5_op_q = 0, s6_op_q = 0,
                s7_op_q = 0;
  std::uint32_t s1_col_q = 0, s2_col_q = 0, s3_col_q = 0, s4_col_q = 0, s5_col_q = 0, s6_col_q = 0,
                s7_col_q = 0;
  // S0 read data, registered as they came (no reset in the RTL; reset() leaves them)
  std::uint32_t s2_lb_q = 0, s2_live_q = 0, s2_mrg_q = 0;
  std::uint32_t s3_lab_q = 0, s4_lab_q = 0, s5_lab_q = 0, s6_lab_q = 0, s7_lab_q = 0;
  bool s3_lab_v_q = false, s4_lab_v_q = false, s5_lab_v_q = false, s6_lab_v_q = false,
       s7_lab_v_q = false;
  // the cell's sums, carried to S5 (products) and S6 (moments, activity)
  std::uint32_t s2_m00_q = 0, s3_m00_q = 0, s4_m00_q = 0, s5_m00_q = 0, s6_m00_q = 0, s7_m00_q = 0;
  std::uint32_t s2_sx_q = 0, s3_sx_q = 0, s4_sx_q = 0, s5_sx_q = 0, s6_sx_q = 0;
  std::uint32_t s2_sy_q = 0, s3_sy_q = 0, s4_sy_q = 0, s5_sy_q = 0, s6_sy_q = 0;
  std::uint32_t s6_pm10_q = 0, s6_pm01_q = 0;  // 4*cx*m00, 4*cy*m00 (formed in S5)
  std::uint32_t s5_row_q = 0;                  // row_q a clock late: S5's product's row
  // The P RAMs' read data as they came (no reset in the RTL; reset() leaves them): P_a's of S2's
  // read in S4, P_b's of S4's read in S6.
  std::uint64_t s4_pa_q = 0;
  std::uint64_t s6_pb_q = 0;
  // S3's part of the first read's forwarding (the writes decided two and three clocks before S4)
  bool s4_hit23_q = false;
  std::uint32_t s4_fwd23_q = 0;
  // S5's part of the second read's forwarding (the writes decided two and three clocks before S6)
  bool s6_hit23_q = false;
  std::uint64_t s6_fwd23_q = 0;
  std::uint32_t s5_p_q = 0, s6_p_q = 0, s7_p_q = 0;  // P[x].parent (S4), the P_b read address
  std::uint64_t s7_e_q = 0;                          // P[p], forwarded (S6)
  bool s7_active_q = false;
  std::uint32_t s7_m10_q = 0, s7_m01_q = 0;  // the cell's moments
  bool wr_prev_we_q = false;  // the P write decided in the clock before (the P RAMs' write port)
  std::uint32_t wr_prev_addr_q = 0;
  std::uint64_t wr_prev_data_q = 0;
  bool wr_prev2_we_q = false;  // the one decided two clocks ago
  std::uint32_t wr_prev2_addr_q = 0;
  std::uint64_t wr_prev2_data_q = 0;
  // Registered write ports of the row buffer, the merge list and the free FIFO.
  bool lb_we_q = false;
  std::uint32_t lb_waddr_q = 0;
  bool lb_val_q = false;  // the row buffer write is {1, run_lab_q} (else 0)
  bool mrg_we_q = false;
  std::uint32_t mrg_waddr_q = 0, mrg_wdata_q = 0;
  bool fr_we_q = false;
  std::uint32_t fr_waddr_q = 0, fr_wdata_q = 0;
  bool fold_q = false;
  bool emit_q = false;
  bool accw_q = false;   // the run that ended in the clock before: acc write now
  bool ffold_q = false;  // facc_q holds a fold for the run
  Acc facc_q;            // acc read data, registered (fold, REGION; no reset)
  // Run registers.
  bool run_q = false;
  std::uint32_t run_lab_q = 0;
  std::uint32_t run_col_q = 0;
  std::uint32_t run_m00_q = 0, run_m10_q = 0, run_m01_q = 0;
  std::uint32_t run_x0_q = 0, run_y0_q = 0, run_x1_q = 0;
  // Output registers.
  Outputs out_;

  // Memories.
  bs_sdp_ram<std::uint32_t> u_cell_fifo;  // {m00, sx, sy}: kCellM00Bits, kCellSxBits, kCellSyBits
  bs_sdp_ram<Desc> u_desc_q;
  bs_sdp_ram<std::uint32_t> u_end_q;  // {aborted, overrun, cell write pointer}
  bs_sdp_ram<std::uint32_t> u_lbuf;   // {valid, label}
  bs_sdp_ram<std::uint64_t> u_p_a;    // parent (S2's read uses no other field)
  bs_sdp_ram<std::uint64_t> u_p_b;
  bs_sdp_ram<Acc> u_acc;
  bs_sdp_ram<std::uint32_t> u_live;
  bs_sdp_ram<std::uint32_t> u_merge;
  bs_sdp_ram<std::uint32_t> u_free;

  // Instrumentation.
  std::uint64_t two_hop_violations_ = 0;
  std::uint64_t timing_form_mismatches_ = 0;
  std::uint64_t prefetch_violations_ = 0;
  std::uint64_t max_row_cycles_ = 0;
  std::uint64_t row_cycles_ = 0;
  bool row_timing_ = false;
  std::uint64_t max_in_use_ = 0;
};

}  // namespace blinkspot::model
