// The solver's velocity-limit and position-limit loops against the plain one-coordinate loops
// they replace, bit for bit: every length (pairs and an odd last one), signed zeros, infinite
// limits, values on the limits and NaNs.

#include "wbik/detail/clamp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

/// Mostly ordinary values, with a share of the special ones.
double draw(std::mt19937& rng) {
  static const double special[] = {0.0, -0.0, 1.0, -1.0, kInf, -kInf, kNaN, 1e-300, -2.5};
  std::uniform_int_distribution<int> pick(0, 11);
  const int k = pick(rng);
  if (k < 9) return special[k];
  return std::uniform_real_distribution<double>(-3.0, 3.0)(rng);
}

TEST(Clamp, LargestScaledDifferenceIsThatOfTheScalarLoop) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = trial % 24;
    std::vector<double> a(n), b(n), scale(n);
    for (int i = 0; i < n; ++i) {
      a[i] = draw(rng), b[i] = draw(rng);
      scale[i] = std::abs(draw(rng));
    }
    double expected = 0.0;
    for (int i = 0; i < n; ++i)
      expected = std::max(expected, std::abs(a[i] - b[i]) * scale[i]);
    const double value = wbik::detail::largestScaledDifference(a.data(), b.data(), scale.data(), n);
    ASSERT_EQ(bits(value), bits(expected))
        << "trial " << trial << ": " << value << " vs " << expected;
  }
  // Ordinary input: the plain maximum, and 0 for nothing at all.
  const double a[] = {1.0, -2.0, 0.5}, b[] = {0.0, 0.0, 0.0}, scale[] = {1.0, 0.25, 4.0};
  EXPECT_EQ(wbik::detail::largestScaledDifference(a, b, scale, 3), 2.0);
  EXPECT_EQ(wbik::detail::largestScaledDifference(a, b, scale, 0), 0.0);
}

TEST(Clamp, IntegrateClampedIsThatOfTheScalarLoop) {
  std::mt19937 rng(32);
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = trial % 24;
    std::vector<double> q(n), qdot(n), lower(n), upper(n);
    for (int i = 0; i < n; ++i) {
      q[i] = draw(rng), qdot[i] = draw(rng);
      const double l = draw(rng), u = draw(rng);
      lower[i] = std::min(l, u), upper[i] = std::max(l, u);
      if (trial % 5 == 0) lower[i] = -kInf, upper[i] = kInf;  // unclamped coordinates
    }
    const double dt = trial % 3 == 0 ? 0.001 : 0.5;
    std::vector<double> expected = q;
    bool expected_clamped = false;
    for (int i = 0; i < n; ++i) {
      const double free = expected[i] + dt * qdot[i];
      const double held = std::min(std::max(free, lower[i]), upper[i]);
      expected_clamped |= held != free;
      expected[i] = held;
    }
    const bool clamped =
        wbik::detail::integrateClamped(q.data(), qdot.data(), dt, lower.data(), upper.data(), n);
    ASSERT_EQ(clamped, expected_clamped) << "trial " << trial;
    for (int i = 0; i < n; ++i)
      ASSERT_EQ(bits(q[i]), bits(expected[i])) << "trial " << trial << ", entry " << i;
  }
  // Ordinary input: inside stays, outside stops on the limit, and says so.
  double q[] = {0.0, 0.9, -0.9};
  const double qdot[] = {1.0, 1.0, -1.0}, lower[] = {-1.0, -1.0, -1.0}, upper[] = {1.0, 1.0, 1.0};
  EXPECT_FALSE(wbik::detail::integrateClamped(q, qdot, 0.05, lower, upper, 1));
  EXPECT_EQ(q[0], 0.05);
  EXPECT_TRUE(wbik::detail::integrateClamped(q, qdot, 0.5, lower, upper, 3));
  EXPECT_EQ(q[0], 0.55);
  EXPECT_EQ(q[1], 1.0);
  EXPECT_EQ(q[2], -1.0);
}

}  // namespace
