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

}  // namespace
