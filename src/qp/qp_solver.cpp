#include "mocca/qp/qp_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "cascade.hpp"
#include "householder.hpp"

namespace mocca::qp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

struct QpSolver::Work {
  Work(int n_, int maxEq_, int maxIneq_, const HqpOptions& opt)
      : n(n_), maxEq(maxEq_), maxIneq(maxIneq_), cascade(n_, 2, maxEq_ + n_, maxIneq_ + n_, opt) {
    cascade.prepareResult(res);
    schur.setZero(n, n);
    lowerFactor.setZero(n, n);
    lsqMatrix.setZero(std::max(n, 1), std::max({n, maxEq, 1}));
    pivots.assign(std::max({n, maxEq, 1}) + 1, 0);
    lsqPerm.assign(std::max({n, maxEq, 1}) + 1, 0);
    boundRow.assign(n, -1);
    const int big = std::max({n, maxEq, maxIneq, 1}) + 1;
    lsqTau.setZero(big);
    rzTau.setZero(big);
    columnNorms.setZero(2 * big);
    scratch.setZero(big);
    rhs.setZero(big);
    sol.setZero(big);
    grad.setZero(n);
  }
  /// H = RᵀR by Cholesky with symmetric pivoting (pivots), stopped at the numerical rank
  /// (pivots ≤ 1e-13 n max diag H); R's rows in lowerFactor's columns. Returns the rank, or −1
  /// when the Schur complement left does not vanish (H is not positive semi-definite).
  int factoriseH(const Eigen::MatrixXd& H) {
    schur = H;
    for (int i = 0; i < n; ++i) pivots[i] = i;
    const double dmax = n > 0 ? schur.diagonal().maxCoeff() : 0.0;
    const double hTol = 1e-13 * std::max(dmax, 0.0) * n;
    int rank = 0;
    lowerFactor.setZero();
    for (int j = 0; j < n; ++j) {
      int best = j;
      for (int i = j + 1; i < n; ++i)
        if (schur(i, i) > schur(best, best)) best = i;
      if (!(schur(best, best) > hTol)) break;
      if (best != j) {
        schur.row(j).swap(schur.row(best));
        schur.col(j).swap(schur.col(best));
        lowerFactor.row(j).swap(lowerFactor.row(best));
        std::swap(pivots[j], pivots[best]);
      }
      const double piv = std::sqrt(schur(j, j));
      lowerFactor(j, j) = piv;
      for (int i = j + 1; i < n; ++i) lowerFactor(i, j) = schur(i, j) / piv;
      for (int cc = j + 1; cc < n; ++cc)
        for (int i = j + 1; i < n; ++i) schur(i, cc) -= lowerFactor(i, j) * lowerFactor(cc, j);
      rank = j + 1;
    }
    // The Schur complement left over must vanish, else H is not positive semi-definite.
    for (int cc = rank; cc < n; ++cc)
      for (int i = rank; i < n; ++i)
        if (std::abs(schur(i, cc)) > 1e-9 * std::max(dmax, 1e-300) + 1e-300 && dmax > 0.0)
          return -1;
    return rank;
  }
  /// Stages the bounds xl ≤ x ≤ xu of the bounded variables as unit inequality rows of the
  /// cascade from row mI on (boundRow); returns mI + their number.
  int stageBounds(const QpProblem& p, int mI) {
    int mb = mI;
    for (int i = 0; i < n; ++i) {
      const double lo = p.xl.size() ? p.xl[i] : -kInf;
      const double hi = p.xu.size() ? p.xu[i] : kInf;
      if (lo == -kInf && hi == kInf) {
        boundRow[i] = -1;
        continue;
      }
      boundRow[i] = mb;
      cascade.CiT.col(mb).setZero();
      cascade.CiT(i, mb) = 1.0;
      cascade.li[mb] = lo;
      cascade.ui[mb] = hi;
      ++mb;
    }
    return mb;
  }
  int n, maxEq, maxIneq;
  detail::Cascade cascade;
  HqpResult res;
  /// Its pivoted Cholesky factorisation H = RᵀR (factoriseH()): the Schur complement left,
  /// L = Rᵀ (lower triangular), the symmetric pivots.
  Eigen::MatrixXd schur, lowerFactor;
  std::vector<int> pivots;
  /// minNormSolve()'s matrix, column permutation, QR and RZ τ, column norms and scratch.
  Eigen::MatrixXd lsqMatrix;
  std::vector<int> lsqPerm;
  Eigen::VectorXd lsqTau, rzTau, columnNorms, scratch;
  std::vector<int> boundRow;  ///< per variable: its bound row in the cascade (−1: none)
  Eigen::VectorXd rhs, sol, grad;
};

QpSolver::QpSolver(int n, int maxEq, int maxIneq, HqpOptions options)
    : w_(std::make_unique<Work>(n, maxEq, maxIneq, options)) {
  result_.x.setZero(n);
  result_.y.setZero(std::max(maxEq, 1));
  result_.lambdaC.setZero(std::max(maxIneq, 1));
  result_.activeC.setZero(std::max(maxIneq, 1));
  result_.lambdaX.setZero(n);
  result_.activeX.setZero(n);
}

QpSolver::~QpSolver() = default;
QpSolver::QpSolver(QpSolver&&) noexcept = default;
QpSolver& QpSolver::operator=(QpSolver&&) noexcept = default;

void QpSolver::resetWarmStart() { w_->cascade.resetWarm(); }

namespace {

const char* checkQp(const QpProblem& p, int n, int maxEq, int maxIneq) {
  if (p.H.rows() != n || p.H.cols() != n) return "H must be n × n (n fixed at construction)";
  if (p.g.size() != n) return "g must have n entries";
  if (!p.H.allFinite()) return "H has a NaN or infinite entry";
  if (!p.g.allFinite()) return "g has a NaN or infinite entry";
  const double hmax = p.H.cwiseAbs().maxCoeff();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j)
      if (std::abs(p.H(i, j) - p.H(j, i)) > 1e-12 * hmax) return "H is not symmetric";
  const long mE = p.A.rows(), mI = p.C.rows();
  if (mE > maxEq) return "more equality rows than the solver's maximum";
  if (mI > maxIneq) return "more inequality rows than the solver's maximum";
  if (mE > 0 && p.A.cols() != n) return "A must have n columns";
  if (p.b.size() != mE) return "b must have as many entries as A has rows";
  if (mE > 0 && !p.A.allFinite()) return "A has a NaN or infinite entry";
  if (!p.b.allFinite()) return "b has a NaN or infinite entry";
  if (mI > 0 && p.C.cols() != n) return "C must have n columns";
  if (p.l.size() != mI || p.u.size() != mI)
    return "l and u must have as many entries as C has rows";
  if (mI > 0 && !p.C.allFinite()) return "C has a NaN or infinite entry";
  for (long i = 0; i < mI; ++i) {
    if (std::isnan(p.l[i]) || std::isnan(p.u[i])) return "a bound of C x is NaN";
    if (p.l[i] > p.u[i]) return "l > u for a row of C";
    if (p.l[i] == kInf || p.u[i] == -kInf) return "l = +inf or u = -inf can never be met";
  }
  if (p.xl.size() != 0 && p.xl.size() != n) return "xl must be empty or have n entries";
  if (p.xu.size() != 0 && p.xu.size() != n) return "xu must be empty or have n entries";
  for (int i = 0; i < n; ++i) {
    const double lo = p.xl.size() ? p.xl[i] : -kInf;
    const double hi = p.xu.size() ? p.xu[i] : kInf;
    if (std::isnan(lo) || std::isnan(hi)) return "a bound on x is NaN";
    if (lo > hi) return "xl > xu";
    if (lo == kInf || hi == -kInf) return "xl = +inf or xu = -inf can never be met";
  }
  return nullptr;
}

}  // namespace

const QpResult& QpSolver::solve(const QpProblem& p) {
  const auto t0 = std::chrono::steady_clock::now();
  Work& w = *w_;
  const int n = w.n;
  QpResult& out = result_;
  out.message = checkQp(p, n, w.maxEq, w.maxIneq);
  out.iterations = 0;
  if (out.message) {
    out.status = SolveStatus::kBadInput;
    out.x.setZero();
    out.y.setZero();
    out.lambdaC.setZero();
    out.lambdaX.setZero();
    out.activeC.setZero();
    out.activeX.setZero();
    out.objective = 0.0;
    out.violation = 0.0;
    out.numEq = out.numIneq = 0;
    out.timeUs =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  out.message = "";
  const int mE = static_cast<int>(p.A.rows());
  const int mI = static_cast<int>(p.C.rows());
  out.numEq = mE;
  out.numIneq = mI;
  detail::Cascade& c = w.cascade;

  // H = RᵀR by Cholesky with symmetric pivoting, stopped at the numerical rank.
  const int rank = w.factoriseH(p.H);
  if (rank < 0) {
    out.message = "H is not positive semi-definite";
    out.status = SolveStatus::kBadInput;
    out.x.setZero();
    out.timeUs =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  out.rankH = rank;

  // Stage 1: all constraints as least squares. Stage 2: the objective.
  c.numLevels = 2;
  c.eqBegin[0] = 0;
  c.eqBegin[1] = mE;
  c.eqBegin[2] = mE + rank;
  c.ineqBegin[0] = 0;
  if (mE > 0) {
    c.stageEq(0, p.A);  // finite: checked above
    c.be.head(mE) = p.b;
  }
  c.sqrtWe.head(mE + rank).setOnes();
  if (mI > 0) {
    c.stageIneq(0, p.C);
    c.li.head(mI) = p.l;
    c.ui.head(mI) = p.u;
  }
  const int mb = w.stageBounds(p, mI);
  c.analyseIneq(mI, mb - mI);
  c.wi.head(std::max(mb, 1)).setOnes();
  c.ineqBegin[1] = mb;
  c.ineqBegin[2] = mb;
  // Rows of R: R(j, perm[i]) = L(i, j); g = Rᵀd + g⊥ with d least squares.
  for (int j = 0; j < rank; ++j) {
    auto row = c.AeT.col(mE + j);
    row.setZero();
    for (int i = j; i < n; ++i) row[w.pivots[i]] = w.lowerFactor(i, j);
  }
  c.analyseEq(mE, rank);
  c.linearLevel = -1;
  if (rank > 0) {
    w.lsqMatrix.topLeftCorner(n, rank) = c.AeT.middleCols(mE, rank);
    w.rhs.head(n) = p.g;
    detail::minNormSolve(w.lsqMatrix.data(), static_cast<int>(w.lsqMatrix.rows()), n, rank, 1e-14,
                         w.rhs.data(), w.sol.data(), w.lsqPerm.data(), w.lsqTau.data(),
                         w.rzTau.data(), w.columnNorms.data(), w.scratch.data());
    c.be.segment(mE, rank) = -w.sol.head(rank);
    // A product and a sign flip: Eigen evaluates a negated product into a heap temporary.
    c.linear.head(n).noalias() = c.AeT.middleCols(mE, rank) * w.sol.head(rank);
    c.linear.head(n) = -c.linear.head(n);
    c.linear.head(n) += p.g;
  } else {
    c.linear.head(n) = p.g;
  }
  // g⊥ is a linear term only where it is more than the rounding of g − Rᵀd: relative to the
  // larger of g and the terms |R|ᵀ|d|, and to n as H's rank decision is (a g = Hy of a
  // least-squares objective left 3e-13·|g| in g⊥ on 19 variables, which the cascade then
  // followed along a zero-curvature ray and called unbounded: `mocca qp fuzz`, seed 3).
  double gScale = p.g.size() ? p.g.cwiseAbs().maxCoeff() : 0.0;
  for (int i = 0; i < n && rank > 0; ++i) {
    double t = 0.0;
    for (int j = 0; j < rank; ++j) t += std::abs(c.AeT(i, mE + j) * w.sol[j]);
    gScale = std::max(gScale, t);
  }
  if (c.linear.head(n).cwiseAbs().maxCoeff() > 1e-13 * n * gScale && gScale > 0.0)
    c.linearLevel = 1;
  c.multiplierStage = 1;
  c.run(w.res);
  const HqpResult& r = w.res;
  out.x = r.x;
  out.iterations = r.iterations;

  // Feasibility of stage 1, relative to the size of the data and of x.
  const LevelReport& s1 = r.levels[0];
  out.violation = std::hypot(s1.residualNorm, s1.slackNorm);
  double scale = 1.0;
  if (mE > 0) scale = std::max(scale, p.b.cwiseAbs().maxCoeff());
  for (int j = 0; j < mb; ++j) {
    if (std::isfinite(c.li[j])) scale = std::max(scale, std::abs(c.li[j]));
    if (std::isfinite(c.ui[j])) scale = std::max(scale, std::abs(c.ui[j]));
  }
  const double xInf = out.x.cwiseAbs().maxCoeff();
  if (mE > 0) scale = std::max(scale, p.A.cwiseAbs().maxCoeff() * xInf);
  if (mI > 0) scale = std::max(scale, p.C.cwiseAbs().maxCoeff() * xInf);
  out.status = r.status;
  if (out.status == SolveStatus::kOptimal &&
      out.violation > c.options.primalTol * 10.0 * scale * std::sqrt(double(mE + mb) + 1.0))
    out.status = SolveStatus::kInfeasible;

  // Multipliers of the inequality rows from stage 2; equality multipliers by least squares.
  for (int j = 0; j < mI; ++j) {
    out.lambdaC[j] = r.lambda[j];
    out.activeC[j] = r.active[j];
  }
  for (int i = 0; i < n; ++i) {
    const int row = w.boundRow[i];
    out.lambdaX[i] = row >= 0 ? r.lambda[row] : 0.0;
    out.activeX[i] = row >= 0 ? r.active[row] : 0;
  }
  w.grad.noalias() = p.H * out.x;
  w.grad += p.g;
  out.objective = 0.5 * out.x.dot(w.grad + p.g);
  if (mE > 0) {
    w.rhs.head(n) = w.grad;
    if (mI > 0) w.rhs.head(n).noalias() -= p.C.transpose() * out.lambdaC.head(mI);
    w.rhs.head(n) -= out.lambdaX;
    w.lsqMatrix.topLeftCorner(n, mE) = p.A.transpose();
    detail::minNormSolve(w.lsqMatrix.data(), static_cast<int>(w.lsqMatrix.rows()), n, mE, 1e-12,
                         w.rhs.data(), out.y.data(), w.lsqPerm.data(), w.lsqTau.data(),
                         w.rzTau.data(), w.columnNorms.data(), w.scratch.data());
  }
  out.timeUs =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace mocca::qp
