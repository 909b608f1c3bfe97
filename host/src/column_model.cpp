#include "blinkspot/host/column_model.hpp"

#include <cstdint>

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

// The vector path's column limit: its (x, slope) table lives on the stack. The patterns have at
// most 64 columns; a larger model takes the scalar path.
constexpr int kMaxVectorColumns = 64;

// ColumnModel::assign() in four lanes, for 3 <= lx <= kMaxVectorColumns. Each lane searches the
// three columns b - 1 .. b + 1 around b = g clamped to 1 .. lx - 2, which hold the columns
// g - 1 .. g + 1 that exist (the scalar loop's; of which the interior case is the unrolled
// copy), in the same ascending order; a column farther than one from g gets the distance NaN,
// which no `d <= best_d` accepts, as the loop never visits it. Each lane's three columns come
// from two loads of an interleaved (x, slope) table, transposed (gathers cost more here than
// they save). The products and sums are the scalar expressions' in the same order; this
// function enables AVX2 but not FMA, so none is fused and every lane rounds as assign().
__attribute__((target("avx2"))) void assign_columns_avx2(const ColumnModel& m, std::size_t n,
                                                         const double* ux, const double* uy,
                                                         int* column) {
  alignas(32) double table[2 * kMaxVectorColumns];
  for (int c = 0; c < m.lx; ++c) {
    table[2 * c] = m.x[c];
    table[2 * c + 1] = m.slope[c];
  }
  const __m256d y_ref = _mm256_set1_pd(m.y_ref);
  const __m256d x0 = _mm256_set1_pd(m.x[0]), slope0 = _mm256_set1_pd(m.slope[0]);
  const __m256d inv_pitch = _mm256_set1_pd(m.inv_pitch);
  const __m256d theta_d = _mm256_set1_pd(m.theta_d);
  const __m256d guess_lo = _mm256_set1_pd(-1.5), guess_hi = _mm256_set1_pd(m.guess_hi);
  const __m256d half = _mm256_set1_pd(0.5), zero = _mm256_setzero_pd();
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFFLL));
  const __m256d none = _mm256_set1_pd(static_cast<double>(bsp::kUnknown));
  const __m256d nan = _mm256_set1_pd(std::nan(""));
  const __m128i lowest = _mm_set1_epi32(1), highest = _mm_set1_epi32(m.lx - 2);
  const __m128i one = _mm_set1_epi32(1), two = _mm_set1_epi32(2);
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
    // A lane out of range (or with no finite guess) reads columns 0 .. 2 and drops them.
    const __m128i b = _mm_max_epi32(_mm_min_epi32(g, highest), lowest);
    alignas(16) int base[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(base), b);
    const double* const p0 = table + 2 * (base[0] - 1);
    const double* const p1 = table + 2 * (base[1] - 1);
    const double* const p2 = table + 2 * (base[2] - 1);
    const double* const p3 = table + 2 * (base[3] - 1);
    // Lane l: (x, slope) of columns b - 1 and b in one load, of b + 1 in another; transposed
    // into one vector per column and quantity.
    const __m256d a0 = _mm256_loadu_pd(p0), a1 = _mm256_loadu_pd(p1);
    const __m256d a2 = _mm256_loadu_pd(p2), a3 = _mm256_loadu_pd(p3);
    const __m256d xs01 = _mm256_unpacklo_pd(a0, a1), ss01 = _mm256_unpackhi_pd(a0, a1);
    const __m256d xs23 = _mm256_unpacklo_pd(a2, a3), ss23 = _mm256_unpackhi_pd(a2, a3);
    const __m128d b0 = _mm_loadu_pd(p0 + 4), b1 = _mm_loadu_pd(p1 + 4);
    const __m128d b2 = _mm_loadu_pd(p2 + 4), b3 = _mm_loadu_pd(p3 + 4);
    const __m256d cx[3] = {_mm256_permute2f128_pd(xs01, xs23, 0x20),
                           _mm256_permute2f128_pd(xs01, xs23, 0x31),
                           _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_unpacklo_pd(b0, b1)),
                                                _mm_unpacklo_pd(b2, b3), 1)};
    const __m256d cs[3] = {_mm256_permute2f128_pd(ss01, ss23, 0x20),
                           _mm256_permute2f128_pd(ss01, ss23, 0x31),
                           _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_unpackhi_pd(b0, b1)),
                                                _mm_unpackhi_pd(b2, b3), 1)};
    __m256d best_d = theta_d;
    __m256d best = none;
    // Column b - 1 + k is one of g's neighbours when g - 1 <= b - 1 + k <= g + 1, i.e. when
    // 0 <= b - g + k <= 2 (unsigned: below 3).
    const __m128i offset = _mm_sub_epi32(b, g);
    for (int k = 0; k < 3; ++k) {
      const __m128i rel = _mm_add_epi32(offset, _mm_set1_epi32(k));
      const __m128i near = _mm_cmpeq_epi32(_mm_min_epu32(rel, two), rel);
      const __m256d d_all = _mm256_and_pd(
          _mm256_sub_pd(px, _mm256_add_pd(cx[k], _mm256_mul_pd(cs[k], dy))), abs_mask);
      const __m256d d =
          _mm256_blendv_pd(nan, d_all, _mm256_castsi256_pd(_mm256_cvtepi32_epi64(near)));
      const __m256d take = _mm256_cmp_pd(d, best_d, _CMP_LE_OQ);
      best_d = _mm256_blendv_pd(best_d, d, take);
      const __m128i xi = _mm_add_epi32(_mm_sub_epi32(b, one), _mm_set1_epi32(k));
      best = _mm256_blendv_pd(best, _mm256_cvtepi32_pd(xi), take);
    }
    best = _mm256_blendv_pd(none, best, in_range);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(column + i), _mm256_cvttpd_epi32(best));
  }
  for (; i < n; ++i) column[i] = m.assign(ux[i], uy[i]);
}

// AVX-512F has fused multiply-adds of its own (without the FMA extension): contraction off, so
// that every lane rounds as assign() does.
#define BLINKSPOT_COLUMNS_AVX512 \
  __attribute__((target("avx512f,avx512dq"), optimize("fp-contract=off")))

// A vpermt2pd reads one of 16 table entries per lane (the index's low four bits).
constexpr int kPermuteColumns = 16;

// The x or slope of column idx in each lane, from the table's blocks of 16 columns in
// registers: each block's permute, taken where the index reaches that block.
template <int kBlocks>
BLINKSPOT_COLUMNS_AVX512 __attribute__((always_inline)) inline __m512d lookup(
    const __m512d (&lo)[kBlocks], const __m512d (&hi)[kBlocks], __m512i idx) {
  __m512d v = _mm512_permutex2var_pd(lo[0], idx, hi[0]);
  for (int j = 1; j < kBlocks; ++j) {
    const __mmask8 in_block =
        _mm512_cmpge_epi64_mask(idx, _mm512_set1_epi64(std::int64_t{kPermuteColumns} * j));
    v = _mm512_mask_mov_pd(v, in_block, _mm512_permutex2var_pd(lo[j], idx, hi[j]));
  }
  return v;
}

// assign_columns_avx2()'s lanes, eight per step, with the (x, slope) table in registers: each
// lane's three columns b - 1 .. b + 1 by permutes of the table (kBlocks blocks of 16 columns)
// instead of loads and transposes, the guess and column numbers as 64-bit integers, and a
// column more than one from g masked out of the comparison (as the scalar loop never visits
// it). The last, partial group with masked loads and stores (masked-out lanes do not fault).
template <int kBlocks>
BLINKSPOT_COLUMNS_AVX512 void assign_columns_avx512(const ColumnModel& m, std::size_t n,
                                                    const double* ux, const double* uy,
                                                    int* column) {
  constexpr int kEntries = kBlocks * kPermuteColumns;
  alignas(64) double xs[kEntries] = {}, ss[kEntries] = {};
  for (int c = 0; c < m.lx; ++c) {
    xs[c] = m.x[c];
    ss[c] = m.slope[c];
  }
  __m512d x_lo[kBlocks], x_hi[kBlocks], s_lo[kBlocks], s_hi[kBlocks];
  constexpr int kLanes = 8;
  for (int j = 0; j < kBlocks; ++j) {
    x_lo[j] = _mm512_load_pd(xs + kPermuteColumns * j);
    x_hi[j] = _mm512_load_pd(xs + kPermuteColumns * j + kLanes);
    s_lo[j] = _mm512_load_pd(ss + kPermuteColumns * j);
    s_hi[j] = _mm512_load_pd(ss + kPermuteColumns * j + kLanes);
  }
  const __m512d y_ref = _mm512_set1_pd(m.y_ref);
  const __m512d x0 = _mm512_set1_pd(m.x[0]), slope0 = _mm512_set1_pd(m.slope[0]);
  const __m512d inv_pitch = _mm512_set1_pd(m.inv_pitch);
  const __m512d theta_d = _mm512_set1_pd(m.theta_d);
  const __m512d guess_lo = _mm512_set1_pd(-1.5), guess_hi = _mm512_set1_pd(m.guess_hi);
  const __m512d half = _mm512_set1_pd(0.5), zero = _mm512_setzero_pd();
  const __m512i none = _mm512_set1_epi64(bsp::kUnknown);
  const __m512i lowest = _mm512_set1_epi64(1), highest = _mm512_set1_epi64(m.lx - 2);
  const __m512i one = _mm512_set1_epi64(1), two = _mm512_set1_epi64(2);
  // (The maskz forms of min and max: the plain intrinsics' undefined sources draw GCC 12's
  // -Wmaybe-uninitialized.)
  const __mmask8 all = 0xFF;
  for (std::size_t i = 0; i < n; i += kLanes) {
    const __mmask8 lanes = n - i >= kLanes ? all : static_cast<__mmask8>((1u << (n - i)) - 1);
    const __m512d px = _mm512_maskz_loadu_pd(lanes, ux + i);
    const __m512d dy = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, uy + i), y_ref);
    const __m512d c0 = _mm512_add_pd(x0, _mm512_mul_pd(slope0, dy));
    const __m512d guess = _mm512_mul_pd(_mm512_sub_pd(px, c0), inv_pitch);
    const __mmask8 in_range = _mm512_cmp_pd_mask(guess, guess_lo, _CMP_GT_OQ) &
                              _mm512_cmp_pd_mask(guess, guess_hi, _CMP_LT_OQ);
    const __m512d rounded = _mm512_add_pd(guess, half);
    // Truncation, one less below zero: the scalar floor. (A lane out of range, or with no
    // finite guess, reads columns 0 .. 2 and drops them.)
    const __m512i truncated = _mm512_cvttpd_epi64(rounded);
    const __m512i g = _mm512_mask_sub_epi64(
        truncated, _mm512_cmp_pd_mask(rounded, zero, _CMP_LT_OQ), truncated, one);
    const __m512i b = _mm512_maskz_max_epi64(all, _mm512_maskz_min_epi64(all, g, highest), lowest);
    __m512d best_d = theta_d;
    __m512i best = none;
    // Column b - 1 + k is one of g's neighbours when 0 <= b - g + k <= 2 (unsigned: at most 2).
    const __m512i offset = _mm512_sub_epi64(b, g);
    for (int k = 0; k < 3; ++k) {
      const __m512i kk = _mm512_set1_epi64(k);
      const __m512i xi = _mm512_add_epi64(_mm512_sub_epi64(b, one), kk);
      const __mmask8 near = _mm512_cmple_epu64_mask(_mm512_add_epi64(offset, kk), two);
      const __m512d cx = lookup<kBlocks>(x_lo, x_hi, xi);
      const __m512d cs = lookup<kBlocks>(s_lo, s_hi, xi);
      const __m512d d = _mm512_abs_pd(_mm512_sub_pd(px, _mm512_add_pd(cx, _mm512_mul_pd(cs, dy))));
      const __mmask8 take = _mm512_mask_cmp_pd_mask(near, d, best_d, _CMP_LE_OQ);
      best_d = _mm512_mask_mov_pd(best_d, take, d);
      best = _mm512_mask_mov_epi64(best, take, xi);
    }
    best = _mm512_mask_mov_epi64(none, in_range, best);
    _mm512_mask_cvtepi64_storeu_epi32(column + i, lanes, best);
  }
}

}  // namespace
#endif

ColumnPath assign_columns_path() {
#if BLINKSPOT_COLUMNS_AVX2
  static const ColumnPath path =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") ? ColumnPath::kAvx512
      : __builtin_cpu_supports("avx2")                                        ? ColumnPath::kAvx2
                                                                              : ColumnPath::kScalar;
  return path;
#else
  return ColumnPath::kScalar;
#endif
}

void assign_columns_on(ColumnPath path, const ColumnModel& model, std::size_t n, const double* ux,
                       const double* uy, int* column) {
#if BLINKSPOT_COLUMNS_AVX2
  path = std::min(path, assign_columns_path());
  // Fewer than three columns: no three to search around a guess (one: no guess at all).
  if (model.lx >= 3 && model.lx <= kMaxVectorColumns) {
    if (path == ColumnPath::kAvx512) {
      // The table's blocks of 16 columns, as few as hold lx.
      switch ((model.lx + kPermuteColumns - 1) / kPermuteColumns) {
        case 1:
          assign_columns_avx512<1>(model, n, ux, uy, column);
          return;
        case 2:
          assign_columns_avx512<2>(model, n, ux, uy, column);
          return;
        case 3:
          assign_columns_avx512<3>(model, n, ux, uy, column);
          return;
        default:
          assign_columns_avx512<4>(model, n, ux, uy, column);
          return;
      }
    }
    if (path == ColumnPath::kAvx2) {
      assign_columns_avx2(model, n, ux, uy, column);
      return;
    }
  }
#else
  (void)path;
#endif
  assign_columns_scalar(model, n, ux, uy, column);
}

void assign_columns(const ColumnModel& model, std::size_t n, const double* ux, const double* uy,
                    int* column) {
  assign_columns_on(ColumnPath::kAvx512, model, n, ux, uy, column);
}

}  // namespace blinkspot::host
