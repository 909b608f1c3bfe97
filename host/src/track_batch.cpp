#include "blinkspot/host/track_batch.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define BLINKSPOT_TRACKS_AVX2 1
#endif

namespace blinkspot::host {
namespace {

// An age the batches take: seen before frame k, within gap_max frames.
inline bool age_ok(std::int64_t age, int gap_max) { return age >= 1 && age <= gap_max; }

bool predict_tracks_scalar(std::size_t n, const std::int64_t* last_frame, const double* y,
                           const double* vy, std::int64_t k, int gap_max, bool predict,
                           double* pred, bool& unsorted) {
  for (std::size_t i = 0; i < n; ++i)
    if (!age_ok(k - last_frame[i], gap_max)) return false;
  bool u = false;
  double last = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double p = predict ? y[i] + vy[i] * static_cast<double>(k - last_frame[i]) : y[i];
    u |= last > p;
    last = p;
    pred[i] = p;
  }
  unsorted = u;
  return true;
}

// One track of move_tracks(): the scalar expressions of the tracker's update, in their order.
inline std::uint8_t move_track(std::size_t i, const double* ys, const double* pred,
                               const TrackMotion& m, std::int64_t k, double gain,
                               double shift_limit, double gate, std::int64_t never) {
  const double uy = ys[i];
  const bool shifted = std::fabs(uy - pred[i]) > shift_limit && m.prev_frame[i] != never;
  const std::int64_t dt = k - m.last_frame[i];
  const double step = dt == 1 ? uy - m.y[i] : (uy - m.y[i]) / static_cast<double>(dt);
  m.vy[i] += gain * (step - m.vy[i]);
  m.gate[i] = gate;
  m.prev_frame[i] = m.last_frame[i];
  m.last_frame[i] = k;
  m.y[i] = uy;
  return static_cast<std::uint8_t>((shifted ? kTrackShifted : 0) | (dt != 1 ? kTrackResumed : 0));
}

void move_tracks_scalar(std::size_t n, const double* ys, const double* pred, const TrackMotion& m,
                        std::int64_t k, double gain, double shift_limit, double gate,
                        std::int64_t never, std::uint8_t* flags) {
  for (std::size_t i = 0; i < n; ++i)
    flags[i] = move_track(i, ys, pred, m, k, gain, shift_limit, gate, never);
}

#if BLINKSPOT_TRACKS_AVX2
// The four bits of a lane mask spread into the low bits of four bytes (the flags of four
// tracks).
struct Spread {
  std::uint32_t v[16]{};
  constexpr Spread() {
    for (unsigned m = 0; m < 16; ++m)
      for (unsigned j = 0; j < 4; ++j)
        if (m >> j & 1) v[m] |= 1u << (8 * j);
  }
};
constexpr Spread kSpread{};

// The low 32 bits of four 64-bit lanes as doubles: exact for the ages the batches take.
__attribute__((target("avx2"))) inline __m256d small_to_double(__m256i v) {
  const __m256i low = _mm256_permutevar8x32_epi32(v, _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6));
  return _mm256_cvtepi32_pd(_mm256_castsi256_si128(low));
}

// Four tracks per step; the last n % 4 one at a time. This function enables AVX2 but not FMA,
// so no product is fused with a sum: every lane rounds as the scalar code.
__attribute__((target("avx2"))) bool predict_tracks_avx2(std::size_t n,
                                                         const std::int64_t* last_frame,
                                                         const double* y, const double* vy,
                                                         std::int64_t k, int gap_max, bool predict,
                                                         double* pred, bool& unsorted) {
  const __m256i kv = _mm256_set1_epi64x(k);
  const __m256i hi = _mm256_set1_epi64x(gap_max), one = _mm256_set1_epi64x(1);
  __m256i bad = _mm256_setzero_si256();
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256i age =
        _mm256_sub_epi64(kv, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(last_frame + i)));
    bad = _mm256_or_si256(
        bad, _mm256_or_si256(_mm256_cmpgt_epi64(age, hi), _mm256_cmpgt_epi64(one, age)));
    const __m256d yv = _mm256_loadu_pd(y + i);
    const __m256d p =
        predict ? _mm256_add_pd(yv, _mm256_mul_pd(_mm256_loadu_pd(vy + i), small_to_double(age)))
                : yv;
    _mm256_storeu_pd(pred + i, p);
  }
  if (!_mm256_testz_si256(bad, bad)) return false;
  for (std::size_t j = i; j < n; ++j)
    if (!age_ok(k - last_frame[j], gap_max)) return false;
  for (; i < n; ++i)
    pred[i] = predict ? y[i] + vy[i] * static_cast<double>(k - last_frame[i]) : y[i];
  // Whether some prediction is above the next one.
  __m256d down = _mm256_setzero_pd();
  std::size_t j = 1;
  for (; j + 4 <= n; j += 4)
    down = _mm256_or_pd(
        down, _mm256_cmp_pd(_mm256_loadu_pd(pred + j - 1), _mm256_loadu_pd(pred + j), _CMP_GT_OQ));
  bool u = _mm256_movemask_pd(down) != 0;
  for (; j < n; ++j) u |= pred[j - 1] > pred[j];
  unsorted = u;
  return true;
}

__attribute__((target("avx2"))) void move_tracks_avx2(std::size_t n, const double* ys,
                                                      const double* pred, const TrackMotion& m,
                                                      std::int64_t k, double gain,
                                                      double shift_limit, double gate,
                                                      std::int64_t never, std::uint8_t* flags) {
  const __m256i kv = _mm256_set1_epi64x(k), one = _mm256_set1_epi64x(1);
  const __m256i never_v = _mm256_set1_epi64x(never);
  const __m256d gain_v = _mm256_set1_pd(gain), limit = _mm256_set1_pd(shift_limit);
  const __m256d gate_v = _mm256_set1_pd(gate), sign = _mm256_set1_pd(-0.0);
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d uy = _mm256_loadu_pd(ys + i);
    const __m256i last = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(m.last_frame + i));
    const __m256i prev = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(m.prev_frame + i));
    const __m256d d = _mm256_andnot_pd(sign, _mm256_sub_pd(uy, _mm256_loadu_pd(pred + i)));
    const __m256d shifted = _mm256_andnot_pd(_mm256_castsi256_pd(_mm256_cmpeq_epi64(prev, never_v)),
                                             _mm256_cmp_pd(d, limit, _CMP_GT_OQ));
    const __m256i dt = _mm256_sub_epi64(kv, last);
    const __m256d unit = _mm256_castsi256_pd(_mm256_cmpeq_epi64(dt, one));
    const int unit_mask = _mm256_movemask_pd(unit);
    const __m256d diff = _mm256_sub_pd(uy, _mm256_loadu_pd(m.y + i));
    // (A division only where some dt != 1, lanes with dt = 1 keeping the difference itself.)
    const __m256d step =
        unit_mask == 0xF ? diff
                         : _mm256_blendv_pd(_mm256_div_pd(diff, small_to_double(dt)), diff, unit);
    const __m256d v = _mm256_loadu_pd(m.vy + i);
    _mm256_storeu_pd(m.vy + i, _mm256_add_pd(v, _mm256_mul_pd(gain_v, _mm256_sub_pd(step, v))));
    _mm256_storeu_pd(m.gate + i, gate_v);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(m.prev_frame + i), last);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(m.last_frame + i), kv);
    _mm256_storeu_pd(m.y + i, uy);
    const std::uint32_t f = kSpread.v[_mm256_movemask_pd(shifted)] * kTrackShifted |
                            kSpread.v[~unit_mask & 0xF] * kTrackResumed;
    std::memcpy(flags + i, &f, sizeof f);
  }
  for (; i < n; ++i) flags[i] = move_track(i, ys, pred, m, k, gain, shift_limit, gate, never);
}

// AVX-512F has fused multiply-adds of its own (without the FMA extension): contraction off, so
// that every lane rounds as the scalar code.
#define BLINKSPOT_TRACKS_AVX512 \
  __attribute__((target("avx512f,avx512dq"), optimize("fp-contract=off")))

// Eight tracks per step, the last partial group with masked loads and stores (masked-out lanes
// do not fault).
BLINKSPOT_TRACKS_AVX512 bool predict_tracks_avx512(std::size_t n, const std::int64_t* last_frame,
                                                   const double* y, const double* vy,
                                                   std::int64_t k, int gap_max, bool predict,
                                                   double* pred, bool& unsorted) {
  const __m512i kv = _mm512_set1_epi64(k);
  const __m512i hi = _mm512_set1_epi64(gap_max), one = _mm512_set1_epi64(1);
  const __m512d inf = _mm512_set1_pd(-std::numeric_limits<double>::infinity());
  __mmask8 bad = 0, down = 0;
  // The previous group's last prediction in lane 7 (-inf before the first: no comparison).
  __m512d before = inf;
  for (std::size_t i = 0; i < n; i += 8) {
    const __mmask8 lanes = n - i >= 8 ? 0xFF : static_cast<__mmask8>((1u << (n - i)) - 1);
    const __m512i age = _mm512_sub_epi64(kv, _mm512_maskz_loadu_epi64(lanes, last_frame + i));
    bad |= _mm512_mask_cmpgt_epi64_mask(lanes, age, hi) |
           _mm512_mask_cmplt_epi64_mask(lanes, age, one);
    const __m512d yv = _mm512_maskz_loadu_pd(lanes, y + i);
    const __m512d p = predict
                          ? _mm512_add_pd(yv, _mm512_mul_pd(_mm512_maskz_loadu_pd(lanes, vy + i),
                                                            _mm512_cvtepi64_pd(age)))
                          : yv;
    _mm512_mask_storeu_pd(pred + i, lanes, p);
    // Each lane's predecessor: the lane below, lane 0's the previous group's lane 7.
    const __m512d prev =
        _mm512_permutex2var_pd(p, _mm512_setr_epi64(15, 0, 1, 2, 3, 4, 5, 6), before);
    down |= _mm512_mask_cmp_pd_mask(lanes, prev, p, _CMP_GT_OQ);
    before = p;
  }
  if (bad) return false;
  unsorted = down != 0;
  return true;
}

BLINKSPOT_TRACKS_AVX512 void move_tracks_avx512(std::size_t n, const double* ys, const double* pred,
                                                const TrackMotion& m, std::int64_t k, double gain,
                                                double shift_limit, double gate, std::int64_t never,
                                                std::uint8_t* flags) {
  const __m512i kv = _mm512_set1_epi64(k), one = _mm512_set1_epi64(1);
  const __m512i never_v = _mm512_set1_epi64(never);
  const __m512d gain_v = _mm512_set1_pd(gain), limit = _mm512_set1_pd(shift_limit);
  const __m512d gate_v = _mm512_set1_pd(gate);
  for (std::size_t i = 0; i < n; i += 8) {
    const std::size_t count = std::min<std::size_t>(8, n - i);
    const __mmask8 lanes = count == 8 ? 0xFF : static_cast<__mmask8>((1u << count) - 1);
    const __m512d uy = _mm512_maskz_loadu_pd(lanes, ys + i);
    const __m512i last = _mm512_maskz_loadu_epi64(lanes, m.last_frame + i);
    const __m512i prev = _mm512_maskz_loadu_epi64(lanes, m.prev_frame + i);
    const __m512d d = _mm512_abs_pd(_mm512_sub_pd(uy, _mm512_maskz_loadu_pd(lanes, pred + i)));
    const __mmask8 shifted = _mm512_mask_cmp_pd_mask(
        _mm512_mask_cmpneq_epi64_mask(lanes, prev, never_v), d, limit, _CMP_GT_OQ);
    const __m512i dt = _mm512_sub_epi64(kv, last);
    const __mmask8 unit = _mm512_mask_cmpeq_epi64_mask(lanes, dt, one);
    const __m512d diff = _mm512_sub_pd(uy, _mm512_maskz_loadu_pd(lanes, m.y + i));
    // (A division only where some dt != 1, in those lanes.)
    const __mmask8 other = static_cast<__mmask8>(lanes & ~unit);
    const __m512d step =
        other == 0 ? diff : _mm512_mask_div_pd(diff, other, diff, _mm512_cvtepi64_pd(dt));
    const __m512d v = _mm512_maskz_loadu_pd(lanes, m.vy + i);
    _mm512_mask_storeu_pd(m.vy + i, lanes,
                          _mm512_add_pd(v, _mm512_mul_pd(gain_v, _mm512_sub_pd(step, v))));
    _mm512_mask_storeu_pd(m.gate + i, lanes, gate_v);
    _mm512_mask_storeu_epi64(m.prev_frame + i, lanes, last);
    _mm512_mask_storeu_epi64(m.last_frame + i, lanes, kv);
    _mm512_mask_storeu_pd(m.y + i, lanes, uy);
    const std::uint64_t f =
        (kSpread.v[shifted & 0xF] | std::uint64_t{kSpread.v[shifted >> 4]} << 32) * kTrackShifted |
        (kSpread.v[other & 0xF] | std::uint64_t{kSpread.v[other >> 4]} << 32) * kTrackResumed;
    std::memcpy(flags + i, &f, count);
  }
}
#endif

}  // namespace

TrackPath track_batch_path() {
#if BLINKSPOT_TRACKS_AVX2
  static const TrackPath path =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") ? TrackPath::kAvx512
      : __builtin_cpu_supports("avx2")                                        ? TrackPath::kAvx2
                                                                              : TrackPath::kScalar;
  return path;
#else
  return TrackPath::kScalar;
#endif
}

bool predict_tracks_on(TrackPath path, std::size_t n, const std::int64_t* last_frame,
                       const double* y, const double* vy, std::int64_t k, int gap_max, bool predict,
                       double* pred, bool& unsorted) {
#if BLINKSPOT_TRACKS_AVX2
  path = std::min(path, track_batch_path());
  if (path == TrackPath::kAvx512)
    return predict_tracks_avx512(n, last_frame, y, vy, k, gap_max, predict, pred, unsorted);
  if (path == TrackPath::kAvx2)
    return predict_tracks_avx2(n, last_frame, y, vy, k, gap_max, predict, pred, unsorted);
#else
  (void)path;
#endif
  return predict_tracks_scalar(n, last_frame, y, vy, k, gap_max, predict, pred, unsorted);
}

void move_tracks_on(TrackPath path, std::size_t n, const double* ys, const double* pred,
                    const TrackMotion& m, std::int64_t k, double gain, double shift_limit,
                    double gate, std::int64_t never, std::uint8_t* flags) {
#if BLINKSPOT_TRACKS_AVX2
  path = std::min(path, track_batch_path());
  if (path == TrackPath::kAvx512) {
    move_tracks_avx512(n, ys, pred, m, k, gain, shift_limit, gate, never, flags);
    return;
  }
  if (path == TrackPath::kAvx2) {
    move_tracks_avx2(n, ys, pred, m, k, gain, shift_limit, gate, never, flags);
    return;
  }
#else
  (void)path;
#endif
  move_tracks_scalar(n, ys, pred, m, k, gain, shift_limit, gate, never, flags);
}

bool predict_tracks(std::size_t n, const std::int64_t* last_frame, const double* y,
                    const double* vy, std::int64_t k, int gap_max, bool predict, double* pred,
                    bool& unsorted) {
  return predict_tracks_on(TrackPath::kAvx512, n, last_frame, y, vy, k, gap_max, predict, pred,
                           unsorted);
}

void move_tracks(std::size_t n, const double* ys, const double* pred, const TrackMotion& m,
                 std::int64_t k, double gain, double shift_limit, double gate, std::int64_t never,
                 std::uint8_t* flags) {
  move_tracks_on(TrackPath::kAvx512, n, ys, pred, m, k, gain, shift_limit, gate, never, flags);
}

}  // namespace blinkspot::host
