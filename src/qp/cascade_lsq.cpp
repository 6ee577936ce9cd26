// Cascade (cascade.hpp): the least-norm least-squares steps of the active-set iterations.
#include "cascade.hpp"

#include <algorithm>
#include <cmath>

#include "householder.hpp"

namespace mocca::qp::detail {

// min_q ½‖K q + e‖² with the least norm for a wide K (mB < kdim), from the QR of Kᵀ with column
// pivoting, i.e. of K's rows: Kᵀ Π = Q [R; 0], R = [R₁₁ R₁₂] of rank ρ. With q = Q [y; 0] the
// residual is Π [R₁₁ᵀ; R₁₂ᵀ] y + e: y = −R₁₁⁻ᵀ (Πᵀe) when K has full row rank (ρ = mB), else the
// least squares of the mB × ρ matrix [R₁₁ᵀ; R₁₂ᵀ] (full column rank). Fewer and longer
// reflector products than the QR of K and its RZ step; the rank is decided on K's rows.
void Cascade::minNormLsqWide(int mB, int kdim) {
  const int ldS = static_cast<int>(lsqSorted_.rows());
  double* Kt = lsqSorted_.data();
  lsqSorted_.topLeftCorner(kdim, mB) = lsqMatrix_.topLeftCorner(mB, kdim).transpose();
  const int rho = pivotedQr(Kt, ldS, kdim, mB, options.lsqRankTol, 0.0, lsqPerm_.data(),
                            lsqTau_.data(), columnNorms_.data());
  lsqRank_ = rho;
  double* y = lsqSolution_.data();
  for (int i = 0; i < mB; ++i) work_[i] = -lsqResidual_[lsqPerm_[i]];  // −Πᵀe
  if (rho == mB) {
    for (int i = 0; i < rho; ++i) y[i] = work_[i];
    solveUpperT(Kt, ldS, rho, y);
  } else if (rho > 0) {
    // M = [R₁₁ᵀ; R₁₂ᵀ] into lsqMatrix_ (free now): M(i, c) = R(c, i).
    double* M = lsqMatrix_.data();
    const int ldK = static_cast<int>(lsqMatrix_.rows());
    for (int c = 0; c < rho; ++c)
      for (int i = 0; i < mB; ++i)
        M[i + static_cast<long>(c) * ldK] = i >= c ? Kt[c + static_cast<long>(i) * ldS] : 0.0;
    const int rm =
        pivotedQr(M, ldK, mB, rho, 0.0, 0.0, rowOrder_.data(), rzTau_.data(), columnNorms_.data());
    applyQt(M, ldK, mB, rm, rzTau_.data(), work_.data());
    solveUpper(M, ldK, rm, work_.data());
    for (int i = 0; i < rho; ++i) y[i] = 0.0;
    for (int i = 0; i < rm; ++i) y[rowOrder_[i]] = work_[i];
  }
  stepQ2_.head(kdim).setZero();
  for (int i = 0; i < rho; ++i) stepQ2_[i] = y[i];
  applyQ(Kt, ldS, kdim, rho, lsqTau_.data(), stepQ2_.data());
}

// min_q ½‖K q + e‖² + hᵀq with the least norm, K = lsqMatrix_(0:mB, 0:kdim), e = lsqResidual_, h =
// linearQ2_. Returns true when h has a component along the nullspace of K (the objective is
// unbounded along a zero-curvature ray); stepQ2_ is then that descent direction.
bool Cascade::minNormLsq(int mB, int kdim, bool hasLinear, double rayTol) {
  lsqRank_ = 0;
  if (kdim == 0) return false;
  if (!hasLinear && mB > 0 && mB < kdim) {
    minNormLsqWide(mB, kdim);
    return false;
  }
  double* K = lsqMatrix_.data();
  const int ld = static_cast<int>(lsqMatrix_.rows());
  if (mB == 0)
    for (int i = 0; i < kdim; ++i) lsqPerm_[i] = i;
  const int rho = mB > 0 ? pivotedQr(K, ld, mB, kdim, options.lsqRankTol, 0.0, lsqPerm_.data(),
                                     lsqTau_.data(), columnNorms_.data())
                         : 0;
  lsqRank_ = rho;
  applyQt(K, ld, mB, rho, lsqTau_.data(), lsqResidual_.data());
  const bool trapezoid = rho < kdim && rho > 0;
  if (trapezoid) rzFactor(K, ld, rho, kdim, rzTau_.data(), work_.data());
  double* w = lsqSolution_.data();
  bool ray = false;
  if (hasLinear) {
    for (int i = 0; i < kdim; ++i) linearRz_[i] = linearQ2_[lsqPerm_[i]];
    if (trapezoid)
      for (int i = rho - 1; i >= 0; --i)
        applyRzReflector(K, ld, rho, kdim, rzTau_[i], i, linearRz_.data());
    double nullPart = 0.0;
    for (int i = rho; i < kdim; ++i) nullPart = std::max(nullPart, std::abs(linearRz_[i]));
    if (nullPart > rayTol) {
      ray = true;
      for (int i = 0; i < rho; ++i) w[i] = 0.0;
      for (int i = rho; i < kdim; ++i) w[i] = -linearRz_[i];
    } else {
      for (int i = 0; i < rho; ++i) work_[i] = linearRz_[i];
      solveUpperT(K, ld, rho, work_.data());
      for (int i = 0; i < rho; ++i) w[i] = -(lsqResidual_[i] + work_[i]);
      solveUpper(K, ld, rho, w);
      for (int i = rho; i < kdim; ++i) w[i] = 0.0;
    }
  } else {
    for (int i = 0; i < rho; ++i) w[i] = -lsqResidual_[i];
    solveUpper(K, ld, rho, w);
    for (int i = rho; i < kdim; ++i) w[i] = 0.0;
  }
  if (trapezoid)
    for (int i = 0; i < rho; ++i) applyRzReflector(K, ld, rho, kdim, rzTau_[i], i, w);
  for (int i = 0; i < kdim; ++i) stepQ2_[lsqPerm_[i]] = w[i];
  return ray;
}

// W ← H₀ ⋯ H_{ρ−1} W for W = [0; I] (r × (r − ρ)), the reflectors of ws_.N/ws_.tau: Q₂ by
// backward accumulation (W must hold [0; I] on entry). Out of line: inlined into the iterations,
// the kernel cost a warm bench hqp solve 2 µs (25.8 → 27.8 µs, three alternated runs).
void Cascade::accumulateQ2(int r, int rho, Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>> W) {
  applyQToColumns(ws_.N.data(), static_cast<int>(ws_.N.rows()), r, rho, ws_.tau.data(), W.data(),
                  W.outerStride(), r - rho);
}

}  // namespace mocca::qp::detail
