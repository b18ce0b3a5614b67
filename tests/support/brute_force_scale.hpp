#pragma once
// The optimum of max s s.t. J qdot = s xdot + (1 - s) J q0, lo <= qdot <= hi (q0 the box's point
// nearest zero, or a given start in the box) by brute force: every assignment of each coordinate to
// {free, at its lower bound, at its upper bound} is solved with the W^-1-weighted least-norm
// solution of the free ones, and the largest s at which that stays in the box is taken. A vertex of
// the linear programme has free columns spanning the task rows, or is the end of a segment of such
// a set, so the maximum over assignments is the optimum. 3^n solves: for n <= 9 or so.

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

namespace wbik_test {

// The largest s in [0, 1] over all assignments (-1 if none is feasible).
inline double bruteForceScale(const Eigen::MatrixXd& J, const Eigen::VectorXd& x,
                              const Eigen::VectorXd& w, const Eigen::VectorXd& lo,
                              const Eigen::VectorXd& hi, const Eigen::VectorXd* start = nullptr) {
  struct {
    const Eigen::MatrixXd& J;
    const Eigen::VectorXd &x, &w, &lo, &hi;
  } P{J, x, w, lo, hi};
  const int m = static_cast<int>(P.J.rows()), n = static_cast<int>(P.J.cols());
  const Eigen::VectorXd q0 = start ? *start : Eigen::VectorXd(P.lo.cwiseMax(0.0).cwiseMin(P.hi));
  const Eigen::VectorXd offset = P.J * q0, shifted = P.x - offset;
  double best = -1.0;
  int assignments = 1;
  for (int c = 0; c < n; ++c)
    assignments *= 3;
  for (int code = 0; code < assignments; ++code) {
    std::vector<int> free;
    Eigen::VectorXd fixed = Eigen::VectorXd::Zero(n);
    int rest = code;
    for (int c = 0; c < n; ++c, rest /= 3) {
      if (rest % 3 == 0) free.push_back(c);
      fixed[c] = rest % 3 == 1 ? P.lo[c] : rest % 3 == 2 ? P.hi[c] : 0.0;
    }
    const int f = static_cast<int>(free.size());
    if (f < m) continue;
    Eigen::MatrixXd JF(m, f);
    Eigen::VectorXd wF(f);
    for (int k = 0; k < f; ++k)
      JF.col(k) = P.J.col(free[k]), wF[k] = P.w[free[k]];
    const Eigen::MatrixXd A = JF * wF.asDiagonal() * JF.transpose();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
    if (svd.singularValues().minCoeff() < 1e-9 * std::max(1.0, svd.singularValues().maxCoeff()))
      continue;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    const Eigen::VectorXd rest_rhs = offset - P.J * fixed;
    const Eigen::VectorXd a = wF.asDiagonal() * JF.transpose() * ldlt.solve(shifted);
    const Eigen::VectorXd b = wF.asDiagonal() * JF.transpose() * ldlt.solve(rest_rhs);
    double s_lo = 0.0, s_hi = 1.0;
    for (int k = 0; k < f; ++k) {
      const int c = free[k];
      // lo <= s a + b <= hi
      if (a[k] > 0.0) {
        s_hi = std::min(s_hi, (P.hi[c] - b[k]) / a[k]);
        s_lo = std::max(s_lo, (P.lo[c] - b[k]) / a[k]);
      } else if (a[k] < 0.0) {
        s_hi = std::min(s_hi, (P.lo[c] - b[k]) / a[k]);
        s_lo = std::max(s_lo, (P.hi[c] - b[k]) / a[k]);
      } else if (b[k] < P.lo[c] - 1e-12 || b[k] > P.hi[c] + 1e-12) {
        s_hi = -1.0;
      }
    }
    if (s_lo <= s_hi + 1e-12) best = std::max(best, s_hi);
  }
  return best;
}

}  // namespace wbik_test
