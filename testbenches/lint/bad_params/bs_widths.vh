// A deliberately wrong widths header for the test params_check_catches_a_deliberate_mismatch:
// m00 is 23 bits in rtl/include/bs_widths.vh and cmodel/include/blinkspot/params.hpp.
`ifndef BS_WIDTHS_VH
`define BS_WIDTHS_VH
`define BS_M00_BITS 22  // one bit short
`endif  // BS_WIDTHS_VH
