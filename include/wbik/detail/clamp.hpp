#pragma once
// The last two loops of a solver step, the velocity limit and the integration into the position
// limits, two coordinates per SSE2 register where available. Each gives the result of its
// one-coordinate-at-a-time loop bit for bit: maxpd / minpd with the operands in the order below
// select exactly as std::max / std::min do, for signed zeros and NaNs too.

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace wbik {
namespace detail {

/// max(0, max_i |a_i - b_i| * scale_i) as std::max over i would give it (a NaN term is skipped).
inline double largestScaledDifference(const double* a, const double* b, const double* scale,
                                      int n) {
  double largest = 0.0;
  int i = 0;
#if defined(__SSE2__)
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
  __m128d pair = _mm_setzero_pd();
  for (; i + 2 <= n; i += 2) {
    const __m128d d = _mm_and_pd(_mm_sub_pd(_mm_loadu_pd(a + i), _mm_loadu_pd(b + i)), abs_mask);
    // (pair < v) ? v : pair, as std::max(pair, v).
    pair = _mm_max_pd(_mm_mul_pd(d, _mm_loadu_pd(scale + i)), pair);
  }
  double lanes[2];
  _mm_storeu_pd(lanes, pair);
  largest = std::max(lanes[0], lanes[1]);
#endif
  for (; i < n; ++i)
    largest = std::max(largest, std::abs(a[i] - b[i]) * scale[i]);
  return largest;
}

/// q_i <- min(max(q_i + dt qdot_i, lower_i), upper_i); true when that differs from the
/// unclamped value for some i (a NaN counts as different).
inline bool integrateClamped(double* q, const double* qdot, double dt, const double* lower,
                             const double* upper, int n) {
  bool clamped = false;
  int i = 0;
#if defined(__SSE2__)
  const __m128d step = _mm_set1_pd(dt);
  __m128d differs = _mm_setzero_pd();
  for (; i + 2 <= n; i += 2) {
    const __m128d free = _mm_add_pd(_mm_loadu_pd(q + i), _mm_mul_pd(step, _mm_loadu_pd(qdot + i)));
    // (lower < free) ? ... : as std::max(free, lower), then std::min(that, upper).
    const __m128d held =
        _mm_min_pd(_mm_loadu_pd(upper + i), _mm_max_pd(_mm_loadu_pd(lower + i), free));
    differs = _mm_or_pd(differs, _mm_cmpneq_pd(held, free));
    _mm_storeu_pd(q + i, held);
  }
  clamped = _mm_movemask_pd(differs) != 0;
#endif
  for (; i < n; ++i) {
    const double free = q[i] + dt * qdot[i];
    const double held = std::min(std::max(free, lower[i]), upper[i]);
    clamped |= held != free;
    q[i] = held;
  }
  return clamped;
}

}  // namespace detail
}  // namespace wbik
