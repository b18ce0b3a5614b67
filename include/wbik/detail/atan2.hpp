#pragma once
// atan2 for the solver's hot path, branch-free but for zeros, infinities and NaNs (std::atan2).
// With t = min / max of |x|, |y| and c = k/8 the nearest eighth, atan(t) = atan(c) + atan(u),
// u = (t - c) / (1 + t c), |u| <= 1/16, by the Taylor series to degree 13 (truncation below
// 2^-59 |u|); the rounding error of u is added back, as atan(u) nearly cancels atan(c) near
// t = 1/16. One table entry in two parts then adds the octant and the quadrant. Within 1.5 ulp of
// the exact angle (the rounding of t and of the sum); at most 1 ulp from std::atan2 in the tests.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace wbik {
namespace detail {

namespace atan2_constants {
// kAtanHi[k][q] + kAtanLo[k][q], the first correctly rounded and the second its rounded
// remainder (so that the table adds no error of its own), is the angle for t = k/8 in the case q,
// bit 0 of which says |y| > |x| and bit 1 that x is negative: atan(k/8), pi/2 - atan(k/8),
// pi - atan(k/8) and pi/2 + atan(k/8).
constexpr double kAtanHi[9][4] = {
    {0.0, 0x1.921fb54442d18p+0, 0x1.921fb54442d18p+1, 0x1.921fb54442d18p+0},
    {0x1.fd5ba9aac2f6ep-4, 0x1.7249faa996a21p+0, 0x1.8234d7f6ecb9dp+1, 0x1.b1f56fdeef00fp+0},
    {0x1.f5b75f92c80ddp-3, 0x1.5368c951e9cfdp+0, 0x1.72c43f4b1650ap+1, 0x1.d0d6a1369bd34p+0},
    {0x1.6f61941e4def1p-2, 0x1.3647503caf55cp+0, 0x1.643382c07913ap+1, 0x1.edf81a4bd64d4p+0},
    {0x1.dac670561bb4fp-2, 0x1.1b6e192ebbe44p+0, 0x1.56c6e7397f5aep+1, 0x1.0468a8ace4df6p+1},
    {0x1.1e00babdefeb4p-1, 0x1.031f57e54adbep+0, 0x1.4a9f8694c6d6bp+1, 0x1.109009519d639p+1},
    {0x1.4978fa3269ee1p-1, 0x1.dac670561bb4fp-1, 0x1.3fc176b7a8560p+1, 0x1.1b6e192ebbe44p+1},
    {0x1.700a7c5784634p-1, 0x1.b434ee31013fdp-1, 0x1.361d162e61b8bp+1, 0x1.251279b802819p+1},
    {0x1.921fb54442d18p-1, 0x1.921fb54442d18p-1, 0x1.2d97c7f3321d2p+1, 0x1.2d97c7f3321d2p+1},
};
constexpr double kAtanLo[9][4] = {
    {0.0, 0x1.1a62633145c07p-54, 0x1.1a62633145c07p-53, 0x1.1a62633145c07p-54},
    {-0x1.cd37686760c17p-59, 0x1.a8cc1e7480c68p-54, -0x1.3cd17e5a39792p-54, 0x1.17f14fdc1574cp-55},
    {0x1.8ab6e3cf7afbdp-57, -0x1.96f47948a99f1p-54, 0x1.c1b6f4f44e10bp-53, -0x1.a23602a65700cp-57},
    {-0x1.c63aae6f6e918p-56, 0x1.17e21d9a42c9ap-55, 0x1.a65371fe67254p-54, 0x1.a8d3b7956a1c1p-54},
    {0x1.a2b7f222f65e2p-56, 0x1.b1b466a88828ep-54, 0x1.660b64ece6f4bp-53, 0x1.0620bf7406affp-55},
    {-0x1.928df287a668fp-58, 0x1.338b4259c0270p-54, 0x1.26f6d2c582f3bp-53, 0x1.01398408cb59ep-54},
    {0x1.2419a87f2a458p-56, 0x1.a2b7f222f65e2p-55, -0x1.441a3bd3f1083p-58, 0x1.b1b466a88828ep-53},
    {-0x1.8c34d25aadef6p-56, -0x1.0520d0701d877p-55, 0x1.4be8fd7c9b7e6p-53, 0x1.6eaa5d3534893p-55},
    {0x1.1a62633145c07p-55, 0x1.1a62633145c07p-55, 0x1.a79394c9e8a0ap-54, 0x1.a79394c9e8a0ap-54},
};
// The sign with which atan(t) - atan(k/8) enters the angle in each case q.
constexpr double kSign[4] = {1.0, -1.0, -1.0, 1.0};
// 1.5 * 2^52: x + kRound - kRound is x rounded to an integer, for 0 <= x < 2^51.
constexpr double kRound = 0x1.8p52;
// Taylor coefficients (-1)^n / (2n+1) of atan.
constexpr double kA3 = -1.0 / 3.0, kA5 = 1.0 / 5.0, kA7 = -1.0 / 7.0, kA9 = 1.0 / 9.0,
                 kA11 = -1.0 / 11.0, kA13 = 1.0 / 13.0;
// The bits of +inf: a non-negative double is finite and non-zero iff its bits minus one are below
// these minus one.
constexpr std::uint64_t kInfinityBits = 0x7ff0000000000000;
}  // namespace atan2_constants

/// The angle of (x, y) in [-pi, pi], as std::atan2 (the same for zeros, infinities and NaNs).
inline double atan2(double y, double x) {
  using namespace atan2_constants;
  const double ax = std::abs(x), ay = std::abs(y);
  // The sum is zero when both are, infinite or NaN when either is not finite (or the sum
  // overflows): one compare on its bits.
  const double sum = ax + ay;
  std::uint64_t sum_bits = 0;
  std::memcpy(&sum_bits, &sum, sizeof sum);
  if (sum_bits - 1 >= kInfinityBits - 1) return std::atan2(y, x);

  const double larger = std::max(ax, ay), smaller = std::min(ax, ay);
  // The case in the tables: bit 0 for |y| > |x|, bit 1 for the sign of x (x = -0 with y != 0
  // gives pi/2 in both cases).
  const std::int64_t q = std::int64_t{ay > ax} + 2 * std::int64_t{std::signbit(x)};
  const double t = smaller / larger;  // in [0, 1]
  // k = the nearest integer to 8t (ties to even), by adding and taking away 1.5 * 2^52: cheaper in
  // the chain of dependent operations than a conversion to an integer and back. 8t is exact, so
  // that t lies in [c - 1/16, c + 1/16], within a factor 2 of c for k >= 1, and t - c is exact.
  // The integer k only indexes the tables (t <= 1: the clamp only guards them).
  const double kd = (8.0 * t + kRound) - kRound;
  const double c = 0.125 * kd;
  const std::int64_t k = std::min<std::int64_t>(static_cast<std::int64_t>(kd), 8);
  const double n = kSign[q] * (t - c);
  const double tc = t * c;
  const double inv = 1.0 / (1.0 + tc);
  const double u = n * inv;
  // What u misses of n / (1 + tc), from the remainder n - u (1 + tc): n - u is exact (u is within
  // a factor 2 of n), only u tc rounds, and 1 / (1 + tc) needs few correct bits here.
  const double u_low = ((n - u) - u * tc) * inv;
  const double z = u * u;
  // Estrin's scheme: pairs of terms, then z^2 and z^4, half the dependent chain of Horner's.
  const double z2 = z * z;
  const double series =
      (u * z) * ((kA3 + z * kA5) + z2 * ((kA7 + z * kA9) + z2 * (kA11 + z * kA13)));
  // base + u in two parts: the rounded sum and its exact error (|base| >= atan(1/8) > |u|, or
  // base = 0).
  const double base = kAtanHi[k][q];
  const double head = base + u;
  const double head_error = (base - head) + u;
  const double angle = head + (((head_error + kAtanLo[k][q]) + u_low) + series);
  return std::copysign(angle, y);
}

}  // namespace detail
}  // namespace wbik
