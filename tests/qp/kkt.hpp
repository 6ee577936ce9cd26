#pragma once
// KKT residuals of a dense QP solution, in the sign convention of QpSolver:
//   H x + g = Aᵀ y + Cᵀ λC + λX,  λ ≥ 0 at a lower bound, λ ≤ 0 at an upper bound.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "mocca/qp/qp_solver.hpp"

namespace mocca::qp::test {

struct Kkt {
  double stationarity = 0.0;     ///< ‖H x + g − Aᵀy − Cᵀλ − λX‖∞ / scale
  double primal = 0.0;           ///< largest equality residual or bound violation / scale
  double dual = 0.0;             ///< largest multiplier of the wrong sign / scale
  double complementarity = 0.0;  ///< largest |λ|·(distance to the bound λ pushes on) / scale²
};

inline double sideGap(double lambda, double value, double lo, double hi) {
  if (lambda > 0.0) return std::isfinite(lo) ? std::abs(value - lo) : 1e300;
  if (lambda < 0.0) return std::isfinite(hi) ? std::abs(value - hi) : 1e300;
  return 0.0;
}

/// Residuals scaled by max(1, ‖H‖∞‖x‖∞, ‖g‖∞, ‖y‖∞, ‖λ‖∞): relative residuals.
inline Kkt kkt(const QpProblem& p, const QpResult& r) {
  const int n = static_cast<int>(p.g.size());
  const int mE = static_cast<int>(p.A.rows()), mI = static_cast<int>(p.C.rows());
  const Eigen::VectorXd& x = r.x;
  const Eigen::VectorXd y = r.y.head(mE);
  const Eigen::VectorXd lc = r.lambdaC.head(mI);
  const Eigen::VectorXd& lx = r.lambdaX;
  double scale = std::max(
      {1.0, p.H.cwiseAbs().maxCoeff() * x.cwiseAbs().maxCoeff(), p.g.cwiseAbs().maxCoeff()});
  if (mE) scale = std::max(scale, y.cwiseAbs().maxCoeff());
  if (mI) scale = std::max(scale, lc.cwiseAbs().maxCoeff());
  scale = std::max(scale, lx.cwiseAbs().maxCoeff());
  double xscale = std::max(1.0, x.cwiseAbs().maxCoeff());
  Kkt k;
  Eigen::VectorXd s = p.H * x + p.g - lx;
  if (mE) s -= p.A.transpose() * y;
  if (mI) s -= p.C.transpose() * lc;
  k.stationarity = s.cwiseAbs().maxCoeff() / scale;
  for (int i = 0; i < mE; ++i)
    k.primal = std::max(k.primal, std::abs(p.A.row(i).dot(x) - p.b[i]) /
                                      std::max(1.0, p.A.row(i).cwiseAbs().sum() * xscale));
  auto bound = [&](double v, double lo, double hi, double lam, double rowScale) {
    k.primal = std::max(k.primal, std::max(lo - v, v - hi) / rowScale);
    if (lam > 0.0 && !std::isfinite(lo)) k.dual = std::max(k.dual, lam / scale);
    if (lam < 0.0 && !std::isfinite(hi)) k.dual = std::max(k.dual, -lam / scale);
    k.complementarity =
        std::max(k.complementarity, std::abs(lam) * sideGap(lam, v, lo, hi) / (scale * rowScale));
  };
  for (int i = 0; i < mI; ++i)
    bound(p.C.row(i).dot(x), p.l[i], p.u[i], lc[i],
          std::max(1.0, p.C.row(i).cwiseAbs().sum() * xscale));
  for (int i = 0; i < n; ++i)
    bound(x[i], p.xl.size() ? p.xl[i] : -INFINITY, p.xu.size() ? p.xu[i] : INFINITY, lx[i], xscale);
  return k;
}

inline double objective(const QpProblem& p, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(p.H * x) + p.g.dot(x);
}

}  // namespace mocca::qp::test
