#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <chrono>

#include "mocca/centroidal/solver.hpp"
#include "mocca/common/check.hpp"

namespace mocca::centroidal {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class CentroidalTnlp : public Ipopt::TNLP {
 public:
  CentroidalTnlp(const CentroidalProblem& p, const Eigen::VectorXd& z0) : p_(p), z0_(z0) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = p_.numVariables();
    m = p_.numEqualities() + p_.numInequalities();
    nnz_jac_g = p_.equalityJacobianSize() + p_.inequalityJacobianSize();
    nnz_h_lag = numCostEntries() + static_cast<Index>(p_.constraintHessianPattern().size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -2e19;
      x_u[i] = 2e19;
    }
    const int me = p_.numEqualities();
    for (Index i = 0; i < m; ++i) {
      g_l[i] = i < me ? 0.0 : -2e19;
      g_u[i] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = z0_;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    obj_value = p_.cost(Eigen::Map<const Eigen::VectorXd>(x, n));
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    Eigen::VectorXd g;
    p_.costGradient(Eigen::Map<const Eigen::VectorXd>(x, n), g);
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = g;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(x, n);
    Eigen::VectorXd c, gi;
    p_.equalities(z, c);
    p_.inequalities(z, gi);
    Eigen::Map<Eigen::VectorXd> out(g, m);
    out.head(c.size()) = c;
    out.tail(gi.size()) = gi;
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    const int me = p_.numEqualities();
    if (values == nullptr) {
      Index k = 0;
      for (const SparseBlock& b : p_.equalityJacobianBlocks()) {
        for (int j = 0; j < b.cols; ++j) {
          for (int i = 0; i < b.rows; ++i, ++k) {
            iRow[k] = b.row + i;
            jCol[k] = b.col + j;
          }
        }
      }
      for (const SparseBlock& b : p_.inequalityJacobianBlocks()) {
        for (int j = 0; j < b.cols; ++j) {
          for (int i = 0; i < b.rows; ++i, ++k) {
            iRow[k] = me + b.row + i;
            jCol[k] = b.col + j;
          }
        }
      }
      return true;
    }
    const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(x, n);
    std::vector<double> jc, jg;
    p_.equalityJacobian(z, jc);
    p_.inequalityJacobian(z, jg);
    std::copy(jc.begin(), jc.end(), values);
    std::copy(jg.begin(), jg.end(), values + jc.size());
    return true;
  }

  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index m, const Number* lambda, bool,
              Index, Index* iRow, Index* jCol, Number* values) override {
    const Eigen::SparseMatrix<double>& Q = p_.costHessian();
    const auto& pattern = p_.constraintHessianPattern();
    if (values == nullptr) {
      Index k = 0;
      for (int c = 0; c < Q.outerSize(); ++c) {
        for (Eigen::SparseMatrix<double>::InnerIterator it(Q, c); it; ++it) {
          if (it.row() < it.col()) continue;
          iRow[k] = static_cast<Index>(it.row());
          jCol[k] = c;
          ++k;
        }
      }
      for (const auto& [r, c] : pattern) {
        iRow[k] = r;
        jCol[k] = c;
        ++k;
      }
      return true;
    }
    Index k = 0;
    for (int c = 0; c < Q.outerSize(); ++c) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(Q, c); it; ++it) {
        if (it.row() < it.col()) continue;
        values[k++] = obj_factor * it.value();
      }
    }
    const int me = p_.numEqualities();
    const Eigen::Map<const Eigen::VectorXd> l(lambda, m);
    std::vector<double> h;
    p_.constraintHessian(l.head(me), l.tail(m - me), true, h);
    std::copy(h.begin(), h.end(), values + k);
    (void)n;
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index m, const Number*, const Number* lambda, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    z_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    const int me = p_.numEqualities();
    y_ = Eigen::Map<const Eigen::VectorXd>(lambda, me);
    lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda + me, m - me);
  }

  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;
  Eigen::VectorXd z_, y_, lambda_;

 private:
  Index numCostEntries() const {
    const Eigen::SparseMatrix<double>& Q = p_.costHessian();
    Index k = 0;
    for (int c = 0; c < Q.outerSize(); ++c) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(Q, c); it; ++it) k += it.row() >= it.col();
    }
    return k;
  }

  const CentroidalProblem& p_;
  Eigen::VectorXd z0_;
};

}  // namespace

SolverResult solveIpopt(const CentroidalProblem& problem, const Eigen::VectorXd& z0,
                        const SolverOptions& options) {
  const auto t_begin = std::chrono::steady_clock::now();
  checkSize("centroidal::solveIpopt", "z0 (the problem's variables)", z0.size(),
            problem.numVariables());
  Ipopt::SmartPtr<CentroidalTnlp> nlp = new CentroidalTnlp(problem, z0);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.verbose ? 5 : 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", options.primal_tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", options.primal_tolerance);
  app->Options()->SetIntegerValue("max_iter", std::max(options.max_iterations, 500));
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  SolverResult res;
  if (app->Initialize() != Ipopt::Solve_Succeeded) return res;
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
  res.z = nlp->z_.size() == problem.numVariables() ? nlp->z_ : z0;
  res.y = nlp->y_;
  res.lambda = nlp->lambda_;
  switch (st) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      res.status = SolveStatus::kOptimal;
      break;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed:
      res.status = SolveStatus::kInfeasible;
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      res.status = SolveStatus::kMaxIterations;
      break;
    default:
      res.status = SolveStatus::kNumericalError;
  }
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); IsValid(stats)) {
    res.iterations = stats->IterationCount();
  }
  res.cost = problem.cost(res.z);
  Eigen::VectorXd c, g;
  problem.equalities(res.z, c);
  problem.inequalities(res.z, g);
  res.primal_residual =
      std::max(c.lpNorm<Eigen::Infinity>(), g.size() > 0 ? std::max(0.0, g.maxCoeff()) : 0.0);
  res.solve_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_begin).count();
  return res;
}

}  // namespace mocca::centroidal
