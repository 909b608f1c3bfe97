// bs_sdp_ram: inferred simple dual-port RAM, one write port and one registered read port on
// one clock.
//
// Every memory of blinkspot is an instance of this module, so that there is one place where the
// RAM style that Yosys maps to ECP5 DP16KD / Xilinx RAMB18 lives (see
// ../shared/notes/toolchain.md: a single write port, same clock, `no_rw_check` so that no
// collision-bypass logic is added). Read-during-write to the same address returns the OLD
// data; the designs that use it never depend on the other case.
//
// C++ twin: blinkspot::model::bs_sdp_ram (cmodel/include/blinkspot/model/bs_sdp_ram.hpp).
`default_nettype none

module bs_sdp_ram #(
    parameter integer DATA_WIDTH = 16,  // bits per word
    parameter integer ADDR_WIDTH = 9    // 2**ADDR_WIDTH words
) (
    input  wire                  clk,
    // write port
    input  wire                  we_i,
    input  wire [ADDR_WIDTH-1:0] waddr_i,
    input  wire [DATA_WIDTH-1:0] wdata_i,
    // read port: rdata_o holds mem[raddr_i] from the cycle re_i was high
    input  wire                  re_i,
    input  wire [ADDR_WIDTH-1:0] raddr_i,
    output reg  [DATA_WIDTH-1:0] rdata_o
`ifdef FORMAL
`ifdef BS_FORMAL_RAM_PEEK
    ,
    // every word, word i at [i*DATA_WIDTH +: DATA_WIDTH] (formal only): k-induction
    // invariants on a RAM's contents (the cell accumulator's line buffer, the record
    // builder's item FIFO)
    output wire [DATA_WIDTH*(1<<ADDR_WIDTH)-1:0] f_mem_o
`endif
`endif
);

  // verilator lint_off UNUSEDPARAM
`include "bs_defs.vh"
  // verilator lint_on UNUSEDPARAM

  initial begin
    if (DATA_WIDTH < 1 || ADDR_WIDTH < 1) begin
      $display("bs_sdp_ram: DATA_WIDTH and ADDR_WIDTH must be at least 1");
      $finish;
    end
  end

  (* no_rw_check *)
  reg [DATA_WIDTH-1:0] mem_q[0:(1<<ADDR_WIDTH)-1];

  // Zero at start, up to BS_RAM_ZERO_INIT_MAX_WORDS words (bs_defs.vh says why not above: a
  // larger RAM's loop runs no iteration); BS_RAM_NO_ZERO_INIT leaves every RAM unset, for the
  // test that the design never reads a word it has not written. (A plain loop in an `initial`
  // block: Yosys maps the same netlist as before the limit, which a generate block did not.)
  integer i;
  initial begin
`ifndef BS_RAM_NO_ZERO_INIT
    for (i = 0; i < (1 << ADDR_WIDTH) && (1 << ADDR_WIDTH) <= BS_RAM_ZERO_INIT_MAX_WORDS; i = i + 1)
      mem_q[i] = {DATA_WIDTH{1'b0}};
`endif
    rdata_o = {DATA_WIDTH{1'b0}};
  end

  always @(posedge clk) begin
    if (we_i) mem_q[waddr_i] <= wdata_i;
  end

  always @(posedge clk) begin
    if (re_i) rdata_o <= mem_q[raddr_i];
  end

`ifdef FORMAL
`ifdef BS_FORMAL_RAM_PEEK
  genvar f_i;
  generate
    for (f_i = 0; f_i < (1 << ADDR_WIDTH); f_i = f_i + 1) begin : g_f_mem
      assign f_mem_o[f_i*DATA_WIDTH+:DATA_WIDTH] = mem_q[f_i];
    end
  endgenerate
`endif
`endif

endmodule

`default_nettype wire
