#pragma once
// Solvers of the CentroidalProblem. Both see the same nonlinear program (same variables, cost and
// constraints) and return the same result type.
//
// solveInteriorPoint: the fast solver. A primal-dual interior-point method with Mehrotra's
// predictor-corrector, slack variables on the inequalities and an infeasible start; the dynamics
// are re-linearised at every iterate and the Hessian is the cost's plus the (convex) curvature of
// the reach bounds, a Gauss-Newton model that leaves out the indefinite curvature of the
// bilinear (p - r) x f terms. Each iteration factorises one sparse quasi-definite KKT matrix
// (simplicial LDL^T in time order, in which the matrix is banded; its pattern and symbolic
// analysis are built once per solve, as the structure never changes) and uses it for both
// Mehrotra steps. Its fixed points are the KKT points of the problem, the same as Ipopt's.
//
// solveIpopt: Ipopt 3.11 (MUMPS) with exact first and second derivatives; the optimality
// reference in the tests.

#include <Eigen/Core>
#include <string>

#include "mocca/centroidal/problem.hpp"

namespace mocca::centroidal {

/// The planner's solver outcome, named as qp::SolveStatus names its own (kOptimal, kInfeasible,
/// kMaxIterations; "optimal", "infeasible", "max_iterations"); kNumericalError is the planner's
/// own (qp's kUnbounded and kBadInput have no counterpart here).
enum class SolveStatus {
  kOptimal,         ///< KKT conditions met to tolerance
  kInfeasible,      ///< the constraints could not be met (locally: the problem is nonconvex)
  kMaxIterations,   ///< feasible to tolerance, but not optimal within the iteration limit
  kNumericalError,  ///< the linear algebra failed or produced non-finite numbers
};

/// "optimal", "infeasible", "max_iterations", "numerical_error" (a plan's metrics.json says
/// "solved" when the solve was optimal and the plan's checks passed: see docs/planner.md).
const char* toString(SolveStatus status);

struct SolverOptions {
  int max_iterations = 150;
  double primal_tolerance = 1e-8;           ///< on |c|, |g + s| in problem units (m, m/s, m^2/s)
  double dual_tolerance = 1e-6;             ///< on the Lagrangian gradient, relative to |grad cost|
  double complementarity_tolerance = 1e-9;  ///< on the mean s'lambda
  bool verbose = false;                     ///< per-iteration lines on stderr
};

struct SolverResult {
  SolveStatus status = SolveStatus::kNumericalError;
  Eigen::VectorXd z;       ///< primal solution
  Eigen::VectorXd y;       ///< multipliers of the equalities
  Eigen::VectorXd lambda;  ///< multipliers of the inequalities (>= 0)
  int iterations = 0;
  double solve_time_ms = 0.0;    ///< wall time of the solve [ms]
  double cost = 0.0;             ///< cost at z (problem units)
  double primal_residual = 0.0;  ///< max(|c(z)|, max(g(z), 0)) (problem units)
  double dual_residual = 0.0;    ///< |grad of the Lagrangian| (problem units)
};

/// The fast structured interior-point solver. Allocates its workspace per call.
/// @throws std::invalid_argument (both solvers) unless z0 has problem.numVariables() entries
SolverResult solveInteriorPoint(const CentroidalProblem& problem, const Eigen::VectorXd& z0,
                                const SolverOptions& options = {});

/// Ipopt on the same problem (exact Hessian), from the same start.
SolverResult solveIpopt(const CentroidalProblem& problem, const Eigen::VectorXd& z0,
                        const SolverOptions& options = {});

}  // namespace mocca::centroidal
