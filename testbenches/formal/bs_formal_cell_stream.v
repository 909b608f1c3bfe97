// bs_formal_cell_stream: the cell-stream rules between bs_cell_accumulator and bs_labeler
// (docs/architecture.md 2.1), for formal checks only. One description of the interface, used
// from both of its sides, as ZipCPU's faxil_* are: bs_cell_accumulator asserts `ok_o` on its
// outputs, bs_labeler assumes it on its inputs when checked alone and asserts it inside
// blinkspot_top. It tracks the frame (from sof to its eof cell or abort) and the raster position
// of the next cell; `ok_o` is: sof never with a cell, abort never with a cell, eof only on a
// cell, abort only inside a frame, cells only inside a frame and within its cell rows, the
// frame's last cell and only it with eof, the cell sums within their ranges (m00 <= 16, sx and
// sy <= 24). The frame size at sof is the caller's to constrain.
// Read by testbenches/formal/run.sh for the checks whose designs contain either module.
`default_nettype none
`include "bs_widths.vh"

module bs_formal_cell_stream (
    input  wire                            clk,
    input  wire                            rst_n,
    input  wire                            sof_i,
    input  wire                            abort_i,
    input  wire                            cell_valid_i,
    input  wire                            cell_eof_i,
    input  wire [ `BS_CELL_M00_BITS-1:0]   cell_m00_i,
    input  wire [  `BS_CELL_SX_BITS-1:0]   cell_sx_i,
    input  wire [  `BS_CELL_SY_BITS-1:0]   cell_sy_i,
    input  wire [`BS_IMAGE_SIZE_BITS-1:0]  frame_width_i,
    input  wire [`BS_IMAGE_SIZE_BITS-1:0]  frame_height_i,
    output wire                            ok_o,
    // the tracker's state, for invariants that tie it to the cell producer's pipeline
    // (bs_cell_accumulator's k-induction in the front-end check)
    output wire                            in_frame_o,
    output wire [`BS_IMAGE_SIZE_BITS-1:0]  next_cx_o,
    output wire [`BS_IMAGE_SIZE_BITS-1:0]  next_cy_o,
    output wire [`BS_IMAGE_SIZE_BITS-1:0]  cells_per_row_o,
    output wire [`BS_IMAGE_SIZE_BITS-1:0]  cell_rows_o
);
  localparam integer SIZE_W = `BS_IMAGE_SIZE_BITS;
  localparam [`BS_CELL_M00_BITS-1:0] MAX_CELL_M00 = 16;  // pixels of a 4 x 4 cell
  // 0 + 1 + 2 + 3 per line or column, four times
  localparam [`BS_CELL_SX_BITS-1:0] MAX_CELL_SX = 24;
  localparam [`BS_CELL_SY_BITS-1:0] MAX_CELL_SY = 24;
  reg in_frame_q = 1'b0;  // between sof and its eof cell or abort
  reg [SIZE_W-1:0] cx_q = 0, cy_q = 0;  // cell column and row of the next cell
  reg [SIZE_W-1:0] w4_q = 0, h4_q = 0;  // cells per row, cell rows
  wire row_end = (cx_q == w4_q - 1'b1);
  assign in_frame_o = in_frame_q;
  assign next_cx_o = cx_q;
  assign next_cy_o = cy_q;
  assign cells_per_row_o = w4_q;
  assign cell_rows_o = h4_q;
  always @(posedge clk) begin
    if (!rst_n) in_frame_q <= 1'b0;
    else begin
      if (cell_valid_i) begin
        cx_q <= row_end ? 0 : cx_q + 1'b1;
        if (row_end) cy_q <= cy_q + 1'b1;
        if (cell_eof_i) in_frame_q <= 1'b0;
      end
      if (abort_i) in_frame_q <= 1'b0;
      if (sof_i) begin
        in_frame_q <= 1'b1;
        cx_q <= 0;
        cy_q <= 0;
        w4_q <= frame_width_i >> 2;
        h4_q <= frame_height_i >> 2;
      end
    end
  end
  assign ok_o = !(sof_i && cell_valid_i) && !(abort_i && cell_valid_i) &&
      (!cell_eof_i || cell_valid_i) && (!abort_i || in_frame_q) &&
      (!cell_valid_i || (in_frame_q && cy_q < h4_q && cell_eof_i == (row_end && cy_q == h4_q - 1'b1) &&
                         cell_m00_i <= MAX_CELL_M00 && cell_sx_i <= MAX_CELL_SX &&
                         cell_sy_i <= MAX_CELL_SY));
endmodule

`default_nettype wire
