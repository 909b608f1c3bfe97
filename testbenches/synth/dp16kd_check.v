// dp16kd_check: a self-check of dp16kd_sim.v (scripts/gatesim.sh DP16KD_CHECK=1): RAMs in every
// width that Yosys maps to DP16KD (x1, x2, x4, x9, x18, 36-bit simple dual port), each with a
// non-zero initial content, a registered read with a read enable and the read-during-write
// rule of bs_sdp_ram (no_rw_check, old data). dp16kd_check_tb drives them with pseudo-random
// addresses (narrow address ranges too, so that reads hit the addresses being written) and
// writes every read word, so that the RTL and its synthesized netlist can be compared.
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

module dp16kd_check (
    input  wire        clk,
    input  wire [63:0] r,  // random bits
    output wire [69:0] q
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
endmodule
`endif

`ifndef SYNTHESIS
module dp16kd_check_tb;
  reg clk = 1'b0;
  reg [63:0] r = 64'h0123456789abcdef;
  wire [69:0] q;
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
