// ram_ceiling_tb: drives testbenches/synth/ram_ceiling.v (its RTL, or a gate-level netlist of
// it) with pseudo-random write enables, addresses, data and selects for +clocks=N clocks
// (default 5000) and writes data_o after every clock to +out=FILE, so that scripts/ram_ceiling.sh
// can compare the netlist that scripts/ecp5_outreg.py changed with the RTL, clock by clock.
// Small address ranges half of the time, so that reads hit words being written.
`default_nettype none

module ram_ceiling_tb;
  reg clk = 1'b0;
  reg [63:0] r = 64'h0f1e2d3c4b5a6978;
  wire [17:0] data_o;
  wire [9:0] addr = r[40] ? r[9:0] : {7'd0, r[2:0]};
  ram_ceiling dut (
      .clk   (clk),
      .we_i  (r[10] | r[11]),
      .addr_i(addr),
      .data_i(r[29:12]),
      .sel_i (r[30]),
      .data_o(data_o)
  );
  integer n, clocks, fout;
  reg [1023:0] out_name;
  initial begin
    if (!$value$plusargs("out=%s", out_name)) out_name = "ram_ceiling.txt";
    if (!$value$plusargs("clocks=%d", clocks)) clocks = 5000;
    fout = $fopen(out_name, "w");
    for (n = 0; n < clocks; n = n + 1) begin
      #1 clk = 1'b1;
      #1 clk = 1'b0;
      $fwrite(fout, "%h\n", data_o);
      r = r ^ (r << 13);
      r = r ^ (r >> 7);
      r = r ^ (r << 17);
    end
    $fclose(fout);
    $finish;
  end
endmodule

`default_nettype wire
