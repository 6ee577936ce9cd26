#pragma once
// Dense convex QP:  minimise ½ xᵀH x + gᵀx  subject to  A x = b,  l ≤ C x ≤ u,  xl ≤ x ≤ xu,
// with H symmetric positive semi-definite (rank-deficient allowed) and one-sided bounds as ±inf.
//
// Solved as a two-stage cascade of the hierarchical engine (docs/qp.md): stage 1 finds the
// least-squares-violating point of all constraints (zero violation ⇔ feasible), stage 2 minimises
// the objective, written exactly as ½‖R x + d‖² + g⊥ᵀx with H = RᵀR from a pivoted Cholesky
// factorisation, on the optimal set of stage 1; then the least-norm optimal x is taken. There is
// no damping or regularisation. Sign convention of the multipliers (KKT stationarity):
//     H x + g = Aᵀ y + Cᵀ λC + λX,   λ ≥ 0 at a lower bound, λ ≤ 0 at an upper bound, 0 if
//     inactive.
// All buffers are sized at construction: solve() does not allocate.

#include <Eigen/Core>
#include <memory>

#include "mocca/qp/hqp_solver.hpp"
#include "mocca/qp/status.hpp"

namespace mocca::qp {

struct QpProblem {
  Eigen::MatrixXd H;   ///< n × n, symmetric positive semi-definite
  Eigen::VectorXd g;   ///< n
  Eigen::MatrixXd A;   ///< mE × n equality rows (mE may be 0)
  Eigen::VectorXd b;   ///< mE
  Eigen::MatrixXd C;   ///< mI × n inequality rows (mI may be 0)
  Eigen::VectorXd l;   ///< mI, −inf allowed
  Eigen::VectorXd u;   ///< mI, +inf allowed
  Eigen::VectorXd xl;  ///< n lower bounds on x, or empty for none
  Eigen::VectorXd xu;  ///< n upper bounds on x, or empty for none
};

struct QpResult {
  SolveStatus status = SolveStatus::kBadInput;
  Eigen::VectorXd x;         ///< n: solution (least-violating point if infeasible, 0 on bad input)
  double objective = 0.0;    ///< ½ xᵀH x + gᵀx at x
  int iterations = 0;        ///< active-set iterations, both stages
  double timeUs = 0.0;       ///< wall time of solve(), µs
  double violation = 0.0;    ///< √(‖A x − b‖² + Σ violation²) of all constraints at x
  int rankH = 0;             ///< numerical rank of H
  int numEq = 0;             ///< mE of the last problem
  int numIneq = 0;           ///< mI of the last problem
  Eigen::VectorXd y;         ///< capacity max mE; [0, mE): multipliers of A x = b
  Eigen::VectorXd lambdaC;   ///< capacity max mI; [0, mI): multipliers of l ≤ C x ≤ u
  Eigen::VectorXd lambdaX;   ///< n: multipliers of the bounds on x
  Eigen::VectorXi activeC;   ///< capacity max mI: −1 at l, +1 at u, 0 inactive
  Eigen::VectorXi activeX;   ///< n: −1 at xl, +1 at xu, 0 inactive
  const char* message = "";  ///< why the input was rejected (status kBadInput)
};

class QpSolver {
 public:
  /// @param n        number of variables
  /// @param maxEq    most equality rows
  /// @param maxIneq  most general inequality rows (bounds on x are extra)
  QpSolver(int n, int maxEq, int maxIneq, HqpOptions options = {});
  ~QpSolver();
  QpSolver(QpSolver&&) noexcept;
  QpSolver& operator=(QpSolver&&) noexcept;

  /// Solves; returns the solver-owned result (valid until the next call). Warm-starts from the
  /// previous call's active sets when the problem has the same shape. Never throws or allocates.
  const QpResult& solve(const QpProblem& problem);
  void resetWarmStart();
  const QpResult& result() const { return result_; }

 private:
  struct Work;
  std::unique_ptr<Work> w_;
  QpResult result_;
};

}  // namespace mocca::qp
