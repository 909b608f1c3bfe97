// fast_path.cpp: the frame-level fast path (fast_path.hpp) and the "fast" engine (engine.hpp).
#include "blinkspot/fast_path.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "blinkspot/cell_math.hpp"
#include "blinkspot/engine.hpp"
#include "blinkspot/params.hpp"

// Code paths: SSE2 wherever the compiler targets it, AVX2 (with POPCNT, BMI1, BMI2) and PCLMUL
// chosen at run time on x86-64. BLINKSPOT_FAST_SCALAR (plain C++ only) and
// BLINKSPOT_FAST_NO_DISPATCH (SSE2 only) build the other paths, so that test_fastpath can check
// all of them on one machine.
#if defined(__SSE2__) && !defined(BLINKSPOT_FAST_SCALAR)
#define BLINKSPOT_FAST_SSE2 1
#include <emmintrin.h>
#endif
#if defined(BLINKSPOT_FAST_SSE2) && defined(__x86_64__) && defined(__GNUC__) && \
    !defined(BLINKSPOT_FAST_NO_DISPATCH)
#include <immintrin.h>
#define BLINKSPOT_FAST_X86_DISPATCH 1
#endif

namespace blinkspot::fast {
namespace {

using cell_math::CellSums;

constexpr int kByteBits = CHAR_BIT;
constexpr int kBitmapBits = std::numeric_limits<std::uint64_t>::digits;
constexpr int kMaxThetaB = std::numeric_limits<std::uint8_t>::max();
// The column sums of a cell row: kLargestMaxWidth columns and 16 more that 128-bit loads past a
// run's end may read (masked off).
constexpr std::ptrdiff_t kColumnPlane = kLargestMaxWidth + 16;
static_assert(kColumnPlane % 16 == 0);

// ---- CRC-32, slicing by 8 (the table is the one of record.cpp, extended) -------------------

constexpr int kSlices = 8;
constexpr int kByteValues = 1 << kByteBits;
constexpr std::uint32_t kByteMask = kByteValues - 1;
using CrcTables = std::array<std::array<std::uint32_t, kByteValues>, kSlices>;

CrcTables make_crc_tables() {
  CrcTables t{};
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(kByteValues); ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < kByteBits; ++k) c = (c & 1u) ? (c >> 1) ^ kCrcPolyRefl : (c >> 1);
    t[0][i] = c;
  }
  for (int s = 1; s < kSlices; ++s)
    for (int i = 0; i < kByteValues; ++i)
      t[s][i] = (t[s - 1][i] >> kByteBits) ^ t[0][t[s - 1][i] & kByteMask];
  return t;
}

const CrcTables& crc_tables() {
  static const CrcTables tables = make_crc_tables();
  return tables;
}

inline std::uint32_t byte_of(std::uint32_t v, int i) { return (v >> (i * kByteBits)) & kByteMask; }

// ---- Labeling -------------------------------------------------------------------------------
//
// One pass over the cell rows: pixel pass -> active-cell bitmap -> the row's runs. Each run is
// linked to the previous row's runs it touches, found by counting run starts and ends in that
// row's bitmap (popcount) rather than by a merge scan, and added to its class's sums at once.
// Union-find over runs: a class's root is its first run in raster order (every link goes to a
// smaller run index) and holds the class's sums; joining classes (a run under two or more) is
// the rare branch. A region's key run is its leftmost run in its last row, so the order of the
// key runs (raster order, = run index) is the record order: after the last row, the key runs of
// the classes started (and not merged away) are flagged, and the flags read 64 at a time list
// the regions in record order without a sort. (One pass over all runs, asking each whether it
// is its class's key, cost about 3 us more at 32x32; one pass per row over the previous row's
// runs does the same work plus a loop exit per row.)

// A region's sums, kept at its root run, laid out so that adding a run to a region, or folding
// one region into another, is an add of `sums` and a lane-wise max of `bounds` (one vector op
// each, one store each on the AVX2 path). x0 and y0 are kept complemented, so that their max is
// the min. `last` is (row << kRunIndexBits) | (kRunIndexMask - run index) of each run, so that
// its max is the class's first run in its last row: the region's key run, whose raster order
// is the record order, and its last row y1.
constexpr int kRunIndexBits = 17;
constexpr std::uint32_t kRunIndexMask = (std::uint32_t{1} << kRunIndexBits) - 1;
// Runs per frame: at most one per two cells.
static_assert((kLargestMaxWidth / kCellSize + 1) / 2 * (kLargestMaxHeight / kCellSize) <=
              static_cast<int>(kRunIndexMask) + 1);
static_assert(kLargestMaxHeight / kCellSize <= (1 << (32 - kRunIndexBits)));
constexpr int kRegionAlign = 16;  // each half is one 128-bit vector

struct RegionSums {
  alignas(kRegionAlign) std::uint32_t m00;
  std::uint32_t m10;
  std::uint32_t m01;
  std::uint32_t unused;  // 0
  alignas(kRegionAlign) std::uint32_t not_x0;
  std::uint32_t x1;
  std::uint32_t not_y0;
  std::uint32_t last;

  std::uint16_t x0() const { return static_cast<std::uint16_t>(~not_x0); }
  std::uint16_t y0() const { return static_cast<std::uint16_t>(~not_y0); }
  std::uint16_t y1() const { return static_cast<std::uint16_t>(last >> kRunIndexBits); }
  std::int32_t key() const {
    return static_cast<std::int32_t>(kRunIndexMask - (last & kRunIndexMask));
  }
};

// `last` of run `index` in cell row `row`.
inline std::uint32_t run_last(int row, std::int32_t index) {
  return (static_cast<std::uint32_t>(row) << kRunIndexBits) |
         (kRunIndexMask - static_cast<std::uint32_t>(index));
}

// Folds the region `from` into `into` (see RegionSums).
inline void fold_region(RegionSums& into, const RegionSums& from) {
  into.m00 += from.m00;
  into.m10 += from.m10;
  into.m01 += from.m01;
  into.not_x0 = std::max(into.not_x0, from.not_x0);
  into.x1 = std::max(into.x1, from.x1);
  into.not_y0 = std::max(into.not_y0, from.not_y0);
  into.last = std::max(into.last, from.last);
}

// Adds run i, as a region of its own, to its class `root` (i itself for a new class).
inline void add_run(RegionSums* region, std::int32_t root, std::int32_t i, const RegionSums& run) {
  if (root == i)
    region[i] = run;
  else
    fold_region(region[root], run);
}

// The moments of one run.
struct RunMoments {
  std::uint32_t m00;
  std::uint32_t m10;
  std::uint32_t m01;
};

// Set bits 0 .. bit of a bitmap word (bit < kBitmapBits); at bit 63 the shift wraps to 0 and
// the result is all ones.
inline std::uint64_t bits_through(int bit) { return (std::uint64_t{2} << bit) - 1; }

// Set bits 0 .. bit - 1 of a bitmap word (bit < kBitmapBits).
inline std::uint64_t bits_below(int bit) { return (std::uint64_t{1} << bit) - 1; }

// A flag byte: all ones, so that SSE2 movemask reads it.
constexpr std::uint8_t kKeyFlag = std::numeric_limits<std::uint8_t>::max();

// Bit k set where flags[k] is kKeyFlag, for k < kBitmapBits (the flags are 0 or kKeyFlag).
inline std::uint64_t flag_bits(const std::uint8_t* flags) {
  std::uint64_t bits = 0;
#if defined(BLINKSPOT_FAST_SSE2)
  constexpr int kBytes = 16;  // one __m128i
  for (int k = 0; k < kBitmapBits; k += kBytes)
    bits |= static_cast<std::uint64_t>(static_cast<unsigned>(
                _mm_movemask_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(flags + k)))))
            << k;
#else
  for (int k = 0; k < kBitmapBits; ++k) bits |= static_cast<std::uint64_t>(flags[k] & 1u) << k;
#endif
  return bits;
}

// Trailing zeros of a bitmap word, kBitmapBits for 0 (one TZCNT where the target has BMI1).
inline int count_trailing_zeros(std::uint64_t v) {
  return v == 0 ? kBitmapBits : __builtin_ctzll(v);
}

// The run starts (an active cell after an inactive one) and run ends (an active cell before an
// inactive one) of one bitmap word, and the run index of the first start and of the first end
// in it (the row's first run index plus the starts or ends before the word): which of the
// row's runs start up to a cell, or end before it, is one popcount away. Side by side, so that
// the labeling loop needs one pointer for both; 32 bytes, so that a word's index is one shift.
struct alignas(32) EdgeWord {
  std::uint64_t starts;
  std::uint64_t ends;
  std::int32_t starts_before;
  std::int32_t ends_before;
};

// A run of active cells in a row: first and last cell, side by side (one pointer for both).
struct RunCells {
  std::uint16_t x0;
  std::uint16_t x1;
};

}  // namespace

struct Extractor::Impl {
  // Per pixel column of the cell row: colc its set pixels (0..4), colw the sum of (y mod 4) over
  // them (0..6). One buffer, colw at a fixed distance from colc (kColumnPlane), so that the
  // labeling loop needs one pointer for both.
  std::vector<std::uint8_t> column_sums;
  std::uint8_t* colc = nullptr;
  std::uint8_t* colw = nullptr;
  std::vector<EdgeWord> cur_edges, prev_edges;  // this cell row and the one above
  std::vector<std::uint64_t> cell_bits;         // the pixel pass's active bitmap of the cell row
  std::vector<RunCells> runs;                   // this row's runs
  std::vector<std::int32_t> parent;             // union-find link of each run
  std::vector<RegionSums> regions;              // per run: its region's sums if it is a root
  std::int32_t nruns = 0;
  std::vector<std::int32_t> order;      // the first nregions: root of each region, in record order
  std::vector<std::int32_t> new_roots;  // the runs that started a class, in raster order
  std::vector<std::uint8_t> key_flags;  // per run: kKeyFlag if it is a region's key run
  std::vector<std::int32_t> root_at_key;  // per key run: its region's root
  std::int32_t nregions = 0;
  std::vector<std::uint32_t> words;  // scratch for Extractor::extract

  template <bool kAvx2>
  void cell_row(const std::uint8_t* const* lines, int width, int theta_b, int theta_l);
  RunMoments run_moments(int x0, int x1, int y) const;
  RegionSums run_region(int x0, int x1, int y, std::int32_t i) const;
  void label(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride, int theta_b,
             int theta_l);
  template <bool kAvx2>
  void label_rows(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride,
                  int theta_b, int theta_l);
#if defined(BLINKSPOT_FAST_X86_DISPATCH)
  void label_avx2(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride,
                  int theta_b, int theta_l);
#endif
  std::int32_t find_root(std::int32_t t);
  std::int32_t join_above(std::int32_t first, int count);
  void append_words(std::vector<std::uint32_t>& out, const Record& header) const;
};

#if defined(BLINKSPOT_FAST_SSE2)
namespace {
constexpr int kVec = static_cast<int>(sizeof(__m128i));
constexpr int kAllBytes = (1 << kVec) - 1;  // _mm_movemask_epi8 of an all-ones vector
constexpr int kHalfVec = kVec / 2;

// kVec bytes of 0xFF, then kVec zeros: a load at kVec - n keeps the first n bytes.
constexpr std::array<std::uint8_t, 2 * kVec> make_keep_table() {
  std::array<std::uint8_t, 2 * kVec> t{};
  for (int i = 0; i < kVec; ++i) t[i] = std::numeric_limits<std::uint8_t>::max();
  return t;
}
alignas(kVec) constexpr std::array<std::uint8_t, 2 * kVec> kKeepTable = make_keep_table();
}  // namespace
#endif

#if defined(BLINKSPOT_FAST_X86_DISPATCH)
namespace {

__attribute__((target("avx2"))) inline __m256i load_avx2(const std::uint8_t* p) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
}

// 1 where pixel_set (I > theta_B), 0 elsewhere, for 32 pixels.
__attribute__((target("avx2"))) inline __m256i set_pixels_avx2(__m256i pixels, __m256i thb,
                                                               __m256i one) {
  return _mm256_min_epu8(_mm256_subs_epu8(pixels, thb), one);
}

// One group of 32 pixel columns (8 cells) of the 4 lines from column x on, with AVX2: stores
// its column sums and returns its active cells (bit k for cell k of the group). kAnySetPixel:
// theta_L is 1, so a cell is active when any of its 4 column sums is not 0 (one compare instead
// of adding them up).
template <bool kAnySetPixel>
__attribute__((target("avx2"))) inline unsigned cell_group_avx2(const std::uint8_t* const* lines,
                                                                int x, __m256i thb, __m256i thl,
                                                                std::uint8_t* c_out,
                                                                std::uint8_t* w_out) {
  const __m256i one = _mm256_set1_epi8(1);
  const __m256i s0 = set_pixels_avx2(load_avx2(lines[0] + x), thb, one),
                s1 = set_pixels_avx2(load_avx2(lines[1] + x), thb, one),
                s2 = set_pixels_avx2(load_avx2(lines[2] + x), thb, one),
                s3 = set_pixels_avx2(load_avx2(lines[3] + x), thb, one);
  const __m256i t2 = _mm256_add_epi8(s2, s3);
  const __m256i t1 = _mm256_add_epi8(s1, t2);
  const __m256i c = _mm256_add_epi8(s0, t1);
  const __m256i w = _mm256_add_epi8(_mm256_add_epi8(t1, t2), s3);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(c_out + x), c);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(w_out + x), w);
  if constexpr (kAnySetPixel) {
    // A cell's 4 column sums (each <= 4) as one 32-bit lane are a positive int when not all 0:
    // a signed compare gives the active mask without inverting it.
    return static_cast<unsigned>(
        _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(c, _mm256_setzero_si256()))));
  } else {
    // m00 of each cell (4 columns = one 32-bit lane) in the lane's low byte.
    const __m256i low_byte = _mm256_set1_epi32(static_cast<int>(kByteMask));
    __m256i t = _mm256_add_epi8(c, _mm256_srli_epi16(c, kByteBits));
    t = _mm256_add_epi8(t, _mm256_srli_epi32(t, 2 * kByteBits));
    t = _mm256_and_si256(t, low_byte);
    return static_cast<unsigned>(
        _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(t, thl))));
  }
}

// The SSE2 loop of cell_row below, 32 pixels (8 cells) at a time with AVX2, for CPUs that have
// it. Returns the first column it did not process. No test for dark groups: in a blink-spot
// frame dark and bright groups alternate at random, and the mispredicted skip cost more than
// the column sums it saved (-4 us at 32x32). Four groups per step, so that the bitmap word is
// updated once per 32 cells.
template <bool kAnySetPixel>
__attribute__((target("avx2"))) inline int cell_row_avx2(const std::uint8_t* const* lines,
                                                         int width, int theta_b, int theta_l,
                                                         std::uint8_t* c_out, std::uint8_t* w_out,
                                                         std::uint64_t* b_out) {
  constexpr int kGroup = static_cast<int>(sizeof(__m256i));
  constexpr int kCellsPerGroup = kGroup / kCellSize;
  // Groups per bitmap update: 32 cells, half a bitmap word (two groups per update: +0.8 us at
  // 16x16).
  constexpr int kGroupsPerUpdate = 4;
  static_assert(kBitmapBits % (kGroupsPerUpdate * kCellsPerGroup) == 0);
  const __m256i thb = _mm256_set1_epi8(static_cast<char>(theta_b));
  const __m256i thl = _mm256_set1_epi32(theta_l - 1);
  auto bitmap_or = [b_out](int x, std::uint64_t act) {
    const int cell = x / kCellSize;
    b_out[cell / kBitmapBits] |= act << (cell % kBitmapBits);
  };
  int x = 0;
  for (; x + kGroupsPerUpdate * kGroup <= width; x += kGroupsPerUpdate * kGroup) {
    std::uint64_t act = 0;
    for (int g = 0; g < kGroupsPerUpdate; ++g)
      act |= static_cast<std::uint64_t>(
                 cell_group_avx2<kAnySetPixel>(lines, x + g * kGroup, thb, thl, c_out, w_out))
             << (g * kCellsPerGroup);
    bitmap_or(x, act);
  }
  for (; x + kGroup <= width; x += kGroup)
    bitmap_or(x, cell_group_avx2<kAnySetPixel>(lines, x, thb, thl, c_out, w_out));
  return x;
}

// [sum c, sum of j * c, sum w, 0] over the columns x .. x_end - 1 (at most 16 of them, j
// counting from x) of the column sums c at colc and w at colc + kColumnPlane. Three SADs; j * c
// is summed in pairs by SSSE3 maddubs first: j < 16 and c <= 4, so a pair is below 256 and a SAD
// adds the pairs up too. The columns past x_end are masked off by comparing j with their count
// (saturated to a byte), which needs no table pointer in the labeling loop.
__attribute__((target("avx2"))) inline __m128i chunk_sums_avx2(const std::uint8_t* colc, int x,
                                                               int x_end) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i column = _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m128i count = _mm_set1_epi16(static_cast<short>(x_end - x));
  const __m128i keep = _mm_cmpgt_epi8(_mm_packs_epi16(count, count), column);
  const __m128i c =
      _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(colc + x)), keep);
  const __m128i w = _mm_and_si128(
      _mm_loadu_si128(reinterpret_cast<const __m128i*>(colc + kColumnPlane + x)), keep);
  // A SAD leaves one sum per 8 bytes in the low 16 bits of each 64-bit lane: two packs gather the
  // six halves as 16-bit [c, c, jc, jc, w, w, 0, 0] (all below 2^15), one madd adds the pairs.
  const __m128i c_jc =
      _mm_packs_epi32(_mm_sad_epu8(c, zero), _mm_sad_epu8(_mm_maddubs_epi16(c, column), zero));
  const __m128i halves = _mm_packs_epi32(c_jc, _mm_packs_epi32(_mm_sad_epu8(w, zero), zero));
  return _mm_madd_epi16(halves, _mm_set1_epi16(1));
}

// A run's region as the two vectors of RegionSums.
struct RunRegionAvx2 {
  __m128i sums;
  __m128i bounds;
};

// What run_region_avx2 needs of the cell row y, kept in vector registers for its runs.
struct RowAvx2 {
  __m128i flip;    // [-1, 0, ~y, last of the next run]: XOR [x0, x1, 0, 0] gives the bounds
  __m128i origin;  // [0, 0, 4 y, 0]: M01 = 4 y M00 + sum of w
};

__attribute__((target("avx2"))) inline RowAvx2 row_avx2(int y, std::int32_t first_run) {
  return {_mm_setr_epi32(-1, 0, static_cast<int>(~static_cast<std::uint32_t>(y)),
                         static_cast<int>(run_last(y, first_run))),
          _mm_setr_epi32(0, 0, kCellSize * y, 0)};
}

// run_region (below) for the AVX2 path: the next run of the row, `run`, as a region of its own.
// Its sums [M00, M10, M01, 0] come from chunk_sums_avx2 with M10 = x_begin M00 + sum of
// (x - x_begin) c and M01 = 4 y M00 + sum of w: one multiply for both at the end.
__attribute__((target("avx2"))) inline RunRegionAvx2 run_region_avx2(const std::uint8_t* colc,
                                                                     RunCells run, RowAvx2& row) {
  // [x0, x1, 0, 0] from the two 16-bit loads the labeling loop makes anyway (a 32-bit load of
  // both, which the run extraction stored as halves, cost 2.5 us at 32x32).
  const __m128i x0_x1 = _mm_insert_epi32(_mm_cvtsi32_si128(run.x0), run.x1, 1);
  const __m128i bounds = _mm_xor_si128(x0_x1, row.flip);
  row.flip = _mm_sub_epi32(row.flip, _mm_setr_epi32(0, 0, 0, 1));  // the next run's `last`

  const int x_begin = run.x0 * kCellSize, x_end = (run.x1 + 1) * kCellSize;
  __m128i sums = chunk_sums_avx2(colc, x_begin, x_end);
  // Runs longer than 16 columns (4 cells): j counts from each chunk's start. Marked unlikely, so
  // that the compiler lays the loop out of the labeling loop's way (-1.5 us at 32x32).
  for (int x = x_begin + kVec; __builtin_expect(x < x_end, 0); x += kVec) {
    const __m128i part = chunk_sums_avx2(colc, x, x_end);
    const __m128i offset = _mm_setr_epi32(0, x - x_begin, 0, 0);
    sums = _mm_add_epi32(sums,
                         _mm_add_epi32(part, _mm_mullo_epi32(_mm_shuffle_epi32(part, 0), offset)));
  }
  // [0, x_begin, 4 y, 0]: x_begin = 4 x0 moved to lane 1.
  const __m128i origin = _mm_blend_epi32(
      row.origin, _mm_slli_si128(_mm_slli_epi32(x0_x1, 2), sizeof(std::uint32_t)), 0b0010);
  return {_mm_add_epi32(sums, _mm_mullo_epi32(_mm_shuffle_epi32(sums, 0), origin)), bounds};
}

// add_run (above) for the AVX2 path: two vector stores.
__attribute__((target("avx2"))) inline void add_run(RegionSums* region, std::int32_t root,
                                                    std::int32_t i, const RunRegionAvx2& run) {
  auto* const sums = reinterpret_cast<__m128i*>(&region[root].m00);
  auto* const bounds = reinterpret_cast<__m128i*>(&region[root].not_x0);
  if (root == i) {
    _mm_store_si128(sums, run.sums);
    _mm_store_si128(bounds, run.bounds);
  } else {
    _mm_store_si128(sums, _mm_add_epi32(_mm_load_si128(sums), run.sums));
    _mm_store_si128(bounds, _mm_max_epu32(_mm_load_si128(bounds), run.bounds));
  }
}

// The labeling pass compiled for AVX2 also uses POPCNT (run ranks), BMI1 and BMI2 (shifts by a
// register other than CL: fewer moves in the labeling loop, -1.5 us at 32x32); every AVX2 CPU
// has all three.
bool have_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt") &&
                          __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  return yes;
}

}  // namespace
#endif

// One cell row (`lines` are its 4 pixel lines): the column sums colc/colw (the AVX2 loop writes
// all of them, the SSE2 loop only where some pixel of the 16-pixel group is set) and the active
// bitmap cell_bits (zero on entry).
template <bool kAvx2>
[[gnu::always_inline]] inline void Extractor::Impl::cell_row(const std::uint8_t* const* lines,
                                                             int width, int theta_b, int theta_l) {
  std::uint8_t* const c_out = colc;
  std::uint8_t* const w_out = colw;
  std::uint64_t* const b_out = cell_bits.data();
  int x = 0;
#if defined(BLINKSPOT_FAST_X86_DISPATCH)
  if constexpr (kAvx2) {
    x = theta_l == 1 ? cell_row_avx2<true>(lines, width, theta_b, theta_l, c_out, w_out, b_out)
                     : cell_row_avx2<false>(lines, width, theta_b, theta_l, c_out, w_out, b_out);
  }
#endif
#if defined(BLINKSPOT_FAST_SSE2)
  const __m128i zero = _mm_setzero_si128();
  const __m128i one = _mm_set1_epi8(1);
  const __m128i thb = _mm_set1_epi8(static_cast<char>(theta_b));
  const __m128i low_byte = _mm_set1_epi32(static_cast<int>(kByteMask));
  const __m128i thl = _mm_set1_epi32(theta_l - 1);
  for (; x + kVec <= width; x += kVec) {
    // pixel_set (I > theta_B) as: saturating I - theta_B is not 0; s_k = 1 where set on line k.
    const __m128i s0 = _mm_min_epu8(
        _mm_subs_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(lines[0] + x)), thb), one);
    const __m128i s1 = _mm_min_epu8(
        _mm_subs_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(lines[1] + x)), thb), one);
    const __m128i s2 = _mm_min_epu8(
        _mm_subs_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(lines[2] + x)), thb), one);
    const __m128i s3 = _mm_min_epu8(
        _mm_subs_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(lines[3] + x)), thb), one);
    const __m128i t2 = _mm_add_epi8(s2, s3);
    const __m128i t1 = _mm_add_epi8(s1, t2);
    const __m128i c = _mm_add_epi8(s0, t1);  // set pixels of the column
    if (_mm_movemask_epi8(_mm_cmpeq_epi8(c, zero)) == kAllBytes) continue;
    // Sum of the line index over set pixels: s1 + 2 s2 + 3 s3.
    const __m128i w = _mm_add_epi8(_mm_add_epi8(t1, t2), s3);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(c_out + x), c);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(w_out + x), w);
    // m00 of each cell (4 columns = one 32-bit lane) in the lane's low byte.
    __m128i t = _mm_add_epi8(c, _mm_srli_epi16(c, kByteBits));
    t = _mm_add_epi8(t, _mm_srli_epi32(t, 2 * kByteBits));
    t = _mm_and_si128(t, low_byte);
    // cell_active (m00 >= theta_L) as m00 > theta_L - 1.
    const unsigned act =
        static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(t, thl))));
    const int cell = x / kCellSize;
    b_out[cell / kBitmapBits] |= static_cast<std::uint64_t>(act) << (cell % kBitmapBits);
  }
#endif
  // Scalar: the definitions of cell_math.hpp applied pixel by pixel.
  const auto tb = static_cast<std::uint8_t>(theta_b);
  for (; x < width; x += kCellSize) {
    std::uint32_t m00 = 0;
    for (int i = 0; i < kCellSize; ++i) {
      std::uint32_t n = 0;
      std::uint32_t s = 0;
      for (int k = 0; k < kCellSize; ++k) {
        if (cell_math::pixel_set(lines[k][x + i], tb)) {
          n += 1;
          s += static_cast<std::uint32_t>(k);
        }
      }
      c_out[x + i] = static_cast<std::uint8_t>(n);
      w_out[x + i] = static_cast<std::uint8_t>(s);
      m00 += n;
    }
    if (cell_math::cell_active(m00, static_cast<std::uint32_t>(theta_l))) {
      const int cell = x / kCellSize;
      b_out[cell / kBitmapBits] |= std::uint64_t{1} << (cell % kBitmapBits);
    }
  }
}

// The moments of the run of cells x0 .. x1 of cell row y from the column sums: M00 = sum of the
// set pixels, M10 = sum of x over them (= sum over the cells of cell_m10), M01 = sum over the
// cells of cell_m01 (linear in the sums, so applied once to the run's sums).
[[gnu::always_inline]] inline RunMoments Extractor::Impl::run_moments(int x0, int x1, int y) const {
  const int x_begin = x0 * kCellSize, x_end = (x1 + 1) * kCellSize;
  CellSums s;
  std::uint32_t m10 = 0;
#if defined(BLINKSPOT_FAST_SSE2)
  // 16 columns at a time; colc/colw have kVec bytes of padding, masked off here.
  const __m128i zero = _mm_setzero_si128();
  const __m128i lane16_lo = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
  const __m128i lane16_hi = _mm_add_epi16(lane16_lo, _mm_set1_epi16(kHalfVec));
  __m128i sum_c = zero, sum_w = zero, sum_xc = zero;
  for (int x = x_begin; x < x_end; x += kVec) {
    const int left = std::min(x_end - x, kVec);
    const __m128i keep =
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(kKeepTable.data() + kVec - left));
    const __m128i c =
        _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(colc + x)), keep);
    const __m128i w =
        _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(colw + x)), keep);
    sum_c = _mm_add_epi64(sum_c, _mm_sad_epu8(c, zero));
    sum_w = _mm_add_epi64(sum_w, _mm_sad_epu8(w, zero));
    const __m128i xs = _mm_set1_epi16(static_cast<short>(x));
    sum_xc = _mm_add_epi32(
        sum_xc,
        _mm_add_epi32(_mm_madd_epi16(_mm_unpacklo_epi8(c, zero), _mm_add_epi16(lane16_lo, xs)),
                      _mm_madd_epi16(_mm_unpackhi_epi8(c, zero), _mm_add_epi16(lane16_hi, xs))));
  }
  sum_c = _mm_add_epi64(sum_c, _mm_unpackhi_epi64(sum_c, sum_c));
  sum_w = _mm_add_epi64(sum_w, _mm_unpackhi_epi64(sum_w, sum_w));
  sum_xc = _mm_add_epi32(sum_xc, _mm_unpackhi_epi64(sum_xc, sum_xc));
  sum_xc =
      _mm_add_epi32(sum_xc, _mm_srli_epi64(sum_xc, std::numeric_limits<std::uint32_t>::digits));
  s.m00 = static_cast<std::uint32_t>(_mm_cvtsi128_si32(sum_c));
  s.sy = static_cast<std::uint32_t>(_mm_cvtsi128_si32(sum_w));
  m10 = static_cast<std::uint32_t>(_mm_cvtsi128_si32(sum_xc));
#else
  for (int x = x_begin; x < x_end; ++x) {
    s.m00 += colc[x];
    s.sy += colw[x];
    m10 += static_cast<std::uint32_t>(x) * colc[x];
  }
#endif
  return {s.m00, m10, cell_math::cell_m01(s, static_cast<std::uint32_t>(y))};
}

// The run of cells x0 .. x1 of cell row y, run index i, as a region of its own.
[[gnu::always_inline]] inline RegionSums Extractor::Impl::run_region(int x0, int x1, int y,
                                                                     std::int32_t i) const {
  const RunMoments m = run_moments(x0, x1, y);
  return RegionSums{m.m00,
                    m.m10,
                    m.m01,
                    0,
                    ~static_cast<std::uint32_t>(x0),
                    static_cast<std::uint32_t>(x1),
                    ~static_cast<std::uint32_t>(y),
                    run_last(y, i)};
}

// The root of run t's class, halving the path on the way (only runs whose root was merged into
// another class have a path longer than one link).
[[gnu::noinline]] std::int32_t Extractor::Impl::find_root(std::int32_t t) {
  std::int32_t* const link = parent.data();
  while (link[t] != t) {
    link[t] = link[link[t]];
    t = link[t];
  }
  return t;
}

// Joins the classes of the `count` (>= 2) runs of the previous row from run `first` on, which
// all touch a new run. Returns the joined class's root: the smallest, so that every link still
// goes to a smaller run index; the other roots' sums are folded into it. Out of line, like
// find_root: both are rare, and the labeling loop keeps its registers.
[[gnu::noinline]] std::int32_t Extractor::Impl::join_above(std::int32_t first, int count) {
  std::int32_t* const link = parent.data();
  RegionSums* const region = regions.data();
  std::int32_t root = find_root(first);
  for (std::int32_t q = first + 1; q < first + count; ++q) {
    const std::int32_t t = find_root(q);
    if (t < root) {
      link[root] = t;
      fold_region(region[t], region[root]);
      root = t;
    } else if (t > root) {
      link[t] = root;
      fold_region(region[root], region[t]);
    }
  }
  return root;
}

template <bool kAvx2>
[[gnu::always_inline]] inline void Extractor::Impl::label_rows(const std::uint8_t* pixels,
                                                               int width, int height,
                                                               std::ptrdiff_t stride, int theta_b,
                                                               int theta_l) {
  const int cells_x = width / kCellSize;
  const int cells_y = height / kCellSize;
  const int words = (cells_x + kBitmapBits - 1) / kBitmapBits;
  if (column_sums.empty()) {
    column_sums.assign(2 * kColumnPlane, 0);
    colc = column_sums.data();
    colw = colc + kColumnPlane;
  }
  cur_edges.assign(static_cast<std::size_t>(words), EdgeWord{0, 0, 0, 0});
  prev_edges.assign(static_cast<std::size_t>(words), EdgeWord{0, 0, 0, 0});
  EdgeWord* cur = cur_edges.data();
  EdgeWord* above_edges = prev_edges.data();
  cell_bits.assign(static_cast<std::size_t>(words), 0);
  // At most (cells_x + 1) / 2 runs per row.
  const std::size_t per_row = static_cast<std::size_t>(cells_x + 1) / 2;
  const std::size_t most = per_row * static_cast<std::size_t>(cells_y);
  if (parent.size() < most) {
    parent.resize(most);
    regions.resize(most);
    order.resize(most);
    new_roots.resize(most);
    root_at_key.resize(most);
    key_flags.resize(most + kBitmapBits);  // whole blocks of kBitmapBits flags
  }
  // One more: the run extraction may write one start or end past the row's last run.
  if (runs.size() < per_row + 1) runs.resize(per_row + 1);
  std::int32_t* const link = parent.data();
  RegionSums* const region = regions.data();
  std::int32_t* const done = order.data();
  std::int32_t* roots_end = new_roots.data();
  RunCells* const row_run = runs.data();
  [[maybe_unused]] const std::uint8_t* const col_c = colc;
  std::int32_t n = 0;
  std::int32_t count = 0;  // regions completed
  for (int cy = 0; cy < cells_y; ++cy) {
    const std::uint8_t* lines[kCellSize];
    for (int k = 0; k < kCellSize; ++k)
      lines[k] = pixels + (static_cast<std::ptrdiff_t>(cy) * kCellSize + k) * stride;
    cell_row<kAvx2>(lines, width, theta_b, theta_l);

    // The runs of the bitmap: a start is a set bit after a clear one, an end a set bit before a
    // clear one; a run may continue into the next words.
    int row_runs = 0, row_ends = 0;
    std::uint64_t carry = 0;  // the previous word's last bit
    for (int w = 0; w < words; ++w) {
      const std::uint64_t v = cell_bits[w];
      const std::uint64_t next = (w + 1 < words) ? (cell_bits[w + 1] & 1u) : 0;
      // Zeroed as it is read, for the next row (a memset call per row cost more).
      cell_bits[w] = 0;
      std::uint64_t st = v & ~((v << 1) | carry);
      std::uint64_t en = v & ~((v >> 1) | (next << (kBitmapBits - 1)));
      carry = v >> (kBitmapBits - 1);
      cur[w] = EdgeWord{st, en, n + row_runs, n + row_ends};
      const int base = w * kBitmapBits;
      // One loop for both: its exit is a mispredicted branch once per word instead of twice.
      // A word holds as many starts as ends but for a run crossing its edge, so the loop may
      // write one start or end too many (ctz of 0 is taken as kBitmapBits); the next word
      // overwrites it, and no run past the row's last is read.
      const int nst = __builtin_popcountll(st), nen = __builtin_popcountll(en);
      const int pairs = std::max(nst, nen);
      for (int k = 0; k < pairs; ++k) {
        row_run[row_runs + k].x0 = static_cast<std::uint16_t>(base + count_trailing_zeros(st));
        row_run[row_ends + k].x1 = static_cast<std::uint16_t>(base + count_trailing_zeros(en));
        st &= st - 1;
        en &= en - 1;
      }
      row_runs += nst;
      row_ends += nen;
    }

#if defined(BLINKSPOT_FAST_X86_DISPATCH)
    [[maybe_unused]] RowAvx2 row_consts;
    if constexpr (kAvx2) row_consts = row_avx2(cy, n);  // n: the row's first run
#endif
    // The runs of the previous row that start at cells 0 .. cell, or end before cell, as the run
    // index past them. (Cells unsigned: the word index needs no sign extension, -1.3 us.)
    auto starts_through = [above_edges](unsigned cell) {
      const EdgeWord& e = above_edges[cell / kBitmapBits];
      return e.starts_before +
             __builtin_popcountll(e.starts & bits_through(static_cast<int>(cell % kBitmapBits)));
    };
    auto ends_before = [above_edges](unsigned cell) {
      const EdgeWord& e = above_edges[cell / kBitmapBits];
      return e.ends_before +
             __builtin_popcountll(e.ends & bits_below(static_cast<int>(cell % kBitmapBits)));
    };
    for (int k = 0; k < row_runs; ++k) {
      const std::int32_t i = n++;
      const RunCells run = row_run[k];
      const unsigned a = run.x0, b = run.x1;
      // 4-connectivity: the runs of the previous row that have a cell in a .. b, i.e. that start
      // at b or before and do not end before a. The first of them follows those ending before a.
      const std::int32_t first = ends_before(a);
      const int above = starts_through(b) - first;
      // The run as a region of its own (its moments, cells and key), before its class is known:
      // so computed, its vector work does not wait for the link loads below (after them: +3 us
      // at 32x32).
#if defined(BLINKSPOT_FAST_X86_DISPATCH)
      const auto alone = [&] {
        if constexpr (kAvx2)
          return run_region_avx2(col_c, run, row_consts);
        else
          return run_region(a, b, cy, i);
      }();
#else
      const RegionSums alone = run_region(a, b, cy, i);
#endif
      // The run's class: a new one (the run alone) if no run above touches it.
      std::int32_t root = i;
      if (above == 1) {
        root = link[first];
        // A previous-row run links straight to its root unless that root was merged since.
        if (link[root] != root) root = find_root(root);
      } else if (above > 1) {
        root = join_above(first, above);
      } else {
        *roots_end++ = i;
      }
      link[i] = root;
      add_run(region, root, i, alone);
    }
    std::swap(cur, above_edges);  // this row is the next one's above
  }
  // Every class is final; its key run orders the record. Flag the key runs of the classes that
  // were not merged into another, then list the regions in key order, 64 runs at a time.
  std::uint8_t* const is_key = key_flags.data();
  std::int32_t* const root_of = root_at_key.data();
  const std::size_t blocks = (static_cast<std::size_t>(n) + kBitmapBits - 1) / kBitmapBits;
  std::memset(is_key, 0, blocks * kBitmapBits);
  for (const std::int32_t* r = new_roots.data(); r != roots_end; ++r) {
    const std::int32_t root = *r;
    if (link[root] != root) continue;
    const std::int32_t key = region[root].key();
    is_key[key] = kKeyFlag;
    root_of[key] = root;
  }
  for (std::size_t block = 0; block < blocks; ++block) {
    const std::int32_t base = static_cast<std::int32_t>(block * kBitmapBits);
    for (std::uint64_t keys = flag_bits(is_key + base); keys != 0; keys &= keys - 1)
      done[count++] = root_of[base + __builtin_ctzll(keys)];
  }
  nruns = n;
  nregions = count;
}

#if defined(BLINKSPOT_FAST_X86_DISPATCH)
// flatten: GCC inlines the target("avx2") helpers of label_rows only into a function with that
// target; without it, run_region_avx2 was a call per run that returned its vectors through the
// stack.
__attribute__((target("avx2,popcnt,bmi,bmi2"), flatten)) void Extractor::Impl::label_avx2(
    const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride, int theta_b,
    int theta_l) {
  label_rows<true>(pixels, width, height, stride, theta_b, theta_l);
}
#endif

void Extractor::Impl::label(const std::uint8_t* pixels, int width, int height,
                            std::ptrdiff_t stride, int theta_b, int theta_l) {
#if defined(BLINKSPOT_FAST_X86_DISPATCH)
  if (have_avx2()) {
    label_avx2(pixels, width, height, stride, theta_b, theta_l);
    return;
  }
#endif
  label_rows<false>(pixels, width, height, stride, theta_b, theta_l);
}

void Extractor::Impl::append_words(std::vector<std::uint32_t>& out, const Record& header) const {
  const std::size_t first = out.size();
  const auto count = static_cast<std::size_t>(nregions);
  out.reserve(first + kHeaderWords + kTrailerWords + kRegionWords * count);
  append_header_words(out, header);
  std::size_t pos = out.size();
  out.resize(pos + kRegionWords * count);
  std::uint32_t* e = out.data() + pos;
  for (std::size_t k = 0; k < count; ++k) {
    const RegionSums& g = regions[order[k]];
    e[0] = g.m00;
    e[1] = g.m10;
    e[2] = g.m01;
    e[3] =
        static_cast<std::uint32_t>(g.x0()) | (static_cast<std::uint32_t>(g.y0()) << kHalfWordBits);
    e[4] = g.x1 | (static_cast<std::uint32_t>(g.y1()) << kHalfWordBits);
    e += kRegionWords;
  }
  out.push_back(kSyncTrailer);
  out.push_back(static_cast<std::uint32_t>(count));
  out.push_back(0);  // flags 0, dropped_regions 0: the fast path never loses a region
  const std::uint32_t crc = crc32_update_words(kCrcInit, out.data() + first, out.size() - first);
  out.push_back(crc ^ kCrcXorout);
}

// ---- Public API -----------------------------------------------------------------------------

void validate_frame_args(int width, int height, std::ptrdiff_t stride, int theta_b, int theta_l) {
  ::blinkspot::check_engine_config(EngineConfig{width, height, theta_b, theta_l}, kLargestMaxWidth,
                                   kLargestMaxHeight);
  if (std::abs(stride) < width)
    throw std::invalid_argument("stride " + std::to_string(stride) + " is smaller than width " +
                                std::to_string(width));
}

#if defined(BLINKSPOT_FAST_X86_DISPATCH)
namespace {

// CRC-32 register update over `len` bytes (len >= 64, a multiple of 16) by carry-less multiply
// folding (Gopal et al., "Fast CRC Computation for Generic Polynomials Using PCLMULQDQ", Intel
// 2009), with the bit-reflected constants of the zlib polynomial kCrcPolyRefl: x^(4*128+-64)
// mod P, x^(128+-64) mod P, x^64 mod P, and P with its Barrett quotient. The same function as
// the table, checked against it by test_fastpath.
constexpr std::uint64_t kFold4[2] = {0x0154442bd4u, 0x01c6e41596u};
constexpr std::uint64_t kFold1[2] = {0x01751997d0u, 0x00ccaa009eu};
constexpr std::uint64_t kFold64 = 0x0163cd6124u;
constexpr std::uint64_t kBarrett[2] = {0x01db710641u, 0x01f7011641u};
constexpr std::size_t kFoldBlock = 4 * sizeof(__m128i);

// acc * x^128 + next, reduced by the fold constants k.
__attribute__((target("pclmul,sse4.1"))) inline __m128i fold128(__m128i acc, __m128i next,
                                                                __m128i k) {
  const __m128i lo = _mm_clmulepi64_si128(acc, k, 0x00);
  return _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(acc, k, 0x11), next), lo);
}

__attribute__((target("pclmul,sse4.1"))) std::uint32_t crc32_clmul(std::uint32_t crc,
                                                                   const std::uint8_t* buf,
                                                                   std::size_t len) {
  auto load = [](const std::uint8_t* p) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  };
  __m128i x1 = load(buf), x2 = load(buf + 16), x3 = load(buf + 32), x4 = load(buf + 48);
  x1 = _mm_xor_si128(x1, _mm_cvtsi32_si128(static_cast<int>(crc)));
  __m128i k = _mm_set_epi64x(static_cast<long long>(kFold4[1]), static_cast<long long>(kFold4[0]));
  buf += kFoldBlock;
  len -= kFoldBlock;
  while (len >= kFoldBlock) {
    const __m128i x5 = _mm_clmulepi64_si128(x1, k, 0x00), x6 = _mm_clmulepi64_si128(x2, k, 0x00),
                  x7 = _mm_clmulepi64_si128(x3, k, 0x00), x8 = _mm_clmulepi64_si128(x4, k, 0x00);
    x1 = _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(x1, k, 0x11), x5), load(buf));
    x2 = _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(x2, k, 0x11), x6), load(buf + 16));
    x3 = _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(x3, k, 0x11), x7), load(buf + 32));
    x4 = _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(x4, k, 0x11), x8), load(buf + 48));
    buf += kFoldBlock;
    len -= kFoldBlock;
  }
  k = _mm_set_epi64x(static_cast<long long>(kFold1[1]), static_cast<long long>(kFold1[0]));
  x1 = fold128(x1, x2, k);
  x1 = fold128(x1, x3, k);
  x1 = fold128(x1, x4, k);
  while (len >= sizeof(__m128i)) {
    x1 = fold128(x1, load(buf), k);
    buf += sizeof(__m128i);
    len -= sizeof(__m128i);
  }
  // 128 -> 64 bits.
  const __m128i mask32 = _mm_setr_epi32(-1, 0, -1, 0);
  x2 = _mm_clmulepi64_si128(x1, k, 0x10);
  x1 = _mm_xor_si128(_mm_srli_si128(x1, 8), x2);
  k = _mm_set_epi64x(0, static_cast<long long>(kFold64));
  x2 = _mm_srli_si128(x1, 4);
  x1 = _mm_xor_si128(_mm_clmulepi64_si128(_mm_and_si128(x1, mask32), k, 0x00), x2);
  // Barrett reduction to 32 bits.
  k = _mm_set_epi64x(static_cast<long long>(kBarrett[1]), static_cast<long long>(kBarrett[0]));
  x2 = _mm_clmulepi64_si128(_mm_and_si128(x1, mask32), k, 0x10);
  x2 = _mm_clmulepi64_si128(_mm_and_si128(x2, mask32), k, 0x00);
  x1 = _mm_xor_si128(x1, x2);
  return static_cast<std::uint32_t>(_mm_extract_epi32(x1, 1));
}

bool have_clmul() {
  static const bool yes = __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("sse4.1");
  return yes;
}

}  // namespace
#endif

namespace {

inline std::uint32_t load_le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << kByteBits) |
         (static_cast<std::uint32_t>(p[2]) << (2 * kByteBits)) |
         (static_cast<std::uint32_t>(p[3]) << (3 * kByteBits));
}

// CRC-32 register update over `len` bytes: carry-less multiply for the bulk where the CPU has
// it, slicing by 8, then byte by byte.
std::uint32_t crc32_update_bytes(std::uint32_t crc, const std::uint8_t* p, std::size_t len) {
#if defined(BLINKSPOT_FAST_X86_DISPATCH)
  if (len >= kFoldBlock && have_clmul()) {
    const std::size_t folded = len & ~(sizeof(__m128i) - 1);
    crc = crc32_clmul(crc, p, folded);
    p += folded;
    len -= folded;
  }
#endif
  const CrcTables& t = crc_tables();
  constexpr std::size_t kStep = 2 * sizeof(std::uint32_t);
  for (; len >= kStep; p += kStep, len -= kStep) {
    const std::uint32_t lo = crc ^ load_le32(p);
    const std::uint32_t hi = load_le32(p + sizeof(std::uint32_t));
    crc = t[7][byte_of(lo, 0)] ^ t[6][byte_of(lo, 1)] ^ t[5][byte_of(lo, 2)] ^
          t[4][byte_of(lo, 3)] ^ t[3][byte_of(hi, 0)] ^ t[2][byte_of(hi, 1)] ^
          t[1][byte_of(hi, 2)] ^ t[0][byte_of(hi, 3)];
  }
  for (; len > 0; ++p, --len) crc = t[0][(crc ^ *p) & kByteMask] ^ (crc >> kByteBits);
  return crc;
}

// On little-endian machines a Region's bytes are its 5 record words (R0..R4).
#if defined(BLINKSPOT_FAST_X86_DISPATCH)
constexpr bool kRegionIsItsWords =
    sizeof(Region) == kRegionWords * sizeof(std::uint32_t) && offsetof(Region, m10) == 4 &&
    offsetof(Region, m01) == 8 && offsetof(Region, cell_x0) == 12 &&
    offsetof(Region, cell_y0) == 14 && offsetof(Region, cell_x1) == 16 &&
    offsetof(Region, cell_y1) == 18;
#else
constexpr bool kRegionIsItsWords = false;
#endif

}  // namespace

std::uint32_t crc32_update_words(std::uint32_t crc, const std::uint32_t* words, std::size_t n) {
  const CrcTables& t = crc_tables();
#if defined(BLINKSPOT_FAST_X86_DISPATCH)
  // Words are little-endian in memory on x86: their bytes are the record's bytes.
  const std::size_t bytes = n * sizeof(std::uint32_t);
  if (bytes >= kFoldBlock && have_clmul()) {
    const std::size_t folded = bytes & ~(sizeof(__m128i) - 1);
    crc = crc32_clmul(crc, reinterpret_cast<const std::uint8_t*>(words), folded);
    words += folded / sizeof(std::uint32_t);
    n -= folded / sizeof(std::uint32_t);
  }
#endif
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2) {
    const std::uint32_t lo = crc ^ words[i];
    const std::uint32_t hi = words[i + 1];
    crc = t[7][byte_of(lo, 0)] ^ t[6][byte_of(lo, 1)] ^ t[5][byte_of(lo, 2)] ^
          t[4][byte_of(lo, 3)] ^ t[3][byte_of(hi, 0)] ^ t[2][byte_of(hi, 1)] ^
          t[1][byte_of(hi, 2)] ^ t[0][byte_of(hi, 3)];
  }
  if (i < n) {
    const std::uint32_t v = crc ^ words[i];
    crc = t[3][byte_of(v, 0)] ^ t[2][byte_of(v, 1)] ^ t[1][byte_of(v, 2)] ^ t[0][byte_of(v, 3)];
  }
  return crc;
}

Extractor::Extractor() : impl_(std::make_unique<Impl>()) {}
Extractor::~Extractor() = default;

std::size_t Extractor::last_run_count() const { return static_cast<std::size_t>(impl_->nruns); }

namespace {
Record make_header(int width, int height, int theta_b, int theta_l, std::uint32_t frame_index) {
  Record r;
  r.frame_index = frame_index;
  r.width = static_cast<std::uint16_t>(width);
  r.height = static_cast<std::uint16_t>(height);
  r.theta_b = static_cast<std::uint8_t>(theta_b);
  r.theta_l = static_cast<std::uint8_t>(theta_l);
  return r;
}
}  // namespace

void Extractor::extract_words(const std::uint8_t* pixels, int width, int height,
                              std::ptrdiff_t stride, int theta_b, int theta_l,
                              std::uint32_t frame_index, std::vector<std::uint32_t>& out) {
  validate_frame_args(width, height, stride, theta_b, theta_l);
  impl_->label(pixels, width, height, stride, theta_b, theta_l);
  impl_->append_words(out, make_header(width, height, theta_b, theta_l, frame_index));
}

Record Extractor::extract(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride,
                          int theta_b, int theta_l, std::uint32_t frame_index) {
  Record r = make_header(width, height, theta_b, theta_l, frame_index);
  std::vector<std::uint32_t>& w = impl_->words;
  w.clear();
  if (!kRegionIsItsWords) {
    extract_words(pixels, width, height, stride, theta_b, theta_l, frame_index, w);
    r.regions.resize(static_cast<std::size_t>(impl_->nregions));
    for (std::size_t k = 0; k < r.regions.size(); ++k) {
      const std::uint32_t* e = w.data() + kHeaderWords + kRegionWords * k;
      Region& g = r.regions[k];
      g.m00 = e[0];
      g.m10 = e[1];
      g.m01 = e[2];
      g.cell_x0 = static_cast<std::uint16_t>(e[3]);
      g.cell_y0 = static_cast<std::uint16_t>(e[3] >> kHalfWordBits);
      g.cell_x1 = static_cast<std::uint16_t>(e[4]);
      g.cell_y1 = static_cast<std::uint16_t>(e[4] >> kHalfWordBits);
    }
    r.crc = w.back();
    return r;
  }
  // The regions straight from the runs; the CRC over header words, the regions' own bytes and
  // the trailer words (the same bytes as the serialized record).
  validate_frame_args(width, height, stride, theta_b, theta_l);
  impl_->label(pixels, width, height, stride, theta_b, theta_l);
  const std::int32_t* const order = impl_->order.data();
  const auto count = static_cast<std::size_t>(impl_->nregions);
  r.regions.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const RegionSums& g = impl_->regions[order[k]];
    Region& e = r.regions[k];
    e.m00 = g.m00;
    e.m10 = g.m10;
    e.m01 = g.m01;
    e.cell_x0 = g.x0();
    e.cell_y0 = g.y0();
    e.cell_x1 = static_cast<std::uint16_t>(g.x1);
    e.cell_y1 = g.y1();
  }
  append_header_words(w, r);
  w.push_back(kSyncTrailer);
  w.push_back(static_cast<std::uint32_t>(count));
  w.push_back(0);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(w.data());
  std::uint32_t crc = crc32_update_bytes(kCrcInit, bytes, kHeaderWords * sizeof(std::uint32_t));
  crc = crc32_update_bytes(crc, reinterpret_cast<const std::uint8_t*>(r.regions.data()),
                           r.regions.size() * sizeof(Region));
  crc = crc32_update_bytes(crc, bytes + kHeaderWords * sizeof(std::uint32_t),
                           (kTrailerWords - 1) * sizeof(std::uint32_t));
  r.crc = crc ^ kCrcXorout;
  return r;
}

Record extract_frame(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride,
                     int theta_b, int theta_l, std::uint32_t frame_index) {
  thread_local Extractor ex;
  return ex.extract(pixels, width, height, stride, theta_b, theta_l, frame_index);
}

void extract_frame_words(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride,
                         int theta_b, int theta_l, std::uint32_t frame_index,
                         std::vector<std::uint32_t>& out) {
  thread_local Extractor ex;
  ex.extract_words(pixels, width, height, stride, theta_b, theta_l, frame_index, out);
}

}  // namespace blinkspot::fast

// ---- The "fast" engine ----------------------------------------------------------------------

namespace blinkspot {
namespace {

class FastEngine final : public Engine {
 public:
  void configure(const EngineConfig& cfg) override {
    fast::validate_frame_args(cfg.width, cfg.height, cfg.width, cfg.theta_b, cfg.theta_l);
    cfg_ = cfg;
  }
  void process_frame(const std::uint8_t* pixels, std::vector<std::uint32_t>& out) override {
    // Like the hardware's FRAME_COUNT: counts every frame since construction; a new
    // configuration does not reset it.
    ex_.extract_words(pixels, cfg_.width, cfg_.height, cfg_.width, cfg_.theta_b, cfg_.theta_l,
                      frame_index_++, out);
  }
  std::string name() const override { return "fast"; }
  int max_width() const override { return kLargestMaxWidth; }
  int max_height() const override { return kLargestMaxHeight; }

 private:
  EngineConfig cfg_;
  fast::Extractor ex_;
  std::uint32_t frame_index_ = 0;
};

}  // namespace

void check_engine_config(const EngineConfig& c, int max_width, int max_height) {
  constexpr int kMaxThetaB = (1 << kThetaBBits) - 1;  // THETA_B is kThetaBBits wide
  const auto range = [](int lo, int hi) {
    return "must be a multiple of " + std::to_string(kCellSize) + " in " + std::to_string(lo) +
           ".." + std::to_string(hi);
  };
  if (c.width % kCellSize != 0 || c.width < kMinWidth || c.width > max_width)
    throw std::invalid_argument("width " + std::to_string(c.width) + ": " +
                                range(kMinWidth, max_width));
  if (c.height % kCellSize != 0 || c.height < kMinHeight || c.height > max_height)
    throw std::invalid_argument("height " + std::to_string(c.height) + ": " +
                                range(kMinHeight, max_height));
  if (c.theta_b < 0 || c.theta_b > kMaxThetaB)
    throw std::invalid_argument("theta_b " + std::to_string(c.theta_b) + ": must be in 0.." +
                                std::to_string(kMaxThetaB));
  if (c.theta_l < 1 || c.theta_l > kMaxThetaL)
    throw std::invalid_argument("theta_l " + std::to_string(c.theta_l) + ": must be in 1.." +
                                std::to_string(kMaxThetaL));
}

std::unique_ptr<Engine> make_fast_engine() { return std::make_unique<FastEngine>(); }

}  // namespace blinkspot
