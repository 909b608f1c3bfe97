// bs_axil_regs: the AXI4-Lite slave with the register map of docs/interfaces.md section 3:
// identification, configuration (validated at write time: an invalid value answers SLVERR,
// keeps the register and sets CONFIG_REJECTED), sticky RW1C status, the event counters and
// COMMAND.CLEAR_COUNTERS.
//
// Why the configuration is only stored here: bs_frame_sync latches cfg_*_o at each start of
// frame, so a write takes effect at the next start of frame and never in the middle of one.
// FRAME_COUNT lives in bs_frame_sync (it is the header's frame_index and must be exact at a
// start of frame that follows another by one clock); clear_o tells it to clear.
//
// Handshake: awready / wready are high while the address / data slot is empty; a write is done
// once both slots are full and no response is pending; one read at a time (arready = !rvalid).
//
// C++ twin: blinkspot::model::bs_axil_regs.
`default_nettype none
`include "bs_widths.vh"

module bs_axil_regs #(
    parameter integer MAX_WIDTH  = 512,  // largest WIDTH accepted (reported in MAX_SIZE)
    parameter integer MAX_HEIGHT = 512,  // largest HEIGHT accepted
    parameter integer MAX_LABELS = 2048  // reported in MAX_LABELS
) (
    input  wire                              clk,
    input  wire                              rst_n,
    // AXI4-Lite slave
    input  wire [                       7:0] s_axil_awaddr,
    input  wire                              s_axil_awvalid,
    output wire                              s_axil_awready,
    input  wire [                      31:0] s_axil_wdata,
    input  wire [                       3:0] s_axil_wstrb,
    input  wire                              s_axil_wvalid,
    output wire                              s_axil_wready,
    output reg  [                       1:0] s_axil_bresp,
    output reg                               s_axil_bvalid,
    input  wire                              s_axil_bready,
    // verilator lint_off UNUSEDSIGNAL
    input  wire [                       7:0] s_axil_araddr,  // [1:0] ignored (word aligned)
    // verilator lint_on UNUSEDSIGNAL
    input  wire                              s_axil_arvalid,
    output wire                              s_axil_arready,
    output reg  [                      31:0] s_axil_rdata,
    output reg  [                       1:0] s_axil_rresp,
    output reg                               s_axil_rvalid,
    input  wire                              s_axil_rready,
    // configuration as written
    output reg                               cfg_enable_o,
    output reg  [         `BS_MODE_BITS-1:0] cfg_mode_o,
    output reg  [   `BS_IMAGE_SIZE_BITS-1:0] cfg_width_o,
    output reg  [   `BS_IMAGE_SIZE_BITS-1:0] cfg_height_o,
    output reg  [      `BS_THETA_B_BITS-1:0] cfg_theta_b_o,
    output reg  [      `BS_THETA_L_BITS-1:0] cfg_theta_l_o,
    output reg                               clear_o,  // COMMAND.CLEAR_COUNTERS (one clock)
    // status and events
    input  wire [  `BS_FRAME_INDEX_BITS-1:0] frame_count_i,  // bs_frame_sync
    input  wire                              in_frame_i,
    input  wire                              active_enable_i,
    input  wire                              core_busy_i,  // blinkspot_top: data in the core
    input  wire                              malformed_i,
    input  wire [                       1:0] rec_drop_i,  // bs_record_builder
    input  wire [                       1:0] region_drop_i,
    input  wire                              record_done_i,
    input  wire [`BS_TRAILER_FLAGS_BITS-1:0] record_flags_i,
    input  wire                              img_drop_i,  // bs_data_selector
    input  wire                              frame_drop_i  // bs_labeler: a frame not labeled
);
  // verilator lint_off UNUSEDPARAM
`include "bs_defs.vh"
  // verilator lint_on UNUSEDPARAM

  localparam [1:0] RESP_OKAY = 2'b00;  // AXI response codes
  localparam [1:0] RESP_SLVERR = 2'b10;
  localparam integer STATUS_STICKY_BITS = 6;  // STATUS bits 5:0 are sticky RW1C
  localparam integer SIZE_W = `BS_IMAGE_SIZE_BITS;  // WIDTH / HEIGHT
  localparam integer HALF_W = `BS_HALF_WORD_BITS;  // MAX_SIZE: one half-word each
  localparam [SIZE_W-1:0] RESET_WIDTH = (MAX_WIDTH < BS_DEFAULT_SIZE) ? MAX_WIDTH[SIZE_W-1:0] :
      BS_DEFAULT_SIZE[SIZE_W-1:0];
  localparam [SIZE_W-1:0] RESET_HEIGHT = (MAX_HEIGHT < BS_DEFAULT_SIZE) ?
      MAX_HEIGHT[SIZE_W-1:0] : BS_DEFAULT_SIZE[SIZE_W-1:0];

  initial begin
    if (MAX_WIDTH < BS_MIN_WIDTH || MAX_WIDTH > BS_LARGEST_MAX_WIDTH ||
        MAX_WIDTH % BS_CELL_SIZE != 0 || MAX_HEIGHT < BS_MIN_HEIGHT ||
        MAX_HEIGHT > BS_LARGEST_MAX_HEIGHT || MAX_HEIGHT % BS_CELL_SIZE != 0) begin
      $display("bs_axil_regs: MAX_WIDTH/MAX_HEIGHT must be multiples of 4 up to 2048");
      $finish;
    end
  end

  reg        aw_full_q;
  reg [ 7:0] aw_addr_q;  // [1:0] ignored (word aligned)
  // verilator lint_off UNUSEDSIGNAL
  wire [1:0] aw_addr_unused = aw_addr_q[1:0];
  // verilator lint_on UNUSEDSIGNAL
  reg        w_full_q;
  // All 32 bits are held (the twin's w_data_q); the bits above the widest field are read only
  // by the value checks below, which take them at capture, so synthesis drops those flip-flops.
  // verilator lint_off UNUSEDSIGNAL
  reg [31:0] w_data_q;
  // verilator lint_on UNUSEDSIGNAL
  reg [ 3:0] w_strb_q;
  // The value checks of the held write data, worked out when it is taken (timing: the 32-bit
  // comparisons fed the clear of five 32-bit counters in one clock, 7.93 ns, the design's worst
  // path on ECP5). w_data_q does not change while it is held, so they always equal the checks
  // of w_data_q itself (the C++ twin computes them from it).
  reg        w_width_ok_q;
  reg        w_height_ok_q;
  reg        w_theta_l_ok_q;
  reg        w_theta_b_ok_q;
  // STATUS's sticky bits. A write's effect (its W1C mask, CONFIG_REJECTED) is registered in the
  // clock of the write (status_w1c_q, status_rej_q) and folded into status_q one clock later,
  // with the events of the write's clock (status_set_q) protected from its clear, so the write
  // decode does not reach status_q (timing: do_write -> status_q crossed the chip, the worst path
  // in 2 of 10 placements of session 15's netlist). status_now is the STATUS a read returns: in
  // every clock exactly what (status & ~w1c) | events, updated in the write's own clock, would
  // hold (docs/pipeline.md; the C++ twin has the same registers).
  reg [STATUS_STICKY_BITS-1:0] status_q;
  reg [STATUS_STICKY_BITS-1:0] status_w1c_q;
  reg [STATUS_STICKY_BITS-1:0] status_set_q;
  reg                          status_rej_q;
  reg [31:0] malformed_count_q;
  reg [31:0] dropped_records_q;
  reg [31:0] exhausted_count_q;
  reg [31:0] dropped_regions_q;
  reg [31:0] record_count_q;
  // STATUS.BUSY, sampled: core_busy_i is an OR over the whole pipeline, so it is registered here
  // to keep those paths out of the read multiplexer (the bit lags the pipeline by one clock).
  reg        core_busy_q;

  assign s_axil_awready = ~aw_full_q;
  assign s_axil_wready  = ~w_full_q;
  assign s_axil_arready = ~s_axil_rvalid;

  // ---------------------------------------------------------------- write decode
  // The write is decided a clock ahead, from the next values of the slots (the same assignments
  // as in the clocked block below), and held in registers: do_write_q, the write's outcome
  // (w_ok_q, w_rejected_q) and which register it writes (w_sel_*_q). They equal the decode of
  // the held address and data in every clock (asserted under FORMAL; the C++ twin decodes those
  // directly). Timing: do_write and its decode crossed the chip from the AXI slots to the
  // configuration registers' enables (6.97 ns, 5.6 of it routing, after session 16's first steps).
  reg        do_write_q;
  reg        w_ok_q, w_rejected_q;
  reg w_sel_control_q, w_sel_width_q, w_sel_height_q, w_sel_theta_b_q, w_sel_theta_l_q;
  reg w_sel_status_q, w_sel_command_q;
  wire       do_write = do_write_q;
  // verilator lint_off UNUSEDSIGNAL
  wire [7:0] waddr = {aw_addr_q[7:2], 2'b00};  // (the formal checks' reference decode)
  // verilator lint_on UNUSEDSIGNAL
  wire [`BS_MODE_BITS-1:0] w_mode = w_data_q[`BS_MODE_BITS:1];  // CONTROL[2:1]
  wire       in_width_ok = (s_axil_wdata[1:0] == 2'b00) && (s_axil_wdata >= BS_MIN_WIDTH) &&
      (s_axil_wdata <= MAX_WIDTH);
  wire       in_height_ok = (s_axil_wdata[1:0] == 2'b00) && (s_axil_wdata >= BS_MIN_HEIGHT) &&
      (s_axil_wdata <= MAX_HEIGHT);
  wire       in_theta_l_ok = (s_axil_wdata >= 32'd1) && (s_axil_wdata <= BS_MAX_THETA_L);
  // THETA_B is 8 bits: a larger value is rejected, not cut to its low bits (300 would become 44)
  wire       in_theta_b_ok = (s_axil_wdata[31:`BS_THETA_B_BITS] == {(32 - `BS_THETA_B_BITS) {1'b0}});
  // A write's decode: mapped, its value valid (used by write_ahead for the next clock's write;
  // the formal checks compare it on the held address and data).
  function [1:0] write_decode;  // {mapped, valid value}
    input [7:0] addr;
    input [`BS_MODE_BITS-1:0] mode;
    input width_ok, height_ok, theta_l_ok, theta_b_ok;
    begin
      write_decode = 2'b11;
      case (addr)
        BS_REG_ID, BS_REG_VERSION, BS_REG_MAX_SIZE, BS_REG_MAX_LABELS,
        BS_REG_STATUS, BS_REG_FRAME_COUNT, BS_REG_MALFORMED_COUNT, BS_REG_DROPPED_RECORDS,
        BS_REG_EXHAUSTED_COUNT, BS_REG_DROPPED_REGIONS, BS_REG_RECORD_COUNT, BS_REG_COMMAND: ;
        BS_REG_CONTROL: write_decode[0] = (mode != 2'd3);
        BS_REG_WIDTH: write_decode[0] = width_ok;
        BS_REG_HEIGHT: write_decode[0] = height_ok;
        BS_REG_THETA_L: write_decode[0] = theta_l_ok;
        BS_REG_THETA_B: write_decode[0] = theta_b_ok;
        default: write_decode[1] = 1'b0;
      endcase
    end
  endfunction
  // The next clock's write, from the slots' next values (the same assignments as in the clocked
  // block): {do_write, ok, rejected, the one-hot target: COMMAND, STATUS, THETA_L, THETA_B,
  // HEIGHT, WIDTH, CONTROL}. One function called in the clocked block, in the clocks the write
  // channel is active (simulation speed: as combinational logic of the AXI inputs the Verilated
  // model evaluated it at every eval, a tenth of its clock rate).
  function [9:0] write_ahead;
    input aw_take_i, w_take_i, do_write_i, bvalid_i, bready_i, aw_full_i, w_full_i;
    input [7:2] awaddr_i, aw_addr_i;  // word addresses
    input [`BS_MODE_BITS-1:0] wmode_i, w_mode_i;
    input [3:0] wstrb_i, w_strb_i;
    input [3:0] in_ok_i, w_ok_i;  // {theta_b, theta_l, height, width} checks: incoming, held
    reg do_write_n;
    reg [7:0] addr;
    reg [`BS_MODE_BITS-1:0] mode;
    reg [3:0] ok;
    reg [1:0] dec;
    reg strb_ok;
    begin
      do_write_n = ((aw_full_i | aw_take_i) & ~do_write_i) & ((w_full_i | w_take_i) & ~do_write_i) &
          ~(do_write_i | (bvalid_i & ~bready_i));
      addr = {aw_take_i ? awaddr_i : aw_addr_i, 2'b00};
      mode = w_take_i ? wmode_i : w_mode_i;
      ok = w_take_i ? in_ok_i : w_ok_i;
      strb_ok = ((w_take_i ? wstrb_i : w_strb_i) == 4'hF);
      dec = write_decode(addr, mode, ok[0], ok[1], ok[2], ok[3]);
      write_ahead = {do_write_n, do_write_n & strb_ok & (dec == 2'b11),
                     do_write_n & strb_ok & (dec == 2'b10), addr == BS_REG_COMMAND,
                     addr == BS_REG_STATUS, addr == BS_REG_THETA_L, addr == BS_REG_THETA_B,
                     addr == BS_REG_HEIGHT, addr == BS_REG_WIDTH, addr == BS_REG_CONTROL};
    end
  endfunction
  wire w_ok = w_ok_q;
  wire w_rejected = w_rejected_q;
  wire w_clear = w_ok & w_sel_command_q & w_data_q[0];
  wire [STATUS_STICKY_BITS-1:0] w1c = (w_ok && w_sel_status_q) ?
      w_data_q[STATUS_STICKY_BITS-1:0] : {STATUS_STICKY_BITS{1'b0}};

  // ---------------------------------------------------------------- status set events
  reg [STATUS_STICKY_BITS-1:0] status_set;  // this clock's events (not the write's rejection)
  always @* begin
    status_set = {STATUS_STICKY_BITS{1'b0}};
    status_set[BS_STATUS_MALFORMED] = malformed_i;
    status_set[BS_STATUS_LABELS_EXHAUSTED] = record_done_i & record_flags_i[BS_FLAG_LABELS_EXHAUSTED];
    status_set[BS_STATUS_REGIONS_DROPPED] = (region_drop_i != 2'd0);
    status_set[BS_STATUS_LABELER_OVERRUN] = record_done_i & record_flags_i[BS_FLAG_LABELER_OVERRUN];
    status_set[BS_STATUS_RECORD_DROPPED] = (rec_drop_i != 2'd0) | img_drop_i | frame_drop_i;
  end
  reg [STATUS_STICKY_BITS-1:0] status_rej;
  always @* begin
    status_rej = {STATUS_STICKY_BITS{1'b0}};
    status_rej[BS_STATUS_CONFIG_REJECTED] = status_rej_q;
  end
  wire [STATUS_STICKY_BITS-1:0] status_now = (status_q & ~(status_w1c_q & ~status_set_q)) |
      status_rej;

  // ---------------------------------------------------------------- read decode
  // A function of the read address, called in the clock the read is taken only: as a
  // combinational block of the s_axil_araddr input it was evaluated by the Verilated model on
  // both clock edges of every clock (simulation speed; the same logic after synthesis).
  // Returns {response, data}.
  function [33:0] read_word;
    input [5:0] word_addr;  // the address without its byte offset (word aligned)
    begin
      read_word = {RESP_OKAY, 32'd0};
      case ({word_addr, 2'b00})
        BS_REG_ID: read_word[31:0] = BS_ID_VALUE;
        BS_REG_VERSION: read_word[31:0] = BS_VERSION_VALUE;
        BS_REG_MAX_SIZE: read_word[31:0] = {MAX_HEIGHT[HALF_W-1:0], MAX_WIDTH[HALF_W-1:0]};
        BS_REG_MAX_LABELS: read_word[31:0] = MAX_LABELS;
        BS_REG_CONTROL: read_word[31:0] = {{(31 - `BS_MODE_BITS) {1'b0}}, cfg_mode_o, cfg_enable_o};
        BS_REG_WIDTH: read_word[31:0] = {{(32 - SIZE_W) {1'b0}}, cfg_width_o};
        BS_REG_HEIGHT: read_word[31:0] = {{(32 - SIZE_W) {1'b0}}, cfg_height_o};
        BS_REG_THETA_B: read_word[31:0] = {{(32 - `BS_THETA_B_BITS) {1'b0}}, cfg_theta_b_o};
        BS_REG_THETA_L: read_word[31:0] = {{(32 - `BS_THETA_L_BITS) {1'b0}}, cfg_theta_l_o};
        BS_REG_STATUS: begin
          read_word[STATUS_STICKY_BITS-1:0] = status_now;
          read_word[BS_STATUS_IN_FRAME] = in_frame_i;
          read_word[BS_STATUS_ACTIVE_ENABLE] = active_enable_i;
          read_word[BS_STATUS_BUSY] = core_busy_q;
        end
        BS_REG_FRAME_COUNT: read_word[31:0] = frame_count_i;
        BS_REG_MALFORMED_COUNT: read_word[31:0] = malformed_count_q;
        BS_REG_DROPPED_RECORDS: read_word[31:0] = dropped_records_q;
        BS_REG_EXHAUSTED_COUNT: read_word[31:0] = exhausted_count_q;
        BS_REG_DROPPED_REGIONS: read_word[31:0] = dropped_regions_q;
        BS_REG_RECORD_COUNT: read_word[31:0] = record_count_q;
        BS_REG_COMMAND: read_word[31:0] = 32'd0;
        default: read_word[33:32] = RESP_SLVERR;
      endcase
    end
  endfunction
  // Any counter or status event this clock (simulation speed: the counters and the status are
  // updated only then or on a write; the same values, they would add zero otherwise).
  wire status_pending = (status_w1c_q != {STATUS_STICKY_BITS{1'b0}}) | status_rej_q;
  wire events = malformed_i | (rec_drop_i != 2'd0) | img_drop_i | frame_drop_i |
      (region_drop_i != 2'd0) | record_done_i;

  always @(posedge clk) begin
    if (!rst_n) begin
      aw_full_q         <= 1'b0;
      aw_addr_q         <= 8'd0;
      w_full_q          <= 1'b0;
      w_data_q          <= 32'd0;
      w_strb_q          <= 4'd0;
      w_width_ok_q      <= 1'b0;  // the checks of w_data_q = 0
      w_height_ok_q     <= 1'b0;
      w_theta_l_ok_q    <= 1'b0;
      w_theta_b_ok_q    <= 1'b1;  // the check of w_data_q = 0
      do_write_q        <= 1'b0;
      w_ok_q            <= 1'b0;
      w_rejected_q      <= 1'b0;
      w_sel_control_q   <= 1'b0;
      w_sel_width_q     <= 1'b0;
      w_sel_height_q    <= 1'b0;
      w_sel_theta_b_q   <= 1'b0;
      w_sel_theta_l_q   <= 1'b0;
      w_sel_status_q    <= 1'b0;
      w_sel_command_q   <= 1'b0;
      s_axil_bvalid     <= 1'b0;
      s_axil_bresp      <= RESP_OKAY;
      s_axil_rvalid     <= 1'b0;
      s_axil_rresp      <= RESP_OKAY;
      s_axil_rdata      <= 32'd0;
      cfg_enable_o      <= 1'b0;
      cfg_mode_o        <= BS_MODE_RECORDS;
      cfg_width_o       <= RESET_WIDTH;
      cfg_height_o      <= RESET_HEIGHT;
      cfg_theta_b_o     <= BS_DEFAULT_THETA_B;
      cfg_theta_l_o     <= BS_DEFAULT_THETA_L;
      clear_o           <= 1'b0;
      status_q          <= {STATUS_STICKY_BITS{1'b0}};
      status_w1c_q      <= {STATUS_STICKY_BITS{1'b0}};
      status_set_q      <= {STATUS_STICKY_BITS{1'b0}};
      status_rej_q      <= 1'b0;
      malformed_count_q <= 32'd0;
      dropped_records_q <= 32'd0;
      exhausted_count_q <= 32'd0;
      dropped_regions_q <= 32'd0;
      record_count_q    <= 32'd0;
      core_busy_q       <= 1'b0;
    end else begin
      core_busy_q <= core_busy_i;
      // write channel
      if (s_axil_awvalid && !aw_full_q) begin
        aw_full_q <= 1'b1;
        aw_addr_q <= s_axil_awaddr;
      end
      if (s_axil_wvalid && !w_full_q) begin
        w_full_q <= 1'b1;
        w_data_q <= s_axil_wdata;
        w_strb_q <= s_axil_wstrb;
        w_width_ok_q <= in_width_ok;
        w_height_ok_q <= in_height_ok;
        w_theta_l_ok_q <= in_theta_l_ok;
        w_theta_b_ok_q <= in_theta_b_ok;
      end
      if (do_write) begin
        aw_full_q     <= 1'b0;
        w_full_q      <= 1'b0;
        s_axil_bvalid <= 1'b1;
        s_axil_bresp  <= (w_ok) ? RESP_OKAY : RESP_SLVERR;
      end else if (s_axil_bvalid && s_axil_bready) begin
        s_axil_bvalid <= 1'b0;
      end
      // Updated while the write channel is active only (simulation speed: in the other clocks
      // every value below equals what it holds, as the formal check's equalities confirm).
      if (s_axil_awvalid || s_axil_wvalid || aw_full_q || w_full_q || s_axil_bvalid ||
          do_write_q) begin
        {do_write_q, w_ok_q, w_rejected_q, w_sel_command_q, w_sel_status_q, w_sel_theta_l_q,
         w_sel_theta_b_q, w_sel_height_q, w_sel_width_q, w_sel_control_q} <= write_ahead(
            s_axil_awvalid & ~aw_full_q, s_axil_wvalid & ~w_full_q, do_write, s_axil_bvalid, s_axil_bready, aw_full_q, w_full_q,
            s_axil_awaddr[7:2], aw_addr_q[7:2], s_axil_wdata[`BS_MODE_BITS:1], w_mode, s_axil_wstrb,
            w_strb_q, {in_theta_b_ok, in_theta_l_ok, in_height_ok, in_width_ok},
            {w_theta_b_ok_q, w_theta_l_ok_q, w_height_ok_q, w_width_ok_q});
      end
      if (w_ok && w_sel_control_q) begin
        cfg_enable_o <= w_data_q[0];
        cfg_mode_o   <= w_mode;
      end
      if (w_ok && w_sel_width_q) cfg_width_o <= w_data_q[SIZE_W-1:0];
      if (w_ok && w_sel_height_q) cfg_height_o <= w_data_q[SIZE_W-1:0];
      if (w_ok && w_sel_theta_b_q) cfg_theta_b_o <= w_data_q[`BS_THETA_B_BITS-1:0];
      if (w_ok && w_sel_theta_l_q) cfg_theta_l_o <= w_data_q[`BS_THETA_L_BITS-1:0];
      // read channel
      if (s_axil_arvalid && !s_axil_rvalid) begin
        s_axil_rvalid <= 1'b1;
        {s_axil_rresp, s_axil_rdata} <= read_word(s_axil_araddr[7:2]);
      end else if (s_axil_rvalid && s_axil_rready) begin
        s_axil_rvalid <= 1'b0;
      end
      // status and counters. The counters clear one clock after the write, from clear_o (as the
      // frame counter in bs_frame_sync does), and that clear wins over the clock's events: the
      // write's decode then reaches the counters' 160 flip-flops from one register, not through
      // its compare and decode logic (that path, 7.5 ns of routing across the chip, was the
      // worst in 2 of 10 placements of session 14's netlist).
      if (events || status_pending) status_q <= status_now | status_set;
      // (only in a write's clock and the one after: w1c and w_rejected are 0 in any other, and
      // status_set_q matters only beside a non-zero status_w1c_q; simulation speed)
      if (do_write || status_pending) begin
        status_w1c_q <= w1c;
        status_rej_q <= w_rejected;
      end
      if (do_write) status_set_q <= status_set;
      clear_o <= w_clear;
      if (clear_o) begin
        malformed_count_q <= 32'd0;
        dropped_records_q <= 32'd0;
        exhausted_count_q <= 32'd0;
        dropped_regions_q <= 32'd0;
        record_count_q    <= 32'd0;
      end else if (events) begin
        malformed_count_q <= malformed_count_q + {31'd0, malformed_i};
        dropped_records_q <= dropped_records_q + {30'd0, rec_drop_i} + {31'd0, img_drop_i} +
            {31'd0, frame_drop_i};
        exhausted_count_q <= exhausted_count_q +
            {31'd0, record_done_i & record_flags_i[BS_FLAG_LABELS_EXHAUSTED]};
        dropped_regions_q <= dropped_regions_q + {30'd0, region_drop_i};
        record_count_q <= record_count_q + {31'd0, record_done_i};
      end
    end
  end

`ifdef FORMAL
  // Formal properties (testbenches/formal/run.sh axil_regs, docs/results/verification.md
  // "Formal checks"), in the style of ZipCPU's faxil_slave: assumptions on what the AXI4-Lite
  // master drives, assertions on what this slave drives. The event inputs are free.
  reg f_past_valid = 1'b0;
  always @(posedge clk) f_past_valid <= 1'b1;
  always @(*) if (!f_past_valid) assume (!rst_n);

  // the master: nothing valid in reset; a valid request stays valid, its payload stable, until
  // it is taken
  always @(*)
    if (!rst_n) assume (!s_axil_awvalid && !s_axil_wvalid && !s_axil_arvalid);
  always @(posedge clk)
    if (f_past_valid && $past(rst_n) && rst_n) begin
      if ($past(s_axil_awvalid && !s_axil_awready))
        assume (s_axil_awvalid && s_axil_awaddr == $past(s_axil_awaddr));
      if ($past(s_axil_wvalid && !s_axil_wready))
        assume (s_axil_wvalid && s_axil_wdata == $past(s_axil_wdata) &&
                s_axil_wstrb == $past(s_axil_wstrb));
      if ($past(s_axil_arvalid && !s_axil_arready))
        assume (s_axil_arvalid && s_axil_araddr == $past(s_axil_araddr));
    end

  // requests accepted and not yet answered, per channel
  wire f_aw_hs = s_axil_awvalid & s_axil_awready;
  wire f_w_hs = s_axil_wvalid & s_axil_wready;
  wire f_b_hs = s_axil_bvalid & s_axil_bready;
  wire f_ar_hs = s_axil_arvalid & s_axil_arready;
  wire f_r_hs = s_axil_rvalid & s_axil_rready;
  reg [2:0] f_aw_out = 3'd0;
  reg [2:0] f_w_out = 3'd0;
  reg [2:0] f_r_out = 3'd0;
  reg [5:0] f_r_addr = 6'd0;  // word address of the read being answered
  reg       f_r_busy = 1'b0;  // core_busy_q when that read was taken
  always @(posedge clk) begin
    if (!rst_n) begin
      f_aw_out <= 3'd0;
      f_w_out  <= 3'd0;
      f_r_out  <= 3'd0;
    end else begin
      f_aw_out <= f_aw_out + {2'd0, f_aw_hs} - {2'd0, f_b_hs};
      f_w_out  <= f_w_out + {2'd0, f_w_hs} - {2'd0, f_b_hs};
      f_r_out  <= f_r_out + {2'd0, f_ar_hs} - {2'd0, f_r_hs};
    end
    if (f_ar_hs) f_r_addr <= s_axil_araddr[7:2];
    if (f_ar_hs) f_r_busy <= core_busy_q;
  end

  // STATUS as updated in the write's own clock (the form before session 16): the deferred
  // update must read the same in every clock
  reg [STATUS_STICKY_BITS-1:0] f_status_ref = {STATUS_STICKY_BITS{1'b0}};
  always @(posedge clk)
    if (!rst_n) f_status_ref <= {STATUS_STICKY_BITS{1'b0}};
    else begin
      f_status_ref <= (f_status_ref & ~w1c) | status_set;
      if (w_rejected) f_status_ref[BS_STATUS_CONFIG_REJECTED] <= 1'b1;
    end

  // the read data a read of word address f_r_addr must return (the constant registers only)
  wire f_r_mapped = ({f_r_addr, 2'b00} <= BS_REG_COMMAND);

  always @(posedge clk) begin
    // no response in the clock after reset
    if (f_past_valid && !$past(rst_n)) assert (!s_axil_bvalid && !s_axil_rvalid);
    if (f_past_valid && rst_n && $past(rst_n)) begin
      // a response stays valid and stable until taken
      if ($past(s_axil_bvalid && !s_axil_bready))
        assert (s_axil_bvalid && s_axil_bresp == $past(s_axil_bresp));
      if ($past(s_axil_rvalid && !s_axil_rready))
        assert (s_axil_rvalid && s_axil_rdata == $past(s_axil_rdata) &&
                s_axil_rresp == $past(s_axil_rresp));
      // a write whose address and data are both in and no response pending is answered at the
      // next clock; a read is answered at the clock after its address is taken
      if ($past(f_aw_out != 3'd0 && f_w_out != 3'd0 && !s_axil_bvalid)) assert (s_axil_bvalid);
      if ($past(f_ar_hs)) assert (s_axil_rvalid);
      // one response per accepted request: a write response only for an address and a data
      // phase taken and not yet answered, then the response is counted off
      if ($rose(s_axil_bvalid)) assert ($past(f_aw_out != 3'd0 && f_w_out != 3'd0));
      // a configuration register changes only with the OKAY response of its write
      if ($changed(cfg_enable_o) || $changed(cfg_mode_o) || $changed(cfg_width_o) ||
          $changed(cfg_height_o) || $changed(cfg_theta_b_o) || $changed(cfg_theta_l_o))
        assert ($rose(s_axil_bvalid) && s_axil_bresp == RESP_OKAY);
      // CONFIG_REJECTED is set only with an SLVERR write response
      if ($rose(status_now[BS_STATUS_CONFIG_REJECTED]))
        assert ($rose(s_axil_bvalid) && s_axil_bresp == RESP_SLVERR);
      // CLEAR_COUNTERS is one clock long
      assert (!(clear_o && $past(clear_o)));
    end
    if (rst_n) begin
      // no response without a request
      if (s_axil_bvalid) assert (f_aw_out != 3'd0 && f_w_out != 3'd0);
      if (s_axil_rvalid) assert (f_r_out != 3'd0);
      // one address and one data phase held beside one unanswered response at most; one read
      // at a time (arready = !rvalid); the counts are the slots and the pending response
      assert (f_aw_out == {2'd0, aw_full_q} + {2'd0, s_axil_bvalid});
      assert (f_w_out == {2'd0, w_full_q} + {2'd0, s_axil_bvalid});
      assert (f_r_out == {2'd0, s_axil_rvalid});
      assert (!(s_axil_arready && s_axil_rvalid));
      // response codes: OKAY or SLVERR only; an unmapped read answers SLVERR and 0, a mapped
      // one OKAY; the constant registers read their values
      if (s_axil_bvalid) assert (s_axil_bresp == RESP_OKAY || s_axil_bresp == RESP_SLVERR);
      if (s_axil_rvalid) begin
        assert (s_axil_rresp == (f_r_mapped ? RESP_OKAY : RESP_SLVERR));
        if (!f_r_mapped) assert (s_axil_rdata == 32'd0);
        if ({f_r_addr, 2'b00} == BS_REG_ID) assert (s_axil_rdata == BS_ID_VALUE);
        if ({f_r_addr, 2'b00} == BS_REG_VERSION) assert (s_axil_rdata == BS_VERSION_VALUE);
        if ({f_r_addr, 2'b00} == BS_REG_COMMAND) assert (s_axil_rdata == 32'd0);
        // STATUS: BUSY is the sampled core_busy_i of the clock before the read was taken, and
        // the bits above it read 0
        if ({f_r_addr, 2'b00} == BS_REG_STATUS)
          assert (s_axil_rdata[BS_STATUS_BUSY] == f_r_busy &&
                  s_axil_rdata[31:BS_STATUS_BUSY+1] == 0);
      end
      if (f_past_valid && $past(rst_n)) assert (core_busy_q == $past(core_busy_i));
      assert (status_now == f_status_ref);
      // the write decided a clock ahead is the decode of the held address and data
      assert (do_write_q == (aw_full_q && w_full_q && !s_axil_bvalid));
      assert (w_sel_control_q == (waddr == BS_REG_CONTROL) &&
              w_sel_width_q == (waddr == BS_REG_WIDTH) &&
              w_sel_height_q == (waddr == BS_REG_HEIGHT) &&
              w_sel_theta_b_q == (waddr == BS_REG_THETA_B) &&
              w_sel_theta_l_q == (waddr == BS_REG_THETA_L) &&
              w_sel_status_q == (waddr == BS_REG_STATUS) &&
              w_sel_command_q == (waddr == BS_REG_COMMAND));
      if (do_write_q)
        assert ({w_ok_q, w_rejected_q} == ((w_strb_q != 4'hF) ? 2'b00 :
                (write_decode(waddr, w_mode, w_width_ok_q, w_height_ok_q, w_theta_l_ok_q,
                              w_theta_b_ok_q) == 2'b11) ? 2'b10 :
                (write_decode(waddr, w_mode, w_width_ok_q, w_height_ok_q, w_theta_l_ok_q,
                              w_theta_b_ok_q) == 2'b10) ? 2'b01 : 2'b00));
      else assert (!w_ok_q && !w_rejected_q);
      // reachability (run.sh CHECK RTL WORK DEPTH cover): both write responses, a read
      cover (s_axil_bvalid && s_axil_bresp == RESP_OKAY && cfg_width_o != RESET_WIDTH);
      cover (s_axil_bvalid && s_axil_bresp == RESP_SLVERR);
      cover (f_r_hs);
      // the configuration always holds a legal value (invalid writes are rejected)
      assert (cfg_mode_o != 2'd3);
      assert (cfg_width_o[1:0] == 2'b00 && cfg_width_o >= BS_MIN_WIDTH && cfg_width_o <= MAX_WIDTH);
      assert (cfg_height_o[1:0] == 2'b00 && cfg_height_o >= BS_MIN_HEIGHT &&
              cfg_height_o <= MAX_HEIGHT);
      assert (cfg_theta_l_o >= 5'd1 && cfg_theta_l_o <= BS_MAX_THETA_L);
      // the value checks taken with the write data equal the checks of the held data
      assert (w_width_ok_q == ((w_data_q[1:0] == 2'b00) && (w_data_q >= BS_MIN_WIDTH) &&
                               (w_data_q <= MAX_WIDTH)));
      assert (w_height_ok_q == ((w_data_q[1:0] == 2'b00) && (w_data_q >= BS_MIN_HEIGHT) &&
                                (w_data_q <= MAX_HEIGHT)));
      assert (w_theta_l_ok_q == ((w_data_q >= 32'd1) && (w_data_q <= BS_MAX_THETA_L)));
      assert (w_theta_b_ok_q == (w_data_q[31:`BS_THETA_B_BITS] == 0));
    end
  end
`endif

endmodule

`default_nettype wire
