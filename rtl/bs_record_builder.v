// bs_record_builder: turns the labeler's items (docs/architecture.md 2.2) into the 32-bit words
// of the frame record (docs/interfaces.md 2.1): header 4 words, 5 per region, trailer 4 with
// the CRC-32 of H0 .. T2 (bs_crc32).
//
// Why an item FIFO: the labeler never stalls, but the output may. Every item is taken in the
// clock it arrives and queued (bs_fifo, ITEM_FIFO_DEPTH items); a REGION is queued only if the
// queue keeps a slot for its frame's TRAILER, else it is dropped and counted (dropped_regions,
// REGIONS_DROPPED); a HEADER without room for itself and its trailer drops the whole frame at
// this level (RECORD_DROPPED). So the queue never loses a header or a trailer.
//
// Drop policy at the output (docs/interfaces.md 2.1), decided when an item leaves the queue:
// the room is the output FIFO's free words minus every word already committed but not yet in
// it (avail = fifo_free_i - sel_valid_i - out_valid_o - owed, owed being the words reserved
// but not yet loaded). A HEADER needs room for 4 + 4 words (its trailer is reserved at once),
// else the whole record is dropped; a REGION needs 5, else it is dropped and counted; a TRAILER
// always has its reserved room. For timing, owed + out_valid_o + need is kept in registers
// (thr_*_q), so the decision is one comparison with fifo_free_i, made a clock ahead (room_*_q;
// see there why that test still holds).
// No item leaves the queue while hold_i (an image frame owns the output).
//
// C++ twin: blinkspot::model::bs_record_builder.
`default_nettype none
`include "bs_widths.vh"

module bs_record_builder #(
    parameter integer ITEM_FIFO_DEPTH = 256,  // items queued between labeler and serializer
    parameter integer FREE_WIDTH      = 11    // bits of the output FIFO's free count
) (
    input  wire                              clk,
    input  wire                              rst_n,
    // items from bs_labeler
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
    // verilator lint_off UNUSEDSIGNAL
    // bit BS_FLAG_REGIONS_DROPPED is this module's own
    input  wire [`BS_TRAILER_FLAGS_BITS-1:0] item_flags_i,
    // verilator lint_on UNUSEDSIGNAL
    // output side (bs_data_selector, output bs_fifo)
    input  wire [            FREE_WIDTH-1:0] fifo_free_i,  // output FIFO free words (its register)
    // the selector's output register holds a word
    input  wire                              sel_valid_i,
    // the selector takes out_data_o this clock
    input  wire                              sel_ready_i,
    input  wire                              hold_i,  // an image frame owns the output
    output reg                               out_valid_o,
    output reg  [                      31:0] out_data_o,
    output reg                               out_last_o,  // last word of a record (T3)
    // a record is in progress or items are queued
    output wire                              busy_o,
    // events for bs_axil_regs (one clock each)
    // whole records dropped this clock (0..2)
    output reg  [                       1:0] rec_drop_o,
    // region entries dropped this clock (0..2)
    output reg  [                       1:0] region_drop_o,
    output reg                               record_done_o,  // a trailer was completed
    output reg  [`BS_TRAILER_FLAGS_BITS-1:0] record_flags_o  // its flags
`ifdef FORMAL
`ifdef BS_FORMAL_OUTPUT_PATH
    ,
    // the format monitor's phase (formal only): bs_formal_output_path.v ties the selector's
    // record tracker to it
    output wire [                       2:0] f_phase_o
`endif
`endif
);
  // verilator lint_off UNUSEDPARAM
`include "bs_defs.vh"
  // verilator lint_on UNUSEDPARAM

  // Item payload layout (LSB of each field), all from bs_widths.vh. HEADER:
  localparam integer HDR_FRAME_INDEX_LSB = 0;
  localparam integer HDR_WIDTH_LSB = HDR_FRAME_INDEX_LSB + `BS_FRAME_INDEX_BITS;
  localparam integer HDR_HEIGHT_LSB = HDR_WIDTH_LSB + `BS_IMAGE_SIZE_BITS;
  localparam integer HDR_THETA_B_LSB = HDR_HEIGHT_LSB + `BS_IMAGE_SIZE_BITS;
  localparam integer HDR_THETA_L_LSB = HDR_THETA_B_LSB + `BS_THETA_B_BITS;
  localparam integer HDR_W = HDR_THETA_L_LSB + `BS_THETA_L_BITS;
  // REGION (the widest payload):
  localparam integer REG_M00_LSB = 0;
  localparam integer REG_M10_LSB = REG_M00_LSB + `BS_M00_BITS;
  localparam integer REG_M01_LSB = REG_M10_LSB + `BS_M10_BITS;
  localparam integer REG_X0_LSB = REG_M01_LSB + `BS_M01_BITS;
  localparam integer REG_Y0_LSB = REG_X0_LSB + `BS_CELL_COORD_BITS;
  localparam integer REG_X1_LSB = REG_Y0_LSB + `BS_CELL_COORD_BITS;
  localparam integer REG_Y1_LSB = REG_X1_LSB + `BS_CELL_COORD_BITS;
  localparam integer REG_W = REG_Y1_LSB + `BS_CELL_COORD_BITS;
  // TRAILER:
  localparam integer TRL_FLAGS_LSB = 0;
  localparam integer TRL_DROPPED_LSB = TRL_FLAGS_LSB + `BS_TRAILER_FLAGS_BITS;
  localparam integer TRL_W = TRL_DROPPED_LSB + `BS_DROPPED_COUNT_BITS;
  localparam integer PAYLOAD_W = REG_W;  // widest item payload (REGION)
  localparam integer ITEM_W = PAYLOAD_W + `BS_ITEM_KIND_BITS;  // {kind, payload}
  localparam integer IAW = $clog2(ITEM_FIFO_DEPTH);  // item FIFO address bits
  localparam integer DROP_W = `BS_DROPPED_COUNT_BITS;  // dropped_regions counters
  localparam [DROP_W-1:0] DROP_MAX = {DROP_W{1'b1}};  // dropped_regions saturates here
  localparam integer FLAGS_W = `BS_TRAILER_FLAGS_BITS;
  localparam integer HALF_W = `BS_HALF_WORD_BITS;  // a field in one half of a record word
  // the flag of the regions dropped here (bit BS_FLAG_REGIONS_DROPPED of the trailer flags)
  localparam [FLAGS_W-1:0] FLAG_DROPPED =
      {{(FLAGS_W - 1) {1'b0}}, 1'b1} << BS_FLAG_REGIONS_DROPPED;

  initial begin
    if (FREE_WIDTH < 4 || FREE_WIDTH > 20) begin
      $display("bs_record_builder: FREE_WIDTH must be in 4..20");
      $finish;
    end
  end

  // ---------------------------------------------------------------- enqueue side
  reg         in_drop_frame_q;  // the current frame's header found no room: drop its items
  reg  [DROP_W-1:0] in_dropped_q;  // regions dropped at the queue in the current frame (saturating)
  reg         in_drop_flag_q;  // ... at least one

  // verilator lint_off UNUSEDSIGNAL
  wire [IAW:0] ififo_free;  // (FORMAL only: the room test is the FIFO's room2_o register)
  // verilator lint_on UNUSEDSIGNAL
  // verilator lint_off UNUSEDSIGNAL
  wire [IAW:0] ififo_count;  // (not needed: free and nonempty say it all)
  // verilator lint_on UNUSEDSIGNAL
  wire         ififo_valid;
  wire [ITEM_W-1:0] ififo_data;
  wire         ififo_nonempty;
  // free >= 2, the FIFO's register (computed a clock ahead, bs_fifo): the push into the item
  // FIFO, and through it the RAM's write enable, has no comparison in front of it (timing: the
  // free count's test -> push -> write enable was the worst path in 2 of 3 placements of
  // the module as session 18 left it, 5.5-5.9 ns; no gain measured in the median, docs/pipeline.md)
  wire         ififo_room2;

  wire [PAYLOAD_W-1:0] hdr_payload = {
    {(PAYLOAD_W - HDR_W) {1'b0}}, item_theta_l_i, item_theta_b_i, item_height_i, item_width_i,
    item_frame_index_i
  };
  wire [PAYLOAD_W-1:0] reg_payload = {
    item_cell_y1_i, item_cell_x1_i, item_cell_y0_i, item_cell_x0_i, item_m01_i, item_m10_i,
    item_m00_i
  };
  // the labeler's flags with REGIONS_DROPPED replaced by this module's own
  wire [FLAGS_W-1:0] in_flags = (item_flags_i & ~FLAG_DROPPED) |
      (in_drop_flag_q ? FLAG_DROPPED : {FLAGS_W{1'b0}});
  wire [PAYLOAD_W-1:0] trl_payload = {{(PAYLOAD_W - TRL_W) {1'b0}}, in_dropped_q, in_flags};

  // The payload is formed only in a clock with an item (the FIFO writes only then): the
  // Verilated model skips the wide multiplexer in the other clocks (simulation speed,
  // docs/results/performance.md "Verilated RTL").
  reg push;
  reg [PAYLOAD_W-1:0] push_payload;
  always @* begin
    push = 1'b0;
    push_payload = {PAYLOAD_W{1'b0}};
    if (item_valid_i) begin
      push_payload = reg_payload;
      if (item_kind_i == BS_ITEM_HEADER) begin
        push = ififo_room2;
        push_payload = hdr_payload;
      end else if (item_kind_i == BS_ITEM_REGION) begin
        push = ~in_drop_frame_q & ififo_room2;
      end else if (item_kind_i == BS_ITEM_TRAILER) begin
        push = ~in_drop_frame_q;
        push_payload = trl_payload;
      end
    end
  end

  wire in_hdr_drop = item_valid_i & (item_kind_i == BS_ITEM_HEADER) & ~ififo_room2;
  wire in_reg_drop = item_valid_i & (item_kind_i == BS_ITEM_REGION) & ~in_drop_frame_q &
      ~ififo_room2;

  // ---------------------------------------------------------------- serializer
  reg                          seq_active_q;  // words of the current item are being emitted
  reg [`BS_ITEM_KIND_BITS-1:0] seq_kind_q;
  reg [                   2:0] wcnt_q;       // next word of the item
  reg [         PAYLOAD_W-1:0] cur_q;        // the item being emitted
  reg                          in_record_q;  // header committed, trailer not yet emitted
  reg                          rec_drop_q;   // the current record is dropped: discard its items
  // Room thresholds, kept as registers so that the room test is one comparison of two registers
  // (the sum owed + out_valid + sel_valid + need was the critical path, 11.7 ns on ECP5). With
  // base = owed + out_valid_o (words committed but not yet in the selector: still owed, or in
  // the output register) every threshold is base + need (+ 1 when the selector holds a word).
  reg [FREE_WIDTH+1:0] thr_hdr_q;     // base + 4 + 4 (header + its trailer)
  reg [FREE_WIDTH+1:0] thr_hdr_sv_q;  // base + 4 + 4 + 1
  reg [FREE_WIDTH+1:0] thr_reg_q;     // base + 5 (one entry)
  reg [FREE_WIDTH+1:0] thr_reg_sv_q;  // base + 5 + 1
  reg [          31:0] region_count_q;
  reg [    DROP_W-1:0] drop_count_q;  // regions dropped at the output (saturating)
  reg                  drop_flag_q;
  reg [    DROP_W-1:0] drop_total_q;  // dropped_regions of the trailer (saturating sum)
  reg                  crc_init_q;  // out_data_o was just loaded with H0: restart the CRC
  reg                  crc_en_q;  // out_data_o was just loaded with H0 .. T2: fold it

  wire [`BS_ITEM_KIND_BITS-1:0] head_kind = ififo_data[ITEM_W-1:PAYLOAD_W];
  wire [PAYLOAD_W-1:0] head_payload = ififo_data[PAYLOAD_W-1:0];
  wire can_take = ~seq_active_q & ififo_valid & ~hold_i;
  wire [FREE_WIDTH+1:0] free_ext = {2'b00, fifo_free_i};
  localparam integer NEED_HDR = BS_HEADER_WORDS + BS_TRAILER_WORDS;  // header + trailer
  localparam integer NEED_REG = BS_REGION_WORDS;  // one entry
  // room = fifo_free >= owed + out_valid + sel_valid + need (docs/pipeline.md, drop policy),
  // tested a clock ahead and registered (timing: the comparison fed the commit and, through it,
  // the enables of the thresholds and the region count, the worst path in 2 of 10 placements of
  // session 15's netlist). Why the test of the clock before holds now: with R = fifo_free -
  // threshold - sel_valid, R(k+1) = R(k) + (words the FIFO moved to its output) - (words
  // committed in k) - (an image beat loaded into the selector in k); nothing else moves it. A
  // take in k+1 follows no commit in k (the commit's item sets seq_active_q), so R(k+1) >=
  // R(k) - 1 after an image beat and >= R(k) otherwise; an image beat entered the selector in k
  // exactly when it holds a word now that it did not take from here (sel_valid_i &
  // ~out_accept_q). Hence room_* below never claims room that the test of this clock would not
  // find (asserted under FORMAL); it may miss one word freed by the FIFO in k (a region dropped
  // one clock early, at most, with the output FIFO within a word of full).
  wire room_hdr_now = sel_valid_i ? free_ext >= thr_hdr_sv_q : free_ext >= thr_hdr_q;
  wire room_reg_now = sel_valid_i ? free_ext >= thr_reg_sv_q : free_ext >= thr_reg_q;
  // R >= 1: room for one word more (thr_*_sv_q = thr_*_q + 1)
  wire room_hdr_m1_now = sel_valid_i ? free_ext > thr_hdr_sv_q : free_ext >= thr_hdr_sv_q;
  wire room_reg_m1_now = sel_valid_i ? free_ext > thr_reg_sv_q : free_ext >= thr_reg_sv_q;
  reg  room_hdr_q, room_hdr_m1_q, room_reg_q, room_reg_m1_q;
  reg  out_accept_q;  // the selector took a word from here in the clock before
  wire img_beat_before = sel_valid_i & ~out_accept_q;
  wire room_hdr = img_beat_before ? room_hdr_m1_q : room_hdr_q;
  wire room_reg = img_beat_before ? room_reg_m1_q : room_reg_q;

  wire take_hdr = can_take & (head_kind == BS_ITEM_HEADER);
  wire take_reg = can_take & (head_kind == BS_ITEM_REGION);
  wire take_trl = can_take & (head_kind == BS_ITEM_TRAILER);
  wire take_other = can_take & (head_kind == 2'd3);
  wire commit_hdr = take_hdr & room_hdr;
  wire commit_reg = take_reg & ~rec_drop_q & in_record_q & room_reg;
  wire out_reg_drop = take_reg & ~rec_drop_q & in_record_q & ~room_reg;
  wire commit_trl = take_trl & ~rec_drop_q & in_record_q;
  wire pop_item = take_hdr | take_reg | take_trl | take_other;

  wire out_accept = out_valid_o & sel_ready_i;
  wire is_t3 = (seq_kind_q == BS_ITEM_TRAILER) & (wcnt_q == 3'd3);
  // T3 (the CRC) waits while the fold of the word before it (T2) is still pending: the CRC takes
  // the output register one clock after the load (crc_en_q), so that the word multiplexer and
  // the CRC's XOR trees are not one path, and folds it a clock later still (crc_busy, bs_crc32's
  // two stages; timing). Two clocks per record.
  wire crc_busy;
  wire load = seq_active_q & (~out_valid_o | out_accept) & ~(is_t3 & (crc_en_q | crc_busy));
`ifdef FORMAL
`ifdef BS_FORMAL_OUTPUT_PATH
  wire [ITEM_W*ITEM_FIFO_DEPTH-1:0] f_iq_mem;  // the item FIFO's storage (FORMAL block below)
  wire [IAW-1:0] f_iq_rptr;
  wire f_iq_mid_valid;
  wire [ITEM_W-1:0] f_iq_mid;
`endif
`endif

  // Next thresholds: base grows by the words reserved at a commit and shrinks by the word the
  // selector takes (a load moves one word from owed into the output register: base unchanged).
  // The six candidates of each come from its register only (six adders side by side); the
  // commit decision and the selector's take (out_accept, from sel_ready_i) just select one, so
  // neither is in front of a carry chain (timing).
  localparam [FREE_WIDTH+1:0] ADD_HDR = NEED_HDR[FREE_WIDTH+1:0];
  localparam [FREE_WIDTH+1:0] ADD_REG = NEED_REG[FREE_WIDTH+1:0];
  localparam [FREE_WIDTH+1:0] ONE = {{(FREE_WIDTH + 1) {1'b0}}, 1'b1};
  function [FREE_WIDTH+1:0] next_threshold;
    input [FREE_WIDTH+1:0] thr;
    input hdr, reg_entry, take;  // commit_hdr, commit_reg, out_accept
    begin
      if (hdr) next_threshold = take ? thr + (ADD_HDR - ONE) : thr + ADD_HDR;
      else if (reg_entry) next_threshold = take ? thr + (ADD_REG - ONE) : thr + ADD_REG;
      else next_threshold = take ? thr - ONE : thr;
    end
  endfunction
  wire [FREE_WIDTH+1:0] thr_hdr_d = next_threshold(thr_hdr_q, commit_hdr, commit_reg, out_accept);
  wire [FREE_WIDTH+1:0] thr_hdr_sv_d =
      next_threshold(thr_hdr_sv_q, commit_hdr, commit_reg, out_accept);
  wire [FREE_WIDTH+1:0] thr_reg_d = next_threshold(thr_reg_q, commit_hdr, commit_reg, out_accept);
  wire [FREE_WIDTH+1:0] thr_reg_sv_d =
      next_threshold(thr_reg_sv_q, commit_hdr, commit_reg, out_accept);

  // trailer fields; dropped_regions is registered (drop_total_q, timing): the trailer's payload
  // is in cur_q from the clock after it is taken and T2 is loaded two clocks later at the
  // earliest; drop_count_q does not change while an item is emitted
  wire [DROP_W:0] drop_sum = {1'b0, cur_q[TRL_DROPPED_LSB+:DROP_W]} + {1'b0, drop_count_q};
  wire [FLAGS_W-1:0] trl_flags = cur_q[TRL_FLAGS_LSB+:FLAGS_W] |
      (drop_flag_q ? FLAG_DROPPED : {FLAGS_W{1'b0}});
  wire [31:0] crc;

  reg [31:0] word;
  reg last_of_item;
  always @* begin
    word = 32'd0;
    last_of_item = 1'b0;
    case (seq_kind_q)
      BS_ITEM_HEADER: begin
        last_of_item = (wcnt_q == 3'd3);
        case (wcnt_q)
          3'd0: word = BS_SYNC_HEADER;
          3'd1: word = cur_q[HDR_FRAME_INDEX_LSB+:`BS_FRAME_INDEX_BITS];
          3'd2:
          word = {
            {(HALF_W - `BS_IMAGE_SIZE_BITS) {1'b0}},
            cur_q[HDR_HEIGHT_LSB+:`BS_IMAGE_SIZE_BITS],
            {(HALF_W - `BS_IMAGE_SIZE_BITS) {1'b0}},
            cur_q[HDR_WIDTH_LSB+:`BS_IMAGE_SIZE_BITS]
          };
          default:
          word = {
            {(32 - `BS_THETA_L_BITS - `BS_THETA_B_BITS - `BS_RECORD_VERSION_BITS) {1'b0}},
            cur_q[HDR_THETA_L_LSB+:`BS_THETA_L_BITS],
            cur_q[HDR_THETA_B_LSB+:`BS_THETA_B_BITS],
            BS_RECORD_VERSION
          };
        endcase
      end
      BS_ITEM_REGION: begin
        last_of_item = (wcnt_q == 3'd4);
        case (wcnt_q)
          3'd0: word = {{(32 - `BS_M00_BITS) {1'b0}}, cur_q[REG_M00_LSB+:`BS_M00_BITS]};
          3'd1: word = cur_q[REG_M10_LSB+:`BS_M10_BITS];
          3'd2: word = cur_q[REG_M01_LSB+:`BS_M01_BITS];
          3'd3:
          word = {
            {(HALF_W - `BS_CELL_COORD_BITS) {1'b0}},
            cur_q[REG_Y0_LSB+:`BS_CELL_COORD_BITS],
            {(HALF_W - `BS_CELL_COORD_BITS) {1'b0}},
            cur_q[REG_X0_LSB+:`BS_CELL_COORD_BITS]
          };
          default:
          word = {
            {(HALF_W - `BS_CELL_COORD_BITS) {1'b0}},
            cur_q[REG_Y1_LSB+:`BS_CELL_COORD_BITS],
            {(HALF_W - `BS_CELL_COORD_BITS) {1'b0}},
            cur_q[REG_X1_LSB+:`BS_CELL_COORD_BITS]
          };
        endcase
      end
      default: begin
        last_of_item = (wcnt_q == 3'd3);
        case (wcnt_q)
          3'd0: word = BS_SYNC_TRAILER;
          3'd1: word = region_count_q;
          3'd2: word = {drop_total_q, {(HALF_W - FLAGS_W) {1'b0}}, trl_flags};
          default: word = crc ^ BS_CRC_XOROUT;
        endcase
      end
    endcase
  end

  bs_fifo #(
      .DATA_WIDTH(ITEM_W),
      .DEPTH     (ITEM_FIFO_DEPTH)
  ) u_item_fifo (
      .clk        (clk),
      .rst_n      (rst_n),
      .push_i     (push),
      .push_data_i({item_kind_i, push_payload}),
      .pop_i      (pop_item),
      .out_valid_o(ififo_valid),
      .out_data_o (ififo_data),
      .count_o    (ififo_count),
      .free_o     (ififo_free),
      .room2_o    (ififo_room2),
      .nonempty_o (ififo_nonempty)
`ifdef FORMAL
`ifdef BS_FORMAL_OUTPUT_PATH
      ,
      .f_mem_o      (f_iq_mem),
      .f_rptr_o     (f_iq_rptr),
      .f_mid_valid_o(f_iq_mid_valid),
      .f_mid_data_o (f_iq_mid)
`endif
`endif
  );

  bs_crc32 u_crc (
      .clk   (clk),
      .rst_n (rst_n),
      .init_i(crc_init_q),
      .en_i  (crc_en_q),
      .data_i(out_data_o),
      .crc_o (crc),
      .busy_o(crc_busy)
  );

  assign busy_o = in_record_q | out_valid_o | ififo_nonempty;

  always @(posedge clk) begin
    if (!rst_n) begin
      in_drop_frame_q <= 1'b0;
      in_dropped_q    <= {DROP_W{1'b0}};
      in_drop_flag_q  <= 1'b0;
      seq_active_q    <= 1'b0;
      seq_kind_q      <= BS_ITEM_HEADER;
      wcnt_q          <= 3'd0;
      cur_q           <= {PAYLOAD_W{1'b0}};
      in_record_q     <= 1'b0;
      rec_drop_q      <= 1'b0;
      thr_hdr_q       <= ADD_HDR;
      thr_hdr_sv_q    <= ADD_HDR + 1'b1;
      thr_reg_q       <= ADD_REG;
      thr_reg_sv_q    <= ADD_REG + 1'b1;
      region_count_q  <= 32'd0;
      room_hdr_q      <= 1'b0;  // no take in the clock after reset: the item FIFO is empty
      room_hdr_m1_q   <= 1'b0;
      room_reg_q      <= 1'b0;
      room_reg_m1_q   <= 1'b0;
      out_accept_q    <= 1'b0;
      drop_count_q    <= {DROP_W{1'b0}};
      drop_flag_q     <= 1'b0;
      drop_total_q    <= {DROP_W{1'b0}};
      crc_init_q      <= 1'b0;
      crc_en_q        <= 1'b0;
      out_valid_o     <= 1'b0;
      out_data_o      <= 32'd0;
      out_last_o      <= 1'b0;
      rec_drop_o      <= 2'd0;
      region_drop_o   <= 2'd0;
      record_done_o   <= 1'b0;
      record_flags_o  <= {FLAGS_W{1'b0}};
    end else begin
      // enqueue side
      if (item_valid_i && item_kind_i == BS_ITEM_HEADER) begin
        in_drop_frame_q <= ~ififo_room2;
        in_dropped_q    <= {DROP_W{1'b0}};
        in_drop_flag_q  <= 1'b0;
      end else if (in_reg_drop) begin
        if (in_dropped_q != DROP_MAX) in_dropped_q <= in_dropped_q + 1'b1;
        in_drop_flag_q <= 1'b1;
      end else if (item_valid_i && item_kind_i == BS_ITEM_TRAILER) begin
        in_drop_frame_q <= 1'b0;
      end
      // serializer: take an item. The item is loaded whenever one is taken, committed or not,
      // so that the room decision does not drive the PAYLOAD_W-bit register's enable (a dropped
      // item's payload is never emitted: seq_active_q stays low until the next commit reloads).
      if (can_take) begin
        seq_kind_q <= head_kind;
        wcnt_q     <= 3'd0;
        cur_q      <= head_payload;
      end
      if (commit_hdr) begin
        seq_active_q   <= 1'b1;
        in_record_q    <= 1'b1;
        rec_drop_q     <= 1'b0;
        region_count_q <= 32'd0;
        drop_count_q   <= {DROP_W{1'b0}};
        drop_flag_q    <= 1'b0;
      end else if (take_hdr) begin
        rec_drop_q  <= 1'b1;
        in_record_q <= 1'b0;
      end
      if (commit_reg) begin
        seq_active_q   <= 1'b1;
        region_count_q <= region_count_q + 32'd1;
      end
      if (out_reg_drop) begin
        if (drop_count_q != DROP_MAX) drop_count_q <= drop_count_q + 1'b1;
        drop_flag_q <= 1'b1;
      end
      if (commit_trl) begin
        seq_active_q <= 1'b1;
      end else if (take_trl) begin
        rec_drop_q <= 1'b0;
      end
      room_hdr_q    <= room_hdr_now;
      room_hdr_m1_q <= room_hdr_m1_now;
      room_reg_q    <= room_reg_now;
      room_reg_m1_q <= room_reg_m1_now;
      out_accept_q  <= out_accept;
      // committed words: reserved at commit, leave when the selector takes them
      thr_hdr_q    <= thr_hdr_d;
      thr_hdr_sv_q <= thr_hdr_sv_d;
      thr_reg_q    <= thr_reg_d;
      thr_reg_sv_q <= thr_reg_sv_d;
      // serializer: emit a word
      if (load) begin
        out_valid_o <= 1'b1;
        out_data_o  <= word;
        out_last_o  <= is_t3;
        wcnt_q      <= wcnt_q + 3'd1;
        if (last_of_item) seq_active_q <= 1'b0;
        if (is_t3) in_record_q <= 1'b0;
      end else if (out_accept) begin
        out_valid_o <= 1'b0;
      end
      drop_total_q <= drop_sum[DROP_W] ? DROP_MAX : drop_sum[DROP_W-1:0];
      crc_init_q   <= load & (seq_kind_q == BS_ITEM_HEADER) & (wcnt_q == 3'd0);
      crc_en_q     <= load & ~is_t3;
      // events
      rec_drop_o     <= {1'b0, in_hdr_drop} + {1'b0, take_hdr & ~room_hdr};
      region_drop_o  <= {1'b0, in_reg_drop} + {1'b0, out_reg_drop};
      record_done_o  <= load & is_t3;
      record_flags_o <= trl_flags;
    end
  end

`ifdef FORMAL
  // Formal properties (testbenches/formal/run.sh record_builder: this module with the real
  // bs_data_selector and output bs_fifo after it, docs/results/verification.md "Formal checks").
  reg f_past_valid = 1'b0;
  always @(posedge clk) f_past_valid <= 1'b1;
  always @(*) if (!f_past_valid) assume (!rst_n);

  // The labeler's item contract (docs/architecture.md 2.2): per frame one HEADER, its REGIONs,
  // one TRAILER, never interleaved; no kind 3; m00 of a region at most 2^22 (interfaces.md
  // 2.1, "Framing without the trailer count"). Assumed when the record builder is proven
  // without the labeler, asserted where the labeler drives it.
  reg f_item_in = 1'b0;  // a HEADER was sent, its TRAILER not yet
  always @(posedge clk)
    if (!rst_n) f_item_in <= 1'b0;
    else if (item_valid_i) f_item_in <= (item_kind_i != BS_ITEM_TRAILER);
  localparam [`BS_M00_BITS-1:0] F_M00_MAX = 23'd1 << 22;
  wire f_item_ok = !item_valid_i ||
      (item_kind_i == BS_ITEM_HEADER && !f_item_in) ||
      (item_kind_i == BS_ITEM_REGION && f_item_in && item_m00_i <= F_M00_MAX) ||
      (item_kind_i == BS_ITEM_TRAILER && f_item_in);
  always @(*)
    if (f_past_valid && rst_n) begin
`ifdef BS_RECORD_BUILDER_STANDALONE
      assume (f_item_ok);
`else
      assert (f_item_ok);
`endif
    end

  // The record stream on the output (the words the selector takes), followed by a monitor of
  // the record format of docs/interfaces.md 2.1: H0 = SYNC_HEADER, H1..H3, then entries of 5
  // words whose first word (m00) is at most 2^22, then T0 = SYNC_TRAILER, T1 = the number of
  // entries before it, T2 with flag bits 15:4 clear and REGIONS_DROPPED set when
  // dropped_regions is not 0, T3 the record's only word with last.
  localparam [2:0] F_IDLE = 3'd0, F_HDR = 3'd1, F_BOUND = 3'd2, F_ENTRY = 3'd3, F_TRL = 3'd4;
  reg [2:0] f_phase = F_IDLE;
  reg [2:0] f_k = 3'd0;  // the word's index within its header, entry or trailer
  reg [31:0] f_entries = 32'd0;  // as wide as T1: a record may have 256 entries or more
  always @(posedge clk) begin
    if (!rst_n) begin
      f_phase <= F_IDLE;
      f_k <= 3'd0;
      f_entries <= 32'd0;
    end else if (out_accept) begin
      f_k <= f_k + 3'd1;
      case (f_phase)
        F_IDLE: begin
          f_phase <= F_HDR;
          f_k <= 3'd1;
          f_entries <= 32'd0;
        end
        F_HDR: if (f_k == 3'd3) f_phase <= F_BOUND;
        F_BOUND: begin
          f_k <= 3'd1;
          if (out_data_o == BS_SYNC_TRAILER) f_phase <= F_TRL;
          else begin
            f_phase <= F_ENTRY;
            f_entries <= f_entries + 32'd1;
          end
        end
        F_ENTRY: if (f_k == 3'd4) f_phase <= F_BOUND;
        default: if (f_k == 3'd3) f_phase <= F_IDLE;
      endcase
    end
  end

  always @(posedge clk) begin
    if (f_past_valid && rst_n && $past(rst_n)) begin
      // a word stays valid and stable until the selector takes it
      if ($past(out_valid_o && !sel_ready_i))
        assert (out_valid_o && $stable(out_data_o) && $stable(out_last_o));
    end
    if (f_past_valid && rst_n) begin
      // the registered room test never claims room the test of this clock would not find
      if (take_hdr) assert (!room_hdr || room_hdr_now);
      if (take_reg) assert (!room_reg || room_reg_now);
      // a committed word always has its room: the output FIFO never overflows
      assert (free_ext + 1 + NEED_REG >= thr_reg_q + {{(FREE_WIDTH + 1) {1'b0}}, sel_valid_i});
      // the thresholds stay base + need
      assert (thr_hdr_q == thr_reg_q + NEED_HDR - NEED_REG);
      assert (thr_hdr_sv_q == thr_hdr_q + 1 && thr_reg_sv_q == thr_reg_q + 1);
      // the record format, word by word
      if (out_valid_o) begin
        assert (out_last_o == (f_phase == F_TRL && f_k == 3'd3));
        case (f_phase)
          F_IDLE: assert (out_data_o == BS_SYNC_HEADER);
          F_BOUND: assert (out_data_o == BS_SYNC_TRAILER || out_data_o <= {9'd0, F_M00_MAX});
          F_TRL: begin
            if (f_k == 3'd1) assert (out_data_o == f_entries);
            if (f_k == 3'd2) begin
              assert (out_data_o[15:FLAGS_W] == 0);
              if (out_data_o[31:16] != 16'd0) assert (out_data_o[BS_FLAG_REGIONS_DROPPED]);
            end
          end
          default: ;
        endcase
      end
      // reachability: a whole record taken; an entry taken
      cover (out_accept && out_last_o);
      cover (out_accept && f_phase == F_ENTRY);
      // no record word outside an image frame's hold: the selector never takes one then
      if (hold_i) assert (!out_accept);
    end
  end

`ifdef BS_FORMAL_OUTPUT_PATH
  // k-induction invariants of the output path (run.sh record_builder_proof defines
  // BS_FORMAL_OUTPUT_PATH). The format monitor counts the words taken; the serializer's
  // (seq_kind_q, wcnt_q) is the next word to load, one word ahead of the monitor while the
  // output register holds a word. So: the serializer's position, read as a monitor position,
  // is the monitor's own (output register empty), or the monitor's after taking that word.
  assign f_phase_o = f_phase;
  reg [2:0] f_ld_phase, f_ld_k;  // the next load as a monitor position
  always @(*) begin
    f_ld_k = wcnt_q;
    if (!seq_active_q) f_ld_phase = in_record_q ? F_BOUND : F_IDLE;
    else if (seq_kind_q == BS_ITEM_HEADER) f_ld_phase = (wcnt_q == 3'd0) ? F_IDLE : F_HDR;
    else if (seq_kind_q == BS_ITEM_REGION) f_ld_phase = (wcnt_q == 3'd0) ? F_BOUND : F_ENTRY;
    else f_ld_phase = (wcnt_q == 3'd0) ? F_BOUND : F_TRL;
  end
  reg [2:0] f_nx_phase, f_nx_k;  // the monitor's position after taking the output word
  always @(*) begin
    f_nx_k = f_k + 3'd1;
    f_nx_phase = f_phase;
    case (f_phase)
      F_IDLE: begin
        f_nx_phase = F_HDR;
        f_nx_k = 3'd1;
      end
      F_HDR: if (f_k == 3'd3) f_nx_phase = F_BOUND;
      F_BOUND: begin
        f_nx_k = 3'd1;
        f_nx_phase = (out_data_o == BS_SYNC_TRAILER) ? F_TRL : F_ENTRY;
      end
      F_ENTRY: if (f_k == 3'd4) f_nx_phase = F_BOUND;
      default: if (f_k == 3'd3) f_nx_phase = F_IDLE;
    endcase
  end
  // words committed but not loaded: the rest of the item being emitted, and the trailer
  // reserved at its header's commit until the trailer itself is being emitted
  wire [FREE_WIDTH+1:0] f_item_left = !seq_active_q ? 0 :
      (((seq_kind_q == BS_ITEM_REGION) ? 3'd5 : 3'd4) - wcnt_q);
  wire [FREE_WIDTH+1:0] f_owed = f_item_left +
      ((in_record_q && !(seq_active_q && seq_kind_q == BS_ITEM_TRAILER)) ? 4 : 0);
  wire [2:0] f_acc_phase = out_valid_o ? f_nx_phase : f_phase;  // after the word in the register
  wire f_r0_pending = seq_active_q && seq_kind_q == BS_ITEM_REGION &&
      (wcnt_q == 3'd0 || (wcnt_q == 3'd1 && out_valid_o));
  function f_trl_flag_ok;  // a TRAILER payload: dropped_regions != 0 only with its flag
    input [PAYLOAD_W-1:0] payload;
    f_trl_flag_ok = (payload[TRL_DROPPED_LSB+:DROP_W] == 0) ||
        payload[TRL_FLAGS_LSB+BS_FLAG_REGIONS_DROPPED];
  endfunction
  // the item contract over the queue: the output register, the read register, then the RAM's
  // words from the read pointer on; f_q_in = "inside a frame" after each item
  reg f_q_in, f_q_ok;
  reg [ITEM_W-1:0] f_q_item;
  reg [IAW-1:0] f_q_addr;
  integer f_q_i;
  task f_q_step;
    input [ITEM_W-1:0] item;
    begin
      case (item[ITEM_W-1:PAYLOAD_W])
        BS_ITEM_HEADER: begin
          f_q_ok = f_q_ok && !f_q_in;
          f_q_in = 1'b1;
        end
        BS_ITEM_REGION: f_q_ok = f_q_ok && f_q_in && item[REG_M00_LSB+:`BS_M00_BITS] <= F_M00_MAX;
        BS_ITEM_TRAILER: begin
          f_q_ok = f_q_ok && f_q_in && f_trl_flag_ok(item[PAYLOAD_W-1:0]);
          f_q_in = 1'b0;
        end
        default: f_q_ok = 1'b0;
      endcase
    end
  endtask
  always @(*) begin
    f_q_in = (in_record_q && !(seq_active_q && seq_kind_q == BS_ITEM_TRAILER)) || rec_drop_q;
    f_q_ok = 1'b1;
    if (ififo_valid) f_q_step(ififo_data);
    if (f_iq_mid_valid) f_q_step(f_iq_mid);
    for (f_q_i = 0; f_q_i < ITEM_FIFO_DEPTH; f_q_i = f_q_i + 1) begin
      f_q_addr = f_iq_rptr + f_q_i[IAW-1:0];
      f_q_item = f_iq_mem[f_q_addr*ITEM_W+:ITEM_W];
      if (f_q_i < ififo_count) f_q_step(f_q_item);
    end
  end
  wire [2:0] f_acc_k = out_valid_o ? f_nx_k : f_k;
  always @(posedge clk) begin
    if (f_past_valid && rst_n) begin
      assert (f_ld_phase == f_acc_phase);
      if (f_ld_phase == F_HDR || f_ld_phase == F_ENTRY || f_ld_phase == F_TRL)
        assert (f_ld_k == f_acc_k);
      if (f_phase == F_HDR || f_phase == F_TRL) assert (f_k >= 3'd1 && f_k <= 3'd3);
      if (f_phase == F_ENTRY) assert (f_k >= 3'd1 && f_k <= 3'd4);
      // an item is emitted only inside a record; it never runs past its last word
      if (seq_active_q) begin
        assert (in_record_q && seq_kind_q != 2'd3);
        assert (wcnt_q <= ((seq_kind_q == BS_ITEM_REGION) ? 3'd4 : 3'd3));
      end
      // the room accounting: thr_reg_q is base + 5, base = the words committed but not yet in
      // the selector (those still to load, the trailer reserved with its header, the output
      // register); the output FIFO's free words cover them and the selector's word
      assert (thr_reg_q == NEED_REG + f_owed + {{(FREE_WIDTH + 1) {1'b0}}, out_valid_o});
      assert (free_ext >= f_owed + {{(FREE_WIDTH + 1) {1'b0}}, out_valid_o} +
                          {{(FREE_WIDTH + 1) {1'b0}}, sel_valid_i});
      // the queue keeps a slot for the open frame's TRAILER (a HEADER or REGION is queued only
      // with two free); a frame is dropped at the queue only between its HEADER and TRAILER
      if (f_item_in && !in_drop_frame_q) assert (ififo_free != 0);
      if (!f_item_in) assert (!in_drop_frame_q);
      // the items queued, oldest first, follow the item contract from the serializer's state
      // (in a record, or discarding a dropped one: REGIONs and a TRAILER come first; else a
      // HEADER) to the enqueue side's (a frame open and not dropped: its TRAILER is still to
      // come), and the queued regions have the contract's m00
      assert (f_q_ok && f_q_in == (f_item_in && !in_drop_frame_q));
      assert (!(in_record_q && rec_drop_q));
      // the regions committed in this record are the entries taken (the monitor counts R0
      // words) and the one whose R0 is still to load or in the output register
      if (f_phase != F_IDLE) assert (region_count_q == f_entries + {31'd0, f_r0_pending});
      // an image frame owns the output only when no record was in progress at its start (the
      // selector's rule), and no item is taken while it does
      if (hold_i) assert (!in_record_q && !out_valid_o);
      // REGIONS_DROPPED is set wherever a dropped-regions count is not 0: the enqueue side's
      // and the output side's counters, every queued TRAILER, the trailer being emitted; its
      // registered dropped_regions is the sum of the two from T1 on (cur_q and drop_count_q do
      // not change while an item is emitted)
      if (in_dropped_q != 0) assert (in_drop_flag_q);
      if (drop_count_q != 0) assert (drop_flag_q);
      if (seq_active_q && seq_kind_q == BS_ITEM_TRAILER) begin
        assert (f_trl_flag_ok(cur_q));
        if (wcnt_q != 3'd0)
          assert (drop_total_q == (drop_sum[DROP_W] ? DROP_MAX : drop_sum[DROP_W-1:0]));
      end
      // a region being emitted has the m00 of the item contract
      if (seq_active_q && seq_kind_q == BS_ITEM_REGION) assert (cur_q[REG_M00_LSB+:`BS_M00_BITS] <= F_M00_MAX);
    end
  end
`endif
`endif

endmodule

`default_nettype wire
