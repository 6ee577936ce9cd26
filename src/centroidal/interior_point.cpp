#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "mocca/centroidal/solver.hpp"
#include "mocca/common/check.hpp"

namespace mocca::centroidal {

const char* toString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOptimal:
      return "optimal";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kNumericalError:
      return "numerical_error";
  }
  return "unknown";
}

namespace {

using SpMat = Eigen::SparseMatrix<double>;

// y += B^T x over a block-sparse matrix (blocks, values).
void addTransposeTimes(const std::vector<SparseBlock>& blocks, const std::vector<double>& values,
                       const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  for (const SparseBlock& b : blocks) {
    const Eigen::Map<const Eigen::MatrixXd> B(values.data() + b.offset, b.rows, b.cols);
    y.segment(b.col, b.cols).noalias() += B.transpose() * x.segment(b.row, b.rows);
  }
}
// y += B x.
void addTimes(const std::vector<SparseBlock>& blocks, const std::vector<double>& values,
              const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  for (const SparseBlock& b : blocks) {
    const Eigen::Map<const Eigen::MatrixXd> B(values.data() + b.offset, b.rows, b.cols);
    y.segment(b.row, b.rows).noalias() += B * x.segment(b.col, b.cols);
  }
}

double maxStep(const Eigen::VectorXd& v, const Eigen::VectorXd& dv, double tau) {
  double a = 1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (dv(i) < 0.0) a = std::min(a, -tau * v(i) / dv(i));
  }
  return a;
}

// The KKT matrix [H + Jg' S Jg + dz I, Jc'; Jc, -dy I], upper triangle, with a fixed pattern and
// a map from each contribution to its slot in the value array.
class Kkt {
 public:
  explicit Kkt(const CentroidalProblem& p) : p_(p), n_(p.numVariables()), me_(p.numEqualities()) {
    const int nk = n_ + me_;
    // Time-ordered permutation: [x_0 u_0] [x_0 fixed] ([segment k] [x_k+1 u_k+1])... [final rest].
    // Every coupling is between neighbouring knots, so the matrix is banded in this order and the
    // factor fills only inside the band.
    perm_.resize(nk);
    {
      int next = 0;
      const int N = p.numKnots() - 1;
      auto vars = [&](int k) {
        for (int i = p.knotColumn(k); i < p.knotColumn(k + 1); ++i) perm_[i] = next++;
      };
      auto rows = [&](int r0, int r1) {
        for (int r = r0; r < r1; ++r) perm_[n_ + r] = next++;
      };
      vars(0);
      rows(0, p.segmentRow(0));
      for (int k = 0; k < N; ++k) {
        rows(p.segmentRow(k), p.segmentRow(k + 1));
        vars(k + 1);
      }
      rows(p.segmentRow(N), me_);
    }
    std::vector<Eigen::Triplet<double>> trip;
    std::vector<std::pair<int, int>> pos;
    const SpMat& Q = p.costHessian();
    for (int c = 0; c < Q.outerSize(); ++c) {
      for (SpMat::InnerIterator it(Q, c); it; ++it) {
        if (it.row() >= it.col()) pos.emplace_back(static_cast<int>(it.row()), c);
      }
    }
    const int nq = static_cast<int>(pos.size());
    const auto& hp = p.constraintHessianPattern();
    for (std::size_t i = p.reachHessianBegin(); i < hp.size(); ++i) pos.push_back(hp[i]);
    for (const SparseBlock& b : p.inequalityJacobianBlocks()) {
      for (int i = 0; i < b.cols; ++i) {
        for (int j = 0; j <= i; ++j) pos.emplace_back(b.col + i, b.col + j);
      }
    }
    // The dynamics' Jacobian blocks are stored dense but are partly structurally zero (identity
    // blocks, the skew-symmetric terms): keep the entries that are non-zero at either of two
    // random points, so that the factor does not fill in on zeros.
    {
      std::mt19937 rng(12345);
      std::normal_distribution<double> nd(0.0, 1.0);
      std::vector<double> j1, j2;
      for (std::vector<double>* jv : {&j1, &j2}) {
        Eigen::VectorXd z = p.initialGuess();
        for (Eigen::Index i = 0; i < z.size(); ++i) z(i) += nd(rng);
        p.equalityJacobian(z, *jv);
      }
      jc_keep_.assign(j1.size(), false);
      for (std::size_t e = 0; e < j1.size(); ++e) jc_keep_[e] = j1[e] != 0.0 || j2[e] != 0.0;
    }
    for (const SparseBlock& b : p.equalityJacobianBlocks()) {
      for (int j = 0; j < b.cols; ++j) {
        for (int i = 0; i < b.rows; ++i) {
          if (jc_keep_[b.offset + j * b.rows + i]) pos.emplace_back(n_ + b.row + i, b.col + j);
        }
      }
    }
    for (int i = 0; i < nk; ++i) pos.emplace_back(i, i);
    for (auto& [r, c] : pos) {
      const int pr = perm_[r], pc = perm_[c];
      r = std::min(pr, pc);  // upper triangle: factorised in place, without a copy
      c = std::max(pr, pc);
      trip.emplace_back(r, c, 0.0);
    }
    K_.resize(nk, nk);
    K_.setFromTriplets(trip.begin(), trip.end());
    K_.makeCompressed();
    slot_.resize(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) {
      slot_[i] = static_cast<int>(&K_.coeffRef(pos[i].first, pos[i].second) - K_.valuePtr());
    }
    q_end_ = nq;
    q_values_.reserve(nq);
    for (int c = 0; c < Q.outerSize(); ++c) {
      for (SpMat::InnerIterator it(Q, c); it; ++it) {
        if (it.row() >= it.col()) q_values_.push_back(it.value());
      }
    }
    ldlt_.analyzePattern(K_);
  }

  // Fills the values and factorises. Returns false on failure.
  bool factor(const std::vector<double>& hess, const std::vector<double>& jc,
              const std::vector<double>& jg, const Eigen::VectorXd& sigma, double dz, double dy) {
    double* v = K_.valuePtr();
    std::fill(v, v + K_.nonZeros(), 0.0);
    int k = 0;
    for (int i = 0; i < q_end_; ++i) v[slot_[k++]] += q_values_[i];
    for (std::size_t i = p_.reachHessianBegin(); i < hess.size(); ++i) v[slot_[k++]] += hess[i];
    for (const SparseBlock& b : p_.inequalityJacobianBlocks()) {
      const Eigen::Map<const Eigen::MatrixXd> B(jg.data() + b.offset, b.rows, b.cols);
      const Eigen::MatrixXd W = B.transpose() * sigma.segment(b.row, b.rows).asDiagonal() * B;
      for (int i = 0; i < b.cols; ++i) {
        for (int j = 0; j <= i; ++j) v[slot_[k++]] += W(i, j);
      }
    }
    for (const SparseBlock& b : p_.equalityJacobianBlocks()) {
      for (int e = b.offset; e < b.offset + b.rows * b.cols; ++e) {
        if (jc_keep_[e]) v[slot_[k++]] += jc[e];
      }
    }
    for (int i = 0; i < n_ + me_; ++i) v[slot_[k++]] += i < n_ ? dz : -dy;
    ldlt_.factorize(K_);
    return ldlt_.info() == Eigen::Success;
  }

  // Solves K x = rhs with the current factor (the regularisation dz, dy is 1e-9 unless a
  // factorisation failed).
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const {
    Eigen::VectorXd b(rhs.size());
    for (Eigen::Index i = 0; i < rhs.size(); ++i) b(perm_[i]) = rhs(i);
    Eigen::VectorXd x = ldlt_.solve(b);
    Eigen::VectorXd out(rhs.size());
    for (Eigen::Index i = 0; i < rhs.size(); ++i) out(i) = x(perm_[i]);
    return out;
  }

 private:
  const CentroidalProblem& p_;
  int n_, me_;
  SpMat K_;
  std::vector<int> slot_;
  std::vector<int> perm_;
  std::vector<bool> jc_keep_;  // per dynamics-Jacobian value: structurally non-zero  // KKT index
                               // -> position in the time-ordered matrix
  std::vector<double> q_values_;
  int q_end_ = 0;
  Eigen::SimplicialLDLT<SpMat, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt_;
};

}  // namespace

SolverResult solveInteriorPoint(const CentroidalProblem& problem, const Eigen::VectorXd& z0,
                                const SolverOptions& options) {
  const auto t_begin = std::chrono::steady_clock::now();
  const int n = problem.numVariables(), me = problem.numEqualities(),
            mi = problem.numInequalities();
  checkSize("centroidal::solveInteriorPoint", "z0 (the problem's variables)", z0.size(), n);
  const auto& eq_blocks = problem.equalityJacobianBlocks();
  const auto& in_blocks = problem.inequalityJacobianBlocks();
  Kkt kkt(problem);

  Eigen::VectorXd z = z0, y = Eigen::VectorXd::Zero(me), c, g, grad;
  problem.inequalities(z, g);
  Eigen::VectorXd s = (-g).cwiseMax(1.0);
  Eigen::VectorXd lambda = Eigen::VectorXd::Ones(mi);
  std::vector<double> jc, jg, hess;
  SolverResult res;
  res.status = SolveStatus::kMaxIterations;
  double best_primal = INFINITY;
  int stagnant = 0;
  int it = 0;
  for (;; ++it) {
    problem.equalities(z, c);
    problem.inequalities(z, g);
    problem.costGradient(z, grad);
    problem.equalityJacobian(z, jc);
    problem.inequalityJacobian(z, jg);
    Eigen::VectorXd rd = grad;
    addTransposeTimes(eq_blocks, jc, y, rd);
    addTransposeTimes(in_blocks, jg, lambda, rd);
    const Eigen::VectorXd rg = g + s;
    const double mu = mi > 0 ? s.dot(lambda) / mi : 0.0;
    const double primal = std::max(c.lpNorm<Eigen::Infinity>(), rg.lpNorm<Eigen::Infinity>());
    const double gscale = std::max(1.0, grad.lpNorm<Eigen::Infinity>());
    const double dual = rd.lpNorm<Eigen::Infinity>();
    if (options.verbose) {
      std::fprintf(stderr, "ipm %3d  primal %.3e  dual %.3e  mu %.3e  cost %.6e\n", it, primal,
                   dual, mu, problem.cost(z));
    }
    if (!std::isfinite(primal) || !std::isfinite(dual) || !std::isfinite(mu)) {
      res.status = SolveStatus::kNumericalError;
      break;
    }
    if (primal <= options.primal_tolerance && dual <= options.dual_tolerance * gscale &&
        mu <= options.complementarity_tolerance * gscale) {
      res.status = SolveStatus::kOptimal;
      break;
    }
    // Infeasibility: the primal residual stops decreasing while the multipliers blow up.
    if (primal < 0.5 * best_primal) {
      best_primal = primal;
      stagnant = 0;
    } else if (++stagnant >= 30 && primal > 1e3 * options.primal_tolerance) {
      res.status = SolveStatus::kInfeasible;
      break;
    }
    if (it >= options.max_iterations) break;

    const Eigen::VectorXd sigma = lambda.cwiseQuotient(s);
    problem.constraintHessian(y, lambda, false, hess);
    double dz = 1e-9, dy = 1e-9;
    bool ok = kkt.factor(hess, jc, jg, sigma, dz, dy);
    for (int retry = 0; !ok && retry < 4; ++retry) {
      dz *= 100.0;
      dy *= 100.0;
      ok = kkt.factor(hess, jc, jg, sigma, dz, dy);
    }
    // With the primal residual stalled, a failing factorisation or a non-finite step means the
    // multipliers have blown up: the signature of an infeasible problem, reported as such. Either
    // way the iterate stays the last finite one (so the worst constraints can be named).
    const bool stalled = stagnant >= 10 && primal > 1e3 * options.primal_tolerance;
    if (!ok) {
      res.status = stalled ? SolveStatus::kInfeasible : SolveStatus::kNumericalError;
      break;
    }
    // Newton step for a complementarity target t (vector): returns dz, dy, ds, dl.
    Eigen::VectorXd dzv, dyv, ds, dl;
    auto step = [&](const Eigen::VectorXd& target) {
      // w = S^-1 (target) - lambda + Sigma rg;  dl = w + Sigma Jg dz
      const Eigen::VectorXd w = target.cwiseQuotient(s) - lambda + sigma.cwiseProduct(rg);
      Eigen::VectorXd rhs(n + me);
      Eigen::VectorXd top = -rd;
      addTransposeTimes(in_blocks, jg, -w, top);
      rhs.head(n) = top;
      rhs.tail(me) = -c;
      const Eigen::VectorXd x = kkt.solve(rhs);
      dzv = x.head(n);
      dyv = x.tail(me);
      Eigen::VectorXd jgdz = Eigen::VectorXd::Zero(mi);
      addTimes(in_blocks, jg, dzv, jgdz);
      ds = -rg - jgdz;
      dl = w + sigma.cwiseProduct(jgdz);
    };
    step(Eigen::VectorXd::Zero(mi));
    const double ap_aff = maxStep(s, ds, 1.0), ad_aff = maxStep(lambda, dl, 1.0);
    const double mu_aff = (s + ap_aff * ds).dot(lambda + ad_aff * dl) / std::max(1, mi);
    const double sig = std::clamp(std::pow(mu_aff / std::max(mu, 1e-300), 3.0), 0.0, 1.0);
    const Eigen::VectorXd corr = ds.cwiseProduct(dl);
    step(Eigen::VectorXd::Constant(mi, sig * mu) - corr);
    if (!dzv.allFinite() || !ds.allFinite() || !dyv.allFinite() || !dl.allFinite()) {
      res.status = stalled ? SolveStatus::kInfeasible : SolveStatus::kNumericalError;
      break;
    }
    const double tau = std::max(0.99, 1.0 - mu);
    const double ap = maxStep(s, ds, tau), ad = maxStep(lambda, dl, tau);
    z += ap * dzv;
    s += ap * ds;
    y += ad * dyv;
    lambda += ad * dl;
  }
  res.iterations = it;
  res.z = z;
  res.y = y;
  res.lambda = lambda;
  res.cost = problem.cost(z);
  problem.equalities(z, c);
  problem.inequalities(z, g);
  res.primal_residual =
      std::max(c.lpNorm<Eigen::Infinity>(), mi > 0 ? std::max(0.0, g.maxCoeff()) : 0.0);
  problem.costGradient(z, grad);
  problem.equalityJacobian(z, jc);
  problem.inequalityJacobian(z, jg);
  addTransposeTimes(eq_blocks, jc, y, grad);
  addTransposeTimes(in_blocks, jg, lambda, grad);
  res.dual_residual = grad.lpNorm<Eigen::Infinity>();
  if (res.status == SolveStatus::kMaxIterations &&
      res.primal_residual > 1e3 * options.primal_tolerance) {
    res.status = SolveStatus::kInfeasible;
  }
  res.solve_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_begin).count();
  return res;
}

}  // namespace mocca::centroidal
