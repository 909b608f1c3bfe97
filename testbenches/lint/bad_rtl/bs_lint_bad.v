// A module with a deliberate lint warning (a width mismatch: 4 bits assigned from 8), so that
// the lint test itself is shown to fail when it should: rtl_lint_catches_a_deliberate_warning
// expects scripts/lint_rtl.sh to fail on this folder.
`default_nettype none
module bs_lint_bad (
    input  wire       clk,
    input  wire [7:0] d_i,
    output reg  [3:0] q_o
);
  always @(posedge clk) q_o <= d_i;
endmodule
`default_nettype wire
