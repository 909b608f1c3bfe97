// bs_binarize: the 4 comparisons I > theta_B of one beat per clock (seed Eq. 4.6), registered.
//
// Why the beat's tags and the frame events pass through here: every consumer after this stage
// (cell accumulator, data selector) sees each beat, its position and the frame events (start,
// abort) in the same clock relation as bs_frame_sync produced them, one clock later. The frame
// descriptor travels with sof so that an early start of frame cannot change it under a start
// that is still in flight.
//
// C++ twin: blinkspot::model::bs_binarize.
`default_nettype none
`include "bs_widths.vh"

module bs_binarize #(
    parameter integer COL_WIDTH = 7  // bits of a beat's column (cell x) index
) (
    input  wire                            clk,
    input  wire                            rst_n,
    // beat from bs_frame_sync
    input  wire                            beat_valid_i,
    input  wire [                    31:0] beat_data_i,
    input  wire                            beat_first_i,
    input  wire                            beat_last_col_i,
    input  wire                            beat_eof_i,
    input  wire [                     1:0] beat_line_i,
    input  wire [           COL_WIDTH-1:0] beat_col_i,
    input  wire [       `BS_MODE_BITS-1:0] beat_mode_i,
    // the frame's theta_B (bs_frame_sync register)
    input  wire [    `BS_THETA_B_BITS-1:0] theta_b_i,
    // frame events from bs_frame_sync
    input  wire                            rec_sof_i,
    input  wire                            rec_abort_i,
    input  wire                            img_abort_i,
    input  wire [`BS_FRAME_INDEX_BITS-1:0] frame_index_i,
    input  wire [ `BS_IMAGE_SIZE_BITS-1:0] frame_width_i,
    input  wire [ `BS_IMAGE_SIZE_BITS-1:0] frame_height_i,
    input  wire [    `BS_THETA_L_BITS-1:0] frame_theta_l_i,
    // the same, one clock later, with the set-pixel mask
    output reg                             beat_valid_o,
    output reg  [                    31:0] beat_data_o,
    // bit i: pixel i (tdata[8i+7:8i]) > theta_B
    output reg  [  `BS_BEAT_MASK_BITS-1:0] beat_mask_o,
    output reg                             beat_first_o,
    output reg                             beat_last_col_o,
    output reg                             beat_eof_o,
    output reg  [                     1:0] beat_line_o,
    output reg  [           COL_WIDTH-1:0] beat_col_o,
    output reg  [       `BS_MODE_BITS-1:0] beat_mode_o,
    output reg                             rec_sof_o,
    output reg                             rec_abort_o,
    output reg                             img_abort_o,
    output reg  [`BS_FRAME_INDEX_BITS-1:0] frame_index_o,
    output reg  [ `BS_IMAGE_SIZE_BITS-1:0] frame_width_o,
    output reg  [ `BS_IMAGE_SIZE_BITS-1:0] frame_height_o,
    output reg  [    `BS_THETA_B_BITS-1:0] frame_theta_b_o,
    output reg  [    `BS_THETA_L_BITS-1:0] frame_theta_l_o
);
  // verilator lint_off UNUSEDPARAM
`include "bs_defs.vh"
  // verilator lint_on UNUSEDPARAM

  initial begin
    if (COL_WIDTH < 2) begin
      $display("bs_binarize: COL_WIDTH must be at least 2");
      $finish;
    end
  end

  reg [`BS_BEAT_MASK_BITS-1:0] mask_d;
  integer i;
  always @* begin
    for (i = 0; i < BS_PIXELS_PER_BEAT; i = i + 1) mask_d[i] =
        beat_data_i[`BS_PIXEL_BITS*i+:`BS_PIXEL_BITS] > theta_b_i;
  end

  always @(posedge clk) begin
    if (!rst_n) begin
      beat_valid_o    <= 1'b0;
      beat_data_o     <= 32'd0;
      beat_mask_o     <= {`BS_BEAT_MASK_BITS{1'b0}};
      beat_first_o    <= 1'b0;
      beat_last_col_o <= 1'b0;
      beat_eof_o      <= 1'b0;
      beat_line_o     <= 2'd0;
      beat_col_o      <= {COL_WIDTH{1'b0}};
      beat_mode_o     <= BS_MODE_RECORDS;
      rec_sof_o       <= 1'b0;
      rec_abort_o     <= 1'b0;
      img_abort_o     <= 1'b0;
      frame_index_o   <= {`BS_FRAME_INDEX_BITS{1'b0}};
      frame_width_o   <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      frame_height_o  <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      frame_theta_b_o <= {`BS_THETA_B_BITS{1'b0}};
      frame_theta_l_o <= {`BS_THETA_L_BITS{1'b0}};
    end else begin
      beat_valid_o    <= beat_valid_i;
      beat_data_o     <= beat_data_i;
      beat_mask_o     <= mask_d;
      beat_first_o    <= beat_first_i;
      beat_last_col_o <= beat_last_col_i;
      beat_eof_o      <= beat_eof_i;
      beat_line_o     <= beat_line_i;
      beat_col_o      <= beat_col_i;
      beat_mode_o     <= beat_mode_i;
      rec_sof_o       <= rec_sof_i;
      rec_abort_o     <= rec_abort_i;
      img_abort_o     <= img_abort_i;
      if (rec_sof_i) begin
        frame_index_o   <= frame_index_i;
        frame_width_o   <= frame_width_i;
        frame_height_o  <= frame_height_i;
        frame_theta_b_o <= theta_b_i;
        frame_theta_l_o <= frame_theta_l_i;
      end
    end
  end

endmodule

`default_nettype wire
