// The batched sine and cosine of forward kinematics against std::sin / std::cos: both paths
// (pairs in SSE2 registers, the scalar remainder), every quadrant, the reduction near multiples
// of pi/2, large angles and the fallback for huge and non-finite ones.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "wbik/detail/sincos.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Distance in units of the last place of `expected` (at least the smallest normal's spacing).
double ulps(double value, double expected) {
  const double spacing =
      std::nextafter(std::abs(expected), std::numeric_limits<double>::infinity()) -
      std::abs(expected);
  return std::abs(value - expected) / std::max(spacing, std::numeric_limits<double>::denorm_min());
}

void expectClose(const std::vector<double>& x, double max_ulps, double max_absolute) {
  std::vector<double> s(x.size()), c(x.size());
  wbik::detail::sinCos(x.data(), s.data(), c.data(), static_cast<int>(x.size()));
  double worst_ulps = 0.0, worst_absolute = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    worst_absolute = std::max(
        {worst_absolute, std::abs(s[i] - std::sin(x[i])), std::abs(c[i] - std::cos(x[i]))});
    if (std::abs(x[i]) < 2.0 * kPi)
      worst_ulps = std::max({worst_ulps, ulps(s[i], std::sin(x[i])), ulps(c[i], std::cos(x[i]))});
    // The scalar path gives the same numbers as the vector path.
    double s1 = 0.0, c1 = 0.0;
    wbik::detail::sinCosScalar(x[i], s1, c1);
    ASSERT_EQ(s1, s[i]) << "x = " << x[i];
    ASSERT_EQ(c1, c[i]) << "x = " << x[i];
  }
  EXPECT_LE(worst_ulps, max_ulps);
  EXPECT_LE(worst_absolute, max_absolute);
}

TEST(SinCos, JointRangeWithinTwoUlps) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-2.0 * kPi, 2.0 * kPi);
  std::vector<double> x(200001);  // odd: the last one goes through the scalar remainder
  for (double& v : x)
    v = angle(rng);
  expectClose(x, 2.0, 4.5e-16);
}

TEST(SinCos, EveryQuadrantBoundaryAndSign) {
  std::vector<double> x;
  for (int k = -4000; k <= 4000; ++k)
    for (double d : {-1e-9, -1e-15, 0.0, 1e-15, 1e-9, 0.3, kPi / 4.0})
      x.push_back(k * (kPi / 2.0) + d);
  x.insert(x.end(), {0.0, -0.0, 1e-300, -1e-300, std::numeric_limits<double>::denorm_min()});
  expectClose(x, 2.0, 4.5e-16);
  double s = 1.0, c = 0.0;
  wbik::detail::sinCosScalar(-0.0, s, c);
  EXPECT_EQ(c, 1.0);
  EXPECT_EQ(s, 0.0);
}

TEST(SinCos, LargeAnglesKeepAbsoluteAccuracy) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> angle(-1e5, 1e5);
  std::vector<double> x(100000);
  for (double& v : x)
    v = angle(rng);
  expectClose(x, std::numeric_limits<double>::infinity(), 4.5e-16);
}

TEST(SinCos, HugeAndNonFiniteAnglesFallBackToLibm) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Mixed into pairs with ordinary angles, so that a pair with one bad lane is exercised.
  const std::vector<double> x = {1e5 + 1.0, 0.5, -3e7, 1.0, 1e300, inf, -inf, nan, 2.0};
  std::vector<double> s(x.size()), c(x.size());
  wbik::detail::sinCos(x.data(), s.data(), c.data(), static_cast<int>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i])) {
      EXPECT_EQ(s[i], std::abs(x[i]) > 1e5 ? std::sin(x[i]) : s[i]);
      EXPECT_NEAR(s[i], std::sin(x[i]), 4.5e-16) << x[i];
      EXPECT_NEAR(c[i], std::cos(x[i]), 4.5e-16) << x[i];
    } else {
      EXPECT_TRUE(std::isnan(s[i])) << x[i];
      EXPECT_TRUE(std::isnan(c[i])) << x[i];
    }
  }
}

// Only the listed angles are computed and written, at any positions, with the values of the
// consecutive batch; every list length exercises the two-pair, one-pair and odd-angle paths.
TEST(SinCos, AtAnIndexListWritesExactlyTheListedEntries) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> angle(-2.0 * kPi, 2.0 * kPi);
  std::vector<double> x(40);
  for (double& v : x)
    v = angle(rng);
  x[17] = 2e5;  // beyond the range: this one takes the scalar fallback
  std::vector<double> s_all(x.size()), c_all(x.size());
  wbik::detail::sinCos(x.data(), s_all.data(), c_all.data(), static_cast<int>(x.size()));
  for (int n = 0; n <= 13; ++n) {
    std::vector<int> index;
    for (int k = 0; k < n; ++k)
      index.push_back(3 * k + (k % 2));  // gaps of 2 to 4, crossing the out-of-range angle
    std::vector<double> s(x.size(), nan), c(x.size(), nan);
    wbik::detail::sinCosAt(index.data(), n, x.data(), s.data(), c.data());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const bool listed = std::find(index.begin(), index.end(), static_cast<int>(i)) != index.end();
      if (listed) {
        EXPECT_EQ(s[i], s_all[i]) << "n = " << n << ", entry " << i;
        EXPECT_EQ(c[i], c_all[i]) << "n = " << n << ", entry " << i;
      } else {
        EXPECT_TRUE(std::isnan(s[i]) && std::isnan(c[i])) << "n = " << n << ", entry " << i;
      }
    }
  }
}

// cos r and sin(r) / r from r^2 alone, over the range the great-circle step uses it for.
TEST(SinCos, CosAndSincFromTheSquareWithinTwoUlps) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> log_angle(-9.0, std::log10(kPi / 4.0));
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double r = k == 0 ? kPi / 4.0 : std::pow(10.0, log_angle(rng));
    double c = 0.0, sinc = 0.0;
    wbik::detail::cosAndSinc(r * r, c, sinc);
    worst = std::max({worst, ulps(c, std::cos(r)), ulps(sinc, std::sin(r) / r)});
  }
  EXPECT_LE(worst, 2.0);
  double c = 0.0, sinc = 0.0;
  wbik::detail::cosAndSinc(0.0, c, sinc);
  EXPECT_EQ(c, 1.0);
  EXPECT_EQ(sinc, 1.0);
}

}  // namespace
