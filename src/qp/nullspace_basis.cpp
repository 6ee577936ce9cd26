// The nullspace basis Z with its deferred reflectors (nullspace_basis.hpp; docs/qp.md,
// "Deferred eliminations"): projections onto Z, Z z, forming Z, and the levels' eliminations.
#include "nullspace_basis.hpp"

#include <algorithm>
#include <cmath>

#include "householder.hpp"

namespace mocca::qp::detail {

NullspaceBasis::NullspaceBasis(int dim) : n(dim) {
  const int nn = std::max(dim, 1);
  Z.setZero(nn, nn);
  V.setZero(nn, nn);
  pendingQ_.setZero(nn, nn);
  newBase_.setZero(nn, nn);
  tau.setZero(nn);
  baseCoords_.setZero(nn);
  reset();
}

void NullspaceBasis::projectSparse(const int* idx, const double* val, int nnz, double* out,
                                   int stride) const {
  const int cols = rBase;
  const long ldZ = Z.rows();
  // Four columns per pass: four independent sums (each in the order of one column alone), so
  // the additions' latency overlaps instead of chaining through one accumulator.
  int c = 0;
  for (; c + 4 <= cols; c += 4) {
    const double* z0 = Z.data() + (zOff + c) * ldZ;
    const double* z1 = z0 + ldZ;
    const double* z2 = z1 + ldZ;
    const double* z3 = z2 + ldZ;
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
    for (int t = 0; t < nnz; ++t) {
      const int i = idx[t];
      const double w = val[t];
      a0 += w * z0[i];
      a1 += w * z1[i];
      a2 += w * z2[i];
      a3 += w * z3[i];
    }
    double* o = out + static_cast<long>(c) * stride;
    o[0] = a0;
    o[stride] = a1;
    o[2L * stride] = a2;
    o[3L * stride] = a3;
  }
  for (; c < cols; ++c) {
    const double* zc = Z.data() + (zOff + c) * ldZ;
    double acc = 0.0;
    for (int t = 0; t < nnz; ++t) acc += val[t] * zc[idx[t]];
    out[static_cast<long>(c) * stride] = acc;
  }
}

void NullspaceBasis::projectRow(const double* dense, int nnz, const int* idx, const double* val,
                                double* out) const {
  const int R0 = rBase;
  if (identity) {
    std::copy(dense, dense + n, out);
  } else if (nnz >= 0) {
    projectSparse(idx, val, nnz, out, 1);
  } else {
    Eigen::Map<Eigen::VectorXd>(out, R0).noalias() =
        Z.middleCols(zOff, R0).transpose() * Eigen::Map<const Eigen::VectorXd>(dense, n);
  }
  if (nPend > 0) {
    applyQt(V.data(), static_cast<int>(V.rows()), R0, nPend, tau.data(), out);
    std::copy(out + nPend, out + R0, out);
  }
}

void NullspaceBasis::finishRows(double* X, long ldX, int m) const {
  if (nPend == 0 || m == 0) return;
  applyQtToRows(V.data(), static_cast<int>(V.rows()), rBase, nPend, tau.data(), X,
                static_cast<int>(ldX), m);
  for (int c = 0; c < r; ++c) {
    const double* src = X + (nPend + c) * ldX;
    std::copy(src, src + m, X + c * ldX);
  }
}

void NullspaceBasis::applyZ(const double* z, double* out) {
  const int R0 = rBase;
  const double* y = z;
  if (nPend > 0) {
    // y = Q [0; z] in base coordinates.
    std::fill(baseCoords_.data(), baseCoords_.data() + nPend, 0.0);
    std::copy(z, z + r, baseCoords_.data() + nPend);
    applyQ(V.data(), static_cast<int>(V.rows()), R0, nPend, tau.data(), baseCoords_.data());
    y = baseCoords_.data();
  }
  Eigen::Map<Eigen::VectorXd> o(out, n);
  if (identity)
    o = Eigen::Map<const Eigen::VectorXd>(y, n);
  else
    o.noalias() = Z.middleCols(zOff, R0) * Eigen::Map<const Eigen::VectorXd>(y, R0);
}

double NullspaceBasis::pendingExtra(int nnz) const {
  // Flops: through the pending reflectors a row costs 4 Σᵢ (R₀ − i) besides its product with the
  // base; with Z formed, its product with Z alone.
  if (nPend == 0) return 0.0;
  const double R0 = rBase, S = nPend, len = nnz >= 0 ? nnz : n;
  return 4.0 * (S * R0 - S * (S - 1.0) / 2.0) + (identity ? 0.0 : 2.0 * len * R0) - 2.0 * len * r;
}

double NullspaceBasis::materialiseCost() const {
  // Backward accumulation: one pass of the reflectors per column of Z, then the product with an
  // explicit base.
  const double R0 = rBase, S = nPend, rr = r;
  return 4.0 * (S * R0 - S * (S - 1.0) / 2.0) * rr + (identity ? 0.0 : 2.0 * n * R0 * rr);
}

void NullspaceBasis::materialise() {
  const int R0 = rBase, S = nPend;
  if (S == 0) return;
  if (r > 0) {
    // W = Q[:, S:] = H_0 ⋯ H_{S−1} [0; I] (R₀ × r), by backward accumulation; with the identity
    // base it is Z, formed in Z's columns [S, S + r).
    double* W = identity ? Z.data() + static_cast<long>(S) * Z.rows() : pendingQ_.data();
    const long ldW = identity ? Z.rows() : pendingQ_.rows();
    for (int c = 0; c < r; ++c) {
      double* w = W + c * ldW;
      std::fill(w, w + R0, 0.0);
      w[S + c] = 1.0;
    }
    applyQToColumns(V.data(), static_cast<int>(V.rows()), R0, S, tau.data(), W, ldW, r);
    if (identity) {
      zOff = S;
    } else {
      newBase_.topLeftCorner(n, r).noalias() =
          Z.middleCols(zOff, R0) * pendingQ_.topLeftCorner(R0, r);
      Z.middleCols(zOff + S, r) = newBase_.topLeftCorner(n, r);
      zOff += S;
    }
  }
  identity = false;
  rBase = r;
  nPend = 0;
}

void NullspaceBasis::eliminate(const double* N, int ldN, const double* tauN, int rho) {
  const int keep = r - rho;
  if (rho > 0 && keep > 0) {
    const int S = nPend;
    const long ldV = V.rows();
    for (int c = 0; c < rho; ++c) {
      const double* src = N + static_cast<long>(c) * ldN;
      std::copy(src + c + 1, src + r, V.data() + (S + c) * ldV + S + c + 1);
      tau[S + c] = tauN[c];
    }
    nPend += rho;
    r -= rho;
  } else if (rho > 0) {
    clear();
  }
}

}  // namespace mocca::qp::detail
