#pragma once
// The small dense kernels of the solver: A = B B^T, its L D L^T factorisation, a lower bound on
// its smallest eigenvalue, trace(A^-1) and solves, on row-major packed m x m storage (entry
// (i, j) at i * m + j). The systems are small (a few to a few dozen rows), so what counts is the
// length of the chains of dependent operations and the number of loads, not the flop count.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace wbik {
namespace detail {

/// Dot product with four independent partial sums.
inline double dotProduct(const double* a, const double* b, Eigen::Index n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  Eigen::Index k = 0;
  for (; k + 4 <= n; k += 4) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
    s2 += a[k + 2] * b[k + 2];
    s3 += a[k + 3] * b[k + 3];
  }
  for (; k < n; ++k)
    s0 += a[k] * b[k];
  return (s0 + s2) + (s1 + s3);
}

/// The four dot products of rows a0, a1 with rows b0, b1 (n entries each), loading every row
/// once: out = {a0.b0, a0.b1, a1.b0, a1.b1}.
inline void dotProducts2x2(const double* a0, const double* a1, const double* b0, const double* b1,
                           Eigen::Index n, double* out) {
  Eigen::Index k = 0;
  double v00 = 0.0, v01 = 0.0, v10 = 0.0, v11 = 0.0;
#if defined(__SSE2__)
  __m128d s00 = _mm_setzero_pd(), s01 = s00, s10 = s00, s11 = s00;
  for (; k + 2 <= n; k += 2) {
    const __m128d x0 = _mm_loadu_pd(a0 + k), x1 = _mm_loadu_pd(a1 + k);
    const __m128d y0 = _mm_loadu_pd(b0 + k), y1 = _mm_loadu_pd(b1 + k);
    s00 = _mm_add_pd(s00, _mm_mul_pd(x0, y0));
    s01 = _mm_add_pd(s01, _mm_mul_pd(x0, y1));
    s10 = _mm_add_pd(s10, _mm_mul_pd(x1, y0));
    s11 = _mm_add_pd(s11, _mm_mul_pd(x1, y1));
  }
  double lanes[8];
  _mm_storeu_pd(lanes, s00);
  _mm_storeu_pd(lanes + 2, s01);
  _mm_storeu_pd(lanes + 4, s10);
  _mm_storeu_pd(lanes + 6, s11);
  v00 = lanes[0] + lanes[1];
  v01 = lanes[2] + lanes[3];
  v10 = lanes[4] + lanes[5];
  v11 = lanes[6] + lanes[7];
#endif
  for (; k < n; ++k) {
    v00 += a0[k] * b0[k];
    v01 += a0[k] * b1[k];
    v10 += a1[k] * b0[k];
    v11 += a1[k] * b1[k];
  }
  out[0] = v00;
  out[1] = v01;
  out[2] = v10;
  out[3] = v11;
}

/// Lower triangle of A = B B^T (j <= i) into A[i * ld + j], B (rows x n) given by its rows: row i
/// at bt + i * stride. Pairs of rows against pairs of rows, so that each loaded entry is used
/// twice. With ld = rows - 1 the last row lands after the (rows - 1)^2 entries of the others: the
/// solver appends the weighted gradient to B that way and gets J W^-1 g from the same products.
inline void gramLower(int rows, int ld, const double* bt, Eigen::Index stride, Eigen::Index n,
                      double* A) {
  int i = 0;
  double d[4];
  for (; i + 2 <= rows; i += 2) {
    const double* a0 = bt + i * stride;
    for (int j = 0; j <= i; j += 2) {
      const double* b0 = bt + j * stride;
      dotProducts2x2(a0, a0 + stride, b0, b0 + stride, n, d);
      A[i * ld + j] = d[0];
      if (j < i) A[i * ld + j + 1] = d[1];
      A[(i + 1) * ld + j] = d[2];
      A[(i + 1) * ld + j + 1] = d[3];
    }
  }
  if (i < rows) {
    const double* a0 = bt + i * stride;
    int j = 0;
    for (; j + 2 <= i; j += 2) {
      const double* b0 = bt + j * stride;
      dotProducts2x2(a0, a0, b0, b0 + stride, n, d);
      A[i * ld + j] = d[0];
      A[i * ld + j + 1] = d[1];
    }
    for (; j <= i; ++j)
      A[i * ld + j] = dotProduct(a0, bt + j * stride, n);
  }
}

/// gramLower into the row-major packed m x m lower triangle (ld = m).
inline void gramLower(int m, const double* bt, Eigen::Index stride, Eigen::Index n, double* A) {
  gramLower(m, m, bt, stride, n, A);
}

// Loops of a compile-time trip count unrolled completely, so that the kernels of a fixed size keep
// the matrix in registers and lose their loop control.
#if defined(__clang__)
#define WBIK_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define WBIK_UNROLL _Pragma("GCC unroll 16")
#else
#define WBIK_UNROLL
#endif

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
