// fast_path.cpp: the frame-level fast path (fast_path.hpp) and the "fast" engine (engine.hpp).
#include "blinkspot/fast_path.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "blinkspot/cell_math.hpp"
#include "blinkspot/engine.hpp"
#include "blinkspot/params.hpp"

// Code paths: SSE2 wherever the compiler targets it, AVX2 and PCLMUL chosen at run time on
// x86-64. BLINKSPOT_FAST_SCALAR (plain C++ only) and BLINKSPOT_FAST_NO_DISPATCH (SSE2 only) build
// the other paths, so that test_fastpath can check all of them on one machine.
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

// A run: a maximal horizontal sequence of active cells in one cell row. `parent` is the
// union-find link, always to a run of smaller index, so that a class's root is its first run in
// raster order. A root's region fields hold its class's sums so far: moments, bounding box, last
// row y1 and `key`, the class's first run in row y1 (which orders the regions in the record).
struct Run {
  std::uint32_t m00;
  std::uint32_t m10;
  std::uint32_t m01;
  std::int32_t parent;
  std::int32_t key;
  std::uint16_t x0;   // first cell of the run
  std::uint16_t x1;   // last cell of the run (inclusive)
  std::uint16_t y;    // cell row of the run; for a root, the region's first row
  std::uint16_t bx0;  // region: bounding box columns, last row
  std::uint16_t bx1;
  std::uint16_t y1;
};

// Folds the region of root `l` into root `w`.
inline void fold_region(Run& w, const Run& l) {
  w.m00 += l.m00;
  w.m10 += l.m10;
  w.m01 += l.m01;
  w.bx0 = std::min(w.bx0, l.bx0);
  w.bx1 = std::max(w.bx1, l.bx1);
  // The later last row wins; in the same row, the run further left (smaller index).
  if (l.y1 > w.y1 || (l.y1 == w.y1 && l.key < w.key)) {
    w.y1 = l.y1;
    w.key = l.key;
  }
}

}  // namespace

struct Extractor::Impl {
  std::vector<std::uint8_t> colc;   // per pixel column of the cell row: set pixels, 0..4
  std::vector<std::uint8_t> colw;   // per pixel column: sum of (y mod 4) over set pixels, 0..6
  std::vector<std::uint64_t> bits;  // active cells of the cell row
  std::vector<Run> runs;            // the first nruns are this frame's
  std::int32_t nruns = 0;
  std::vector<std::int32_t> key_root;  // per run: the root whose key run it is, or -1
  std::vector<std::int32_t> order;     // root of each region, in record order
  std::vector<std::uint32_t> words;    // scratch for Extractor::extract

  void cell_row(const std::uint8_t* const* lines, int width, int theta_b, int theta_l);
  void run_moments(Run& r, int a, int b) const;
  void label(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride, int theta_b,
             int theta_l);
  void finish();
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

// 1 where pixel_set (I > theta_B), 0 elsewhere, for 32 pixels.
__attribute__((target("avx2"))) inline __m256i set_pixels_avx2(const std::uint8_t* p, __m256i thb,
                                                               __m256i one) {
  return _mm256_min_epu8(
      _mm256_subs_epu8(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)), thb), one);
}

// The SSE2 loop of cell_row below, 32 pixels (8 cells) at a time with AVX2, for CPUs that have
// it. Returns the first column it did not process.
__attribute__((target("avx2"))) int cell_row_avx2(const std::uint8_t* const* lines, int width,
                                                  int theta_b, int theta_l, std::uint8_t* c_out,
                                                  std::uint8_t* w_out, std::uint64_t* b_out) {
  constexpr int kVec256 = static_cast<int>(sizeof(__m256i));
  const __m256i one = _mm256_set1_epi8(1);
  const __m256i thb = _mm256_set1_epi8(static_cast<char>(theta_b));
  const __m256i low_byte = _mm256_set1_epi32(static_cast<int>(kByteMask));
  const __m256i thl = _mm256_set1_epi32(theta_l - 1);
  int x = 0;
  for (; x + kVec256 <= width; x += kVec256) {
    const __m256i s0 = set_pixels_avx2(lines[0] + x, thb, one);
    const __m256i s1 = set_pixels_avx2(lines[1] + x, thb, one);
    const __m256i s2 = set_pixels_avx2(lines[2] + x, thb, one);
    const __m256i s3 = set_pixels_avx2(lines[3] + x, thb, one);
    const __m256i t2 = _mm256_add_epi8(s2, s3);
    const __m256i t1 = _mm256_add_epi8(s1, t2);
    const __m256i c = _mm256_add_epi8(s0, t1);
    if (_mm256_testz_si256(c, c)) continue;
    const __m256i w = _mm256_add_epi8(_mm256_add_epi8(t1, t2), s3);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(c_out + x), c);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(w_out + x), w);
    __m256i t = _mm256_add_epi8(c, _mm256_srli_epi16(c, kByteBits));
    t = _mm256_add_epi8(t, _mm256_srli_epi32(t, 2 * kByteBits));
    t = _mm256_and_si256(t, low_byte);
    const unsigned act =
        static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(t, thl))));
    const int cell = x / kCellSize;
    b_out[cell / kBitmapBits] |= static_cast<std::uint64_t>(act) << (cell % kBitmapBits);
  }
  return x;
}

bool have_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

}  // namespace
#endif

// One cell row (`lines` are its 4 pixel lines): the column sums colc/colw (written where some
// pixel of the 16-pixel group is set) and the active bitmap (bits must be zero on entry).
void Extractor::Impl::cell_row(const std::uint8_t* const* lines, int width, int theta_b,
                               int theta_l) {
  std::uint8_t* const c_out = colc.data();
  std::uint8_t* const w_out = colw.data();
  std::uint64_t* const b_out = bits.data();
  int x = 0;
#if defined(BLINKSPOT_FAST_X86_DISPATCH)
  if (have_avx2()) x = cell_row_avx2(lines, width, theta_b, theta_l, c_out, w_out, b_out);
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

// The moments of the run of cells a .. b-1 of cell row r.y, from the column sums: M00 = sum of
// the set pixels, M10 = sum of x over them (= sum over the cells of cell_m10), M01 = sum over the
// cells of cell_m01 (linear in the sums, so applied once to the run's sums).
void Extractor::Impl::run_moments(Run& r, int a, int b) const {
  const int x_begin = a * kCellSize, x_end = b * kCellSize;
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
        _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(colc.data() + x)), keep);
    const __m128i w =
        _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(colw.data() + x)), keep);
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
  r.m00 = s.m00;
  r.m10 = m10;
  r.m01 = cell_math::cell_m01(s, r.y);
}

void Extractor::Impl::label(const std::uint8_t* pixels, int width, int height,
                            std::ptrdiff_t stride, int theta_b, int theta_l) {
  const int cells_x = width / kCellSize;
  const int cells_y = height / kCellSize;
  const int words = (cells_x + kBitmapBits - 1) / kBitmapBits;
#if defined(BLINKSPOT_FAST_SSE2)
  const std::size_t padded = static_cast<std::size_t>(width + kVec);
#else
  const std::size_t padded = static_cast<std::size_t>(width);
#endif
  if (colc.size() < padded) {
    colc.assign(padded, 0);
    colw.assign(padded, 0);
  }
  bits.assign(words, 0);
  // At most (cells_x + 1) / 2 runs per row.
  const std::size_t per_row = static_cast<std::size_t>(cells_x + 1) / 2;
  if (runs.size() < per_row * static_cast<std::size_t>(cells_y))
    runs.resize(per_row * static_cast<std::size_t>(cells_y));
  Run* const run = runs.data();
  std::int32_t n = 0;
  std::int32_t prev_begin = 0;
  std::int32_t prev_end = 0;
  for (int cy = 0; cy < cells_y; ++cy) {
    const std::uint8_t* lines[kCellSize];
    for (int k = 0; k < kCellSize; ++k)
      lines[k] = pixels + (static_cast<std::ptrdiff_t>(cy) * kCellSize + k) * stride;
    std::fill(bits.begin(), bits.end(), 0);
    cell_row(lines, width, theta_b, theta_l);

    const std::int32_t cur_begin = n;
    std::int32_t j = prev_begin;
    // Adds the run of cells a .. b-1 of this row and joins it to the previous row's runs.
    auto add_run = [&](int a, int b) {
      const std::int32_t i = n++;
      Run& r = run[i];
      r.x0 = static_cast<std::uint16_t>(a);
      r.x1 = static_cast<std::uint16_t>(b - 1);
      r.y = static_cast<std::uint16_t>(cy);
      // 4-connectivity: the runs of the previous row whose columns overlap a .. b-1. The root
      // of a class is its smallest run index; merged classes fold into the winner.
      while (j < prev_end && run[j].x1 < a) ++j;
      std::int32_t root = i;
      for (std::int32_t q = j; q < prev_end && run[q].x0 < b; ++q) {
        std::int32_t t = q;
        while (run[t].parent != t) {
          run[t].parent = run[run[t].parent].parent;
          t = run[t].parent;
        }
        if (root == i) {
          root = t;
        } else if (t < root) {
          run[root].parent = t;
          fold_region(run[t], run[root]);
          root = t;
        } else if (t > root) {
          run[t].parent = root;
          fold_region(run[root], run[t]);
        }
      }
      r.parent = root;
      run_moments(r, a, b);
      if (root == i) {
        r.key = i;
        r.bx0 = r.x0;
        r.bx1 = r.x1;
        r.y1 = r.y;
      } else {
        Run& g = run[root];
        g.m00 += r.m00;
        g.m10 += r.m10;
        g.m01 += r.m01;
        g.bx0 = std::min(g.bx0, r.x0);
        g.bx1 = std::max(g.bx1, r.x1);
        // i is the class's first run in row cy if the class has not reached row cy yet.
        const bool first_in_row = r.y > g.y1;
        g.key = first_in_row ? i : g.key;
        g.y1 = first_in_row ? r.y : g.y1;
      }
    };
    // Runs of the bitmap: a start is a set bit after a clear one, an end a set bit before one.
    // Starts and ends alternate; a run may continue into the next words.
    std::uint64_t carry = 0;  // the previous word's last bit
    int open = -1;            // start of a run continuing from the previous word
    for (int w = 0; w < words; ++w) {
      const std::uint64_t v = bits[w];
      if (v == 0) {
        carry = 0;
        continue;
      }
      const std::uint64_t next = (w + 1 < words) ? (bits[w + 1] & 1u) : 0;
      std::uint64_t st = v & ~((v << 1) | carry);
      std::uint64_t en = v & ~((v >> 1) | (next << (kBitmapBits - 1)));
      carry = v >> (kBitmapBits - 1);
      const int base = w * kBitmapBits;
      if (open >= 0 && en != 0) {
        add_run(open, base + __builtin_ctzll(en) + 1);
        en &= en - 1;
        open = -1;
      }
      for (; st != 0; st &= st - 1) {
        const int a = base + __builtin_ctzll(st);
        if (en == 0) {
          open = a;
          break;
        }
        add_run(a, base + __builtin_ctzll(en) + 1);
        en &= en - 1;
      }
    }
    prev_begin = cur_begin;
    prev_end = n;
  }
  nruns = n;
}

// Lists the regions (their roots) in record order: by the raster position of their key runs.
void Extractor::Impl::finish() {
  const std::int32_t n = nruns;
  // key_root[n] is a dump for the runs that are not roots (branch-free).
  key_root.assign(static_cast<std::size_t>(n) + 1, -1);
  for (std::int32_t i = 0; i < n; ++i) key_root[runs[i].parent == i ? runs[i].key : n] = i;
  order.resize(static_cast<std::size_t>(n));
  std::size_t count = 0;
  for (std::int32_t i = 0; i < n; ++i) {
    order[count] = key_root[i];
    count += static_cast<std::size_t>(key_root[i] >= 0);
  }
  order.resize(count);
}

void Extractor::Impl::append_words(std::vector<std::uint32_t>& out, const Record& header) const {
  const std::size_t first = out.size();
  out.reserve(first + kHeaderWords + kTrailerWords + kRegionWords * order.size());
  append_header_words(out, header);
  std::size_t pos = out.size();
  out.resize(pos + kRegionWords * order.size());
  std::uint32_t* e = out.data() + pos;
  for (const std::int32_t root : order) {
    const Run& g = runs[root];
    e[0] = g.m00;
    e[1] = g.m10;
    e[2] = g.m01;
    e[3] = static_cast<std::uint32_t>(g.bx0) | (static_cast<std::uint32_t>(g.y) << (2 * kByteBits));
    e[4] =
        static_cast<std::uint32_t>(g.bx1) | (static_cast<std::uint32_t>(g.y1) << (2 * kByteBits));
    e += kRegionWords;
  }
  out.push_back(kSyncTrailer);
  out.push_back(static_cast<std::uint32_t>(order.size()));
  out.push_back(0);  // flags 0, dropped_regions 0: the fast path never loses a region
  const std::uint32_t crc = crc32_update_words(kCrcInit, out.data() + first, out.size() - first);
  out.push_back(crc ^ kCrcXorout);
}

// ---- Public API -----------------------------------------------------------------------------

void validate_frame_args(int width, int height, std::ptrdiff_t stride, int theta_b, int theta_l) {
  if (width % kCellSize != 0 || width < kMinWidth || width > kLargestMaxWidth)
    throw std::invalid_argument("width " + std::to_string(width) + " is not a multiple of " +
                                std::to_string(kCellSize) + " in " + std::to_string(kMinWidth) +
                                ".." + std::to_string(kLargestMaxWidth));
  if (height % kCellSize != 0 || height < kMinHeight || height > kLargestMaxHeight)
    throw std::invalid_argument("height " + std::to_string(height) + " is not a multiple of " +
                                std::to_string(kCellSize) + " in " + std::to_string(kMinHeight) +
                                ".." + std::to_string(kLargestMaxHeight));
  if (std::abs(stride) < width)
    throw std::invalid_argument("stride " + std::to_string(stride) + " is smaller than width " +
                                std::to_string(width));
  if (theta_b < 0 || theta_b > kMaxThetaB)
    throw std::invalid_argument("theta_b " + std::to_string(theta_b) + " is not in 0.." +
                                std::to_string(kMaxThetaB));
  if (theta_l < 1 || theta_l > kMaxThetaL)
    throw std::invalid_argument("theta_l " + std::to_string(theta_l) + " is not in 1.." +
                                std::to_string(kMaxThetaL));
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
  impl_->finish();
  impl_->append_words(out, make_header(width, height, theta_b, theta_l, frame_index));
}

Record Extractor::extract(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride,
                          int theta_b, int theta_l, std::uint32_t frame_index) {
  Record r = make_header(width, height, theta_b, theta_l, frame_index);
  std::vector<std::uint32_t>& w = impl_->words;
  w.clear();
  if (!kRegionIsItsWords) {
    extract_words(pixels, width, height, stride, theta_b, theta_l, frame_index, w);
    r.regions.resize(impl_->order.size());
    for (std::size_t k = 0; k < r.regions.size(); ++k) {
      const std::uint32_t* e = w.data() + kHeaderWords + kRegionWords * k;
      Region& g = r.regions[k];
      g.m00 = e[0];
      g.m10 = e[1];
      g.m01 = e[2];
      g.cell_x0 = static_cast<std::uint16_t>(e[3]);
      g.cell_y0 = static_cast<std::uint16_t>(e[3] >> (2 * kByteBits));
      g.cell_x1 = static_cast<std::uint16_t>(e[4]);
      g.cell_y1 = static_cast<std::uint16_t>(e[4] >> (2 * kByteBits));
    }
    r.crc = w.back();
    return r;
  }
  // The regions straight from the runs; the CRC over header words, the regions' own bytes and
  // the trailer words (the same bytes as the serialized record).
  validate_frame_args(width, height, stride, theta_b, theta_l);
  impl_->label(pixels, width, height, stride, theta_b, theta_l);
  impl_->finish();
  const std::vector<std::int32_t>& order = impl_->order;
  r.regions.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Run& g = impl_->runs[order[k]];
    Region& e = r.regions[k];
    e.m00 = g.m00;
    e.m10 = g.m10;
    e.m01 = g.m01;
    e.cell_x0 = g.bx0;
    e.cell_y0 = g.y;
    e.cell_x1 = g.bx1;
    e.cell_y1 = g.y1;
  }
  append_header_words(w, r);
  w.push_back(kSyncTrailer);
  w.push_back(static_cast<std::uint32_t>(order.size()));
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

std::unique_ptr<Engine> make_fast_engine() { return std::make_unique<FastEngine>(); }

}  // namespace blinkspot
