// bs_data_selector: the one writer of the output FIFO. It chooses, each clock, either the record
// builder's next word or the next image-mode beat (raw, or binary: 0xFF for a set pixel, 0x00
// otherwise), never interleaving records and images (docs/interfaces.md 2.2).
//
// Why this way: an image frame is accepted at its first beat only if no record is in progress
// (labeler busy, record builder busy or holding a word) and the output FIFO has room; it then
// owns the output (hold_o, and rec_ready_o low) until its last beat or its abort. A beat that
// finds the FIFO full drops the rest of the frame. Each dropped image frame is one
// RECORD_DROPPED event. Record words need no room check here: the record builder reserves their
// room before it emits them. The room check for an image beat is exact: fifo_free_i counts
// every push before this clock except the word in this module's own output register.
//
// C++ twin: blinkspot::model::bs_data_selector.
`default_nettype none
`include "bs_widths.vh"

module bs_data_selector #(
    parameter integer FREE_WIDTH = 11  // bits of the output FIFO's free count
) (
    input  wire                          clk,
    input  wire                          rst_n,
    // image beats (bs_binarize)
    input  wire                          beat_valid_i,
    input  wire [                  31:0] beat_data_i,
    input  wire [`BS_BEAT_MASK_BITS-1:0] beat_mask_i,
    input  wire                          beat_first_i,
    input  wire                          beat_last_col_i,
    input  wire                          beat_eof_i,
    input  wire [     `BS_MODE_BITS-1:0] beat_mode_i,
    input  wire                          img_abort_i,
    // records (bs_record_builder, bs_labeler)
    input  wire                          rec_valid_i,
    input  wire [                  31:0] rec_data_i,
    input  wire                          rec_last_i,
    input  wire                          rec_busy_i,  // record builder busy
    input  wire                          lab_busy_i,  // labeler busy
    // output FIFO
    input  wire [        FREE_WIDTH-1:0] fifo_free_i,
    output reg                           out_valid_o,  // push into the output FIFO
    output reg  [                  31:0] out_data_o,
    output reg                           out_last_o,
    output reg                           out_user_o,
    output reg                           rec_ready_o,  // the record word is taken this clock
    output wire                          hold_o,       // an image frame owns the output
    output reg                           img_drop_o    // an image frame was dropped (one clock)
`ifdef FORMAL
`ifdef BS_FORMAL_OUTPUT_PATH
    ,
    // the record tracker of the FORMAL block (formal only): bs_formal_output_path.v ties it
    // to the record builder's format monitor (Yosys 0.23 has no hierarchical references)
    output wire                          f_rec_open_o
`endif
`endif
);
  // verilator lint_off UNUSEDPARAM
`include "bs_defs.vh"
  // verilator lint_on UNUSEDPARAM

  initial begin
    if (FREE_WIDTH < 2) begin
      $display("bs_data_selector: FREE_WIDTH must be >= 2 (the room test reads bits 1 and up)");
      $finish;
    end
  end

  reg img_active_q;  // an accepted image frame is being sent
  assign hold_o = img_active_q;

  wire is_image = beat_valid_i & (beat_mode_i != BS_MODE_RECORDS);
  wire active = img_active_q & ~img_abort_i;
  // fifo_free_i > out_valid_o as an OR of its bits (timing: no carry chain)
  wire room = (|fifo_free_i[FREE_WIDTH-1:1]) | (fifo_free_i[0] & ~out_valid_o);
  wire rec_pending = rec_busy_i | lab_busy_i | rec_valid_i;
  wire first_ok = is_image & beat_first_i & ~rec_pending & room;
  wire first_drop = is_image & beat_first_i & ~first_ok;
  wire cont = is_image & ~beat_first_i & active;
  wire cont_ok = cont & room;
  wire cont_drop = cont & ~room;
  wire img_write = first_ok | cont_ok;
  wire rec_take = rec_ready_o & rec_valid_i;  // never together with img_write (see header)

  localparam integer PB = `BS_PIXEL_BITS;  // binary image: a set pixel is all ones
  wire [31:0] binary = {{PB{beat_mask_i[3]}}, {PB{beat_mask_i[2]}}, {PB{beat_mask_i[1]}},
                        {PB{beat_mask_i[0]}}};

  reg active_d;
  always @* begin
    active_d = active;
    if (first_ok) active_d = ~beat_eof_i;
    else if (first_drop) active_d = 1'b0;
    else if (cont_ok && beat_eof_i) active_d = 1'b0;
    else if (cont_drop) active_d = 1'b0;
  end

  always @(posedge clk) begin
    if (!rst_n) begin
      img_active_q <= 1'b0;
      out_valid_o  <= 1'b0;
      out_data_o   <= 32'd0;
      out_last_o   <= 1'b0;
      out_user_o   <= 1'b0;
      rec_ready_o  <= 1'b1;
      img_drop_o   <= 1'b0;
    end else begin
      img_active_q <= active_d;
      rec_ready_o  <= ~active_d;
      img_drop_o   <= first_drop | cont_drop;
      out_valid_o  <= img_write | rec_take;
      // The output register loads in every clock, the record word when one is taken, else the
      // image beat; the FIFO stores it only with out_valid_o (timing: its enable was the room
      // test, which now reaches four flip-flops instead of thirty-four).
      if (rec_take) begin
        out_data_o <= rec_data_i;
        out_last_o <= rec_last_i;
        out_user_o <= 1'b0;
      end else begin
        out_data_o <= (beat_mode_i == BS_MODE_BINARY) ? binary : beat_data_i;
        out_last_o <= beat_last_col_i;
        out_user_o <= beat_first_i;
      end
    end
  end

`ifdef FORMAL
  // Formal properties (testbenches/formal/run.sh data_selector alone, and record_builder with
  // the real record builder and output FIFO around it; docs/results/verification.md "Formal
  // checks"). Input contract of the record side (assumed alone, asserted in the output path):
  // a record word stays valid and stable until taken, and the record builder is busy from a
  // record's first word to its last. The image beats and the FIFO's free count are free.
  reg f_past_valid = 1'b0;
  always @(posedge clk) f_past_valid <= 1'b1;
  always @(*) if (!f_past_valid) assume (!rst_n);
  reg f_rec_open = 1'b0;  // a record's first word was pushed, its last not yet
  reg f_img_open = 1'b0;  // an image frame's first beat was pushed, its end not yet
  reg f_img_dropped = 1'b0;  // the current image frame was dropped: none of its beats follow
`ifdef BS_FORMAL_OUTPUT_PATH
  assign f_rec_open_o = f_rec_open;
`endif
  always @(posedge clk) begin
    if (!rst_n) begin
      f_rec_open <= 1'b0;
      f_img_open <= 1'b0;
      f_img_dropped <= 1'b0;
    end else begin
      if (rec_take) f_rec_open <= ~rec_last_i;
      // an abort of the frame in progress comes first; a new frame's first beat may follow it
      // in the same clock (an early start of frame)
      if (img_write) f_img_open <= ~beat_eof_i;
      else if (img_abort_i || cont_drop || (is_image && beat_first_i)) f_img_open <= 1'b0;
      if (is_image && beat_first_i) f_img_dropped <= first_drop;
      else if (cont_drop) f_img_dropped <= 1'b1;
    end
  end
  reg [31:0] f_rec_data = 32'd0;  // the previous clock's record word, and its state
  reg f_rec_last = 1'b0;
  reg f_rec_stalled = 1'b0;
  always @(posedge clk) begin
    f_rec_data <= rec_data_i;
    f_rec_last <= rec_last_i;
    f_rec_stalled <= rec_valid_i & ~rec_ready_o;
  end
  wire f_rec_hold_ok = !f_rec_stalled ||
      (rec_valid_i && rec_data_i == f_rec_data && rec_last_i == f_rec_last);
  wire f_rec_busy_ok = !(f_rec_open || rec_valid_i) || rec_busy_i;
  always @(posedge clk) begin
    if (f_past_valid && rst_n && $past(rst_n)) begin
`ifdef BS_DATA_SELECTOR_STANDALONE
      assume (f_rec_hold_ok);
      assume (f_rec_busy_ok);
`else
      assert (f_rec_hold_ok);
      assert (f_rec_busy_ok);
`endif
      // every push is the word chosen one clock before: a record word unchanged, an image beat
      // raw or binarized with its line end and start of frame
      assert (out_valid_o == $past(img_write || rec_take));
      if ($past(rec_take))
        assert (out_data_o == $past(rec_data_i) && out_last_o == $past(rec_last_i) && !out_user_o);
      if ($past(img_write)) begin
        assert (out_data_o == ($past(beat_mode_i) == BS_MODE_BINARY ? $past(binary) :
                               $past(beat_data_i)));
        assert (out_last_o == $past(beat_last_col_i) && out_user_o == $past(beat_first_i));
      end
      // a dropped image frame is one RECORD_DROPPED event
      assert (img_drop_o == $past(first_drop || cont_drop));
    end
    if (f_past_valid && rst_n) begin
      // records and images never interleave: no image beat inside a record, no record word
      // inside an image frame; an image frame starts only when no record is in progress or
      // queued; it owns the output (rec_ready_o low) until its end
      assert (!(img_write && rec_take));
      if (img_write) assert (!f_rec_open);
      if (rec_take) assert (!f_img_open);
      if (img_write && beat_first_i) assert (!rec_busy_i && !lab_busy_i && !rec_valid_i);
      if (img_write && !beat_first_i) assert (f_img_open && !f_img_dropped);
      assert (rec_ready_o == !hold_o);
      assert (hold_o == f_img_open);
      assert (!(f_img_open && f_img_dropped));
      assert (!(f_img_open && f_rec_open));
      // an image beat is pushed only with room in the FIFO beside the word already in the
      // output register
      if (img_write) assert (fifo_free_i > {{(FREE_WIDTH - 1) {1'b0}}, out_valid_o});
    end
  end
`endif

endmodule

`default_nettype wire
