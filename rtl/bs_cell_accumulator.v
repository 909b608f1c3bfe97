// bs_cell_accumulator: per-cell sums (m00, sx, sy) of 4 x 4-pixel cells (seed Eq. 4.7) over the
// 4 lines of a cell row, in a line buffer of MAX_WIDTH/4 partial sums (one bs_sdp_ram word per
// cell column). Line 0 of a cell row writes the beat's sums, lines 1 and 2 read-modify-write,
// line 3 reads and emits the completed cell to the labeler (docs/architecture.md 2.1).
//
// Pipeline: stage 0 (the beat from bs_binarize) computes the beat's sums; stage 1 (s1_*) adds
// the partial sums read from the line buffer and writes back or emits. For timing the read is
// issued one clock ahead, for the column the next beat will have (the column after the latest
// beat's: beats arrive in raster order within a frame), and its data is registered (lb_q)
// before the add, so that no path runs from the block RAM's output through the adders back into
// it. A column is read again only a whole line (>= 4 beats) after it was written, so the early
// read never misses a write. A frame's first beat may find a wrong prefetch (after an abort)
// but it is line 0, whose partial sums are not read.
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

  bs_sdp_ram #(
      .DATA_WIDTH(LB_W),
      .ADDR_WIDTH(COL_WIDTH)
  ) u_line_buffer (
      .clk    (clk),
      .we_i   (lb_we),
      .waddr_i(s1_col_q),
      .wdata_i({sum_sy, sum_sx, sum_m00}),
      .re_i   (1'b1),
      .raddr_i(lb_raddr),
      .rdata_o(lb_rdata)
  );

  always @(posedge clk) begin
    if (!rst_n) begin
      s1_valid_q         <= 1'b0;
      next_col_q         <= {COL_WIDTH{1'b0}};
      lb_q               <= {LB_W{1'b0}};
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
      if (in_valid) next_col_q <= beat_next_col;
      lb_q       <= lb_rdata;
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
      .ok_o          (f_stream_ok)
  );
  always @(posedge clk) begin
    if (f_past_valid && rst_n) begin
      assert (f_stream_ok);
      cover (cell_eof_o);  // reachability: a frame's last cell
    end
  end
`endif

endmodule

`default_nettype wire
