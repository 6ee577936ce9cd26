// Cascade (cascade.hpp): the nullspace basis Z with its deferred reflectors (docs/qp.md,
// "Deferred eliminations"): projections onto Z, Z z, forming Z, and the levels' eliminations.
#include "cascade.hpp"

#include <algorithm>
#include <cmath>

#include "householder.hpp"

namespace mocca::qp::detail {

void Cascade::projectSparse(const int* idx, const double* val, int nnz, double* out,
                            int stride) const {
  const int r = rBase_;
  const long ldZ = Z_.rows();
  // Four columns per pass: four independent sums (each in the order of one column alone), so
  // the additions' latency overlaps instead of chaining through one accumulator.
  int c = 0;
  for (; c + 4 <= r; c += 4) {
    const double* z0 = Z_.data() + (zOff_ + c) * ldZ;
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
  for (; c < r; ++c) {
    const double* zc = Z_.data() + (zOff_ + c) * ldZ;
    double acc = 0.0;
    for (int t = 0; t < nnz; ++t) acc += val[t] * zc[idx[t]];
    out[static_cast<long>(c) * stride] = acc;
  }
}

void Cascade::projectRow(const double* dense, int nnz, const int* idx, const double* val,
                         double* out) const {
  const int R0 = rBase_;
  if (zIdentity_) {
    std::copy(dense, dense + n_, out);
  } else if (nnz >= 0) {
    projectSparse(idx, val, nnz, out, 1);
  } else {
    Eigen::Map<Eigen::VectorXd>(out, R0).noalias() =
        Z_.middleCols(zOff_, R0).transpose() * Eigen::Map<const Eigen::VectorXd>(dense, n_);
  }
  if (nPend_ > 0) {
    applyQt(pendingV_.data(), static_cast<int>(pendingV_.rows()), R0, nPend_, pendingTau_.data(), out);
    std::copy(out + nPend_, out + R0, out);
  }
}

void Cascade::finishRows(double* X, long ldX, int m) const {
  if (nPend_ == 0 || m == 0) return;
  applyQtToRows(pendingV_.data(), static_cast<int>(pendingV_.rows()), rBase_, nPend_, pendingTau_.data(), X,
                static_cast<int>(ldX), m);
  for (int c = 0; c < r_; ++c) {
    const double* src = X + (nPend_ + c) * ldX;
    std::copy(src, src + m, X + c * ldX);
  }
}

void Cascade::applyZ(const double* z, double* out) {
  const int R0 = rBase_;
  const double* y = z;
  if (nPend_ > 0) {
    // y = Q [0; z] in base coordinates.
    std::fill(baseCoords_.data(), baseCoords_.data() + nPend_, 0.0);
    std::copy(z, z + r_, baseCoords_.data() + nPend_);
    applyQ(pendingV_.data(), static_cast<int>(pendingV_.rows()), R0, nPend_, pendingTau_.data(), baseCoords_.data());
    y = baseCoords_.data();
  }
  Eigen::Map<Eigen::VectorXd> o(out, n_);
  if (zIdentity_)
    o = Eigen::Map<const Eigen::VectorXd>(y, n_);
  else
    o.noalias() = Z_.middleCols(zOff_, R0) * Eigen::Map<const Eigen::VectorXd>(y, R0);
}

double Cascade::pendingExtra(int nnz) const {
  // Flops: through the pending reflectors a row costs 4 Σᵢ (R₀ − i) besides its product with the
  // base; with Z formed, its product with Z alone.
  if (nPend_ == 0) return 0.0;
  const double R0 = rBase_, S = nPend_, len = nnz >= 0 ? nnz : n_;
  return 4.0 * (S * R0 - S * (S - 1.0) / 2.0) + (zIdentity_ ? 0.0 : 2.0 * len * R0) -
         2.0 * len * r_;
}

double Cascade::materialiseCost() const {
  // Backward accumulation: one pass of the reflectors per column of Z, then the product with an
  // explicit base.
  const double R0 = rBase_, S = nPend_, r = r_;
  return 4.0 * (S * R0 - S * (S - 1.0) / 2.0) * r + (zIdentity_ ? 0.0 : 2.0 * n_ * R0 * r);
}

double Cascade::startExtra(int mEq, int iEnd, const RowState* guess) const {
  double extra = 0.0;
  for (int i = 0; i < mEq; ++i) extra += pendingExtra(aeNnz_[eqRow_[i]]);
  if (guess != nullptr)
    for (int j = 0; j < iEnd; ++j)
      if (guess[j] != 0 && fixed_[j] == 0) extra += pendingExtra(ciNnz_[j]);
  return extra;
}

void Cascade::materialise() {
  const int R0 = rBase_, S = nPend_, r = r_;
  if (S == 0) return;
  if (r > 0) {
    // W = Q[:, S:] = H_0 ⋯ H_{S−1} [0; I] (R₀ × r), by backward accumulation; with the identity
    // base it is Z, formed in Z_'s columns [S, S + r).
    double* W = zIdentity_ ? Z_.data() + static_cast<long>(S) * Z_.rows() : Wm_.data();
    const long ldW = zIdentity_ ? Z_.rows() : Wm_.rows();
    for (int c = 0; c < r; ++c) {
      double* w = W + c * ldW;
      std::fill(w, w + R0, 0.0);
      w[S + c] = 1.0;
    }
    applyQToColumns(pendingV_.data(), static_cast<int>(pendingV_.rows()), R0, S, pendingTau_.data(), W, ldW, r);
    if (zIdentity_) {
      zOff_ = S;
    } else {
      Pm_.topLeftCorner(n_, r).noalias() = Z_.middleCols(zOff_, R0) * Wm_.topLeftCorner(R0, r);
      Z_.middleCols(zOff_ + S, r) = Pm_.topLeftCorner(n_, r);
      zOff_ += S;
    }
  }
  zIdentity_ = false;
  rBase_ = r;
  nPend_ = 0;
}

// Shrinks the nullspace basis by this level's equality rows and the inequality rows it fixes:
// Z ← Z Q₂ with (rows · Z)ᵀ Π = Q R.
void Cascade::eliminate(int k, LevelReport& rep) {
  const int m = mEqRows_;  // the stage's non-zero equality rows, eqRow_[0..m)
  const int r = r_;
  if ((m == 0 && nFix_ == 0 && k != linearLevel) || r == 0) return;
  // The inequality rows this level fixes are held at their side by the levels below.
  for (int f = 0; f < nFix_; ++f) {
    const int j = fixList_[f];
    fixed_[j] = state_[j] > 0 ? 1 : -1;
    fixLambda_[j] = lambda_[j];
  }
  if (fixesAll_ && k != linearLevel) {
    r_ = rBase_ = nPend_ = 0;  // no freedom left: Z is not needed any more
    zIdentity_ = false;
    rep.rank = r;
    return;
  }
  const int ldN = static_cast<int>(ws_.N.rows());
  int rho = 0;
  if (presetRank_ >= 0) {
    rho = presetRank_;  // the stage's direct step factorised exactly these rows (nothing fixed)
  } else if (savedRank_ >= 0 && nFix_ == 0 && k != linearLevel) {
    // The stage factorised exactly these rows before its iterations (and fixed no other row).
    rho = savedRank_;
    ws_.N.topLeftCorner(r, m) = eqQr_.topLeftCorner(r, m);
    ws_.tau.head(rho) = eqTau_.head(rho);
  } else {
    int cols = 0;
    // The projected rows A_i Z are still in B_ (rows 0..m of this stage, weighted by √w; zero
    // where the projection was negligible, which the rank decision below would not pick either).
    for (int i = 0; i < m; ++i) {
      const int e = eqRow_[i];
      ws_.N.col(cols).head(r) = B_.row(i).head(r).transpose() / (sqrtWe[e] * aeNorm_[e]);
      ++cols;
    }
    // A linear term is part of the level's value too: the optimal set keeps cᵀx (c ⟂ the rows).
    if (k == linearLevel) {
      const double cn = linear.norm();
      if (cn > 0.0) {
        projectRow(linear.data(), -1, nullptr, nullptr, ws_.N.col(cols).data());
        ws_.N.col(cols).head(r) /= cn;
        ++cols;
      }
    }
    // The inequality rows this level fixed (projected and scaled during the stage).
    for (int f = 0; f < nFix_; ++f) {
      const int j = fixList_[f];
      ws_.N.col(cols).head(r) = CZt_.col(j).head(r) / czNorm_[j];
      ++cols;
    }
    rho = cols > 0 ? pivotedQr(ws_.N.data(), ldN, r, cols, 0.0, options.rankTol, ws_.perm.data(),
                               ws_.tau.data(), norm2_.data())
                   : 0;
  }
  // Z ← Z Q₂ (n × (r − ρ)), deferred: the ρ reflectors join the pending ones (acting on base
  // coordinates [S, R₀), S = nPend_), applied to the rows later levels project, and to Z when
  // a stage forms it (materialise()). No freedom left: Z is not needed any more.
  const int keep = r - rho;
  if (rho > 0 && keep > 0) {
    const int S = nPend_;
    const long ldV = pendingV_.rows();
    for (int c = 0; c < rho; ++c) {
      const double* src = ws_.N.data() + static_cast<long>(c) * ldN;
      std::copy(src + c + 1, src + r, pendingV_.data() + (S + c) * ldV + S + c + 1);
      pendingTau_[S + c] = ws_.tau[c];
    }
    nPend_ += rho;
    r_ -= rho;
  } else if (rho > 0) {
    r_ = rBase_ = nPend_ = 0;
    zIdentity_ = false;
  }
  rep.rank = rho;
}

}  // namespace mocca::qp::detail
