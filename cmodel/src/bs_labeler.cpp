// bs_labeler: C++ twin of rtl/bs_labeler.v (see the header there for the design). Each step()
// computes every next-state value from the registers and the RAMs' registered read data, then
// clocks the RAMs and commits the registers: non-blocking semantics.
#include "blinkspot/model/bs_labeler.hpp"

#include <algorithm>
#include <stdexcept>

#include "blinkspot/cell_math.hpp"
#include "blinkspot/params.hpp"

namespace blinkspot::model {

namespace {

int clog2(int n) {
  int b = 0;
  while ((1 << b) < n) ++b;
  return b;
}

std::uint32_t ones(int bits) { return bits >= 32 ? 0xFFFFFFFFu : (1u << bits) - 1u; }

// Pipeline operations (OP_* of the RTL).
constexpr std::uint32_t OP_CELL = 0;
constexpr std::uint32_t OP_SEND = 1;
constexpr std::uint32_t OP_FLAT = 2;
constexpr std::uint32_t OP_COMP = 3;
constexpr std::uint32_t OP_FREE = 4;

// Frame-level states (ST_* of the RTL).
constexpr std::uint32_t ST_IDLE = 0;
constexpr std::uint32_t ST_ROW = 1;
constexpr std::uint32_t ST_SCAN = 2;
constexpr std::uint32_t ST_FLAT = 3;
constexpr std::uint32_t ST_COMP = 4;
constexpr std::uint32_t ST_FREE = 5;
constexpr std::uint32_t ST_WSCAN = 6;
constexpr std::uint32_t ST_WFLAT = 7;
constexpr std::uint32_t ST_WCOMP = 8;
constexpr std::uint32_t ST_WFREE = 9;
constexpr std::uint32_t ST_NEXT = 10;
constexpr std::uint32_t ST_END = 11;

constexpr int kQueueAddrBits = 2;  // frame queue: 4 frames (QA of the RTL)
// The field widths are params.hpp's (bs_widths.vh of the RTL): kCellCoordBits is CO, the cell
// coordinate bits of the item ports. The frame index and the m10 / m01 sums are kept in
// std::uint32_t, which wraps exactly as their RTL registers do only at 32 bits.
static_assert(kFrameIndexBits == 32 && kM10Bits == 32 && kM01Bits == 32);

}  // namespace

bs_labeler::bs_labeler(int max_width, int max_height, int max_labels)
    : max_width_(max_width),
      max_height_(max_height),
      max_labels_(max_labels),
      lb_(clog2(max_labels)),
      cb_(clog2(max_width / kCellSize)),
      xb_(cb_ + 1),
      yb_(clog2(max_height / kCellSize + 1)),
      rb_(std::max(1, clog2((max_width / kCellSize + 1) / 2))),
      fa_(cb_ + 1),
      lmask_(ones(lb_)),
      cmask_(ones(cb_)),
      xmask_(ones(xb_)),
      ymask_(ones(yb_)),
      rmask_(ones(rb_ + 1)),
      fmask_(ones(fa_ + 1)),
      qmask_(ones(kQueueAddrBits + 1)),
      lpmask_(ones(lb_ + 1)),
      u_cell_fifo(fa_),
      u_desc_q(kQueueAddrBits),
      u_end_q(kQueueAddrBits),
      u_lbuf(cb_),
      u_p_a(lb_),
      u_p_b(lb_),
      u_acc(lb_),
      u_live(rb_ + 1),
      u_merge(rb_ + 1),
      u_free(lb_) {
  if (max_width % kCellSize != 0 || max_width < kMinWidth || max_width > kLargestMaxWidth)
    throw std::invalid_argument("bs_labeler: MAX_WIDTH must be a multiple of 4 in 16 .. 2048");
  if (max_height % kCellSize != 0 || max_height < kMinHeight || max_height > kLargestMaxHeight)
    throw std::invalid_argument("bs_labeler: MAX_HEIGHT must be a multiple of 4 in 4 .. 2048");
  if (max_labels < kMinMaxLabels || max_labels > kLargestMaxLabels)
    throw std::invalid_argument("bs_labeler: MAX_LABELS must be in 4 .. 65536");
  reset();
}

void bs_labeler::reset() {
  in_frame_q = in_overrun_q = false;
  cell_wr_ptr_q = desc_wr_ptr_q = end_wr_ptr_q = 0;
  state_q = ST_IDLE;
  cur_ptr_q = 0;
  desc_seen_q = end_seen_q = false;
  cell_rd_ptr_q = 0;
  rd_wc_q = 0;
  fr_theta_l_q = fr_wc_q = fr_rows_q = 0;
  malformed_q = exhausted_q = false;
  row_q = idx_q = 0;
  live_cnt_cur_q = live_cnt_prev_q = merge_cnt_cur_q = merge_cnt_prev_q = 0;
  alloc_new_q = free_wr_q = free_rd_q = 0;
  free_head_q = 0;
  alloc_ok_q = true;
  alloc_pop_q = false;
  s1_v_q = s2_v_q = s3_v_q = s4_v_q = s5_v_q = s6_v_q = s7_v_q = false;
  s1_op_q = s2_op_q = s3_op_q = s4_op_q = s5_op_q = s6_op_q = s7_op_q = OP_CELL;
  s1_col_q = s2_col_q = s3_col_q = s4_col_q = s5_col_q = s6_col_q = s7_col_q = 0;
  s3_lab_q = s4_lab_q = s5_lab_q = s6_lab_q = s7_lab_q = 0;
  s3_lab_v_q = s4_lab_v_q = s5_lab_v_q = s6_lab_v_q = s7_lab_v_q = false;
  // the S0 read data (s2_lb_q, s2_live_q, s2_mrg_q, s2_m00_q, s2_sx_q, s2_sy_q) have no reset
  s3_m00_q = s4_m00_q = s5_m00_q = s6_m00_q = s7_m00_q = 0;
  s3_sx_q = s4_sx_q = s5_sx_q = s6_sx_q = 0;
  s3_sy_q = s4_sy_q = s5_sy_q = s6_sy_q = 0;
  s4_hit23_q = false;
  s4_fwd23_q = 0;
  s6_pm10_q = s6_pm01_q = 0;
  s5_row_q = 0;
  // s4_pa_q and s6_pb_q have no reset (as in the RTL)
  s5_p_q = s6_p_q = s7_p_q = 0;
  s7_e_q = 0;
  s7_active_q = false;
  s7_m10_q = s7_m01_q = 0;
  wr_prev_we_q = false;
  wr_prev_addr_q = 0;
  wr_prev_data_q = 0;
  wr_prev2_we_q = false;
  wr_prev2_addr_q = 0;
  wr_prev2_data_q = 0;
  s6_hit23_q = false;
  s6_fwd23_q = 0;
  lb_we_q = lb_val_q = mrg_we_q = fr_we_q = false;
  lb_waddr_q = mrg_waddr_q = mrg_wdata_q = fr_waddr_q = fr_wdata_q = 0;
  fold_q = emit_q = accw_q = ffold_q = false;
  // facc_q has no reset (as in the RTL)
  run_q = false;
  run_lab_q = run_col_q = 0;
  run_m00_q = run_m10_q = run_m01_q = 0;
  run_x0_q = run_y0_q = run_x1_q = 0;
  out_ = Outputs{};
  row_timing_ = false;
  row_cycles_ = 0;
}

void bs_labeler::step(const Inputs& in) {
  const std::uint32_t fdepth = 1u << fa_;
  const std::uint32_t qdepth = 1u << kQueueAddrBits;
  const std::uint32_t max_labels = static_cast<std::uint32_t>(max_labels_);
  const std::uint32_t coord_mask = ones(kCellCoordBits);
  const std::uint32_t m00_mask = ones(kM00Bits);

  // ---- field views of registers and read data
  const std::uint32_t eq = u_end_q.rdata();
  const bool end_aborted = (eq >> (fa_ + 2)) & 1u;
  const bool end_overrun = (eq >> (fa_ + 1)) & 1u;
  const std::uint32_t end_ptr = eq & fmask_;
  const Desc dq = u_desc_q.rdata();
  const std::uint32_t cf_rdata = u_cell_fifo.rdata();
  const std::uint32_t lbr = u_lbuf.rdata();
  const std::uint32_t live_r = u_live.rdata(), mrg_r = u_merge.rdata();
  // S2 holds the read data as they came (as the RTL, timing); the label is selected there and
  // read from P_a
  const std::uint32_t s2_lab = s2_op_q == OP_CELL   ? (s2_lb_q & lmask_)
                               : s2_op_q == OP_COMP ? s2_live_q
                                                    : s2_mrg_q;
  const bool s2_lab_v = s2_op_q == OP_CELL ? (((s2_lb_q >> lb_) & 1u) && row_q != 0) : true;
  // A P read issued in clock i returns the writes decided up to i - 2 (the write port is
  // registered) and is used, registered, in i + 2: it misses the writes decided in the three
  // clocks before the use; the newest hit wins. The newest is wr_prev_*_q at the use, the two
  // older ones are compared a clock before it (with wr_prev_*_q and wr_prev2_*_q then), as the
  // RTL forms them for timing.
  // P_a holds only the parent field (the only one its read uses), P_b the whole entry
  const std::uint64_t pa_entry = s4_pa_q << (1 + cb_);
  // the first read: the two older writes compared in S3 (s4_hit23_q, s4_fwd23_q, as the RTL
  // forms them for timing), the newest in S4
  const bool s3_hit2 = wr_prev_we_q && wr_prev_addr_q == s3_lab_q;
  const bool s3_hit3 = wr_prev2_we_q && wr_prev2_addr_q == s3_lab_q;
  const bool p1_hit1 = wr_prev_we_q && wr_prev_addr_q == s4_lab_q;
  const std::uint64_t p1 =
      p1_hit1 ? wr_prev_data_q
              : (s4_hit23_q ? static_cast<std::uint64_t>(s4_fwd23_q) << (1 + cb_) : pa_entry);
  // the second read: the two older writes compared in S5 (s6_hit23_q, s6_fwd23_q)
  const bool s5_hit2 = wr_prev_we_q && wr_prev_addr_q == s5_p_q;
  const bool s5_hit3 = wr_prev2_we_q && wr_prev2_addr_q == s5_p_q;
  const std::uint64_t p2 = (wr_prev_we_q && wr_prev_addr_q == s6_p_q) ? wr_prev_data_q
                           : s6_hit23_q                               ? s6_fwd23_q
                                                                      : s6_pb_q;
  const std::uint32_t p1_parent = static_cast<std::uint32_t>(p1 >> (1 + cb_)) & lmask_;
  // S7: the registered e, forwarded from the write of the clock before when that write hit the
  // address S4 read (s7_p_q) or e's parent (fwd4, the flatten's P[P[x]]). In the scan and the
  // complete phase every P write hits a root, so testing e's parent alone is the same (fwd4s,
  // as the RTL forms it for timing; checked below).
  const std::uint32_t e_lab = static_cast<std::uint32_t>(s7_e_q >> (1 + cb_)) & lmask_;
  const bool fwd4s = wr_prev_we_q && wr_prev_addr_q == e_lab;
  const bool fwd4 = fwd4s || (wr_prev_we_q && wr_prev_addr_q == s7_p_q);
  const std::uint64_t p3 = fwd4 ? wr_prev_data_q : s7_e_q;
  const std::uint64_t p3s = fwd4s ? wr_prev_data_q : s7_e_q;
  const std::uint32_t v_lab = static_cast<std::uint32_t>(p3s >> (1 + cb_)) & lmask_;
  const std::uint32_t v_par = static_cast<std::uint32_t>(p3s >> cb_) & 1u;
  const std::uint32_t v_col = static_cast<std::uint32_t>(p3s) & cmask_;
  const std::uint32_t row_par = row_q & 1u;
  const bool v_touched = v_par == row_par;
  // v == L exactly when v is touched with L's stamp column (two roots touched in this row have
  // different stamp columns): the RTL compares columns, not labels (timing; checked below).
  // The scan decides from e alone, gated by !fwd4s (the RTL's sc_*): every scan write is {the new
  // run label, its stamp} and leaves the run open, so a forwarding hit in the scan means v = L
  // (no merge, no stamp), and a run's first cell has no write in the clock before (checked below).
  const std::uint32_t e_col = static_cast<std::uint32_t>(s7_e_q) & cmask_;
  const bool e_touched = (static_cast<std::uint32_t>(s7_e_q >> cb_) & 1u) == row_par;
  const bool sc_ne_run = !fwd4s && !(e_touched && e_col == run_col_q);
  const bool sc_lose = !fwd4s && e_touched && e_col < run_col_q;
  const Acc a = u_acc.rdata();
  // Run totals: run registers plus the registered fold (a fold requested in S7 of clock n is in
  // facc_q in clock n + 2).
  const Acc& fa = facc_q;
  Acc t;
  t.m00 = (run_m00_q + (ffold_q ? fa.m00 : 0)) & m00_mask;
  t.m10 = run_m10_q + (ffold_q ? fa.m10 : 0);
  t.m01 = run_m01_q + (ffold_q ? fa.m01 : 0);
  t.x0 = (ffold_q && fa.x0 < run_x0_q) ? fa.x0 : run_x0_q;
  t.y0 = (ffold_q && fa.y0 < run_y0_q) ? fa.y0 : run_y0_q;
  t.x1 = (ffold_q && fa.x1 > run_x1_q) ? fa.x1 : run_x1_q;
  // The cell at S5 (products), S6 (moments, registered for S7) and at S7.
  const std::uint32_t c_x = s7_col_q & coord_mask;
  const std::uint32_t c_y = row_q & coord_mask;
  // the products 4*cx*m00, 4*cy*m00 are formed in S5 (s6_pm10_q, s6_pm01_q), the sums in S6
  cell_math::CellSums cs5;
  cs5.m00 = s5_m00_q;
  const std::uint32_t c5_pm10 = cell_math::cell_m10(cs5, s5_col_q & coord_mask);
  // (S5's row: its own copy of row_q, a clock late, as the RTL; the same row, checked below)
  const std::uint32_t c5_pm01 = cell_math::cell_m01(cs5, s5_row_q & coord_mask);
  const std::uint32_t c6_m10 = s6_pm10_q + s6_sx_q;
  const std::uint32_t c6_m01 = s6_pm01_q + s6_sy_q;
  const bool s6_active = s6_op_q == OP_CELL && cell_math::cell_active(s6_m00_q, fr_theta_l_q);
  // max(cell, t.x1) = max(fold, cell, run) from three comparisons in parallel, as the RTL forms
  // it (timing): the fold wins only when it exceeds both, otherwise the larger of cell and run.
  const bool cx_gt_run = c_x > run_x1_q;
  const bool fx_gt_run = fa.x1 > run_x1_q;
  const bool fx_gt_cx = fa.x1 > c_x;
  const std::uint32_t tc_x1 =
      (ffold_q && fx_gt_run && fx_gt_cx) ? fa.x1 : (cx_gt_run ? c_x : run_x1_q);
  const std::uint32_t c_m10 = s7_m10_q;
  const std::uint32_t c_m01 = s7_m01_q;
  const bool s7_active = s7_active_q;
  // a whole row is in the FIFO: the sign of (available - fr_wc_q) mod 2^(FA+1), from rd_wc_q =
  // cell_rd_ptr_q + fr_wc_q of the clock before (timing, as the RTL forms it)
  const std::uint32_t row_left = ((end_seen_q ? end_ptr : cell_wr_ptr_q) - rd_wc_q) & fmask_;
  const bool row_in_fifo = (row_left >> fa_) == 0;
  const std::uint32_t cells_used = (cell_wr_ptr_q - cell_rd_ptr_q) & fmask_;
  const bool pipe_empty = !s1_v_q && !s2_v_q && !s3_v_q && !s4_v_q && !s5_v_q && !s6_v_q && !s7_v_q;
  const bool final_row = row_q == fr_rows_q;

  const std::uint32_t after_free = final_row ? ST_END : ST_NEXT;
  const std::uint32_t after_comp = (!final_row && merge_cnt_prev_q != 0) ? ST_FREE : after_free;
  const std::uint32_t after_flat = live_cnt_prev_q != 0 ? ST_COMP : after_comp;
  const std::uint32_t after_scan = merge_cnt_cur_q != 0 ? ST_FLAT : after_flat;
  const std::uint32_t kCell = static_cast<std::uint32_t>(kCellSize);
  const bool size_bad = dq.width < kCell || dq.width > static_cast<std::uint32_t>(max_width_) ||
                        dq.width % kCell != 0 || dq.height < kCell ||
                        dq.height > static_cast<std::uint32_t>(max_height_) ||
                        dq.height % kCell != 0;

  // ---- input side
  bool in_frame_d = in_frame_q, in_overrun_d = in_overrun_q;
  std::uint32_t cell_wr_ptr_d = cell_wr_ptr_q, desc_wr_ptr_d = desc_wr_ptr_q,
                end_wr_ptr_d = end_wr_ptr_q;
  bs_sdp_ram<std::uint32_t>::Inputs cf_in;
  bs_sdp_ram<Desc>::Inputs dq_in;
  bs_sdp_ram<std::uint32_t>::Inputs eq_in;
  if (in_frame_q && in.cell_valid && !in_overrun_q) {
    // cells_used <= fdepth = 2^fa: its top bit is the full test, as the RTL forms it
    if ((cells_used & fdepth) != 0) {
      in_overrun_d = true;
    } else {
      cf_in.we = true;
      cf_in.waddr = cell_wr_ptr_q & (fdepth - 1);
      cf_in.wdata = ((in.cell_m00 & ones(kCellM00Bits)) << (kCellSxBits + kCellSyBits)) |
                    ((in.cell_sx & ones(kCellSxBits)) << kCellSyBits) |
                    (in.cell_sy & ones(kCellSyBits));
      cell_wr_ptr_d = (cell_wr_ptr_q + 1) & fmask_;
    }
  }
  eq_in.waddr = end_wr_ptr_q & (qdepth - 1);
  eq_in.wdata = (static_cast<std::uint32_t>(!(in.cell_valid && in.cell_eof)) << (fa_ + 2)) |
                (static_cast<std::uint32_t>(in_overrun_d) << (fa_ + 1)) | cell_wr_ptr_d;
  if (in_frame_q && (in.abort || in.sof || (in.cell_valid && in.cell_eof))) {
    eq_in.we = true;
    end_wr_ptr_d = (end_wr_ptr_q + 1) & qmask_;
    in_frame_d = false;
  }
  const bool frame_drop_d = in.sof && ((desc_wr_ptr_q - cur_ptr_q) & qmask_) == qdepth;
  if (in.sof) {
    if (!frame_drop_d) {
      dq_in.we = true;
      dq_in.waddr = desc_wr_ptr_q & (qdepth - 1);
      dq_in.wdata =
          Desc{in.frame_index, in.frame_width & ones(kImageSizeBits),
               in.frame_height & ones(kImageSizeBits), in.frame_theta_b & ones(kThetaBBits),
               in.frame_theta_l & ones(kThetaLBits)};
      desc_wr_ptr_d = (desc_wr_ptr_q + 1) & qmask_;
      in_frame_d = true;
      in_overrun_d = false;
    }
  }

  // ---- frame FSM and S0 issue
  std::uint32_t state_d = state_q, cur_ptr_d = cur_ptr_q, cell_rd_ptr_d = cell_rd_ptr_q;
  bool malformed_d = malformed_q;
  std::uint32_t row_d = row_q, idx_d = idx_q;
  std::uint32_t live_cnt_cur_d = live_cnt_cur_q, live_cnt_prev_d = live_cnt_prev_q;
  std::uint32_t merge_cnt_cur_d = merge_cnt_cur_q, merge_cnt_prev_d = merge_cnt_prev_q;
  bool s1_v_d = false;
  std::uint32_t s1_op_d = OP_CELL;
  const std::uint32_t s1_col_d = idx_q & cmask_;
  std::uint32_t cf_raddr = cell_rd_ptr_q & (fdepth - 1);
  const std::uint32_t lb_raddr = idx_q & cmask_;
  const std::uint32_t rb_mask = ones(rb_);
  const std::uint32_t live_raddr = (((~row_q) & 1u) << rb_) | (idx_q & rb_mask);
  std::uint32_t mrg_raddr = ((row_q & 1u) << rb_) | (idx_q & rb_mask);
  bool hdr_now = false, trl_now = false, setup_now = false;
  std::uint32_t trl_flags = 0;
  switch (state_q) {
    case ST_IDLE:
      if (desc_seen_q) {
        hdr_now = setup_now = true;
        malformed_d = size_bad;
        row_d = 0;
        live_cnt_cur_d = live_cnt_prev_d = merge_cnt_cur_d = merge_cnt_prev_d = 0;
        state_d = size_bad ? ST_END : ST_ROW;
      }
      break;
    case ST_ROW:
      idx_d = 0;
      // the row's counters start at 0 in every ROW clock (timing, as the RTL): nothing reads them
      // before the scan
      live_cnt_cur_d = merge_cnt_cur_d = 0;
      if (final_row) {
        state_d = after_flat;
      } else if (end_seen_q && (end_aborted || end_overrun)) {
        state_d = ST_END;
      } else if (row_in_fifo) {
        state_d = ST_SCAN;
      } else if (end_seen_q) {
        malformed_d = true;
        state_d = ST_END;
      }
      break;
    case ST_SCAN:
      if (exhausted_q) {
        state_d = ST_WSCAN;
      } else {
        s1_v_d = true;
        idx_d = (idx_q + 1) & xmask_;
        if (idx_q == fr_wc_q) {
          s1_op_d = OP_SEND;
          state_d = ST_WSCAN;
        } else {
          s1_op_d = OP_CELL;
          cell_rd_ptr_d = (cell_rd_ptr_q + 1) & fmask_;
        }
      }
      break;
    case ST_WSCAN:
      if (pipe_empty) {
        state_d = exhausted_q ? ST_END : after_scan;
        idx_d = after_scan == ST_FLAT ? ((merge_cnt_cur_q - 1) & xmask_) : 0;
      }
      break;
    case ST_FLAT:
      s1_v_d = true;
      s1_op_d = OP_FLAT;
      idx_d = (idx_q - 1) & xmask_;
      if (idx_q == 0) state_d = ST_WFLAT;
      break;
    case ST_WFLAT:
      idx_d = 0;
      if (pipe_empty) state_d = after_flat;
      break;
    case ST_COMP:
      s1_v_d = true;
      s1_op_d = OP_COMP;
      idx_d = (idx_q + 1) & xmask_;
      if (((idx_q + 1) & xmask_) == live_cnt_prev_q) state_d = ST_WCOMP;
      break;
    case ST_WCOMP:
      idx_d = 0;
      if (pipe_empty) state_d = after_comp;
      break;
    case ST_FREE:
      s1_v_d = true;
      s1_op_d = OP_FREE;
      mrg_raddr = (((~row_q) & 1u) << rb_) | (idx_q & rb_mask);
      idx_d = (idx_q + 1) & xmask_;
      if (((idx_q + 1) & xmask_) == merge_cnt_prev_q) state_d = ST_WFREE;
      break;
    case ST_WFREE:
      if (pipe_empty) state_d = after_free;
      break;
    case ST_NEXT:
      row_d = (row_q + 1) & ymask_;
      live_cnt_prev_d = live_cnt_cur_q;
      merge_cnt_prev_d = merge_cnt_cur_q;
      state_d = ST_ROW;
      break;
    case ST_END:
      // Until the frame's end is known, every cell in the FIFO is this frame's: drop them.
      if (!end_seen_q) {
        cell_rd_ptr_d = cell_wr_ptr_q;
      } else {
        trl_now = true;
        if (end_aborted || malformed_q) trl_flags |= 1u << kFlagMalformed;
        if (exhausted_q) trl_flags |= 1u << kFlagLabelsExhausted;
        if (end_overrun) trl_flags |= 1u << kFlagLabelerOverrun;
        cell_rd_ptr_d = end_ptr;
        cur_ptr_d = (cur_ptr_q + 1) & qmask_;
        state_d = ST_IDLE;
      }
      break;
    default:
      state_d = ST_IDLE;
      break;
  }

  // ---- S4
  const std::uint32_t pb_raddr = p1_parent;

  // ---- S7
  bool exhausted_d = exhausted_q;
  std::uint32_t alloc_new_d = alloc_new_q, free_wr_d = free_wr_q, free_rd_d = free_rd_q;
  bool fold_d = false, emit_d = false, accw_d = false;
  bool run_d = run_q;
  std::uint32_t run_lab_d = run_lab_q, run_col_d = run_col_q;
  std::uint32_t run_m00_d = t.m00, run_m10_d = t.m10, run_m01_d = t.m01;
  std::uint32_t run_x0_d = t.x0, run_y0_d = t.y0, run_x1_d = t.x1;
  auto pent = [&](std::uint32_t parent, std::uint32_t par, std::uint32_t col) {
    return (static_cast<std::uint64_t>(parent) << (1 + cb_)) |
           (static_cast<std::uint64_t>(par) << cb_) | col;
  };
  // Simulation check of the two-hop argument: is x a root in P (the RAM plus the write decided in
  // the clock before, which the RAM receives in this clock)?
  auto p_is_root = [&](std::uint32_t x) {
    const std::uint64_t parent = (wr_prev_we_q && wr_prev_addr_q == x)
                                     ? (wr_prev_data_q >> (1 + cb_)) & lmask_
                                     : u_p_a.peek(x);
    return parent == x;
  };
  // The timing forms the RTL relies on, each against the direct value it stands for: in the scan
  // (for a valid label above) and the complete phase fwd4s == fwd4; where the scan compares v with
  // L (inside a run, or a run starting right after one ended) the stamp test sc_ne_run == (v != L);
  // the scan's decision from e (sc_lose inside a run, e itself at a run's first cell) equals the
  // one from v.
  if (s7_v_q && (s7_op_q == OP_COMP || (s7_op_q == OP_CELL && s7_lab_v_q)) && fwd4s != fwd4)
    ++timing_form_mismatches_;
  if (s7_v_q && !exhausted_q && s7_op_q == OP_CELL && s7_active_q && s7_lab_v_q &&
      (run_q || accw_q) && sc_ne_run != (v_lab != run_lab_q))
    ++timing_form_mismatches_;
  if (s7_v_q && !exhausted_q && s7_op_q == OP_CELL && s7_active_q && s7_lab_v_q &&
      (run_q ? sc_lose != (v_touched && v_col < run_col_q) : (fwd4s || v_lab != e_lab)))
    ++timing_form_mismatches_;
  // ... and two of session 17's: S5's product takes its own row copy (the row of the cell in S5),
  // and the overrun test reads the cell FIFO fill's top bit (the fill is at most the depth)
  if (s5_v_q && s5_op_q == OP_CELL && s5_row_q != row_q) ++timing_form_mismatches_;
  if (cells_used > fdepth) ++timing_form_mismatches_;
  bs_sdp_ram<std::uint64_t>::Inputs p_in;
  p_in.waddr = e_lab;
  p_in.wdata = pent(e_lab, row_par, s7_col_q);
  // The acc write of a run comes in the clock after its end, from the run totals (registers).
  bs_sdp_ram<Acc>::Inputs acc_in;
  acc_in.we = accw_q;
  acc_in.waddr = run_lab_q;
  acc_in.wdata = Acc{t.m00, t.m10, t.m01, t.x0, t.y0, t.x1, c_y};
  // from registers only, as the RTL (timing): the complete phase always reads at rho
  // (the complete phase at rho in S6, a clock before its decision, so that its REGION comes from
  // facc_q: the acc read data have one load, as in the RTL; the scan at e's label in S7)
  acc_in.raddr = s6_op_q == OP_COMP ? s6_p_q : e_lab;
  bs_sdp_ram<std::uint32_t>::Inputs live_in;
  live_in.waddr = ((row_q & 1u) << rb_) | (live_cnt_cur_q & rb_mask);
  live_in.wdata = run_lab_q;
  bs_sdp_ram<std::uint32_t>::Inputs mrg_in;
  mrg_in.waddr = ((row_q & 1u) << rb_) | (merge_cnt_cur_q & rb_mask);
  mrg_in.wdata = e_lab;
  bs_sdp_ram<std::uint32_t>::Inputs lb_in;
  lb_in.waddr = s7_col_q;  // the data: {1, run_lab_q} a clock later when active (lb_val_q)
  bs_sdp_ram<std::uint32_t>::Inputs fr_in;
  fr_in.waddr = free_wr_q & lmask_;
  fr_in.wdata = s7_p_q;
  // never-used labels first, then the free FIFO's head (registered flags, as the RTL)
  const bool alloc_ok = alloc_ok_q, alloc_pop = alloc_pop_q;
  const std::uint32_t alloc_lab = alloc_pop_q ? free_head_q : alloc_new_q & lmask_;
  {
    // the argument for the one-clock-old flags (rtl/bs_labeler.v): exact at every allocation
    const bool exact_ok = alloc_new_q != max_labels || free_wr_q != free_rd_q;
    const bool exact_pop = alloc_new_q == max_labels && free_wr_q != free_rd_q;
    const bool attempt =
        s7_v_q && !exhausted_q && s7_op_q == OP_CELL && s7_active_q && !run_q && !s7_lab_v_q;
    if (attempt && (alloc_ok_q != exact_ok || alloc_pop_q != exact_pop)) ++prefetch_violations_;
  }

  if (s7_v_q && !exhausted_q && (s7_op_q == OP_CELL || s7_op_q == OP_SEND)) {
    lb_in.we = s7_op_q == OP_CELL;
    if (!s7_active) {
      if (run_q) {
        accw_d = true;
        live_in.we = true;
        live_cnt_cur_d = (live_cnt_cur_q + 1) & rmask_;
      }
      run_d = false;
    } else {
      if (!run_q) {
        run_m00_d = s7_m00_q;
        run_m10_d = c_m10;
        run_m01_d = c_m01;
        run_x0_d = c_x;
        run_y0_d = c_y;
        run_x1_d = c_x;
        run_d = true;
        if (s7_lab_v_q) {
          // Simulation check of the two-hop argument: v must be a root in P.
          if (!p_is_root(v_lab)) ++two_hop_violations_;
          run_lab_d = e_lab;
          if (accw_q && !sc_ne_run) {
            // v's acc write (the run that just ended) is this clock's: continue from the run
            // registers, which hold its totals, instead of folding.
            run_m00_d = (t.m00 + s7_m00_q) & m00_mask;
            run_m10_d = t.m10 + c_m10;
            run_m01_d = t.m01 + c_m01;
            run_x0_d = t.x0;
            run_y0_d = t.y0;
            run_x1_d = tc_x1;
          } else {
            fold_d = true;
          }
          if (!e_touched) {
            p_in.we = true;
            run_col_d = s7_col_q;
          } else {
            run_col_d = e_col;
          }
        } else if (alloc_ok) {
          run_lab_d = alloc_lab;
          run_col_d = s7_col_q;
          p_in.we = true;
          p_in.waddr = alloc_lab;
          p_in.wdata = pent(alloc_lab, row_par, s7_col_q);
          if (alloc_pop) {
            free_rd_d = (free_rd_q + 1) & lpmask_;
            // the prefetch argument (rtl/bs_labeler.v, free_head_q): the register is the head
            if (free_head_q != u_free.peek(free_rd_q & lmask_)) ++prefetch_violations_;
          } else {
            alloc_new_d = (alloc_new_q + 1) & lpmask_;
          }
        } else {
          exhausted_d = true;
          lb_in.we = false;
          run_d = false;
        }
      } else {
        run_m00_d = (t.m00 + s7_m00_q) & m00_mask;
        run_m10_d = t.m10 + c_m10;
        run_m01_d = t.m01 + c_m01;
        run_x1_d = tc_x1;
        if (s7_lab_v_q) {
          if (!p_is_root(v_lab)) ++two_hop_violations_;
        }
        if (s7_lab_v_q && sc_ne_run) {
          fold_d = true;
          p_in.we = true;
          mrg_in.we = true;
          merge_cnt_cur_d = (merge_cnt_cur_q + 1) & rmask_;
          if (sc_lose) {
            p_in.waddr = run_lab_q;
            p_in.wdata = pent(e_lab, row_par, e_col);
            mrg_in.wdata = run_lab_q;
            run_lab_d = e_lab;
            run_col_d = e_col;
          } else {
            p_in.wdata = pent(run_lab_q, row_par, run_col_q);
          }
        }
      }
    }
  }

  if (s7_v_q && s7_op_q == OP_FLAT) {
    p_in.we = true;
    p_in.waddr = s7_lab_q;
    p_in.wdata = p3;
  }

  if (s7_v_q && s7_op_q == OP_COMP && v_lab == s7_p_q && v_par != row_par) {
    p_in.we = true;
    p_in.waddr = s7_p_q;
    p_in.wdata = pent(s7_p_q, row_par, 0);
    emit_d = true;
    fr_in.we = true;
  }
  if (s1_v_q && s1_op_q == OP_FREE) {
    fr_in.we = true;
    fr_in.wdata = u_merge.rdata();
  }
  if (fr_in.we) free_wr_d = (free_wr_q + 1) & lpmask_;

  // The P write address as the RTL forms it (flat, for timing): equal to the cases above
  // whenever the write is enabled; wr_prev_addr_q holds it either way.
  if (s7_op_q == OP_FLAT)
    p_in.waddr = s7_lab_q;
  else if (s7_op_q == OP_COMP)
    p_in.waddr = s7_p_q;
  else if (!run_q && !s7_lab_v_q)
    p_in.waddr = alloc_lab;
  else
    p_in.waddr = (run_q && e_touched && e_col < run_col_q) ? run_lab_q : e_lab;

  if (setup_now) {
    exhausted_d = false;
    alloc_new_d = free_wr_d = free_rd_d = 0;
    run_d = false;
  }

  // ---- outputs (registered)
  Outputs out_d = out_;
  out_d.item_valid = hdr_now || trl_now || emit_q;
  if (hdr_now) {
    out_d.item_kind = static_cast<std::uint32_t>(kItemHeader);
    out_d.item_frame_index = dq.index;
    out_d.item_width = dq.width;
    out_d.item_height = dq.height;
    out_d.item_theta_b = dq.theta_b;
    out_d.item_theta_l = dq.theta_l;
  }
  if (emit_q) out_d.item_kind = static_cast<std::uint32_t>(kItemRegion);
  if (trl_now) out_d.item_kind = static_cast<std::uint32_t>(kItemTrailer);
  if (hdr_now || trl_now || emit_q) {
    out_d.item_m00 = emit_q ? facc_q.m00 : 0;
    out_d.item_m10 = emit_q ? facc_q.m10 : 0;
    out_d.item_m01 = emit_q ? facc_q.m01 : 0;
    out_d.item_cell_x0 = emit_q ? facc_q.x0 : 0;
    out_d.item_cell_y0 = emit_q ? facc_q.y0 : 0;
    out_d.item_cell_x1 = emit_q ? facc_q.x1 : 0;
    out_d.item_cell_y1 = emit_q ? facc_q.y1 : 0;
    out_d.item_flags = trl_now ? trl_flags : 0;
  }
  out_d.busy = desc_wr_ptr_d != cur_ptr_d || trl_now;
  out_d.frame_drop = frame_drop_d;

  // ---- instrumentation: clocks from a row's scan start to the next row boundary
  if (state_q == ST_ROW && state_d == ST_SCAN) {
    row_timing_ = true;
    row_cycles_ = 0;
  }
  if (row_timing_) {
    ++row_cycles_;
    if (state_d == ST_ROW || state_d == ST_END) {
      row_timing_ = false;
      max_row_cycles_ = std::max(max_row_cycles_, row_cycles_);
    }
  }
  {
    const std::uint64_t in_use =
        alloc_new_q - ((free_wr_q - free_rd_q) & lpmask_);  // allocated, not free
    max_in_use_ = std::max(max_in_use_, in_use);
  }

  // ---- clock the RAMs (all reads enabled every clock, as in the RTL)
  cf_in.re = true;
  cf_in.raddr = cf_raddr;
  u_cell_fifo.step(cf_in);
  dq_in.re = true;
  dq_in.raddr = cur_ptr_d & (qdepth - 1);
  u_desc_q.step(dq_in);
  eq_in.re = true;
  eq_in.raddr = cur_ptr_d & (qdepth - 1);
  u_end_q.step(eq_in);
  // The row buffer, merge list, free FIFO and P are written from their registered write ports.
  // Ports as {we, waddr, wdata, re, raddr}.
  // The row buffer's data: {1, run_lab_q} for an active cell (run_lab_q holds the run label the
  // S7 decision of the clock before chose), else 0.
  u_lbuf.step({lb_we_q, lb_waddr_q, lb_val_q ? (1u << lb_) | run_lab_q : 0u, true, lb_raddr});
  // the P RAMs' read data before this edge, as s4_pa_q and s6_pb_q sample them
  const std::uint64_t pa_rdata = u_p_a.rdata(), pb_rdata = u_p_b.rdata();
  bs_sdp_ram<std::uint64_t>::Inputs pa_in, pb_in;
  pa_in.we = pb_in.we = wr_prev_we_q;
  pa_in.waddr = pb_in.waddr = wr_prev_addr_q;
  pa_in.wdata = (wr_prev_data_q >> (1 + cb_)) & lmask_;  // the parent field only
  pb_in.wdata = wr_prev_data_q;
  pa_in.re = true;
  pa_in.raddr = s2_lab;
  pb_in.re = true;
  pb_in.raddr = pb_raddr;
  u_p_a.step(pa_in);
  u_p_b.step(pb_in);
  acc_in.re = true;
  u_acc.step(acc_in);
  live_in.re = true;
  live_in.raddr = live_raddr;
  u_live.step(live_in);
  u_merge.step({mrg_we_q, mrg_waddr_q, mrg_wdata_q, true, mrg_raddr});
  const std::uint32_t fr_rdata = u_free.rdata();  // before this edge, as free_head_q samples
  u_free.step({fr_we_q, fr_waddr_q, fr_wdata_q, true, free_rd_d & lmask_});

  // ---- commit the registers
  in_frame_q = in_frame_d;
  in_overrun_q = in_overrun_d;
  cell_wr_ptr_q = cell_wr_ptr_d;
  // Seen flags: the pointers as of this clock against the slot read this clock.
  desc_seen_q = desc_wr_ptr_q != cur_ptr_d;
  end_seen_q = end_wr_ptr_q != cur_ptr_d;
  desc_wr_ptr_q = desc_wr_ptr_d;
  end_wr_ptr_q = end_wr_ptr_d;
  state_q = state_d;
  cur_ptr_q = cur_ptr_d;
  rd_wc_q = (cell_rd_ptr_q + (setup_now ? (dq.width / kCell) & xmask_ : fr_wc_q)) & fmask_;
  cell_rd_ptr_q = cell_rd_ptr_d;
  if (setup_now) {
    fr_theta_l_q = dq.theta_l;
    fr_wc_q = (dq.width / kCell) & xmask_;
    fr_rows_q = (dq.height / kCell) & ymask_;
  }
  malformed_q = malformed_d;
  exhausted_q = exhausted_d;
  s5_row_q = row_q;  // before row_q is overwritten
  row_q = row_d;
  idx_q = idx_d;
  live_cnt_cur_q = live_cnt_cur_d;
  live_cnt_prev_q = live_cnt_prev_d;
  merge_cnt_cur_q = merge_cnt_cur_d;
  merge_cnt_prev_q = merge_cnt_prev_d;
  // from the allocator's registers before this edge (one clock old: the RTL's header)
  alloc_ok_q = alloc_new_q != max_labels || free_wr_q != free_rd_q;
  alloc_pop_q = alloc_new_q == max_labels && free_wr_q != free_rd_q;
  alloc_new_q = alloc_new_d;
  free_wr_q = free_wr_d;
  free_rd_q = free_rd_d;
  free_head_q = fr_rdata;
  lb_val_q = s7_active_q;  // before S7 advances
  // Pipeline: S7 <- S6, ..., S2 <- S1, S1 <- S0 (FREE ends in S1).
  s7_v_q = s6_v_q;
  s7_op_q = s6_op_q;
  s7_col_q = s6_col_q;
  s7_lab_q = s6_lab_q;
  s7_lab_v_q = s6_lab_v_q;
  s7_m00_q = s6_m00_q;
  s7_p_q = s6_p_q;
  s7_e_q = p2;
  s7_active_q = s6_active;
  s7_m10_q = c6_m10;
  s7_m01_q = c6_m01;
  s6_v_q = s5_v_q;
  s6_op_q = s5_op_q;
  s6_col_q = s5_col_q;
  s6_lab_q = s5_lab_q;
  s6_lab_v_q = s5_lab_v_q;
  s6_m00_q = s5_m00_q;
  s6_sx_q = s5_sx_q;
  s6_sy_q = s5_sy_q;
  s6_pm10_q = c5_pm10;
  s6_pm01_q = c5_pm01;
  s6_p_q = s5_p_q;
  s6_hit23_q = s5_hit2 || s5_hit3;
  s6_fwd23_q = s5_hit2 ? wr_prev_data_q : wr_prev2_data_q;
  s6_pb_q = pb_rdata;
  s5_v_q = s4_v_q;
  s5_op_q = s4_op_q;
  s5_col_q = s4_col_q;
  s5_lab_q = s4_lab_q;
  s5_lab_v_q = s4_lab_v_q;
  s5_m00_q = s4_m00_q;
  s5_sx_q = s4_sx_q;
  s5_sy_q = s4_sy_q;
  s5_p_q = p1_parent;
  s4_v_q = s3_v_q;
  s4_op_q = s3_op_q;
  s4_col_q = s3_col_q;
  s4_lab_q = s3_lab_q;
  s4_lab_v_q = s3_lab_v_q;
  s4_m00_q = s3_m00_q;
  s4_sx_q = s3_sx_q;
  s4_sy_q = s3_sy_q;
  s4_pa_q = pa_rdata;
  s4_hit23_q = s3_hit2 || s3_hit3;
  s4_fwd23_q = static_cast<std::uint32_t>(
      ((s3_hit2 ? wr_prev_data_q : wr_prev2_data_q) >> (1 + cb_)) & lmask_);
  s3_v_q = s2_v_q;
  s3_op_q = s2_op_q;
  s3_col_q = s2_col_q;
  s3_lab_q = s2_lab;
  s3_lab_v_q = s2_lab_v;
  s3_m00_q = s2_m00_q;
  s3_sx_q = s2_sx_q;
  s3_sy_q = s2_sy_q;
  s2_v_q = s1_v_q && s1_op_q != OP_FREE;
  s2_op_q = s1_op_q;
  s2_col_q = s1_col_q;
  s2_lb_q = lbr;
  s2_live_q = live_r;  // read data before this edge (the RAMs have stepped)
  s2_mrg_q = mrg_r;
  s2_m00_q = (cf_rdata >> (kCellSxBits + kCellSyBits)) & ones(kCellM00Bits);
  s2_sx_q = (cf_rdata >> kCellSyBits) & ones(kCellSxBits);
  s2_sy_q = cf_rdata & ones(kCellSyBits);
  s1_v_q = s1_v_d;
  s1_op_q = s1_op_d;
  s1_col_q = s1_col_d;
  wr_prev2_we_q = wr_prev_we_q;
  wr_prev2_addr_q = wr_prev_addr_q;
  wr_prev2_data_q = wr_prev_data_q;
  wr_prev_we_q = p_in.we;
  wr_prev_addr_q = static_cast<std::uint32_t>(p_in.waddr);
  wr_prev_data_q = p_in.wdata;
  lb_we_q = lb_in.we;
  lb_waddr_q = static_cast<std::uint32_t>(lb_in.waddr);
  mrg_we_q = mrg_in.we;
  mrg_waddr_q = static_cast<std::uint32_t>(mrg_in.waddr);
  mrg_wdata_q = mrg_in.wdata;
  fr_we_q = fr_in.we;
  fr_waddr_q = static_cast<std::uint32_t>(fr_in.waddr);
  fr_wdata_q = fr_in.wdata;
  ffold_q = fold_q;  // before fold_q is overwritten
  facc_q = a;
  fold_q = fold_d;
  emit_q = emit_d;
  accw_q = accw_d;
  run_q = run_d;
  run_lab_q = run_lab_d;
  run_col_q = run_col_d;
  run_m00_q = run_m00_d;
  run_m10_q = run_m10_d;
  run_m01_q = run_m01_d;
  run_x0_q = run_x0_d;
  run_y0_q = run_y0_d;
  run_x1_q = run_x1_d;
  out_ = out_d;
}

}  // namespace blinkspot::model
