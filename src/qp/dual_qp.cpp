#include "dual_qp.hpp"

#include "givens.hpp"
#include "householder.hpp"

#include <cmath>
#include <limits>

namespace mocca::qp::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// How far (in tolerances) a row found dependent on the rows taken may stay outside its interval.
constexpr double kPassedOver = 10.0;
}  // namespace

DualQp::DualQp(int maxN, int maxRows)
    : maxN_(maxN),
      maxRows_(maxRows),
      J_(maxN, maxN),
      R_(maxN, maxN),
      z_(maxN),
      projected_(maxN),
      primalStep_(maxN),
      multiplierStep_(maxN),
      multipliers_(maxN + 1),
      rowValue_(maxRows),
      rowNorm_(maxRows),
      entering_(maxN),
      activeRow_(maxN + 1),
      activeSide_(maxN + 1),
      rowPart_(maxRows, RowPart::kOpen) {}

void DualQp::drop(int l, int n) {
  rowPart_[activeRow_[l]] = RowPart::kOpen;
  for (int c = l; c + 1 < numActive_; ++c) {
    multipliers_[c] = multipliers_[c + 1];
    activeRow_[c] = activeRow_[c + 1];
    activeSide_[c] = activeSide_[c + 1];
  }
  // J's columns follow the rotations, so that Jᵀ N_A stays [R; 0].
  deleteTriangularColumn(R_.data(), R_.rows(), numActive_, l, J_.data(), J_.rows(), n);
  --numActive_;
}

bool DualQp::factorise(int n, const double* H, int ldH) {
  // H = L Lᵀ (L in R_'s lower triangle, which the solve overwrites with R later).
  double diagMax = 0.0;
  for (int i = 0; i < n; ++i) diagMax = std::max(diagMax, H[i + static_cast<long>(i) * ldH]);
  if (!(diagMax > 0.0) || !std::isfinite(diagMax)) return false;
  // Right-looking, by columns (contiguous): column k is scaled, then subtracted from the later
  // columns' lower parts.
  for (int j = 0; j < n; ++j)
    R_.col(j).segment(j, n - j) =
        Eigen::Map<const Eigen::VectorXd>(H + j + static_cast<long>(j) * ldH, n - j);
  for (int k = 0; k < n; ++k) {
    const double s = R_(k, k);
    // A pivot lost to rounding against the largest diagonal entry: not positive definite.
    if (!(s > 1e-14 * diagMax)) return false;
    const double lkk = std::sqrt(s);
    R_(k, k) = lkk;
    R_.col(k).segment(k + 1, n - k - 1) *= 1.0 / lkk;
    for (int j = k + 1; j < n; ++j)
      R_.col(j).segment(j, n - j) -= R_(j, k) * R_.col(k).segment(j, n - j);
  }
  // J = L⁻ᵀ (upper triangular), column by column: Lᵀ J_k = e_k.
  for (int k = 0; k < n; ++k) {
    double* Jk = &J_(0, k);
    for (int i = k + 1; i < n; ++i) Jk[i] = 0.0;
    Jk[k] = 1.0 / R_(k, k);
    for (int i = k - 1; i >= 0; --i) {
      double s = 0.0;
      for (int p = i + 1; p <= k; ++p) s += R_(p, i) * Jk[p];
      Jk[i] = -s / R_(i, i);
    }
  }
  return true;
}

SolveStatus DualQp::solve(int n, int m, const double* H, int ldH, const double* g, const double* N,
                          int ldN, const double* c, const double* lo, const double* hi,
                          const double* tol, int maxIterations) {
  numActive_ = 0;
  iterations_ = 0;
  if (n < 0 || m < 0 || n > maxN_ || m > maxRows_) return SolveStatus::kBadInput;
  if (n == 0) return SolveStatus::kOptimal;
  // Every entry the method reads must be finite (a NaN compares false: a row with one would pass
  // as met), and every interval non-empty with a finite side where it is bounded.
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(g[i])) return SolveStatus::kBadInput;
  for (int j = 0; j < m; ++j) {
    if (!std::isfinite(c[j]) || !(tol[j] >= 0.0) || !std::isfinite(tol[j])) {
      return SolveStatus::kBadInput;
    }
    if (std::isnan(lo[j]) || std::isnan(hi[j]) || lo[j] > hi[j] || lo[j] == kInf ||
        hi[j] == -kInf) {
      return SolveStatus::kBadInput;
    }
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(N[i + static_cast<long>(j) * ldN])) return SolveStatus::kBadInput;
  }
  if (!factorise(n, H, ldH)) return SolveStatus::kBadInput;
  auto J = J_.topLeftCorner(n, n);
  Eigen::Map<const Eigen::VectorXd> gv(g, n);
  Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> Nm(N, n, m, Eigen::OuterStride<>(ldN));
  // Unconstrained minimum z = −H⁻¹ g = −J Jᵀ g.
  projected_.head(n).noalias() = J.transpose() * gv;
  z_.head(n).noalias() = J * projected_.head(n);  // a negated product would need a heap temporary
  z_.head(n) = -z_.head(n);
  for (int j = 0; j < m; ++j) {
    rowNorm_[j] = Nm.col(j).norm();
    rowPart_[j] = RowPart::kOpen;
  }
  for (;;) {
    // Row values at z (once per row added: the steps in between need only the entering row's).
    if (m > 0) {
      rowValue_.head(m).noalias() = Nm.transpose() * z_.head(n);
      rowValue_.head(m) += Eigen::Map<const Eigen::VectorXd>(c, m);
    }
    // The most violated row, in its own scale.
    int p = -1;
    signed char pSide = 0;
    double worst = 0.0;
    for (int j = 0; j < m; ++j) {
      if (rowPart_[j] == RowPart::kTaken) continue;
      const double v = rowValue_[j];
      // A row passed over (below) counts as violated only beyond kPassedOver × its tolerance.
      const double tj = rowPart_[j] == RowPart::kPassedOver ? kPassedOver * tol[j] : tol[j];
      double over = 0.0;
      signed char s = 0;
      if (v < lo[j] - tj) {
        over = lo[j] - v;
        s = -1;
      } else if (v > hi[j] + tj) {
        over = v - hi[j];
        s = 1;
      } else {
        continue;
      }
      if (rowNorm_[j] == 0.0) return SolveStatus::kInfeasible;  // a constant row out of its bounds
      if (over / rowNorm_[j] > worst) {
        worst = over / rowNorm_[j];
        p = j;
        pSide = s;
      }
    }
    if (p < 0) return z_.head(n).allFinite() ? SolveStatus::kOptimal : SolveStatus::kBadInput;
    // Row p oriented into its interval: npᵀ z ≥ b, its slack sp = npᵀ z − b < 0.
    const double orient = pSide < 0 ? 1.0 : -1.0;
    entering_.head(n) = orient * Nm.col(p);
    double sp = orient * (rowValue_[p] - (pSide < 0 ? lo[p] : hi[p]));
    double uPlus = 0.0;
    for (;;) {
      if (iterations_ >= maxIterations) return SolveStatus::kMaxIterations;
      const int q = numActive_;
      projected_.head(n).noalias() = J.transpose() * entering_.head(n);
      // Dual step: how the active multipliers change, R r = d₁ (back-substitution by columns,
      // contiguous in R's storage).
      multiplierStep_.head(q) = projected_.head(q);
      for (int i = q - 1; i >= 0; --i) {
        multiplierStep_[i] /= R_(i, i);
        multiplierStep_.head(i) -= multiplierStep_[i] * R_.col(i).head(i);
      }
      double t1 = kInf;
      int l = -1;
      for (int i = 0; i < q; ++i)
        if (multiplierStep_[i] > 0.0 && multipliers_[i] / multiplierStep_[i] < t1) {
          t1 = multipliers_[i] / multiplierStep_[i];
          l = i;
        }
      // Primal step: z moves along J₂ d₂ (J₂ = J's columns q..n), which changes np's value at the
      // rate ‖d₂‖²; zero (to rounding) when np depends on the active normals.
      const double dd = projected_.segment(q, n - q).squaredNorm();
      if (!(dd > 1e-24 * projected_.head(n).squaredNorm())) {
        // Row p depends on the rows taken and no multiplier can give way. Within a few times
        // its tolerance, that is rounding of z (accurate to about eps · cond(H)): the row is
        // passed over. Beyond, the rows have no common point.
        if (l < 0 && -sp <= kPassedOver * tol[p]) {
          rowPart_[p] = RowPart::kPassedOver;
          break;
        }
        if (l < 0) return SolveStatus::kInfeasible;
        multipliers_.head(q) -= t1 * multiplierStep_.head(q);
        uPlus += t1;
        drop(l, n);
        ++iterations_;
        continue;
      }
      primalStep_.head(n).noalias() = J.rightCols(n - q) * projected_.segment(q, n - q);
      const double t2 = -sp / dd;
      const double t = std::min(t1, t2);
      z_.head(n) += t * primalStep_.head(n);
      multipliers_.head(q) -= t * multiplierStep_.head(q);
      uPlus += t;
      sp += t * dd;
      ++iterations_;
      if (t2 <= t1) {
        // Row p enters: a reflector H maps d₂ onto β e₀, and J₂ ← J₂ H keeps Jᵀ N_A = [R; 0]
        // with R's new column (d₁, β) (fewer flops than a sweep of Givens rotations).
        const double tau = makeReflector(projected_.data() + q, n - q);
        applyReflectorToRows(projected_.data() + q, tau,
                             J_.data() + static_cast<long>(q) * J_.rows(), J_.rows(), n, n - q);
        R_.col(q).head(q + 1) = projected_.head(q + 1);
        activeRow_[q] = p;
        activeSide_[q] = pSide;
        multipliers_[q] = uPlus;
        rowPart_[p] = RowPart::kTaken;
        ++numActive_;
        break;
      }
      drop(l, n);
    }
  }
}

}  // namespace mocca::qp::detail
