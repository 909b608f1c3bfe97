// blinkspot_top: the blink-spot measurement pipeline (docs/architecture.md section 2), wiring
// only. s_axis video in (4 pixels per clock), m_axis frame records or images out through the
// output FIFO, s_axil registers.
//
//   s_axis -> bs_frame_sync -> bs_binarize -> bs_cell_accumulator -> bs_labeler
//          -> bs_record_builder -> bs_data_selector -> bs_fifo -> m_axis
//   (image modes: bs_binarize -> bs_data_selector)      s_axil -> bs_axil_regs
//
// C++ twin: blinkspot::model::blinkspot_top, which wires the twins exactly as here.
`default_nettype none
`include "bs_widths.vh"

module blinkspot_top #(
    parameter integer MAX_WIDTH       = 512,   // largest frame width in pixels (16..2048, /4)
    parameter integer MAX_HEIGHT      = 512,   // largest frame height in pixels (4..2048, /4)
    parameter integer MAX_LABELS      = 2048,  // label slots of the labeler
    parameter integer OUT_FIFO_DEPTH  = 1024,  // output FIFO words (power of two)
    // labeler items queued in the record builder (a power of two >= 4); 0: derived from
    // MAX_WIDTH, the smallest that never drops a region without backpressure (ITEM_DEPTH below)
    parameter integer ITEM_FIFO_DEPTH = 0
) (
    input  wire        clk,
    input  wire        rst_n,
    // video in
    input  wire [31:0] s_axis_tdata,
    input  wire        s_axis_tvalid,
    output wire        s_axis_tready,
    input  wire [ 0:0] s_axis_tuser,
    input  wire        s_axis_tlast,
    // records / images out
    output wire [31:0] m_axis_tdata,
    output wire        m_axis_tvalid,
    input  wire        m_axis_tready,
    output wire        m_axis_tlast,
    output wire [ 0:0] m_axis_tuser,
    // registers
    input  wire [ 7:0] s_axil_awaddr,
    input  wire        s_axil_awvalid,
    output wire        s_axil_awready,
    input  wire [31:0] s_axil_wdata,
    input  wire [ 3:0] s_axil_wstrb,
    input  wire        s_axil_wvalid,
    output wire        s_axil_wready,
    output wire [ 1:0] s_axil_bresp,
    output wire        s_axil_bvalid,
    input  wire        s_axil_bready,
    input  wire [ 7:0] s_axil_araddr,
    input  wire        s_axil_arvalid,
    output wire        s_axil_arready,
    output wire [31:0] s_axil_rdata,
    output wire [ 1:0] s_axil_rresp,
    output wire        s_axil_rvalid,
    input  wire        s_axil_rready
);
  // verilator lint_off UNUSEDPARAM
`include "bs_defs.vh"
  // verilator lint_on UNUSEDPARAM

  localparam integer COL_WIDTH = $clog2(MAX_WIDTH / BS_PIXELS_PER_BEAT);  // cell column bits
  localparam integer FREE_WIDTH = $clog2(OUT_FIFO_DEPTH) + 1;  // output FIFO count bits
  // The item FIFO must hold the labeler's largest burst of REGIONs: at a frame's end the last
  // row's complete phase and the final one run back to back, each with up to one REGION per
  // two cells of a row, so up to one REGION per cell of a row (MAX_WIDTH / BS_CELL_SIZE) at one
  // per clock, while the record builder takes one per 6 clocks (docs/pipeline.md, "Item FIFO
  // depth"). A power of two >= that, at least BS_MIN_ITEM_FIFO_DEPTH: 256 up to 1024 pixels
  // wide, 512 at 2048.
  localparam integer BURST_DEPTH = 1 << $clog2(MAX_WIDTH / BS_CELL_SIZE);
  localparam integer ITEM_DEPTH = (ITEM_FIFO_DEPTH != 0) ? ITEM_FIFO_DEPTH :
                                  (BURST_DEPTH > BS_MIN_ITEM_FIFO_DEPTH) ? BURST_DEPTH :
                                  BS_MIN_ITEM_FIFO_DEPTH;

  initial begin
    if (MAX_WIDTH < BS_MIN_WIDTH || MAX_WIDTH > BS_LARGEST_MAX_WIDTH ||
        (MAX_WIDTH % BS_CELL_SIZE) != 0) begin
      $display("blinkspot_top: MAX_WIDTH must be a multiple of 4 in 16..2048");
      $finish;
    end
    if (OUT_FIFO_DEPTH < BS_MIN_OUT_FIFO_DEPTH || OUT_FIFO_DEPTH > BS_LARGEST_OUT_FIFO_DEPTH ||
        (OUT_FIFO_DEPTH & (OUT_FIFO_DEPTH - 1)) != 0) begin
      $display("blinkspot_top: OUT_FIFO_DEPTH must be a power of two in 16..524288");
      $finish;
    end
  end

  assign s_axis_tready = 1'b1;

  // configuration
  wire                           cfg_enable;
  wire [      `BS_MODE_BITS-1:0] cfg_mode;
  wire [`BS_IMAGE_SIZE_BITS-1:0] cfg_width;
  wire [`BS_IMAGE_SIZE_BITS-1:0] cfg_height;
  wire [   `BS_THETA_B_BITS-1:0] cfg_theta_b;
  wire [   `BS_THETA_L_BITS-1:0] cfg_theta_l;
  wire                           clear;

  // bs_frame_sync outputs
  wire                            fs_valid;
  wire [                    31:0] fs_data;
  wire                            fs_first;
  wire                            fs_last_col;
  wire                            fs_eof;
  wire [                     1:0] fs_line;
  wire [           COL_WIDTH-1:0] fs_col;
  wire [       `BS_MODE_BITS-1:0] fs_mode;
  wire                            fs_rec_sof;
  wire                            fs_rec_abort;
  wire                            fs_img_abort;
  wire [`BS_FRAME_INDEX_BITS-1:0] fs_frame_index;
  wire [ `BS_IMAGE_SIZE_BITS-1:0] fs_frame_width;
  wire [ `BS_IMAGE_SIZE_BITS-1:0] fs_frame_height;
  wire [    `BS_THETA_B_BITS-1:0] fs_frame_theta_b;
  wire [    `BS_THETA_L_BITS-1:0] fs_frame_theta_l;
  wire [`BS_FRAME_INDEX_BITS-1:0] fs_frame_count;
  wire                            fs_malformed;
  wire                            fs_in_frame;
  wire                            fs_active_enable;

  // bs_binarize outputs
  wire                            bz_valid;
  wire [                    31:0] bz_data;
  wire [  `BS_BEAT_MASK_BITS-1:0] bz_mask;
  wire                            bz_first;
  wire                            bz_last_col;
  wire                            bz_eof;
  wire [                     1:0] bz_line;
  wire [           COL_WIDTH-1:0] bz_col;
  wire [       `BS_MODE_BITS-1:0] bz_mode;
  wire                            bz_rec_sof;
  wire                            bz_rec_abort;
  wire                            bz_img_abort;
  wire [`BS_FRAME_INDEX_BITS-1:0] bz_frame_index;
  wire [ `BS_IMAGE_SIZE_BITS-1:0] bz_frame_width;
  wire [ `BS_IMAGE_SIZE_BITS-1:0] bz_frame_height;
  wire [    `BS_THETA_B_BITS-1:0] bz_frame_theta_b;
  wire [    `BS_THETA_L_BITS-1:0] bz_frame_theta_l;

  // bs_cell_accumulator outputs
  wire                            ca_sof;
  wire [`BS_FRAME_INDEX_BITS-1:0] ca_frame_index;
  wire [ `BS_IMAGE_SIZE_BITS-1:0] ca_frame_width;
  wire [ `BS_IMAGE_SIZE_BITS-1:0] ca_frame_height;
  wire [    `BS_THETA_B_BITS-1:0] ca_frame_theta_b;
  wire [    `BS_THETA_L_BITS-1:0] ca_frame_theta_l;
  wire                            ca_cell_valid;
  wire [   `BS_CELL_M00_BITS-1:0] ca_cell_m00;
  wire [    `BS_CELL_SX_BITS-1:0] ca_cell_sx;
  wire [    `BS_CELL_SY_BITS-1:0] ca_cell_sy;
  wire                            ca_cell_eof;
  wire                            ca_abort;

  // bs_labeler outputs
  wire                              lb_item_valid;
  wire [    `BS_ITEM_KIND_BITS-1:0] lb_item_kind;
  wire [  `BS_FRAME_INDEX_BITS-1:0] lb_item_frame_index;
  wire [   `BS_IMAGE_SIZE_BITS-1:0] lb_item_width;
  wire [   `BS_IMAGE_SIZE_BITS-1:0] lb_item_height;
  wire [      `BS_THETA_B_BITS-1:0] lb_item_theta_b;
  wire [      `BS_THETA_L_BITS-1:0] lb_item_theta_l;
  wire [          `BS_M00_BITS-1:0] lb_item_m00;
  wire [          `BS_M10_BITS-1:0] lb_item_m10;
  wire [          `BS_M01_BITS-1:0] lb_item_m01;
  wire [   `BS_CELL_COORD_BITS-1:0] lb_item_cell_x0;
  wire [   `BS_CELL_COORD_BITS-1:0] lb_item_cell_y0;
  wire [   `BS_CELL_COORD_BITS-1:0] lb_item_cell_x1;
  wire [   `BS_CELL_COORD_BITS-1:0] lb_item_cell_y1;
  wire [`BS_TRAILER_FLAGS_BITS-1:0] lb_item_flags;
  wire                              lb_busy;
  wire                              lb_frame_drop;

  // bs_record_builder outputs
  wire                              rb_valid;
  wire [                      31:0] rb_data;
  wire                              rb_last;
  wire                              rb_busy;
  wire [                       1:0] rb_rec_drop;
  wire [                       1:0] rb_region_drop;
  wire                              rb_record_done;
  wire [`BS_TRAILER_FLAGS_BITS-1:0] rb_record_flags;

  // bs_data_selector outputs
  wire        ds_valid;
  wire [31:0] ds_data;
  wire        ds_last;
  wire        ds_user;
  wire        ds_rec_ready;
  wire        ds_hold;
  wire        ds_img_drop;

  // output FIFO
  wire [FREE_WIDTH-1:0] of_free;
  wire [          33:0] of_data;
  // verilator lint_off UNUSEDSIGNAL
  wire [FREE_WIDTH-1:0] of_count;  // (observed by tests through the hierarchy only)
  wire                  of_room2;  // (the selector and the record builder test of_free itself)
  // verilator lint_on UNUSEDSIGNAL
  wire                  of_nonempty;

  // STATUS.BUSY: some stage holds data of a frame. Every stage's valid or strobe output is a
  // term, so that no clock of a frame's way through the core (a start of frame or an abort on
  // its way to the labeler, a beat on its way to the output FIFO, a record word in the record
  // builder or the selector, a word in the FIFO) reads as empty.
  wire core_busy = fs_in_frame | fs_valid | fs_rec_sof | fs_rec_abort | fs_img_abort |
      bz_valid | bz_rec_sof | bz_rec_abort | bz_img_abort | ca_sof | ca_cell_valid | ca_abort |
      lb_busy | lb_item_valid | rb_busy | rb_valid | ds_valid | of_nonempty;

  bs_axil_regs #(
      .MAX_WIDTH (MAX_WIDTH),
      .MAX_HEIGHT(MAX_HEIGHT),
      .MAX_LABELS(MAX_LABELS)
  ) u_regs (
      .clk            (clk),
      .rst_n          (rst_n),
      .s_axil_awaddr  (s_axil_awaddr),
      .s_axil_awvalid (s_axil_awvalid),
      .s_axil_awready (s_axil_awready),
      .s_axil_wdata   (s_axil_wdata),
      .s_axil_wstrb   (s_axil_wstrb),
      .s_axil_wvalid  (s_axil_wvalid),
      .s_axil_wready  (s_axil_wready),
      .s_axil_bresp   (s_axil_bresp),
      .s_axil_bvalid  (s_axil_bvalid),
      .s_axil_bready  (s_axil_bready),
      .s_axil_araddr  (s_axil_araddr),
      .s_axil_arvalid (s_axil_arvalid),
      .s_axil_arready (s_axil_arready),
      .s_axil_rdata   (s_axil_rdata),
      .s_axil_rresp   (s_axil_rresp),
      .s_axil_rvalid  (s_axil_rvalid),
      .s_axil_rready  (s_axil_rready),
      .cfg_enable_o   (cfg_enable),
      .cfg_mode_o     (cfg_mode),
      .cfg_width_o    (cfg_width),
      .cfg_height_o   (cfg_height),
      .cfg_theta_b_o  (cfg_theta_b),
      .cfg_theta_l_o  (cfg_theta_l),
      .clear_o        (clear),
      .frame_count_i  (fs_frame_count),
      .in_frame_i     (fs_in_frame),
      .active_enable_i(fs_active_enable),
      .core_busy_i    (core_busy),
      .malformed_i    (fs_malformed),
      .rec_drop_i     (rb_rec_drop),
      .region_drop_i  (rb_region_drop),
      .record_done_i  (rb_record_done),
      .record_flags_i (rb_record_flags),
      .img_drop_i     (ds_img_drop),
      .frame_drop_i   (lb_frame_drop)
  );

  bs_frame_sync #(
      .COL_WIDTH(COL_WIDTH)
  ) u_frame_sync (
      .clk             (clk),
      .rst_n           (rst_n),
      .s_tdata_i       (s_axis_tdata),
      .s_tvalid_i      (s_axis_tvalid),
      .s_tuser_i       (s_axis_tuser[0]),
      .s_tlast_i       (s_axis_tlast),
      .cfg_enable_i    (cfg_enable),
      .cfg_mode_i      (cfg_mode),
      .cfg_width_i     (cfg_width),
      .cfg_height_i    (cfg_height),
      .cfg_theta_b_i   (cfg_theta_b),
      .cfg_theta_l_i   (cfg_theta_l),
      .clear_counters_i(clear),
      .beat_valid_o    (fs_valid),
      .beat_data_o     (fs_data),
      .beat_first_o    (fs_first),
      .beat_last_col_o (fs_last_col),
      .beat_eof_o      (fs_eof),
      .beat_line_o     (fs_line),
      .beat_col_o      (fs_col),
      .beat_mode_o     (fs_mode),
      .rec_sof_o       (fs_rec_sof),
      .rec_abort_o     (fs_rec_abort),
      .img_abort_o     (fs_img_abort),
      .frame_index_o   (fs_frame_index),
      .frame_width_o   (fs_frame_width),
      .frame_height_o  (fs_frame_height),
      .frame_theta_b_o (fs_frame_theta_b),
      .frame_theta_l_o (fs_frame_theta_l),
      .frame_count_o   (fs_frame_count),
      .malformed_o     (fs_malformed),
      .in_frame_o      (fs_in_frame),
      .active_enable_o (fs_active_enable)
  );

  bs_binarize #(
      .COL_WIDTH(COL_WIDTH)
  ) u_binarize (
      .clk            (clk),
      .rst_n          (rst_n),
      .beat_valid_i   (fs_valid),
      .beat_data_i    (fs_data),
      .beat_first_i   (fs_first),
      .beat_last_col_i(fs_last_col),
      .beat_eof_i     (fs_eof),
      .beat_line_i    (fs_line),
      .beat_col_i     (fs_col),
      .beat_mode_i    (fs_mode),
      .theta_b_i      (fs_frame_theta_b),
      .rec_sof_i      (fs_rec_sof),
      .rec_abort_i    (fs_rec_abort),
      .img_abort_i    (fs_img_abort),
      .frame_index_i  (fs_frame_index),
      .frame_width_i  (fs_frame_width),
      .frame_height_i (fs_frame_height),
      .frame_theta_l_i(fs_frame_theta_l),
      .beat_valid_o   (bz_valid),
      .beat_data_o    (bz_data),
      .beat_mask_o    (bz_mask),
      .beat_first_o   (bz_first),
      .beat_last_col_o(bz_last_col),
      .beat_eof_o     (bz_eof),
      .beat_line_o    (bz_line),
      .beat_col_o     (bz_col),
      .beat_mode_o    (bz_mode),
      .rec_sof_o      (bz_rec_sof),
      .rec_abort_o    (bz_rec_abort),
      .img_abort_o    (bz_img_abort),
      .frame_index_o  (bz_frame_index),
      .frame_width_o  (bz_frame_width),
      .frame_height_o (bz_frame_height),
      .frame_theta_b_o(bz_frame_theta_b),
      .frame_theta_l_o(bz_frame_theta_l)
  );

  bs_cell_accumulator #(
      .COL_WIDTH(COL_WIDTH)
  ) u_cell_accumulator (
      .clk            (clk),
      .rst_n          (rst_n),
      .beat_valid_i   (bz_valid),
      .beat_mask_i    (bz_mask),
      .beat_eof_i     (bz_eof),
      .beat_line_i    (bz_line),
      .beat_col_i     (bz_col),
      .beat_last_col_i(bz_last_col),
      .beat_mode_i    (bz_mode),
      .rec_sof_i      (bz_rec_sof),
      .rec_abort_i    (bz_rec_abort),
      .frame_index_i  (bz_frame_index),
      .frame_width_i  (bz_frame_width),
      .frame_height_i (bz_frame_height),
      .frame_theta_b_i(bz_frame_theta_b),
      .frame_theta_l_i(bz_frame_theta_l),
      .sof_o          (ca_sof),
      .frame_index_o  (ca_frame_index),
      .frame_width_o  (ca_frame_width),
      .frame_height_o (ca_frame_height),
      .frame_theta_b_o(ca_frame_theta_b),
      .frame_theta_l_o(ca_frame_theta_l),
      .cell_valid_o   (ca_cell_valid),
      .cell_m00_o     (ca_cell_m00),
      .cell_sx_o      (ca_cell_sx),
      .cell_sy_o      (ca_cell_sy),
      .cell_eof_o     (ca_cell_eof),
      .abort_o        (ca_abort)
  );

  bs_labeler #(
      .MAX_WIDTH (MAX_WIDTH),
      .MAX_HEIGHT(MAX_HEIGHT),
      .MAX_LABELS(MAX_LABELS)
  ) u_labeler (
      .clk               (clk),
      .rst_n             (rst_n),
      .sof_i             (ca_sof),
      .frame_index_i     (ca_frame_index),
      .frame_width_i     (ca_frame_width),
      .frame_height_i    (ca_frame_height),
      .frame_theta_b_i   (ca_frame_theta_b),
      .frame_theta_l_i   (ca_frame_theta_l),
      .cell_valid_i      (ca_cell_valid),
      .cell_m00_i        (ca_cell_m00),
      .cell_sx_i         (ca_cell_sx),
      .cell_sy_i         (ca_cell_sy),
      .cell_eof_i        (ca_cell_eof),
      .abort_i           (ca_abort),
      .item_valid_o      (lb_item_valid),
      .item_kind_o       (lb_item_kind),
      .item_frame_index_o(lb_item_frame_index),
      .item_width_o      (lb_item_width),
      .item_height_o     (lb_item_height),
      .item_theta_b_o    (lb_item_theta_b),
      .item_theta_l_o    (lb_item_theta_l),
      .item_m00_o        (lb_item_m00),
      .item_m10_o        (lb_item_m10),
      .item_m01_o        (lb_item_m01),
      .item_cell_x0_o    (lb_item_cell_x0),
      .item_cell_y0_o    (lb_item_cell_y0),
      .item_cell_x1_o    (lb_item_cell_x1),
      .item_cell_y1_o    (lb_item_cell_y1),
      .item_flags_o      (lb_item_flags),
      .busy_o            (lb_busy),
      .frame_drop_o      (lb_frame_drop)
  );

  bs_record_builder #(
      .ITEM_FIFO_DEPTH(ITEM_DEPTH),
      .FREE_WIDTH     (FREE_WIDTH)
  ) u_record_builder (
      .clk               (clk),
      .rst_n             (rst_n),
      .item_valid_i      (lb_item_valid),
      .item_kind_i       (lb_item_kind),
      .item_frame_index_i(lb_item_frame_index),
      .item_width_i      (lb_item_width),
      .item_height_i     (lb_item_height),
      .item_theta_b_i    (lb_item_theta_b),
      .item_theta_l_i    (lb_item_theta_l),
      .item_m00_i        (lb_item_m00),
      .item_m10_i        (lb_item_m10),
      .item_m01_i        (lb_item_m01),
      .item_cell_x0_i    (lb_item_cell_x0),
      .item_cell_y0_i    (lb_item_cell_y0),
      .item_cell_x1_i    (lb_item_cell_x1),
      .item_cell_y1_i    (lb_item_cell_y1),
      .item_flags_i      (lb_item_flags),
      .fifo_free_i       (of_free),
      .sel_valid_i       (ds_valid),
      .sel_ready_i       (ds_rec_ready),
      .hold_i            (ds_hold),
      .out_valid_o       (rb_valid),
      .out_data_o        (rb_data),
      .out_last_o        (rb_last),
      .busy_o            (rb_busy),
      .rec_drop_o        (rb_rec_drop),
      .region_drop_o     (rb_region_drop),
      .record_done_o     (rb_record_done),
      .record_flags_o    (rb_record_flags)
  );

  bs_data_selector #(
      .FREE_WIDTH(FREE_WIDTH)
  ) u_data_selector (
      .clk            (clk),
      .rst_n          (rst_n),
      .beat_valid_i   (bz_valid),
      .beat_data_i    (bz_data),
      .beat_mask_i    (bz_mask),
      .beat_first_i   (bz_first),
      .beat_last_col_i(bz_last_col),
      .beat_eof_i     (bz_eof),
      .beat_mode_i    (bz_mode),
      .img_abort_i    (bz_img_abort),
      .rec_valid_i    (rb_valid),
      .rec_data_i     (rb_data),
      .rec_last_i     (rb_last),
      .rec_busy_i     (rb_busy),
      .lab_busy_i     (lb_busy),
      .fifo_free_i    (of_free),
      .out_valid_o    (ds_valid),
      .out_data_o     (ds_data),
      .out_last_o     (ds_last),
      .out_user_o     (ds_user),
      .rec_ready_o    (ds_rec_ready),
      .hold_o         (ds_hold),
      .img_drop_o     (ds_img_drop)
  );

  bs_fifo #(
      .DATA_WIDTH(34),
      .DEPTH     (OUT_FIFO_DEPTH)
  ) u_out_fifo (
      .clk        (clk),
      .rst_n      (rst_n),
      .push_i     (ds_valid),
      .push_data_i({ds_user, ds_last, ds_data}),
      .pop_i      (m_axis_tready),
      .out_valid_o(m_axis_tvalid),
      .out_data_o (of_data),
      .count_o    (of_count),
      .free_o     (of_free),
      .room2_o    (of_room2),
      .nonempty_o (of_nonempty)
  );

  assign m_axis_tdata = of_data[31:0];
  assign m_axis_tlast = of_data[32];
  assign m_axis_tuser = of_data[33];

`ifdef FORMAL
  // Top-level stream properties (testbenches/formal/run.sh top, docs/results/verification.md
  // "Formal checks"); the modules' own FORMAL blocks are checked here too, each module's input
  // contract asserted against the module that drives it (no STANDALONE macro): the labeler's
  // items, the record builder's words, the legal configuration, no push into a full FIFO.
  reg f_past_valid = 1'b0;
  always @(posedge clk) f_past_valid <= 1'b1;
  always @(*) if (!f_past_valid) assume (!rst_n);
  always @(posedge clk) begin
    // AXI4-Stream slave (video in): tready is always 1, so the camera is never stalled, while
    // the core is enabled or not (docs/interfaces.md 1: beats that arrive while disabled are
    // discarded, not refused)
    assert (s_axis_tready);
    // AXI4-Stream master (records / images out): once tvalid is high it stays high, with
    // tdata / tlast / tuser stable, until tready
    if (f_past_valid && rst_n && $past(rst_n) && $past(m_axis_tvalid && !m_axis_tready))
      assert (m_axis_tvalid && $stable(m_axis_tdata) && $stable(m_axis_tlast) &&
              $stable(m_axis_tuser));
    // reachability: a word on m_axis held under backpressure
    if (f_past_valid && rst_n) cover ($past(m_axis_tvalid && !m_axis_tready) && m_axis_tvalid);
  end
`endif

endmodule

`default_nettype wire
