#pragma once
// Givens-rotation kernels shared by the cascade's working-set updates and the dual solver
// (internal to mocca_qp): a rotation's norm, two columns rotated, a column deleted from a
// triangular factor.

#include <algorithm>
#include <cmath>

namespace mocca::qp::detail {

/// √(a² + b²) for a Givens rotation. The squares of the factors' entries cannot overflow
/// (|a|, |b| < 1e154 by far); std::hypot, which guards against that at every call, took 5 % of a
/// cold solve. Where the squares underflow, hypot decides.
inline double givensNorm(double a, double b) {
  const double h = std::sqrt(a * a + b * b);
  return h > 1e-150 ? h : std::hypot(a, b);
}

/// (a, b) ← (c a + s b, −s a + c b) entry by entry: one Givens rotation of two columns of length
/// len (of an orthogonal factor, or of a product with it that follows the same rotations).
inline void rotateColumns(double* a, double* b, int len, double c, double s) {
  for (int e = 0; e < len; ++e) {
    const double x = a[e], y = b[e];
    a[e] = c * x + s * y;
    b[e] = -s * x + c * y;
  }
}

/// Deletes column l of the q × q upper-triangular R (column-major, leading dimension ldR): the
/// later columns move one to the left, and Givens rotations of rows (c, c + 1), c = l … q − 2,
/// restore the triangle; the columns c, c + 1 of Q (length len, leading dimension ldQ) follow
/// each rotation, so that Q R keeps the other columns. R is then (q − 1) × (q − 1).
inline void deleteTriangularColumn(double* R, long ldR, int q, int l, double* Q, long ldQ,
                                   int len) {
  for (int c = l; c + 1 < q; ++c)
    std::copy(R + (c + 1) * ldR, R + (c + 1) * ldR + c + 2, R + c * ldR);
  for (int c = l; c + 1 < q; ++c) {
    double* rc = R + c * ldR;
    const double a = rc[c], b = rc[c + 1];
    if (b == 0.0) continue;
    const double h = givensNorm(a, b), cs = a / h, sn = b / h;
    rc[c] = h;
    rc[c + 1] = 0.0;
    for (int e = c + 1; e + 1 < q; ++e) {
      double* re = R + e * ldR;
      const double x = re[c], y = re[c + 1];
      re[c] = cs * x + sn * y;
      re[c + 1] = -sn * x + cs * y;
    }
    rotateColumns(Q + c * ldQ, Q + (c + 1) * ldQ, len, cs, sn);
  }
}

}  // namespace mocca::qp::detail
