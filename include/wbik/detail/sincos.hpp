#pragma once
// Sine and cosine of many angles at once, for forward kinematics: one call per step for every
// joint instead of one libm call per joint. Cody-Waite reduction by pi/2 in three parts, then
// the Taylor series of sin and cos on [-pi/4, pi/4] to degree 15 and 16 (truncation below
// 5e-17), two angles per SSE2 register where available. Within two units in the last place of
// std::sin / std::cos; angles beyond 1e5 rad and non-finite ones go to std::sin / std::cos.

#include <cmath>
#include <cstdint>

#include "wbik/detail/compiler.hpp"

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
                 kS11 = -1.0 / 39916800.0, kS13 = 1.0 / 6227020800.0, kS15 = -1.0 / 1307674368000.0;
constexpr double kC2 = -0.5, kC4 = 1.0 / 24.0, kC6 = -1.0 / 720.0, kC8 = 1.0 / 40320.0,
                 kC10 = -1.0 / 3628800.0, kC12 = 1.0 / 479001600.0, kC14 = -1.0 / 87178291200.0,
                 kC16 = 1.0 / 20922789888000.0;
}  // namespace sincos_constants

/// The series at z = r^2, |r| <= pi/4: sin r = r + r z ps and cos r = 1 + z pc. Estrin's scheme:
/// pairs of terms first, then z^2 and z^4, as the vector path does.
inline void reducedSeries(double z, double& ps, double& pc) {
  using namespace sincos_constants;
  const double z2 = z * z, z4 = z2 * z2;
  ps = ((kS3 + z * kS5) + z2 * (kS7 + z * kS9)) + z4 * ((kS11 + z * kS13) + z2 * kS15);
  pc = ((kC2 + z * kC4) + z2 * (kC6 + z * kC8)) + z4 * ((kC10 + z * kC12) + z2 * (kC14 + z * kC16));
}

/// cos r and sin(r) / r from z = r^2 <= (pi/4)^2 alone: no square root and no reduction, for
/// turning by the length of a vector known only through its squared length.
inline void cosAndSinc(double z, double& cosine, double& sinc) {
  double ps = 0.0, pc = 0.0;
  reducedSeries(z, ps, pc);
  cosine = 1.0 + z * pc;
  sinc = 1.0 + z * ps;
}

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
  double ps = 0.0, pc = 0.0;
  reducedSeries(z, ps, pc);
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

#if defined(__SSE2__)
namespace sincos_constants {
// The constants of the vector path, each twice: an aligned pair is an operand of mulpd / addpd
// straight from memory, where _mm_set1_pd would cost a load and a shuffle per use.
alignas(16) inline constexpr double kPairs[][2] = {{kTwoOverPi, kTwoOverPi},
                                                   {kPio2a, kPio2a},
                                                   {kPio2b, kPio2b},
                                                   {kPio2c, kPio2c},
                                                   {kS15, kS15},
                                                   {kS13, kS13},
                                                   {kS11, kS11},
                                                   {kS9, kS9},
                                                   {kS7, kS7},
                                                   {kS5, kS5},
                                                   {kS3, kS3},
                                                   {kC16, kC16},
                                                   {kC14, kC14},
                                                   {kC12, kC12},
                                                   {kC10, kC10},
                                                   {kC8, kC8},
                                                   {kC6, kC6},
                                                   {kC4, kC4},
                                                   {kC2, kC2},
                                                   {1.0, 1.0}};
enum PairIndex : int {
  kTwoOverPiPair,
  kPio2aPair,
  kPio2bPair,
  kPio2cPair,
  kS15Pair,
  kS13Pair,
  kS11Pair,
  kS9Pair,
  kS7Pair,
  kS5Pair,
  kS3Pair,
  kC16Pair,
  kC14Pair,
  kC12Pair,
  kC10Pair,
  kC8Pair,
  kC6Pair,
  kC4Pair,
  kC2Pair,
  kOnePair
};
}  // namespace sincos_constants
#endif

/// Angles at consecutive positions: entry i is x[i].
struct ConsecutiveAngles {
  int operator[](int i) const { return i; }
};

#if defined(__SSE2__)
/// sin and cos of the two lanes of x, both within kLargest. `table` is kPairs, passed in so that
/// the compiler reads the constants as memory operands: from a known constant it would rebuild
/// each pair with a load and a shuffle per use (GCC 12), and the loop is bound by its
/// instruction count.
WBIK_ALWAYS_INLINE void sinCosPair(__m128d x, const double (*table)[2], __m128d& sin_out,
                                   __m128d& cos_out) {
  using namespace sincos_constants;
  const auto pair = [table](int k) { return _mm_load_pd(table[k]); };
  const __m128d sign_mask = _mm_castsi128_pd(_mm_set1_epi64x(INT64_MIN));
  const __m128i one = _mm_set1_epi32(1);
  // Round to nearest, as std::nearbyint in the default rounding mode.
  const __m128i k32 = _mm_cvtpd_epi32(_mm_mul_pd(x, pair(kTwoOverPiPair)));
  const __m128d kd = _mm_cvtepi32_pd(k32);
  __m128d r = _mm_sub_pd(x, _mm_mul_pd(kd, pair(kPio2aPair)));
  r = _mm_sub_pd(r, _mm_mul_pd(kd, pair(kPio2bPair)));
  r = _mm_sub_pd(r, _mm_mul_pd(kd, pair(kPio2cPair)));
  const __m128d z = _mm_mul_pd(r, r);
  // Estrin's scheme, as the scalar path: the chain of dependent operations is half as long as
  // Horner's, and it is the chain that bounds how many angles are in flight at once.
  const __m128d z2 = _mm_mul_pd(z, z), z4 = _mm_mul_pd(z2, z2);
  const auto linear = [&z, &pair](int k0, int k1) {  // c_k0 + z c_k1
    return _mm_add_pd(pair(k0), _mm_mul_pd(z, pair(k1)));
  };
  const auto combine = [](__m128d low, __m128d w, __m128d high) {  // low + w high
    return _mm_add_pd(low, _mm_mul_pd(w, high));
  };
  const __m128d ps = combine(combine(linear(kS3Pair, kS5Pair), z2, linear(kS7Pair, kS9Pair)), z4,
                             combine(linear(kS11Pair, kS13Pair), z2, pair(kS15Pair)));
  const __m128d pc = combine(combine(linear(kC2Pair, kC4Pair), z2, linear(kC6Pair, kC8Pair)), z4,
                             combine(linear(kC10Pair, kC12Pair), z2, linear(kC14Pair, kC16Pair)));
  const __m128d sr = _mm_add_pd(r, _mm_mul_pd(r, _mm_mul_pd(z, ps)));
  const __m128d cr = _mm_add_pd(pair(kOnePair), _mm_mul_pd(z, pc));
  // The quadrant k mod 4 of each lane, widened to 64 bits: odd swaps sin and cos, bit 1 of k
  // (of k + 1) is the sign of sin (of cos).
  const __m128i k64 = _mm_shuffle_epi32(k32, _MM_SHUFFLE(1, 1, 0, 0));
  const __m128d swap = _mm_castsi128_pd(_mm_cmpeq_epi32(_mm_and_si128(k64, one), one));
  const __m128d sin_sign = _mm_and_pd(_mm_castsi128_pd(_mm_slli_epi64(k64, 62)), sign_mask);
  const __m128d cos_sign = _mm_and_pd(
      _mm_castsi128_pd(_mm_slli_epi64(_mm_add_epi64(k64, _mm_set1_epi64x(1)), 62)), sign_mask);
  sin_out = _mm_xor_pd(_mm_or_pd(_mm_and_pd(swap, cr), _mm_andnot_pd(swap, sr)), sin_sign);
  cos_out = _mm_xor_pd(_mm_or_pd(_mm_and_pd(swap, sr), _mm_andnot_pd(swap, cr)), cos_sign);
}
#endif

/// s[a] = sin(x[a]), c[a] = cos(x[a]) for a = index[i], i < n: only the angles asked for (the
/// revolute joints forward kinematics moves), at any positions.
template <typename Index>
inline void sinCosAt(const Index& index, int n, const double* x, double* s, double* c) {
  int i = 0;
#if defined(__SSE2__)
  const double(*table)[2] = sincos_constants::kPairs;
#if defined(__GNUC__) || defined(__clang__)
  asm("" : "+r"(table));  // see sinCosPair
#endif
  const __m128d largest = _mm_set1_pd(sincos_constants::kLargest);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
  const auto load = [&](int k) {
    return _mm_loadh_pd(_mm_load_sd(x + index[k]), x + index[k + 1]);
  };
  const auto in_range = [&](__m128d v) { return _mm_cmple_pd(_mm_and_pd(v, abs_mask), largest); };
  const auto store = [&](int k, __m128d sv, __m128d cv) {
    _mm_store_sd(s + index[k], sv);
    _mm_storeh_pd(s + index[k + 1], sv);
    _mm_store_sd(c + index[k], cv);
    _mm_storeh_pd(c + index[k + 1], cv);
  };
  // Two pairs at a time, so that two independent chains are interleaved in the instruction
  // stream; a pair with a lane out of range (a NaN compares false) goes to the scalar path.
  for (; i + 4 <= n; i += 4) {
    const __m128d x0 = load(i), x1 = load(i + 2);
    if (_mm_movemask_pd(_mm_and_pd(in_range(x0), in_range(x1))) != 3) break;
    __m128d s0, c0, s1, c1;
    sinCosPair(x0, table, s0, c0);
    sinCosPair(x1, table, s1, c1);
    store(i, s0, c0);
    store(i + 2, s1, c1);
  }
  for (; i + 2 <= n; i += 2) {
    const __m128d x0 = load(i);
    if (_mm_movemask_pd(in_range(x0)) != 3) {
      sinCosScalar(x[index[i]], s[index[i]], c[index[i]]);
      sinCosScalar(x[index[i + 1]], s[index[i + 1]], c[index[i + 1]]);
      continue;
    }
    __m128d s0, c0;
    sinCosPair(x0, table, s0, c0);
    store(i, s0, c0);
  }
  if (i < n) {
    // An odd last angle fills both lanes; only the low one is stored.
    const int a = index[i];
    const __m128d x0 = _mm_load1_pd(x + a);
    if (_mm_movemask_pd(in_range(x0)) != 3) {
      sinCosScalar(x[a], s[a], c[a]);
    } else {
      __m128d s0, c0;
      sinCosPair(x0, table, s0, c0);
      _mm_store_sd(s + a, s0);
      _mm_store_sd(c + a, c0);
    }
  }
#else
  for (; i < n; ++i)
    sinCosScalar(x[index[i]], s[index[i]], c[index[i]]);
#endif
}

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n.
inline void sinCos(const double* x, double* s, double* c, int n) {
  sinCosAt(ConsecutiveAngles{}, n, x, s, c);
}

}  // namespace detail
}  // namespace wbik
