#pragma once
// Finiteness of a vector without a branch per entry: x * 0 is 0 for a finite x and NaN for an
// infinite or NaN one, so the sum of the products is NaN exactly when an entry is not finite.
// Four partial sums keep the chain of dependent additions short.

#include <Eigen/Core>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace wbik {
namespace detail {

/// True when every one of the n entries of x is finite (true for n = 0).
inline bool allFinite(const double* x, Eigen::Index n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  Eigen::Index i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += x[i] * 0.0;
    s1 += x[i + 1] * 0.0;
    s2 += x[i + 2] * 0.0;
    s3 += x[i + 3] * 0.0;
  }
  for (; i < n; ++i)
    s0 += x[i] * 0.0;
  return (s0 + s1) + (s2 + s3) == 0.0;
}

/// True when q_i + dt qdot_i is finite for every i: the step from q along qdot is representable
/// (a NaN or infinite qdot_i makes it fail for a finite q_i and dt > 0).
inline bool allFiniteAfterStep(const double* q, const double* qdot, double dt, Eigen::Index n) {
  double s = 0.0;
  Eigen::Index i = 0;
#if defined(__SSE2__)
  // Two coordinates per register: x - x is 0 for a finite x and NaN otherwise.
  // Two pairs per iteration, to halve the loop control.
  const __m128d step = _mm_set1_pd(dt);
  __m128d sum0 = _mm_setzero_pd(), sum1 = _mm_setzero_pd();
  for (; i + 4 <= n; i += 4) {
    const __m128d a = _mm_add_pd(_mm_loadu_pd(q + i), _mm_mul_pd(step, _mm_loadu_pd(qdot + i)));
    const __m128d b =
        _mm_add_pd(_mm_loadu_pd(q + i + 2), _mm_mul_pd(step, _mm_loadu_pd(qdot + i + 2)));
    sum0 = _mm_add_pd(sum0, _mm_sub_pd(a, a));
    sum1 = _mm_add_pd(sum1, _mm_sub_pd(b, b));
  }
  if (i + 2 <= n) {
    const __m128d a = _mm_add_pd(_mm_loadu_pd(q + i), _mm_mul_pd(step, _mm_loadu_pd(qdot + i)));
    sum0 = _mm_add_pd(sum0, _mm_sub_pd(a, a));
    i += 2;
  }
  double lanes[2];
  _mm_storeu_pd(lanes, _mm_add_pd(sum0, sum1));
  s = lanes[0] + lanes[1];
#endif
  for (; i < n; ++i) {
    const double next = q[i] + dt * qdot[i];
    s += next - next;
  }
  return s == 0.0;
}

}  // namespace detail
}  // namespace wbik
