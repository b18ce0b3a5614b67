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

/// True when q_i + dt qdot_i is finite for every i: the step from q along qdot is representable
/// (a NaN or infinite qdot_i makes it fail for a finite q_i and dt > 0).
inline bool allFiniteAfterStep(const double* q, const double* qdot, double dt, Eigen::Index n) {
  double s0 = 0.0, s1 = 0.0;
  Eigen::Index i = 0;
  for (; i + 2 <= n; i += 2) {
    s0 += (q[i] + dt * qdot[i]) * 0.0;
    s1 += (q[i + 1] + dt * qdot[i + 1]) * 0.0;
  }
  for (; i < n; ++i)
    s0 += (q[i] + dt * qdot[i]) * 0.0;
  return s0 + s1 == 0.0;
}

}  // namespace detail
}  // namespace wbik
