// bs_sdp_ram_pipelined: a timing-only stand-in for rtl/bs_sdp_ram.v (same module name and
// ports), used by scripts/labeler_ceiling.sh in a scratch copy of rtl/. NOT FUNCTIONAL in the
// design: it delays every read by one clock (and, with BS_CEILING_WRITE_REGISTER, every write),
// which the labeler's forwarding does not expect.
//
// Why it exists: it answers "how fast would the labeler's logic be if every block RAM were
// fully pipelined", without redesigning the labeler first. The second read register is what
// scripts/ecp5_outreg.py moves into the DP16KD's output register (REGMODE OUTREG), so the
// design's own read registers (s2_*, s4_pa_q, s6_pb_q, facc_q) become a fabric stage after the
// block RAM; the write register puts a flip-flop between the design's write logic and the RAM's
// data and address pins. What nextpnr then reports is the labeler's register-to-register logic
// alone (docs/labeler.md, Timing, "Session 19").
`default_nettype none

// (the stand-in keeps the real module's name, so that the labeler instantiates it unchanged)
/* verilator lint_off DECLFILENAME */
module bs_sdp_ram #(
    parameter integer DATA_WIDTH = 16,  // bits per word
    parameter integer ADDR_WIDTH = 9    // 2**ADDR_WIDTH words
) (
    input  wire                  clk,
    input  wire                  we_i,
    input  wire [ADDR_WIDTH-1:0] waddr_i,
    input  wire [DATA_WIDTH-1:0] wdata_i,
    input  wire                  re_i,
    input  wire [ADDR_WIDTH-1:0] raddr_i,
    output reg  [DATA_WIDTH-1:0] rdata_o
);

  // verilator lint_off UNUSEDPARAM
`include "bs_defs.vh"
  // verilator lint_on UNUSEDPARAM

  (* no_rw_check *)
  reg [DATA_WIDTH-1:0] mem_q[0:(1<<ADDR_WIDTH)-1];

  // the same initial contents as rtl/bs_sdp_ram.v (the DP16KD INITVALs: an equal netlist but
  // for the registers)
  integer i;
  initial begin
    for (i = 0; i < (1 << ADDR_WIDTH) && (1 << ADDR_WIDTH) <= BS_RAM_ZERO_INIT_MAX_WORDS; i = i + 1)
      mem_q[i] = {DATA_WIDTH{1'b0}};
    rdata_o = {DATA_WIDTH{1'b0}};
  end

  wire                  we;
  wire [ADDR_WIDTH-1:0] waddr;
  wire [DATA_WIDTH-1:0] wdata;
`ifdef BS_CEILING_WRITE_REGISTER
  reg                  we_q;
  reg [ADDR_WIDTH-1:0] waddr_q;
  reg [DATA_WIDTH-1:0] wdata_q;
  always @(posedge clk) begin
    we_q <= we_i;
    waddr_q <= waddr_i;
    wdata_q <= wdata_i;
  end
  assign we = we_q;
  assign waddr = waddr_q;
  assign wdata = wdata_q;
`else
  assign we = we_i;
  assign waddr = waddr_i;
  assign wdata = wdata_i;
`endif

  always @(posedge clk) begin
    if (we) mem_q[waddr] <= wdata;
  end

  // the RAM's read register, then the register that ecp5_outreg.py absorbs (no reset, the
  // read data's only load, always enabled)
  reg [DATA_WIDTH-1:0] rd_q;
  always @(posedge clk) begin
    if (re_i) rd_q <= mem_q[raddr_i];
  end
  always @(posedge clk) rdata_o <= rd_q;

endmodule
/* verilator lint_on DECLFILENAME */

`default_nettype wire
