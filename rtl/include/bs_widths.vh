// bs_widths.vh: the one home of blinkspot's RTL field widths, in bits (docs/interfaces.md 2.1,
// docs/architecture.md 2.1 and 2.2). Its C++ twin is cmodel/include/blinkspot/params.hpp
// (every `BS_X_BITS here is kXBits there); the test params_header_matches_rtl_defs keeps the
// two equal.
//
// Why a second header beside bs_defs.vh: port lists come before the module body, and
// bs_defs.vh holds localparams, which Verilog-2005 allows only inside a module. So every width
// that a port needs is a macro here, included before `module`; bs_defs.vh keeps the
// localparams (values, addresses, bit positions) and is included inside the module body.
// Only plain decimal values here: scripts/check_params.py reads them.
`ifndef BS_WIDTHS_VH
`define BS_WIDTHS_VH

// Input pixels.
`define BS_PIXEL_BITS 8  // one grey-level pixel; 4 of them in a 32-bit beat (s_axis_tdata)
`define BS_BEAT_MASK_BITS 4  // one set-pixel bit per pixel of a beat (= BS_PIXELS_PER_BEAT)

// Frame descriptor (header H1 .. H3) and configuration registers.
`define BS_FRAME_INDEX_BITS 32  // H1: the frame counter, wraps at 2^32
`define BS_IMAGE_SIZE_BITS 12  // WIDTH / HEIGHT in pixels, up to 2048 = 2^11 (12 bits)
`define BS_THETA_B_BITS 8  // H3[15:8]: a threshold on an 8-bit pixel, 0 .. 255
`define BS_THETA_L_BITS 5  // H3[20:16]: a cell pixel count threshold, 1 .. 16
`define BS_RECORD_VERSION_BITS 8  // H3[7:0]: RECORD_VERSION
`define BS_MODE_BITS 2  // CONTROL.MODE: records, raw, binary

// Cell sums (bs_cell_accumulator -> bs_labeler, docs/architecture.md 2.1).
`define BS_CELL_M00_BITS 5  // set pixels of a 4 x 4 cell, 0 .. 16
`define BS_CELL_SX_BITS 5  // sum of (x mod 4) over them, 0 .. 4 * (0 + 1 + 2 + 3) = 24
`define BS_CELL_SY_BITS 6  // sum of (y mod 4) over them, 0 .. 24 as sx (one bit to spare)

// Labeler items (bs_labeler -> bs_record_builder, docs/architecture.md 2.2) and region entries.
`define BS_ITEM_KIND_BITS 2  // HEADER, REGION, TRAILER
`define BS_M00_BITS 23  // R0: set pixels of a region, <= 2048 x 2048 = 2^22 (23 bits)
`define BS_M10_BITS 32  // R1: sum of x, <= 2048 * (0 + .. + 2047) < 2^32
`define BS_M01_BITS 32  // R2: sum of y, as m10
`define BS_CELL_COORD_BITS 9  // R3 / R4: a cell column or row, 0 .. 2048 / 4 - 1 = 511

// Record words.
`define BS_HALF_WORD_BITS 16  // a field in one half of a 32-bit word (H2, R3, R4, T2, MAX_SIZE)
`define BS_DROPPED_COUNT_BITS 16  // T2[31:16]: dropped_regions, saturates at 65535
`define BS_TRAILER_FLAGS_BITS 4  // T2[3:0]: the 4 flags of T2[15:0] (BS_FLAG_* of bs_defs.vh)

`endif  // BS_WIDTHS_VH
