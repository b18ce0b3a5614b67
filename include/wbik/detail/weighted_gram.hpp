#pragma once
// A = J W J^T straight from the columns of J (column-major, as the tasks write it), with the
// gradient g appended as row m: the lower triangle of
//   [J; g^T] W [J; g^T]^T = sum over the given columns c of w_c x_c x_c^T,  x_c = (J_c, g_c),
// so that row m holds J W g (eq. 9 needs it) beside the system of eq. 3. A sum of outer products
// reads each column once and needs no transposed copy of J. Rows are taken in pairs (one SSE2
// register), and each block column of the result is one pass over the columns of J, so that its
// sums stay in registers.

#include <Eigen/Core>
#include <type_traits>

#include "wbik/detail/compiler.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace wbik {
namespace detail {

/// Entry (r, s), s <= r <= m, of the result lands in A[r * m + s]: rows 0..m-1 are the packed
/// m x m lower triangle, row m follows them ((m + 1)^2 - m entries in all, A[m * m + m] = g W g).
/// Column c of J starts at J + c * stride (m entries); w[k] weighs columns[k], k < n. Every entry
/// is the sum over k, in order, of x_r (w_k x_s): the same operations, in the same order, for
/// every size and with or without SSE2.
inline void weightedGramAnySize(int m, const double* J, Eigen::Index stride, const int* columns,
                                const double* w, int n, const double* g, double* A) {
  for (int r = 0; r <= m; ++r)
    for (int s = 0; s <= r; ++s) {
      double sum = 0.0;
      for (int k = 0; k < n; ++k) {
        const int c = columns[k];
        const double xr = r < m ? J[c * stride + r] : g[c];
        const double xs = s < m ? J[c * stride + s] : g[c];
        sum += xr * (w[k] * xs);
      }
      A[r * m + s] = sum;
    }
}

#if defined(__SSE2__)
/// weightedGramAnySize for M rows of J, two rows of x per register.
template <int M>
inline void weightedGramFixed(const double* J, Eigen::Index stride, const int* columns,
                              const double* w, int n, const double* g, double* A) {
  constexpr int kPairs = (M + 2) / 2;  // rows of x = (J_c, g_c), padded with a zero to pairs
  // Rows 2p, 2p + 1 of x_c: two of J, or the last of J and g, or g and a zero.
  const auto load = [](const double* Jc, double gc, int p) {
    if (2 * p + 1 < M) return _mm_loadu_pd(Jc + 2 * p);
    if (2 * p + 1 == M) return _mm_unpacklo_pd(_mm_load_sd(Jc + 2 * p), _mm_set_sd(gc));
    return _mm_set_sd(gc);
  };
  const auto store = [A](int r, int s, double value) {
    if (s <= r && r <= M) A[r * M + s] = value;
  };
  WBIK_UNROLL
  for (int q = 0; q < kPairs; ++q) {  // block column: columns 2q, 2q + 1 of the result
    __m128d even[kPairs], odd[kPairs];
    WBIK_UNROLL
    for (int p = q; p < kPairs; ++p)
      even[p] = odd[p] = _mm_setzero_pd();
    for (int k = 0; k < n; ++k) {
      const int c = columns[k];
      const double* Jc = J + c * stride;
      const double gc = g[c];
      const __m128d y = _mm_mul_pd(_mm_set1_pd(w[k]), load(Jc, gc, q));
      const __m128d y0 = _mm_unpacklo_pd(y, y), y1 = _mm_unpackhi_pd(y, y);
      WBIK_UNROLL
      for (int p = q; p < kPairs; ++p) {
        const __m128d x = load(Jc, gc, p);
        even[p] = _mm_add_pd(even[p], _mm_mul_pd(x, y0));
        odd[p] = _mm_add_pd(odd[p], _mm_mul_pd(x, y1));
      }
    }
    WBIK_UNROLL
    for (int p = q; p < kPairs; ++p) {
      double e[2], o[2];
      _mm_storeu_pd(e, even[p]);
      _mm_storeu_pd(o, odd[p]);
      store(2 * p, 2 * q, e[0]);
      store(2 * p + 1, 2 * q, e[1]);
      store(2 * p, 2 * q + 1, o[0]);
      store(2 * p + 1, 2 * q + 1, o[1]);
    }
  }
}
#endif

/// The lower triangle of [J; g^T] W [J; g^T]^T over `columns` into A (layout as
/// weightedGramAnySize), compiled for m when 1 <= m <= 12 and SSE2 is there.
inline void weightedGram(int m, const double* J, Eigen::Index stride, const int* columns,
                         const double* w, int n, const double* g, double* A) {
#if defined(__SSE2__)
  switch (m) {
    case 1:
      return weightedGramFixed<1>(J, stride, columns, w, n, g, A);
    case 2:
      return weightedGramFixed<2>(J, stride, columns, w, n, g, A);
    case 3:
      return weightedGramFixed<3>(J, stride, columns, w, n, g, A);
    case 4:
      return weightedGramFixed<4>(J, stride, columns, w, n, g, A);
    case 5:
      return weightedGramFixed<5>(J, stride, columns, w, n, g, A);
    case 6:
      return weightedGramFixed<6>(J, stride, columns, w, n, g, A);
    case 7:
      return weightedGramFixed<7>(J, stride, columns, w, n, g, A);
    case 8:
      return weightedGramFixed<8>(J, stride, columns, w, n, g, A);
    case 9:
      return weightedGramFixed<9>(J, stride, columns, w, n, g, A);
    case 10:
      return weightedGramFixed<10>(J, stride, columns, w, n, g, A);
    case 11:
      return weightedGramFixed<11>(J, stride, columns, w, n, g, A);
    case 12:
      return weightedGramFixed<12>(J, stride, columns, w, n, g, A);
    default:
      break;
  }
#endif
  weightedGramAnySize(m, J, stride, columns, w, n, g, A);
}

}  // namespace detail
}  // namespace wbik
