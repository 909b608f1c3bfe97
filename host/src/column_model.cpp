#include "blinkspot/host/column_model.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define BLINKSPOT_COLUMNS_AVX2 1
#endif

namespace blinkspot::host {

void assign_columns_scalar(const ColumnModel& model, std::size_t n, const double* ux,
                           const double* uy, int* column) {
  for (std::size_t i = 0; i < n; ++i) column[i] = model.assign(ux[i], uy[i]);
}

#if BLINKSPOT_COLUMNS_AVX2
namespace {

// ColumnModel::assign() in four lanes. Every lane takes the general path (the loop over the
// existing neighbours g - 1 .. g + 1, of which the interior case is the unrolled copy): a
// neighbour outside 0 .. lx - 1 gets the distance NaN, which no `d <= best_d` accepts, as the
// loop never visits it. The products and sums are the scalar expressions' in the same order;
// this function enables AVX2 but not FMA, so none is fused and every lane rounds as assign().
__attribute__((target("avx2"))) void assign_columns_avx2(const ColumnModel& m, std::size_t n,
                                                         const double* ux, const double* uy,
                                                         int* column) {
  const __m256d y_ref = _mm256_set1_pd(m.y_ref);
  const __m256d x0 = _mm256_set1_pd(m.x[0]), slope0 = _mm256_set1_pd(m.slope[0]);
  const __m256d inv_pitch = _mm256_set1_pd(m.inv_pitch);
  const __m256d theta_d = _mm256_set1_pd(m.theta_d);
  const __m256d guess_lo = _mm256_set1_pd(-1.5), guess_hi = _mm256_set1_pd(m.guess_hi);
  const __m256d half = _mm256_set1_pd(0.5), zero = _mm256_setzero_pd();
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFFLL));
  const __m256d none = _mm256_set1_pd(static_cast<double>(bsp::kUnknown));
  const __m256d nan = _mm256_set1_pd(std::nan(""));
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  const __m128i last = _mm_set1_epi32(m.lx - 1), count = _mm_set1_epi32(m.lx);
  const __m128i zero_i = _mm_setzero_si128();
  const __m128i minus_one = _mm_set1_epi32(-1), one = _mm_set1_epi32(1);
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d px = _mm256_loadu_pd(ux + i);
    const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(uy + i), y_ref);
    const __m256d c0 = _mm256_add_pd(x0, _mm256_mul_pd(slope0, dy));
    const __m256d guess = _mm256_mul_pd(_mm256_sub_pd(px, c0), inv_pitch);
    const __m256d in_range = _mm256_and_pd(_mm256_cmp_pd(guess, guess_lo, _CMP_GT_OQ),
                                           _mm256_cmp_pd(guess, guess_hi, _CMP_LT_OQ));
    const __m256d rounded = _mm256_add_pd(guess, half);
    // Truncation, one less below zero: the scalar floor. The 64-bit mask lanes of
    // `rounded < 0` narrowed to 32 bits (all ones: -1) and added.
    const __m256i below = _mm256_castpd_si256(_mm256_cmp_pd(rounded, zero, _CMP_LT_OQ));
    const __m128i below32 = _mm_castps_si128(
        _mm_shuffle_ps(_mm_castsi128_ps(_mm256_castsi256_si128(below)),
                       _mm_castsi128_ps(_mm256_extracti128_si256(below, 1)), 0x88));
    const __m128i g = _mm_add_epi32(_mm256_cvttpd_epi32(rounded), below32);
    __m256d best_d = theta_d;
    __m256d best = none;
    __m128i xi = _mm_add_epi32(g, minus_one);
    for (int k = 0; k < 3; ++k, xi = _mm_add_epi32(xi, one)) {
      const __m128i exists =
          _mm_and_si128(_mm_cmpgt_epi32(xi, minus_one), _mm_cmpgt_epi32(count, xi));
      // A clamped index for the loads (a lane out of range or without a column reads a valid
      // entry and drops it).
      const __m128i at = _mm_max_epi32(_mm_min_epi32(xi, last), zero_i);
      // (The masked form with every lane on: GCC 12's plain gather warns of an uninitialized
      // source register.)
      const __m256d cx = _mm256_mask_i32gather_pd(zero, m.x, at, all, 8);
      const __m256d cs = _mm256_mask_i32gather_pd(zero, m.slope, at, all, 8);
      const __m256d d_all =
          _mm256_and_pd(_mm256_sub_pd(px, _mm256_add_pd(cx, _mm256_mul_pd(cs, dy))), abs_mask);
      const __m256d d =
          _mm256_blendv_pd(nan, d_all, _mm256_castsi256_pd(_mm256_cvtepi32_epi64(exists)));
      const __m256d take = _mm256_cmp_pd(d, best_d, _CMP_LE_OQ);
      best_d = _mm256_blendv_pd(best_d, d, take);
      best = _mm256_blendv_pd(best, _mm256_cvtepi32_pd(xi), take);
    }
    best = _mm256_blendv_pd(none, best, in_range);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(column + i), _mm256_cvttpd_epi32(best));
  }
  for (; i < n; ++i) column[i] = m.assign(ux[i], uy[i]);
}

}  // namespace
#endif

bool assign_columns_vectorized() {
#if BLINKSPOT_COLUMNS_AVX2
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  return has_avx2;
#else
  return false;
#endif
}

void assign_columns(const ColumnModel& model, std::size_t n, const double* ux, const double* uy,
                    int* column) {
#if BLINKSPOT_COLUMNS_AVX2
  // One column: assign() has no guess to round (and no neighbours to search).
  if (model.lx > 1 && assign_columns_vectorized()) {
    assign_columns_avx2(model, n, ux, uy, column);
    return;
  }
#endif
  assign_columns_scalar(model, n, ux, uy, column);
}

}  // namespace blinkspot::host
