// detail::allFinite against std::isfinite entry by entry: every length up to 13, a NaN, +inf or
// -inf at every position, and finite extremes (the largest double, subnormals, -0) that must
// pass.

#include "wbik/detail/all_finite.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace {

using Limits = std::numeric_limits<double>;

TEST(AllFinite, EmptyIsFinite) {
  EXPECT_TRUE(wbik::detail::allFinite(nullptr, 0));
}

TEST(AllFinite, FiniteExtremesPass) {
  const std::vector<double> x = {Limits::max(),  -Limits::max(), Limits::denorm_min(),
                                 -Limits::min(), -0.0,           0.0,
                                 1e300,          -1e-300,        3.5};
  for (std::size_t n = 0; n <= x.size(); ++n)
    EXPECT_TRUE(wbik::detail::allFinite(x.data(), static_cast<Eigen::Index>(n))) << "n = " << n;
}

TEST(AllFinite, ANonFiniteEntryAnywhereFails) {
  for (const double bad :
       {Limits::quiet_NaN(), -Limits::quiet_NaN(), Limits::infinity(), -Limits::infinity()}) {
    for (int n = 1; n <= 13; ++n) {
      for (int at = 0; at < n; ++at) {
        std::vector<double> x(static_cast<std::size_t>(n), Limits::max());
        x[static_cast<std::size_t>(at)] = bad;
        EXPECT_FALSE(wbik::detail::allFinite(x.data(), n)) << "n = " << n << ", at " << at;
        // Entries past n are not read.
        EXPECT_TRUE(wbik::detail::allFinite(x.data(), at)) << "n = " << at;
      }
    }
  }
}

// q + dt qdot, entry by entry against the scalar definition, for every length the SSE2 loop and
// its tails see, with a bad q-dot or an overflowing sum at every position.
TEST(AllFiniteAfterStep, MatchesTheEntryByEntryDefinition) {
  const double dt = 0.5;
  for (int n = 0; n <= 13; ++n) {
    std::vector<double> q(static_cast<std::size_t>(n), 1.0), qdot(static_cast<std::size_t>(n), 2.0);
    EXPECT_TRUE(wbik::detail::allFiniteAfterStep(q.data(), qdot.data(), dt, n)) << "n = " << n;
    for (int at = 0; at < n; ++at) {
      const std::size_t u = static_cast<std::size_t>(at);
      for (const double bad : {Limits::quiet_NaN(), Limits::infinity(), -Limits::infinity()}) {
        std::vector<double> v = qdot;
        v[u] = bad;
        EXPECT_FALSE(wbik::detail::allFiniteAfterStep(q.data(), v.data(), dt, n))
            << "n = " << n << ", at " << at;
      }
      // Finite q and q-dot whose step overflows.
      std::vector<double> big_q = q, big_qdot = qdot;
      big_q[u] = Limits::max();
      big_qdot[u] = Limits::max();
      EXPECT_FALSE(wbik::detail::allFiniteAfterStep(big_q.data(), big_qdot.data(), dt, n));
      // The largest finite result passes.
      big_qdot[u] = 0.0;
      EXPECT_TRUE(wbik::detail::allFiniteAfterStep(big_q.data(), big_qdot.data(), dt, n));
    }
  }
}

}  // namespace
