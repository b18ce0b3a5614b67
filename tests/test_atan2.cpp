// detail::atan2 against std::atan2: random angles on the unit circle and at magnitudes from 1e-300
// to 1e300 in all four quadrants, the boundaries between table entries, t exactly k/8, the
// diagonals, t just above powers of two, angles next to the axes (down to underflow), the special
// values bit for bit and the symmetry in y. The worst seen is 1 ulp, on the random pairs as on the
// others (the bound is 2).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "wbik/detail/atan2.hpp"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Distance in units of the last place of `expected` (at least the spacing of the subnormals).
double ulps(double value, double expected) {
  const double spacing = std::nextafter(std::abs(expected), kInf) - std::abs(expected);
  return std::abs(value - expected) / std::max(spacing, std::numeric_limits<double>::denorm_min());
}

bool sameBits(double a, double b) {
  std::uint64_t a_bits = 0, b_bits = 0;
  std::memcpy(&a_bits, &a, sizeof a);
  std::memcpy(&b_bits, &b, sizeof b);
  return a_bits == b_bits;
}

/// The largest distance to std::atan2 over the pairs checked, and where it is.
class Worst {
 public:
  void check(double y, double x) {
    ++count_;
    if (std::isnan(ulps_)) return;  // the first NaN stays
    const double error = ulps(wbik::detail::atan2(y, x), std::atan2(y, x));
    if (!(error <= ulps_) || count_ == 1) ulps_ = error, y_ = y, x_ = x;
  }
  /// (+-y, +-x) and (+-x, +-y): the pair in all four quadrants, on both sides of the diagonals.
  void checkEverywhere(double y, double x) {
    for (double sy : {1.0, -1.0})
      for (double sx : {1.0, -1.0}) {
        check(sy * y, sx * x);
        check(sy * x, sx * y);
      }
  }
  double worstUlps() const { return ulps_; }
  std::string where() const {
    std::ostringstream out;
    out << std::setprecision(17) << ulps_ << " ulp at y = " << y_ << ", x = " << x_ << " ("
        << std::hexfloat << y_ << ", " << x_ << ") over " << std::defaultfloat << count_
        << " pairs";
    return out.str();
  }

 private:
  double ulps_ = 0.0, y_ = 0.0, x_ = 0.0;
  long count_ = 0;
};

TEST(Atan2, RandomPairsWithinTwoUlps) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> angle(-3.14159265358979323846, 3.14159265358979323846);
  std::uniform_real_distribution<double> log_magnitude(std::log(1e-300), std::log(1e300));
  std::bernoulli_distribution negative(0.5);
  Worst circle, scaled, independent;
  for (int i = 0; i < 1000000; ++i) {
    const double a = angle(rng);
    circle.check(std::sin(a), std::cos(a));
  }
  // The same angles at any scale, and |y|, |x| drawn apart: ratios down to 1e-600 and up to 1e600.
  for (int i = 0; i < 500000; ++i) {
    const double a = angle(rng), r = std::exp(log_magnitude(rng));
    scaled.check(r * std::sin(a), r * std::cos(a));
    const double y = std::exp(log_magnitude(rng)), x = std::exp(log_magnitude(rng));
    independent.check(negative(rng) ? -y : y, negative(rng) ? -x : x);
  }
  EXPECT_LE(circle.worstUlps(), 2.0) << circle.where();
  EXPECT_LE(scaled.worstUlps(), 2.0) << scaled.where();
  EXPECT_LE(independent.worstUlps(), 2.0) << independent.where();
}

TEST(Atan2, EdgesOfTheReductionWithinTwoUlps) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  std::uniform_int_distribution<int> exponent(-60, 60);
  std::uniform_int_distribution<std::int64_t> integer(1, std::int64_t{1} << 40);
  Worst boundaries, nodes, diagonals, powers, axes;
  for (int i = 0; i < 2000; ++i) {
    const double x = std::ldexp(mantissa(rng), exponent(rng));
    // t = (k + 1/2) / 8, where the nearest eighth changes, and a few ulp of y either side.
    for (int k = 0; k < 8; ++k) {
      double y = (2 * k + 1) / 16.0 * x, below = y;
      for (int step = 0; step <= 4; ++step) {
        boundaries.checkEverywhere(y, x);
        boundaries.checkEverywhere(below, x);
        y = std::nextafter(y, kInf);
        below = std::nextafter(below, 0.0);
      }
    }
    // y = x and a few ulp either side.
    double above = x, below = x;
    for (int step = 0; step <= 4; ++step) {
      diagonals.checkEverywhere(above, x);
      diagonals.checkEverywhere(below, x);
      above = std::nextafter(above, kInf);
      below = std::nextafter(below, 0.0);
    }
    // t exactly k/8: m has at most 41 bits, so that k m is exact.
    const double m = std::ldexp(static_cast<double>(integer(rng)), exponent(rng));
    for (int k = 0; k <= 8; ++k)
      nodes.checkEverywhere(static_cast<double>(k) * m, 8.0 * m);
  }
  // t just above 2^-e, where atan(t) is just below: the rounding of t costs most there.
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  for (int e = 1; e <= 30; ++e)
    for (int i = 0; i < 2000; ++i) {
      const double x = std::ldexp(mantissa(rng), exponent(rng));
      powers.checkEverywhere(std::ldexp(1.0 + fraction(rng) * std::ldexp(0.5, -2 * e), -e) * x, x);
    }
  // One coordinate 2^-e of the other, from a half down to where the angle underflows.
  for (int e = 1; e <= 1100; ++e)
    for (int i = 0; i < 20; ++i) {
      const double x = std::ldexp(mantissa(rng), exponent(rng));
      axes.checkEverywhere(std::ldexp(mantissa(rng), -e) * x, x);
    }
  EXPECT_LE(boundaries.worstUlps(), 2.0) << boundaries.where();
  EXPECT_LE(nodes.worstUlps(), 2.0) << nodes.where();
  EXPECT_LE(diagonals.worstUlps(), 2.0) << diagonals.where();
  EXPECT_LE(powers.worstUlps(), 2.0) << powers.where();
  EXPECT_LE(axes.worstUlps(), 2.0) << axes.where();
}

TEST(Atan2, SpecialValuesAsStdBitForBit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values = {0.0, -0.0, kInf, -kInf, nan, -nan};
  for (double v : {1.0, 0.75, 3e-310, 1e300, std::numeric_limits<double>::max()})
    values.insert(values.end(), {v, -v});
  auto special = [](double v) { return v == 0.0 || !std::isfinite(v); };
  // Every pair with at least one zero, infinity or NaN in it.
  for (double y : values)
    for (double x : values) {
      if (!special(y) && !special(x)) continue;
      const double value = wbik::detail::atan2(y, x), expected = std::atan2(y, x);
      if (std::isnan(expected))
        EXPECT_TRUE(std::isnan(value)) << "y = " << y << ", x = " << x << ": " << value;
      else
        EXPECT_TRUE(sameBits(value, expected))
            << std::setprecision(17) << "y = " << y << ", x = " << x << ": " << value
            << " instead of " << expected;
    }
  EXPECT_TRUE(std::isnan(wbik::detail::atan2(nan, 1.0)));
  EXPECT_TRUE(std::isnan(wbik::detail::atan2(1.0, nan)));
}

TEST(Atan2, OddInY) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> coordinate(-2.0, 2.0);
  std::uniform_int_distribution<int> exponent(-1074, 1023);
  for (int i = 0; i < 100000; ++i) {
    const double y = std::ldexp(coordinate(rng), exponent(rng));
    const double x = std::ldexp(coordinate(rng), exponent(rng));
    ASSERT_TRUE(sameBits(wbik::detail::atan2(-y, x), -wbik::detail::atan2(y, x)))
        << std::hexfloat << "y = " << y << ", x = " << x;
  }
  for (double x : {0.0, -0.0, 1.0, -1.0, kInf, -kInf})
    for (double y : {0.0, 1.0, kInf}) {
      EXPECT_TRUE(sameBits(wbik::detail::atan2(-y, x), -wbik::detail::atan2(y, x)))
          << "y = " << y << ", x = " << x;
    }
}

}  // namespace
