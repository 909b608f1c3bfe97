// bs_frame_sync: the input side of the pipeline. Takes the AXI4-Stream video beats, latches the
// configuration at each start of frame, counts beats and lines, enforces the malformed-frame
// rules of docs/interfaces.md section 1 and tags each beat with its position.
//
// Why here: one place decides what a frame is. Everything after it sees only well-positioned
// beats of accepted frames plus two kinds of events: a records-mode start of frame (rec_sof_o,
// with the latched descriptor) and an abort (rec_abort_o / img_abort_o). Image-mode frames
// carry beat_mode_o != RECORDS so that the cell accumulator ignores them and the data selector
// takes them.
//
// States: WAIT (discard until tuser, no events: after reset, an abort, a disabled start of
// frame or a missing start of frame), FRAME (receiving), DONE (a complete frame was received:
// the next beat must carry tuser; one that does not is one malformed event, then WAIT).
// A start-of-frame beat that is itself malformed (tlast on the first beat) starts the frame and
// aborts it one clock later (abort_pend_q) so that sof and the frame's own abort never coincide.
//
// C++ twin: blinkspot::model::bs_frame_sync.
`default_nettype none
`include "bs_widths.vh"

module bs_frame_sync #(
    parameter integer COL_WIDTH = 7  // bits of a beat's column index: $clog2(MAX_WIDTH/4)
) (
    input  wire                            clk,
    input  wire                            rst_n,
    // input stream (s_axis_*; tready is always 1)
    input  wire [                    31:0] s_tdata_i,
    input  wire                            s_tvalid_i,
    input  wire                            s_tuser_i,
    input  wire                            s_tlast_i,
    // configuration as written (bs_axil_regs), latched here at start of frame
    input  wire                            cfg_enable_i,
    input  wire [       `BS_MODE_BITS-1:0] cfg_mode_i,
    input  wire [ `BS_IMAGE_SIZE_BITS-1:0] cfg_width_i,
    input  wire [ `BS_IMAGE_SIZE_BITS-1:0] cfg_height_i,
    input  wire [    `BS_THETA_B_BITS-1:0] cfg_theta_b_i,
    input  wire [    `BS_THETA_L_BITS-1:0] cfg_theta_l_i,
    input  wire                            clear_counters_i,
    // tagged beats of accepted frames
    output reg                             beat_valid_o,
    output reg  [                    31:0] beat_data_o,
    output reg                             beat_first_o,     // first beat of the frame
    output reg                             beat_last_col_o,  // last beat of a line
    output reg                             beat_eof_o,       // last beat of the frame
    output reg  [                     1:0] beat_line_o,      // line mod 4
    // beat (= cell column) index in the line
    output reg  [           COL_WIDTH-1:0] beat_col_o,
    output wire [       `BS_MODE_BITS-1:0] beat_mode_o,  // the frame's mode
    // frame events
    output reg                             rec_sof_o,  // a records-mode frame starts
    // the records-mode frame in progress is aborted
    output reg                             rec_abort_o,
    // the image-mode frame in progress is aborted
    output reg                             img_abort_o,
    // the latched frame descriptor (valid from the clock of the frame's first beat on)
    output reg  [`BS_FRAME_INDEX_BITS-1:0] frame_index_o,
    output reg  [ `BS_IMAGE_SIZE_BITS-1:0] frame_width_o,
    output reg  [ `BS_IMAGE_SIZE_BITS-1:0] frame_height_o,
    output reg  [    `BS_THETA_B_BITS-1:0] frame_theta_b_o,
    output reg  [    `BS_THETA_L_BITS-1:0] frame_theta_l_o,
    // to the registers
    output reg  [`BS_FRAME_INDEX_BITS-1:0] frame_count_o,   // FRAME_COUNT
    output reg                             malformed_o,     // one malformed event
    output wire                            in_frame_o,      // STATUS.IN_FRAME
    output reg                             active_enable_o  // STATUS.ACTIVE_ENABLE
`ifdef FORMAL
`ifdef BS_FORMAL_FRONT_END
    ,
    // the spec tracker below (formal only): testbenches/formal/bs_formal_front_end.v ties the
    // cell accumulator's stream position to it (Yosys 0.23 has no hierarchical references)
    output wire [                     1:0] f_state_o,
    output wire                            f_records_o,
    output wire                            f_pend_o,
    output wire                            f_pend_img_o,
    output wire [ `BS_IMAGE_SIZE_BITS-1:0] f_line_o,
    output wire [             COL_WIDTH:0] f_col_o,
    output wire [ `BS_IMAGE_SIZE_BITS-1:0] f_w4_o,
    output wire [ `BS_IMAGE_SIZE_BITS-1:0] f_h_o
`endif
`endif
);
  // verilator lint_off UNUSEDPARAM
`include "bs_defs.vh"
  // verilator lint_on UNUSEDPARAM

  localparam [1:0] ST_WAIT = 2'd0;  // discard until tuser
  localparam [1:0] ST_FRAME = 2'd1;  // receiving a frame
  localparam [1:0] ST_DONE = 2'd2;  // a complete frame was received

  initial begin
    if (COL_WIDTH < 2 || COL_WIDTH > 10) begin
      $display("bs_frame_sync: COL_WIDTH must be in 2..10");
      $finish;
    end
  end

  reg [                    1:0] state_q;
  reg [      `BS_MODE_BITS-1:0] mode_q;
  reg [          COL_WIDTH-1:0] col_q;
  reg [`BS_IMAGE_SIZE_BITS-1:0] line_q;
  reg [          COL_WIDTH-1:0] last_col_q;        // width/4 - 1
  reg [`BS_IMAGE_SIZE_BITS-1:0] last_line_q;       // height - 1
  reg                           abort_pend_q;      // abort the frame just started on the next clock
  reg                           abort_pend_img_q;  // ... and it is an image-mode frame

  assign in_frame_o  = (state_q == ST_FRAME);
  assign beat_mode_o = mode_q;

  wire at_last_col = (col_q == last_col_q);
  wire at_last_line = (line_q == last_line_q);
  wire cfg_records = (cfg_mode_i == BS_MODE_RECORDS);
  wire cur_records = (mode_q == BS_MODE_RECORDS);
  wire [COL_WIDTH-1:0] cfg_last_col = cfg_width_i[COL_WIDTH+1:2] - 1'b1;  // width/4 - 1
  wire [`BS_FRAME_INDEX_BITS-1:0] count_base =
      clear_counters_i ? {`BS_FRAME_INDEX_BITS{1'b0}} : frame_count_o;

  always @(posedge clk) begin
    if (!rst_n) begin
      state_q          <= ST_WAIT;
      mode_q           <= BS_MODE_RECORDS;
      col_q            <= {COL_WIDTH{1'b0}};
      line_q           <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      last_col_q       <= {COL_WIDTH{1'b0}};
      last_line_q      <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      abort_pend_q     <= 1'b0;
      abort_pend_img_q <= 1'b0;
      beat_valid_o     <= 1'b0;
      beat_data_o      <= 32'd0;
      beat_first_o     <= 1'b0;
      beat_last_col_o  <= 1'b0;
      beat_eof_o       <= 1'b0;
      beat_line_o      <= 2'd0;
      beat_col_o       <= {COL_WIDTH{1'b0}};
      rec_sof_o        <= 1'b0;
      rec_abort_o      <= 1'b0;
      img_abort_o      <= 1'b0;
      frame_index_o    <= {`BS_FRAME_INDEX_BITS{1'b0}};
      frame_width_o    <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      frame_height_o   <= {`BS_IMAGE_SIZE_BITS{1'b0}};
      frame_theta_b_o  <= {`BS_THETA_B_BITS{1'b0}};
      frame_theta_l_o  <= {`BS_THETA_L_BITS{1'b0}};
      frame_count_o    <= {`BS_FRAME_INDEX_BITS{1'b0}};
      malformed_o      <= 1'b0;
      active_enable_o  <= 1'b0;
    end else begin
      beat_valid_o <= 1'b0;
      rec_sof_o    <= 1'b0;
      // a pending abort of a frame started (and found malformed) on the previous clock
      rec_abort_o  <= abort_pend_q & ~abort_pend_img_q;
      img_abort_o  <= abort_pend_q & abort_pend_img_q;
      malformed_o  <= abort_pend_q;
      abort_pend_q <= 1'b0;
      if (clear_counters_i) frame_count_o <= {`BS_FRAME_INDEX_BITS{1'b0}};
      if (s_tvalid_i) begin
        if (state_q == ST_FRAME && (s_tuser_i || s_tlast_i != at_last_col)) begin
          // early start of frame, short line or long line: abort the frame in progress
          rec_abort_o <= cur_records;
          img_abort_o <= ~cur_records;
          malformed_o <= 1'b1;
          state_q     <= ST_WAIT;
        end else if (state_q == ST_FRAME) begin
          beat_valid_o    <= 1'b1;
          beat_data_o     <= s_tdata_i;
          beat_first_o    <= 1'b0;
          beat_last_col_o <= at_last_col;
          beat_eof_o      <= at_last_col & at_last_line;
          beat_line_o     <= line_q[1:0];
          beat_col_o      <= col_q;
          if (at_last_col) begin
            col_q  <= {COL_WIDTH{1'b0}};
            line_q <= line_q + 1'b1;
            if (at_last_line) state_q <= ST_DONE;
          end else begin
            col_q <= col_q + 1'b1;
          end
        end else if (!s_tuser_i) begin
          // a beat outside a frame: after a complete frame it is a missing start of frame
          if (state_q == ST_DONE) begin
            malformed_o <= 1'b1;
            state_q     <= ST_WAIT;
          end
        end
        if (s_tuser_i) begin
          active_enable_o <= cfg_enable_i;
          if (!cfg_enable_i) begin
            state_q <= ST_WAIT;
          end else begin
            mode_q          <= cfg_mode_i;
            last_col_q      <= cfg_last_col;
            last_line_q     <= cfg_height_i - 1'b1;
            frame_index_o   <= count_base;
            frame_count_o   <= count_base + 1'b1;
            frame_width_o   <= cfg_width_i;
            frame_height_o  <= cfg_height_i;
            frame_theta_b_o <= cfg_theta_b_i;
            frame_theta_l_o <= cfg_theta_l_i;
            rec_sof_o       <= cfg_records;
            line_q          <= {`BS_IMAGE_SIZE_BITS{1'b0}};
            if (s_tlast_i) begin
              // the first beat ends a line: a short line, aborted on the next clock
              abort_pend_q     <= 1'b1;
              abort_pend_img_q <= ~cfg_records;
              state_q          <= ST_WAIT;
              col_q            <= {COL_WIDTH{1'b0}};
            end else begin
              state_q         <= ST_FRAME;
              col_q           <= {{(COL_WIDTH - 1) {1'b0}}, 1'b1};
              beat_valid_o    <= 1'b1;
              beat_data_o     <= s_tdata_i;
              beat_first_o    <= 1'b1;
              beat_last_col_o <= 1'b0;
              beat_eof_o      <= 1'b0;
              beat_line_o     <= 2'd0;
              beat_col_o      <= {COL_WIDTH{1'b0}};
            end
          end
        end
      end
    end
  end

`ifdef FORMAL
  // Formal properties (testbenches/formal/run.sh frame_sync, docs/results/verification.md
  // "Formal checks"). A reference tracker of the input protocol of docs/interfaces.md section 1,
  // written from the spec (f_*), and the outputs asserted against it clock by clock: which beats
  // are forwarded and with which position tags, the malformed-frame rules (short line, long
  // line, early start of frame, tlast on the start-of-frame beat, missing start of frame), one
  // malformed event each, disabled frames discarded, and the configuration latched at the start
  // of frame and never changed in the middle of one. The input stream is free (any beats, any
  // tuser / tlast); the configuration holds legal values (bs_axil_regs rejects others: assumed
  // when this module is proven alone, asserted where bs_axil_regs drives it).
  reg f_past_valid = 1'b0;
  always @(posedge clk) f_past_valid <= 1'b1;
  always @(*) if (!f_past_valid) assume (!rst_n);
  wire f_cfg_legal = (cfg_mode_i != 2'd3) && (cfg_width_i[1:0] == 2'b00) &&
      (cfg_width_i >= BS_MIN_WIDTH) && (cfg_width_i <= (BS_PIXELS_PER_BEAT << COL_WIDTH)) &&
      (cfg_height_i[1:0] == 2'b00) && (cfg_height_i >= BS_MIN_HEIGHT) &&
      (cfg_height_i <= BS_LARGEST_MAX_HEIGHT);
`ifdef BS_FRAME_SYNC_STANDALONE
  always @(*) assume (f_cfg_legal);
`else
  always @(*) if (rst_n) assert (f_cfg_legal);
`endif

  localparam [1:0] F_WAIT = 2'd0, F_FRAME = 2'd1, F_DONE = 2'd2;
  reg [1:0] f_state = F_WAIT;
  reg [COL_WIDTH:0] f_col = 0;  // column of the next beat
  reg [`BS_IMAGE_SIZE_BITS-1:0] f_line = 0;  // its line
  reg [`BS_IMAGE_SIZE_BITS-1:0] f_w4 = 0;  // beats per line of the frame
  reg [`BS_IMAGE_SIZE_BITS-1:0] f_h = 0;  // lines of the frame
  reg f_records = 1'b1;  // the frame is in records mode
  // what the outputs must be in the next clock
  reg f_beat = 1'b0, f_first = 1'b0, f_last = 1'b0, f_eof = 1'b0;
  reg [1:0] f_bline = 2'd0;
  reg [COL_WIDTH-1:0] f_bcol = 0;
  reg [31:0] f_bdata = 32'd0;
  reg f_sof = 1'b0, f_rabort = 1'b0, f_iabort = 1'b0, f_mal = 1'b0;
  reg f_pend = 1'b0, f_pend_img = 1'b0;  // tlast on a start-of-frame beat: abort one clock later
  reg f_new = 1'b0;  // a frame was accepted at the previous clock: the descriptor is new
  wire f_at_last = (f_col == f_w4 - 1'b1);
`ifdef BS_FORMAL_FRONT_END
  assign f_state_o = f_state;
  assign f_records_o = f_records;
  assign f_pend_o = f_pend;
  assign f_pend_img_o = f_pend_img;
  assign f_line_o = f_line;
  assign f_col_o = f_col;
  assign f_w4_o = f_w4;
  assign f_h_o = f_h;
`endif
  always @(posedge clk) begin
    f_beat <= 1'b0;
    f_first <= 1'b0;
    f_sof <= 1'b0;
    f_rabort <= f_pend & ~f_pend_img;
    f_iabort <= f_pend & f_pend_img;
    f_mal <= f_pend;
    f_pend <= 1'b0;
    f_new <= 1'b0;
    if (s_tvalid_i) begin
      if (f_state == F_FRAME && (s_tuser_i || s_tlast_i != f_at_last)) begin
        f_rabort <= f_records;
        f_iabort <= ~f_records;
        f_mal <= 1'b1;
        f_state <= F_WAIT;
      end else if (f_state == F_FRAME) begin
        f_beat <= 1'b1;
        f_bdata <= s_tdata_i;
        f_last <= f_at_last;
        f_eof <= f_at_last && (f_line == f_h - 1'b1);
        f_bline <= f_line[1:0];
        f_bcol <= f_col[COL_WIDTH-1:0];
        if (f_at_last) begin
          f_col <= 0;
          f_line <= f_line + 1'b1;
          if (f_line == f_h - 1'b1) f_state <= F_DONE;
        end else f_col <= f_col + 1'b1;
      end else if (!s_tuser_i && f_state == F_DONE) begin
        f_mal <= 1'b1;  // a missing start of frame: one event, then discard
        f_state <= F_WAIT;
      end
      if (s_tuser_i) begin
        if (!cfg_enable_i) f_state <= F_WAIT;
        else begin
          f_new <= 1'b1;
          f_records <= (cfg_mode_i == BS_MODE_RECORDS);
          f_w4 <= cfg_width_i >> 2;
          f_h <= cfg_height_i;
          f_sof <= (cfg_mode_i == BS_MODE_RECORDS);
          f_line <= 0;
          if (s_tlast_i) begin
            f_pend <= 1'b1;
            f_pend_img <= (cfg_mode_i != BS_MODE_RECORDS);
            f_state <= F_WAIT;
          end else begin
            f_state <= F_FRAME;
            f_col <= 1;
            f_beat <= 1'b1;
            f_first <= 1'b1;
            f_bdata <= s_tdata_i;
            f_last <= 1'b0;
            f_eof <= 1'b0;
            f_bline <= 2'd0;
            f_bcol <= 0;
          end
        end
      end
    end
    if (!rst_n) begin
      f_state <= F_WAIT;
      f_beat <= 1'b0;
      f_sof <= 1'b0;
      f_rabort <= 1'b0;
      f_iabort <= 1'b0;
      f_mal <= 1'b0;
      f_pend <= 1'b0;
      f_new <= 1'b0;
    end
  end

  always @(posedge clk) begin
    if (f_past_valid && rst_n && $past(rst_n)) begin
      // the outputs follow the spec tracker
      assert (beat_valid_o == f_beat);
      if (f_beat) begin
        assert (beat_data_o == f_bdata && beat_first_o == f_first);
        assert (beat_last_col_o == f_last && beat_eof_o == f_eof);
        assert (beat_line_o == f_bline && beat_col_o == f_bcol);
      end
      assert (rec_sof_o == f_sof);
      assert (rec_abort_o == f_rabort && img_abort_o == f_iabort);
      assert (malformed_o == f_mal);
      assert (in_frame_o == (f_state == F_FRAME));
      assert (beat_mode_o == BS_MODE_RECORDS || !f_records);
      // the configuration in force for a frame is latched at its start of frame only: the
      // descriptor and the mode never change in the middle of a frame
      if (f_new) begin
        assert (frame_width_o == $past(cfg_width_i) && frame_height_o == $past(cfg_height_i));
        assert (frame_theta_b_o == $past(cfg_theta_b_i) &&
                frame_theta_l_o == $past(cfg_theta_l_i));
        assert (beat_mode_o == $past(cfg_mode_i));
        assert (frame_index_o == ($past(clear_counters_i) ? 32'd0 : $past(frame_count_o)));
        assert (frame_count_o == frame_index_o + 1'b1);
      end else begin
        assert ($stable(frame_width_o) && $stable(frame_height_o) && $stable(frame_theta_b_o));
        assert ($stable(frame_theta_l_o) && $stable(frame_index_o) && $stable(beat_mode_o));
        // FRAME_COUNT: frames started (an accepted start of frame), cleared by the command
        assert (frame_count_o == ($past(clear_counters_i) ? 32'd0 : $past(frame_count_o)));
      end
      if ($past(s_tvalid_i && s_tuser_i)) assert (active_enable_o == $past(cfg_enable_i));
      else assert ($stable(active_enable_o));
    end
    // reachability: a complete frame, then a missing start of frame
    if (f_past_valid && rst_n) cover (f_state == F_DONE);
    if (f_past_valid && rst_n) cover ($past(f_state == F_DONE) && malformed_o);
    if (rst_n) begin
      // the tracker and the registers agree (what k-induction needs)
      assert (state_q == f_state && abort_pend_q == f_pend);
      if (f_pend) assert (abort_pend_img_q == f_pend_img);
      if (f_state == F_FRAME) begin
        assert ({1'b0, col_q} == f_col && line_q == f_line);
        assert ({1'b0, last_col_q} == f_w4 - 1'b1 && last_line_q == f_h - 1'b1);
        assert (f_w4 >= 4 && f_w4 <= (1 << COL_WIDTH) && f_col < f_w4 && f_line < f_h);
        assert (cur_records == f_records);
      end
    end
  end
`endif

endmodule

`default_nettype wire
