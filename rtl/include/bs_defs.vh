// bs_defs.vh: the one home of blinkspot's RTL constants (docs/interfaces.md).
// Its C++ twin is cmodel/include/blinkspot/params.hpp; the test
// params_header_matches_rtl_defs keeps the two equal. Include inside a module body.
//
// Why two headers: these are localparams, which Verilog-2005 allows only inside a module, so
// they cannot size a port. The field widths that ports need (m00, frame size, thresholds, cell
// sums, ...) are `define macros in bs_widths.vh instead, included before `module`.

// Geometry of the stream and of a cell.
localparam integer BS_PIXELS_PER_BEAT = 4;   // pixels in one 32-bit beat
localparam integer BS_CELL_SIZE       = 4;   // a cell is BS_CELL_SIZE x BS_CELL_SIZE pixels
localparam integer BS_MIN_WIDTH       = 16;  // smallest accepted WIDTH register value
localparam integer BS_MIN_HEIGHT      = 4;   // smallest accepted HEIGHT register value

// Limits of the build parameters (MAX_WIDTH, MAX_HEIGHT, MAX_LABELS) that the modules check.
localparam integer BS_LARGEST_MAX_WIDTH  = 2048;   // the largest build (the rtl engine's)
localparam integer BS_LARGEST_MAX_HEIGHT = 2048;
localparam integer BS_MIN_MAX_LABELS     = 4;      // smallest MAX_LABELS the labeler accepts
localparam integer BS_LARGEST_MAX_LABELS = 65536;  // largest MAX_LABELS the labeler accepts
// The record builder's item FIFO, when blinkspot_top derives its depth (ITEM_FIFO_DEPTH = 0):
// a power of two >= MAX_WIDTH / 4 (the labeler's largest REGION burst), at least this.
localparam integer BS_MIN_ITEM_FIFO_DEPTH = 256;
// OUT_FIFO_DEPTH: a power of two in this range (the record builder counts free words in at most
// 20 bits; below 16 words a header and trailer would not fit beside the record being sent).
localparam integer BS_MIN_OUT_FIFO_DEPTH     = 16;
localparam integer BS_LARGEST_OUT_FIFO_DEPTH = 524288;
// bs_sdp_ram zero-initializes RAMs of up to this many words (so that simulators agree on
// never-written words; synthesis keeps it as the block RAM's initial content). Larger RAMs, of
// builds with MAX_LABELS above it, start unset: Yosys spends minutes elaborating the loop of an
// 8192-word RAM, the block RAMs start at zero anyway, and the design never reads a word it has
// not written (test icarus_rtl_equals_model_with_every_ram_starting_x).
localparam integer BS_RAM_ZERO_INIT_MAX_WORDS = 2048;

// Record words (docs/interfaces.md section 2.1).
localparam [31:0]  BS_SYNC_HEADER     = 32'h4B505342;  // bytes "BSPK"
localparam [31:0]  BS_SYNC_TRAILER    = 32'h444E4542;  // bytes "BEND"
localparam [7:0]   BS_RECORD_VERSION  = 8'd1;
localparam integer BS_HEADER_WORDS    = 4;
localparam integer BS_REGION_WORDS    = 5;
localparam integer BS_TRAILER_WORDS   = 4;
localparam [31:0]  BS_CRC_INIT        = 32'hFFFFFFFF;
localparam [31:0]  BS_CRC_POLY_REFL   = 32'hEDB88320;
localparam [31:0]  BS_CRC_XOROUT      = 32'hFFFFFFFF;

// Trailer flags (T2[15:0]).
localparam integer BS_FLAG_MALFORMED        = 0;
localparam integer BS_FLAG_LABELS_EXHAUSTED = 1;
localparam integer BS_FLAG_REGIONS_DROPPED  = 2;
localparam integer BS_FLAG_LABELER_OVERRUN  = 3;

// Labeler -> record builder item kinds (docs/architecture.md section 2.2).
localparam [1:0]   BS_ITEM_HEADER  = 2'd0;
localparam [1:0]   BS_ITEM_REGION  = 2'd1;
localparam [1:0]   BS_ITEM_TRAILER = 2'd2;

// Output modes (CONTROL.MODE).
localparam [1:0]   BS_MODE_RECORDS = 2'd0;
localparam [1:0]   BS_MODE_RAW     = 2'd1;
localparam [1:0]   BS_MODE_BINARY  = 2'd2;

// Register map (byte addresses, docs/interfaces.md section 3).
localparam [7:0]   BS_REG_ID              = 8'h00;
localparam [7:0]   BS_REG_VERSION         = 8'h04;
localparam [7:0]   BS_REG_MAX_SIZE        = 8'h08;
localparam [7:0]   BS_REG_MAX_LABELS      = 8'h0C;
localparam [7:0]   BS_REG_CONTROL         = 8'h10;
localparam [7:0]   BS_REG_WIDTH           = 8'h14;
localparam [7:0]   BS_REG_HEIGHT          = 8'h18;
localparam [7:0]   BS_REG_THETA_B         = 8'h1C;
localparam [7:0]   BS_REG_THETA_L         = 8'h20;
localparam [7:0]   BS_REG_STATUS          = 8'h24;
localparam [7:0]   BS_REG_FRAME_COUNT     = 8'h28;
localparam [7:0]   BS_REG_MALFORMED_COUNT = 8'h2C;
localparam [7:0]   BS_REG_DROPPED_RECORDS = 8'h30;
localparam [7:0]   BS_REG_EXHAUSTED_COUNT = 8'h34;
localparam [7:0]   BS_REG_DROPPED_REGIONS = 8'h38;
localparam [7:0]   BS_REG_RECORD_COUNT    = 8'h3C;
localparam [7:0]   BS_REG_COMMAND         = 8'h40;
localparam [31:0]  BS_ID_VALUE            = 32'h4B505342;
localparam [31:0]  BS_VERSION_VALUE       = 32'h00010001;

// STATUS bits.
localparam integer BS_STATUS_MALFORMED        = 0;
localparam integer BS_STATUS_LABELS_EXHAUSTED = 1;
localparam integer BS_STATUS_REGIONS_DROPPED  = 2;
localparam integer BS_STATUS_LABELER_OVERRUN  = 3;
localparam integer BS_STATUS_RECORD_DROPPED   = 4;
localparam integer BS_STATUS_CONFIG_REJECTED  = 5;
localparam integer BS_STATUS_IN_FRAME         = 8;
localparam integer BS_STATUS_ACTIVE_ENABLE    = 9;
localparam integer BS_STATUS_BUSY             = 10;

// Register reset values.
localparam [7:0]   BS_DEFAULT_THETA_B     = 8'd50;
localparam [4:0]   BS_DEFAULT_THETA_L     = 5'd1;
localparam integer BS_DEFAULT_SIZE        = 512;   // WIDTH/HEIGHT reset value, clipped to the maximum
localparam integer BS_MAX_THETA_L         = 16;
