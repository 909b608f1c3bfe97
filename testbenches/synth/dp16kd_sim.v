// dp16kd_sim: a behavioural simulation model of the ECP5 DP16KD block RAM (16 kbit + parity,
// 1024 x 18 cells) for the gate-level simulation of scripts/gatesim.sh. Yosys's ECP5 cells_sim.v
// has only a stub without behaviour; gatesim.sh removes that stub and compiles this instead.
//
// Modelled: the configurations Yosys 0.23 synth_ecp5 maps (brams_map.v: $__ECP5_DP16KD_ true
// dual port with widths 1, 2, 4, 9, 18 per port, and $__ECP5_PDPW16KD_, port A writing 36 bits,
// port B reading 1..36), REGMODE NOREG (read data straight from the read register) and, for
// widths 1..18, REGMODE OUTREG, which Yosys never sets but scripts/ecp5_outreg.py does: the
// output register after the read register, loaded on the port's clock when OCE is 1, cleared
// by RST (SYNC: at the clock, only with OCE 1; ASYNC: at once), 0 at start. That is how
// Lattice's own simulation models of the EBR with OCE (ECP3 DP16KC) behave; TN1264 itself was
// not at hand. dp16kd_check.v checks OUTREG with OCE and without (OCE = 1) against the RTL
// through ecp5_outreg.py, with RST tied to 0 (the only case ecp5_outreg.py produces): the RST
// part of OUTREG is not checked. The 36-bit mode with OUTREG stops the simulation;
// WRITEMODE NORMAL / WRITETHROUGH / READBEFOREWRITE per port, CE gating reads and writes,
// chip selects compared with CSDECODE, RST (RESETMODE SYNC: at the clock, over CE; ASYNC: at
// once) clearing the read data, INITVAL_00..3F as Yosys writes them (16 cells of 18 bits in the
// low bits of each 20-bit slot), read data 0 at start. Address bits by width (TN1264 / brams_map.v):
// x1 AD13..0, x2 AD13..1, x4 AD13..2, x9 AD13..3, x18 AD13..4 with AD1..0 the byte enables of
// DI8..0 / DI17..9, x36 AD13..5 with AD3..0 the byte enables of its four 9-bit bytes
// (DIA = bits 17..0, DIB = bits 35..18; read likewise on DOA / DOB). Narrower words are laid out
// as Yosys's memory_libmap assumes (an 18-bit cell = two 9-bit words, a 9-bit word = two 4-bit
// words + a ninth bit, and so on), so that INITVAL agrees with the synthesized netlist (checked
// for every width by dp16kd_check.v; ports of different widths are not exercised by it).
// A read on one port of a cell that the other port writes in the same clock returns the OLD
// bit (what bs_sdp_ram's no_rw_check promises; the silicon's collision behaviour is not
// modelled; with DP16KD_COLLISION_X defined such a bit reads as x instead, and the first such
// read of each block is reported). Unused data outputs are 0. Anything else (REGMODE OUTREG in
// the 36-bit mode, another REGMODE, an unknown WRITEMODE or RESETMODE, a width or CSDECODE
// outside the list, a write on the read port of the 36-bit mode, a write to an unknown address)
// stops the simulation with a message.
`default_nettype none

module DP16KD (
  input DIA17, DIA16, DIA15, DIA14, DIA13, DIA12, DIA11, DIA10, DIA9, DIA8, DIA7, DIA6, DIA5, DIA4, DIA3, DIA2, DIA1, DIA0,
  input ADA13, ADA12, ADA11, ADA10, ADA9, ADA8, ADA7, ADA6, ADA5, ADA4, ADA3, ADA2, ADA1, ADA0,
  input CEA, OCEA, CLKA, WEA, RSTA,
  input CSA2, CSA1, CSA0,
  output DOA17, DOA16, DOA15, DOA14, DOA13, DOA12, DOA11, DOA10, DOA9, DOA8, DOA7, DOA6, DOA5, DOA4, DOA3, DOA2, DOA1, DOA0,
  input DIB17, DIB16, DIB15, DIB14, DIB13, DIB12, DIB11, DIB10, DIB9, DIB8, DIB7, DIB6, DIB5, DIB4, DIB3, DIB2, DIB1, DIB0,
  input ADB13, ADB12, ADB11, ADB10, ADB9, ADB8, ADB7, ADB6, ADB5, ADB4, ADB3, ADB2, ADB1, ADB0,
  input CEB, OCEB, CLKB, WEB, RSTB,
  input CSB2, CSB1, CSB0,
  output DOB17, DOB16, DOB15, DOB14, DOB13, DOB12, DOB11, DOB10, DOB9, DOB8, DOB7, DOB6, DOB5, DOB4, DOB3, DOB2, DOB1, DOB0
);
  parameter integer DATA_WIDTH_A = 18;
  parameter integer DATA_WIDTH_B = 18;
  parameter REGMODE_A = "NOREG";
  parameter REGMODE_B = "NOREG";
  parameter RESETMODE = "SYNC";
  parameter ASYNC_RESET_RELEASE = "SYNC";
  parameter CSDECODE_A = "0b000";
  parameter CSDECODE_B = "0b000";
  parameter WRITEMODE_A = "NORMAL";
  parameter WRITEMODE_B = "NORMAL";
  parameter CLKAMUX = "CLKA";
  parameter CLKBMUX = "CLKB";
  parameter GSR = "ENABLED";
  parameter WID = 0;
  parameter INIT_DATA = "STATIC";
  parameter INITVAL_00 = 320'h0;
  parameter INITVAL_01 = 320'h0;
  parameter INITVAL_02 = 320'h0;
  parameter INITVAL_03 = 320'h0;
  parameter INITVAL_04 = 320'h0;
  parameter INITVAL_05 = 320'h0;
  parameter INITVAL_06 = 320'h0;
  parameter INITVAL_07 = 320'h0;
  parameter INITVAL_08 = 320'h0;
  parameter INITVAL_09 = 320'h0;
  parameter INITVAL_0A = 320'h0;
  parameter INITVAL_0B = 320'h0;
  parameter INITVAL_0C = 320'h0;
  parameter INITVAL_0D = 320'h0;
  parameter INITVAL_0E = 320'h0;
  parameter INITVAL_0F = 320'h0;
  parameter INITVAL_10 = 320'h0;
  parameter INITVAL_11 = 320'h0;
  parameter INITVAL_12 = 320'h0;
  parameter INITVAL_13 = 320'h0;
  parameter INITVAL_14 = 320'h0;
  parameter INITVAL_15 = 320'h0;
  parameter INITVAL_16 = 320'h0;
  parameter INITVAL_17 = 320'h0;
  parameter INITVAL_18 = 320'h0;
  parameter INITVAL_19 = 320'h0;
  parameter INITVAL_1A = 320'h0;
  parameter INITVAL_1B = 320'h0;
  parameter INITVAL_1C = 320'h0;
  parameter INITVAL_1D = 320'h0;
  parameter INITVAL_1E = 320'h0;
  parameter INITVAL_1F = 320'h0;
  parameter INITVAL_20 = 320'h0;
  parameter INITVAL_21 = 320'h0;
  parameter INITVAL_22 = 320'h0;
  parameter INITVAL_23 = 320'h0;
  parameter INITVAL_24 = 320'h0;
  parameter INITVAL_25 = 320'h0;
  parameter INITVAL_26 = 320'h0;
  parameter INITVAL_27 = 320'h0;
  parameter INITVAL_28 = 320'h0;
  parameter INITVAL_29 = 320'h0;
  parameter INITVAL_2A = 320'h0;
  parameter INITVAL_2B = 320'h0;
  parameter INITVAL_2C = 320'h0;
  parameter INITVAL_2D = 320'h0;
  parameter INITVAL_2E = 320'h0;
  parameter INITVAL_2F = 320'h0;
  parameter INITVAL_30 = 320'h0;
  parameter INITVAL_31 = 320'h0;
  parameter INITVAL_32 = 320'h0;
  parameter INITVAL_33 = 320'h0;
  parameter INITVAL_34 = 320'h0;
  parameter INITVAL_35 = 320'h0;
  parameter INITVAL_36 = 320'h0;
  parameter INITVAL_37 = 320'h0;
  parameter INITVAL_38 = 320'h0;
  parameter INITVAL_39 = 320'h0;
  parameter INITVAL_3A = 320'h0;
  parameter INITVAL_3B = 320'h0;
  parameter INITVAL_3C = 320'h0;
  parameter INITVAL_3D = 320'h0;
  parameter INITVAL_3E = 320'h0;
  parameter INITVAL_3F = 320'h0;

  // CSDECODE "0bXYZ": the port is selected when {CS2, CS1, CS0} = XYZ
  function [2:0] csdec;
    input [39:0] s;
    begin
      if (s[39:24] != "0b" || (s[23:16] != "0" && s[23:16] != "1") ||
          (s[15:8] != "0" && s[15:8] != "1") || (s[7:0] != "0" && s[7:0] != "1")) begin
        $display("DP16KD: CSDECODE must be \"0bXYZ\" (X, Y, Z in 0/1)");
        $finish;
      end
      csdec = {s[16], s[8], s[0]};
    end
  endfunction
  wire [2:0] CSDEC_A = csdec(CSDECODE_A);
  wire [2:0] CSDEC_B = csdec(CSDECODE_B);

  function okw;
    input integer w;
    okw = (w == 1 || w == 2 || w == 4 || w == 9 || w == 18 || w == 36);
  endfunction

  initial begin
    if (!okw(DATA_WIDTH_A) || !okw(DATA_WIDTH_B) || (DATA_WIDTH_B == 36 && DATA_WIDTH_A != 36)) begin
      $display("DP16KD %m: DATA_WIDTH_A %0d / DATA_WIDTH_B %0d not modelled", DATA_WIDTH_A, DATA_WIDTH_B);
      $finish;
    end
    if ((REGMODE_A != "NOREG" && REGMODE_A != "OUTREG") || (REGMODE_B != "NOREG" && REGMODE_B != "OUTREG")) begin
      $display("DP16KD %m: REGMODE_A %0s / REGMODE_B %0s not modelled", REGMODE_A, REGMODE_B);
      $finish;
    end
    if ((DATA_WIDTH_A == 36 || DATA_WIDTH_B == 36) && (REGMODE_A != "NOREG" || REGMODE_B != "NOREG")) begin
      $display("DP16KD %m: REGMODE OUTREG in the 36-bit mode not modelled");
      $finish;
    end
    if (RESETMODE != "SYNC" && RESETMODE != "ASYNC") begin
      $display("DP16KD %m: RESETMODE %0s not modelled", RESETMODE);
      $finish;
    end
    if ((WRITEMODE_A != "NORMAL" && WRITEMODE_A != "WRITETHROUGH" && WRITEMODE_A != "READBEFOREWRITE") ||
        (WRITEMODE_B != "NORMAL" && WRITEMODE_B != "WRITETHROUGH" && WRITEMODE_B != "READBEFOREWRITE")) begin
      $display("DP16KD %m: WRITEMODE %0s / %0s not modelled", WRITEMODE_A, WRITEMODE_B);
      $finish;
    end
    if ((CLKAMUX != "CLKA" && CLKAMUX != "INV") || (CLKBMUX != "CLKB" && CLKBMUX != "INV")) begin
      $display("DP16KD %m: CLKAMUX %0s / CLKBMUX %0s not modelled", CLKAMUX, CLKBMUX);
      $finish;
    end
  end

`ifdef DP16KD_COLLISION_X
  // DP16KD_COLLISION_X: a bit that one port reads in the clock the other port writes it reads
  // as x (TN1264 does not promise the old data across ports; bs_sdp_ram's users should never
  // look at such a read)
  integer collisions = 0;
  function writes_bit;
    input integer w;
    input [13:0] ad;
    input wr;
    input integer j;
    integer base, off;
    reg [3:0] be;
    begin
      if (w == 36) begin
        base = ad[13:5] * 36;
        be = ad[3:0];
      end else begin
        base = ad[13:4] * 18 + (w <= 9 ? ad[3] * 9 : 0) + (w <= 4 ? (ad[2:0] & ~(w - 1)) : 0);
        be = (w == 18) ? {2'b00, ad[1:0]} : 4'b1111;
      end
      off = j - base;
      writes_bit = wr && off >= 0 && off < w && be[off / 9];
    end
  endfunction
`endif

  // 1024 cells x 18 bits, bit (cell * 18 + i); INITVAL_nn holds cells 16nn..16nn+15, cell j
  // in bits j*20 +: 18
  localparam [64*320-1:0] INIT_ALL = {INITVAL_3F, INITVAL_3E, INITVAL_3D, INITVAL_3C, INITVAL_3B, INITVAL_3A, INITVAL_39, INITVAL_38, INITVAL_37, INITVAL_36, INITVAL_35, INITVAL_34, INITVAL_33, INITVAL_32, INITVAL_31, INITVAL_30, INITVAL_2F, INITVAL_2E, INITVAL_2D, INITVAL_2C, INITVAL_2B, INITVAL_2A, INITVAL_29, INITVAL_28, INITVAL_27, INITVAL_26, INITVAL_25, INITVAL_24, INITVAL_23, INITVAL_22, INITVAL_21, INITVAL_20, INITVAL_1F, INITVAL_1E, INITVAL_1D, INITVAL_1C, INITVAL_1B, INITVAL_1A, INITVAL_19, INITVAL_18, INITVAL_17, INITVAL_16, INITVAL_15, INITVAL_14, INITVAL_13, INITVAL_12, INITVAL_11, INITVAL_10, INITVAL_0F, INITVAL_0E, INITVAL_0D, INITVAL_0C, INITVAL_0B, INITVAL_0A, INITVAL_09, INITVAL_08, INITVAL_07, INITVAL_06, INITVAL_05, INITVAL_04, INITVAL_03, INITVAL_02, INITVAL_01, INITVAL_00};
  reg mem[0:1024*18-1];
  integer ci, bi;
  initial
    for (ci = 0; ci < 1024; ci = ci + 1)
      for (bi = 0; bi < 18; bi = bi + 1) mem[ci * 18 + bi] = INIT_ALL[ci * 20 + bi];

  // ---- port A ----
  wire        clka_i = (CLKAMUX == "INV") ? ~CLKA : CLKA;
  wire [17:0] dia = {DIA17, DIA16, DIA15, DIA14, DIA13, DIA12, DIA11, DIA10, DIA9, DIA8, DIA7, DIA6, DIA5, DIA4, DIA3, DIA2, DIA1, DIA0};
  wire [13:0] ada = {ADA13, ADA12, ADA11, ADA10, ADA9, ADA8, ADA7, ADA6, ADA5, ADA4, ADA3, ADA2, ADA1, ADA0};
  wire [ 2:0] csa = {CSA2, CSA1, CSA0};
  reg  [35:0] doa_q = 36'd0;  // read data; [35:18] only in the 36-bit read mode (port B)
  always @(posedge clka_i) begin : port_a
    integer w, base, k;
    reg [35:0] data, old, nw;
    reg [ 3:0] be;
    reg        wr, active;
    w = DATA_WIDTH_A;
    active = CEA && (csa == CSDEC_A);
    wr = active && WEA;
    if (w == 36) begin
      base = ada[13:5] * 36;
      be = ada[3:0];
      data = {dib, dia};  // 36-bit write: DIA bits 17:0, DIB bits 35:18
    end else begin
      base = ada[13:4] * 18 + (w <= 9 ? ada[3] * 9 : 0) + (w <= 4 ? (ada[2:0] & ~(w - 1)) : 0);
      be = (w == 18) ? {2'b00, ada[1:0]} : 4'b1111;
`ifdef DP16KD_FAULT
      if (w == 18) be[1] = 1'b0;  // deliberate fault for gatesim.sh FAULT=ram
`endif
      data = {18'd0, dia};
    end
    if (active && ((^ada) === 1'bx || (wr && (^be) === 1'bx))) begin
      $display("DP16KD %m: port A enabled with an unknown address or byte enable at %0t", $time);
      if (wr) $finish;
    end
    old = 36'd0;
    nw = 36'd0;
    for (k = 0; k < w; k = k + 1) begin
      old[k] = mem[base + k];
`ifdef DP16KD_COLLISION_X
      if (writes_bit(DATA_WIDTH_B, {ADB13, ADB12, ADB11, ADB10, ADB9, ADB8, ADB7, ADB6, ADB5, ADB4, ADB3, ADB2, ADB1, ADB0},
                     CEB && {CSB2, CSB1, CSB0} == CSDEC_B && WEB, base + k)) begin
        old[k] = 1'bx;
        collisions = collisions + 1;
        if (collisions == 1) $display("DP16KD_COLLISION_X %m: first read of a cell written by the other port at %0t", $time);
      end
`endif
      nw[k] = (wr && be[k / 9]) ? data[k] : old[k];
      if (wr && be[k / 9]) mem[base + k] <= data[k];  // nonblocking: the other port reads the old bit
    end
    if (RSTA) doa_q <= 36'd0;  // SYNC: over CE; ASYNC: also cleared at once (below)
    else if (active) begin
      if (!wr) doa_q <= old;
      else if (WRITEMODE_A == "WRITETHROUGH") doa_q <= nw;
      else if (WRITEMODE_A == "READBEFOREWRITE") doa_q <= old;
      // NORMAL: the output keeps its value during a write
    end
  end


  // ---- port B ----
  wire        clkb_i = (CLKBMUX == "INV") ? ~CLKB : CLKB;
  wire [17:0] dib = {DIB17, DIB16, DIB15, DIB14, DIB13, DIB12, DIB11, DIB10, DIB9, DIB8, DIB7, DIB6, DIB5, DIB4, DIB3, DIB2, DIB1, DIB0};
  wire [13:0] adb = {ADB13, ADB12, ADB11, ADB10, ADB9, ADB8, ADB7, ADB6, ADB5, ADB4, ADB3, ADB2, ADB1, ADB0};
  wire [ 2:0] csb = {CSB2, CSB1, CSB0};
  reg  [35:0] dob_q = 36'd0;  // read data; [35:18] only in the 36-bit read mode (port B)
  always @(posedge clkb_i) begin : port_b
    integer w, base, k;
    reg [35:0] data, old, nw;
    reg [ 3:0] be;
    reg        wr, active;
    w = DATA_WIDTH_B;
    active = CEB && (csb == CSDEC_B);
    wr = active && WEB;
    if (w == 36) begin
      base = adb[13:5] * 36;
      be = adb[3:0];
      data = {dia, dib};  // 36-bit write: DIB bits 17:0, DIA bits 35:18
    end else begin
      base = adb[13:4] * 18 + (w <= 9 ? adb[3] * 9 : 0) + (w <= 4 ? (adb[2:0] & ~(w - 1)) : 0);
      be = (w == 18) ? {2'b00, adb[1:0]} : 4'b1111;
      data = {18'd0, dib};
    end
    if (active && ((^adb) === 1'bx || (wr && (^be) === 1'bx))) begin
      $display("DP16KD %m: port B enabled with an unknown address or byte enable at %0t", $time);
      if (wr) $finish;
    end
    old = 36'd0;
    nw = 36'd0;
    for (k = 0; k < w; k = k + 1) begin
      old[k] = mem[base + k];
`ifdef DP16KD_COLLISION_X
      if (writes_bit(DATA_WIDTH_A, {ADA13, ADA12, ADA11, ADA10, ADA9, ADA8, ADA7, ADA6, ADA5, ADA4, ADA3, ADA2, ADA1, ADA0},
                     CEA && {CSA2, CSA1, CSA0} == CSDEC_A && WEA, base + k)) begin
        old[k] = 1'bx;
        collisions = collisions + 1;
        if (collisions == 1) $display("DP16KD_COLLISION_X %m: first read of a cell written by the other port at %0t", $time);
      end
`endif
      nw[k] = (wr && be[k / 9]) ? data[k] : old[k];
      if (wr && be[k / 9]) mem[base + k] <= data[k];  // nonblocking: the other port reads the old bit
    end
    if (RSTB) dob_q <= 36'd0;  // SYNC: over CE; ASYNC: also cleared at once (below)
    else if (active) begin
      if (!wr) dob_q <= old;
      else if (WRITEMODE_B == "WRITETHROUGH") dob_q <= nw;
      else if (WRITEMODE_B == "READBEFOREWRITE") dob_q <= old;
      // NORMAL: the output keeps its value during a write
    end
  end

  // the 36-bit mode is simple dual port: A writes, B reads
  always @(posedge clkb_i)
    if (DATA_WIDTH_B == 36 && WEB && CEB && csb == CSDEC_B) begin
      $display("DP16KD %m: write on port B in the 36-bit mode not modelled");
      $finish;
    end

  wire async_a = (RESETMODE == "ASYNC") && RSTA;
  wire async_b = (RESETMODE == "ASYNC") && RSTB;
  // the read latch as the NOREG outputs show it
  wire [17:0] lat_a = DATA_WIDTH_B == 36 ? (async_b ? 18'd0 : dob_q[17:0]) :
                      DATA_WIDTH_A == 36 ? 18'd0 : (async_a ? 18'd0 : doa_q[17:0]);
  wire [17:0] lat_b = async_b ? 18'd0 : (DATA_WIDTH_B == 36 ? dob_q[35:18] : dob_q[17:0]);

  // REGMODE OUTREG (widths 1..18 only): the output register after the read latch, on the
  // port's clock, loading the latch when OCE is 1 (holding otherwise), cleared by RST: SYNC at
  // the clock and only with OCE 1, ASYNC at once (as Lattice's EBR simulation models do;
  // TN1264: OCE is the output register's clock enable, RST resets it per RESETMODE); 0 at start.
  reg  [17:0] oreg_a = 18'd0, oreg_b = 18'd0;
  always @(posedge clka_i)
    if (OCEA) oreg_a <= RSTA ? 18'd0 : lat_a;
  always @(posedge clkb_i)
    if (OCEB) oreg_b <= RSTB ? 18'd0 : lat_b;
  always @(posedge async_a) oreg_a <= 18'd0;
  always @(posedge async_b) oreg_b <= 18'd0;
  wire [17:0] doa = (REGMODE_A == "OUTREG") ? (async_a ? 18'd0 : oreg_a) : lat_a;
  wire [17:0] dob = (REGMODE_B == "OUTREG") ? (async_b ? 18'd0 : oreg_b) : lat_b;
  assign {DOA17, DOA16, DOA15, DOA14, DOA13, DOA12, DOA11, DOA10, DOA9, DOA8, DOA7, DOA6, DOA5, DOA4, DOA3, DOA2, DOA1, DOA0} = doa;
  assign {DOB17, DOB16, DOB15, DOB14, DOB13, DOB12, DOB11, DOB10, DOB9, DOB8, DOB7, DOB6, DOB5, DOB4, DOB3, DOB2, DOB1, DOB0} = dob;
endmodule

`default_nettype wire
