// bs_crc32: CRC-32 (zlib / IEEE 802.3, reflected polynomial BS_CRC_POLY_REFL) of one 32-bit
// word per clock, the word taken as its 4 little-endian bytes, least significant bit first.
//
// Why a module of its own: the record builder folds every record word H0 .. T2 into the CRC as
// it emits it, and the trailer's last word is crc_o ^ BS_CRC_XOROUT.
//
// Why two stages: the 32 unrolled bit steps of crc32_word are linear over GF(2) in the CRC and
// the word together, so crc32_word(c, d) = crc32_word(c, 0) ^ crc32_word(0, d). The word's share
// is registered first (data_q, from the record builder's output register), and the next clock
// folds it into the CRC register: each stage is one XOR tree of about 16 inputs (3 LUT4 levels)
// instead of one tree over both plus the init and enable multiplexers (7 levels, 7.1 ns on
// ECP5 speed 8 in the single-stage version, ~141 MHz out of context). A word taken at clock t is
// in crc_o after the edge ending clock t + 1; busy_o is high in clock t + 1. init_i (with en_i:
// the word is a record's first) loads BS_CRC_INIT in clock t, so that the fold at t + 1 starts
// from it; the record builder never restarts the CRC while a fold is pending (asserted below).
//
// C++ twin: blinkspot::model::bs_crc32; equal to record.hpp's crc32_update_word.
`default_nettype none

module bs_crc32 (
    input  wire        clk,
    input  wire        rst_n,
    input  wire        init_i,  // restart from BS_CRC_INIT (with en_i: data_i is folded into it)
    input  wire        en_i,    // fold data_i into the CRC (in crc_o one clock later)
    input  wire [31:0] data_i,
    output reg  [31:0] crc_o,   // the CRC register (not yet XORed with BS_CRC_XOROUT)
    output reg         busy_o   // a word taken in the clock before is being folded
);
  // verilator lint_off UNUSEDPARAM
`include "bs_defs.vh"
  // verilator lint_on UNUSEDPARAM

  function [31:0] crc32_word;
    input [31:0] crc;
    input [31:0] data;
    integer i;
    reg [31:0] c;
    begin
      c = crc;
      for (i = 0; i < 32; i = i + 1) begin
        if (c[0] ^ data[i]) c = (c >> 1) ^ BS_CRC_POLY_REFL;
        else c = c >> 1;
      end
      crc32_word = c;
    end
  endfunction

  // Row b of the fold's two matrices: the CRC bits (state) or word bits (data) whose XOR is bit
  // b of crc32_word(crc, 0) or crc32_word(0, data).
  // verilator lint_off UNUSEDSIGNAL
  function [31:0] fold_row;
    input integer b;  // (its low five bits)
    input integer data;  // 0: the state's matrix, 1: the word's
    integer j;
    reg [31:0] col;
    begin
      fold_row = 32'd0;
      for (j = 0; j < 32; j = j + 1) begin
        col = data != 0 ? crc32_word(32'd0, 32'd1 << j) : crc32_word(32'd1 << j, 32'd0);
        fold_row[j] = col[b];
      end
    end
  endfunction
  // verilator lint_on UNUSEDSIGNAL

  // The index of the n-th set bit of mask (from 0), or 32 if it has fewer.
  function integer nth_one;
    input [31:0] mask;
    input integer n;
    integer j, seen;
    begin
      nth_one = 32;
      seen = 0;
      for (j = 0; j < 32; j = j + 1) begin
        if (mask[j]) begin
          if (seen == n) nth_one = j;
          seen = seen + 1;
        end
      end
    end
  endfunction

  reg [31:0] data_q;  // crc32_word(0, the word taken): the word's share of the fold

`ifdef SYNTHESIS
  // For synthesis (Yosys defines SYNTHESIS), each bit of both stages is an XOR of at most TERMS
  // inputs (a matrix row has at most 17 ones; the fold adds the word's share): three LUT4
  // levels, the first two kept as nets so that the LUT mapping cannot merge them into wide-LUT
  // multiplexer chains (which it did: 5-7 levels). Simulators (Verilator, Icarus; Yosys's
  // formal reading) take the same function as crc32_word calls in the clocked block below,
  // evaluated only in the clocks that use them: Verilator evaluates continuous assignments in
  // every clock, and these 64 trees cost it 40 % of its clock rate. scripts/gatesim.sh checks
  // the trees (the netlist) against the C++ model.
  localparam integer TERMS = 20;
  localparam integer GROUPS = TERMS / 4;

  wire [31:0] fold_d;  // crc32_word(crc_o, 0) ^ data_q
  wire [31:0] share_d;  // crc32_word(0, data_i)

  genvar b, g;
  generate
    for (b = 0; b < 32; b = b + 1) begin : g_bit
      localparam [31:0] STATE_ROW = fold_row(b, 0);
      localparam [31:0] DATA_ROW = fold_row(b, 1);
      // the fold's terms: data_q[b], then the state bits of its row; the share's: the word bits
      wire [TERMS-1:0] fold_terms, share_terms;
      assign fold_terms[0] = data_q[b];
      assign share_terms[0] = 1'b0;
      for (g = 1; g < TERMS; g = g + 1) begin : g_term
        localparam integer SJ = nth_one(STATE_ROW, g - 1);
        localparam integer DJ = nth_one(DATA_ROW, g - 1);
        assign fold_terms[g] = SJ < 32 ? crc_o[SJ%32] : 1'b0;
        assign share_terms[g] = DJ < 32 ? data_i[DJ%32] : 1'b0;
      end
      (* keep *) wire [GROUPS-1:0] fold_l1, share_l1;
      for (g = 0; g < GROUPS; g = g + 1) begin : g_group
        assign fold_l1[g]  = ^fold_terms[4*g+:4];
        assign share_l1[g] = ^share_terms[4*g+:4];
      end
      (* keep *) wire fold_l2 = ^fold_l1[3:0];
      (* keep *) wire share_l2 = ^share_l1[3:0];
      assign fold_d[b]  = fold_l2 ^ fold_l1[4];
      assign share_d[b] = share_l2 ^ share_l1[4];
    end
  endgenerate
`define BS_CRC_FOLD fold_d
`define BS_CRC_SHARE share_d
`else
`define BS_CRC_FOLD (crc32_word(crc_o, 32'd0) ^ data_q)
`define BS_CRC_SHARE crc32_word(32'd0, data_i)
`endif

  always @(posedge clk) begin
    if (!rst_n) begin
      crc_o  <= BS_CRC_INIT;
      busy_o <= 1'b0;
      data_q <= 32'd0;
    end else begin
      if (busy_o) crc_o <= `BS_CRC_FOLD;
      else if (init_i) crc_o <= BS_CRC_INIT;
      busy_o <= en_i;
      if (en_i) data_q <= `BS_CRC_SHARE;
    end
  end

`ifdef FORMAL
  reg f_past_valid = 1'b0;
  always @(posedge clk) f_past_valid <= 1'b1;
  // The restart never falls on a pending fold, which it would lose.
  always @(posedge clk) if (f_past_valid && rst_n) assert (!(init_i && busy_o));
`endif

endmodule

`undef BS_CRC_FOLD
`undef BS_CRC_SHARE
`default_nettype wire
