// bs_crc32: CRC-32 (zlib / IEEE 802.3, reflected polynomial BS_CRC_POLY_REFL) of one 32-bit
// word per clock, the word taken as its 4 little-endian bytes, least significant bit first.
//
// Why a module of its own: the record builder folds every record word H0 .. T2 into the CRC as
// it emits it, and the trailer's last word is crc_o ^ BS_CRC_XOROUT. The 32 unrolled bit steps
// of crc32_word below are one level of XOR trees after synthesis (the "parallel" form).
//
// C++ twin: blinkspot::model::bs_crc32; equal to record.hpp's crc32_update_word.
`default_nettype none

module bs_crc32 (
    input  wire        clk,
    input  wire        rst_n,
    input  wire        init_i,  // start from BS_CRC_INIT (with en_i: fold data_i into it)
    input  wire        en_i,    // fold data_i into the CRC
    input  wire [31:0] data_i,
    output reg  [31:0] crc_o    // the CRC register (not yet XORed with BS_CRC_XOROUT)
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

  wire [31:0] base = init_i ? BS_CRC_INIT : crc_o;

  always @(posedge clk) begin
    if (!rst_n) crc_o <= BS_CRC_INIT;
    else if (en_i) crc_o <= crc32_word(base, data_i);
    else if (init_i) crc_o <= BS_CRC_INIT;
  end

endmodule

`default_nettype wire
