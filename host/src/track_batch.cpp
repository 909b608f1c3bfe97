#include "blinkspot/host/track_batch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define BLINKSPOT_TRACKS_AVX2 1
#endif

namespace blinkspot::host {
namespace {

constexpr std::size_t kLanes = TrackBlock::kLanes;

// An age the batches take: seen before frame k, within gap_max frames.
inline bool age_ok(std::int64_t age, int gap_max) { return age >= 1 && age <= gap_max; }

// Track i's prediction (the scalar definition) and its age test, on its block's lane.
inline double predict_one(const TrackBlock& b, std::size_t lane, std::int64_t k, bool predict) {
  return predict ? b.y[lane] + b.vy[lane] * static_cast<double>(k - b.last_frame[lane]) : b.y[lane];
}
inline bool age_ok_one(const TrackBlock& b, std::size_t lane, std::int64_t k, int gap_max) {
  return age_ok(k - b.last_frame[lane], gap_max);
}

bool predict_tracks_scalar(std::size_t n, const TrackBlock* blocks, std::int64_t k, int gap_max,
                           bool predict, double* pred, double* gate, bool& unsorted) {
  for (std::size_t i = 0; i < n; ++i)
    if (!age_ok_one(blocks[i / kLanes], i % kLanes, k, gap_max)) return false;
  bool u = false;
  double last = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const TrackBlock& b = blocks[i / kLanes];
    const double p = predict_one(b, i % kLanes, k, predict);
    u |= last > p;
    last = p;
    pred[i] = p;
    gate[i] = b.gate[i % kLanes];
  }
  unsorted = u;
  return true;
}

#if BLINKSPOT_TRACKS_AVX2
// Four lanes per AVX2 step: a block holds whole steps (aligned loads).
static_assert(kLanes % 4 == 0);

// The low 32 bits of four 64-bit lanes as doubles: exact for the ages the batches take.
__attribute__((target("avx2"))) inline __m256d small_to_double(__m256i v) {
  const __m256i low = _mm256_permutevar8x32_epi32(v, _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6));
  return _mm256_cvtepi32_pd(_mm256_castsi256_si128(low));
}

// Four tracks per step (half a block); the last n % 4 one at a time. This function enables AVX2
// but not FMA, so no product is fused with a sum: every lane rounds as the scalar code.
__attribute__((target("avx2"))) bool predict_tracks_avx2(std::size_t n, const TrackBlock* blocks,
                                                         std::int64_t k, int gap_max, bool predict,
                                                         double* pred, double* gate,
                                                         bool& unsorted) {
  const __m256i kv = _mm256_set1_epi64x(k);
  const __m256i hi = _mm256_set1_epi64x(gap_max), one = _mm256_set1_epi64x(1);
  __m256i bad = _mm256_setzero_si256();
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const TrackBlock& b = blocks[i / kLanes];
    const std::size_t lane = i % kLanes;
    const __m256i age = _mm256_sub_epi64(
        kv, _mm256_load_si256(reinterpret_cast<const __m256i*>(b.last_frame + lane)));
    bad = _mm256_or_si256(
        bad, _mm256_or_si256(_mm256_cmpgt_epi64(age, hi), _mm256_cmpgt_epi64(one, age)));
    const __m256d yv = _mm256_load_pd(b.y + lane);
    const __m256d p =
        predict
            ? _mm256_add_pd(yv, _mm256_mul_pd(_mm256_load_pd(b.vy + lane), small_to_double(age)))
            : yv;
    _mm256_storeu_pd(pred + i, p);
    _mm256_storeu_pd(gate + i, _mm256_load_pd(b.gate + lane));
  }
  if (!_mm256_testz_si256(bad, bad)) return false;
  for (std::size_t j = i; j < n; ++j)
    if (!age_ok_one(blocks[j / kLanes], j % kLanes, k, gap_max)) return false;
  for (; i < n; ++i) {
    const TrackBlock& b = blocks[i / kLanes];
    pred[i] = predict_one(b, i % kLanes, k, predict);
    gate[i] = b.gate[i % kLanes];
  }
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

// AVX-512F has fused multiply-adds of its own (without the FMA extension): contraction off, so
// that every lane rounds as the scalar code.
#define BLINKSPOT_TRACKS_AVX512 \
  __attribute__((target("avx512f,avx512dq"), optimize("fp-contract=off")))

// One block per step (a block's field is one vector), the last partial one with masked loads
// and stores.
static_assert(kLanes == 8);
BLINKSPOT_TRACKS_AVX512 bool predict_tracks_avx512(std::size_t n, const TrackBlock* blocks,
                                                   std::int64_t k, int gap_max, bool predict,
                                                   double* pred, double* gate, bool& unsorted) {
  const __m512i kv = _mm512_set1_epi64(k);
  const __m512i hi = _mm512_set1_epi64(gap_max), one = _mm512_set1_epi64(1);
  const __m512d inf = _mm512_set1_pd(-std::numeric_limits<double>::infinity());
  __mmask8 bad = 0, down = 0;
  // The previous group's last prediction in lane 7 (-inf before the first: no comparison).
  __m512d before = inf;
  for (std::size_t i = 0; i < n; i += kLanes) {
    const TrackBlock& b = blocks[i / kLanes];
    const __mmask8 lanes = n - i >= kLanes ? 0xFF : static_cast<__mmask8>((1u << (n - i)) - 1);
    const __m512i age = _mm512_sub_epi64(kv, _mm512_maskz_load_epi64(lanes, b.last_frame));
    bad |= _mm512_mask_cmpgt_epi64_mask(lanes, age, hi) |
           _mm512_mask_cmplt_epi64_mask(lanes, age, one);
    const __m512d yv = _mm512_maskz_load_pd(lanes, b.y);
    const __m512d p = predict ? _mm512_add_pd(yv, _mm512_mul_pd(_mm512_maskz_load_pd(lanes, b.vy),
                                                                _mm512_cvtepi64_pd(age)))
                              : yv;
    _mm512_mask_storeu_pd(pred + i, lanes, p);
    _mm512_mask_storeu_pd(gate + i, lanes, _mm512_maskz_load_pd(lanes, b.gate));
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

bool predict_tracks_on(TrackPath path, std::size_t n, const TrackBlock* blocks, std::int64_t k,
                       int gap_max, bool predict, double* pred, double* gate, bool& unsorted) {
#if BLINKSPOT_TRACKS_AVX2
  path = std::min(path, track_batch_path());
  if (path == TrackPath::kAvx512)
    return predict_tracks_avx512(n, blocks, k, gap_max, predict, pred, gate, unsorted);
  if (path == TrackPath::kAvx2)
    return predict_tracks_avx2(n, blocks, k, gap_max, predict, pred, gate, unsorted);
#else
  (void)path;
#endif
  return predict_tracks_scalar(n, blocks, k, gap_max, predict, pred, gate, unsorted);
}

namespace {

using PredictTracks = bool (*)(std::size_t, const TrackBlock*, std::int64_t, int, bool, double*,
                               double*, bool&);
// The widest path's function, chosen once at load time: predict_tracks() runs once per column
// and frame, and the choice through predict_tracks_on() (its guard variable, the comparisons
// and the arguments passed on) took 35 instructions a call, 0.4 % of a 16 x 16 frame's
// (callgrind).
const PredictTracks kPredictTracks = [] {
#if BLINKSPOT_TRACKS_AVX2
  // (A static initializer may run before the CPU detection's own: track_batch_path() asks it.)
  __builtin_cpu_init();
  switch (track_batch_path()) {
    case TrackPath::kAvx512:
      return &predict_tracks_avx512;
    case TrackPath::kAvx2:
      return &predict_tracks_avx2;
    case TrackPath::kScalar:
      break;
  }
#endif
  return &predict_tracks_scalar;
}();

}  // namespace

bool predict_tracks(std::size_t n, const TrackBlock* blocks, std::int64_t k, int gap_max,
                    bool predict, double* pred, double* gate, bool& unsorted) {
  return kPredictTracks(n, blocks, k, gap_max, predict, pred, gate, unsorted);
}

}  // namespace blinkspot::host
