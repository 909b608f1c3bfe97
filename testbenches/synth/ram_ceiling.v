// ram_ceiling: the fastest clock that an inferred block RAM allows on ECP5 with the open tools
// (scripts/ram_ceiling.sh places it with nextpnr-ecp5 and prints the Fmax of each variant).
//
// Why: Yosys (0.23 and 0.70, YosysHQ/yosys#5814) maps bs_sdp_ram to a DP16KD without its
// output register (REGMODE NOREG), whose clock-to-output is 4.26 ns on speed grade 8. Every
// path that starts at a RAM's read data pays that before any routing or logic, so this module
// measures the two shapes blinkspot's labeler uses, with nothing else on the chip:
//   default:      read data straight into a fabric register (the best any design can do);
//   ADDRESS_MUX:  read data through one 2:1 multiplexer into another RAM's read address (the
//                 labeler's list read -> label select -> P_a address).
// SECOND_REGISTER (with either): every read data is registered once more in the fabric before
// it is used (`*_rdata_r`, one clock later), the RTL a design needs so that
// scripts/ecp5_outreg.py can move that register into the DP16KD (REGMODE OUTREG); the paths
// above then start at the block's output register.
// Not part of blinkspot_top; synthesis experiment only.
`default_nettype none

module ram_ceiling #(
    parameter integer DATA_WIDTH = 18,  // one DP16KD word at 1024 words
    parameter integer ADDR_WIDTH = 10   // 1024 words
) (
    input  wire                  clk,
    input  wire                  we_i,
    input  wire [ADDR_WIDTH-1:0] addr_i,
    input  wire [DATA_WIDTH-1:0] data_i,
    input  wire                  sel_i,   // ADDRESS_MUX: which half of a's word addresses b
    output reg  [DATA_WIDTH-1:0] data_o
);
  initial begin
    if (DATA_WIDTH < 2 * ADDR_WIDTH - 2) begin
      $display("ram_ceiling: DATA_WIDTH must hold two overlapping addresses");
      $finish;
    end
  end

  wire [DATA_WIDTH-1:0] a_rdata, b_rdata;
  // initial values: the netlist's flip-flops start at 0 (REGSET RESET), and so does the RTL, so
  // that the two can be compared clock by clock from the start (ram_ceiling_tb.v)
  reg  [ADDR_WIDTH-1:0] a_raddr_q = {ADDR_WIDTH{1'b0}};
  reg  [DATA_WIDTH-1:0] a_rdata_q = {DATA_WIDTH{1'b0}}, b_rdata_q = {DATA_WIDTH{1'b0}};
  initial data_o = {DATA_WIDTH{1'b0}};

  // the read data as the rest of the module uses it
  wire [DATA_WIDTH-1:0] a_rd, b_rd;
`ifdef SECOND_REGISTER
  reg [DATA_WIDTH-1:0] a_rdata_r = {DATA_WIDTH{1'b0}}, b_rdata_r = {DATA_WIDTH{1'b0}};
  always @(posedge clk) begin
    a_rdata_r <= a_rdata;
    b_rdata_r <= b_rdata;
  end
  assign a_rd = a_rdata_r;
  assign b_rd = b_rdata_r;
`else
  assign a_rd = a_rdata;
  assign b_rd = b_rdata;
`endif

  bs_sdp_ram #(
      .DATA_WIDTH(DATA_WIDTH),
      .ADDR_WIDTH(ADDR_WIDTH)
  ) u_a (
      .clk    (clk),
      .we_i   (we_i),
      .waddr_i(addr_i),
      .wdata_i(data_i),
      .re_i   (1'b1),
      .raddr_i(a_raddr_q),
      .rdata_o(a_rdata)
  );

`ifdef ADDRESS_MUX
  // verilator lint_off UNUSEDSIGNAL
  wire [ADDR_WIDTH-1:0] b_raddr = sel_i ? a_rd[ADDR_WIDTH-1:0] : a_rd[DATA_WIDTH-1-:ADDR_WIDTH];
  // verilator lint_on UNUSEDSIGNAL
`else
  // verilator lint_off UNUSEDSIGNAL
  wire unused_sel = sel_i;  // the registered variant has no multiplexer
  // verilator lint_on UNUSEDSIGNAL
  wire [ADDR_WIDTH-1:0] b_raddr = a_rdata_q[ADDR_WIDTH-1:0];
`endif

  bs_sdp_ram #(
      .DATA_WIDTH(DATA_WIDTH),
      .ADDR_WIDTH(ADDR_WIDTH)
  ) u_b (
      .clk    (clk),
      .we_i   (we_i),
      .waddr_i(addr_i),
      .wdata_i(data_i ^ a_rdata_q),
      .re_i   (1'b1),
      .raddr_i(b_raddr),
      .rdata_o(b_rdata)
  );

  always @(posedge clk) begin
    a_rdata_q <= a_rd;
    b_rdata_q <= b_rd;
    a_raddr_q <= b_rdata_q[ADDR_WIDTH-1:0] ^ addr_i;
    data_o    <= b_rdata_q;
  end

endmodule

`default_nettype wire
