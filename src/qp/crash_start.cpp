// The crash start of a cold solve (crash_start.hpp), and the cascade's choice of its start point
// (Cascade::chooseStartPoint()).
#include "crash_start.hpp"

#include <algorithm>

#include "cascade.hpp"

namespace mocca::qp::detail {

CrashStart::CrashStart(int n) : n_(n) {
  const int nn = std::max(n, 1);
  normalMatrix_.setZero(nn, nn);
  point_.setZero(nn);
  // Sizes the factor's storage. Not `cholesky_ = LLT(nn)`: Eigen 3.4's LLT(size) leaves info()
  // unset, and the move assignment reads it (undefined behaviour; UBSan reports it).
  cholesky_.compute(Eigen::MatrixXd::Identity(nn, nn));
}

bool CrashStart::compute(const Cascade& rows, int mE, int mI, double* rowScratch) {
  if (mE == 0 || mI == 0) return false;
  // Σ_j violation / ‖C_j‖ with row values c (nullptr: at x = 0); constant rows do not count.
  auto violation = [&](const double* c) {
    double sum = 0.0;
    for (int j = 0; j < mI; ++j) {
      const double v = c ? c[j] : 0.0;
      const double norm = rows.rowNorm(false, j);
      if (norm > 0.0) sum += std::max({0.0, rows.li[j] - v, v - rows.ui[j]}) / norm;
    }
    return sum;
  };
  const double at0 = violation(nullptr);
  if (!(at0 > 0.0)) return false;  // nothing to gain where x = 0 meets every row
  const int n = n_;
  // Normal equations Σ w a aᵀ x = Σ w b a (lower triangle), sparse rows from their non-zeros.
  auto H = normalMatrix_.topLeftCorner(n, n);
  H.triangularView<Eigen::Lower>().setZero();
  auto g = point_.head(n);
  g.setZero();
  for (int e = 0; e < mE; ++e) {
    const double w = rows.sqrtWe[e] * rows.sqrtWe[e];
    if (w == 0.0) continue;
    const double b = rows.be[e];
    const int nnz = rows.rowNonZeros(true, e);
    if (nnz >= 0) {
      const int* idx = rows.rowIndices(true, e);
      const double* val = rows.rowValues(true, e);
      for (int s = 0; s < nnz; ++s) {
        const double ws = w * val[s];
        g[idx[s]] += ws * b;
        for (int t = 0; t < nnz; ++t)
          if (idx[t] >= idx[s]) H(idx[t], idx[s]) += ws * val[t];
      }
    } else {
      const double* a = rows.AeT.data() + static_cast<long>(e) * rows.AeT.rows();
      for (int j = 0; j < n; ++j) {
        const double wa = w * a[j];
        if (wa == 0.0) continue;
        g[j] += wa * b;
        double* col = H.data() + static_cast<long>(j) * normalMatrix_.rows();
        for (int i = j; i < n; ++i) col[i] += wa * a[i];
      }
    }
  }
  const double ridge = 1e-10 * std::max(H.diagonal().maxCoeff(), 1e-300);
  H.diagonal().array() += ridge;
  cholesky_.compute(H.selfadjointView<Eigen::Lower>());
  if (cholesky_.info() != Eigen::Success) return false;
  cholesky_.solveInPlace(g);  // g is now the start point
  if (!g.allFinite()) return false;
  rows.rowValuesAt(0, mI, g.data(), rowScratch);
  return violation(rowScratch) < at0;
}

StartPoint Cascade::chooseStartPoint(int mE, int mI) {
  // From the previous solution (options.warmStartFromSolution): the cascade starts at its x, and
  // every level's guess is its active set (lastActive_), instead of x = 0 and the level's own
  // active set of the previous call.
  fromSolution_ = options.warmStart && options.warmStartFromSolution && lastValid_;
  if (fromSolution_) return StartPoint::kPreviousSolution;
  x_.setZero();
  if (!options.crashStart) return StartPoint::kZero;
  // The crash start: computed on a cold solve; a warm solve after one that took it starts at
  // the same point again (the levels' guesses were reached from there), computed afresh only
  // when the last solve needed more than two iterations a level.
  const bool cold = !(options.warmStart && warmValid_[0]);
  if (cold || (crashUsed_ && crashStale_)) {
    crashUsed_ = crash_.compute(*this, mE, mI, rowProducts_.data());
    if (!crashUsed_) return StartPoint::kZero;
    x_.head(n_) = crash_.point().head(n_);
    return StartPoint::kCrash;
  }
  if (!crashUsed_) return StartPoint::kZero;
  x_.head(n_) = crash_.point().head(n_);
  return StartPoint::kCrashReused;
}

}  // namespace mocca::qp::detail
