// params.hpp: the one home of blinkspot's C++ constants, twin of rtl/include/bs_defs.vh and
// rtl/include/bs_widths.vh (docs/interfaces.md). The test params_header_matches_rtl_defs keeps
// them equal: every `BS_X` localparam or `define there is `kX` here. (The RTL needs two
// headers because port widths must be macros, localparams living only inside a module; here
// one header does.)
#pragma once

#include <cstdint>

namespace blinkspot {

// Geometry of the stream and of a cell.
inline constexpr int kPixelsPerBeat = 4;
inline constexpr int kCellSize = 4;
inline constexpr int kMinWidth = 16;
inline constexpr int kMinHeight = 4;

// Build parameters of the default RTL configuration (blinkspot_top parameters).
inline constexpr int kDefaultMaxWidth = 512;
inline constexpr int kDefaultMaxHeight = 512;
inline constexpr int kDefaultMaxLabels = 2048;
// The largest build the design supports (and the size the rtl engine is built for).
inline constexpr int kLargestMaxWidth = 2048;
inline constexpr int kLargestMaxHeight = 2048;
// The range of MAX_LABELS the labeler accepts.
inline constexpr int kMinMaxLabels = 4;
inline constexpr int kLargestMaxLabels = 65536;
// The record builder's item FIFO, when blinkspot_top derives its depth (ITEM_FIFO_DEPTH = 0):
// a power of two >= MAX_WIDTH / 4 (the labeler's largest REGION burst), at least this.
inline constexpr int kMinItemFifoDepth = 256;
// OUT_FIFO_DEPTH: a power of two in this range (the record builder counts free words in at most
// 20 bits; below 16 words a header and trailer would not fit beside the record being sent).
inline constexpr int kMinOutFifoDepth = 16;
inline constexpr int kLargestOutFifoDepth = 524288;
// bs_sdp_ram's zero-initialization limit in the RTL (bs_defs.vh says why); the model's RAMs start
// at zero whatever their size, which the RTL never depends on.
inline constexpr int kRamZeroInitMaxWords = 2048;

// Record words (docs/interfaces.md section 2.1).
inline constexpr std::uint32_t kSyncHeader = 0x4B505342u;   // bytes "BSPK"
inline constexpr std::uint32_t kSyncTrailer = 0x444E4542u;  // bytes "BEND"
inline constexpr std::uint32_t kRecordVersion = 1;
inline constexpr int kHeaderWords = 4;
inline constexpr int kRegionWords = 5;
inline constexpr int kTrailerWords = 4;
inline constexpr std::uint32_t kCrcInit = 0xFFFFFFFFu;
inline constexpr std::uint32_t kCrcPolyRefl = 0xEDB88320u;
inline constexpr std::uint32_t kCrcXorout = 0xFFFFFFFFu;
// An entry's m00 never exceeds this (2048 x 2048 pixels), so it never equals a sync word.
inline constexpr std::uint32_t kMaxM00 = 1u << 22;

// Field widths in bits (rtl/include/bs_widths.vh, where each one's reason is given).
inline constexpr int kPixelBits = 8;
inline constexpr int kBeatMaskBits = 4;
inline constexpr int kFrameIndexBits = 32;
inline constexpr int kImageSizeBits = 12;
inline constexpr int kThetaBBits = 8;
inline constexpr int kThetaLBits = 5;
inline constexpr int kRecordVersionBits = 8;
inline constexpr int kModeBits = 2;
inline constexpr int kCellM00Bits = 5;
inline constexpr int kCellSxBits = 5;
inline constexpr int kCellSyBits = 6;
inline constexpr int kItemKindBits = 2;
inline constexpr int kM00Bits = 23;
inline constexpr int kM10Bits = 32;
inline constexpr int kM01Bits = 32;
inline constexpr int kCellCoordBits = 9;
inline constexpr int kHalfWordBits = 16;
inline constexpr int kDroppedCountBits = 16;
inline constexpr int kTrailerFlagsBits = 4;
static_assert(kBeatMaskBits == kPixelsPerBeat && kPixelBits * kPixelsPerBeat == 32);
static_assert(kMaxM00 < (std::uint32_t{1} << kM00Bits));

// Trailer flags (T2[15:0]), as bit positions.
inline constexpr int kFlagMalformed = 0;
inline constexpr int kFlagLabelsExhausted = 1;
inline constexpr int kFlagRegionsDropped = 2;
inline constexpr int kFlagLabelerOverrun = 3;

// Labeler -> record builder item kinds.
inline constexpr int kItemHeader = 0;
inline constexpr int kItemRegion = 1;
inline constexpr int kItemTrailer = 2;

// Output modes (CONTROL.MODE).
inline constexpr int kModeRecords = 0;
inline constexpr int kModeRaw = 1;
inline constexpr int kModeBinary = 2;

// Register map (byte addresses).
inline constexpr std::uint32_t kRegId = 0x00;
inline constexpr std::uint32_t kRegVersion = 0x04;
inline constexpr std::uint32_t kRegMaxSize = 0x08;
inline constexpr std::uint32_t kRegMaxLabels = 0x0C;
inline constexpr std::uint32_t kRegControl = 0x10;
inline constexpr std::uint32_t kRegWidth = 0x14;
inline constexpr std::uint32_t kRegHeight = 0x18;
inline constexpr std::uint32_t kRegThetaB = 0x1C;
inline constexpr std::uint32_t kRegThetaL = 0x20;
inline constexpr std::uint32_t kRegStatus = 0x24;
inline constexpr std::uint32_t kRegFrameCount = 0x28;
inline constexpr std::uint32_t kRegMalformedCount = 0x2C;
inline constexpr std::uint32_t kRegDroppedRecords = 0x30;
inline constexpr std::uint32_t kRegExhaustedCount = 0x34;
inline constexpr std::uint32_t kRegDroppedRegions = 0x38;
inline constexpr std::uint32_t kRegRecordCount = 0x3C;
inline constexpr std::uint32_t kRegCommand = 0x40;
inline constexpr std::uint32_t kIdValue = 0x4B505342u;
inline constexpr std::uint32_t kVersionValue = 0x00010001u;

// STATUS bits.
inline constexpr int kStatusMalformed = 0;
inline constexpr int kStatusLabelsExhausted = 1;
inline constexpr int kStatusRegionsDropped = 2;
inline constexpr int kStatusLabelerOverrun = 3;
inline constexpr int kStatusRecordDropped = 4;
inline constexpr int kStatusConfigRejected = 5;
inline constexpr int kStatusInFrame = 8;
inline constexpr int kStatusActiveEnable = 9;
inline constexpr int kStatusBusy = 10;

// Register reset values.
inline constexpr int kDefaultThetaB = 50;
inline constexpr int kDefaultThetaL = 1;
inline constexpr int kDefaultSize = 512;
inline constexpr int kMaxThetaL = 16;

}  // namespace blinkspot
