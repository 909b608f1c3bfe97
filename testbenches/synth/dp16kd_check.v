// dp16kd_check: a self-check of dp16kd_sim.v (scripts/gatesim.sh DP16KD_CHECK=1): RAMs in every
// width that Yosys maps to DP16KD (x1, x2, x4, x9, x18, 36-bit simple dual port), each with a
// non-zero initial content, a registered read with a read enable and the read-during-write
// rule of bs_sdp_ram (no_rw_check, old data). dp16kd_check_tb drives them with pseudo-random
// addresses (narrow address ranges too, so that reads hit the addresses being written) and
// writes every read word, so that the RTL and its synthesized netlist can be compared. Three
// more RAMs (x18, x4, x9) register their read data a second time, for the REGMODE OUTREG that
// scripts/ecp5_outreg.py sets (gatesim.sh runs it on this netlist: two of them must be
// absorbed, the x9 one, whose second register has a reset, not).
`default_nettype none

`ifndef DP16KD_CHECK_NETLIST  // the RTL (else the synthesized netlist of dp16kd_check is compiled)
module dp16kd_check_ram #(
    parameter integer DW = 9,
    parameter integer AW = 11,
    parameter integer SEED = 1
) (
    input  wire          clk,
    input  wire          we,
    input  wire [AW-1:0] wa,
    input  wire [DW-1:0] wd,
    input  wire          re,
    input  wire [AW-1:0] ra,
    output reg  [DW-1:0] rd
);
  (* no_rw_check *)
  reg [DW-1:0] mem[0:(1<<AW)-1];
  integer i;
  initial begin
    for (i = 0; i < (1 << AW); i = i + 1) mem[i] = (i * 37 + SEED) ^ (i << 5) ^ (i >> 3) ^ (SEED << 7);
    rd = 0;
  end
  always @(posedge clk) if (we) mem[wa] <= wd;
  always @(posedge clk) if (re) rd <= mem[ra];
endmodule

// dp16kd_check_ram2: the same RAM with its read data registered a second time in the fabric,
// the register that scripts/ecp5_outreg.py moves into the DP16KD's output register (REGMODE
// OUTREG, OCE = ce) unless it has a reset (RST = 1: a synchronous reset, which the pass
// refuses, so that register stays a flip-flop)
module dp16kd_check_ram2 #(
    parameter integer DW = 9,
    parameter integer AW = 11,
    parameter integer SEED = 1,
    parameter integer RST = 0
) (
    input  wire          clk,
    input  wire          we,
    input  wire [AW-1:0] wa,
    input  wire [DW-1:0] wd,
    input  wire          re,
    input  wire [AW-1:0] ra,
    input  wire          ce,   // the second register's clock enable
    input  wire          rst,  // its synchronous reset (RST = 1 only)
    output reg  [DW-1:0] rd2
);
  wire [DW-1:0] rd;
  dp16kd_check_ram #(.DW(DW), .AW(AW), .SEED(SEED)) u_ram (clk, we, wa, wd, re, ra, rd);
  initial rd2 = {DW{1'b0}};  // as the flip-flop (REGSET RESET) and the output register start
  always @(posedge clk)
    if (RST != 0 && rst) rd2 <= {DW{1'b0}};
    else if (ce) rd2 <= rd;
endmodule

module dp16kd_check (
    input  wire        clk,
    input  wire [63:0] r,  // random bits
    output wire [100:0] q
);
  // every RAM gets its own slice of the random bits; small address ranges (mask) make
  // read/write collisions frequent
  wire [13:0] wa = r[13:0], ra = r[29:16] & (r[62] ? 14'h3fff : 14'h0007) | (r[62] ? 14'd0 : r[13:0] & 14'h3ff8);
  dp16kd_check_ram #(.DW(1),  .AW(14), .SEED(3)) u1  (clk, r[30], wa,       r[32],    r[31], ra,       q[0]);
  dp16kd_check_ram #(.DW(2),  .AW(13), .SEED(5)) u2  (clk, r[33], wa[12:0], r[35:34], r[36], ra[12:0], q[2:1]);
  dp16kd_check_ram #(.DW(4),  .AW(12), .SEED(7)) u4  (clk, r[37], wa[11:0], r[41:38], r[42], ra[11:0], q[6:3]);
  dp16kd_check_ram #(.DW(9),  .AW(11), .SEED(9)) u9  (clk, r[43], wa[10:0], r[52:44], r[53], ra[10:0], q[15:7]);
  dp16kd_check_ram #(.DW(18), .AW(10), .SEED(11)) u18 (clk, r[54], wa[9:0], {r[63:46]}, r[55], ra[9:0], q[33:16]);
  dp16kd_check_ram #(.DW(36), .AW(9),  .SEED(13)) u36 (clk, r[56], wa[8:0], {r[63:28]}, r[57], ra[8:0], q[69:34]);
  // REGMODE OUTREG after scripts/ecp5_outreg.py: x18 with a clock enable, x4 without one; the
  // x9 one has a reset on its second register and is left alone by the pass
  dp16kd_check_ram2 #(.DW(18), .AW(10), .SEED(15)) u18o (clk, r[58], wa[9:0], r[53:36], r[59], ra[9:0], r[60], 1'b0, q[87:70]);
  dp16kd_check_ram2 #(.DW(4),  .AW(12), .SEED(17)) u4o  (clk, r[61], wa[11:0], r[19:16], r[47], ra[11:0], 1'b1, 1'b0, q[91:88]);
  dp16kd_check_ram2 #(.DW(9),  .AW(11), .SEED(19), .RST(1)) u9r (clk, r[63], wa[10:0], r[27:19], r[50], ra[10:0], r[51], r[52], q[100:92]);
endmodule
`endif

`ifndef SYNTHESIS
module dp16kd_check_tb;
  reg clk = 1'b0;
  reg [63:0] r = 64'h0123456789abcdef;
  wire [100:0] q;
  dp16kd_check dut (.clk(clk), .r(r), .q(q));
  integer n, fout;
  reg [1023:0] out_name;
  initial begin
    if (!$value$plusargs("out=%s", out_name)) out_name = "dp16kd_check.txt";
    fout = $fopen(out_name, "w");
    for (n = 0; n < 20000; n = n + 1) begin
      #1 clk = 1'b1;
      #1 clk = 1'b0;
      $fwrite(fout, "%h\n", q);
      r = {r[62:0], r[63] ^ r[62] ^ r[60] ^ r[59]};  // 64-bit LFSR, one step
      r = {r[62:0], r[63] ^ r[62] ^ r[60] ^ r[59]};
      r = r ^ (r << 13) ^ (r >> 7);
    end
    $fclose(fout);
    $finish;
  end
endmodule
`endif

`default_nettype wire
