// The saturated solve against brute force: every assignment of each coordinate to {free, at its
// lower bound, at its upper bound} is solved, and the largest feasible task scale over all of
// them is the optimum of max s s.t. J qdot = s xdot, lo <= qdot <= hi (a vertex of that linear
// programme has its free columns spanning the task rows, or is the end of such a segment).

#include "wbik/solver/saturated_solve.hpp"

#include "support/brute_force_scale.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace {

struct Packed {
  Eigen::MatrixXd J;
  Eigen::VectorXd x, w, lo, hi, qn, regularization;
  std::vector<int> columns;

  Packed(int m, int n) : J(m, n), x(m), w(n), lo(n), hi(n), qn(n), regularization(m) {
    qn.setZero();
    regularization.setZero();
    for (int c = 0; c < n; ++c)
      columns.push_back(c);
  }
  wbik::SaturatedSolveProblem problem() const {
    wbik::SaturatedSolveProblem p;
    p.rows = static_cast<int>(J.rows());
    p.jacobian = J.data();
    p.stride = J.outerStride();
    p.columns = columns.data();
    p.num_columns = static_cast<int>(columns.size());
    p.weights = w.data();
    p.regularization = regularization.data();
    p.task_velocity = x.data();
    p.null_space_velocity = qn.data();
    p.lower = lo.data();
    p.upper = hi.data();
    return p;
  }
  Eigen::VectorXd nearestZero() const { return lo.cwiseMax(0.0).cwiseMin(hi); }
};

struct Solution {
  Eigen::VectorXd qdot;
  wbik::SaturatedSolveResult result;
};

Solution solve(const Packed& P) {
  wbik::SaturatedSolve solver(static_cast<int>(P.J.rows()), static_cast<int>(P.J.cols()));
  Solution out{Eigen::VectorXd::Zero(P.J.cols()), {}};
  out.result = solver.solve(P.problem(), out.qdot.data());
  return out;
}

// J qdot = s xdot + (1 - s) J q0 and the box.
void expectFeasible(const Packed& P, const Solution& S, double tolerance, const char* what) {
  const Eigen::VectorXd q0 = P.nearestZero();
  const double s = S.result.task_scale;
  const Eigen::VectorXd residual = P.J * S.qdot - (s * P.x + (1.0 - s) * (P.J * q0));
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), tolerance) << what;
  for (Eigen::Index c = 0; c < S.qdot.size(); ++c) {
    EXPECT_GE(S.qdot[c], P.lo[c]) << what << " coordinate " << c;
    EXPECT_LE(S.qdot[c], P.hi[c]) << what << " coordinate " << c;
  }
}

TEST(SaturatedSolve, SolvesTheCounterexampleToGreedySaturationWithFullScale) {
  // Greedy saturation in the null space fixes coordinate 0 first and ends at s = 0.83; fixing
  // coordinate 2 alone meets the task.
  Packed P(2, 3);
  P.J << -0.9, -0.4, 0.4, 0.9, 0.7, 0.3;
  P.x << 0.4, -1.3;
  P.lo << -0.3, -1.9, -0.7;
  P.hi << 1.6, 1.0, 1.4;
  P.w.setOnes();
  const Solution S = solve(P);
  EXPECT_EQ(S.result.task_scale, 1.0);
  expectFeasible(P, S, 1e-12, "counterexample");
  EXPECT_NEAR(wbik_test::bruteForceScale(P.J, P.x, P.w, P.lo, P.hi), 1.0, 1e-12);
}

TEST(SaturatedSolve, LeavesAProblemInsideItsBoxAtTheWeightedLeastNormSolution) {
  Packed P(2, 4);
  P.J << 1.0, 0.5, -0.2, 0.3, 0.0, 1.0, 0.7, -0.4;
  P.x << 0.1, -0.2;
  P.w << 1.0, 2.0, 0.5, 1.5;
  P.lo.setConstant(-10.0);
  P.hi.setConstant(10.0);
  P.qn << 0.3, -0.1, 0.2, 0.05;
  const Solution S = solve(P);
  // Eq. 2: W^-1 J^T A^-1 (xdot - J qn) + qn.
  const Eigen::MatrixXd A = P.J * P.w.asDiagonal() * P.J.transpose();
  const Eigen::VectorXd expected =
      P.w.asDiagonal() * P.J.transpose() * A.ldlt().solve(P.x - P.J * P.qn) + P.qn;
  EXPECT_LT((S.qdot - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(S.result.task_scale, 1.0);
  EXPECT_TRUE(S.result.full_null_space);
}

TEST(SaturatedSolve, FindsTheLargestFeasibleScaleOnRandomProblems) {
  std::mt19937 rng(1405);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.2, 2.0);
  int scaled = 0, full = 0, zero_outside = 0, degenerate = 0, short_of_optimum = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int m = 1 + trial % 3;
    const int n = m + 1 + (trial / 3) % 4;  // up to 6 + ... <= 7 columns
    Packed P(m, std::min(n, 7));
    for (Eigen::Index i = 0; i < P.J.size(); ++i)
      P.J.data()[i] = unit(rng);
    for (int i = 0; i < m; ++i)
      P.x[i] = 3.0 * unit(rng);
    for (Eigen::Index c = 0; c < P.w.size(); ++c) {
      P.w[c] = trial % 2 ? positive(rng) : 1.0;
      double a = 2.0 * unit(rng), b = 2.0 * unit(rng);
      if (trial % 7 == 0) {
        a = 0.1 + std::abs(a), b = a + std::abs(b);  // zero outside the box
      } else if (trial % 5 != 0) {
        a = -0.02 - std::abs(a), b = 0.02 + std::abs(b);  // zero inside
      }
      if (trial % 11 == 0 && c == 0) a = 0.0;  // on a bound
      P.lo[c] = std::min(a, b);
      P.hi[c] = std::max(a, b);
    }
    if (trial % 3 == 0)
      for (Eigen::Index c = 0; c < P.qn.size(); ++c)
        P.qn[c] = unit(rng);
    zero_outside += trial % 7 == 0;
    const double best = wbik_test::bruteForceScale(P.J, P.x, P.w, P.lo, P.hi);
    const Solution S = solve(P);
    const double s = S.result.task_scale;
    ASSERT_GE(best, -1e-12) << "s = 0 is always feasible (at q0)";
    expectFeasible(P, S, 1e-9, "random problem");
    EXPECT_LE(s, best + 1e-9) << "trial " << trial;
    const bool zero_inside = (P.lo.array() < 0.0).all() && (P.hi.array() > 0.0).all();
    if (zero_inside) {
      EXPECT_NEAR(s, best, 1e-9) << "trial " << trial;
      scaled += best < 1.0;
      full += best == 1.0;
    } else {
      // Several coordinates on a bound of the shifted box at s = 0, where one exchange of a
      // fixed coordinate may not be enough (saturated_solve.hpp): rare, and s is still feasible.
      short_of_optimum += std::abs(s - best) > 1e-9;
      ++degenerate;
    }
  }
  // Both regimes are covered, so the test compares something in each.
  EXPECT_GT(scaled, 300);
  EXPECT_GT(full, 300);
  EXPECT_GT(degenerate, 500);
  EXPECT_LE(short_of_optimum, degenerate / 100);
  EXPECT_GT(zero_outside, 100);
}

TEST(SaturatedSolve, KeepsTheTaskAndCutsOnlyTheNullSpaceTermWhenThatDoesNotFit) {
  // The task fits; the null-space term alone would leave the box.
  Packed P(1, 3);
  P.J << 1.0, 1.0, 1.0;
  P.x << 0.3;
  P.w.setOnes();
  P.lo.setConstant(-0.5);
  P.hi.setConstant(0.5);
  P.qn << 4.0, -4.0, 0.0;
  const Solution S = solve(P);
  EXPECT_EQ(S.result.task_scale, 1.0);
  EXPECT_FALSE(S.result.full_null_space);
  expectFeasible(P, S, 1e-12, "null-space term cut");
  // Saturation in the null space keeps pushing coordinate 1 down once 0 is full.
  EXPECT_DOUBLE_EQ(S.qdot[0], 0.5);
  EXPECT_DOUBLE_EQ(S.qdot[1], -0.5);
}

TEST(SaturatedSolve, ScalesFromTheBoxPointNearestZeroWhenZeroIsOutside) {
  Packed P(1, 2);
  P.J << 1.0, 1.0;
  P.x << -5.0;
  P.w.setOnes();
  P.lo << 0.2, -1.0;  // coordinate 0 must move up by at least 0.2
  P.hi << 1.0, 1.0;
  const Solution S = solve(P);
  // J q0 = 0.2; the best is 0.2 - 1.0 = -0.8 = s (-5) + (1 - s) 0.2, s = 1 / 5.2.
  EXPECT_NEAR(S.result.task_scale, 1.0 / 5.2, 1e-12);
  expectFeasible(P, S, 1e-12, "zero outside");
}

}  // namespace
