// bs_cell_accumulator: per-cell sums (m00, sx, sy) of 4 x 4-pixel cells (seed Eq. 4.7) over the
// 4 lines of a cell row, in a line buffer of MAX_WIDTH/4 partial sums (one bs_sdp_ram word per
// cell column). Line 0 of a cell row writes the beat's sums, lines 1 and 2 read-modify-write,
// line 3 reads and emits the completed cell to the labeler (docs/architecture.md 2.1).
//
// Pipeline: stage 0 (the beat from bs_binarize) computes the beat's sums; stage 1 (s1_*) adds
// the partial sums read from the line buffer and writes back or emits. For timing the read is
// issued one clock ahead, for the column the next beat will have (the column after the latest
// beat's: beats arrive in raster order within a frame), and its data is registered (lb_q)
// before the add; the write back is registered too (lb_we_q, lb_waddr_q, lb_wdata_q) and lands
// one clock after stage 1, so that no path runs from the block RAM's output (or its output
// register, lb_q in the OUTREG flow) through the adders into its write port in one clock.
// Why neither misses a write: a beat B taken in clock t has its read at edge t-1 (one clock
// ahead; an idle clock between re-reads the same column, so only the last read counts), which
// returns the old word for a write landing at that edge; a beat A's write lands at edge a+2
// (stage 1 in a+1, registered once more). Every write landing from edge t-1 until B's own
// (edges t-1 .. t+1: beats taken in clocks t-3 .. t-1) is missed or overwritten. Those are at
// most the 3 beats before B; if B reads (line 1..3) they are of B's frame (its line 0 came
// before, >= 4 beats, BS_MIN_WIDTH / 4) and so of the 3 columns before B's, never B's own,
// as the line is >= 4 beats wide. B's column was written on the line before, a whole line
// (>= 4 beats, so a <= t-4) earlier: a+2 <= t-2, seen. Idle clocks only widen the gaps;
// an abort or a new frame restarts at line 0, which reads nothing, and its line 1 finds the new
// frame's line 0 written a line earlier; a frame's first beat may find a wrong prefetch (after
// an abort) but it is line 0 too. The FORMAL block asserts it (no write to the beat's column
// pending or landing from its read's edge on; in the proof also that lb_q is the word an
// unregistered write would have left, f_sh_q), the C++ twin counts violations (stale_reads,
// checked by the co-simulation).
// Events travel with the beats through both stages, so the labeler sees sof, cells and abort in
// input order: at most one cell per clock, sof never with a cell (a cell row's first line
// completes none), abort never with a cell (the aborting beat is never forwarded by
// bs_frame_sync); abort and sof may coincide (abort first).
//
// C++ twin: blinkspot::model::bs_cell_accumulator.
`default_nettype none
`include "bs_widths.vh"

module bs_cell_accumulator #(
    parameter integer COL_WIDTH = 7  // bits of a cell column index: $clog2(MAX_WIDTH/4)
) (
    input  wire                            clk,
    input  wire                            rst_n,
    // from bs_binarize
    input  wire                            beat_valid_i,
    input  wire [  `BS_BEAT_MASK_BITS-1:0] beat_mask_i,
    input  wire                            beat_eof_i,
    input  wire [                     1:0] beat_line_i,
    input  wire [           COL_WIDTH-1:0] beat_col_i,
    input  wire                            beat_last_col_i,  // the beat ends its line
    input  wire [       `BS_MODE_BITS-1:0] beat_mode_i,
    input  wire                            rec_sof_i,
    input  wire                            rec_abort_i,
    input  wire [`BS_FRAME_INDEX_BITS-1:0] frame_index_i,
    input  wire [ `BS_IMAGE_SIZE_BITS-1:0] frame_width_i,
    input  wire [ `BS_IMAGE_SIZE_BITS-1:0] frame_height_i,
    input  wire [    `BS_THETA_B_BITS-1:0] frame_theta_b_i,
    input  wire [    `BS_THETA_L_BITS-1:0] frame_theta_l_i,
    // to bs_labeler (docs/architecture.md 2.1)
    output reg                             sof_o,
    output reg  [`BS_FRAME_INDEX_BITS-1:0] frame_index_o,
    output reg  [ `BS_IMAGE_SIZE_BITS-1:0] frame_width_o,
    output reg  [ `BS_IMAGE_SIZE_BITS-1:0] frame_height_o,
    output reg  [    `BS_THETA_B_BITS-1:0] frame_theta_b_o,
    output reg  [    `BS_THETA_L_BITS-1:0] frame_theta_l_o,
    output reg                             cell_valid_o,
    output reg  [   `BS_CELL_M00_BITS-1:0] cell_m00_o,
    output reg  [    `BS_CELL_SX_BITS-1:0] cell_sx_o,
    output reg  [    `BS_CELL_SY_BITS-1:0] cell_sy_o,
    output reg                             cell_eof_o,
    output reg                             abort_o
`ifdef FORMAL
`ifdef BS_FORMAL_FRONT_END
    ,
    // the position tracker of this module's input stream (formal only, the FORMAL block
    // below): testbenches/formal/bs_formal_front_end.v ties it to bs_frame_sync's tracker
    output wire                            f_in_frame_o,
    output wire [ `BS_IMAGE_SIZE_BITS-1:0] f_line_o,
    output wire [ `BS_IMAGE_SIZE_BITS-1:0] f_col_o,
    output wire [ `BS_IMAGE_SIZE_BITS-1:0] f_w4_o,
    output wire [ `BS_IMAGE_SIZE_BITS-1:0] f_h_o
`endif
`endif
);
  // verilator lint_off UNUSEDPARAM
`include "bs_defs.vh"
  // verilator lint_on UNUSEDPARAM

  initial begin
    if (COL_WIDTH < 2) begin
      $display("bs_cell_accumulator: COL_WIDTH must be at least 2");
      $finish;
    end
  end

  // stage 0: the beat's own sums (one line of a cell: 4 pixels)
  localparam integer B_M00_W = 3;  // set pixels of a beat, 0 .. 4
  localparam integer B_SX_W = 3;  // sum of (x mod 4) over them, 0 .. 6
  localparam integer B_SY_W = 4;  // their count times (y mod 4), 0 .. 12
  wire       in_valid = beat_valid_i & (beat_mode_i == BS_MODE_RECORDS);
  wire [B_M00_W-1:0] b_m00 = {2'b00, beat_mask_i[0]} + {2'b00, beat_mask_i[1]} +
                             {2'b00, beat_mask_i[2]} + {2'b00, beat_mask_i[3]};
  wire [B_SX_W-1:0] b_sx = {2'b00, beat_mask_i[1]} + {1'b0, beat_mask_i[2], 1'b0} +
                           {1'b0, beat_mask_i[3], beat_mask_i[3]};
  // m00 * line (0..4 times 0..3) as two masked addends: LUTs, not a MULT18X18D (timing: the
  // block multiplier's 3.1 ns and its routing were the design's worst path)
  wire [B_SY_W-1:0] b_sy = ({B_SY_W{beat_line_i[0]}} & {1'b0, b_m00}) +
                           ({B_SY_W{beat_line_i[1]}} & {b_m00, 1'b0});

  // stage 1 registers
  reg                            s1_valid_q;
  reg [             B_M00_W-1:0] s1_m00_q;
  reg [              B_SX_W-1:0] s1_sx_q;
  reg [              B_SY_W-1:0] s1_sy_q;
  reg [                     1:0] s1_line_q;
  reg [           COL_WIDTH-1:0] s1_col_q;
  reg                            s1_eof_q;
  reg                            s1_sof_q;
  reg                            s1_abort_q;
  reg [`BS_FRAME_INDEX_BITS-1:0] s1_frame_index_q;
  reg [ `BS_IMAGE_SIZE_BITS-1:0] s1_frame_width_q;
  reg [ `BS_IMAGE_SIZE_BITS-1:0] s1_frame_height_q;
  reg [    `BS_THETA_B_BITS-1:0] s1_frame_theta_b_q;
  reg [    `BS_THETA_L_BITS-1:0] s1_frame_theta_l_q;

  // line buffer: {sy, sx, m00} per cell column
  localparam integer LB_SX_LSB = `BS_CELL_M00_BITS;
  localparam integer LB_SY_LSB = LB_SX_LSB + `BS_CELL_SX_BITS;
  localparam integer LB_W = LB_SY_LSB + `BS_CELL_SY_BITS;
  reg  [COL_WIDTH-1:0] next_col_q;  // the column of the next beat (after the latest beat's)
  wire [COL_WIDTH-1:0] beat_next_col = beat_last_col_i ? {COL_WIDTH{1'b0}} : beat_col_i + 1'b1;
  // read one clock ahead: the next beat's column (this beat's read was issued in the clock before)
  wire [COL_WIDTH-1:0] lb_raddr = in_valid ? beat_next_col : next_col_q;
  wire [LB_W-1:0] lb_rdata;
  reg  [LB_W-1:0] lb_q;  // lb_rdata registered: the partial sums of s1_col_q
  wire [`BS_CELL_M00_BITS-1:0] prev_m00 =
      (s1_line_q == 2'd0) ? {`BS_CELL_M00_BITS{1'b0}} : lb_q[0+:`BS_CELL_M00_BITS];
  wire [`BS_CELL_SX_BITS-1:0] prev_sx =
      (s1_line_q == 2'd0) ? {`BS_CELL_SX_BITS{1'b0}} : lb_q[LB_SX_LSB+:`BS_CELL_SX_BITS];
  wire [`BS_CELL_SY_BITS-1:0] prev_sy =
      (s1_line_q == 2'd0) ? {`BS_CELL_SY_BITS{1'b0}} : lb_q[LB_SY_LSB+:`BS_CELL_SY_BITS];
  wire [`BS_CELL_M00_BITS-1:0] sum_m00 =
      prev_m00 + {{(`BS_CELL_M00_BITS - B_M00_W) {1'b0}}, s1_m00_q};
  wire [`BS_CELL_SX_BITS-1:0] sum_sx = prev_sx + {{(`BS_CELL_SX_BITS - B_SX_W) {1'b0}}, s1_sx_q};
  wire [`BS_CELL_SY_BITS-1:0] sum_sy = prev_sy + {{(`BS_CELL_SY_BITS - B_SY_W) {1'b0}}, s1_sy_q};
  wire        lb_we = s1_valid_q & (s1_line_q != 2'd3);
  // the write registered (lb_*_q), landing one clock after stage 1: no path from lb_q (the
  // DP16KD's output register in the OUTREG flow) through the adders into the RAM's write port
  // in one clock. Safe because a column is read again only a line (>= 4 beats) after it was
  // written: see the header, and the FORMAL assertion below that the read stage 1 uses missed
  // no write to its column.
  reg                 lb_we_q;
  reg [COL_WIDTH-1:0] lb_waddr_q;
  reg [     LB_W-1:0] lb_wdata_q;
`ifdef FORMAL
`ifdef BS_FORMAL_FRONT_END
  wire [LB_W*(1<<COL_WIDTH)-1:0] f_lb_mem;  // the line buffer's words (FORMAL block below)
`endif
`endif

  bs_sdp_ram #(
      .DATA_WIDTH(LB_W),
      .ADDR_WIDTH(COL_WIDTH)
  ) u_line_buffer (
      .clk    (clk),
      .we_i   (lb_we_q),
      .waddr_i(lb_waddr_q),
      .wdata_i(lb_wdata_q),
      .re_i   (1'b1),
      .raddr_i(lb_raddr),
      .rdata_o(lb_rdata)
`ifdef FORMAL
`ifdef BS_FORMAL_FRONT_END
      ,
      .f_mem_o(f_lb_mem)
`endif
`endif
  );

  // lb_q has no reset: it reloads every clock and is read only with s1_valid_q (0 after a
  // reset), so no reset value is ever seen; without one the register can be the line buffer
  // DP16KD's own output register (scripts/ecp5_outreg.py, which refuses a register with a reset),
  // which takes the RAM's 4.26 ns clock-to-output off the fabric path.
  always @(posedge clk) lb_q <= lb_rdata;

  // the write's address and data need no reset: the RAM takes them only with lb_we_q (0 after a
  // reset); they load in every clock, so no enable reaches them either
  always @(posedge clk) begin
    lb_waddr_q <= s1_col_q;
    lb_wdata_q <= {sum_sy, sum_sx, sum_m00};
  end

  always @(posedge clk) begin
    if (!rst_n) begin
      s1_valid_q         <= 1'b0;
      lb_we_q            <= 1'b0;
      next_col_q         <= {COL_WIDTH{1'b0}};
      s1_m00_q           <= {B_M00_W{1'b0}};
      s1_sx_q            <= {B_SX_W{1'b0}};
      s1_sy_q            <= {B_SY_W{1'b0}};
      s1_line_q          <= 2'd0;
      s1_col_q           <= {COL_WIDTH{1'b0}};
      s1_eof_q           <= 1'b0;
      s1_sof_q           <= 1'b0;
      s1_abort_q         <= 1'b0;
      s1_frame_index_q   <= {`BS_FRAME_INDEX_BITS{1'b0}};
      s1_frame_width_q   <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      s1_frame_height_q  <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      s1_frame_theta_b_q <= {`BS_THETA_B_BITS{1'b0}};
      s1_frame_theta_l_q <= {`BS_THETA_L_BITS{1'b0}};
      sof_o              <= 1'b0;
      frame_index_o      <= {`BS_FRAME_INDEX_BITS{1'b0}};
      frame_width_o      <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      frame_height_o     <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      frame_theta_b_o    <= {`BS_THETA_B_BITS{1'b0}};
      frame_theta_l_o    <= {`BS_THETA_L_BITS{1'b0}};
      cell_valid_o       <= 1'b0;
      cell_m00_o         <= {`BS_CELL_M00_BITS{1'b0}};
      cell_sx_o          <= {`BS_CELL_SX_BITS{1'b0}};
      cell_sy_o          <= {`BS_CELL_SY_BITS{1'b0}};
      cell_eof_o         <= 1'b0;
      abort_o            <= 1'b0;
    end else begin
      s1_valid_q <= in_valid;
      lb_we_q    <= lb_we;
      if (in_valid) next_col_q <= beat_next_col;
      s1_m00_q   <= b_m00;
      s1_sx_q    <= b_sx;
      s1_sy_q    <= b_sy;
      s1_line_q  <= beat_line_i;
      s1_col_q   <= beat_col_i;
      s1_eof_q   <= beat_eof_i;
      s1_sof_q   <= rec_sof_i;
      s1_abort_q <= rec_abort_i;
      if (rec_sof_i) begin
        s1_frame_index_q   <= frame_index_i;
        s1_frame_width_q   <= frame_width_i;
        s1_frame_height_q  <= frame_height_i;
        s1_frame_theta_b_q <= frame_theta_b_i;
        s1_frame_theta_l_q <= frame_theta_l_i;
      end
      sof_o   <= s1_sof_q;
      abort_o <= s1_abort_q;
      if (s1_sof_q) begin
        frame_index_o   <= s1_frame_index_q;
        frame_width_o   <= s1_frame_width_q;
        frame_height_o  <= s1_frame_height_q;
        frame_theta_b_o <= s1_frame_theta_b_q;
        frame_theta_l_o <= s1_frame_theta_l_q;
      end
      cell_valid_o <= s1_valid_q & (s1_line_q == 2'd3);
      cell_eof_o   <= s1_valid_q & (s1_line_q == 2'd3) & s1_eof_q;
      if (s1_valid_q && s1_line_q == 2'd3) begin
        cell_m00_o <= sum_m00;
        cell_sx_o  <= sum_sx;
        cell_sy_o  <= sum_sy;
      end
    end
  end

`ifdef FORMAL
  // The labeler interface rules of docs/architecture.md 2.1, on this module's outputs
  // (testbenches/formal/run.sh cell_accumulator proves them with the real bs_frame_sync and
  // bs_binarize in front, docs/results/verification.md "Formal checks"): sof never with a cell,
  // abort never with a cell, eof only on a cell; cells only inside a frame (between sof and its
  // eof or abort), in raster order of cells, the frame's last cell (and only it) with eof;
  // the cell sums within their documented ranges.
  reg f_past_valid = 1'b0;
  always @(posedge clk) f_past_valid <= 1'b1;
  always @(*) if (!f_past_valid) assume (!rst_n);
  // the rules themselves: testbenches/formal/bs_formal_cell_stream.v, shared with bs_labeler
  wire f_stream_ok;
  bs_formal_cell_stream u_f_stream (
      .clk           (clk),
      .rst_n         (rst_n),
      .sof_i         (sof_o),
      .abort_i       (abort_o),
      .cell_valid_i  (cell_valid_o),
      .cell_eof_i    (cell_eof_o),
      .cell_m00_i    (cell_m00_o),
      .cell_sx_i     (cell_sx_o),
      .cell_sy_i     (cell_sy_o),
      .frame_width_i (frame_width_o),
      .frame_height_i(frame_height_o),
      .ok_o          (f_stream_ok),
      .in_frame_o    (f_c_in),
      .next_cx_o     (f_c_cx),
      .next_cy_o     (f_c_cy),
      .cells_per_row_o(f_c_w4),
      .cell_rows_o   (f_c_h4)
  );
  // The registered write (lb_*_q): the read in lb_q that a stage-1 beat of lines 1..3 adds is
  // of its column and missed no write to it. f_rd_*: the read issued in the clock before, its
  // address and whether a write to it was pending then (the registered one, which lands at the
  // read's edge and so is not seen, or stage 1's, a clock later); f_lb_*: the read in lb_q, and
  // whether it also missed the write of the stage-1 beat of the clock after the read (which
  // lands before the beat's own and would be overwritten).
  reg [COL_WIDTH-1:0] f_rd_addr_q = 0, f_lb_addr_q = 0;
  reg f_rd_miss_q = 1'b0, f_lb_miss_q = 1'b0;
  always @(posedge clk) begin
    f_rd_addr_q <= lb_raddr;
    f_rd_miss_q <= (lb_we_q && lb_waddr_q == lb_raddr) || (lb_we && s1_col_q == lb_raddr);
    f_lb_addr_q <= f_rd_addr_q;
    f_lb_miss_q <= f_rd_miss_q || (lb_we && s1_col_q == f_rd_addr_q);
  end
  always @(posedge clk) begin
    if (f_past_valid && s1_valid_q && s1_line_q != 2'd0)
      assert (f_lb_addr_q == s1_col_q && !f_lb_miss_q);
  end
  localparam integer F_S = `BS_IMAGE_SIZE_BITS;
  wire f_c_in;  // the cell stream's tracker: in a frame, next cell, cells per row, cell rows
  wire [F_S-1:0] f_c_cx, f_c_cy, f_c_w4, f_c_h4;
`ifdef BS_FORMAL_FRONT_END
  // k-induction invariants of the front-end proof (run.sh cell_accumulator_proof defines
  // BS_FORMAL_FRONT_END). The stream position is tracked at this module's input (f_a_*: the
  // position of the next records-mode beat, as bs_frame_sync counts it) and tied, through the
  // two stages in flight (s1_*, then the output registers), to the cell stream tracker above;
  // bs_formal_front_end.v ties f_a_* through bs_binarize to bs_frame_sync's tracker.
  // f_a_*: advanced by every records-mode beat taken (in_valid, as the pipeline does), the
  // frame's events in the order the pipeline applies them (abort, sof, beat). It keeps counting
  // through the frame's last beat (line becomes the height), as the cell tracker keeps counting
  // cells.
  reg f_a_in = 1'b0;
  reg [F_S-1:0] f_a_line = 0, f_a_col = 0, f_a_w4 = 0, f_a_h = 0;
  wire [F_S-1:0] f_b_line = rec_sof_i ? {F_S{1'b0}} : f_a_line;  // the beat's own position
  wire [F_S-1:0] f_b_col = rec_sof_i ? {F_S{1'b0}} : f_a_col;
  wire [F_S-1:0] f_b_w4 = rec_sof_i ? (frame_width_i >> 2) : f_a_w4;
  wire [F_S-1:0] f_b_h = rec_sof_i ? frame_height_i : f_a_h;
  wire f_b_in = rec_sof_i | (f_a_in & ~rec_abort_i);  // a records frame is in progress for it
  wire f_b_end = (f_b_col == f_b_w4 - 1'b1);
  always @(posedge clk) begin
    if (!rst_n) begin
      f_a_in <= 1'b0;
      f_a_line <= 0;
      f_a_col <= 0;
    end else begin
      f_a_in <= f_b_in & ~(in_valid & beat_eof_i);
      f_a_w4 <= f_b_w4;
      f_a_h <= f_b_h;
      f_a_line <= f_b_line;
      f_a_col <= f_b_col;
      if (in_valid) begin
        f_a_col <= f_b_end ? {F_S{1'b0}} : f_b_col + 1'b1;
        if (f_b_end) f_a_line <= f_b_line + 1'b1;
      end
    end
  end
  assign f_in_frame_o = f_a_in;
  assign f_line_o = f_a_line;
  assign f_col_o = f_a_col;
  assign f_w4_o = f_a_w4;
  assign f_h_o = f_a_h;

  // the cell tracker advanced by one stage's events (the labeler's view of a stage: sof, abort,
  // a cell, its eof), in the cell tracker's own order
  localparam integer F_CP = 1 + 4 * F_S;  // {in, cx, cy, w4, h4}
  function [F_CP-1:0] f_cells_after;
    input [F_CP-1:0] pos;
    input sof, abort, cell, eof;
    input [F_S-1:0] width, height;
    reg in;
    reg [F_S-1:0] cx, cy, w4, h4;
    begin
      {in, cx, cy, w4, h4} = pos;
      if (cell) begin
        if (eof) in = 1'b0;
        if (cx == w4 - 1'b1) begin
          cx = 0;
          cy = cy + 1'b1;
        end else cx = cx + 1'b1;
      end
      if (abort) in = 1'b0;
      if (sof) begin
        in = 1'b1;
        cx = 0;
        cy = 0;
        w4 = width >> 2;
        h4 = height >> 2;
      end
      f_cells_after = {in, cx, cy, w4, h4};
    end
  endfunction
  // after the output registers' events, then after stage 1's: the cells of every beat up to
  // the latest one taken, which is what f_a_* has counted
  wire [F_CP-1:0] f_after_out = f_cells_after({f_c_in, f_c_cx, f_c_cy, f_c_w4, f_c_h4}, sof_o,
      abort_o, cell_valid_o, cell_eof_o, frame_width_o, frame_height_o);
  wire [F_CP-1:0] f_after_s1 = f_cells_after(f_after_out, s1_sof_q, s1_abort_q,
      s1_valid_q & (s1_line_q == 2'd3), s1_eof_q, s1_frame_width_q, s1_frame_height_q);
  wire f_e_in;
  wire [F_S-1:0] f_e_cx, f_e_cy, f_e_w4, f_e_h4;
  assign {f_e_in, f_e_cx, f_e_cy, f_e_w4, f_e_h4} = f_after_s1;
  // beats of lines 0..2 of a cell row complete no cell: the next cell is the row's first until
  // line 3, where it is the next beat's column
  wire [F_S-1:0] f_a_cx = (f_a_line[1:0] == 2'd3) ? f_a_col : {F_S{1'b0}};
  wire [F_S-1:0] f_s1_w4_m1 = f_a_w4 - 1'b1;
  wire f_s1_end = ({{(F_S - COL_WIDTH) {1'b0}}, s1_col_q} == f_s1_w4_m1);

  // line buffer: a word holds the sums of the lines of the current cell row already written to
  // its column. Writes go in raster order, so with (L, c) the position of the next write (the
  // stage-1 beat, or else the next beat to be taken) a column before c holds lines 0..L, one
  // from c on lines 0..L-1; line 3 writes nothing. On line 0 the columns from c on are not
  // bounded: they hold an earlier row's (or an aborted frame's) sums, or whatever stage 1
  // wrote during a reset (the RAM is not reset), and line 0 never reads them.
  // The next write is the registered one (lb_we_q) if pending: f_pw_line_q is its line.
  reg [1:0] f_pw_line_q = 2'd0;
  always @(posedge clk) f_pw_line_q <= s1_line_q;
  wire [1:0] f_w_line = lb_we_q ? f_pw_line_q : s1_valid_q ? s1_line_q : f_a_line[1:0];
  wire [F_S-1:0] f_w_col = lb_we_q ? {{(F_S - COL_WIDTH) {1'b0}}, lb_waddr_q} :
      s1_valid_q ? {{(F_S - COL_WIDTH) {1'b0}}, s1_col_q} : f_a_col;
  // the pending write's beat is the one before the stage-1 beat, or before the next beat to be
  // taken (a bubble in stage 1), unless a frame started between them (s1_sof_q: its first line
  // reads nothing)
  wire [F_S-1:0] f_pw_col = {{(F_S - COL_WIDTH) {1'b0}}, lb_waddr_q};
  wire f_pw_end = (f_pw_col == f_a_w4 - 1'b1);
  wire [F_S-1:0] f_pw_next_col = f_pw_end ? {F_S{1'b0}} : f_pw_col + 1'b1;
  wire [1:0] f_pw_next_line = f_pw_end ? f_pw_line_q + 2'd1 : f_pw_line_q;
  function f_sums_within;  // at most k lines' worth: m00 <= 4k, sx <= 6k, sy <= 4 (0 + .. + k-1)
    input [LB_W-1:0] w;
    input [2:0] k;
    begin
      f_sums_within = (w[0+:`BS_CELL_M00_BITS] <= 4 * k) &&
          (w[LB_SX_LSB+:`BS_CELL_SX_BITS] <= 6 * k) &&
          (w[LB_SY_LSB+:`BS_CELL_SY_BITS] <= 2 * k * (k - 1));
    end
  endfunction
  function [2:0] f_lines_in;  // lines of the current cell row in column j's word
    input [F_S-1:0] j;
    begin
      if (f_w_line == 2'd3) f_lines_in = 3'd3;
      else if (j < f_w_col) f_lines_in = {1'b0, f_w_line} + 3'd1;
      else f_lines_in = {1'b0, f_w_line};
    end
  endfunction
  // f_sh_q: the line buffer as an unregistered write would leave it (written by stage 1, in
  // the clock of the beat's sums; not during a reset, when lb_we_q drops the write): the word a
  // stage-1 beat of lines 1..3 adds (lb_q, read through the RAM and its registered write) is
  // exactly that column's word there. (In the proof only: in the 22-clock bounded check it made
  // z3 about six times slower.)
  reg [LB_W*(1<<COL_WIDTH)-1:0] f_sh_q = 0;
  always @(posedge clk)
    if (lb_we && rst_n) f_sh_q[s1_col_q*LB_W+:LB_W] <= {sum_sy, sum_sx, sum_m00};
  always @(posedge clk)
    if (f_past_valid && s1_valid_q && s1_line_q != 2'd0)
      assert (lb_q == f_sh_q[s1_col_q*LB_W+:LB_W]);
  integer f_j;
  always @(*) begin
    if (f_past_valid) begin
      for (f_j = 0; f_j < (1 << COL_WIDTH); f_j = f_j + 1) begin
        if (f_w_line != 2'd0 || f_j < f_w_col) begin
          assert (f_sums_within(f_lb_mem[f_j*LB_W+:LB_W], f_lines_in(f_j)));
          // a word of the current cell row is the unregistered write's (f_sh_q), but for the
          // pending write (the others may differ: what stage 1 wrote during a reset)
          assert (f_sh_q[f_j*LB_W+:LB_W] == ((lb_we_q && lb_waddr_q == f_j) ? lb_wdata_q :
                                             f_lb_mem[f_j*LB_W+:LB_W]));
        end
      end
    end
  end

  always @(posedge clk) begin
    if (f_past_valid) begin
      // the cell tracker, advanced by the two stages in flight, is where f_a_* counted to
      assert (f_e_in == f_a_in);
      if (f_a_in) begin
        assert (f_e_cx == f_a_cx && f_e_cy == (f_a_line >> 2));
        assert (f_e_w4 == f_a_w4 && f_e_h4 == (f_a_h >> 2));
        assert (f_a_col < f_a_w4 && f_a_line < f_a_h);
        // the frame size is a legal one (bs_frame_sync latched it from the checked
        // configuration): whole cells, so a frame's last beat is on line 3 of a cell row
        assert (f_a_h[1:0] == 2'd0 && f_a_h >= BS_MIN_HEIGHT && f_a_w4 >= BS_MIN_WIDTH / 4 &&
                f_a_w4 <= (1 << COL_WIDTH));
      end
      // the stage-1 beat is the one just counted: f_a_* is the position after it
      if (s1_valid_q) begin
        assert (f_a_col == (f_s1_end ? {F_S{1'b0}} : {{(F_S - COL_WIDTH) {1'b0}}, s1_col_q} + 1'b1));
        assert (f_a_line[1:0] == (f_s1_end ? s1_line_q + 2'd1 : s1_line_q));
        assert (s1_eof_q == (f_s1_end && f_a_line == f_a_h));
        assert (f_a_in == !s1_eof_q);
      end
      // the registered write (a line 0..2 beat's) and where its beat is
      if (lb_we_q) assert (f_pw_line_q != 2'd3);
      if (lb_we_q && !s1_sof_q) begin
        assert (f_pw_col < f_a_w4);
        if (s1_valid_q)
          assert ({{(F_S - COL_WIDTH) {1'b0}}, s1_col_q} == f_pw_next_col &&
                  s1_line_q == f_pw_next_line);
        else assert (f_a_col == f_pw_next_col && f_a_line[1:0] == f_pw_next_line);
      end
      // the prefetch address is the next beat's column (except before a frame's first beat,
      // which is on line 0 and reads nothing)
      if (f_a_line != 0 || f_a_col != 0) assert ({{(F_S - COL_WIDTH) {1'b0}}, next_col_q} == f_a_col);
      // the registered read data holds the stage-1 beat's column: lines 0..line-1
      if (s1_valid_q && s1_line_q != 2'd0) assert (f_sums_within(lb_q, {1'b0, s1_line_q}));
      // the input beats follow the tracker (bs_frame_sync's tags, one clock later in
      // bs_binarize): a records-mode beat exactly inside a records frame, at the tracked column
      // and line, last column and end of frame where the tracker says
      if (rst_n && beat_valid_i) begin
        assert ((beat_mode_i == BS_MODE_RECORDS) == f_b_in);
        if (f_b_in) begin
          assert (beat_col_i == f_b_col[COL_WIDTH-1:0] && beat_line_i == f_b_line[1:0]);
          assert (beat_last_col_i == f_b_end && beat_eof_i == (f_b_end && f_b_line == f_b_h - 1'b1));
        end
      end
      if (rst_n && rec_abort_i) assert (f_a_in);
    end
  end
`endif
  always @(posedge clk) begin
    if (f_past_valid && rst_n) begin
      assert (f_stream_ok);
      cover (cell_eof_o);  // reachability: a frame's last cell
    end
  end
`endif

endmodule

`default_nettype wire
