// J W J^T with the gradient row, straight from the columns of J (wbik/detail/weighted_gram.hpp):
// against Eigen for every size and column subset, the same bits with and without the kernels
// compiled per size, exactly the entries of its layout written, only the listed columns read.

#include "wbik/detail/weighted_gram.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = std::numeric_limits<double>::epsilon();

/// One problem: J (m x nv, leading dimension `stride`, the rows past m NaN), some columns with
/// weights, a gradient.
struct Problem {
  int m = 0, nv = 0;
  Eigen::Index stride = 0;
  std::vector<double> J, g, w;
  std::vector<int> columns;

  double jacobian(int r, int c) const { return J[static_cast<std::size_t>(c * stride + r)]; }
  /// [J; g^T] restricted to the listed columns, times sqrt(W): B B^T is the expected result.
  MatrixXd scaledRows() const {
    MatrixXd B(m + 1, static_cast<Eigen::Index>(columns.size()));
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const int c = columns[k];
      const double r = std::sqrt(w[k]);
      for (int i = 0; i < m; ++i)
        B(i, static_cast<Eigen::Index>(k)) = r * jacobian(i, c);
      B(m, static_cast<Eigen::Index>(k)) = r * g[static_cast<std::size_t>(c)];
    }
    return B;
  }
  std::vector<double> run(bool any_size, double sentinel = kNaN) const {
    // Room past the layout's end, to see a write beyond it.
    std::vector<double> A(static_cast<std::size_t>((m + 1) * (m + 1) + 8), sentinel);
    const int n = static_cast<int>(columns.size());
    if (any_size)
      wbik::detail::weightedGramAnySize(m, J.data(), stride, columns.data(), w.data(), n, g.data(),
                                        A.data());
    else
      wbik::detail::weightedGram(m, J.data(), stride, columns.data(), w.data(), n, g.data(),
                                 A.data());
    return A;
  }
};

Problem randomProblem(int m, int nv, std::mt19937& rng, bool integers = false) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), weight(0.1, 7.0);
  std::uniform_int_distribution<int> digit(-9, 9), extra(0, 3);
  Problem p;
  p.m = m, p.nv = nv, p.stride = m + extra(rng);
  p.J.assign(static_cast<std::size_t>(p.stride * nv + 1), kNaN);
  for (int c = 0; c < nv; ++c)
    for (int r = 0; r < m; ++r)
      p.J[static_cast<std::size_t>(c * p.stride + r)] = integers ? digit(rng) : u(rng);
  for (int c = 0; c < nv; ++c)
    p.g.push_back(integers ? digit(rng) : u(rng));
  for (int c = 0; c < nv; ++c)
    if (rng() % 3 != 0) p.columns.push_back(c);  // a random subset, in order
  for (std::size_t k = 0; k < p.columns.size(); ++k)
    p.w.push_back(integers ? 1.0 + static_cast<double>(rng() % 4) : weight(rng));
  return p;
}

/// The positions the layout defines: (r, s), s <= r <= m, at r * m + s.
std::vector<bool> written(int m, std::size_t size) {
  std::vector<bool> mask(size, false);
  for (int r = 0; r <= m; ++r)
    for (int s = 0; s <= r; ++s)
      mask[static_cast<std::size_t>(r * m + s)] = true;
  return mask;
}

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(WeightedGram, MatchesEigenForEverySizeAndColumnSubset) {
  std::mt19937 rng(51);
  for (int m = 1; m <= 14; ++m)
    for (int nv : {0, 1, 2, 5, 16, 33})
      for (int trial = 0; trial < 4; ++trial) {
        const Problem p = randomProblem(m, nv, rng);
        const MatrixXd B = p.scaledRows();
        const MatrixXd expected = B * B.transpose();
        const std::vector<double> A = p.run(false);
        for (int r = 0; r <= m; ++r)
          for (int s = 0; s <= r; ++s) {
            const double tolerance =
                4.0 * static_cast<double>(B.cols() + 1) * kEps * B.row(r).norm() * B.row(s).norm();
            ASSERT_NEAR(A[static_cast<std::size_t>(r * m + s)], expected(r, s), tolerance)
                << "m = " << m << ", " << B.cols() << " columns, (" << r << ", " << s << ")";
          }
      }
}

TEST(WeightedGram, WritesExactlyItsLayoutAndReadsOnlyTheListedColumns) {
  std::mt19937 rng(52);
  for (int m = 1; m <= 14; ++m) {
    Problem p = randomProblem(m, 20, rng);
    // Columns not listed, and their gradient entries, are NaN: reading one would show.
    for (int c = 0; c < p.nv; ++c)
      if (std::find(p.columns.begin(), p.columns.end(), c) == p.columns.end()) {
        for (int r = 0; r < m; ++r)
          p.J[static_cast<std::size_t>(c * p.stride + r)] = kNaN;
        p.g[static_cast<std::size_t>(c)] = kNaN;
      }
    const std::vector<double> A = p.run(false, -7.0);
    const std::vector<bool> mask = written(m, A.size());
    for (std::size_t i = 0; i < A.size(); ++i) {
      if (mask[i]) {
        EXPECT_TRUE(std::isfinite(A[i])) << "m = " << m << ", entry " << i;
      } else {
        EXPECT_EQ(A[i], -7.0) << "m = " << m << ", entry " << i << " written";
      }
    }
  }
}

TEST(WeightedGram, KernelsPerSizeGiveTheBitsOfTheAnySizeLoop) {
  std::mt19937 rng(53);
  for (int m = 1; m <= 14; ++m)
    for (int trial = 0; trial < 20; ++trial) {
      const Problem p = randomProblem(m, 3 + trial, rng);
      const std::vector<double> fixed = p.run(false), any = p.run(true);
      const std::vector<bool> mask = written(m, fixed.size());
      for (std::size_t i = 0; i < fixed.size(); ++i)
        if (mask[i]) {
          ASSERT_EQ(bits(fixed[i]), bits(any[i])) << "m = " << m << ", entry " << i;
        }
    }
}

TEST(WeightedGram, IsExactOnSmallIntegersAndZeroWithoutColumns) {
  std::mt19937 rng(54);
  for (int m = 1; m <= 14; ++m) {
    const Problem p = randomProblem(m, 25, rng, true);
    const MatrixXd B = p.scaledRows();
    // Integer sums far below 2^53 are exact in any order: compare against W-weighted integers.
    const std::vector<double> A = p.run(false);
    for (int r = 0; r <= m; ++r)
      for (int s = 0; s <= r; ++s) {
        double sum = 0.0;
        for (std::size_t k = 0; k < p.columns.size(); ++k) {
          const int c = p.columns[k];
          const double xr = r < m ? p.jacobian(r, c) : p.g[static_cast<std::size_t>(c)];
          const double xs = s < m ? p.jacobian(s, c) : p.g[static_cast<std::size_t>(c)];
          sum += p.w[k] * xr * xs;
        }
        ASSERT_EQ(A[static_cast<std::size_t>(r * m + s)], sum) << "m = " << m;
      }
    Problem none = p;
    none.columns.clear();
    none.w.clear();
    const std::vector<double> Z = none.run(false);
    const std::vector<bool> mask = written(m, Z.size());
    for (std::size_t i = 0; i < Z.size(); ++i)
      if (mask[i]) {
        EXPECT_EQ(Z[i], 0.0) << "m = " << m;
      }
  }
}

TEST(WeightedGram, ANaNInAListedColumnReachesTheDiagonal) {
  std::mt19937 rng(55);
  for (int m = 1; m <= 14; ++m) {
    Problem p = randomProblem(m, 12, rng);
    ASSERT_FALSE(p.columns.empty());
    const int row = static_cast<int>(rng() % static_cast<unsigned>(m));
    p.J[static_cast<std::size_t>(p.columns.front() * p.stride + row)] = kNaN;
    const std::vector<double> A = p.run(false);
    EXPECT_TRUE(std::isnan(A[static_cast<std::size_t>(row * m + row)])) << "m = " << m;
  }
}

}  // namespace
