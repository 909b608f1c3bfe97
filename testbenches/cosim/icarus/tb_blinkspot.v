// tb_blinkspot: Icarus Verilog testbench of blinkspot_top. Reads one line of input pins per
// clock from +stim=FILE (written by icarus_gen from the C++ model's driver), applies them,
// clocks, and writes the output pins after the clock to +out=FILE, in the format of the
// model's expected file, which run_icarus.sh compares line by line.
`timescale 1ns / 1ps
`default_nettype none

module tb_blinkspot #(
    parameter integer MAX_WIDTH  = 512,  // the build under test (run_icarus.sh sets them with -P)
    parameter integer MAX_HEIGHT = 512
);
  reg         clk = 1'b0;
  reg         rst_n = 1'b0;
  reg  [31:0] s_tdata = 32'd0;
  reg         s_tvalid = 1'b0, s_tuser = 1'b0, s_tlast = 1'b0;
  reg         m_tready = 1'b0;
  reg  [ 7:0] awaddr = 8'd0, araddr = 8'd0;
  reg         awvalid = 1'b0, wvalid = 1'b0, bready = 1'b0, arvalid = 1'b0, rready = 1'b0;
  reg  [31:0] wdata = 32'd0;
  reg  [ 3:0] wstrb = 4'd0;
  wire [31:0] m_tdata, rdata;
  wire        m_tvalid, m_tlast, s_tready, awready, wready, bvalid, arready, rvalid;
  wire [ 0:0] m_tuser;
  wire [ 1:0] bresp, rresp;

`ifdef BS_GATE_LEVEL
  // a synthesized netlist (scripts/gatesim.sh) has no parameters: the default build
  blinkspot_top dut (
`else
  blinkspot_top #(
      .MAX_WIDTH (MAX_WIDTH),
      .MAX_HEIGHT(MAX_HEIGHT)
  ) dut (
`endif
      .clk(clk), .rst_n(rst_n),
      .s_axis_tdata(s_tdata), .s_axis_tvalid(s_tvalid), .s_axis_tready(s_tready),
      .s_axis_tuser(s_tuser), .s_axis_tlast(s_tlast),
      .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(m_tready),
      .m_axis_tlast(m_tlast), .m_axis_tuser(m_tuser),
      .s_axil_awaddr(awaddr), .s_axil_awvalid(awvalid), .s_axil_awready(awready),
      .s_axil_wdata(wdata), .s_axil_wstrb(wstrb), .s_axil_wvalid(wvalid), .s_axil_wready(wready),
      .s_axil_bresp(bresp), .s_axil_bvalid(bvalid), .s_axil_bready(bready),
      .s_axil_araddr(araddr), .s_axil_arvalid(arvalid), .s_axil_arready(arready),
      .s_axil_rdata(rdata), .s_axil_rresp(rresp), .s_axil_rvalid(rvalid), .s_axil_rready(rready)
  );

  reg [1023:0] stim_name, out_name;
  integer fin, fout, n, clocks;
  reg [31:0] f_rst, f_tv, f_tu, f_tl, f_td, f_tr, f_aw, f_awv, f_wd, f_ws, f_wv, f_br, f_ar, f_arv, f_rr;
  initial begin
    if (!$value$plusargs("stim=%s", stim_name) || !$value$plusargs("out=%s", out_name)) begin
      $display("tb_blinkspot: +stim=FILE +out=FILE needed");
      $finish;
    end
    fin = $fopen(stim_name, "r");
    fout = $fopen(out_name, "w");
    clocks = 0;
    n = 15;
    while (n == 15) begin
      n = $fscanf(fin, "%h %h %h %h %h %h %h %h %h %h %h %h %h %h %h\n", f_rst, f_tv, f_tu, f_tl,
                  f_td, f_tr, f_aw, f_awv, f_wd, f_ws, f_wv, f_br, f_ar, f_arv, f_rr);
      if (n == 15) begin
        rst_n = f_rst[0];
        s_tvalid = f_tv[0];
        s_tuser = f_tu[0];
        s_tlast = f_tl[0];
        s_tdata = f_td;
        m_tready = f_tr[0];
        awaddr = f_aw[7:0];
        awvalid = f_awv[0];
        wdata = f_wd;
        wstrb = f_ws[3:0];
        wvalid = f_wv[0];
        bready = f_br[0];
        araddr = f_ar[7:0];
        arvalid = f_arv[0];
        rready = f_rr[0];
        #1 clk = 1'b1;
        #1 clk = 1'b0;
        $fwrite(fout, "%0h %h %0h %0h %0h %0h %0h %0h %0h %0h %h %0h\n", m_tvalid,
                m_tvalid ? m_tdata : 32'd0, m_tvalid & m_tlast, m_tvalid & m_tuser[0], awready,
                wready, bvalid, bresp, arready, rvalid, rvalid ? rdata : 32'd0, rresp);
        clocks = clocks + 1;
      end
    end
    $fclose(fin);
    $fclose(fout);
    $display("tb_blinkspot: %0d clocks", clocks);
    $finish;
  end
endmodule

`default_nettype wire
