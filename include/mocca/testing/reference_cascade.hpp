#pragma once
// A slow reference for the hierarchical solver, computed a different way: each level is one dense
// QP in the full space (x, w) — w the slacks of the level's inequality rows — with the previous
// levels' optimality written as explicit linear constraints: every higher equality row keeps its
// value (A_j x = A_j x_j*) and every higher inequality row is a hard constraint relaxed by its
// optimal slack. No nullspace elimination, no soft rows, no warm start. For benchmarks' error
// figures, `mocca qp fuzz` and replaying files; it allocates, and its dense QPs may take up to
// 5 (n + m) iterations a stage (options.maxIterations if larger).

#include <Eigen/Core>
#include <vector>

#include "mocca/qp/hqp_problem.hpp"
#include "mocca/qp/hqp_solver.hpp"
#include "mocca/qp/status.hpp"

namespace mocca::qp {

struct ReferenceCascade {
  SolveStatus status = SolveStatus::kOptimal;
  std::vector<double> objectives;  ///< optimal objective of each level
  Eigen::VectorXd x;               ///< the last level's solution
};

/// Level objective ½ Σ wA (A x − b)² + ½ Σ wC (dist(C x, [l, u]) / ‖C‖)² (equality part in the
/// rows' units squared; an inequality's violation as a distance in x, see docs/qp.md).
double levelObjective(const HqpLevel& level, const Eigen::VectorXd& x);

ReferenceCascade solveReferenceCascade(const HqpProblem& problem, const HqpOptions& options = {});

/// Largest |f_k(x) − f_k*| / max(1, |f_k*|) over the levels: 0 for a lexicographic optimum.
double lexicographicError(const HqpProblem& problem, const Eigen::VectorXd& x,
                          const std::vector<double>& reference);

}  // namespace mocca::qp
