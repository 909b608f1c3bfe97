// bs_fifo: synchronous FIFO on a bs_sdp_ram with a first-word-fall-through output register.
//
// Why this shape: the RAM has a registered read port (the block-RAM form), so a word needs two
// clocks from the RAM to the output. Two prefetch registers (the RAM's read register, "mid",
// and the output register) keep one word per clock flowing while the consumer takes one word
// per clock, and let the consumer stall at any time. count_o / free_o count the words in the
// RAM only (the two prefetch registers are extra capacity); they are registers, exact for the
// pushes of every clock before the current one, which is what the producers' room checks use.
// A push into a full RAM is ignored (producers never do it; see the FORMAL property).
//
// Timing (session 19): the push decision reaches the RAM's write enable (on ECP5 the byte
// enables of every DP16KD the RAM spans) through as little logic as possible. "RAM full" is
// count_o's top bit (count_o <= DEPTH), not a comparison, and the producer's usual room test,
// free_o >= 2 (an item and the slot it keeps for its frame's last item), is a register,
// room2_o, computed a clock ahead from the counts (asserted under FORMAL to equal the direct
// test), so a producer's push needs no comparator either.
//
// C++ twin: blinkspot::model::bs_fifo.
`default_nettype none

module bs_fifo #(
    parameter integer DATA_WIDTH = 34,   // bits per word
    parameter integer DEPTH      = 1024  // words in the RAM, a power of two >= 4
) (
    input  wire                      clk,
    input  wire                      rst_n,
    input  wire                      push_i,
    input  wire [    DATA_WIDTH-1:0] push_data_i,
    input  wire                      pop_i,        // consumer ready: takes out_data_o if out_valid_o
    output reg                       out_valid_o,
    output reg  [    DATA_WIDTH-1:0] out_data_o,
    output reg  [$clog2(DEPTH):0]    count_o,      // words in the RAM
    output reg  [$clog2(DEPTH):0]    free_o,       // DEPTH - count_o
    output reg                       room2_o,      // free_o >= 2 (a register, see above)
    output wire                      nonempty_o    // any word anywhere in the FIFO
`ifdef FORMAL
`ifdef BS_FORMAL_RAM_PEEK
    ,
    // the queue's storage (formal only): the RAM's words, the read pointer, the read register
    // (k-induction invariants on the items queued, bs_record_builder)
    output wire [DATA_WIDTH*DEPTH-1:0] f_mem_o,
    output wire [$clog2(DEPTH)-1:0]  f_rptr_o,
    output wire                      f_mid_valid_o,
    output wire [    DATA_WIDTH-1:0] f_mid_data_o
`endif
`endif
);
  localparam integer AW = $clog2(DEPTH);  // RAM address bits

  initial begin
    if (DEPTH < 4 || (1 << AW) != DEPTH) begin
      $display("bs_fifo: DEPTH must be a power of two >= 4");
      $finish;
    end
  end

  reg  [AW-1:0] wptr_q;
  reg  [AW-1:0] rptr_q;
  reg           mid_valid_q;  // the RAM's read register holds a word
  wire [DATA_WIDTH-1:0] ram_rdata;

  // The FIFO is busy: a push, a word in the RAM, in the read register or in the output
  // register. Otherwise every strobe below is 0 and the counts hold (each strobe has one of
  // these terms as a factor), so the logic is evaluated under this condition only: the
  // Verilated model skips it in idle clocks (simulation speed, docs/results/performance.md
  // "Verilated RTL"; the same function of the same registers and inputs).
  wire          active = push_i | nonempty_o;
  reg           pop, move, re, we;
  reg  [AW:0]   count_d, free_d;
  reg           room2_d;
  // free_o >= 3 and >= 1, from the register alone: room2_o's next value after a word in or out
  wire          free_ge3 = (|free_o[AW:2]) | (&free_o[1:0]);
  wire          free_ge1 = ~count_o[AW];
  always @* begin
    pop = 1'b0;
    move = 1'b0;
    re = 1'b0;
    we = 1'b0;
    count_d = count_o;
    free_d = free_o;
    room2_d = room2_o;
    if (active) begin
      pop = out_valid_o & pop_i;
      move = mid_valid_q & (~out_valid_o | pop);
      re = (count_o != 0) & (~mid_valid_q | move);
      // the RAM is full exactly when count_o's top bit is set (count_o <= DEPTH): no
      // comparator between the push and the RAM's write enable (timing)
      we = push_i & ~count_o[AW];
      if (we & ~re) begin
        count_d = count_o + 1'b1;
        free_d = free_o - 1'b1;
        room2_d = free_ge3;
      end else if (re & ~we) begin
        count_d = count_o - 1'b1;
        free_d = free_o + 1'b1;
        room2_d = free_ge1;
      end
    end
  end

  assign nonempty_o = (count_o != 0) | mid_valid_q | out_valid_o;

  bs_sdp_ram #(
      .DATA_WIDTH(DATA_WIDTH),
      .ADDR_WIDTH(AW)
  ) u_ram (
      .clk    (clk),
      .we_i   (we),
      .waddr_i(wptr_q),
      .wdata_i(push_data_i),
      .re_i   (re),
      .raddr_i(rptr_q),
      .rdata_o(ram_rdata)
`ifdef FORMAL
`ifdef BS_FORMAL_RAM_PEEK
      ,
      .f_mem_o(f_mem_o)
`endif
`endif
  );

  always @(posedge clk) begin
    if (!rst_n) begin
      wptr_q      <= {AW{1'b0}};
      rptr_q      <= {AW{1'b0}};
      mid_valid_q <= 1'b0;
      out_valid_o <= 1'b0;
      out_data_o  <= {DATA_WIDTH{1'b0}};
      count_o     <= {(AW + 1) {1'b0}};
      free_o      <= DEPTH[AW:0];
      room2_o     <= 1'b1;  // DEPTH >= 4
    end else if (active) begin
      if (we) wptr_q <= wptr_q + 1'b1;
      if (re) rptr_q <= rptr_q + 1'b1;
      if (re) mid_valid_q <= 1'b1;
      else if (move) mid_valid_q <= 1'b0;
      if (move) begin
        out_valid_o <= 1'b1;
        out_data_o  <= ram_rdata;
      end else if (pop) begin
        out_valid_o <= 1'b0;
      end
      count_o <= count_d;
      free_o  <= free_d;  // = DEPTH - count_d
      room2_o <= room2_d;  // = free_d >= 2
    end
  end

`ifdef FORMAL
  // The producers' contract: never push into a full RAM (checked as an assertion where the
  // producer is in the design, assumed when this module is proven on its own). The counts are
  // consistent; the output is AXI-stable while the consumer stalls.
`ifdef BS_FORMAL_RAM_PEEK
  assign f_rptr_o = rptr_q;
  assign f_mid_valid_o = mid_valid_q;
  assign f_mid_data_o = ram_rdata;
`endif
  reg past_valid_q = 1'b0;
  always @(posedge clk) past_valid_q <= 1'b1;
  always @(*) if (!past_valid_q) assume (!rst_n);
  always @(posedge clk) begin
    if (past_valid_q && rst_n) begin
`ifdef BS_FIFO_STANDALONE
      assume (!(push_i && count_o == DEPTH[AW:0]));
`else
      assert (!(push_i && count_o == DEPTH[AW:0]));
`endif
      cover (count_o == DEPTH[AW:0]);  // reachability: the RAM full
      assert (count_o + free_o == DEPTH[AW:0]);
      assert (count_o <= DEPTH[AW:0]);
      // the registered room test is the direct one, and "full" is the top bit
      assert (room2_o == (free_o >= 2));
      assert (count_o[AW] == (count_o == DEPTH[AW:0]));
      // the RAM's words are the count_o from the read pointer on (k-induction of the queues'
      // contents)
      assert (wptr_q == rptr_q + count_o[AW-1:0]);
      if ($past(rst_n) && $past(out_valid_o && !pop_i)) begin
        assert (out_valid_o);
        assert (out_data_o == $past(out_data_o));
      end
    end
  end
`endif

endmodule

`default_nettype wire
