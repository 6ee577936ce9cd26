#pragma once
// Householder kernels on column-major blocks of preallocated storage (internal to mocca_qp).
// Eigen's own decompositions resize their buffers to each problem's size (a heap allocation),
// so the solver factorises in place in its own workspace with these few routines. A reflector is
// H = I − τ v vᵀ with v = [1; tail]; the tail is stored where the zeroed entries were.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mocca::qp::detail {

/// Turns x[0..len) into a reflector: on return x[0] = β (H x = β e₀), x[1..len) the tail of v.
/// Returns τ (0 when x is already a multiple of e₀: H = I).
inline double makeReflector(double* x, int len) {
  const double tail2 =
      len > 1 ? Eigen::Map<const Eigen::VectorXd>(x + 1, len - 1).squaredNorm() : 0.0;
  if (tail2 == 0.0) return 0.0;
  const double alpha = x[0];
  const double beta = -std::copysign(std::sqrt(alpha * alpha + tail2), alpha);
  Eigen::Map<Eigen::VectorXd>(x + 1, len - 1) *= 1.0 / (alpha - beta);
  x[0] = beta;
  return (beta - alpha) / beta;
}

/// y ← H y for a reflector with tail v[1..len) (v[0] is implicit 1), y contiguous.
inline void applyReflector(const double* v, double tau, double* y, int len) {
  if (tau == 0.0) return;
  Eigen::Map<const Eigen::VectorXd> vt(v + 1, len - 1);
  Eigen::Map<Eigen::VectorXd> yt(y + 1, len - 1);
  const double s = tau * (y[0] + vt.dot(yt));
  y[0] -= s;
  yt -= s * vt;
}

/// Applies the reflector H = I − τ v vᵀ, v = [1; v[1..len)] (v[0] is not read), from the left to
/// the `ncols` columns of length len starting at W (leading dimension ld): each column y ← H y.
/// Two columns per pass share the loads of v (SSE2 where available); Eigen's dot and axpy on one
/// short column at a time spent much of their time on setup.
inline void applyReflectorToColumns(const double* v, double tau, double* W, long ld, int len,
                                    int ncols) {
  if (tau == 0.0 || ncols <= 0) return;
  int c = 0;
#if defined(__SSE2__)
  for (; c + 2 <= ncols; c += 2) {
    double* a = W + c * ld;
    double* b = a + ld;
    __m128d sa0 = _mm_setzero_pd(), sa1 = sa0, sb0 = sa0, sb1 = sa0;
    int i = 1;
    for (; i + 4 <= len; i += 4) {
      const __m128d v0 = _mm_loadu_pd(v + i), v1 = _mm_loadu_pd(v + i + 2);
      sa0 = _mm_add_pd(sa0, _mm_mul_pd(v0, _mm_loadu_pd(a + i)));
      sa1 = _mm_add_pd(sa1, _mm_mul_pd(v1, _mm_loadu_pd(a + i + 2)));
      sb0 = _mm_add_pd(sb0, _mm_mul_pd(v0, _mm_loadu_pd(b + i)));
      sb1 = _mm_add_pd(sb1, _mm_mul_pd(v1, _mm_loadu_pd(b + i + 2)));
    }
    double ta[2], tb[2];
    _mm_storeu_pd(ta, _mm_add_pd(sa0, sa1));
    _mm_storeu_pd(tb, _mm_add_pd(sb0, sb1));
    double s = a[0] + (ta[0] + ta[1]), t = b[0] + (tb[0] + tb[1]);
    for (int k = i; k < len; ++k) {
      s += v[k] * a[k];
      t += v[k] * b[k];
    }
    s *= tau;
    t *= tau;
    a[0] -= s;
    b[0] -= t;
    const __m128d ss = _mm_set1_pd(s), tt = _mm_set1_pd(t);
    i = 1;
    for (; i + 2 <= len; i += 2) {
      const __m128d vi = _mm_loadu_pd(v + i);
      _mm_storeu_pd(a + i, _mm_sub_pd(_mm_loadu_pd(a + i), _mm_mul_pd(ss, vi)));
      _mm_storeu_pd(b + i, _mm_sub_pd(_mm_loadu_pd(b + i), _mm_mul_pd(tt, vi)));
    }
    for (; i < len; ++i) {
      a[i] -= s * v[i];
      b[i] -= t * v[i];
    }
  }
#endif
  for (; c < ncols; ++c) {
    double* a = W + c * ld;
    double s = a[0];
    for (int k = 1; k < len; ++k) s += v[k] * a[k];
    s *= tau;
    a[0] -= s;
    for (int k = 1; k < len; ++k) a[k] -= s * v[k];
  }
}

/// Applies the same reflector from the right to the `rows` × len block X (column-major, leading
/// dimension ldx): each row x ← x H, i.e. X ← X − τ (X v) vᵀ. Eight, then two rows at a time
/// (SSE2 lanes are adjacent rows of a column, so no horizontal sums), the block's rows kept in
/// registers between the product and the update.
inline void applyReflectorToRows(const double* v, double tau, double* X, long ldx, int rows,
                                 int len) {
  if (tau == 0.0 || rows <= 0) return;
  int i = 0;
#if defined(__SSE2__)
  for (; i + 8 <= rows; i += 8) {
    double* x0 = X + i;
    __m128d s0 = _mm_loadu_pd(x0), s1 = _mm_loadu_pd(x0 + 2), s2 = _mm_loadu_pd(x0 + 4),
            s3 = _mm_loadu_pd(x0 + 6);
    for (int c = 1; c < len; ++c) {
      const double* xc = x0 + c * ldx;
      const __m128d vc = _mm_set1_pd(v[c]);
      s0 = _mm_add_pd(s0, _mm_mul_pd(_mm_loadu_pd(xc), vc));
      s1 = _mm_add_pd(s1, _mm_mul_pd(_mm_loadu_pd(xc + 2), vc));
      s2 = _mm_add_pd(s2, _mm_mul_pd(_mm_loadu_pd(xc + 4), vc));
      s3 = _mm_add_pd(s3, _mm_mul_pd(_mm_loadu_pd(xc + 6), vc));
    }
    const __m128d t = _mm_set1_pd(tau);
    s0 = _mm_mul_pd(s0, t);
    s1 = _mm_mul_pd(s1, t);
    s2 = _mm_mul_pd(s2, t);
    s3 = _mm_mul_pd(s3, t);
    _mm_storeu_pd(x0, _mm_sub_pd(_mm_loadu_pd(x0), s0));
    _mm_storeu_pd(x0 + 2, _mm_sub_pd(_mm_loadu_pd(x0 + 2), s1));
    _mm_storeu_pd(x0 + 4, _mm_sub_pd(_mm_loadu_pd(x0 + 4), s2));
    _mm_storeu_pd(x0 + 6, _mm_sub_pd(_mm_loadu_pd(x0 + 6), s3));
    for (int c = 1; c < len; ++c) {
      double* xc = x0 + c * ldx;
      const __m128d vc = _mm_set1_pd(v[c]);
      _mm_storeu_pd(xc, _mm_sub_pd(_mm_loadu_pd(xc), _mm_mul_pd(s0, vc)));
      _mm_storeu_pd(xc + 2, _mm_sub_pd(_mm_loadu_pd(xc + 2), _mm_mul_pd(s1, vc)));
      _mm_storeu_pd(xc + 4, _mm_sub_pd(_mm_loadu_pd(xc + 4), _mm_mul_pd(s2, vc)));
      _mm_storeu_pd(xc + 6, _mm_sub_pd(_mm_loadu_pd(xc + 6), _mm_mul_pd(s3, vc)));
    }
  }
  for (; i + 2 <= rows; i += 2) {
    double* x0 = X + i;
    __m128d s0 = _mm_loadu_pd(x0);
    for (int c = 1; c < len; ++c)
      s0 = _mm_add_pd(s0, _mm_mul_pd(_mm_loadu_pd(x0 + c * ldx), _mm_set1_pd(v[c])));
    s0 = _mm_mul_pd(s0, _mm_set1_pd(tau));
    _mm_storeu_pd(x0, _mm_sub_pd(_mm_loadu_pd(x0), s0));
    for (int c = 1; c < len; ++c) {
      double* xc = x0 + c * ldx;
      _mm_storeu_pd(xc, _mm_sub_pd(_mm_loadu_pd(xc), _mm_mul_pd(s0, _mm_set1_pd(v[c]))));
    }
  }
#endif
  for (; i < rows; ++i) {
    double* x0 = X + i;
    double s = x0[0];
    for (int c = 1; c < len; ++c) s += x0[c * ldx] * v[c];
    s *= tau;
    x0[0] -= s;
    for (int c = 1; c < len; ++c) x0[c * ldx] -= s * v[c];
  }
}

/// X ← X H₁ H₂ for two consecutive reflectors of a factorisation: H₁ = I − τ₁ u₁u₁ᵀ on the len
/// columns of X (u₁ = [1; v1[1..len)]) and H₂ = I − τ₂ u₂u₂ᵀ on its columns 1.. (u₂ = [0; 1;
/// v2[1..len−1)]), as two applyReflectorToRows() calls give but in one pass over X for both
/// products and one for both updates: with s₁ = X u₁, s₂ = X u₂, a₁ = τ₁ s₁ and
/// a₂ = τ₂ (s₂ − (u₁ᵀu₂) a₁), X ← X − a₁ u₁ᵀ − a₂ u₂ᵀ. len ≥ 2.
inline void applyTwoReflectorsToRows(const double* v1, double tau1, const double* v2, double tau2,
                                     double* X, long ldx, int rows, int len) {
  if (rows <= 0) return;
  double g = v1[1];  // u₁ᵀu₂
  for (int c = 2; c < len; ++c) g += v1[c] * v2[c - 1];
  int i = 0;
#if defined(__SSE2__)
  const __m128d t1 = _mm_set1_pd(tau1), t2 = _mm_set1_pd(tau2), gg = _mm_set1_pd(g);
  for (; i + 4 <= rows; i += 4) {
    double* x0 = X + i;
    __m128d p0 = _mm_loadu_pd(x0), p1 = _mm_loadu_pd(x0 + 2);  // s₁ (u₁[0] = 1)
    const __m128d y0 = _mm_loadu_pd(x0 + ldx), y1 = _mm_loadu_pd(x0 + ldx + 2);
    const __m128d w1 = _mm_set1_pd(v1[1]);
    p0 = _mm_add_pd(p0, _mm_mul_pd(y0, w1));
    p1 = _mm_add_pd(p1, _mm_mul_pd(y1, w1));
    __m128d q0 = y0, q1 = y1;  // s₂ (u₂[1] = 1)
    for (int c = 2; c < len; ++c) {
      const double* xc = x0 + c * ldx;
      const __m128d a = _mm_loadu_pd(xc), b = _mm_loadu_pd(xc + 2);
      const __m128d e1 = _mm_set1_pd(v1[c]), e2 = _mm_set1_pd(v2[c - 1]);
      p0 = _mm_add_pd(p0, _mm_mul_pd(a, e1));
      p1 = _mm_add_pd(p1, _mm_mul_pd(b, e1));
      q0 = _mm_add_pd(q0, _mm_mul_pd(a, e2));
      q1 = _mm_add_pd(q1, _mm_mul_pd(b, e2));
    }
    p0 = _mm_mul_pd(p0, t1);  // a₁
    p1 = _mm_mul_pd(p1, t1);
    q0 = _mm_mul_pd(_mm_sub_pd(q0, _mm_mul_pd(gg, p0)), t2);  // a₂
    q1 = _mm_mul_pd(_mm_sub_pd(q1, _mm_mul_pd(gg, p1)), t2);
    _mm_storeu_pd(x0, _mm_sub_pd(_mm_loadu_pd(x0), p0));
    _mm_storeu_pd(x0 + 2, _mm_sub_pd(_mm_loadu_pd(x0 + 2), p1));
    double* x1 = x0 + ldx;
    _mm_storeu_pd(x1, _mm_sub_pd(y0, _mm_add_pd(_mm_mul_pd(p0, w1), q0)));
    _mm_storeu_pd(x1 + 2, _mm_sub_pd(y1, _mm_add_pd(_mm_mul_pd(p1, w1), q1)));
    for (int c = 2; c < len; ++c) {
      double* xc = x0 + c * ldx;
      const __m128d e1 = _mm_set1_pd(v1[c]), e2 = _mm_set1_pd(v2[c - 1]);
      _mm_storeu_pd(
          xc, _mm_sub_pd(_mm_loadu_pd(xc), _mm_add_pd(_mm_mul_pd(p0, e1), _mm_mul_pd(q0, e2))));
      _mm_storeu_pd(xc + 2, _mm_sub_pd(_mm_loadu_pd(xc + 2),
                                       _mm_add_pd(_mm_mul_pd(p1, e1), _mm_mul_pd(q1, e2))));
    }
  }
#endif
  for (; i < rows; ++i) {
    double* x0 = X + i;
    double s1 = x0[0] + x0[ldx] * v1[1], s2 = x0[ldx];
    for (int c = 2; c < len; ++c) {
      s1 += x0[c * ldx] * v1[c];
      s2 += x0[c * ldx] * v2[c - 1];
    }
    const double a1 = tau1 * s1, a2 = tau2 * (s2 - g * a1);
    x0[0] -= a1;
    x0[ldx] -= a1 * v1[1] + a2;
    for (int c = 2; c < len; ++c) x0[c * ldx] -= a1 * v1[c] + a2 * v2[c - 1];
  }
}

/// Householder QR with column pivoting of the m×n block W (leading dimension ld): W Π = Q R.
/// Stops when the largest remaining column norm is ≤ max(absTol, relTol·(largest initial norm)),
/// and returns that numerical rank ρ. perm[i] is the original column now at position i; tau[i]
/// and the sub-diagonal of column i hold reflector i; R is the upper trapezoid of rows 0..ρ−1.
/// norm2 is scratch of length 2n.
inline int pivotedQr(double* W, int ld, int m, int n, double relTol, double absTol, int* perm,
                     double* tau, double* norm2) {
  for (int j = 0; j < n; ++j) perm[j] = j;
  const int steps = std::min(m, n);
  // Column norms are downdated after each reflector and recomputed when cancellation makes the
  // downdate inaccurate (as LAPACK's xLAQP2). norm2[n + c] keeps the norm at the last recompute.
  double* ref = norm2 + n;
  double first = 0.0;
  for (int c = 0; c < n; ++c) {
    const double s =
        Eigen::Map<const Eigen::VectorXd>(W + static_cast<long>(c) * ld, m).squaredNorm();
    norm2[c] = ref[c] = s;
    first = std::max(first, s);
  }
  first = std::sqrt(first);
  for (int j = 0; j < steps; ++j) {
    int best = j;
    for (int c = j + 1; c < n; ++c)
      if (norm2[c] > norm2[best]) best = c;
    const double norm = std::sqrt(std::max(norm2[best], 0.0));
    if (norm <= std::max(absTol, relTol * first) || norm == 0.0) {
      // Confirm with exact norms before declaring the rank.
      double exact = 0.0;
      for (int c = j; c < n; ++c) {
        const double s = Eigen::Map<const Eigen::VectorXd>(W + static_cast<long>(c) * ld + j, m - j)
                             .squaredNorm();
        norm2[c] = ref[c] = s;
        if (s > exact) {
          exact = s;
          best = c;
        }
      }
      if (std::sqrt(exact) <= std::max(absTol, relTol * first) || exact == 0.0) return j;
    }
    if (best != j) {
      std::swap_ranges(W + static_cast<long>(j) * ld, W + static_cast<long>(j) * ld + m,
                       W + static_cast<long>(best) * ld);
      std::swap(perm[j], perm[best]);
      std::swap(norm2[j], norm2[best]);
      std::swap(ref[j], ref[best]);
    }
    double* cj = W + static_cast<long>(j) * ld + j;
    tau[j] = makeReflector(cj, m - j);
    applyReflectorToColumns(cj, tau[j], W + static_cast<long>(j + 1) * ld + j, ld, m - j,
                            n - j - 1);
    for (int c = j + 1; c < n; ++c) {
      double* col = W + static_cast<long>(c) * ld;
      norm2[c] -= col[j] * col[j];
      if (norm2[c] <= 1e-8 * ref[c]) {
        const double s =
            m > j + 1 ? Eigen::Map<const Eigen::VectorXd>(col + j + 1, m - j - 1).squaredNorm()
                      : 0.0;
        norm2[c] = ref[c] = s;
      }
    }
  }
  return steps;
}

/// Y ← H₂ H₁ Y for two consecutive reflectors of a factorisation, on the `ncols` columns of
/// length len starting at W (leading dimension ld): H₁ = I − τ₁ u₁u₁ᵀ, u₁ = [1; v1[1..len)], and
/// H₂ = I − τ₂ u₂u₂ᵀ, u₂ = [0; 1; v2[1..len−1)], as two applyReflectorToColumns() calls give but
/// in one pass over each column for both products and one for both updates (with s₁ = u₁ᵀy,
/// s₂ = u₂ᵀy, a₁ = τ₁ s₁ and a₂ = τ₂ (s₂ − (u₁ᵀu₂) a₁), y ← y − a₁ u₁ − a₂ u₂). Two columns per
/// pass share the loads of v1 and v2 (SSE2 where available). len ≥ 2.
inline void applyTwoReflectorsToColumns(const double* v1, double tau1, const double* v2,
                                        double tau2, double* W, long ld, int len, int ncols) {
  if (ncols <= 0) return;
  double g = v1[1];  // u₁ᵀu₂
  for (int i = 2; i < len; ++i) g += v1[i] * v2[i - 1];
  const double* w2 = v2 - 1;  // w2[i] = v2[i − 1]: u₂'s entry in row i ≥ 2
  int c = 0;
#if defined(__SSE2__)
  for (; c + 2 <= ncols; c += 2) {
    double* a = W + c * ld;
    double* b = a + ld;
    __m128d a1 = _mm_setzero_pd(), a2 = a1, b1 = a1, b2 = a1;
    int i = 2;
    for (; i + 2 <= len; i += 2) {
      const __m128d p = _mm_loadu_pd(v1 + i), q = _mm_loadu_pd(w2 + i);
      const __m128d ya = _mm_loadu_pd(a + i), yb = _mm_loadu_pd(b + i);
      a1 = _mm_add_pd(a1, _mm_mul_pd(p, ya));
      a2 = _mm_add_pd(a2, _mm_mul_pd(q, ya));
      b1 = _mm_add_pd(b1, _mm_mul_pd(p, yb));
      b2 = _mm_add_pd(b2, _mm_mul_pd(q, yb));
    }
    double t[8];
    _mm_storeu_pd(t, a1);
    _mm_storeu_pd(t + 2, a2);
    _mm_storeu_pd(t + 4, b1);
    _mm_storeu_pd(t + 6, b2);
    double sa1 = a[0] + v1[1] * a[1] + (t[0] + t[1]), sa2 = a[1] + (t[2] + t[3]);
    double sb1 = b[0] + v1[1] * b[1] + (t[4] + t[5]), sb2 = b[1] + (t[6] + t[7]);
    for (; i < len; ++i) {
      sa1 += v1[i] * a[i];
      sa2 += w2[i] * a[i];
      sb1 += v1[i] * b[i];
      sb2 += w2[i] * b[i];
    }
    const double ea1 = tau1 * sa1, ea2 = tau2 * (sa2 - g * ea1);
    const double eb1 = tau1 * sb1, eb2 = tau2 * (sb2 - g * eb1);
    a[0] -= ea1;
    a[1] -= ea1 * v1[1] + ea2;
    b[0] -= eb1;
    b[1] -= eb1 * v1[1] + eb2;
    const __m128d A1 = _mm_set1_pd(ea1), A2 = _mm_set1_pd(ea2), B1 = _mm_set1_pd(eb1),
                  B2 = _mm_set1_pd(eb2);
    i = 2;
    for (; i + 2 <= len; i += 2) {
      const __m128d p = _mm_loadu_pd(v1 + i), q = _mm_loadu_pd(w2 + i);
      _mm_storeu_pd(
          a + i, _mm_sub_pd(_mm_loadu_pd(a + i), _mm_add_pd(_mm_mul_pd(A1, p), _mm_mul_pd(A2, q))));
      _mm_storeu_pd(
          b + i, _mm_sub_pd(_mm_loadu_pd(b + i), _mm_add_pd(_mm_mul_pd(B1, p), _mm_mul_pd(B2, q))));
    }
    for (; i < len; ++i) {
      a[i] -= ea1 * v1[i] + ea2 * w2[i];
      b[i] -= eb1 * v1[i] + eb2 * w2[i];
    }
  }
#endif
  for (; c < ncols; ++c) {
    double* a = W + c * ld;
    double s1 = a[0] + v1[1] * a[1], s2 = a[1];
    for (int i = 2; i < len; ++i) {
      s1 += v1[i] * a[i];
      s2 += w2[i] * a[i];
    }
    const double e1 = tau1 * s1, e2 = tau2 * (s2 - g * e1);
    a[0] -= e1;
    a[1] -= e1 * v1[1] + e2;
    for (int i = 2; i < len; ++i) a[i] -= e1 * v1[i] + e2 * w2[i];
  }
}

/// Householder QR of the m×n block W (leading dimension ld) that defers dependent columns:
/// W Π = Q R. Columns are examined in their order; one whose remainder (its norm after the
/// reflectors of the columns taken before it) is ≤ absTol is swapped with the last column not
/// examined yet and left out, as a row entering a working set is declared dependent by the
/// Givens update (so the rank can depend on the order where a column taken early is itself
/// close to the others: test DeferredQrLeavesOutTheColumnsWithinTheToleranceOfTheOnesTaken; the
/// elimination and the equality rows' QR keep pivotedQr()). Returns the
/// number ρ of columns taken; perm[i] is the original column now at position i (those from ρ on
/// are dependent, and every column has had all ρ reflectors applied, as pivotedQr() leaves
/// them); tau[i] and the sub-diagonal of column i hold reflector i; R is the upper trapezoid of
/// rows 0..ρ−1. For columns of comparable norm (unit-scaled rows), where max-norm pivoting is
/// not needed to decide the rank against an absolute tolerance: two reflectors per pass over the
/// columns to their right (applyTwoReflectorsToColumns()), about 40 % faster than pivotedQr() on
/// a 38 × 34 block.
inline int deferredQr(double* W, int ld, int m, int n, double absTol, int* perm, double* tau) {
  for (int j = 0; j < n; ++j) perm[j] = j;
  auto col = [&](int c) { return W + static_cast<long>(c) * ld; };
  auto swapColumns = [&](int a, int b) {
    std::swap_ranges(col(a), col(a) + m, col(b));
    std::swap(perm[a], perm[b]);
  };
  auto remainder = [&](int c) {  // column c's norm from row c on (c < m)
    return Eigen::Map<const Eigen::VectorXd>(col(c) + c, m - c).norm();
  };
  int end = n;  // columns [end, n) were found dependent
  int j = 0;
  while (j < end && j < m) {
    if (!(remainder(j) > absTol)) {
      swapColumns(j, --end);
      continue;
    }
    double* cj = col(j) + j;
    tau[j] = makeReflector(cj, m - j);
    // The next column, through reflector j, is its partner when independent; the columns found
    // dependent on the way, [end, before), have had reflector j already.
    const int before = end, k = j + 1;
    bool paired = false;
    while (k < end && k < m) {
      applyReflector(cj, tau[j], col(k) + j, m - j);
      if (remainder(k) > absTol) {
        paired = true;
        break;
      }
      swapColumns(k, --end);
    }
    if (!paired) {  // reflector j alone on the columns that have not had it
      if (k < end) applyReflectorToColumns(cj, tau[j], col(k) + j, ld, m - j, end - k);
      if (before < n) applyReflectorToColumns(cj, tau[j], col(before) + j, ld, m - j, n - before);
      j = k;
      continue;
    }
    double* ck = col(k) + k;
    tau[k] = makeReflector(ck, m - k);
    if (k + 1 < end)
      applyTwoReflectorsToColumns(cj, tau[j], ck, tau[k], col(k + 1) + j, ld, m - j, end - k - 1);
    if (before > end) applyReflectorToColumns(ck, tau[k], col(end) + k, ld, m - k, before - end);
    if (before < n)
      applyTwoReflectorsToColumns(cj, tau[j], ck, tau[k], col(before) + j, ld, m - j, n - before);
    j = k + 1;
  }
  return j;
}

/// y ← Qᵀ y for the first k reflectors of a factorised block (y has length m).
inline void applyQt(const double* W, int ld, int m, int k, const double* tau, double* y) {
  for (int j = 0; j < k; ++j)
    applyReflector(W + static_cast<long>(j) * ld + j, tau[j], y + j, m - j);
}

/// X ← Qᵀ X for the first k reflectors of a factorised block, X the m × ncols block at X
/// (leading dimension ldx): applyQt() on every column, one reflector at a time.
inline void applyQtToColumns(const double* W, int ld, int m, int k, const double* tau, double* X,
                             long ldx, int ncols) {
  for (int j = 0; j < k && ncols > 0; ++j)
    applyReflectorToColumns(W + static_cast<long>(j) * ld + j, tau[j], X + j, ldx, m - j, ncols);
}

/// X ← Q X for the first k reflectors of a factorised block (backward: reflector k−1 first), X
/// the m × ncols block at X (leading dimension ldx). With X = [0; I] on entry, backward
/// accumulation of Q's trailing columns: reflector j touches rows j.. only.
inline void applyQToColumns(const double* W, int ld, int m, int k, const double* tau, double* X,
                            long ldx, int ncols) {
  for (int j = k - 1; j >= 0 && ncols > 0; --j)
    applyReflectorToColumns(W + static_cast<long>(j) * ld + j, tau[j], X + j, ldx, m - j, ncols);
}

/// y ← Q y for the first k reflectors of a factorised block (y has length m).
inline void applyQ(const double* W, int ld, int m, int k, const double* tau, double* y) {
  for (int j = k - 1; j >= 0; --j)
    applyReflector(W + static_cast<long>(j) * ld + j, tau[j], y + j, m - j);
}

/// X ← X Q for the first k reflectors of a factorised block (m = its number of rows): every row
/// x of the rows×m block X (leading dimension ldx) becomes (Qᵀ xᵀ)ᵀ, as applyQt does to one
/// vector, but for all rows at once (applyReflectorToRows()).
inline void applyQtToRows(const double* W, int ld, int m, int k, const double* tau, double* X,
                          int ldx, int rows) {
  int j = 0;
  for (; j + 1 < k && m - j >= 2; j += 2)
    applyTwoReflectorsToRows(W + static_cast<long>(j) * ld + j, tau[j],
                             W + static_cast<long>(j + 1) * ld + j + 1, tau[j + 1],
                             X + static_cast<long>(j) * ldx, ldx, rows, m - j);
  for (; j < k; ++j)
    applyReflectorToRows(W + static_cast<long>(j) * ld + j, tau[j], X + static_cast<long>(j) * ldx,
                         ldx, rows, m - j);
}

/// Solves R x = y in place (R upper triangular ρ×ρ, leading dimension ld).
inline void solveUpper(const double* R, int ld, int rho, double* y) {
  for (int i = rho - 1; i >= 0; --i) {
    double s = y[i];
    for (int c = i + 1; c < rho; ++c) s -= R[i + static_cast<long>(c) * ld] * y[c];
    y[i] = s / R[i + static_cast<long>(i) * ld];
  }
}

/// Solves Rᵀ x = y in place (R upper triangular ρ×ρ, leading dimension ld).
inline void solveUpperT(const double* R, int ld, int rho, double* y) {
  for (int i = 0; i < rho; ++i) {
    const double* col = R + static_cast<long>(i) * ld;
    double s = y[i];
    for (int r = 0; r < i; ++r) s -= col[r] * y[r];
    y[i] = s / col[i];
  }
}

/// Complete orthogonal decomposition, second half: right reflectors P_i (i = ρ−1 … 0) that zero the
/// columns ρ..n−1 of the ρ×n upper trapezoid [R11 R12] in place, leaving [T 0] with T upper
/// triangular: [R11 R12] = [T 0] Yᵀ, Y = P_{ρ−1}⋯P_0. The tail of P_i is stored in row i,
/// columns ρ..n−1; its τ in tauZ[i]. tmp is scratch of length n.
inline void rzFactor(double* W, int ld, int rho, int n, double* tauZ, double* tmp) {
  const int tail = n - rho;
  for (int i = rho - 1; i >= 0; --i) {
    tmp[0] = W[i + static_cast<long>(i) * ld];
    for (int c = 0; c < tail; ++c) tmp[1 + c] = W[i + static_cast<long>(rho + c) * ld];
    const double t = makeReflector(tmp, tail + 1);
    tauZ[i] = t;
    W[i + static_cast<long>(i) * ld] = tmp[0];
    for (int c = 0; c < tail; ++c) W[i + static_cast<long>(rho + c) * ld] = tmp[1 + c];
    if (t == 0.0) continue;
    for (int r = 0; r < i; ++r) {
      double s = W[r + static_cast<long>(i) * ld];
      for (int c = 0; c < tail; ++c) s += tmp[1 + c] * W[r + static_cast<long>(rho + c) * ld];
      s *= t;
      W[r + static_cast<long>(i) * ld] -= s;
      for (int c = 0; c < tail; ++c) W[r + static_cast<long>(rho + c) * ld] -= s * tmp[1 + c];
    }
  }
}

/// Applies P_i (from rzFactor) to a vector y of length n: components i and ρ..n−1.
inline void applyRzReflector(const double* W, int ld, int rho, int n, double tau, int i,
                             double* y) {
  if (tau == 0.0) return;
  double s = y[i];
  for (int c = rho; c < n; ++c) s += W[i + static_cast<long>(c) * ld] * y[c];
  s *= tau;
  y[i] -= s;
  for (int c = rho; c < n; ++c) y[c] -= s * W[i + static_cast<long>(c) * ld];
}

/// Least-norm least-squares solution of min ‖K s − rhs‖ for the m×k block K (destroyed), with
/// numerical rank decided at relTol·(largest column norm). rhs (length m) is destroyed; sol gets
/// k entries. Scratch: perm, tau, tauZ, tmp of length ≥ max(m, k) + 1, norm2 of 2k. Returns the
/// rank.
inline int minNormSolve(double* K, int ld, int m, int k, double relTol, double* rhs, double* sol,
                        int* perm, double* tau, double* tauZ, double* norm2, double* tmp) {
  if (k == 0) return 0;
  if (m == 0)
    for (int i = 0; i < k; ++i) perm[i] = i;
  const int rho = m > 0 ? pivotedQr(K, ld, m, k, relTol, 0.0, perm, tau, norm2) : 0;
  applyQt(K, ld, m, rho, tau, rhs);
  const bool trapezoid = rho < k && rho > 0;
  if (trapezoid) rzFactor(K, ld, rho, k, tauZ, tmp);
  for (int i = 0; i < rho; ++i) tmp[i] = rhs[i];
  solveUpper(K, ld, rho, tmp);
  for (int i = rho; i < k; ++i) tmp[i] = 0.0;
  if (trapezoid)
    for (int i = 0; i < rho; ++i) applyRzReflector(K, ld, rho, k, tauZ[i], i, tmp);
  for (int i = 0; i < k; ++i) sol[perm[i]] = tmp[i];
  return rho;
}

}  // namespace mocca::qp::detail
