// spot_from_region() and spots_from_regions(), the latter for a whole record, the first step of
// every frame of Reconstructor::push(). Eight regions per step with AVX-512F where the CPU has
// it, two with SSE2 otherwise, each lane doing spot_from_region()'s conversions, reciprocal and
// products, so the results are its own bit for bit (a division per region bounded the scalar
// loop). An AVX2 version, four per step, was measured: with gathered words 1.7 x slower, with
// transposed loads 13 % faster on 253 regions (260 against 300 ns), too little for a path of its
// own; the AVX-512 one takes each field of eight regions from their 160 bytes with two permutes.
#include <algorithm>
#include <climits>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "blinkspot/host/reconstruct.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define BLINKSPOT_SPOTS_AVX512 1
#endif

namespace blinkspot::host {
namespace {

// The cell rows a region's bounding box spans (0 for an empty box).
int cell_rows(const Region& r) { return r.cell_y1 >= r.cell_y0 ? r.cell_y1 - r.cell_y0 + 1 : 0; }

// How far ahead of the conversion the record's regions are requested from memory: a record is
// read once, typically just decoded (in cache) but in bench_host and in a replay of a long
// buffer from memory, where the hardware prefetcher picks up each record's stream too late (a
// 253-region record converted in about 650 ns instead of 300 from cache; 2 to 4 kB ahead: 380 to
// 500 ns).
constexpr std::size_t kPrefetchBytes = 2048;
constexpr std::size_t kCacheLine = 64;

// (Addresses as integers: a prefetch may reach past the record, where no pointer may point.)
void prefetch_regions(const Region* regions, std::size_t i, std::size_t count) {
  const std::uintptr_t p = reinterpret_cast<std::uintptr_t>(regions + i) + kPrefetchBytes;
  for (std::size_t b = 0; b < count * sizeof(Region); b += kCacheLine)
    __builtin_prefetch(reinterpret_cast<const void*>(p + b));
}

}  // namespace

Spot spot_from_region(const Region& r) {
  Spot s;
  s.size = r.m00;
  s.cell_rows = cell_rows(r);
  if (r.m00 > 0) {
    const double inv = 1.0 / r.m00;
    s.x = static_cast<double>(r.m10) * inv;
    s.y = static_cast<double>(r.m01) * inv;
  }
  return s;
}

namespace {

// The regions from `i` on, one at a time; returns the sum of their sizes.
double spots_scalar(const Region* regions, std::size_t i, std::size_t n, double* x, double* y,
                    double* size, int* rows) {
  double total = 0;
  for (; i < n; ++i) {
    const Spot s = spot_from_region(regions[i]);
    x[i] = s.x;
    y[i] = s.y;
    size[i] = s.size;
    rows[i] = s.cell_rows;
    total += s.size;
  }
  return total;
}

// Two regions per step from `i` on, up to the last pair; advances i, returns their sizes' sum.
double spots_sse2(const Region* regions, std::size_t& i, std::size_t n, double* x, double* y,
                  double* size, int* rows) {
  double total = 0;
#if defined(__SSE2__)
  // A region's m00, m10, m01 are its first 12 bytes; the 16-byte load also reads cell_x0 and
  // cell_y0, inside the record.
  static_assert(offsetof(Region, m00) == 0 && offsetof(Region, m10) == 4 &&
                offsetof(Region, m01) == 8 && sizeof(Region) >= 16);
  const __m128i sign = _mm_set1_epi32(std::numeric_limits<std::int32_t>::min());
  const __m128d two31 = _mm_set1_pd(2147483648.0), one = _mm_set1_pd(1.0);
  const __m128d zero = _mm_setzero_pd();
  auto to_double = [&](__m128i v) {
    return _mm_add_pd(_mm_cvtepi32_pd(_mm_xor_si128(v, sign)), two31);
  };
  __m128d sum = zero;
  for (; i + 2 <= n; i += 2) {
    prefetch_regions(regions, i, 2);
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&regions[i]));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&regions[i + 1]));
    const __m128i lo = _mm_unpacklo_epi32(a, b);  // m00 a, m00 b, m10 a, m10 b
    const __m128i hi = _mm_unpackhi_epi32(a, b);  // m01 a, m01 b, ...
    const __m128d m00 = to_double(lo);
    const __m128d m10 = to_double(_mm_srli_si128(lo, 8));
    const __m128d m01 = to_double(hi);
    const __m128d has = _mm_cmpgt_pd(m00, zero);
    const __m128d inv = _mm_div_pd(one, m00);
    _mm_storeu_pd(x + i, _mm_and_pd(has, _mm_mul_pd(m10, inv)));
    _mm_storeu_pd(y + i, _mm_and_pd(has, _mm_mul_pd(m01, inv)));
    _mm_storeu_pd(size + i, m00);
    sum = _mm_add_pd(sum, m00);
    rows[i] = cell_rows(regions[i]);
    rows[i + 1] = cell_rows(regions[i + 1]);
  }
  total = _mm_cvtsd_f64(sum) + _mm_cvtsd_f64(_mm_unpackhi_pd(sum, sum));
#else
  (void)regions, (void)n, (void)x, (void)y, (void)size, (void)rows;
#endif
  return total;
}

#if BLINKSPOT_SPOTS_AVX512
// A region is five 32-bit words: m00, m10, m01, (cell_x0, cell_y0), (cell_x1, cell_y1).
constexpr int kRegionWords = 5;
constexpr int kCellShift = 16;  // cell_y0 and cell_y1 in the high half of their words
static_assert(sizeof(Region) == kRegionWords * sizeof(std::uint32_t) &&
              offsetof(Region, cell_y0) == 3 * sizeof(std::uint32_t) + kCellShift / CHAR_BIT &&
              offsetof(Region, cell_y1) == 4 * sizeof(std::uint32_t) + kCellShift / CHAR_BIT);
constexpr int kLanes = 8;
// Eight regions are 40 words: two 16-word vectors and eight more.
constexpr int kVectorWords = 16;
constexpr int kLastWords = kRegionWords * kLanes - 2 * kVectorWords;

// A permute index: lane r (0 .. 7) takes word lo + 5 r, region r's field lo; lane 8 + r its
// field hi.
struct FieldIndex {
  std::int32_t word[kVectorWords] = {};
  constexpr FieldIndex(int lo, int hi) {
    for (int r = 0; r < kLanes; ++r) {
      word[r] = lo + kRegionWords * r;
      word[kLanes + r] = hi + kRegionWords * r;
    }
  }
};
// (m00, m10), (m01, cell_x0 and cell_y0), (cell_x1 and cell_y1, again).
constexpr FieldIndex kFields01{0, 1}, kFields23{2, 3}, kFields4{4, 4};

// Eight regions per step from `i` on: each word field of the eight, two fields per 16-lane
// vector, by a permute of the first 32 words and a masked one of the last eight (a permute reads
// its single source by the index's low four bits, which for words 32 .. 39 are 0 .. 7). The last
// eight words with a masked load, so that no load reads past the group. u32 -> double is exact,
// as SSE2's sign-flip conversion; the reciprocal and products are spot_from_region()'s; the sum
// of integers below 2^53 is exact in any order. Advances i; returns the sizes' sum.
__attribute__((target("avx512f"))) double spots_avx512(const Region* regions, std::size_t& i,
                                                       std::size_t n, double* x, double* y,
                                                       double* size, int* rows) {
  const __m512i f01 = _mm512_loadu_si512(kFields01.word);
  const __m512i f23 = _mm512_loadu_si512(kFields23.word);
  const __m512i f4 = _mm512_loadu_si512(kFields4.word);
  const __m512i last = _mm512_set1_epi32(2 * kVectorWords);
  const __mmask16 f01_last = _mm512_cmpge_epi32_mask(f01, last);
  const __mmask16 f23_last = _mm512_cmpge_epi32_mask(f23, last);
  const __mmask16 f4_last = _mm512_cmpge_epi32_mask(f4, last);
  const __m512d one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd();
  const __m256i one32 = _mm256_set1_epi32(1);
  const __mmask16 last_words = (1u << kLastWords) - 1;
  // (The maskz forms of the conversions, extracts and casts: the plain intrinsics' undefined
  // sources draw GCC 12's -Wmaybe-uninitialized.)
  const __mmask8 all8 = 0xFF;
  __m512d sum = zero;
  for (; i + kLanes <= n; i += kLanes) {
    prefetch_regions(regions, i, kLanes);
    const std::uint32_t* const w = reinterpret_cast<const std::uint32_t*>(regions + i);
    const __m512i a = _mm512_loadu_si512(w);
    const __m512i b = _mm512_loadu_si512(w + kVectorWords);
    const __m512i c = _mm512_maskz_loadu_epi32(last_words, w + 2 * kVectorWords);
    const __m512i v01 =
        _mm512_mask_permutexvar_epi32(_mm512_permutex2var_epi32(a, f01, b), f01_last, f01, c);
    const __m512i v23 =
        _mm512_mask_permutexvar_epi32(_mm512_permutex2var_epi32(a, f23, b), f23_last, f23, c);
    const __m512i v4 =
        _mm512_mask_permutexvar_epi32(_mm512_permutex2var_epi32(a, f4, b), f4_last, f4, c);
    const __m512d m00 =
        _mm512_maskz_cvtepu32_pd(all8, _mm512_maskz_extracti64x4_epi64(all8, v01, 0));
    const __m512d m10 =
        _mm512_maskz_cvtepu32_pd(all8, _mm512_maskz_extracti64x4_epi64(all8, v01, 1));
    const __m512d m01 =
        _mm512_maskz_cvtepu32_pd(all8, _mm512_maskz_extracti64x4_epi64(all8, v23, 0));
    const __mmask8 has = _mm512_cmp_pd_mask(m00, zero, _CMP_GT_OQ);
    const __m512d inv = _mm512_maskz_div_pd(has, one, m00);
    _mm512_storeu_pd(x + i, _mm512_maskz_mul_pd(has, m10, inv));
    _mm512_storeu_pd(y + i, _mm512_maskz_mul_pd(has, m01, inv));
    _mm512_storeu_pd(size + i, m00);
    sum = _mm512_add_pd(sum, m00);
    const __m256i y0 = _mm256_srli_epi32(_mm512_maskz_extracti64x4_epi64(all8, v23, 1), kCellShift);
    const __m256i y1 = _mm256_srli_epi32(_mm512_maskz_extracti64x4_epi64(all8, v4, 0), kCellShift);
    // y1 - y0 + 1 where y1 >= y0, else 0 (16-bit values: the signed compare is exact).
    const __m256i span = _mm256_andnot_si256(_mm256_cmpgt_epi32(y0, y1),
                                             _mm256_add_epi32(_mm256_sub_epi32(y1, y0), one32));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(rows + i), span);
  }
  const __m256d half = _mm256_add_pd(_mm512_maskz_extractf64x4_pd(all8, sum, 0),
                                     _mm512_maskz_extractf64x4_pd(all8, sum, 1));
  const __m128d quarter = _mm_add_pd(_mm256_castpd256_pd128(half), _mm256_extractf128_pd(half, 1));
  return _mm_cvtsd_f64(quarter) + _mm_cvtsd_f64(_mm_unpackhi_pd(quarter, quarter));
}
#endif

}  // namespace

SpotPath spots_from_regions_path() {
#if BLINKSPOT_SPOTS_AVX512
  static const SpotPath path =
      __builtin_cpu_supports("avx512f") ? SpotPath::kAvx512 : SpotPath::kSse2;
  return path;
#elif defined(__SSE2__)
  return SpotPath::kSse2;
#else
  return SpotPath::kScalar;
#endif
}

double spots_from_regions_on(SpotPath path, const Region* regions, std::size_t n, double* x,
                             double* y, double* size, int* rows) {
  path = std::min(path, spots_from_regions_path());
  double total = 0;
  std::size_t i = 0;
#if BLINKSPOT_SPOTS_AVX512
  if (path == SpotPath::kAvx512) total += spots_avx512(regions, i, n, x, y, size, rows);
#endif
  if (path >= SpotPath::kSse2) total += spots_sse2(regions, i, n, x, y, size, rows);
  return total + spots_scalar(regions, i, n, x, y, size, rows);
}

double spots_from_regions(const Region* regions, std::size_t n, double* x, double* y, double* size,
                          int* rows) {
  return spots_from_regions_on(SpotPath::kAvx512, regions, n, x, y, size, rows);
}

}  // namespace blinkspot::host
