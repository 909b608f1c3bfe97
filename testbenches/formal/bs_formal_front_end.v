// bs_formal_front_end: the front end of blinkspot_top for formal checks only
// (testbenches/formal/run.sh cell_accumulator): bs_frame_sync -> bs_binarize ->
// bs_cell_accumulator, wired exactly as in rtl/blinkspot_top.v, with the video input and the
// configuration as free inputs. bs_cell_accumulator's FORMAL properties (the labeler interface
// of docs/architecture.md 2.1) are then checked on the beats the real frame_sync and binarize
// produce from any input stream, malformed ones included, instead of on assumed beats. With
// BS_FORMAL_FRONT_END (run.sh cell_accumulator_proof) the k-induction invariants that tie the
// three modules' trackers together, below.
`default_nettype none
`include "bs_widths.vh"

module bs_formal_front_end #(
    parameter integer COL_WIDTH = 2  // MAX_WIDTH = 4 << COL_WIDTH
) (
    input wire                           clk,
    input wire                           rst_n,
    input wire [                   31:0] s_tdata_i,
    input wire                           s_tvalid_i,
    input wire                           s_tuser_i,
    input wire                           s_tlast_i,
    input wire                           cfg_enable_i,
    input wire [      `BS_MODE_BITS-1:0] cfg_mode_i,
    input wire [`BS_IMAGE_SIZE_BITS-1:0] cfg_width_i,
    input wire [`BS_IMAGE_SIZE_BITS-1:0] cfg_height_i,
    input wire [   `BS_THETA_B_BITS-1:0] cfg_theta_b_i,
    input wire [   `BS_THETA_L_BITS-1:0] cfg_theta_l_i,
    input wire                           clear_i
);
  wire fs_valid, fs_first, fs_last_col, fs_eof, fs_rec_sof, fs_rec_abort, fs_img_abort;
  wire [31:0] fs_data;
  wire [1:0] fs_line;
  wire [COL_WIDTH-1:0] fs_col;
  wire [`BS_MODE_BITS-1:0] fs_mode;
  wire [`BS_FRAME_INDEX_BITS-1:0] fs_frame_index, fs_frame_count;
  wire [`BS_IMAGE_SIZE_BITS-1:0] fs_frame_width, fs_frame_height;
  wire [`BS_THETA_B_BITS-1:0] fs_frame_theta_b;
  wire [`BS_THETA_L_BITS-1:0] fs_frame_theta_l;
  wire fs_malformed, fs_in_frame, fs_active_enable;
`ifdef BS_FORMAL_FRONT_END
  wire [1:0] fs_f_state;  // bs_frame_sync's spec tracker (formal-only ports)
  wire fs_f_records, fs_f_pend, fs_f_pend_img;
  wire [`BS_IMAGE_SIZE_BITS-1:0] fs_f_line, fs_f_w4, fs_f_h;
  wire [COL_WIDTH:0] fs_f_col;
  wire ca_f_in;  // bs_cell_accumulator's input position tracker (formal-only ports)
  wire [`BS_IMAGE_SIZE_BITS-1:0] ca_f_line, ca_f_col, ca_f_w4, ca_f_h;
`endif

  wire bz_valid, bz_first, bz_last_col, bz_eof, bz_rec_sof, bz_rec_abort, bz_img_abort;
  wire [31:0] bz_data;
  wire [`BS_BEAT_MASK_BITS-1:0] bz_mask;
  wire [1:0] bz_line;
  wire [COL_WIDTH-1:0] bz_col;
  wire [`BS_MODE_BITS-1:0] bz_mode;
  wire [`BS_FRAME_INDEX_BITS-1:0] bz_frame_index;
  wire [`BS_IMAGE_SIZE_BITS-1:0] bz_frame_width, bz_frame_height;
  wire [`BS_THETA_B_BITS-1:0] bz_frame_theta_b;
  wire [`BS_THETA_L_BITS-1:0] bz_frame_theta_l;

  wire ca_sof, ca_cell_valid, ca_cell_eof, ca_abort;
  wire [`BS_FRAME_INDEX_BITS-1:0] ca_frame_index;
  wire [`BS_IMAGE_SIZE_BITS-1:0] ca_frame_width, ca_frame_height;
  wire [`BS_THETA_B_BITS-1:0] ca_frame_theta_b;
  wire [`BS_THETA_L_BITS-1:0] ca_frame_theta_l;
  wire [`BS_CELL_M00_BITS-1:0] ca_cell_m00;
  wire [`BS_CELL_SX_BITS-1:0] ca_cell_sx;
  wire [`BS_CELL_SY_BITS-1:0] ca_cell_sy;

  bs_frame_sync #(.COL_WIDTH(COL_WIDTH)) u_frame_sync (
      .clk(clk), .rst_n(rst_n), .s_tdata_i(s_tdata_i), .s_tvalid_i(s_tvalid_i),
      .s_tuser_i(s_tuser_i), .s_tlast_i(s_tlast_i), .cfg_enable_i(cfg_enable_i),
      .cfg_mode_i(cfg_mode_i), .cfg_width_i(cfg_width_i), .cfg_height_i(cfg_height_i),
      .cfg_theta_b_i(cfg_theta_b_i), .cfg_theta_l_i(cfg_theta_l_i), .clear_counters_i(clear_i),
      .beat_valid_o(fs_valid), .beat_data_o(fs_data), .beat_first_o(fs_first),
      .beat_last_col_o(fs_last_col), .beat_eof_o(fs_eof), .beat_line_o(fs_line),
      .beat_col_o(fs_col), .beat_mode_o(fs_mode), .rec_sof_o(fs_rec_sof),
      .rec_abort_o(fs_rec_abort), .img_abort_o(fs_img_abort), .frame_index_o(fs_frame_index),
      .frame_width_o(fs_frame_width), .frame_height_o(fs_frame_height),
      .frame_theta_b_o(fs_frame_theta_b), .frame_theta_l_o(fs_frame_theta_l),
      .frame_count_o(fs_frame_count), .malformed_o(fs_malformed), .in_frame_o(fs_in_frame),
      .active_enable_o(fs_active_enable)
`ifdef BS_FORMAL_FRONT_END
      , .f_state_o(fs_f_state), .f_records_o(fs_f_records), .f_pend_o(fs_f_pend),
      .f_pend_img_o(fs_f_pend_img), .f_line_o(fs_f_line), .f_col_o(fs_f_col),
      .f_w4_o(fs_f_w4), .f_h_o(fs_f_h)
`endif
      );

  bs_binarize #(.COL_WIDTH(COL_WIDTH)) u_binarize (
      .clk(clk), .rst_n(rst_n), .beat_valid_i(fs_valid), .beat_data_i(fs_data),
      .beat_first_i(fs_first), .beat_last_col_i(fs_last_col), .beat_eof_i(fs_eof),
      .beat_line_i(fs_line), .beat_col_i(fs_col), .beat_mode_i(fs_mode),
      .theta_b_i(fs_frame_theta_b), .rec_sof_i(fs_rec_sof), .rec_abort_i(fs_rec_abort),
      .img_abort_i(fs_img_abort), .frame_index_i(fs_frame_index),
      .frame_width_i(fs_frame_width), .frame_height_i(fs_frame_height),
      .frame_theta_l_i(fs_frame_theta_l), .beat_valid_o(bz_valid), .beat_data_o(bz_data),
      .beat_mask_o(bz_mask), .beat_first_o(bz_first), .beat_last_col_o(bz_last_col),
      .beat_eof_o(bz_eof), .beat_line_o(bz_line), .beat_col_o(bz_col), .beat_mode_o(bz_mode),
      .rec_sof_o(bz_rec_sof), .rec_abort_o(bz_rec_abort), .img_abort_o(bz_img_abort),
      .frame_index_o(bz_frame_index), .frame_width_o(bz_frame_width),
      .frame_height_o(bz_frame_height), .frame_theta_b_o(bz_frame_theta_b),
      .frame_theta_l_o(bz_frame_theta_l));

  bs_cell_accumulator #(.COL_WIDTH(COL_WIDTH)) u_cell_accumulator (
      .clk(clk), .rst_n(rst_n), .beat_valid_i(bz_valid), .beat_mask_i(bz_mask),
      .beat_eof_i(bz_eof), .beat_line_i(bz_line), .beat_col_i(bz_col),
      .beat_last_col_i(bz_last_col), .beat_mode_i(bz_mode), .rec_sof_i(bz_rec_sof),
      .rec_abort_i(bz_rec_abort), .frame_index_i(bz_frame_index),
      .frame_width_i(bz_frame_width), .frame_height_i(bz_frame_height),
      .frame_theta_b_i(bz_frame_theta_b), .frame_theta_l_i(bz_frame_theta_l), .sof_o(ca_sof),
      .frame_index_o(ca_frame_index), .frame_width_o(ca_frame_width),
      .frame_height_o(ca_frame_height), .frame_theta_b_o(ca_frame_theta_b),
      .frame_theta_l_o(ca_frame_theta_l), .cell_valid_o(ca_cell_valid),
      .cell_m00_o(ca_cell_m00), .cell_sx_o(ca_cell_sx), .cell_sy_o(ca_cell_sy),
      .cell_eof_o(ca_cell_eof), .abort_o(ca_abort)
`ifdef BS_FORMAL_FRONT_END
      , .f_in_frame_o(ca_f_in), .f_line_o(ca_f_line), .f_col_o(ca_f_col), .f_w4_o(ca_f_w4),
      .f_h_o(ca_f_h)
`endif
      );

`ifdef BS_FORMAL_FRONT_END

  // k-induction invariants across the pipeline (run.sh cell_accumulator, with
  // BS_FORMAL_FRONT_END: the trackers come out of the modules on formal-only ports).
  // bs_cell_accumulator tracks the position of its input stream (ca_f_*: in a records frame,
  // the line and column of the next records-mode beat, the frame's beats per line and lines),
  // and ties it to its own pipeline and to the cell stream's tracker. Here that position,
  // advanced by the events of the two stages in front of it (bs_binarize's output registers,
  // then bs_frame_sync's), must be bs_frame_sync's spec tracker (fs_f_*: the next input
  // beat's position), and every beat in those stages must carry the tags the position gives:
  // the cell accumulator's frame tracker is bs_frame_sync's state three stages later.
  localparam integer S = `BS_IMAGE_SIZE_BITS;
  localparam integer P = 1 + 4 * S;  // a position: {in a records frame, line, column, w4, h}
  function [P-1:0] after;  // the position after one stage's events (abort, sof, beat)
    input [P-1:0] pos;
    input sof, abort, beat, eof;
    input [S-1:0] width, height;
    reg in;
    reg [S-1:0] line, col, w4, h;
    begin
      {in, line, col, w4, h} = pos;
      if (abort) in = 1'b0;
      if (sof) begin
        in = 1'b1;
        line = 0;
        col = 0;
        w4 = width >> 2;
        h = height;
      end
      if (beat) begin
        if (eof) in = 1'b0;
        if (col == w4 - 1'b1) begin
          col = 0;
          line = line + 1'b1;
        end else col = col + 1'b1;
      end
      after = {in, line, col, w4, h};
    end
  endfunction
  function tags_ok;  // a stage's beat carries the tags of the position before it
    input [P-1:0] pos;  // the position before the stage
    input sof, abort, valid, records, first, last_col, eof;
    input [1:0] line_tag;
    input [COL_WIDTH-1:0] col_tag;
    input [S-1:0] width, height;
    reg in;
    reg [S-1:0] line, col, w4, h;
    begin
      {in, line, col, w4, h} = pos;
      in = sof | (in & ~abort);
      if (sof) begin
        line = 0;
        col = 0;
        w4 = width >> 2;
        h = height;
      end
      tags_ok = !valid || (records == in && (!in ||
          (col_tag == col[COL_WIDTH-1:0] && line_tag == line[1:0] && first == sof &&
           last_col == (col == w4 - 1'b1) && eof == (last_col && line == h - 1'b1))));
    end
  endfunction
  wire [P-1:0] pos_ca = {ca_f_in, ca_f_line, ca_f_col, ca_f_w4, ca_f_h};
  wire bz_records = (bz_mode == 2'd0), fs_records = (fs_mode == 2'd0);  // BS_MODE_RECORDS
  wire [P-1:0] pos_bz = after(pos_ca, bz_rec_sof, bz_rec_abort, bz_valid & bz_records, bz_eof,
      bz_frame_width, bz_frame_height);
  wire [P-1:0] pos_fs = after(pos_bz, fs_rec_sof, fs_rec_abort, fs_valid & fs_records, fs_eof,
      fs_frame_width, fs_frame_height);
  wire p_in;
  wire [S-1:0] p_line, p_col, p_w4, p_h;
  assign {p_in, p_line, p_col, p_w4, p_h} = pos_fs;
  // bs_frame_sync's tracker: a records frame is in progress (or its start of frame was just
  // sent with tlast, its abort follows in the next clock)
  wire fs_in_records = (fs_f_state == 2'd1 && fs_f_records) || (fs_f_pend && !fs_f_pend_img);
  // (no f_past_valid here: every register involved is reset, and the modules assume a reset
  // in the first clock; a guard of this module's own would be free in the induction step)
  always @(posedge clk) begin
    if (rst_n) begin
      assert (p_in == fs_in_records);
      if (fs_f_state == 2'd1 && fs_f_records) begin
        assert (p_line == fs_f_line && p_col == fs_f_col && p_w4 == fs_f_w4 && p_h == fs_f_h);
        // the latched height is legal (bs_frame_sync takes it from the checked configuration)
        assert (fs_f_h[1:0] == 2'b00 && fs_f_h >= 4);
      end
      assert (tags_ok(pos_ca, bz_rec_sof, bz_rec_abort, bz_valid, bz_records, bz_first,
                      bz_last_col, bz_eof, bz_line, bz_col, bz_frame_width, bz_frame_height));
      assert (tags_ok(pos_bz, fs_rec_sof, fs_rec_abort, fs_valid, fs_records, fs_first,
                      fs_last_col, fs_eof, fs_line, fs_col, fs_frame_width, fs_frame_height));
      if (bz_rec_abort) assert (ca_f_in);
      if (fs_rec_abort) assert (pos_bz[P-1]);
    end
  end
`endif
endmodule

`default_nettype wire
