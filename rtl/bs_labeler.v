// bs_labeler: 4-connected labeling of active cells, label-domain moment sums, completion
// detection and label recycling (docs/architecture.md 2.3, docs/labeler.md).
//
// Input: the cells of bs_cell_accumulator (one per clock at most, no ready). They go into a cell
// FIFO of two cell rows, and each frame's descriptor (at sof_i) and end record (at cell_eof_i or
// abort_i) go into two small queues, so that the labeler may still work on frame n while frame
// n+1 arrives. Output: per frame one HEADER, its REGION items (sorted by cell_y1, then by the
// column of the region's leftmost active cell in row cell_y1) and one TRAILER.
//
// The labeler works on one cell row r at a time, once the whole row is in the cell FIFO, so the
// scan never stalls mid-row. Every phase feeds one item per clock into one shared pipeline:
//   S0  issue: cell FIFO + label row buffer (scan) or a list RAM (other phases) are read
//   S1  their read data are registered as they come (s2_*)
//   S2  the label x (provisional label above, or list entry) is selected: read P_a[x]
//   S3  P_a's read data are registered as they come (s4_pa_q)
//   S4  p = P[x] (forwarded) is known: read P_b[p.parent]
//   S5  P_b's read data are registered as they come (s6_pb_q); the cell's 4*cx*m00, 4*cy*m00
//   S6  e = P[p] (forwarded) is registered (s7_e_q), with the cell's moments (s7_m10_q, ...);
//       complete phase: read acc[rho]
//   S7  e is forwarded once more from the P write of the clock before (one more hop when that
//       write hit e's parent): act (merge decision, P write, list writes, acc read)
//   S8  acc read data is registered (facc_q): for the fold (scan), or as REGION (complete)
//   S9  the registered fold is added into the run totals (t_*)
// Every RAM read that feeds the pipeline's logic is registered first (S1, S3, S5, facc_q), so
// no RAM's clock-to-output precedes that logic (timing: 4.26 ns in a DP16KD without its output
// register; scripts/ecp5_outreg.py can move the register into it where it has no reset and is
// the read's only load). The merge list's read data also feed the FREE phase's free FIFO push
// (through its data multiplexer); the acc read data only facc_q (the complete phase reads in S6
// for that, see facc_q).
// A RAM read returns the memory before the write of the same clock. The P write port is
// registered (timing: the S7 decision ends in registers, wr_prev_*_q, and the RAMs are written
// from them one clock later), and the P reads are used one clock after their data arrive, so a
// P read misses the writes decided in the three clocks before its use; every P read is
// forwarded from them (newest first: wr_prev_*_q at the use, the two older ones compared a clock
// before it against wr_prev_*_q and wr_prev2_*_q), which gives exactly the P as of all writes
// decided before the use, and the registered e of S7 from the write of S6's clock. The row buffer, merge list and free FIFO write ports are registered too
// (lb_*_q, mrg_*_q, fr_*_q: the S7 decision does not reach a RAM port); each of them is read at
// least two clocks after the write lands (row buffer: next row; merge list: after the scan's
// drain; free FIFO: the argument at free_head_q). Between phases the pipeline drains.
//
// Phases of row r:
//   SCAN   left to right. Run label L: at a run's first cell the root v of the cell above, or a
//          fresh label. Meeting a root v != L merges the classes; the winner is the class
//          touched first in this row (smaller stamp column; a class touched now has stamp = the
//          current column, so L wins over it). Loser: P[loser] <- {winner, winner's stamp},
//          pushed on the row's merge list. Every class that joins the run has its accumulator
//          read once and folded into the run registers, so acc[L] <- run is a plain write in
//          the clock after the run's end (from registers only; a run starting in that clock on
//          the same class continues from the run totals instead of reading acc),
//          and L is appended to the row's live list.
//   FLAT   the row's merge list in reverse order: P[x] <- P[P[x]].
//   COMP   the previous row's live list: rho = P[l]; if rho is a root not touched in row r,
//          its region has ended: REGION from acc[rho], rho stamped as touched (so that
//          duplicates in the list do not emit again) and pushed on the free FIFO.
//   FREE   the labels merged in row r-1 go to the free FIFO (nothing refers to them any more).
// After the last row, COMP runs once more for the last row's live list (a virtual empty row).
//
// Why two reads of P suffice (v = P[P[u]] is a root whenever the scan uses it). Let u be a
// label in the row buffer and y = P[u] its root at the end of row r-1 (flattened; y = u when u
// is a root). During the scan of row r, y may lose a merge to z (y -> z), and z may later lose
// to w (y -> z -> w). Two hops from u reach the root as long as y's chain has at most one hop
// (u != y) or two hops (u == y). Claim: once y's chain has two hops, no label of y's class
// occurs in the row buffer at or right of the scan position, so it is never looked up again.
//  - The labels of row r-1 never interleave: two components of the image above row r that
//    alternate a...b...a...b along row r-1 would have to cross.
//  - "Earlier-touched class wins": z beat y, so z was first touched in this row left of y's
//    first touch; w beat z, so w was touched left of z's first touch.
//  - The merge z -> w happens at the current run, right of the run that put u's class into z.
//    After it, w's class connects, through the rows above and through row r, a point left of
//    y's class with the current scan position: y's row r-1 cells are enclosed between them, and
//    a cell of y's class right of the scan position would have to cross w's class.
// So a label read from the row buffer is at most two hops from its root. The second read (e) is
// one clock older than the decision, the first (p) three clocks (timing); only roots are ever
// written, so the extra forwarding hop of S7 (the write of S6's clock, at e's parent) restores
// what e misses. What p misses does not matter: P[x] changes only when x is a root that loses a
// merge (to z), and a p that missed it is x itself, whose entry as e reads it (every write before
// S6's clock) or as the hop restores it (the write of S6's clock) yields z; by the claim z does
// not lose again before this decision. With
// BS_LABELER_CHECKS defined the RTL checks it on every use (stops otherwise); the C++ twin
// counts the same check in two_hop_violations(), asserted 0 by every test.
//
// Label exhaustion (no free label): LABELS_EXHAUSTED, the rest of the frame is drained. Cell
// FIFO overflow: LABELER_OVERRUN, the input stops storing cells of that frame, the labeler
// drains it. abort_i: the frame's remaining cells are discarded, TRAILER with MALFORMED.
//
// C++ twin: blinkspot::model::bs_labeler (cmodel/src/bs_labeler.cpp), same register names.
`default_nettype none
`include "bs_widths.vh"

module bs_labeler #(
    parameter integer MAX_WIDTH  = 512,  // pixels, multiple of 4, 16 ... 2048
    parameter integer MAX_HEIGHT = 512,  // pixels, multiple of 4, 4 ... 2048
    parameter integer MAX_LABELS = 2048  // label slots (parent table and accumulator depth)
) (
    input  wire                              clk,
    input  wire                              rst_n,
    input  wire                              sof_i,
    input  wire [  `BS_FRAME_INDEX_BITS-1:0] frame_index_i,
    input  wire [   `BS_IMAGE_SIZE_BITS-1:0] frame_width_i,
    input  wire [   `BS_IMAGE_SIZE_BITS-1:0] frame_height_i,
    input  wire [      `BS_THETA_B_BITS-1:0] frame_theta_b_i,
    input  wire [      `BS_THETA_L_BITS-1:0] frame_theta_l_i,
    input  wire                              cell_valid_i,
    input  wire [     `BS_CELL_M00_BITS-1:0] cell_m00_i,
    input  wire [      `BS_CELL_SX_BITS-1:0] cell_sx_i,
    input  wire [      `BS_CELL_SY_BITS-1:0] cell_sy_i,
    input  wire                              cell_eof_i,
    input  wire                              abort_i,
    output reg                               item_valid_o,
    output reg  [    `BS_ITEM_KIND_BITS-1:0] item_kind_o,
    output reg  [  `BS_FRAME_INDEX_BITS-1:0] item_frame_index_o,
    output reg  [   `BS_IMAGE_SIZE_BITS-1:0] item_width_o,
    output reg  [   `BS_IMAGE_SIZE_BITS-1:0] item_height_o,
    output reg  [      `BS_THETA_B_BITS-1:0] item_theta_b_o,
    output reg  [      `BS_THETA_L_BITS-1:0] item_theta_l_o,
    output reg  [          `BS_M00_BITS-1:0] item_m00_o,
    output reg  [          `BS_M10_BITS-1:0] item_m10_o,
    output reg  [          `BS_M01_BITS-1:0] item_m01_o,
    output reg  [   `BS_CELL_COORD_BITS-1:0] item_cell_x0_o,
    output reg  [   `BS_CELL_COORD_BITS-1:0] item_cell_y0_o,
    output reg  [   `BS_CELL_COORD_BITS-1:0] item_cell_x1_o,
    output reg  [   `BS_CELL_COORD_BITS-1:0] item_cell_y1_o,
    output reg  [`BS_TRAILER_FLAGS_BITS-1:0] item_flags_o,
    output reg                               busy_o,
    // One clock after a sof_i that found the descriptor queue full: that frame is not labeled
    // and gets no record, so the register block counts it as a dropped record.
    output reg                               frame_drop_o
);

  // The shared constants file defines more than this module uses.
  /* verilator lint_off UNUSEDPARAM */
  `include "bs_defs.vh"
  /* verilator lint_on UNUSEDPARAM */

  // ---------------------------------------------------------------------------------------------
  // Sizes, all derived from the parameters.
  localparam integer MAX_CELLS_X = MAX_WIDTH / BS_CELL_SIZE;  // cells per row
  localparam integer MAX_CELLS_Y = MAX_HEIGHT / BS_CELL_SIZE;  // cell rows
  localparam integer LB = $clog2(MAX_LABELS);  // label bits
  localparam integer CB = $clog2(MAX_CELLS_X);  // column bits (stamp, row buffer address)
  localparam integer XB = CB + 1;  // column counter bits (holds MAX_CELLS_X)
  localparam integer YB = $clog2(MAX_CELLS_Y + 1);  // row counter bits (holds MAX_CELLS_Y)
  localparam integer MAX_RUNS = (MAX_CELLS_X + 1) / 2;  // runs (and merges) per row, at most
  localparam integer RB = (MAX_RUNS > 1) ? $clog2(MAX_RUNS) : 1;  // list index bits
  localparam integer FA = CB + 1;  // cell FIFO address bits: two cell rows
  localparam integer QA = 2;  // frame queue address bits: 4 frames queued at most
  localparam integer QDEPTH = 1 << QA;  // frames in the descriptor / end queues
  /* verilator lint_off UNUSEDPARAM */  // the formal checks' bound of the fill (cells_used)
  localparam integer FDEPTH = 1 << FA;  // cells in the cell FIFO
  /* verilator lint_on UNUSEDPARAM */
  localparam integer PW = LB + 1 + CB;  // P entry: {parent, stamp parity, stamp column}
  localparam integer CELL_SHIFT = $clog2(BS_CELL_SIZE);  // pixels -> cells: 2 bits
  localparam integer END_W = FA + 3;  // {aborted, overrun, cell write pointer FA+1}
  localparam integer CO = `BS_CELL_COORD_BITS;  // cell coordinate bits of the item ports
  // Word layouts (LSB of each field), all from bs_widths.vh. Cell FIFO: {m00, sx, sy}.
  localparam integer CF_SY_LSB = 0;
  localparam integer CF_SX_LSB = CF_SY_LSB + `BS_CELL_SY_BITS;
  localparam integer CF_M00_LSB = CF_SX_LSB + `BS_CELL_SX_BITS;
  localparam integer CELL_W = CF_M00_LSB + `BS_CELL_M00_BITS;
  // Descriptor queue: {index, width, height, theta_b, theta_l}.
  localparam integer DQ_THETA_L_LSB = 0;
  localparam integer DQ_THETA_B_LSB = DQ_THETA_L_LSB + `BS_THETA_L_BITS;
  localparam integer DQ_HEIGHT_LSB = DQ_THETA_B_LSB + `BS_THETA_B_BITS;
  localparam integer DQ_WIDTH_LSB = DQ_HEIGHT_LSB + `BS_IMAGE_SIZE_BITS;
  localparam integer DQ_INDEX_LSB = DQ_WIDTH_LSB + `BS_IMAGE_SIZE_BITS;
  localparam integer DESC_W = DQ_INDEX_LSB + `BS_FRAME_INDEX_BITS;
  // Accumulator entry: {m00, m10, m01, x0, y0, x1, y1}.
  localparam integer ACC_Y1_LSB = 0;
  localparam integer ACC_X1_LSB = ACC_Y1_LSB + CO;
  localparam integer ACC_Y0_LSB = ACC_X1_LSB + CO;
  localparam integer ACC_X0_LSB = ACC_Y0_LSB + CO;
  localparam integer ACC_M01_LSB = ACC_X0_LSB + CO;
  localparam integer ACC_M10_LSB = ACC_M01_LSB + `BS_M01_BITS;
  localparam integer ACC_M00_LSB = ACC_M10_LSB + `BS_M10_BITS;
  localparam integer ACC_W = ACC_M00_LSB + `BS_M00_BITS;
  // A cell's 4*cx*m00 and 4*cy*m00 (S5): the product of a (CO + CELL_SHIFT)-bit pixel
  // coordinate and an m00 of BS_CELL_M00_BITS fits in the sum of the two widths (16 bits).
  localparam integer PM_W = CO + CELL_SHIFT + `BS_CELL_M00_BITS;
  // Zero-extension width for the column and row counters before their low CO bits are taken:
  // wider than CO, CB (<= CO) and YB, so that no extension's zero pad is empty.
  localparam integer EXT_W = CO + YB;
  // Verilog integer width: the frame sizes are zero-extended to it to compare with parameters.
  localparam integer INT_W = 32;

  // Pipeline operations.
  localparam [2:0] OP_CELL = 3'd0;  // scan: one cell
  localparam [2:0] OP_SEND = 3'd1;  // scan: end of row (closes an open run)
  localparam [2:0] OP_FLAT = 3'd2;  // flatten one merged label
  localparam [2:0] OP_COMP = 3'd3;  // complete one live-list entry
  localparam [2:0] OP_FREE = 3'd4;  // free one label merged in the previous row

  // Frame-level states.
  localparam [3:0] ST_IDLE = 4'd0;  // waiting for a queued frame
  localparam [3:0] ST_ROW = 4'd1;  // row boundary: wait for a full row or the frame's end
  localparam [3:0] ST_SCAN = 4'd2;
  localparam [3:0] ST_FLAT = 4'd3;
  localparam [3:0] ST_COMP = 4'd4;
  localparam [3:0] ST_FREE = 4'd5;
  localparam [3:0] ST_WSCAN = 4'd6;  // drain after the phase
  localparam [3:0] ST_WFLAT = 4'd7;
  localparam [3:0] ST_WCOMP = 4'd8;
  localparam [3:0] ST_WFREE = 4'd9;
  localparam [3:0] ST_NEXT = 4'd10;  // advance to the next row
  localparam [3:0] ST_END = 4'd11;  // wait for the frame's end record, emit TRAILER

  initial begin
    if (MAX_WIDTH % BS_CELL_SIZE != 0 || MAX_WIDTH < BS_MIN_WIDTH ||
        MAX_WIDTH > BS_LARGEST_MAX_WIDTH) begin
      $display("bs_labeler: MAX_WIDTH must be a multiple of 4 in 16 .. 2048");
      $finish;
    end
    if (MAX_HEIGHT % BS_CELL_SIZE != 0 || MAX_HEIGHT < BS_MIN_HEIGHT ||
        MAX_HEIGHT > BS_LARGEST_MAX_HEIGHT) begin
      $display("bs_labeler: MAX_HEIGHT must be a multiple of 4 in 4 .. 2048");
      $finish;
    end
    if (MAX_LABELS < BS_MIN_MAX_LABELS || MAX_LABELS > BS_LARGEST_MAX_LABELS) begin
      $display("bs_labeler: MAX_LABELS must be in 4 .. 65536");
      $finish;
    end
  end

  // ---------------------------------------------------------------------------------------------
  // Registers.
  // Input side.
  reg in_frame_q;  // a queued frame is being received
  reg in_overrun_q;  // that frame lost a cell to a full cell FIFO
  reg [FA:0] cell_wr_ptr_q;
  reg [QA:0] desc_wr_ptr_q;  // descriptors written
  reg [QA:0] end_wr_ptr_q;  // end records written
  // Frame being labeled.
  reg [3:0] state_q;
  reg [QA:0] cur_ptr_q;  // queue slot of the frame being labeled
  reg desc_seen_q;  // descriptor of cur_ptr_q present and desc_rdata valid for it
  reg end_seen_q;  // end record of cur_ptr_q present and end_rdata valid for it
  reg [FA:0] cell_rd_ptr_q;
  // cell_rd_ptr_q + fr_wc_q (mod 2^(FA+1)), one clock old: the ROW test "a whole row is in the
  // FIFO" as the sign of one subtraction (timing; cell_rd_ptr_q and fr_wc_q are stable in the
  // clock before every ROW clock: ROW is entered from NEXT or from the setup clock, which loads
  // fr_wc_q and rd_wc_q together)
  reg [FA:0] rd_wc_q;
  reg [`BS_THETA_L_BITS-1:0] fr_theta_l_q;
  reg [XB-1:0] fr_wc_q;  // cells per row
  reg [YB-1:0] fr_rows_q;  // cell rows
  reg malformed_q;  // frame size out of range, or ended short
  reg exhausted_q;
  reg [YB-1:0] row_q;  // current cell row r (== fr_rows_q: the final completion)
  reg [XB-1:0] idx_q;  // item counter of the issuing phase
  reg [RB:0] live_cnt_cur_q, live_cnt_prev_q;  // run labels of rows r, r-1
  reg [RB:0] merge_cnt_cur_q, merge_cnt_prev_q;  // merged labels of rows r, r-1
  reg [LB:0] alloc_new_q;  // never-used labels handed out this frame
  reg [LB:0] free_wr_q, free_rd_q;  // free FIFO pointers
  // The free FIFO's head, registered one clock after the RAM's read data (timing: the RAM's
  // clock-to-output no longer feeds the P / row buffer write ports). It is always the head:
  // the RAM reads the head continuously; the FIFO is not written during a scan and its head is
  // stable for >= 5 clocks before the scan's first pop (the last push reaches the RAM one clock
  // after it is counted: fr_*_q); two pops are >= 2 clocks apart (a pop starts a run, and the
  // next run can start only after an inactive cell).
  reg [LB-1:0] free_head_q;
  // The allocator's state, registered from the allocator's registers (timing: neither the free
  // count nor the clock's own decisions feed the scan's allocation): a label is available, and it
  // comes from the free FIFO. One clock old, and exact whenever a label is allocated: the
  // counters change only by an allocation (never in two consecutive clocks, as above), by a free
  // FIFO write (never during a scan) or at the frame's setup (>= 5 clocks before the first cell).
  reg alloc_ok_q, alloc_pop_q;
  // Pipeline.
  reg s1_v_q, s2_v_q, s3_v_q, s4_v_q, s5_v_q, s6_v_q, s7_v_q;
  reg [2:0] s1_op_q, s2_op_q, s3_op_q, s4_op_q, s5_op_q, s6_op_q, s7_op_q;
  reg [CB-1:0] s1_col_q, s2_col_q, s3_col_q, s4_col_q, s5_col_q, s6_col_q, s7_col_q;
  // S2 registers the row buffer / list / cell FIFO read data as they come (timing: RAM ->
  // register, no logic; no reset, see the always block below); the label and its validity are
  // selected from them in S2 (s2_lab, s2_lab_v)
  reg [LB:0] s2_lb_q;
  reg [LB-1:0] s2_live_q, s2_mrg_q;
  reg [LB-1:0] s3_lab_q, s4_lab_q, s5_lab_q, s6_lab_q, s7_lab_q;
  reg s3_lab_v_q, s4_lab_v_q, s5_lab_v_q, s6_lab_v_q, s7_lab_v_q;
  // the cell's sums, carried to S5 (products) and S6 (moments, activity)
  reg [`BS_CELL_M00_BITS-1:0] s2_m00_q, s3_m00_q, s4_m00_q, s5_m00_q, s6_m00_q, s7_m00_q;
  reg [`BS_CELL_SX_BITS-1:0] s2_sx_q, s3_sx_q, s4_sx_q, s5_sx_q, s6_sx_q;
  reg [`BS_CELL_SY_BITS-1:0] s2_sy_q, s3_sy_q, s4_sy_q, s5_sy_q, s6_sy_q;
  // 4*cx*m00 and 4*cy*m00 of the cell at S6, multiplied in S5 (timing: the multiplier and the
  // adders of c6_m10 / c6_m01 are in different clocks; row_q is constant during a scan)
  reg [PM_W-1:0] s6_pm10_q, s6_pm01_q;
  // The P RAMs' read data, registered as they come (timing: RAM -> register without logic, no
  // reset, so that a flow step can take them into the DP16KD's output register): P_a's of S2's
  // read in S4, P_b's of S4's read in S6. Assigned in their own always block below.
  reg [LB-1:0] s4_pa_q;
  reg [PW-1:0] s6_pb_q;
  // S3's part of the first read's forwarding, for S4 (timing: S4 then compares with one write
  // only): x hit one of the two writes decided two and three clocks before S4 (wr_prev_*_q /
  // wr_prev2_*_q in S3), and the parent that write gave it (the newer one's when both hit)
  reg s4_hit23_q;
  reg s4_hit1_q;  // x hits the write decided in the clock before S4 (formed in S3)
  reg s6_hit1_q;  // p hits the write decided in the clock before S6 (formed in S5)
  reg [LB-1:0] s4_fwd23_q;
  // the second read's two older forwarding hits and their data, formed in S5 (see p2)
  reg s6_hit23_q;
  reg [PW-1:0] s6_fwd23_q;
  reg [LB-1:0] s5_p_q, s6_p_q, s7_p_q;  // P[x].parent, forwarded (S4), the P_b read address
  // row_q a clock late, the S5 product's own copy (timing: row_q's low bit, the row parity, has
  // loads all over the labeler, and the multiplier's input came from afar); row_q is constant
  // for more than five clocks before a row's first cell reaches S5 and until its last leaves
  reg [YB-1:0] s5_row_q;
  reg [PW-1:0] s7_e_q;  // P[p], forwarded (S6)
  // S7's comparisons of e, made in S6 for the e of the next clock (timing: they were the head of
  // the scan's one-cell-per-clock recurrence, e -> comparison -> merge decision -> run registers
  // and P write, 6.6-6.8 ns): e's parent against the P write decided now (fwd4s), e's column
  // against the run's stamp column decided now (e_col_eq, e_col_lt). Each is formed for every
  // source of e (the newest write, S5's older hit, P_b's read data) and every source of the
  // write address / stamp column, from registers, and the decision of this clock selects one.
  reg s7_fwd4s_q;
  reg s7_ecol_eq_q;
  reg s7_ecol_lt_q;
  reg s7_active_q;  // the cell at S7 is active
  reg [`BS_M10_BITS-1:0] s7_m10_q;  // the cell's moments
  reg [`BS_M01_BITS-1:0] s7_m01_q;
  reg wr_prev_we_q;  // the P write decided in the previous clock (the P RAMs' write port)
  reg [LB-1:0] wr_prev_addr_q;
  reg [PW-1:0] wr_prev_data_q;
  reg wr_prev2_we_q;  // the one decided two clocks ago (written to the P RAMs in the clock before)
  reg [LB-1:0] wr_prev2_addr_q;
  reg [PW-1:0] wr_prev2_data_q;
  // Registered write ports of the row buffer, the merge list and the free FIFO (timing).
  reg lb_we_q;
  reg [CB-1:0] lb_waddr_q;
  // the row buffer's write data is {1, run_lab_q} for an active cell, else 0: in the clock after
  // the S7 decision run_lab_q holds the run label decided then (timing: the decision ends in
  // run_lab_q, not in a copy of it), so only the activity is registered for the write
  reg lb_val_q;
  reg mrg_we_q;
  reg [RB:0] mrg_waddr_q;
  reg [LB-1:0] mrg_wdata_q;
  reg fr_we_q;
  reg [LB-1:0] fr_waddr_q;
  reg [LB-1:0] fr_wdata_q;
  reg fold_q;  // acc read data arrives now and belongs to the run
  reg accw_q;  // the run that ended in the clock before: write acc[run_lab_q] <- run totals
  reg ffold_q;  // facc_q holds a fold for the run (the acc read data of the clock before)
  reg emit_q;  // acc read data arrives now and is a REGION
  // Run registers.
  reg run_q;  // inside a run
  reg [LB-1:0] run_lab_q;  // L
  reg [CB-1:0] run_col_q;  // L's stamp column (first touch in this row)
  reg [`BS_M00_BITS-1:0] run_m00_q;
  reg [`BS_M10_BITS-1:0] run_m10_q;
  reg [`BS_M01_BITS-1:0] run_m01_q;
  reg [CO-1:0] run_x0_q, run_y0_q, run_x1_q;

  // ---------------------------------------------------------------------------------------------
  // Memories (all bs_sdp_ram, registered read, read enable always on).
  reg cf_we;
  reg [FA-1:0] cf_raddr;
  wire [CELL_W-1:0] cf_rdata;
  bs_sdp_ram #(
      .DATA_WIDTH(CELL_W),
      .ADDR_WIDTH(FA)
  ) u_cell_fifo (
      .clk(clk),
      .we_i(cf_we),
      .waddr_i(cell_wr_ptr_q[FA-1:0]),
      .wdata_i({cell_m00_i, cell_sx_i, cell_sy_i}),
      .re_i(1'b1),
      .raddr_i(cf_raddr),
      .rdata_o(cf_rdata)
  );

  reg dq_we;
  reg [QA:0] cur_ptr_d;
  wire [DESC_W-1:0] dq_rdata;
  bs_sdp_ram #(
      .DATA_WIDTH(DESC_W),
      .ADDR_WIDTH(QA)
  ) u_desc_q (
      .clk(clk),
      .we_i(dq_we),
      .waddr_i(desc_wr_ptr_q[QA-1:0]),
      .wdata_i({frame_index_i, frame_width_i, frame_height_i, frame_theta_b_i, frame_theta_l_i}),
      .re_i(1'b1),
      .raddr_i(cur_ptr_d[QA-1:0]),
      .rdata_o(dq_rdata)
  );

  reg eq_we;
  reg [END_W-1:0] eq_wdata;
  wire [END_W-1:0] eq_rdata;
  bs_sdp_ram #(
      .DATA_WIDTH(END_W),
      .ADDR_WIDTH(QA)
  ) u_end_q (
      .clk(clk),
      .we_i(eq_we),
      .waddr_i(end_wr_ptr_q[QA-1:0]),
      .wdata_i(eq_wdata),
      .re_i(1'b1),
      .raddr_i(cur_ptr_d[QA-1:0]),
      .rdata_o(eq_rdata)
  );

  reg lb_we;
  reg [CB-1:0] lb_raddr;
  wire [LB:0] lb_rdata;
  bs_sdp_ram #(
      .DATA_WIDTH(LB + 1),
      .ADDR_WIDTH(CB)
  ) u_lbuf (
      .clk(clk),
      .we_i(lb_we_q),
      .waddr_i(lb_waddr_q),
      .wdata_i({lb_val_q, run_lab_q & {LB{lb_val_q}}}),
      .re_i(1'b1),
      .raddr_i(lb_raddr),
      .rdata_o(lb_rdata)
  );

  // Two copies of P: P_a serves S2, P_b serves S4. Both are written from the registered write
  // (wr_prev_*_q), one clock after the S7 decision. S2 uses only the parent field, so P_a holds
  // only that (LB bits: two DP16KD instead of three on its read address, timing).
  reg p_we;
  reg [LB-1:0] p_waddr;
  reg [PW-1:0] p_wdata;
  wire [LB-1:0] pa_rdata;
  wire [PW-1:0] pb_rdata;
  reg [LB-1:0] pb_raddr;
  bs_sdp_ram #(
      .DATA_WIDTH(LB),
      .ADDR_WIDTH(LB)
  ) u_p_a (
      .clk(clk),
      .we_i(wr_prev_we_q),
      .waddr_i(wr_prev_addr_q),
      .wdata_i(wr_prev_data_q[PW-1-:LB]),
      .re_i(1'b1),
      .raddr_i(s2_lab),
      .rdata_o(pa_rdata)
  );
  bs_sdp_ram #(
      .DATA_WIDTH(PW),
      .ADDR_WIDTH(LB)
  ) u_p_b (
      .clk(clk),
      .we_i(wr_prev_we_q),
      .waddr_i(wr_prev_addr_q),
      .wdata_i(wr_prev_data_q),
      .re_i(1'b1),
      .raddr_i(pb_raddr),
      .rdata_o(pb_rdata)
  );

  reg acc_we;
  reg [LB-1:0] acc_waddr, acc_raddr;
  reg [ACC_W-1:0] acc_wdata;
  wire [ACC_W-1:0] acc_rdata;
  // acc read data, registered as they come (timing; no reset, see the read registers' always
  // block): the fold of the scan, and the REGION item of the complete phase
  reg [ACC_W-1:0] facc_q;
  bs_sdp_ram #(
      .DATA_WIDTH(ACC_W),
      .ADDR_WIDTH(LB)
  ) u_acc (
      .clk(clk),
      .we_i(acc_we),
      .waddr_i(acc_waddr),
      .wdata_i(acc_wdata),
      .re_i(1'b1),
      .raddr_i(acc_raddr),
      .rdata_o(acc_rdata)
  );

  // Live list and merge list: two banks (row parity) of MAX_RUNS entries each.
  reg live_we;
  reg [RB:0] live_waddr, live_raddr;
  wire [LB-1:0] live_rdata;
  bs_sdp_ram #(
      .DATA_WIDTH(LB),
      .ADDR_WIDTH(RB + 1)
  ) u_live (
      .clk(clk),
      .we_i(live_we),
      .waddr_i(live_waddr),
      .wdata_i(run_lab_q),
      .re_i(1'b1),
      .raddr_i(live_raddr),
      .rdata_o(live_rdata)
  );

  reg mrg_we;
  reg [RB:0] mrg_waddr, mrg_raddr;
  reg [LB-1:0] mrg_wdata;
  wire [LB-1:0] mrg_rdata;
  bs_sdp_ram #(
      .DATA_WIDTH(LB),
      .ADDR_WIDTH(RB + 1)
  ) u_merge (
      .clk(clk),
      .we_i(mrg_we_q),
      .waddr_i(mrg_waddr_q),
      .wdata_i(mrg_wdata_q),
      .re_i(1'b1),
      .raddr_i(mrg_raddr),
      .rdata_o(mrg_rdata)
  );

  reg fr_we;  // free FIFO push
  reg [LB-1:0] fr_wdata;
  reg [LB:0] free_rd_d;
  wire [LB-1:0] fr_rdata;
  bs_sdp_ram #(
      .DATA_WIDTH(LB),
      .ADDR_WIDTH(LB)
  ) u_free (
      .clk(clk),
      .we_i(fr_we_q),
      .waddr_i(fr_waddr_q),
      .wdata_i(fr_wdata_q),
      .re_i(1'b1),
      .raddr_i(free_rd_d[LB-1:0]),
      .rdata_o(fr_rdata)
  );

  // ---------------------------------------------------------------------------------------------
  // Field views.
  wire end_aborted = eq_rdata[END_W-1];
  wire end_overrun = eq_rdata[END_W-2];
  wire [FA:0] end_ptr = eq_rdata[FA:0];
  wire [`BS_FRAME_INDEX_BITS-1:0] dq_index = dq_rdata[DQ_INDEX_LSB+:`BS_FRAME_INDEX_BITS];
  wire [`BS_IMAGE_SIZE_BITS-1:0] dq_width = dq_rdata[DQ_WIDTH_LSB+:`BS_IMAGE_SIZE_BITS];
  wire [`BS_IMAGE_SIZE_BITS-1:0] dq_height = dq_rdata[DQ_HEIGHT_LSB+:`BS_IMAGE_SIZE_BITS];
  wire [`BS_THETA_B_BITS-1:0] dq_theta_b = dq_rdata[DQ_THETA_B_LSB+:`BS_THETA_B_BITS];
  wire [`BS_THETA_L_BITS-1:0] dq_theta_l = dq_rdata[DQ_THETA_L_LSB+:`BS_THETA_L_BITS];
  // the frame size in cells (the size is a multiple of BS_CELL_SIZE unless size_bad)
  wire [XB-1:0] dq_wc = dq_width[CELL_SHIFT+:XB];
  wire [YB-1:0] dq_rows = dq_height[CELL_SHIFT+:YB];
  wire [INT_W-1:0] dq_width_ext = {{(INT_W - `BS_IMAGE_SIZE_BITS) {1'b0}}, dq_width};
  wire [INT_W-1:0] dq_height_ext = {{(INT_W - `BS_IMAGE_SIZE_BITS) {1'b0}}, dq_height};
  // The label read from the row buffer or a list, selected in S2 from the registered read data
  // (s2_lb_q, ...: RAM -> register without logic), so that the P_a read address comes from
  // registers through one multiplexer (timing).
  wire [LB-1:0] s2_lab = (s2_op_q == OP_CELL) ? s2_lb_q[LB-1:0] :
                         (s2_op_q == OP_COMP) ? s2_live_q : s2_mrg_q;
  wire s2_lab_v = (s2_op_q == OP_CELL) ? (s2_lb_q[LB] && row_q != {YB{1'b0}}) : 1'b1;
  // Forwarded P reads. A read issued in clock i returns the writes decided up to clock i - 2 (the
  // write port is registered), and its data are registered before use (s4_pa_q, s6_pb_q), so at
  // its use in clock i + 2 it misses the writes decided in the three clocks before: wr_prev_*_q
  // (newest) and the two before it, which in the clock before the use are wr_prev_*_q and
  // wr_prev2_*_q; the newest hit wins, which gives exactly P as of every write decided before the
  // use.
  // Only the parent field of the first read is used (p1_par); of the cell coordinates only CO
  // bits. The forwarded parent and the hit are formed from registers (kept: synthesis must not
  // fold them into the LUTs after the read data), so the P_a read data pass one 2:1 multiplexer
  // to the P_b read address (timing).
  // The two older writes are compared in S3, a clock before the use (s3_hit2, s3_hit3 ->
  // s4_hit23_q, s4_fwd23_q), so S4 compares with the newest write only.
  wire s3_hit2 = wr_prev_we_q && (wr_prev_addr_q == s3_lab_q);
  wire s3_hit3 = wr_prev2_we_q && (wr_prev2_addr_q == s3_lab_q);
  // The newest write's hit too is made a clock ahead, against the write being decided then
  // (s4_hit1_q, formed like s7_fwd4s_q below: timing, the compare was in front of the P_b read
  // address, the worst path in 7 of 10 placements after session 16's first steps); chk_p1_hit1
  // is the direct comparison it equals.
  /* verilator lint_off UNUSEDSIGNAL */
  wire chk_p1_hit1 = wr_prev_we_q && (wr_prev_addr_q == s4_lab_q);
  /* verilator lint_on UNUSEDSIGNAL */
`ifdef BS_SIM_FAST
  wire p1_hit1 = chk_p1_hit1;
`else
  (* keep *) wire p1_hit1 = s4_hit1_q;
`endif
  (* keep *) wire p1_hit = p1_hit1 || s4_hit23_q;
  (* keep *) wire [LB-1:0] p1_fwd = p1_hit1 ? wr_prev_data_q[PW-1-:LB] : s4_fwd23_q;
  wire [LB-1:0] p1_par = p1_hit ? p1_fwd : s4_pa_q;
  // The second read likewise: its two older comparisons are made in S5 (s5_hit2, s5_hit3 ->
  // s6_hit23_q, s6_fwd23_q), so S6 compares with the newest write only (timing: the three
  // comparisons and the four-way selection were the s6_p_q -> s7_e_q path, the S6 half of the
  // scan's recurrence; the same e).
  wire s5_hit2 = wr_prev_we_q && (wr_prev_addr_q == s5_p_q);
  wire s5_hit3 = wr_prev2_we_q && (wr_prev2_addr_q == s5_p_q);
  // the newest write's hit made in S5 (s6_hit1_q, as s4_hit1_q)
  /* verilator lint_off UNUSEDSIGNAL */
  wire chk_s6_hit1 = wr_prev_we_q && (wr_prev_addr_q == s6_p_q);
  /* verilator lint_on UNUSEDSIGNAL */
`ifdef BS_SIM_FAST
  wire s6_hit1 = chk_s6_hit1;
`else
  wire s6_hit1 = s6_hit1_q;
`endif
  wire [PW-1:0] p2 = s6_hit1 ? wr_prev_data_q : s6_hit23_q ? s6_fwd23_q : s6_pb_q;
  // S7: e forwarded from the write of the clock before, when it hit the address read by S4
  // (s7_p_q) or e's parent. Both candidates' comparisons are computed in parallel and the
  // forwarding selects the result (timing).
  // In the scan and the complete phase every P write hits a root, so a write that hit s7_p_q hit
  // e's parent too (p was a root, e = P[p] has parent p): there the forwarding tests e's parent
  // only (fwd4s, timing; the same result as fwd4, which the flatten needs). And L == v exactly
  // when v is touched with L's stamp column (run_col_q): v is a root carrying its current stamp
  // (header), L a root touched in this row, and two roots touched in this row have different
  // stamp columns (a stamp is written only at a run's first cell, for one label). So the merge
  // decision compares columns only, not labels (timing). Moreover in the scan every P write is
  // {new run label, its stamp}: P[x] <- {run_lab_d, row_par, run_col_d} (a stamp, a fresh label,
  // either merge), and a write is decided only at an active cell, which leaves a run open. So
  // when the forwarding hits in the scan (fwd4s), the run is open and the forwarded entry is
  // {run_lab_q, row_par, run_col_q}: v = L, no merge, no stamp. The scan therefore decides from e
  // alone, gated by !fwd4s (sc_*, timing: no forwarded candidate in the recurrence), and a run's
  // first cell (no P write in the clock before) uses e directly. The twin checks all three
  // equivalences (timing_form_mismatches()), the RTL too under BS_LABELER_CHECKS.
  wire row_par = row_q[0];
  wire [LB-1:0] e_lab = s7_e_q[PW-1-:LB];
  wire [LB-1:0] w_lab = wr_prev_data_q[PW-1-:LB];
  // fwd4s, e_col_eq and e_col_lt are registered, made a clock ahead from S6 (s7_fwd4s_q, ...,
  // below: timing); chk_* are the direct comparisons they equal in every clock (asserted under
  // FORMAL and BS_LABELER_CHECKS; the C++ twin makes the direct ones). BS_SIM_FAST (the
  // Verilated blinkspot_top builds, sim/verilator_flags.vc) takes the direct ones instead, the
  // same values, for simulation speed (the candidates cost the Verilated model about a fifth of
  // its clock rate); the labeler's own tests, Icarus, formal, synthesis take the registers.
  /* verilator lint_off UNUSEDSIGNAL */
  wire chk_fwd4s = wr_prev_we_q && (wr_prev_addr_q == e_lab);
  /* verilator lint_on UNUSEDSIGNAL */
`ifdef BS_SIM_FAST
  wire fwd4s = chk_fwd4s;
`else
  wire fwd4s = s7_fwd4s_q;
`endif
  wire fwd4 = fwd4s || (wr_prev_we_q && wr_prev_addr_q == s7_p_q);
  wire [PW-1:0] p3 = fwd4 ? wr_prev_data_q : s7_e_q;  // flatten: P[x] <- p3
  wire [CB-1:0] e_col = s7_e_q[CB-1:0];
  wire w_touched = (wr_prev_data_q[CB] == row_par);
  wire e_touched = (s7_e_q[CB] == row_par);
  /* verilator lint_off UNUSEDSIGNAL */
  wire chk_e_col_lt = (e_col < run_col_q);
  wire chk_e_col_eq = (e_col == run_col_q);
  /* verilator lint_on UNUSEDSIGNAL */
`ifdef BS_SIM_FAST
  wire e_col_lt = chk_e_col_lt;
  wire e_col_eq = chk_e_col_eq;
`else
  wire e_col_lt = s7_ecol_lt_q;
  wire e_col_eq = s7_ecol_eq_q;
`endif
  // complete phase: v = the forwarded root
  wire v_touched = fwd4s ? w_touched : e_touched;
  wire v_is_p = fwd4s ? (w_lab == s7_p_q) : (e_lab == s7_p_q);
  // scan: v != L (a merge), and L loses (v touched first)
  wire sc_ne_run = !fwd4s && !(e_touched && e_col_eq);
  wire sc_lose = !fwd4s && e_touched && e_col_lt;
  // The next clock's S7 comparisons (see s7_fwd4s_q): e' = p2 comes from one of three sources,
  // run_col_d from one of three (rc_src), p_waddr from one of five (wa_src).
  localparam [1:0] RC_KEEP = 2'd0, RC_CELL = 2'd1, RC_E = 2'd2;  // run_col_q, s7_col_q, e_col
  localparam [2:0] WA_FLAT = 3'd0, WA_COMP = 3'd1, WA_ALLOC = 3'd2, WA_RUN = 3'd3, WA_E = 3'd4;
  wire [CB-1:0] n_col0 = wr_prev_data_q[CB-1:0];  // e' if s6_hit1
  wire [CB-1:0] n_col1 = s6_fwd23_q[CB-1:0];  // e' if s6_hit23_q
  wire [CB-1:0] n_col2 = s6_pb_q[CB-1:0];  // e' otherwise
  wire [LB-1:0] n_lab0 = wr_prev_data_q[PW-1-:LB];
  wire [LB-1:0] n_lab1 = s6_fwd23_q[PW-1-:LB];
  wire [LB-1:0] n_lab2 = s6_pb_q[PW-1-:LB];
  // (every operand an argument: a continuous assignment follows only its function's arguments
  // in event-driven simulators such as Icarus)
  function [2:0] col_eq3;  // {c == ce, c == cc, c == cr}: e's, the cell's, the run's column
    input [CB-1:0] c, ce, cc, cr;
    col_eq3 = {c == ce, c == cc, c == cr};
  endfunction
  function [2:0] col_lt3;  // {c < ce, c < cc, c < cr}
    input [CB-1:0] c, ce, cc, cr;
    col_lt3 = {c < ce, c < cc, c < cr};
  endfunction
  // {l == e_lab, == run_lab_q, == alloc_lab, == s7_p_q, == s7_lab_q}: bit WA_* for each p_waddr
  function [4:0] lab_eq5;
    input [LB-1:0] l, le, lr, lp, ll;
    input pop;  // alloc_pop_q: the fresh label is the free FIFO's head, else the next new one
    input [LB-1:0] lf, ln;  // free_head_q, alloc_new_q (compared apart, pop selecting after)
    lab_eq5 = {l == le, l == lr, pop ? (l == lf) : (l == ln), l == lp, l == ll};
  endfunction
  wire [2:0] n_eq0 = col_eq3(n_col0, e_col, s7_col_q, run_col_q);
  wire [2:0] n_eq1 = col_eq3(n_col1, e_col, s7_col_q, run_col_q);
  wire [2:0] n_eq2 = col_eq3(n_col2, e_col, s7_col_q, run_col_q);
  wire [2:0] n_lt0 = col_lt3(n_col0, e_col, s7_col_q, run_col_q);
  wire [2:0] n_lt1 = col_lt3(n_col1, e_col, s7_col_q, run_col_q);
  wire [2:0] n_lt2 = col_lt3(n_col2, e_col, s7_col_q, run_col_q);
  wire [4:0] n_wa0 = lab_eq5(n_lab0, e_lab, run_lab_q, s7_p_q, s7_lab_q, alloc_pop_q, free_head_q,
                           alloc_new_q[LB-1:0]);
  wire [4:0] n_wa1 = lab_eq5(n_lab1, e_lab, run_lab_q, s7_p_q, s7_lab_q, alloc_pop_q, free_head_q,
                           alloc_new_q[LB-1:0]);
  wire [4:0] n_wa2 = lab_eq5(n_lab2, e_lab, run_lab_q, s7_p_q, s7_lab_q, alloc_pop_q, free_head_q,
                           alloc_new_q[LB-1:0]);
  // Registered acc read data: a fold requested in S7 of clock n is in facc_q in clock n + 2; a
  // complete-phase entry reads acc[rho] in S6, a clock before its S7 decision, so that its
  // REGION is loaded from facc_q in the clock after the decision (emit_q), as the unregistered
  // read data of an S7 read would be: the same item in the same clock, and the acc read data
  // have one load (timing). No acc write can fall between: the complete phase writes no acc.
  wire [CO-1:0] fa_y1 = facc_q[ACC_Y1_LSB+:CO];
  wire [`BS_M00_BITS-1:0] fa_m00 = facc_q[ACC_M00_LSB+:`BS_M00_BITS];
  wire [`BS_M10_BITS-1:0] fa_m10 = facc_q[ACC_M10_LSB+:`BS_M10_BITS];
  wire [`BS_M01_BITS-1:0] fa_m01 = facc_q[ACC_M01_LSB+:`BS_M01_BITS];
  wire [CO-1:0] fa_x0 = facc_q[ACC_X0_LSB+:CO];
  wire [CO-1:0] fa_y0 = facc_q[ACC_Y0_LSB+:CO];
  wire [CO-1:0] fa_x1 = facc_q[ACC_X1_LSB+:CO];
  // Run totals: run registers plus the registered fold (registers only).
  wire [`BS_M00_BITS-1:0] f_m00 = ffold_q ? fa_m00 : {`BS_M00_BITS{1'b0}};
  wire [`BS_M10_BITS-1:0] f_m10 = ffold_q ? fa_m10 : {`BS_M10_BITS{1'b0}};
  wire [`BS_M01_BITS-1:0] f_m01 = ffold_q ? fa_m01 : {`BS_M01_BITS{1'b0}};
  // run + cell + fold for the scan's active cells. Synthesis gets a carry-save form, one LUT
  // level (each bit's sum and carry of the three operands) in front of one carry chain (timing:
  // as (run + cell) + fold, Yosys shared the run + fold adder of t_* and put two 32-bit carry
  // chains in series behind ffold_q, the worst path in 4 of 10 placements of session 15's
  // netlist). Simulators take the plain sum, the same value (docs/labeler.md "Timing"; the
  // gate-level runs check the synthesized form).
  function [`BS_M10_BITS-1:0] sum3;
    input [`BS_M10_BITS-1:0] a, b, c;
    begin
`ifdef SYNTHESIS
      sum3 = (a ^ b ^ c) + {((a & b) | (a & c) | (b & c)), 1'b0};
`else
      sum3 = a + b + c;
`endif
    end
  endfunction
  wire [`BS_M00_BITS-1:0] t_m00 = run_m00_q + f_m00;
  wire [`BS_M10_BITS-1:0] t_m10 = run_m10_q + f_m10;
  wire [`BS_M01_BITS-1:0] t_m01 = run_m01_q + f_m01;
  wire [CO-1:0] t_x0 = (ffold_q && fa_x0 < run_x0_q) ? fa_x0 : run_x0_q;
  wire [CO-1:0] t_y0 = (ffold_q && fa_y0 < run_y0_q) ? fa_y0 : run_y0_q;
  wire [CO-1:0] t_x1 = (ffold_q && fa_x1 > run_x1_q) ? fa_x1 : run_x1_q;
  // The cell at S5 (products), S6 (moments, registered for S7) and at S7 in frame coordinates.
  /* verilator lint_off UNUSEDSIGNAL */
  wire [EXT_W-1:0] col5_ext = {{(EXT_W - CB) {1'b0}}, s5_col_q};
  wire [EXT_W-1:0] col_ext = {{(EXT_W - CB) {1'b0}}, s7_col_q};
  wire [EXT_W-1:0] row_ext = {{(EXT_W - YB) {1'b0}}, row_q};
  wire [EXT_W-1:0] row5_ext = {{(EXT_W - YB) {1'b0}}, s5_row_q};
  /* verilator lint_on UNUSEDSIGNAL */
  wire [CO-1:0] c5_x = col5_ext[CO-1:0];
  wire [CO-1:0] c_x = col_ext[CO-1:0];
  wire [CO-1:0] c_y = row_ext[CO-1:0];
  wire [CO-1:0] c5_y = row5_ext[CO-1:0];
  // {cx, 00} = 4 * cx (CELL_SHIFT zero bits: the cell's left pixel column), times m00; both
  // operands zero-extended to PM_W, the width of the product
  wire [PM_W-1:0] c5_m00_ext = {{(PM_W - `BS_CELL_M00_BITS) {1'b0}}, s5_m00_q};
  wire [PM_W-1:0] c5_pm10 = {{(PM_W - CO - CELL_SHIFT) {1'b0}}, c5_x, {CELL_SHIFT{1'b0}}} *
                            c5_m00_ext;
  wire [PM_W-1:0] c5_pm01 = {{(PM_W - CO - CELL_SHIFT) {1'b0}}, c5_y, {CELL_SHIFT{1'b0}}} *
                            c5_m00_ext;
  wire [`BS_M10_BITS-1:0] c6_m10 = {{(`BS_M10_BITS - PM_W) {1'b0}}, s6_pm10_q} +
                                   {{(`BS_M10_BITS - `BS_CELL_SX_BITS) {1'b0}}, s6_sx_q};
  wire [`BS_M01_BITS-1:0] c6_m01 = {{(`BS_M01_BITS - PM_W) {1'b0}}, s6_pm01_q} +
                                   {{(`BS_M01_BITS - `BS_CELL_SY_BITS) {1'b0}}, s6_sy_q};
  wire s6_active = (s6_op_q == OP_CELL) && (s6_m00_q >= fr_theta_l_q);
  wire [`BS_M00_BITS-1:0] c_m00 = {{(`BS_M00_BITS - `BS_CELL_M00_BITS) {1'b0}}, s7_m00_q};
  wire [`BS_M10_BITS-1:0] c_m10 = s7_m10_q;
  wire [`BS_M01_BITS-1:0] c_m01 = s7_m01_q;
  wire s7_active = s7_active_q;
  localparam integer M00_PAD = `BS_M10_BITS - `BS_M00_BITS;
  /* verilator lint_off UNUSEDSIGNAL */  // M00's sum in the 32-bit form: its low bits
  wire [`BS_M10_BITS-1:0] rcf_m00_ext = sum3({{M00_PAD{1'b0}}, run_m00_q},
                                             {{M00_PAD{1'b0}}, c_m00}, {{M00_PAD{1'b0}}, f_m00});
  /* verilator lint_on UNUSEDSIGNAL */
  wire [`BS_M00_BITS-1:0] rcf_m00 = rcf_m00_ext[`BS_M00_BITS-1:0];
  wire [`BS_M10_BITS-1:0] rcf_m10 = sum3(run_m10_q, c_m10, f_m10);
  wire [`BS_M01_BITS-1:0] rcf_m01 = sum3(run_m01_q, c_m01, f_m01);
  // max(cell, t_x1) = max(fold, cell, run) from three comparisons of registers in parallel
  // (timing: no comparison depends on another's result; the fold wins only when it exceeds
  // both, otherwise the larger of cell and run).
  wire cx_gt_run = (c_x > run_x1_q);
  wire fx_gt_run = (fa_x1 > run_x1_q);
  wire fx_gt_cx = (fa_x1 > c_x);
  wire [CO-1:0] tc_x1 = (ffold_q && fx_gt_run && fx_gt_cx) ? fa_x1 : cx_gt_run ? c_x : run_x1_q;
  // cells available >= fr_wc_q, for 1 <= fr_wc_q <= 2^CB and at most 2^FA cells available
  // (the FIFO's depth): (available - fr_wc_q) mod 2^(FA+1) is below 2^FA exactly then, so the
  // test is the top bit of one subtraction per source, from registers (timing).
  wire [FA:0] wr_left = cell_wr_ptr_q - rd_wc_q;
  wire [FA:0] end_left = end_ptr - rd_wc_q;
  wire row_in_fifo = !(end_seen_q ? end_left[FA] : wr_left[FA]);
  wire [FA:0] cells_used = cell_wr_ptr_q - cell_rd_ptr_q;
  wire pipe_empty = !s1_v_q && !s2_v_q && !s3_v_q && !s4_v_q && !s5_v_q && !s6_v_q && !s7_v_q;
  wire final_row = (row_q == fr_rows_q);

  // ---------------------------------------------------------------------------------------------
  // Next state.
  reg [3:0] state_d;
  reg in_frame_d, in_overrun_d, frame_drop_d;
  reg [FA:0] cell_wr_ptr_d, cell_rd_ptr_d;
  reg [QA:0] desc_wr_ptr_d, end_wr_ptr_d;
  reg malformed_d, exhausted_d;
  reg [YB-1:0] row_d;
  reg [XB-1:0] idx_d;
  reg [RB:0] live_cnt_cur_d, live_cnt_prev_d, merge_cnt_cur_d, merge_cnt_prev_d;
  reg [LB:0] alloc_new_d, free_wr_d;
  reg s1_v_d;
  reg [2:0] s1_op_d;
  reg [CB-1:0] s1_col_d;
  reg fold_d, emit_d, accw_d;
  reg run_d;
  reg [LB-1:0] run_lab_d;
  reg [CB-1:0] run_col_d;
  reg [1:0] rc_src;  // where run_col_d comes from (RC_*)
  reg [2:0] wa_src;  // where p_waddr comes from (WA_*)
  reg n_ecol_eq, n_ecol_lt;  // the next clock's s7_ecol_eq_q, s7_ecol_lt_q
  reg [`BS_M00_BITS-1:0] run_m00_d;
  reg [`BS_M10_BITS-1:0] run_m10_d;
  reg [`BS_M01_BITS-1:0] run_m01_d;
  reg [CO-1:0] run_x0_d, run_y0_d, run_x1_d;
  reg hdr_now, trl_now, setup_now;
  reg [`BS_TRAILER_FLAGS_BITS-1:0] trl_flags;
  reg [3:0] after_scan, after_flat, after_comp, after_free;
  reg [LB-1:0] alloc_lab;
  reg alloc_ok, alloc_pop;
  reg use_free;  // S7 takes a label from the free FIFO (a register-only condition)
  reg size_bad;

  always @* begin
    // Phase successors: each phase is skipped when it has nothing to do.
    after_free = final_row ? ST_END : ST_NEXT;
    after_comp = (!final_row && merge_cnt_prev_q != {(RB + 1) {1'b0}}) ? ST_FREE : after_free;
    after_flat = (live_cnt_prev_q != {(RB + 1) {1'b0}}) ? ST_COMP : after_comp;
    after_scan = (merge_cnt_cur_q != {(RB + 1) {1'b0}}) ? ST_FLAT : after_flat;
    size_bad = (dq_width_ext < BS_CELL_SIZE) || (dq_width_ext > MAX_WIDTH) ||
               (dq_width[CELL_SHIFT-1:0] != {CELL_SHIFT{1'b0}}) ||
               (dq_height_ext < BS_CELL_SIZE) || (dq_height_ext > MAX_HEIGHT) ||
               (dq_height[CELL_SHIFT-1:0] != {CELL_SHIFT{1'b0}});

    // ---- input side
    in_frame_d = in_frame_q;
    in_overrun_d = in_overrun_q;
    cell_wr_ptr_d = cell_wr_ptr_q;
    desc_wr_ptr_d = desc_wr_ptr_q;
    end_wr_ptr_d = end_wr_ptr_q;
    cf_we = 1'b0;
    dq_we = 1'b0;
    eq_we = 1'b0;
    if (in_frame_q && cell_valid_i && !in_overrun_q) begin
      // cells_used <= FDEPTH = 2^FA, so it equals FDEPTH exactly when its top bit is set (timing:
      // the subtraction's carry out, no comparison behind it)
      if (cells_used[FA]) in_overrun_d = 1'b1;
      else begin
        cf_we = 1'b1;
        cell_wr_ptr_d = cell_wr_ptr_q + 1'b1;
      end
    end
    // A frame ends with its last cell, with abort_i, or (defensively) with a new sof_i.
    eq_wdata = {!(cell_valid_i && cell_eof_i), in_overrun_d, cell_wr_ptr_d};
    if (in_frame_q && (abort_i || sof_i || (cell_valid_i && cell_eof_i))) begin
      eq_we = 1'b1;
      end_wr_ptr_d = end_wr_ptr_q + 1'b1;
      in_frame_d = 1'b0;
    end
    frame_drop_d = 1'b0;
    if (sof_i) begin
      // A frame that finds the descriptor queue full is not labeled at all (docs/labeler.md).
      if (desc_wr_ptr_q - cur_ptr_q != QDEPTH[QA:0]) begin
        dq_we = 1'b1;
        desc_wr_ptr_d = desc_wr_ptr_q + 1'b1;
        in_frame_d = 1'b1;
        in_overrun_d = 1'b0;
      end else begin
        frame_drop_d = 1'b1;
      end
    end

    // ---- frame FSM and S0 issue
    state_d = state_q;
    cur_ptr_d = cur_ptr_q;
    cell_rd_ptr_d = cell_rd_ptr_q;
    malformed_d = malformed_q;
    row_d = row_q;
    idx_d = idx_q;
    live_cnt_cur_d = live_cnt_cur_q;
    live_cnt_prev_d = live_cnt_prev_q;
    merge_cnt_cur_d = merge_cnt_cur_q;
    merge_cnt_prev_d = merge_cnt_prev_q;
    s1_v_d = 1'b0;
    s1_op_d = OP_CELL;
    s1_col_d = idx_q[CB-1:0];
    cf_raddr = cell_rd_ptr_q[FA-1:0];
    lb_raddr = idx_q[CB-1:0];
    live_raddr = {~row_q[0], idx_q[RB-1:0]};
    mrg_raddr = {row_q[0], idx_q[RB-1:0]};
    hdr_now = 1'b0;
    trl_now = 1'b0;
    setup_now = 1'b0;
    trl_flags = {`BS_TRAILER_FLAGS_BITS{1'b0}};
    case (state_q)
      ST_IDLE: begin
        if (desc_seen_q) begin
          hdr_now = 1'b1;
          setup_now = 1'b1;
          malformed_d = size_bad;
          row_d = {YB{1'b0}};
          live_cnt_cur_d = {(RB + 1) {1'b0}};
          live_cnt_prev_d = {(RB + 1) {1'b0}};
          merge_cnt_cur_d = {(RB + 1) {1'b0}};
          merge_cnt_prev_d = {(RB + 1) {1'b0}};
          state_d = size_bad ? ST_END : ST_ROW;
        end
      end
      ST_ROW: begin
        idx_d = {XB{1'b0}};
        // The row's counters start at 0 in every ROW clock, not only when the scan starts
        // (timing: the cell count comparison drives the state only). Nothing reads them before
        // the scan: the final row, an aborted or short frame go on to COMP / FREE / END, which do
        // not use them, and the next frame's setup clears them.
        live_cnt_cur_d = {(RB + 1) {1'b0}};
        merge_cnt_cur_d = {(RB + 1) {1'b0}};
        if (final_row) state_d = after_flat;
        else if (end_seen_q && (end_aborted || end_overrun)) state_d = ST_END;
        else if (row_in_fifo) state_d = ST_SCAN;
        else if (end_seen_q) begin
          malformed_d = 1'b1;  // the frame ended short of its size
          state_d = ST_END;
        end
      end
      ST_SCAN: begin
        if (exhausted_q) state_d = ST_WSCAN;
        else begin
          s1_v_d = 1'b1;
          idx_d = idx_q + 1'b1;
          if (idx_q == fr_wc_q) begin
            s1_op_d = OP_SEND;
            state_d = ST_WSCAN;
          end else begin
            s1_op_d = OP_CELL;
            cell_rd_ptr_d = cell_rd_ptr_q + 1'b1;
          end
        end
      end
      ST_WSCAN: begin
        if (pipe_empty) begin
          state_d = exhausted_q ? ST_END : after_scan;
          // FLAT walks the merge list backwards, the others forwards.
          idx_d = (after_scan == ST_FLAT) ? {{(XB - RB - 1) {1'b0}}, merge_cnt_cur_q} - 1'b1 :
                                            {XB{1'b0}};
        end
      end
      ST_FLAT: begin
        s1_v_d = 1'b1;
        s1_op_d = OP_FLAT;
        idx_d = idx_q - 1'b1;
        if (idx_q == {XB{1'b0}}) state_d = ST_WFLAT;
      end
      ST_WFLAT: begin
        idx_d = {XB{1'b0}};
        if (pipe_empty) state_d = after_flat;
      end
      ST_COMP: begin
        s1_v_d = 1'b1;
        s1_op_d = OP_COMP;
        idx_d = idx_q + 1'b1;
        if (idx_q + 1'b1 == {{(XB - RB - 1) {1'b0}}, live_cnt_prev_q}) state_d = ST_WCOMP;
      end
      ST_WCOMP: begin
        idx_d = {XB{1'b0}};
        if (pipe_empty) state_d = after_comp;
      end
      ST_FREE: begin
        s1_v_d = 1'b1;
        s1_op_d = OP_FREE;
        mrg_raddr = {~row_q[0], idx_q[RB-1:0]};
        idx_d = idx_q + 1'b1;
        if (idx_q + 1'b1 == {{(XB - RB - 1) {1'b0}}, merge_cnt_prev_q}) state_d = ST_WFREE;
      end
      ST_WFREE: begin
        if (pipe_empty) state_d = after_free;
      end
      ST_NEXT: begin
        row_d = row_q + 1'b1;
        live_cnt_prev_d = live_cnt_cur_q;
        merge_cnt_prev_d = merge_cnt_cur_q;
        state_d = ST_ROW;
      end
      ST_END: begin
        // Until the frame's end is known, every cell in the FIFO is this frame's: drop them so
        // that a frame drained after exhaustion does not overflow the FIFO.
        if (!end_seen_q) cell_rd_ptr_d = cell_wr_ptr_q;
        else begin
          trl_now = 1'b1;
          trl_flags[BS_FLAG_MALFORMED] = end_aborted | malformed_q;
          trl_flags[BS_FLAG_LABELS_EXHAUSTED] = exhausted_q;
          trl_flags[BS_FLAG_LABELER_OVERRUN] = end_overrun;
          cell_rd_ptr_d = end_ptr;
          cur_ptr_d = cur_ptr_q + 1'b1;
          state_d = ST_IDLE;
        end
      end
      default: state_d = ST_IDLE;
    endcase

    // ---- S4: read P_b at p.parent
    pb_raddr = p1_par;

    // ---- S7
    exhausted_d = exhausted_q;
    alloc_new_d = alloc_new_q;
    free_wr_d = free_wr_q;
    free_rd_d = free_rd_q;
    fold_d = 1'b0;
    emit_d = 1'b0;
    accw_d = 1'b0;
    run_d = run_q;
    run_lab_d = run_lab_q;
    run_col_d = run_col_q;
    rc_src = RC_KEEP;
    run_m00_d = t_m00;
    run_m10_d = t_m10;
    run_m01_d = t_m01;
    run_x0_d = t_x0;
    run_y0_d = t_y0;
    run_x1_d = t_x1;
    p_we = 1'b0;
    p_wdata = {e_lab, row_par, s7_col_q};
    // In the clock after the run's end the run totals hold the whole class (the last fold, of
    // the run's last active cell, is in facc_q): the acc write is built from registers only.
    acc_we = accw_q;
    acc_waddr = run_lab_q;
    acc_wdata = {t_m00, t_m10, t_m01, t_x0, t_y0, t_x1, c_y};
    // the acc read address from registers only (timing: it fans out to every acc DP16KD): the
    // complete phase always reads at rho, in S6 (used only when it emits), the scan at e's label
    // in S7; the phases never share the pipeline
    acc_raddr = (s6_op_q == OP_COMP) ? s6_p_q : e_lab;
    live_we = 1'b0;
    live_waddr = {row_q[0], live_cnt_cur_q[RB-1:0]};
    mrg_we = 1'b0;
    mrg_waddr = {row_q[0], merge_cnt_cur_q[RB-1:0]};
    mrg_wdata = e_lab;
    lb_we = 1'b0;
    fr_we = 1'b0;
    fr_wdata = s7_p_q;
    // never-used labels first (alloc_new_q < MAX_LABELS), then the free FIFO's head
    alloc_ok = alloc_ok_q;
    alloc_pop = alloc_pop_q;
    alloc_lab = alloc_pop_q ? free_head_q : alloc_new_q[LB-1:0];

    if (s7_v_q && !exhausted_q && (s7_op_q == OP_CELL || s7_op_q == OP_SEND)) begin
      lb_we = (s7_op_q == OP_CELL);
      if (!s7_active) begin
        if (run_q) begin
          // Run end: the run registers hold the whole class in the next clock, acc write then.
          accw_d = 1'b1;
          live_we = 1'b1;
          live_cnt_cur_d = live_cnt_cur_q + 1'b1;
        end
        run_d = 1'b0;
      end else begin
        if (!run_q) begin
          run_m00_d = c_m00;
          run_m10_d = c_m10;
          run_m01_d = c_m01;
          run_x0_d = c_x;
          run_y0_d = c_y;
          run_x1_d = c_x;
          run_d = 1'b1;
          if (s7_lab_v_q) begin
            run_lab_d = e_lab;
            if (accw_q && !sc_ne_run) begin
              // v is the class of the run that ended in the clock before, whose acc write is
              // this clock's (the read would miss it): its totals are the run totals t_*,
              // continue from them instead of folding.
              run_m00_d = rcf_m00;
              run_m10_d = rcf_m10;
              run_m01_d = rcf_m01;
              run_x0_d = t_x0;
              run_y0_d = t_y0;
              run_x1_d = tc_x1;
            end else fold_d = 1'b1;
            if (!e_touched) begin
              p_we = 1'b1;  // first touch of v in this row: stamp it
              run_col_d = s7_col_q;
              rc_src = RC_CELL;
            end else begin
              run_col_d = e_col;
              rc_src = RC_E;
            end
          end else if (alloc_ok) begin
            run_lab_d = alloc_lab;
            run_col_d = s7_col_q;
            rc_src = RC_CELL;
            p_we = 1'b1;
            p_wdata = {alloc_lab, row_par, s7_col_q};
            if (alloc_pop) free_rd_d = free_rd_q + 1'b1;
            else alloc_new_d = alloc_new_q + 1'b1;
          end else begin
            exhausted_d = 1'b1;
            lb_we = 1'b0;
            run_d = 1'b0;
          end
        end else begin
          run_m00_d = rcf_m00;
          run_m10_d = rcf_m10;
          run_m01_d = rcf_m01;
          run_x1_d = tc_x1;
          if (s7_lab_v_q && sc_ne_run) begin
            fold_d = 1'b1;
            p_we = 1'b1;
            mrg_we = 1'b1;
            merge_cnt_cur_d = merge_cnt_cur_q + 1'b1;
            if (sc_lose) begin
              // v was touched first: L loses.
              p_wdata = {e_lab, row_par, e_col};
              mrg_wdata = run_lab_q;
              run_lab_d = e_lab;
              run_col_d = e_col;
              rc_src = RC_E;
            end else begin
              p_wdata = {run_lab_q, row_par, run_col_q};
            end
          end
        end
      end
    end

    if (s7_v_q && s7_op_q == OP_FLAT) begin
      p_we = 1'b1;
      p_wdata = p3;
    end

    if (s7_v_q && s7_op_q == OP_COMP && v_is_p && !v_touched) begin
      // A root not touched in row r: its region has ended.
      p_we = 1'b1;
      p_wdata = {s7_p_q, row_par, {CB{1'b0}}};
      emit_d = 1'b1;
      fr_we = 1'b1;
    end
    if (s1_v_q && s1_op_q == OP_FREE) begin
      fr_we = 1'b1;
      fr_wdata = mrg_rdata;
    end
    if (fr_we) free_wr_d = free_wr_q + 1'b1;

    // The same writes again when the label comes from the free FIFO, selected by a register-only
    // condition, to shorten the path from its head register to the P write port and run label.
    use_free = s7_v_q && !exhausted_q && s7_op_q == OP_CELL && s7_active && !run_q &&
               !s7_lab_v_q && alloc_pop;
    if (use_free) begin
      p_wdata = {free_head_q, row_par, s7_col_q};
      run_lab_d = free_head_q;
    end

    // The P write address, written flat (timing): it only matters when p_we is set, so the
    // register-only cases (flatten, complete, a fresh label) select first and the data-dependent
    // one (a merge where L loses: run_lab_q, else the root v) is formed for both forwarding
    // candidates in parallel, fwd4s choosing last. Same address as the cases above whenever p_we.
    if (s7_op_q == OP_FLAT) begin
      p_waddr = s7_lab_q;
      wa_src = WA_FLAT;
    end else if (s7_op_q == OP_COMP) begin
      p_waddr = s7_p_q;
      wa_src = WA_COMP;
    end else if (!run_q && !s7_lab_v_q) begin
      p_waddr = alloc_lab;
      wa_src = WA_ALLOC;
    end else if (run_q && e_touched && e_col_lt) begin
      p_waddr = run_lab_q;
      wa_src = WA_RUN;
    end else begin
      p_waddr = e_lab;
      wa_src = WA_E;
    end

    if (setup_now) begin
      exhausted_d = 1'b0;
      alloc_new_d = {(LB + 1) {1'b0}};
      free_wr_d = {(LB + 1) {1'b0}};
      free_rd_d = {(LB + 1) {1'b0}};
      run_d = 1'b0;
    end
  end

  // The next clock's S7 comparisons: e's source (S6's forwarding) picks a row of candidates, this
  // clock's decision (rc_src, wa_src, p_we) the entry.
  // Whether the P write decided now (p_we, wa_src) hits the label whose comparisons with the five
  // candidate write addresses are v (bit WA_*)
  function wa_hit;
    input [4:0] v;
    input [2:0] src;
    input we;
    case (src)
      WA_FLAT: wa_hit = we && v[0];
      WA_COMP: wa_hit = we && v[1];
      WA_ALLOC: wa_hit = we && v[2];
      WA_RUN: wa_hit = we && v[3];
      default: wa_hit = we && v[4];
    endcase
  endfunction
  wire [4:0] n_wa3 = lab_eq5(s3_lab_q, e_lab, run_lab_q, s7_p_q, s7_lab_q, alloc_pop_q, free_head_q,
                             alloc_new_q[LB-1:0]);
  wire [4:0] n_wa5 = lab_eq5(s5_p_q, e_lab, run_lab_q, s7_p_q, s7_lab_q, alloc_pop_q, free_head_q,
                           alloc_new_q[LB-1:0]);
  wire [2:0] n_eq = s6_hit1 ? n_eq0 : s6_hit23_q ? n_eq1 : n_eq2;
  wire [2:0] n_lt = s6_hit1 ? n_lt0 : s6_hit23_q ? n_lt1 : n_lt2;
  wire [4:0] n_wa = s6_hit1 ? n_wa0 : s6_hit23_q ? n_wa1 : n_wa2;
  wire n_fwd4s = wa_hit(n_wa, wa_src, p_we);
  wire n_s4_hit1 = wa_hit(n_wa3, wa_src, p_we);
  wire n_s6_hit1 = wa_hit(n_wa5, wa_src, p_we);
  always @* begin
    case (rc_src)
      RC_CELL: begin
        n_ecol_eq = n_eq[1];
        n_ecol_lt = n_lt[1];
      end
      RC_E: begin
        n_ecol_eq = n_eq[2];
        n_ecol_lt = n_lt[2];
      end
      default: begin
        n_ecol_eq = n_eq[0];
        n_ecol_lt = n_lt[0];
      end
    endcase
  end

  // ---------------------------------------------------------------------------------------------
  always @(posedge clk) begin
    if (!rst_n) begin
      in_frame_q <= 1'b0;
      in_overrun_q <= 1'b0;
      cell_wr_ptr_q <= {(FA + 1) {1'b0}};
      desc_wr_ptr_q <= {(QA + 1) {1'b0}};
      end_wr_ptr_q <= {(QA + 1) {1'b0}};
      state_q <= ST_IDLE;
      cur_ptr_q <= {(QA + 1) {1'b0}};
      desc_seen_q <= 1'b0;
      end_seen_q <= 1'b0;
      cell_rd_ptr_q <= {(FA + 1) {1'b0}};
      rd_wc_q <= {(FA + 1) {1'b0}};
      fr_theta_l_q <= {`BS_THETA_L_BITS{1'b0}};
      fr_wc_q <= {XB{1'b0}};
      fr_rows_q <= {YB{1'b0}};
      malformed_q <= 1'b0;
      exhausted_q <= 1'b0;
      row_q <= {YB{1'b0}};
      idx_q <= {XB{1'b0}};
      live_cnt_cur_q <= {(RB + 1) {1'b0}};
      live_cnt_prev_q <= {(RB + 1) {1'b0}};
      merge_cnt_cur_q <= {(RB + 1) {1'b0}};
      merge_cnt_prev_q <= {(RB + 1) {1'b0}};
      alloc_new_q <= {(LB + 1) {1'b0}};
      free_wr_q <= {(LB + 1) {1'b0}};
      free_rd_q <= {(LB + 1) {1'b0}};
      free_head_q <= {LB{1'b0}};
      alloc_ok_q <= 1'b1;
      alloc_pop_q <= 1'b0;
      s1_v_q <= 1'b0;
      s2_v_q <= 1'b0;
      s3_v_q <= 1'b0;
      s4_v_q <= 1'b0;
      s5_v_q <= 1'b0;
      s6_v_q <= 1'b0;
      s7_v_q <= 1'b0;
      s1_op_q <= OP_CELL;
      s2_op_q <= OP_CELL;
      s3_op_q <= OP_CELL;
      s4_op_q <= OP_CELL;
      s5_op_q <= OP_CELL;
      s6_op_q <= OP_CELL;
      s7_op_q <= OP_CELL;
      s1_col_q <= {CB{1'b0}};
      s2_col_q <= {CB{1'b0}};
      s3_col_q <= {CB{1'b0}};
      s4_col_q <= {CB{1'b0}};
      s5_col_q <= {CB{1'b0}};
      s6_col_q <= {CB{1'b0}};
      s7_col_q <= {CB{1'b0}};
      s3_lab_q <= {LB{1'b0}};
      s4_lab_q <= {LB{1'b0}};
      s5_lab_q <= {LB{1'b0}};
      s6_lab_q <= {LB{1'b0}};
      s7_lab_q <= {LB{1'b0}};
      s3_lab_v_q <= 1'b0;
      s4_lab_v_q <= 1'b0;
      s5_lab_v_q <= 1'b0;
      s6_lab_v_q <= 1'b0;
      s7_lab_v_q <= 1'b0;
      s3_m00_q <= {`BS_CELL_M00_BITS{1'b0}};
      s4_m00_q <= {`BS_CELL_M00_BITS{1'b0}};
      s5_m00_q <= {`BS_CELL_M00_BITS{1'b0}};
      s6_m00_q <= {`BS_CELL_M00_BITS{1'b0}};
      s7_m00_q <= {`BS_CELL_M00_BITS{1'b0}};
      s3_sx_q <= {`BS_CELL_SX_BITS{1'b0}};
      s4_sx_q <= {`BS_CELL_SX_BITS{1'b0}};
      s5_sx_q <= {`BS_CELL_SX_BITS{1'b0}};
      s6_sx_q <= {`BS_CELL_SX_BITS{1'b0}};
      s3_sy_q <= {`BS_CELL_SY_BITS{1'b0}};
      s4_sy_q <= {`BS_CELL_SY_BITS{1'b0}};
      s5_sy_q <= {`BS_CELL_SY_BITS{1'b0}};
      s6_sy_q <= {`BS_CELL_SY_BITS{1'b0}};
      s6_pm10_q <= {PM_W{1'b0}};
      s6_pm01_q <= {PM_W{1'b0}};
      s5_row_q <= {YB{1'b0}};
      s4_hit23_q <= 1'b0;
      s4_hit1_q <= 1'b0;
      s6_hit1_q <= 1'b0;
      s4_fwd23_q <= {LB{1'b0}};
      s5_p_q <= {LB{1'b0}};
      s6_hit23_q <= 1'b0;
      s6_fwd23_q <= {PW{1'b0}};
      s6_p_q <= {LB{1'b0}};
      s7_p_q <= {LB{1'b0}};
      s7_e_q <= {PW{1'b0}};
      s7_fwd4s_q <= 1'b0;  // the comparisons of the reset values (no write; e_col = run_col_q)
      s7_ecol_eq_q <= 1'b1;
      s7_ecol_lt_q <= 1'b0;
      s7_active_q <= 1'b0;
      s7_m10_q <= {`BS_M10_BITS{1'b0}};
      s7_m01_q <= {`BS_M01_BITS{1'b0}};
      wr_prev_we_q <= 1'b0;
      wr_prev_addr_q <= {LB{1'b0}};
      wr_prev_data_q <= {PW{1'b0}};
      wr_prev2_we_q <= 1'b0;
      wr_prev2_addr_q <= {LB{1'b0}};
      wr_prev2_data_q <= {PW{1'b0}};
      lb_we_q <= 1'b0;
      lb_waddr_q <= {CB{1'b0}};
      lb_val_q <= 1'b0;
      mrg_we_q <= 1'b0;
      mrg_waddr_q <= {(RB + 1) {1'b0}};
      mrg_wdata_q <= {LB{1'b0}};
      fr_we_q <= 1'b0;
      fr_waddr_q <= {LB{1'b0}};
      fr_wdata_q <= {LB{1'b0}};
      fold_q <= 1'b0;
      emit_q <= 1'b0;
      accw_q <= 1'b0;
      ffold_q <= 1'b0;
      run_q <= 1'b0;
      run_lab_q <= {LB{1'b0}};
      run_col_q <= {CB{1'b0}};
      run_m00_q <= {`BS_M00_BITS{1'b0}};
      run_m10_q <= {`BS_M10_BITS{1'b0}};
      run_m01_q <= {`BS_M01_BITS{1'b0}};
      run_x0_q <= {CO{1'b0}};
      run_y0_q <= {CO{1'b0}};
      run_x1_q <= {CO{1'b0}};
      item_valid_o <= 1'b0;
      item_kind_o <= BS_ITEM_HEADER;
      item_frame_index_o <= {`BS_FRAME_INDEX_BITS{1'b0}};
      item_width_o <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      item_height_o <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      item_theta_b_o <= {`BS_THETA_B_BITS{1'b0}};
      item_theta_l_o <= {`BS_THETA_L_BITS{1'b0}};
      item_m00_o <= {`BS_M00_BITS{1'b0}};
      item_m10_o <= {`BS_M10_BITS{1'b0}};
      item_m01_o <= {`BS_M01_BITS{1'b0}};
      item_cell_x0_o <= {CO{1'b0}};
      item_cell_y0_o <= {CO{1'b0}};
      item_cell_x1_o <= {CO{1'b0}};
      item_cell_y1_o <= {CO{1'b0}};
      item_flags_o <= {`BS_TRAILER_FLAGS_BITS{1'b0}};
      busy_o <= 1'b0;
      frame_drop_o <= 1'b0;
    end else begin
      in_frame_q <= in_frame_d;
      in_overrun_q <= in_overrun_d;
      cell_wr_ptr_q <= cell_wr_ptr_d;
      desc_wr_ptr_q <= desc_wr_ptr_d;
      end_wr_ptr_q <= end_wr_ptr_d;
      state_q <= state_d;
      cur_ptr_q <= cur_ptr_d;
      // Seen flags use the pointers as of this clock and the slot read this clock, so that
      // they rise together with the read data of that slot.
      desc_seen_q <= (desc_wr_ptr_q != cur_ptr_d);
      end_seen_q <= (end_wr_ptr_q != cur_ptr_d);
      cell_rd_ptr_q <= cell_rd_ptr_d;
      rd_wc_q <= cell_rd_ptr_q + {{(FA - CB) {1'b0}}, setup_now ? dq_wc : fr_wc_q};
      if (setup_now) begin
        fr_theta_l_q <= dq_theta_l;
        fr_wc_q <= dq_wc;
        fr_rows_q <= dq_rows;
      end
      malformed_q <= malformed_d;
      exhausted_q <= exhausted_d;
      row_q <= row_d;
      idx_q <= idx_d;
      live_cnt_cur_q <= live_cnt_cur_d;
      live_cnt_prev_q <= live_cnt_prev_d;
      merge_cnt_cur_q <= merge_cnt_cur_d;
      merge_cnt_prev_q <= merge_cnt_prev_d;
      alloc_new_q <= alloc_new_d;
      free_wr_q <= free_wr_d;
      free_rd_q <= free_rd_d;
      free_head_q <= fr_rdata;
      alloc_ok_q <= (alloc_new_q != MAX_LABELS[LB:0]) || (free_wr_q != free_rd_q);
      alloc_pop_q <= (alloc_new_q == MAX_LABELS[LB:0]) && (free_wr_q != free_rd_q);
      // Pipeline advance: S1 <- S0, ..., S7 <- S6 (FREE ends in S1).
      s1_v_q <= s1_v_d;
      s1_op_q <= s1_op_d;
      s1_col_q <= s1_col_d;
      s2_v_q <= s1_v_q && (s1_op_q != OP_FREE);
      s2_op_q <= s1_op_q;
      s2_col_q <= s1_col_q;
      s3_v_q <= s2_v_q;
      s3_op_q <= s2_op_q;
      s3_col_q <= s2_col_q;
      s3_lab_q <= s2_lab;
      s3_lab_v_q <= s2_lab_v;
      s3_m00_q <= s2_m00_q;
      s3_sx_q <= s2_sx_q;
      s3_sy_q <= s2_sy_q;
      s4_v_q <= s3_v_q;
      s4_op_q <= s3_op_q;
      s4_col_q <= s3_col_q;
      s4_lab_q <= s3_lab_q;
      s4_lab_v_q <= s3_lab_v_q;
      s4_m00_q <= s3_m00_q;
      s4_sx_q <= s3_sx_q;
      s4_sy_q <= s3_sy_q;
      s4_hit23_q <= s3_hit2 || s3_hit3;
`ifndef BS_SIM_FAST  // (the simulation form uses the direct comparisons)
      s4_hit1_q <= n_s4_hit1;
`endif
      s4_fwd23_q <= s3_hit2 ? wr_prev_data_q[PW-1-:LB] : wr_prev2_data_q[PW-1-:LB];
      s5_v_q <= s4_v_q;
      s5_op_q <= s4_op_q;
      s5_col_q <= s4_col_q;
      s5_lab_q <= s4_lab_q;
      s5_lab_v_q <= s4_lab_v_q;
      s5_m00_q <= s4_m00_q;
      s5_sx_q <= s4_sx_q;
      s5_sy_q <= s4_sy_q;
      s5_p_q <= p1_par;
      s6_v_q <= s5_v_q;
      s6_op_q <= s5_op_q;
      s6_col_q <= s5_col_q;
      s6_lab_q <= s5_lab_q;
      s6_lab_v_q <= s5_lab_v_q;
      s6_m00_q <= s5_m00_q;
      s6_sx_q <= s5_sx_q;
      s6_sy_q <= s5_sy_q;
      s6_pm10_q <= c5_pm10;
      s6_pm01_q <= c5_pm01;
      s5_row_q <= row_q;
      s6_p_q <= s5_p_q;
      s6_hit23_q <= s5_hit2 || s5_hit3;
`ifndef BS_SIM_FAST  // (the simulation form uses the direct comparisons)
      s6_hit1_q <= n_s6_hit1;
`endif
      s6_fwd23_q <= s5_hit2 ? wr_prev_data_q : wr_prev2_data_q;
      s7_v_q <= s6_v_q;
      s7_op_q <= s6_op_q;
      s7_col_q <= s6_col_q;
      s7_lab_q <= s6_lab_q;
      s7_lab_v_q <= s6_lab_v_q;
      s7_m00_q <= s6_m00_q;
      s7_p_q <= s6_p_q;
      s7_e_q <= p2;
`ifndef BS_SIM_FAST
      s7_fwd4s_q <= n_fwd4s;
      s7_ecol_eq_q <= n_ecol_eq;
      s7_ecol_lt_q <= n_ecol_lt;
`endif
      s7_active_q <= s6_active;
      s7_m10_q <= c6_m10;
      s7_m01_q <= c6_m01;
      wr_prev_we_q <= p_we;
      wr_prev_addr_q <= p_waddr;
      wr_prev_data_q <= p_wdata;
      wr_prev2_we_q <= wr_prev_we_q;
      wr_prev2_addr_q <= wr_prev_addr_q;
      wr_prev2_data_q <= wr_prev_data_q;
      lb_we_q <= lb_we;
      lb_waddr_q <= s7_col_q;
      lb_val_q <= s7_active_q;
      mrg_we_q <= mrg_we;
      mrg_waddr_q <= mrg_waddr;
      mrg_wdata_q <= mrg_wdata;
      fr_we_q <= fr_we;
      fr_waddr_q <= free_wr_q[LB-1:0];
      fr_wdata_q <= fr_wdata;
      fold_q <= fold_d;
      emit_q <= emit_d;
      accw_q <= accw_d;
      ffold_q <= fold_q;
      run_q <= run_d;
      run_lab_q <= run_lab_d;
      run_col_q <= run_col_d;
      run_m00_q <= run_m00_d;
      run_m10_q <= run_m10_d;
      run_m01_q <= run_m01_d;
      run_x0_q <= run_x0_d;
      run_y0_q <= run_y0_d;
      run_x1_q <= run_x1_d;
      // Items: at most one source per clock (HEADER in IDLE, REGION from S7 of COMP, TRAILER in
      // END; the pipeline is empty in IDLE and END).
      item_valid_o <= hdr_now | trl_now | emit_q;
      if (hdr_now) begin
        item_kind_o <= BS_ITEM_HEADER;
        item_frame_index_o <= dq_index;
        item_width_o <= dq_width;
        item_height_o <= dq_height;
        item_theta_b_o <= dq_theta_b;
        item_theta_l_o <= dq_theta_l;
      end
      if (emit_q) item_kind_o <= BS_ITEM_REGION;
      if (trl_now) item_kind_o <= BS_ITEM_TRAILER;
      if (hdr_now | trl_now | emit_q) begin
        item_m00_o <= emit_q ? fa_m00 : {`BS_M00_BITS{1'b0}};
        item_m10_o <= emit_q ? fa_m10 : {`BS_M10_BITS{1'b0}};
        item_m01_o <= emit_q ? fa_m01 : {`BS_M01_BITS{1'b0}};
        item_cell_x0_o <= emit_q ? fa_x0 : {CO{1'b0}};
        item_cell_y0_o <= emit_q ? fa_y0 : {CO{1'b0}};
        item_cell_x1_o <= emit_q ? fa_x1 : {CO{1'b0}};
        item_cell_y1_o <= emit_q ? fa_y1 : {CO{1'b0}};
        item_flags_o <= trl_now ? trl_flags : {`BS_TRAILER_FLAGS_BITS{1'b0}};
      end
      busy_o <= (desc_wr_ptr_d != cur_ptr_d) | trl_now;
      frame_drop_o <= frame_drop_d;
    end
  end

  // The RAMs' read data as they come: no reset (they are used only with a valid pipeline stage,
  // s2_v_q, s4_v_q, s6_v_q, and the RAMs power up as zeros in simulation), so that
  // scripts/ecp5_outreg.py can move them into the DP16KD's output register. (The merge list's
  // read data also feed the FREE phase's free FIFO push, so that port keeps its fabric register.)
  always @(posedge clk) begin
    s2_lb_q <= lb_rdata;
    s2_live_q <= live_rdata;
    s2_mrg_q <= mrg_rdata;
    s2_m00_q <= cf_rdata[CF_M00_LSB+:`BS_CELL_M00_BITS];
    s2_sx_q <= cf_rdata[CF_SX_LSB+:`BS_CELL_SX_BITS];
    s2_sy_q <= cf_rdata[CF_SY_LSB+:`BS_CELL_SY_BITS];
    s4_pa_q <= pa_rdata;
    s6_pb_q <= pb_rdata;
    facc_q <= acc_rdata;
  end

`ifdef BS_LABELER_CHECKS
  // Two-hop check (see the header): every root a scan uses is a root in P (the RAM and the
  // write decided in the clock before, which it receives in this clock).
  // v as the forwarding gives it (the scan uses e, see sc_*)
  wire [PW-1:0] chk_p3s = fwd4s ? wr_prev_data_q : s7_e_q;
  wire [LB-1:0] v_lab = chk_p3s[PW-1-:LB];
  wire [CB-1:0] v_col = chk_p3s[CB-1:0];
  wire chk_v_touched = (chk_p3s[CB] == row_par);
  wire [LB-1:0] chk_parent = (wr_prev_we_q && wr_prev_addr_q == v_lab) ?
                             wr_prev_data_q[PW-1-:LB] : u_p_a.mem_q[v_lab];
  always @(posedge clk) begin
    if (rst_n && s7_v_q && !exhausted_q && s7_op_q == OP_CELL && s7_active && s7_lab_v_q &&
        chk_parent != v_lab) begin
      $display("bs_labeler: two-hop violation at row %0d col %0d", row_q, s7_col_q);
      $stop;
    end
    // S7's comparisons made a clock ahead (s7_fwd4s_q, ...) against the direct ones.
    if (rst_n && (s7_fwd4s_q != chk_fwd4s || s7_ecol_eq_q != chk_e_col_eq ||
                  s7_ecol_lt_q != chk_e_col_lt || s4_hit1_q != chk_p1_hit1 ||
                  s6_hit1_q != chk_s6_hit1)) begin
      $display("bs_labeler: S7 comparisons made in S6 differ at row %0d col %0d", row_q, s7_col_q);
      $stop;
    end
    // The timing equivalences of S7 (fwd4s, the stamp test for v != L; see there).
    if (rst_n && s7_v_q && (s7_op_q == OP_COMP || (s7_op_q == OP_CELL && s7_lab_v_q)) &&
        fwd4s != fwd4) begin
      $display("bs_labeler: fwd4s != fwd4 at row %0d col %0d", row_q, s7_col_q);
      $stop;
    end
    if (rst_n && s7_v_q && !exhausted_q && s7_op_q == OP_CELL && s7_active && s7_lab_v_q &&
        (run_q || accw_q) && sc_ne_run != (v_lab != run_lab_q)) begin
      $display("bs_labeler: stamp test != label test at row %0d col %0d", row_q, s7_col_q);
      $stop;
    end
    if (rst_n && s7_v_q && !exhausted_q && s7_op_q == OP_CELL && s7_active && s7_lab_v_q &&
        (run_q ? (sc_lose != (chk_v_touched && v_col < run_col_q)) :
                 (fwd4s || v_lab != e_lab))) begin
      $display("bs_labeler: scan decision from e != from v at row %0d col %0d", row_q, s7_col_q);
      $stop;
    end
    // The cell FIFO's fill is at most its depth (the overrun test reads its top bit).
    if (rst_n && cells_used > FDEPTH[FA:0]) begin
      $display("bs_labeler: cell FIFO fill %0d above its depth", cells_used);
      $stop;
    end
    // S5's product takes its own row copy: the row of the cell in S5.
    if (rst_n && s5_v_q && s5_op_q == OP_CELL && s5_row_q != row_q) begin
      $display("bs_labeler: s5_row_q != row_q at row %0d", row_q);
      $stop;
    end
  end
`endif

`ifdef FORMAL
  // ---------------------------------------------------------------------------------------------
  // Formal properties (testbenches/formal/run.sh labeler, labeler_frame, labeler_w32; docs/results/
  // verification.md "Formal checks"). With BS_LABELER_STANDALONE the input contract below is
  // assumed; without it (blinkspot_top) it is asserted against the real bs_cell_accumulator.
  reg f_past_valid = 1'b0;
  always @(posedge clk) f_past_valid <= 1'b1;
  always @(*) if (!f_past_valid) assume (!rst_n);
  reg f_rst_n_q = 1'b0;  // rst_n of the clock before
  always @(posedge clk) f_rst_n_q <= rst_n;
  // S7's comparisons made a clock ahead equal the direct ones in every clock after a reset
  always @(*)
    if (f_rst_n_q)
      assert (s7_fwd4s_q == chk_fwd4s && s7_ecol_eq_q == chk_e_col_eq &&
              s7_ecol_lt_q == chk_e_col_lt && s4_hit1_q == chk_p1_hit1 &&
              s6_hit1_q == chk_s6_hit1);
  wire f_run = f_past_valid && rst_n;  // a clock out of reset
  wire f_run2 = f_run && f_rst_n_q;  // ... whose previous clock was out of reset too

  // ---- Input contract (docs/architecture.md 2.1): what bs_cell_accumulator drives. These are
  // bs_cell_accumulator's own FORMAL assertions on its outputs (proven with the real
  // bs_frame_sync in front: check cell_accumulator), the same module on this side: sof never with a
  // cell, abort never with a cell, eof only on a cell; cells only inside a frame (from sof to its
  // eof or abort), in raster order of cells of the frame's size, the last one and only it with
  // eof; abort only inside a frame; the cell sums within their ranges. The frame size at sof_i
  // is what bs_frame_sync forwards (its f_cfg_legal, from bs_axil_regs' value checks): a width
  // that is a multiple of 4 in 16 .. MAX_WIDTH, a height that is a multiple of 4 in 4 .. 2048
  // (above MAX_HEIGHT: the labeler's MALFORMED case). A sof inside a frame without abort
  // (outside the contract; the labeler treats it as an abort) is left free.
  // The rules themselves: testbenches/formal/bs_formal_cell_stream.v, shared with
  // bs_cell_accumulator; the frame size at sof_i is constrained here.
  wire f_stream_ok;
  bs_formal_cell_stream u_f_stream (
      .clk           (clk),
      .rst_n         (rst_n),
      .sof_i         (sof_i),
      .abort_i       (abort_i),
      .cell_valid_i  (cell_valid_i),
      .cell_eof_i    (cell_eof_i),
      .cell_m00_i    (cell_m00_i),
      .cell_sx_i     (cell_sx_i),
      .cell_sy_i     (cell_sy_i),
      .frame_width_i (frame_width_i),
      .frame_height_i(frame_height_i),
      .ok_o          (f_stream_ok)
  );
  wire f_in_ok = f_stream_ok &&
      (!sof_i || (frame_width_i[1:0] == 2'b00 && frame_width_i >= BS_MIN_WIDTH &&
                  frame_width_i <= MAX_WIDTH && frame_height_i[1:0] == 2'b00 &&
                  frame_height_i >= BS_MIN_HEIGHT && frame_height_i <= BS_LARGEST_MAX_HEIGHT));
  always @(*)
    if (f_run) begin
`ifdef BS_LABELER_STANDALONE
      assume (f_in_ok);
`else
      assert (f_in_ok);
`endif
    end

`ifdef BS_LABELER_FORMAL_ONE_FRAME
  // The deep checks' environment (run.sh labeler_frame, labeler_w32): one reset, then one frame
  // whose sof_i is the first clock out of reset, never aborted (cells, their timing and values,
  // the frame's size and thresholds stay free), so that the bounded check reaches a REGION, a
  // label freed and (32 pixels wide) exhaustion within its budget; the general environment
  // above is checked to a smaller depth (run.sh labeler).
  always @(*)
    if (f_past_valid) assume (rst_n && !abort_i && sof_i == !f_rst_n_q);
`endif

  // ---- Reference of the frame queue, from the spec (docs/labeler.md 1 and 6): a sof_i is
  // accepted unless 4 accepted frames have not had their TRAILER yet; an accepted frame ends at
  // its eof cell, abort_i or the next sof_i (then aborted). Per accepted frame (slot = its number
  // mod 4): its descriptor and whether it was aborted.
  localparam [2:0] F_QMAX = 3'd4;
  reg [2:0] f_acc = 3'd0;  // frames accepted (mod 8), before this clock
  reg [2:0] f_hdr = 3'd0;  // HEADERs sent, before this clock
  reg [2:0] f_trl = 3'd0;  // TRAILERs sent, before this clock
  wire f_is_hdr = item_valid_o && item_kind_o == BS_ITEM_HEADER;
  wire f_is_reg = item_valid_o && item_kind_o == BS_ITEM_REGION;
  wire f_is_trl = item_valid_o && item_kind_o == BS_ITEM_TRAILER;
  wire [2:0] f_pend = f_acc - f_trl - {2'd0, f_is_trl};  // accepted, TRAILER not yet out
  wire f_accept = sof_i && f_pend != F_QMAX;
  reg f_lin = 1'b0;  // an accepted frame is being received
  reg [DESC_W-1:0] f_desc[0:3];
  reg [3:0] f_abt = 4'd0;
  wire [DESC_W-1:0] f_desc_in = {frame_index_i, frame_width_i, frame_height_i, frame_theta_b_i,
                                 frame_theta_l_i};
  wire f_lend = f_lin && (abort_i || sof_i || (cell_valid_i && cell_eof_i));
  always @(posedge clk) begin
    if (!rst_n) begin
      f_acc <= 3'd0;
      f_hdr <= 3'd0;
      f_trl <= 3'd0;
      f_lin <= 1'b0;
    end else begin
      if (f_is_hdr) f_hdr <= f_hdr + 3'd1;
      if (f_is_trl) f_trl <= f_trl + 3'd1;
      if (f_lend) begin
        f_lin <= 1'b0;
        f_abt[f_acc[1:0] - 2'd1] <= !(cell_valid_i && cell_eof_i);
      end
      if (f_accept) begin
        f_acc <= f_acc + 3'd1;
        f_lin <= 1'b1;
        f_desc[f_acc[1:0]] <= f_desc_in;
      end
    end
  end
  wire [DESC_W-1:0] f_hd = f_desc[f_hdr[1:0]];  // the descriptor of the next HEADER
  wire [DESC_W-1:0] f_td = f_desc[f_trl[1:0]];  // of the frame whose items are being sent
  wire [`BS_IMAGE_SIZE_BITS-1:0] f_td_w = f_td[DQ_WIDTH_LSB+:`BS_IMAGE_SIZE_BITS];
  wire [`BS_IMAGE_SIZE_BITS-1:0] f_td_h = f_td[DQ_HEIGHT_LSB+:`BS_IMAGE_SIZE_BITS];
  wire f_td_size_bad = (f_td_w[1:0] != 2'd0) || (f_td_w == 0) || (f_td_w > MAX_WIDTH) ||
                       (f_td_h[1:0] != 2'd0) || (f_td_h == 0) || (f_td_h > MAX_HEIGHT);

  // ---- Label bookkeeping: a shadow bitmap of the labels in use (handed out by the allocator
  // and not yet pushed on the free FIFO), reset with the allocator at each frame's setup.
  wire f_need = s7_v_q && !exhausted_q && s7_op_q == OP_CELL && s7_active && !run_q &&
                !s7_lab_v_q;  // a run starts with no label above: it needs a fresh label
  wire f_alloc = f_need && alloc_ok;
  wire f_comp_free = s7_v_q && s7_op_q == OP_COMP && v_is_p && !v_touched;
  wire f_free_free = s1_v_q && s1_op_q == OP_FREE;
  reg [MAX_LABELS-1:0] f_used = {MAX_LABELS{1'b0}};
  reg f_exh = 1'b0;  // this frame needed a label when all were in use
  function automatic [LB+1:0] f_count(input [MAX_LABELS-1:0] v);
    integer k;
    begin
      f_count = {(LB + 2) {1'b0}};
      for (k = 0; k < MAX_LABELS; k = k + 1) f_count = f_count + {{(LB + 1) {1'b0}}, v[k]};
    end
  endfunction
  wire f_all_used = &f_used;
  wire [LB:0] f_free_cnt = free_wr_q - free_rd_q;
  always @(posedge clk) begin
    if (!rst_n) begin
      f_used <= {MAX_LABELS{1'b0}};
      f_exh <= 1'b0;
    end else if (setup_now) begin
      f_used <= {MAX_LABELS{1'b0}};
      f_exh <= 1'b0;
    end else begin
      if (f_alloc) f_used[alloc_lab] <= 1'b1;
      if (fr_we) f_used[fr_wdata] <= 1'b0;
      if (f_need && f_all_used) f_exh <= 1'b1;
    end
  end

  always @(posedge clk) begin
    if (f_run2) begin
      // frame_drop_o: a one-clock pulse, exactly one clock after a sof_i that found 4 accepted
      // frames without their TRAILER (so a dropped frame is never one that gets items)
      assert (frame_drop_o == $past(sof_i && f_pend == F_QMAX));
      // header fields are loaded with the HEADER and hold until the next one; the other fields
      // hold while no item is sent
      if (!f_is_hdr)
        assert ($stable(item_frame_index_o) && $stable(item_width_o) && $stable(item_height_o) &&
                $stable(item_theta_b_o) && $stable(item_theta_l_o));
      if (!item_valid_o)
        assert ($stable(item_kind_o) && $stable(item_m00_o) && $stable(item_m10_o) &&
                $stable(item_m01_o) && $stable(item_cell_x0_o) && $stable(item_cell_y0_o) &&
                $stable(item_cell_x1_o) && $stable(item_cell_y1_o) && $stable(item_flags_o));
    end
    if (f_run) begin
      // the reference queue: at most 4 frames accepted and not finished; HEADERs and TRAILERs
      // in order, at most one frame open on the item stream
      assert (f_pend <= F_QMAX);
      assert (f_acc - f_hdr <= F_QMAX);
      assert (f_hdr - f_trl <= 3'd1);
      // the reference against the RTL's queue pointers (invariants: with them every later
      // step of the bounded check starts from a consistent state, which keeps it fast)
      assert (desc_wr_ptr_q == f_acc);
      assert (end_wr_ptr_q == f_acc - {2'd0, f_lin});
      assert (in_frame_q == f_lin);
      assert (cur_ptr_q == f_trl + {2'd0, f_is_trl});
      assert (f_hdr + {2'd0, f_is_hdr} == cur_ptr_q + {2'd0, state_q != ST_IDLE});
      assert (state_q <= ST_END);
      // busy_o: high exactly while an accepted frame has not had its TRAILER, and in the
      // TRAILER's clock (docs/labeler.md 1)
      assert (busy_o == (f_pend != 3'd0 || f_is_trl));
      // the item stream (docs/architecture.md 2.2): kind 0..2; per frame one HEADER (only for a
      // frame accepted and not yet headed, with its descriptor, when no frame is open), then its
      // REGIONs, then one TRAILER, never interleaved with another frame's items
      if (item_valid_o) assert (item_kind_o != 2'd3);
      if (f_is_hdr) begin
        assert (f_hdr == f_trl && f_acc != f_hdr);
        assert ({item_frame_index_o, item_width_o, item_height_o, item_theta_b_o,
                 item_theta_l_o} == f_hd);
      end
      if (f_is_reg || f_is_trl) assert (f_hdr == f_trl + 3'd1);
      // moments and box 0 on HEADER and TRAILER, flags 0 except on the TRAILER, bit 2 never
      if (item_valid_o && !f_is_reg)
        assert (item_m00_o == 0 && item_m10_o == 0 && item_m01_o == 0 && item_cell_x0_o == 0 &&
                item_cell_y0_o == 0 && item_cell_x1_o == 0 && item_cell_y1_o == 0);
      if (item_valid_o && !f_is_trl) assert (item_flags_o == 0);
      assert (!item_flags_o[BS_FLAG_REGIONS_DROPPED]);
      // a REGION: its box inside the frame (in cells), m00 within the record builder's bound
      if (f_is_reg) begin
        assert (item_cell_x0_o <= item_cell_x1_o && item_cell_y0_o <= item_cell_y1_o);
        assert ({2'b00, item_cell_x1_o} < (item_width_o >> 2) &&
                {2'b00, item_cell_y1_o} < (item_height_o >> 2));
        assert (item_m00_o <= (23'd1 << 22));
        assert (!f_td_size_bad);  // a frame of a size outside the build has no REGION
      end
      // the TRAILER's flags (docs/labeler.md 6): MALFORMED exactly when the frame was aborted
      // (abort_i or a sof_i inside it) or its size is outside the build; LABELS_EXHAUSTED
      // exactly when it needed a label while all MAX_LABELS were in use
      if (f_is_trl) begin
        assert (item_flags_o[BS_FLAG_MALFORMED] == (f_abt[f_trl[1:0]] || f_td_size_bad));
        assert (item_flags_o[BS_FLAG_LABELS_EXHAUSTED] == $past(f_exh));
      end
      // at most one item source per clock (HEADER in IDLE, REGION from COMP, TRAILER in END)
      assert ({2'd0, hdr_now} + {2'd0, trl_now} + {2'd0, emit_q} <= 3'd1);
      // the S5 product's row copy is the row of the cell in S5; the cell FIFO's fill is at most
      // its depth (the overrun test reads its top bit)
      if (s5_v_q && s5_op_q == OP_CELL) assert (s5_row_q == row_q);
      assert (cells_used <= FDEPTH[FA:0]);

      // label bookkeeping: the counters within range; every label handed out from the fresh
      // pool is in use or in the free FIFO; a label handed out is not in use (never twice), a
      // label pushed on the free FIFO is in use (never freed twice, never one not handed out);
      // the registered allocator flags are exact at every allocation (alloc_ok_q / alloc_pop_q)
      assert (alloc_new_q <= MAX_LABELS);
      assert (f_free_cnt <= MAX_LABELS);
      assert (f_count(f_used) + {1'b0, f_free_cnt} == {1'b0, alloc_new_q});
      if (f_alloc) begin
        assert (!f_used[alloc_lab]);
        if (alloc_pop) assert (free_wr_q != free_rd_q && run_lab_d == free_head_q);
        else assert (alloc_new_q < MAX_LABELS && run_lab_d == alloc_new_q[LB-1:0]);
      end
      if (fr_we) assert (f_used[fr_wdata]);
      assert (!(f_comp_free && f_free_free));  // two pushes in one clock would lose one
      assert (!(f_alloc && fr_we));
      // exhaustion exactly when a label is needed and all MAX_LABELS are in use
      if (f_need) assert (alloc_ok == !f_all_used);
      if (!exhausted_q && !setup_now) assert (exhausted_d == (f_need && f_all_used));
      assert (exhausted_q == f_exh);
      // the frame's setup happens with the pipeline empty
      if (setup_now) assert (pipe_empty);

      // reachability (run.sh ... cover): a label handed out, a REGION, a TRAILER with and one
      // without MALFORMED, a label freed by COMP; 32 pixels wide (BS_LABELER_DEEP_COVER): a
      // LABELS_EXHAUSTED TRAILER; with several frames: a dropped frame
      cover (f_alloc);
      cover (f_is_reg);
      cover (f_is_trl && !item_flags_o[BS_FLAG_MALFORMED]);
      cover (f_comp_free);
`ifdef BS_LABELER_DEEP_COVER
      cover (f_need && f_all_used);  // a label needed, none free: exhaustion
      cover (f_is_trl && item_flags_o[BS_FLAG_LABELS_EXHAUSTED]);
`endif
`ifdef BS_LABELER_RECYCLE_COVER
      // three cell rows (run.sh labeler_recycle): a label taken back from the free FIFO, the
      // reuse of a completed region's label within its frame (reached at clock 55)
      cover (f_alloc && alloc_pop);
`endif
`ifdef BS_LABELER_FREE_PUSH_COVER
      // not run: a FREE-phase push (a merge's loser) was not reached within 42 clocks there
      cover (f_free_free);
`endif
      cover (f_is_trl && item_flags_o[BS_FLAG_MALFORMED]);
`ifndef BS_LABELER_FORMAL_ONE_FRAME
      cover (frame_drop_o);
`endif
    end
  end
`endif

endmodule

`default_nettype wire
