#include "blinkspot/host/column_match.hpp"

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace blinkspot::host {

bool spots_continue_in_place(const double* ys, std::size_t ns, const double* cand_y,
                             const double* gate, std::size_t nt) {
  if (ns == 0 || ns > nt) return false;
  std::size_t i = 0;
#if defined(__SSE2__)
  // Two spots per step (|x| as x without its sign bit, as std::fabs; the comparisons are
  // ordered, false with a NaN, as the scalar ones).
  const __m128d sign = _mm_set1_pd(-0.0);
  __m128d all = _mm_castsi128_pd(_mm_set1_epi32(-1));
  for (; i + 2 <= ns; i += 2) {
    const __m128d y = _mm_loadu_pd(ys + i);
    const __m128d d = _mm_andnot_pd(sign, _mm_sub_pd(_mm_loadu_pd(cand_y + i), y));
    const __m128d before = _mm_andnot_pd(sign, _mm_sub_pd(_mm_loadu_pd(cand_y + i - 1), y));
    const __m128d after = _mm_andnot_pd(sign, _mm_sub_pd(_mm_loadu_pd(cand_y + i + 1), y));
    const __m128d ok = _mm_and_pd(_mm_cmplt_pd(d, _mm_loadu_pd(gate + i)),
                                  _mm_and_pd(_mm_cmple_pd(d, before), _mm_cmpgt_pd(after, d)));
    all = _mm_and_pd(all, ok);
  }
  if (_mm_movemask_pd(all) != 3) return false;
#endif
  for (; i < ns; ++i) {
    const double y = ys[i];
    const double d = std::fabs(cand_y[i] - y);
    if (!(d < gate[i]) || !(d <= std::fabs(cand_y[i - 1] - y)) ||
        !(std::fabs(cand_y[i + 1] - y) > d))
      return false;
  }
  return true;
}

}  // namespace blinkspot::host
