// The crash start of a cold solve (HqpOptions::crashStart, docs/qp.md "Crash start"): the
// weighted least-squares point of the equality tasks, taken when the inequality rows are
// violated less there than at x = 0.
#include "cascade.hpp"

#include <algorithm>

namespace mocca::qp::detail {

bool Cascade::crashStart(int mE, int mI) {
  if (mE == 0 || mI == 0) return false;
  // Σ_j violation / ‖C_j‖ with row values c (nullptr: at x = 0); constant rows do not count.
  auto violation = [&](const double* c) {
    double sum = 0.0;
    for (int j = 0; j < mI; ++j) {
      const double v = c ? c[j] : 0.0;
      if (ciNorm_[j] > 0.0) sum += std::max({0.0, li[j] - v, v - ui[j]}) / ciNorm_[j];
    }
    return sum;
  };
  const double at0 = violation(nullptr);
  if (!(at0 > 0.0)) return false;  // nothing to gain where x = 0 meets every row
  const int n = n_;
  // Normal equations Σ w a aᵀ x = Σ w b a (lower triangle), sparse rows from their non-zeros.
  auto H = Hc_.topLeftCorner(n, n);
  H.triangularView<Eigen::Lower>().setZero();
  auto g = xc_.head(n);
  g.setZero();
  const size_t stride = sparseCap_ + 1;
  for (int e = 0; e < mE; ++e) {
    const double w = sqrtWe[e] * sqrtWe[e];
    if (w == 0.0) continue;
    const int nnz = aeNnz_[e];
    if (nnz >= 0) {
      const int* idx = &aeIdx_[e * stride];
      const double* val = &aeVal_[e * stride];
      for (int s = 0; s < nnz; ++s) {
        const double ws = w * val[s];
        g[idx[s]] += ws * be[e];
        for (int t = 0; t < nnz; ++t)
          if (idx[t] >= idx[s]) H(idx[t], idx[s]) += ws * val[t];
      }
    } else {
      const double* a = AeT.data() + static_cast<long>(e) * AeT.rows();
      for (int j = 0; j < n; ++j) {
        const double wa = w * a[j];
        if (wa == 0.0) continue;
        g[j] += wa * be[e];
        double* col = H.data() + static_cast<long>(j) * Hc_.rows();
        for (int i = j; i < n; ++i) col[i] += wa * a[i];
      }
    }
  }
  const double ridge = 1e-10 * std::max(H.diagonal().maxCoeff(), 1e-300);
  H.diagonal().array() += ridge;
  lltC_.compute(H.selfadjointView<Eigen::Lower>());
  if (lltC_.info() != Eigen::Success) return false;
  lltC_.solveInPlace(g);  // g is now the start point
  if (!g.allFinite()) return false;
  ineqValues(0, mI, g.data(), rowProducts_.data());
  if (!(violation(rowProducts_.data()) < at0)) return false;
  x_.head(n) = g;
  return true;
}

}  // namespace mocca::qp::detail
