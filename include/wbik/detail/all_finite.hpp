#pragma once
// Finiteness of a vector without a branch per entry: x * 0 is 0 for a finite x and NaN for an
// infinite or NaN one, so the sum of the products is NaN exactly when an entry is not finite.
// Four partial sums keep the chain of dependent additions short.

#include <Eigen/Core>
#include <cmath>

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

}  // namespace detail
}  // namespace wbik
