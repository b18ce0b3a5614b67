#pragma once
// The small dense kernels of the solver: the L D L^T factorisation of A = J W^-1 J^T (formed by
// detail/weighted_gram.hpp), a lower bound on its smallest eigenvalue, trace(A^-1) and solves, on
// row-major packed m x m storage (entry (i, j) at i * m + j). The systems are small (a few to a
// few dozen rows), so what counts is the length of the chains of dependent operations and the
// number of loads, not the flop count.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "wbik/detail/compiler.hpp"

namespace wbik {
namespace detail {

/// The sizes up to which factorLdlt and solveLdlt run a kernel compiled for that size.
constexpr int kMaxFixedSize = 12;

/// kernel(std::integral_constant<int, m>()) for 1 <= m <= kMaxFixedSize, so that loops over m
/// rows compile for their size; kernel(std::integral_constant<int, 0>()) (size known at run time
/// only) for other m.
template <typename Kernel>
inline void withFixedSize(int m, Kernel&& kernel) {
  switch (m) {
    case 1:
      return kernel(std::integral_constant<int, 1>());
    case 2:
      return kernel(std::integral_constant<int, 2>());
    case 3:
      return kernel(std::integral_constant<int, 3>());
    case 4:
      return kernel(std::integral_constant<int, 4>());
    case 5:
      return kernel(std::integral_constant<int, 5>());
    case 6:
      return kernel(std::integral_constant<int, 6>());
    case 7:
      return kernel(std::integral_constant<int, 7>());
    case 8:
      return kernel(std::integral_constant<int, 8>());
    case 9:
      return kernel(std::integral_constant<int, 9>());
    case 10:
      return kernel(std::integral_constant<int, 10>());
    case 11:
      return kernel(std::integral_constant<int, 11>());
    case 12:
      return kernel(std::integral_constant<int, 12>());
    default:
      return kernel(std::integral_constant<int, 0>());
  }
}

/// factorLdlt for m rows; same operations in the same order as the fixed-size kernels.
inline bool factorLdltAnySize(int m, const double* A, double lambda2, double* F,
                              double* inverse_diagonal, double* column) {
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < i; ++j)
      F[i * m + j] = A[i * m + j];
    F[i * m + i] = A[i * m + i] + lambda2;
  }
  for (int k = 0; k < m; ++k) {
    const double d = F[k * m + k];
    if (!(d > 1e-14 * (1.0 + std::abs(A[k * m + k])))) return false;
    const double inverse = 1.0 / d;
    inverse_diagonal[k] = inverse;
    for (int i = k + 1; i < m; ++i) {
      column[i] = F[i * m + k];
      F[i * m + k] = column[i] * inverse;
    }
    for (int i = k + 1; i < m; ++i) {
      const double l = F[i * m + k];
      for (int j = k + 1; j <= i; ++j)
        F[i * m + j] -= l * column[j];
    }
  }
  return true;
}

/// factorLdlt for M rows, the matrix in local variables.
template <int M>
inline bool factorLdltFixed(const double* A, double lambda2, double* F, double* inverse_diagonal) {
  double f[M * M];
  double column[M];
  WBIK_UNROLL
  for (int i = 0; i < M; ++i) {
    WBIK_UNROLL
    for (int j = 0; j < i; ++j)
      f[i * M + j] = A[i * M + j];
    f[i * M + i] = A[i * M + i] + lambda2;
  }
  WBIK_UNROLL
  for (int k = 0; k < M; ++k) {
    const double d = f[k * M + k];
    if (!(d > 1e-14 * (1.0 + std::abs(A[k * M + k])))) return false;
    const double inverse = 1.0 / d;
    inverse_diagonal[k] = inverse;
    WBIK_UNROLL
    for (int i = k + 1; i < M; ++i) {
      column[i] = f[i * M + k];
      f[i * M + k] = column[i] * inverse;
    }
    WBIK_UNROLL
    for (int i = k + 1; i < M; ++i) {
      const double l = f[i * M + k];
      WBIK_UNROLL
      for (int j = k + 1; j <= i; ++j)
        f[i * M + j] -= l * column[j];
    }
  }
  WBIK_UNROLL
  for (int i = 0; i < M; ++i) {
    WBIK_UNROLL
    for (int j = 0; j <= i; ++j)
      F[i * M + j] = f[i * M + j];
  }
  return true;
}

/// A + lambda2 I = L D L^T, L unit lower in F (strict lower part), D on F's diagonal and D^-1 in
/// inverse_diagonal.
/// Right-looking: no square roots, and the updates of a column are independent of each other.
/// False when not positive definite up to rounding (a pivot at or below 1e-14 (1 + |A_kk|));
/// a singular A may pass with a pivot of rounding size, which the eigenvalue bounds then show.
/// `column` needs m entries. Sizes up to kMaxFixedSize run a kernel of that size, with the same
/// result to the last bit.
inline bool factorLdlt(int m, const double* A, double lambda2, double* F, double* inverse_diagonal,
                       double* column) {
  switch (m) {
    case 1:
      return factorLdltFixed<1>(A, lambda2, F, inverse_diagonal);
    case 2:
      return factorLdltFixed<2>(A, lambda2, F, inverse_diagonal);
    case 3:
      return factorLdltFixed<3>(A, lambda2, F, inverse_diagonal);
    case 4:
      return factorLdltFixed<4>(A, lambda2, F, inverse_diagonal);
    case 5:
      return factorLdltFixed<5>(A, lambda2, F, inverse_diagonal);
    case 6:
      return factorLdltFixed<6>(A, lambda2, F, inverse_diagonal);
    case 7:
      return factorLdltFixed<7>(A, lambda2, F, inverse_diagonal);
    case 8:
      return factorLdltFixed<8>(A, lambda2, F, inverse_diagonal);
    case 9:
      return factorLdltFixed<9>(A, lambda2, F, inverse_diagonal);
    case 10:
      return factorLdltFixed<10>(A, lambda2, F, inverse_diagonal);
    case 11:
      return factorLdltFixed<11>(A, lambda2, F, inverse_diagonal);
    case 12:
      return factorLdltFixed<12>(A, lambda2, F, inverse_diagonal);
    default:
      return factorLdltAnySize(m, A, lambda2, F, inverse_diagonal, column);
  }
}

/// A lower bound on the smallest eigenvalue of A = L D L^T from its pivots (the diagonal of F,
/// as factorLdlt leaves it) and diagonal alone, by the AM-GM inequality on the other m - 1
/// eigenvalues: det A = prod lambda_i <= lambda_min (tr A / (m - 1))^(m - 1). It is applied to A
/// itself and to its unit-diagonal scaling S A S (S = diag(A)^-1/2, lambda_min(A) >= min_i A_ii
/// lambda_min(S A S)), which is the tight one when a row is much heavier than the others. Free
/// once A is factorised (its divisions need only A), and usually enough to show that a system
/// needs no damping.
inline double smallestEigenvalueBound(int m, const double* A, const double* F) {
  if (m == 1) return F[0];
  double trace = 0.0, smallest_diagonal = A[0];
  for (int i = 0; i < m; ++i) {
    trace += A[i * m + i];
    smallest_diagonal = std::min(smallest_diagonal, A[i * m + i]);
  }
  const double k = static_cast<double>(m - 1);
  // Products of factors near 1, so that neither under- nor overflows for large m.
  const double scale = k / trace;
  const double unit_scale = k / static_cast<double>(m);
  double plain = F[0];
  double scaled = (smallest_diagonal / A[0]) * F[0];
  for (int i = 1; i < m; ++i) {
    const double pivot = F[i * m + i];
    plain *= scale * pivot;
    scaled *= (unit_scale / A[i * m + i]) * pivot;
  }
  const double bound = std::max(plain, scaled);
  return std::isfinite(bound) && bound > 0.0 ? bound : 0.0;
}

/// trace(A^-1) = sum over i, c of D_i^-1 (L^-1)_ic^2. The rows of Y = L^-1 (unit lower, in `Y`,
/// m x m) are combinations of earlier rows, Y_i = e_i - sum_k<i L_ik Y_k: contiguous axpys.
inline double traceOfInverse(int m, const double* F, const double* inverse_diagonal, double* Y) {
  double sum = inverse_diagonal[0];
  for (int i = 1; i < m; ++i) {
    const double* Fi = F + i * m;
    double* Yi = Y + i * m;
    for (int c = 0; c < i; ++c)
      Yi[c] = -Fi[c];
    for (int k = 1; k < i; ++k) {
      const double l = Fi[k];
      const double* Yk = Y + k * m;
      for (int c = 0; c < k; ++c)
        Yi[c] -= l * Yk[c];
    }
    double row = 1.0;
    for (int c = 0; c < i; ++c)
      row += Yi[c] * Yi[c];
    sum += inverse_diagonal[i] * row;
  }
  return sum;
}

/// solveLdlt for m rows; same operations in the same order as the fixed-size kernels.
inline void solveLdltAnySize(int m, const double* F, const double* inverse_diagonal, double* b) {
  for (int k = 0; k + 1 < m; ++k) {
    const double x = b[k];
    for (int i = k + 1; i < m; ++i)
      b[i] -= F[i * m + k] * x;
  }
  for (int i = 0; i < m; ++i)
    b[i] *= inverse_diagonal[i];
  for (int i = m - 1; i > 0; --i) {
    const double x = b[i];
    const double* Fi = F + i * m;
    for (int k = 0; k < i; ++k)
      b[k] -= Fi[k] * x;
  }
}

/// solveLdlt for M rows, the right-hand side in local variables.
template <int M>
inline void solveLdltFixed(const double* F, const double* inverse_diagonal, double* b) {
  double x[M];
  WBIK_UNROLL
  for (int i = 0; i < M; ++i)
    x[i] = b[i];
  WBIK_UNROLL
  for (int k = 0; k + 1 < M; ++k) {
    WBIK_UNROLL
    for (int i = k + 1; i < M; ++i)
      x[i] -= F[i * M + k] * x[k];
  }
  WBIK_UNROLL
  for (int i = 0; i < M; ++i)
    x[i] *= inverse_diagonal[i];
  WBIK_UNROLL
  for (int i = M - 1; i > 0; --i) {
    WBIK_UNROLL
    for (int k = 0; k < i; ++k)
      x[k] -= F[i * M + k] * x[i];
  }
  WBIK_UNROLL
  for (int i = 0; i < M; ++i)
    b[i] = x[i];
}

/// b <- (L D L^T)^-1 b. Both substitutions are column-oriented: once an entry is final, it is
/// subtracted from all later ones at once, so the dependency chain is one multiply-subtract per
/// row. Sizes up to kMaxFixedSize run a kernel of that size, with the same result to the last bit.
inline void solveLdlt(int m, const double* F, const double* inverse_diagonal, double* b) {
  switch (m) {
    case 1:
      return solveLdltFixed<1>(F, inverse_diagonal, b);
    case 2:
      return solveLdltFixed<2>(F, inverse_diagonal, b);
    case 3:
      return solveLdltFixed<3>(F, inverse_diagonal, b);
    case 4:
      return solveLdltFixed<4>(F, inverse_diagonal, b);
    case 5:
      return solveLdltFixed<5>(F, inverse_diagonal, b);
    case 6:
      return solveLdltFixed<6>(F, inverse_diagonal, b);
    case 7:
      return solveLdltFixed<7>(F, inverse_diagonal, b);
    case 8:
      return solveLdltFixed<8>(F, inverse_diagonal, b);
    case 9:
      return solveLdltFixed<9>(F, inverse_diagonal, b);
    case 10:
      return solveLdltFixed<10>(F, inverse_diagonal, b);
    case 11:
      return solveLdltFixed<11>(F, inverse_diagonal, b);
    case 12:
      return solveLdltFixed<12>(F, inverse_diagonal, b);
    default:
      return solveLdltAnySize(m, F, inverse_diagonal, b);
  }
}

}  // namespace detail
}  // namespace wbik
