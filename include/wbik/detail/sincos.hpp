#pragma once
// Sine and cosine of many angles at once, for forward kinematics: one call per step for every
// joint instead of one libm call per joint. Cody-Waite reduction by pi/2 in three parts, then
// the Taylor series of sin and cos on [-pi/4, pi/4] to degree 15 and 16 (truncation below
// 5e-17), two angles per SSE2 register where available. Within two units in the last place of
// std::sin / std::cos; angles beyond 1e5 rad and non-finite ones go to std::sin / std::cos.

#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace wbik {
namespace detail {

namespace sincos_constants {
// pi/2 = kPio2a + kPio2b + kPio2c; the first two have 33 significant bits, so that k * kPio2a
// and k * kPio2b are exact for |k| < 2^20.
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
constexpr double kPio2a = 0x1.921fb544p+0;
constexpr double kPio2b = 0x1.0b4611a6p-34;
constexpr double kPio2c = 0x1.3198a2e037073p-69;
constexpr double kLargest = 1e5;  // beyond: std::sin / std::cos
// Taylor coefficients (-1)^n / (2n+1)! and (-1)^n / (2n)!.
constexpr double kS3 = -1.0 / 6.0, kS5 = 1.0 / 120.0, kS7 = -1.0 / 5040.0, kS9 = 1.0 / 362880.0,
                 kS11 = -1.0 / 39916800.0, kS13 = 1.0 / 6227020800.0, kS15 = -1.0 / 1307674368000.0,
                 kS17 = 1.0 / 355687428096000.0;
constexpr double kC2 = -0.5, kC4 = 1.0 / 24.0, kC6 = -1.0 / 720.0, kC8 = 1.0 / 40320.0,
                 kC10 = -1.0 / 3628800.0, kC12 = 1.0 / 479001600.0, kC14 = -1.0 / 87178291200.0,
                 kC16 = 1.0 / 20922789888000.0;
}  // namespace sincos_constants

/// sin and cos of one angle, with exactly the operations of the vector path below.
inline void sinCosScalar(double x, double& s, double& c) {
  using namespace sincos_constants;
  if (!(std::abs(x) <= kLargest)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  const double kd = std::nearbyint(x * kTwoOverPi);
  const double r = ((x - kd * kPio2a) - kd * kPio2b) - kd * kPio2c;
  const double z = r * r;
  const double ps = kS3 + z * (kS5 + z * (kS7 + z * (kS9 + z * (kS11 + z * (kS13 + z * kS15)))));
  const double pc =
      kC2 + z * (kC4 + z * (kC6 + z * (kC8 + z * (kC10 + z * (kC12 + z * (kC14 + z * kC16))))));
  const double sr = r + r * (z * ps);
  const double cr = 1.0 + z * pc;
  const int quadrant = static_cast<int>(static_cast<std::int64_t>(kd) & 3);
  switch (quadrant) {
    case 0:
      s = sr, c = cr;
      break;
    case 1:
      s = cr, c = -sr;
      break;
    case 2:
      s = -sr, c = -cr;
      break;
    default:
      s = -cr, c = sr;
      break;
  }
}

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n.
inline void sinCos(const double* x, double* s, double* c, int n) {
  int i = 0;
#if defined(__SSE2__)
  using namespace sincos_constants;
  const __m128d largest = _mm_set1_pd(kLargest);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
  const __m128d sign_mask = _mm_castsi128_pd(_mm_set1_epi64x(INT64_MIN));
  const __m128i one = _mm_set1_epi32(1);
  for (; i + 2 <= n; i += 2) {
    const __m128d xv = _mm_loadu_pd(x + i);
    // Both in range (a NaN compares false): else the scalar path takes them.
    if (_mm_movemask_pd(_mm_cmple_pd(_mm_and_pd(xv, abs_mask), largest)) != 3) {
      sinCosScalar(x[i], s[i], c[i]);
      sinCosScalar(x[i + 1], s[i + 1], c[i + 1]);
      continue;
    }
    // Round to nearest, as std::nearbyint in the default rounding mode.
    const __m128i k32 = _mm_cvtpd_epi32(_mm_mul_pd(xv, _mm_set1_pd(kTwoOverPi)));
    const __m128d kd = _mm_cvtepi32_pd(k32);
    __m128d r = _mm_sub_pd(xv, _mm_mul_pd(kd, _mm_set1_pd(kPio2a)));
    r = _mm_sub_pd(r, _mm_mul_pd(kd, _mm_set1_pd(kPio2b)));
    r = _mm_sub_pd(r, _mm_mul_pd(kd, _mm_set1_pd(kPio2c)));
    const __m128d z = _mm_mul_pd(r, r);
    auto step = [&z](__m128d p, double coefficient) {
      return _mm_add_pd(_mm_set1_pd(coefficient), _mm_mul_pd(z, p));
    };
    __m128d ps = _mm_set1_pd(kS15);
    ps = step(ps, kS13), ps = step(ps, kS11), ps = step(ps, kS9);
    ps = step(ps, kS7), ps = step(ps, kS5), ps = step(ps, kS3);
    __m128d pc = _mm_set1_pd(kC16);
    pc = step(pc, kC14), pc = step(pc, kC12), pc = step(pc, kC10);
    pc = step(pc, kC8), pc = step(pc, kC6), pc = step(pc, kC4), pc = step(pc, kC2);
    const __m128d sr = _mm_add_pd(r, _mm_mul_pd(r, _mm_mul_pd(z, ps)));
    const __m128d cr = _mm_add_pd(_mm_set1_pd(1.0), _mm_mul_pd(z, pc));
    // The quadrant k mod 4 of each lane, widened to 64 bits: odd swaps sin and cos, bit 1 of k
    // (of k + 1) is the sign of sin (of cos).
    const __m128i k64 = _mm_shuffle_epi32(k32, _MM_SHUFFLE(1, 1, 0, 0));
    const __m128d swap = _mm_castsi128_pd(_mm_cmpeq_epi32(_mm_and_si128(k64, one), one));
    const __m128d sin_sign = _mm_and_pd(_mm_castsi128_pd(_mm_slli_epi64(k64, 62)), sign_mask);
    const __m128d cos_sign = _mm_and_pd(
        _mm_castsi128_pd(_mm_slli_epi64(_mm_add_epi64(k64, _mm_set1_epi64x(1)), 62)), sign_mask);
    const __m128d sv = _mm_or_pd(_mm_and_pd(swap, cr), _mm_andnot_pd(swap, sr));
    const __m128d cv = _mm_or_pd(_mm_and_pd(swap, sr), _mm_andnot_pd(swap, cr));
    _mm_storeu_pd(s + i, _mm_xor_pd(sv, sin_sign));
    _mm_storeu_pd(c + i, _mm_xor_pd(cv, cos_sign));
  }
#endif
  for (; i < n; ++i)
    sinCosScalar(x[i], s[i], c[i]);
}

}  // namespace detail
}  // namespace wbik
