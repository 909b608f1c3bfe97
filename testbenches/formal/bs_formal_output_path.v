// bs_formal_output_path: the output path of blinkspot_top for formal checks only
// (testbenches/formal/run.sh record_builder, record_builder_fifo8): bs_record_builder ->
// bs_data_selector -> output bs_fifo, wired exactly as in rtl/blinkspot_top.v, at the smallest
// legal FIFO depths (item FIFO 4; output FIFO 16, blinkspot_top's smallest, or 8, the record
// builder's smallest, FREE_WIDTH 4). The labeler's items (under the item contract that
// bs_record_builder's FORMAL block assumes with BS_RECORD_BUILDER_STANDALONE), the image beats,
// the labeler's busy flag and m_axis_tready are free inputs. Checked here: the record builder's
// and the selector's properties against each other (the selector's input contract is asserted,
// not assumed), bs_fifo's "no push into a full RAM" (asserted: the drop policy never overflows
// the output FIFO) and the AXI4-Stream master rule on m_axis below. With BS_FORMAL_OUTPUT_PATH
// (run.sh record_builder_proof, record_builder_fifo8_proof) the k-induction invariants across the
// modules too: the selector's record tracker against the record builder's format monitor here,
// the record builder's own in its FORMAL block.
`default_nettype none
`include "bs_widths.vh"

module bs_formal_output_path #(
    parameter integer OUT_FIFO_DEPTH  = 16,
    parameter integer ITEM_FIFO_DEPTH = 4
) (
    input  wire                              clk,
    input  wire                              rst_n,
    input  wire                              item_valid_i,
    input  wire [    `BS_ITEM_KIND_BITS-1:0] item_kind_i,
    input  wire [  `BS_FRAME_INDEX_BITS-1:0] item_frame_index_i,
    input  wire [   `BS_IMAGE_SIZE_BITS-1:0] item_width_i,
    input  wire [   `BS_IMAGE_SIZE_BITS-1:0] item_height_i,
    input  wire [      `BS_THETA_B_BITS-1:0] item_theta_b_i,
    input  wire [      `BS_THETA_L_BITS-1:0] item_theta_l_i,
    input  wire [          `BS_M00_BITS-1:0] item_m00_i,
    input  wire [          `BS_M10_BITS-1:0] item_m10_i,
    input  wire [          `BS_M01_BITS-1:0] item_m01_i,
    input  wire [   `BS_CELL_COORD_BITS-1:0] item_cell_x0_i,
    input  wire [   `BS_CELL_COORD_BITS-1:0] item_cell_y0_i,
    input  wire [   `BS_CELL_COORD_BITS-1:0] item_cell_x1_i,
    input  wire [   `BS_CELL_COORD_BITS-1:0] item_cell_y1_i,
    input  wire [`BS_TRAILER_FLAGS_BITS-1:0] item_flags_i,
    input  wire                              lab_busy_i,
    input  wire                              beat_valid_i,
    input  wire [                      31:0] beat_data_i,
    input  wire [    `BS_BEAT_MASK_BITS-1:0] beat_mask_i,
    input  wire                              beat_first_i,
    input  wire                              beat_last_col_i,
    input  wire                              beat_eof_i,
    input  wire [         `BS_MODE_BITS-1:0] beat_mode_i,
    input  wire                              img_abort_i,
    output wire [                      31:0] m_axis_tdata,
    output wire                              m_axis_tvalid,
    input  wire                              m_axis_tready,
    output wire                              m_axis_tlast,
    output wire                              m_axis_tuser
);
  localparam integer FREE_WIDTH = $clog2(OUT_FIFO_DEPTH) + 1;
  wire rb_valid, rb_last, rb_busy, rb_record_done;
  wire [31:0] rb_data;
  wire [1:0] rb_rec_drop, rb_region_drop;
  wire [`BS_TRAILER_FLAGS_BITS-1:0] rb_record_flags;
  wire ds_valid, ds_last, ds_user, ds_rec_ready, ds_hold, ds_img_drop;
  wire [31:0] ds_data;
  wire [FREE_WIDTH-1:0] of_free, of_count;
  wire [33:0] of_data;
  wire of_nonempty, of_room2;
`ifdef BS_FORMAL_OUTPUT_PATH
  wire ds_f_rec_open;  // the selector's record tracker (formal-only port)
  wire [2:0] rb_f_phase;  // the record builder's format monitor (formal-only port)
`endif

  bs_record_builder #(.ITEM_FIFO_DEPTH(ITEM_FIFO_DEPTH), .FREE_WIDTH(FREE_WIDTH)) u_record_builder (
      .clk(clk), .rst_n(rst_n), .item_valid_i(item_valid_i), .item_kind_i(item_kind_i),
      .item_frame_index_i(item_frame_index_i), .item_width_i(item_width_i),
      .item_height_i(item_height_i), .item_theta_b_i(item_theta_b_i),
      .item_theta_l_i(item_theta_l_i), .item_m00_i(item_m00_i), .item_m10_i(item_m10_i),
      .item_m01_i(item_m01_i), .item_cell_x0_i(item_cell_x0_i), .item_cell_y0_i(item_cell_y0_i),
      .item_cell_x1_i(item_cell_x1_i), .item_cell_y1_i(item_cell_y1_i),
      .item_flags_i(item_flags_i), .fifo_free_i(of_free), .sel_valid_i(ds_valid),
      .sel_ready_i(ds_rec_ready), .hold_i(ds_hold), .out_valid_o(rb_valid),
      .out_data_o(rb_data), .out_last_o(rb_last), .busy_o(rb_busy), .rec_drop_o(rb_rec_drop),
      .region_drop_o(rb_region_drop), .record_done_o(rb_record_done),
      .record_flags_o(rb_record_flags)
`ifdef BS_FORMAL_OUTPUT_PATH
      , .f_phase_o(rb_f_phase)
`endif
      );

  bs_data_selector #(.FREE_WIDTH(FREE_WIDTH)) u_data_selector (
      .clk(clk), .rst_n(rst_n), .beat_valid_i(beat_valid_i), .beat_data_i(beat_data_i),
      .beat_mask_i(beat_mask_i), .beat_first_i(beat_first_i), .beat_last_col_i(beat_last_col_i),
      .beat_eof_i(beat_eof_i), .beat_mode_i(beat_mode_i), .img_abort_i(img_abort_i),
      .rec_valid_i(rb_valid), .rec_data_i(rb_data), .rec_last_i(rb_last), .rec_busy_i(rb_busy),
      .lab_busy_i(lab_busy_i), .fifo_free_i(of_free), .out_valid_o(ds_valid),
      .out_data_o(ds_data), .out_last_o(ds_last), .out_user_o(ds_user),
      .rec_ready_o(ds_rec_ready), .hold_o(ds_hold), .img_drop_o(ds_img_drop)
`ifdef BS_FORMAL_OUTPUT_PATH
      , .f_rec_open_o(ds_f_rec_open)
`endif
      );

  bs_fifo #(.DATA_WIDTH(34), .DEPTH(OUT_FIFO_DEPTH)) u_out_fifo (
      .clk(clk), .rst_n(rst_n), .push_i(ds_valid), .push_data_i({ds_user, ds_last, ds_data}),
      .pop_i(m_axis_tready), .out_valid_o(m_axis_tvalid), .out_data_o(of_data),
      .count_o(of_count), .free_o(of_free), .room2_o(of_room2), .nonempty_o(of_nonempty));

  assign m_axis_tdata = of_data[31:0];
  assign m_axis_tlast = of_data[32];
  assign m_axis_tuser = of_data[33];

`ifdef FORMAL
  // AXI4-Stream master: once tvalid is high it stays high, with tdata / tlast / tuser stable,
  // until tready
  reg f_past_valid = 1'b0;
  always @(posedge clk) f_past_valid <= 1'b1;
  always @(posedge clk)
    if (f_past_valid && rst_n && $past(rst_n) && $past(m_axis_tvalid && !m_axis_tready))
      assert (m_axis_tvalid && $stable(m_axis_tdata) && $stable(m_axis_tlast) &&
              $stable(m_axis_tuser));
`ifdef BS_FORMAL_OUTPUT_PATH
  // k-induction (run.sh record_builder_proof): both trackers count the record words the
  // selector takes, so the selector's "a record is open" is the monitor's "not idle"
  always @(posedge clk)
    if (f_past_valid && rst_n) assert (ds_f_rec_open == (rb_f_phase != 3'd0));
`endif
`endif
endmodule

`default_nettype wire
