// spot_from_region() and spots_from_regions(), the latter for a whole record, the first step of
// every frame of Reconstructor::push(). Two regions per step with SSE2, four with AVX2 where the
// CPU has it; each lane does spot_from_region()'s conversions, reciprocal and products, so the
// results are its own bit for bit (a division per region bounded the scalar loop).
#include <cstddef>
#include <cstdint>
#include <limits>

#include "blinkspot/host/reconstruct.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define BLINKSPOT_SPOTS_AVX2 1
#endif

namespace blinkspot::host {
namespace {

// The cell rows a region's bounding box spans (0 for an empty box).
int cell_rows(const Region& r) { return r.cell_y1 >= r.cell_y0 ? r.cell_y1 - r.cell_y0 + 1 : 0; }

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

#if BLINKSPOT_SPOTS_AVX2
// Unsigned 32-bit lanes to doubles (exact): AVX converts signed ones, so flip the sign bit and
// add 2^31 back. (A function of its own: a lambda would not inherit the caller's target.)
__attribute__((target("avx2"))) inline __m256d to_double(__m128i v) {
  const __m128i sign = _mm_set1_epi32(std::numeric_limits<std::int32_t>::min());
  return _mm256_add_pd(_mm256_cvtepi32_pd(_mm_xor_si128(v, sign)), _mm256_set1_pd(2147483648.0));
}

// Four regions per step: their five 32-bit words (m00, m10, m01, then cell_x0 | cell_y0 << 16
// and cell_x1 | cell_y1 << 16) gathered lane by lane.
__attribute__((target("avx2"))) double spots_avx2(const Region* regions, std::size_t n, double* x,
                                                  double* y, double* size, int* rows) {
  static_assert(sizeof(Region) == 20 && offsetof(Region, m00) == 0 && offsetof(Region, m10) == 4 &&
                offsetof(Region, m01) == 8 && offsetof(Region, cell_y0) == 14 &&
                offsetof(Region, cell_y1) == 18);
  constexpr int kWords = sizeof(Region) / 4;
  const __m128i lane = _mm_setr_epi32(0, kWords, 2 * kWords, 3 * kWords);
  const __m128i one_i = _mm_set1_epi32(1);
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  // The total is a sum of integers below 2^53 (each m00 < 2^32, at most 2^17 regions): exact in
  // any order, so it is added up in four lanes.
  __m256d sum = zero;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const int* const w = reinterpret_cast<const int*>(regions + i);
    const __m256d m00 = to_double(_mm_i32gather_epi32(w, lane, 4));
    const __m256d m10 = to_double(_mm_i32gather_epi32(w + 1, lane, 4));
    const __m256d m01 = to_double(_mm_i32gather_epi32(w + 2, lane, 4));
    const __m128i y0 = _mm_srli_epi32(_mm_i32gather_epi32(w + 3, lane, 4), 16);
    const __m128i y1 = _mm_srli_epi32(_mm_i32gather_epi32(w + 4, lane, 4), 16);
    // m00 = 0: no centroid (0, 0), as spot_from_region() leaves it; the masked lanes' inf and
    // NaN are dropped.
    const __m256d has = _mm256_cmp_pd(m00, zero, _CMP_GT_OQ);
    const __m256d inv = _mm256_div_pd(one, m00);
    _mm256_storeu_pd(x + i, _mm256_and_pd(has, _mm256_mul_pd(m10, inv)));
    _mm256_storeu_pd(y + i, _mm256_and_pd(has, _mm256_mul_pd(m01, inv)));
    _mm256_storeu_pd(size + i, m00);
    sum = _mm256_add_pd(sum, m00);
    // cell_y1 - cell_y0 + 1, or 0 where cell_y1 < cell_y0 (16-bit values: no overflow).
    const __m128i span = _mm_add_epi32(_mm_sub_epi32(y1, y0), one_i);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(rows + i),
                     _mm_andnot_si128(_mm_cmpgt_epi32(y0, y1), span));
  }
  const __m128d half = _mm_add_pd(_mm256_castpd256_pd128(sum), _mm256_extractf128_pd(sum, 1));
  const double total = _mm_cvtsd_f64(half) + _mm_cvtsd_f64(_mm_unpackhi_pd(half, half));
  return total + spots_scalar(regions, i, n, x, y, size, rows);
}

bool has_avx2() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}
#endif

}  // namespace

double spots_from_regions(const Region* regions, std::size_t n, double* x, double* y, double* size,
                          int* rows) {
#if BLINKSPOT_SPOTS_AVX2
  if (has_avx2()) return spots_avx2(regions, n, x, y, size, rows);
#endif
  return spots_from_regions_portable(regions, n, x, y, size, rows);
}

double spots_from_regions_portable(const Region* regions, std::size_t n, double* x, double* y,
                                   double* size, int* rows) {
  double total = 0;
  std::size_t i = 0;
#if defined(__SSE2__)
  {
    // Two regions per step. A region's m00, m10, m01 are its first 12 bytes; the 16-byte load
    // also reads cell_x0 and cell_y0, inside the record.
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
  }
#endif
  return total + spots_scalar(regions, i, n, x, y, size, rows);
}

}  // namespace blinkspot::host
