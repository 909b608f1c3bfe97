// spot_from_region() and spots_from_regions(), the latter for a whole record, the first step of
// every frame of Reconstructor::push(). Two regions per step with SSE2, each lane doing
// spot_from_region()'s conversions, reciprocal and products, so the results are its own bit for
// bit (a division per region bounded the scalar loop). An AVX2 version, four per step, was
// measured: with gathered words 1.7 x slower, with transposed loads 13 % faster on 253 regions
// (260 against 300 ns), too little for a second path.
#include <cstddef>
#include <cstdint>
#include <limits>

#include "blinkspot/host/reconstruct.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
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

}  // namespace

double spots_from_regions(const Region* regions, std::size_t n, double* x, double* y, double* size,
                          int* rows) {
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
