// The solver's packed dense kernels (wbik/detail/packed_ldlt.hpp) against Eigen's own dense
// decompositions: L D L^T (vs LLT/LDLT), solves, trace(A^-1) and the lower bound on the smallest
// eigenvalue (vs SelfAdjointEigenSolver), for every size 1..13.

#include "wbik/detail/packed_ldlt.hpp"

#include "wbik/detail/weighted_gram.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxSize = 13;

MatrixXd randomMatrix(int rows, int cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      M(i, j) = u(rng);
  return M;
}

/// A random rotation-like orthogonal matrix (Q of a QR decomposition of a random matrix).
MatrixXd randomOrthogonal(int m, std::mt19937& rng) {
  const MatrixXd Q = Eigen::HouseholderQR<MatrixXd>(randomMatrix(m, m, rng)).householderQ();
  return Q;
}

/// Row-major packed copy of the lower triangle of A; the strict upper triangle is NaN, so that a
/// kernel reading it shows up.
std::vector<double> packLower(const MatrixXd& A) {
  const int m = static_cast<int>(A.rows());
  std::vector<double> packed(static_cast<std::size_t>(m * m), kNaN);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= i; ++j)
      packed[static_cast<std::size_t>(i * m + j)] = A(i, j);
  return packed;
}

/// The symmetric matrix whose lower triangle is stored packed in `A`.
MatrixXd unpackLower(int m, const double* A) {
  MatrixXd S(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= i; ++j)
      S(i, j) = S(j, i) = A[i * m + j];
  return S;
}

/// m values from 10^lowest to 1, evenly spaced in log scale.
VectorXd powersOfTen(int m, double lowest) {
  VectorXd v(m);
  for (int i = 0; i < m; ++i)
    v[i] = std::pow(10.0, m == 1 ? 0.0 : lowest * (m - 1 - i) / (m - 1));
  return v;
}

/// A symmetric matrix with the eigenvalues `eigenvalues` and random eigenvectors.
MatrixXd withEigenvalues(const VectorXd& eigenvalues, std::mt19937& rng) {
  const int m = static_cast<int>(eigenvalues.size());
  const MatrixXd Q = randomOrthogonal(m, rng);
  MatrixXd A = Q * eigenvalues.asDiagonal() * Q.transpose();
  return 0.5 * (A + A.transpose());
}

/// factorLdlt on the packed lower triangle of A, every output and scratch buffer NaN beforehand.
struct Factorisation {
  Factorisation(const MatrixXd& A, double lambda2) : m(static_cast<int>(A.rows())) {
    packed = packLower(A);
    F.assign(static_cast<std::size_t>(m * m), kNaN);
    inverse_diagonal.assign(static_cast<std::size_t>(m), kNaN);
    std::vector<double> column(static_cast<std::size_t>(m), kNaN);
    ok = wbik::detail::factorLdlt(m, packed.data(), lambda2, F.data(), inverse_diagonal.data(),
                                  column.data());
  }
  /// Unit lower L and diagonal D from the packed factor.
  MatrixXd L() const {
    MatrixXd L = MatrixXd::Identity(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < i; ++j)
        L(i, j) = F[static_cast<std::size_t>(i * m + j)];
    return L;
  }
  /// D, as factorLdlt leaves it on F's diagonal.
  VectorXd D() const {
    VectorXd D(m);
    for (int i = 0; i < m; ++i)
      D[i] = F[static_cast<std::size_t>(i * m + i)];
    return D;
  }
  /// D^-1 as factorLdlt keeps it beside: the reciprocals of F's diagonal, as rounded.
  bool inverseDiagonalIsTheReciprocalOfD() const {
    for (int i = 0; i < m; ++i)
      if (inverse_diagonal[static_cast<std::size_t>(i)] !=
          1.0 / F[static_cast<std::size_t>(i * m + i)])
        return false;
    return true;
  }
  VectorXd solve(const VectorXd& b) const {
    VectorXd x = b;
    wbik::detail::solveLdlt(m, F.data(), inverse_diagonal.data(), x.data());
    return x;
  }
  double traceOfInverse() const {
    std::vector<double> Y(static_cast<std::size_t>(m * m), kNaN);
    return wbik::detail::traceOfInverse(m, F.data(), inverse_diagonal.data(), Y.data());
  }
  double smallestEigenvalueBound() const {
    return wbik::detail::smallestEigenvalueBound(m, packed.data(), F.data());
  }

  int m;
  std::vector<double> packed, F, inverse_diagonal;
  bool ok = false;
};

double conditionNumber(const MatrixXd& A) {
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(A, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
}

/// B B^T as the solver forms it (detail::weightedGram over every column of B, unit weights, a
/// zero gradient row): the packed m x m lower triangle; entries not written stay at `sentinel`.
std::vector<double> gram(const MatrixXd& B, double sentinel) {
  const int m = static_cast<int>(B.rows()), n = static_cast<int>(B.cols());
  std::vector<int> columns(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    columns[static_cast<std::size_t>(k)] = k;
  const std::vector<double> weights(static_cast<std::size_t>(n), 1.0);
  const std::vector<double> gradient(static_cast<std::size_t>(n), 0.0);
  std::vector<double> A(static_cast<std::size_t>((m + 1) * (m + 1)), sentinel);
  wbik::detail::weightedGram(m, B.data(), m, columns.data(), weights.data(), n, gradient.data(),
                             A.data());
  A.resize(static_cast<std::size_t>(m * m));
  return A;
}

// ---- L D L^T, solves, trace of the inverse ----

// Random SPD test matrices B B^T with n >= m + 2 columns (well conditioned enough for fixed
// tolerances), plus a few with prescribed spectra.
std::vector<MatrixXd> wellConditionedMatrices(int m, std::mt19937& rng) {
  std::vector<MatrixXd> out;
  for (int n : {m + 2, m + 3, 2 * m + 1, 2 * m + 6}) {
    const MatrixXd B = randomMatrix(m, n, rng);
    out.push_back(B * B.transpose());
  }
  // Scaled far from 1 both ways, and a spectrum over three decades.
  const MatrixXd B = randomMatrix(m, 2 * m + 3, rng);
  out.push_back(1e-6 * B * B.transpose());
  out.push_back(1e8 * B * B.transpose());
  out.push_back(withEigenvalues(powersOfTen(m, -3.0), rng));
  return out;
}

void expectFactorisationMatchesEigen(const MatrixXd& A, double lambda2, std::mt19937& rng) {
  const int m = static_cast<int>(A.rows());
  const MatrixXd damped = A + lambda2 * MatrixXd::Identity(m, m);
  const Factorisation f(A, lambda2);
  ASSERT_TRUE(f.ok) << "m = " << m << ", lambda2 = " << lambda2;
  const double condition = conditionNumber(damped);
  const double tolerance = std::max(1e-10, 1e-14 * condition);

  // The factors reproduce A + lambda2 I and agree with Eigen's Cholesky factor: L D L^T is unique,
  // L = C diag(C)^-1 and D = diag(C)^2 for A + lambda2 I = C C^T.
  const MatrixXd L = f.L();
  const VectorXd D = f.D();
  EXPECT_TRUE(f.inverseDiagonalIsTheReciprocalOfD()) << "m = " << m;
  EXPECT_LE((L * D.asDiagonal() * L.transpose() - damped).norm(), 1e-13 * damped.norm())
      << "m = " << m;
  const Eigen::LLT<MatrixXd> llt(damped);
  ASSERT_EQ(llt.info(), Eigen::Success);
  const MatrixXd C = llt.matrixL();
  const VectorXd c = C.diagonal();
  EXPECT_LE((D - c.cwiseAbs2()).norm(), tolerance * D.norm()) << "m = " << m;
  EXPECT_LE((L - C * c.cwiseInverse().asDiagonal()).norm(), tolerance * std::sqrt(double(m)))
      << "m = " << m;

  // Solves against Eigen's LDLT (pivoted, an independent algorithm).
  const Eigen::LDLT<MatrixXd> ldlt(damped);
  for (int k = 0; k < 3; ++k) {
    const VectorXd b = randomMatrix(m, 1, rng);
    const VectorXd expected = ldlt.solve(b);
    const VectorXd x = f.solve(b);
    EXPECT_LE((x - expected).norm(), tolerance * expected.norm())
        << "m = " << m << ", lambda2 = " << lambda2 << ", condition " << condition;
    EXPECT_LE((damped * x - b).norm(), 1e-12 * damped.norm() * x.norm() + 1e-14 * b.norm());
  }

  // trace((A + lambda2 I)^-1).
  const double trace = damped.inverse().trace();
  EXPECT_NEAR(f.traceOfInverse(), trace, tolerance * trace)
      << "m = " << m << ", lambda2 = " << lambda2;
}

TEST(PackedLdlt, FactorSolveAndTraceOfInverseMatchEigenForEverySize) {
  std::mt19937 rng(6);
  for (int m = 1; m <= kMaxSize; ++m)
    for (const MatrixXd& A : wellConditionedMatrices(m, rng))
      expectFactorisationMatchesEigen(A, 0.0, rng);
}

// The sizes with a kernel of their own must give what the loop over any size gives, bit for bit,
// including a rejection at the same pivot; kMaxSize lies above the largest of them.
TEST(PackedLdlt, FixedSizeKernelsEqualTheAnySizeLoopBitForBit) {
  static_assert(kMaxSize > wbik::detail::kMaxFixedSize, "test a size without a kernel too");
  std::mt19937 rng(16);
  for (int m = 1; m <= kMaxSize; ++m) {
    std::vector<MatrixXd> matrices = wellConditionedMatrices(m, rng);
    MatrixXd indefinite = matrices.front();
    indefinite(m - 1, m - 1) = -1.0;
    matrices.push_back(indefinite);
    for (const MatrixXd& A : matrices) {
      for (double lambda2 : {0.0, 1e-4}) {
        const std::vector<double> packed = packLower(A);
        const std::size_t mm = static_cast<std::size_t>(m * m), mu = static_cast<std::size_t>(m);
        std::vector<double> F(mm, kNaN), F_any(mm, kNaN), d(mu, kNaN), d_any(mu, kNaN);
        std::vector<double> column(mu, kNaN);
        const bool ok =
            wbik::detail::factorLdlt(m, packed.data(), lambda2, F.data(), d.data(), column.data());
        const bool ok_any = wbik::detail::factorLdltAnySize(m, packed.data(), lambda2, F_any.data(),
                                                            d_any.data(), column.data());
        ASSERT_EQ(ok, ok_any) << "m = " << m;
        if (!ok) continue;
        for (int i = 0; i < m; ++i) {
          EXPECT_EQ(d[static_cast<std::size_t>(i)], d_any[static_cast<std::size_t>(i)])
              << "m = " << m << ", pivot " << i;
          for (int j = 0; j <= i; ++j)
            EXPECT_EQ(F[static_cast<std::size_t>(i * m + j)],
                      F_any[static_cast<std::size_t>(i * m + j)])
                << "m = " << m << ", entry (" << i << ", " << j << ")";
        }
        VectorXd x = randomMatrix(m, 1, rng), x_any = x;
        wbik::detail::solveLdlt(m, F.data(), d.data(), x.data());
        wbik::detail::solveLdltAnySize(m, F.data(), d.data(), x_any.data());
        for (int i = 0; i < m; ++i)
          EXPECT_EQ(x[i], x_any[i]) << "m = " << m << ", entry " << i;
      }
    }
  }
}

TEST(PackedLdlt, DampedFactorisationIsThatOfAPlusLambda2I) {
  std::mt19937 rng(7);
  for (int m = 1; m <= kMaxSize; ++m) {
    for (double lambda2 : {1e-8, 1e-3, 0.5, 10.0}) {
      for (const MatrixXd& A : wellConditionedMatrices(m, rng))
        expectFactorisationMatchesEigen(A, lambda2, rng);
      // Singular and rank-deficient A (n < m) become definite with the damping.
      for (int n : {0, 1, m / 2, m - 1}) {
        if (n < 0 || n >= m) continue;
        const MatrixXd B = randomMatrix(m, n, rng);
        expectFactorisationMatchesEigen(B * B.transpose(), lambda2, rng);
      }
    }
  }
}

TEST(PackedLdlt, SizeOneIsPlainDivision) {
  for (double a : {1e-9, 0.25, 3.0, 7e11}) {
    const Factorisation f(MatrixXd::Constant(1, 1, a), 0.5);
    ASSERT_TRUE(f.ok);
    EXPECT_DOUBLE_EQ(f.D()[0], a + 0.5);
    double b = 2.0;  // a literal size: Factorisation::solve on a 1-vector trips -Warray-bounds
    wbik::detail::solveLdlt(1, f.F.data(), f.inverse_diagonal.data(), &b);
    EXPECT_DOUBLE_EQ(b, 2.0 / (a + 0.5));
    EXPECT_DOUBLE_EQ(f.traceOfInverse(), 1.0 / (a + 0.5));
  }
}

// ---- positive definiteness ----

TEST(PackedLdlt, FactorRejectsIndefiniteMatrices) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  for (int m = 1; m <= kMaxSize; ++m) {
    for (int trial = 0; trial < 10; ++trial) {
      // One negative eigenvalue among positive ones, at a random place in the spectrum.
      VectorXd eigenvalues(m);
      for (int i = 0; i < m; ++i)
        eigenvalues[i] = u(rng);
      std::uniform_int_distribution<int> which(0, m - 1);
      eigenvalues[which(rng)] = -u(rng);
      const MatrixXd A = withEigenvalues(eigenvalues, rng);
      EXPECT_FALSE(Factorisation(A, 0.0).ok) << "m = " << m;
      // Damping beyond the negative eigenvalue makes it definite again.
      EXPECT_TRUE(Factorisation(A, -eigenvalues.minCoeff() + 0.5).ok) << "m = " << m;
    }
    EXPECT_FALSE(Factorisation(-MatrixXd::Identity(m, m), 0.0).ok) << "m = " << m;
  }
}

// B B^T (computed by the packed kernel, as the solver does) for B = [C; W C]: the first n rows C
// orthogonal up to a scaling in [0.5, 2] (n x p, p >= n), the other m - n rows combinations of
// them. Rank n, and the leading n x n block, C C^T, is well conditioned.
MatrixXd rankDeficientGram(int m, int n, int p, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.5, 2.0);
  MatrixXd B = MatrixXd::Zero(m, p);
  if (n > 0) {
    VectorXd scale(n);
    for (int i = 0; i < n; ++i)
      scale[i] = u(rng);
    B.topRows(n) = scale.asDiagonal() * randomOrthogonal(p, rng).topRows(n);
    B.bottomRows(m - n) = randomMatrix(m - n, n, rng) * B.topRows(n);
  }
  const std::vector<double> packed = gram(B, 0.0);
  return unpackLower(m, packed.data());
}

TEST(PackedLdlt, FactorRejectsSingularGramMatrices) {
  std::mt19937 rng(9);
  for (int m = 1; m <= kMaxSize; ++m) {
    for (int n = 0; n < m; ++n) {
      for (int trial = 0; trial < 5; ++trial) {
        EXPECT_FALSE(Factorisation(rankDeficientGram(m, n, n, rng), 0.0).ok)
            << "m = " << m << ", rank " << n << " (n = " << n << " columns)";
        EXPECT_FALSE(Factorisation(rankDeficientGram(m, n, n + 3, rng), 0.0).ok)
            << "m = " << m << ", rank " << n << " (n = " << n + 3 << " columns)";
        // Generic random B with n < m columns, up to rank m - 3 (see the next test for more).
        if (n <= m - 3) {
          const MatrixXd B = randomMatrix(m, n, rng);
          const std::vector<double> packed = gram(B, 0.0);
          EXPECT_FALSE(Factorisation(unpackLower(m, packed.data()), 0.0).ok)
              << "m = " << m << ", rank " << n;
          EXPECT_FALSE(Factorisation(B * B.transpose(), 0.0).ok) << "m = " << m << ", rank " << n;
        }
      }
    }
    // A zero row and column.
    const MatrixXd B = randomMatrix(m, m + 3, rng);
    MatrixXd A = B * B.transpose();
    A.row(m / 2).setZero();
    A.col(m / 2).setZero();
    EXPECT_FALSE(Factorisation(A, 0.0).ok) << "m = " << m;
  }
}

TEST(PackedLdlt, SingularGramMatricesThatPassTheFactorisationStillLookSingular) {
  // With random B of rank m - 1 or m - 2 the leading blocks of B B^T can be ill conditioned
  // (10^4 - 10^6), and the rounding of the last pivots (eps times that) then exceeds the pivot
  // threshold: a few percent of such matrices are factorised. What the solver then relies on is
  // that the eigenvalue estimates still see a (numerically) singular matrix.
  std::mt19937 rng(14);
  int accepted = 0, total = 0;
  for (int m = 2; m <= kMaxSize; ++m)
    for (int n : {m - 2, m - 1}) {
      if (n < 0) continue;
      for (int trial = 0; trial < 100; ++trial) {
        const MatrixXd B = randomMatrix(m, n, rng);
        const std::vector<double> packed = gram(B, 0.0);
        const MatrixXd A = unpackLower(m, packed.data());
        const Factorisation f(A, 0.0);
        ++total;
        if (!f.ok) continue;
        ++accepted;
        const double trace = A.trace();
        EXPECT_LE(f.smallestEigenvalueBound(), 1e-9 * trace) << "m = " << m << ", rank " << n;
        EXPECT_LE(1.0 / f.traceOfInverse(), 1e-9 * trace) << "m = " << m << ", rank " << n;
      }
    }
  EXPECT_LT(accepted, total / 5) << "most singular matrices are rejected";
}

TEST(PackedLdlt, FactorRejectsANaNEntryAnywhereInTheLowerTriangle) {
  std::mt19937 rng(10);
  for (int m : {1, 2, 3, 5, 8, 13}) {
    const MatrixXd B = randomMatrix(m, m + 4, rng);
    const MatrixXd A = B * B.transpose();
    ASSERT_TRUE(Factorisation(A, 0.0).ok);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j <= i; ++j) {
        MatrixXd bad = A;
        bad(i, j) = bad(j, i) = kNaN;
        EXPECT_FALSE(Factorisation(bad, 0.0).ok) << "m = " << m << ", NaN at " << i << ", " << j;
        EXPECT_FALSE(Factorisation(bad, 1.0).ok) << "m = " << m << ", NaN at " << i << ", " << j;
      }
  }
  EXPECT_FALSE(Factorisation(MatrixXd::Identity(3, 3), kNaN).ok) << "NaN damping";
}

// ---- the lower bound on the smallest eigenvalue ----

// Random SPD matrices of every kind the solver sees: regular, badly conditioned, with heavy
// ("softened") rows and with strongly scaled rows.
std::vector<MatrixXd> boundTestMatrices(int m, std::mt19937& rng) {
  std::vector<MatrixXd> out;
  for (int n : {m, m + 1, m + 4, 3 * m}) {
    const MatrixXd B = randomMatrix(m, n, rng);
    out.push_back(B * B.transpose());
  }
  for (double decades : {4.0, 8.0, 11.0}) {
    out.push_back(withEigenvalues(powersOfTen(m, -decades), rng));
    // One tiny eigenvalue, the others clustered.
    VectorXd eigenvalues = VectorXd::Ones(m);
    eigenvalues[0] = std::pow(10.0, -decades);
    out.push_back(withEigenvalues(eigenvalues, rng));
  }
  std::uniform_int_distribution<int> which(0, m - 1);
  for (int trial = 0; trial < 3; ++trial) {
    const MatrixXd B = randomMatrix(m, m + 2, rng);
    MatrixXd A = B * B.transpose();
    // A softened row, as rowSoftness does it: A_rr += 1e6 A_rr.
    MatrixXd softened = A;
    const int r = which(rng);
    softened(r, r) += 1e6 * A(r, r);
    out.push_back(softened);
    // Two of them.
    const int s = which(rng);
    softened(s, s) += 1e9 * A(s, s);
    out.push_back(softened);
    // One row of B scaled by 1e6: row and column of A scaled by 1e6, the diagonal entry by 1e12.
    MatrixXd Bs = B;
    Bs.row(which(rng)) *= 1e6;
    out.push_back(Bs * Bs.transpose());
    // And one scaled down.
    Bs = B;
    Bs.row(which(rng)) *= 1e-4;
    out.push_back(Bs * Bs.transpose());
  }
  return out;
}

TEST(PackedLdlt, SmallestEigenvalueBoundIsAPositiveLowerBound) {
  std::mt19937 rng(11);
  int checked = 0;
  for (int m = 1; m <= kMaxSize; ++m) {
    for (int repeat = 0; repeat < 4; ++repeat) {
      for (const MatrixXd& A : boundTestMatrices(m, rng)) {
        const Factorisation f(A, 0.0);
        ASSERT_TRUE(f.ok) << "m = " << m << ": an SPD test matrix was rejected\n" << A;
        const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(A, Eigen::EigenvaluesOnly);
        const double lambda_min = eig.eigenvalues().minCoeff();
        const double lambda_max = eig.eigenvalues().maxCoeff();
        const double bound = f.smallestEigenvalueBound();
        // Eigen's lambda_min is itself only accurate to a few eps * lambda_max.
        EXPECT_LE(bound, lambda_min * (1.0 + 1e-12) + 16.0 * m * kEps * lambda_max)
            << "m = " << m << ", lambda_min " << lambda_min << ", lambda_max " << lambda_max;
        EXPECT_GT(bound, 0.0) << "m = " << m << ", lambda_min " << lambda_min;
        EXPECT_TRUE(std::isfinite(bound));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(PackedLdlt, SmallestEigenvalueBoundIsExactForSizeOne) {
  for (double a : {1e-12, 0.3, 1.0, 42.0, 1e200}) {
    const Factorisation f(MatrixXd::Constant(1, 1, a), 0.0);
    ASSERT_TRUE(f.ok);
    EXPECT_DOUBLE_EQ(f.smallestEigenvalueBound(), a);
  }
}

TEST(PackedLdlt, SmallestEigenvalueBoundIsWithinAFactorEOfDiagonalMatrices) {
  // For diagonal A the AM-GM bound of the unit-diagonal scaling is min A_ii ((m-1)/m)^(m-1), at
  // least lambda_min / e: also with one or more entries many decades above the others, where the
  // plain bound on A itself is useless.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  for (int m = 1; m <= kMaxSize; ++m) {
    for (int heavy = 0; heavy <= std::min(m - 1, 3); ++heavy) {
      VectorXd d(m);
      for (int i = 0; i < m; ++i)
        d[i] = u(rng);
      for (int i = 0; i < heavy; ++i)
        d[i] *= std::pow(10.0, 3 * (i + 2));
      const MatrixXd A = d.asDiagonal();
      const Factorisation f(A, 0.0);
      ASSERT_TRUE(f.ok);
      const double bound = f.smallestEigenvalueBound();
      EXPECT_LE(bound, d.minCoeff() * (1.0 + 4 * kEps)) << "m = " << m;
      EXPECT_GE(bound, d.minCoeff() / std::exp(1.0)) << "m = " << m << ", heavy rows " << heavy;
    }
  }
}

TEST(PackedLdlt, SmallestEigenvalueBoundDoesNotOverflowOrUnderflowAtLargeScales) {
  // The bound scales with A: no under- or overflow of det A or trace^(m-1) for large entries.
  // Scales are powers of two, so that the factorisation of the scaled matrix is exactly scaled.
  // (Tiny scales are rejected by factorLdlt's absolute pivot threshold, by design.)
  std::mt19937 rng(13);
  for (int m = 2; m <= kMaxSize; ++m) {
    const MatrixXd B = randomMatrix(m, 2 * m + 3, rng);
    const MatrixXd A = B * B.transpose();
    const double lambda_min =
        Eigen::SelfAdjointEigenSolver<MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues()[0];
    const double base = Factorisation(A, 0.0).smallestEigenvalueBound();
    ASSERT_GT(base, 0.0);
    for (int exponent : {-30, 200, 500, 900}) {
      const double scale = std::ldexp(1.0, exponent);
      const Factorisation f(scale * A, 0.0);
      ASSERT_TRUE(f.ok) << "m = " << m << ", scale 2^" << exponent;
      const double bound = f.smallestEigenvalueBound();
      EXPECT_GT(bound, 0.0) << "m = " << m << ", scale 2^" << exponent;
      EXPECT_TRUE(std::isfinite(bound)) << "m = " << m << ", scale 2^" << exponent;
      EXPECT_LE(bound / scale, lambda_min * (1.0 + 1e-10)) << "m = " << m << ", 2^" << exponent;
      EXPECT_DOUBLE_EQ(bound / scale, base) << "m = " << m << ", scale 2^" << exponent;
    }
  }
}

}  // namespace
