#pragma once
// Strict-priority hierarchical least-squares solver (see docs/qp.md).
//
// Levels are solved in order. Level k is a convex QP over x = x* + Z z, where Z is an orthonormal
// basis of the directions that keep every higher level's equality-task values A_j x fixed, and
// every higher-level inequality row is a hard constraint relaxed by its optimal slack. Each level
// is solved by a primal active-set method with rank-revealing Householder factorisations (the
// working set's factors updated by Givens rotations as rows enter and leave); its
// equality tasks, and the inequality rows that every optimum of the level holds at a bound
// (non-zero multiplier) or violates, then shrink Z. The active sets of each level are kept for the
// next call (warm start). All buffers are sized at construction: solve() does not allocate.

#include <Eigen/Core>
#include <chrono>
#include <memory>
#include <vector>

#include "mocca/qp/hqp_problem.hpp"
#include "mocca/qp/status.hpp"

namespace mocca::qp {

namespace detail {
class Cascade;
}

struct HqpOptions {
  /// Primal active-set iterations per level (a dual start, dualStart, has its own limit of half
  /// as many).
  int maxIterations = 500;
  double rankTol = 1e-9;  ///< rank decisions on rows scaled to unit norm (dimensionless)
  /// Rank of a level's least-squares matrix, relative to its largest column (to its largest row
  /// when it has fewer rows than columns).
  double lsqRankTol = 1e-12;
  double primalTol = 1e-9;  ///< feasibility of row j, relative to max(|bound|, ‖C_j‖·max(1, ‖x‖∞))
  double dualTol = 1e-10;   ///< multiplier signs, relative to the level's gradient scale
  bool minimalNorm = true;  ///< after the last level, take the least-norm x among the optima
  bool warmStart = true;    ///< reuse each level's active set from the previous solve()
  /// With warmStart: start from the previous solution instead, i.e. at its x (not x = 0), each
  /// level's guess being the active set of that solution (not the level's own of the previous
  /// call). The optimum is the same lexicographic one; where it is not unique, the point chosen
  /// is the one reached from the previous solution. Suited to a control loop whose optimum moves
  /// little from tick to tick and is interior where the higher levels leave freedom (the
  /// whole-body controller); see docs/qp.md, "Warm start".
  bool warmStartFromSolution = false;
  /// A cold solve starts at the least-squares point of all levels' equality tasks stacked (each
  /// row by its weight, with a ridge of 1e-10 of the largest diagonal entry) instead of x = 0,
  /// when the inequality rows are violated less there (Σ violation / ‖C_j‖). A warm solve with
  /// the levels' own guesses after one that took it starts at the same point again (they were
  /// reached from there), computed afresh when the last solve needed more than two iterations a
  /// level. The optimum is the same lexicographic one; where it is not unique at a level, the
  /// point chosen is the one reached from the start. Also QpSolver's (its constraint and
  /// objective rows are the equality rows; the linear term is left out). See docs/qp.md,
  /// "Crash start".
  bool crashStart = true;
  /// Cold levels start from the higher level's active set (else from an empty one).
  bool seedFromHigherLevel = true;
  /// A cold level whose objective is its equality tasks alone (no inequality rows of its own, no
  /// linear term) starts instead from the active set of its QP made strictly convex by a tiny
  /// ε‖z‖² (ε = 1e-8 of the largest diagonal entry of its Hessian), solved by the Goldfarb–Idnani
  /// dual method; the primal iterations then reach the exact optimum from there (ε does not enter
  /// the solution). The level's reported iterations include the dual method's additions and
  /// drops (LevelReport::dualIterations); it stops at half of maxIterations, and the primal
  /// iterations keep their whole limit. See docs/qp.md.
  bool dualStart = true;
  /// The dual start is used only where more rows than this are likely to be active: rows
  /// outside their intervals at the end of the level's direct least-squares step or, where that
  /// step is not tried, rows active at the higher level's optimum. Up to this many, the primal
  /// iterations add them for less than the dual start's set-up. 0: wherever that step is
  /// blocked, or is not tried and the higher level ended with a row active; never after a direct
  /// step that solved the level.
  int dualStartRows = 8;
  /// Within a level, update the working set's QR factors by Givens rotations when one row enters
  /// or leaves (O(r²)) instead of refactorising (O(r³)); false: refactorise every iteration.
  bool factorizationUpdates = true;
  /// A soft inequality row of the level being solved that reaches its bound is held there as a
  /// hard row of the working set (cheap factor updates) until its multiplier asks for a
  /// violation; false: it joins the least-squares objective at once (same optimum, for testing).
  bool holdSoftRows = true;
};

/// What happened at one level.
struct LevelReport {
  int freedom = 0;  ///< dimension of z on entry (remaining degrees of freedom)
  int rank = 0;  ///< freedom consumed by this level (equality tasks and the inequalities it fixes)
  double residualNorm = 0.0;  ///< ‖A x − b‖₂ at the returned x (unweighted, task units)
  double slackNorm = 0.0;     ///< ‖C x − clamp(C x, l, u)‖₂ at the returned x (violation)
  int iterations = 0;         ///< active-set iterations at this level
  int dualIterations = 0;     ///< of which the dual start's (HqpOptions::dualStart)
  int activeConstraints = 0;  ///< inequality rows at a bound (hard or soft) at the level's optimum
  double timeUs = 0.0;        ///< wall time spent on this level, µs
  bool skipped = false;       ///< no freedom left (or nothing to do): level not optimised
};

/// Where a solve's cascade started (HqpResult::start).
enum class StartPoint {
  kZero,              ///< x = 0
  kPreviousSolution,  ///< the previous solve's x (HqpOptions::warmStartFromSolution)
  kCrash,             ///< the equality tasks' least-squares point, computed by this solve
  kCrashReused,       ///< the least-squares point an earlier solve computed (a warm solve)
};

struct HqpResult {
  SolveStatus status = SolveStatus::kBadInput;
  Eigen::VectorXd x;    ///< n: the solution (zeros on bad input)
  int numLevels = 0;    ///< levels of the problem solved
  int numIneqRows = 0;  ///< inequality rows of the problem, all levels
  /// Capacity max levels; entries [0, numLevels) describe the problem's levels.
  std::vector<LevelReport> levels;
  LevelReport minimalNorm;  ///< the final least-norm stage (skipped if disabled or no freedom)
  int iterations = 0;       ///< total active-set iterations
  StartPoint start = StartPoint::kZero;  ///< where the cascade started (HqpOptions::crashStart)
  double timeUs = 0.0;                   ///< wall time of solve(), µs
  /// Capacity max rows; entries [0, numIneqRows) are used. Per inequality row, all levels stacked:
  /// −1 at its lower bound, +1 at its upper bound, 0 inactive, at the end of the last stage that
  /// optimised something.
  Eigen::VectorXi active;
  /// Per inequality row, as `active`: multiplier λ of that stage's objective gradient, ∇f = Σ λⱼ
  /// Cⱼᵀ
  /// (+ higher equality rows); λ ≥ 0 at a lower bound, ≤ 0 at an upper bound.
  Eigen::VectorXd lambda;
  InputCheck input;  ///< why the input was rejected (status kBadInput)
};

class HqpSolver {
 public:
  /// @param n             number of variables
  /// @param maxLevels     most levels a problem may have
  /// @param maxEqRows     most equality rows, all levels together
  /// @param maxIneqRows   most inequality rows, all levels together
  HqpSolver(int n, int maxLevels, int maxEqRows, int maxIneqRows, HqpOptions options = {});
  ~HqpSolver();
  HqpSolver(HqpSolver&&) noexcept;
  HqpSolver& operator=(HqpSolver&&) noexcept;

  /// Solves the hierarchy; returns the solver-owned result (valid until the next call).
  /// Never throws and never allocates once the problem fits the sizes given at construction.
  const HqpResult& solve(const HqpProblem& problem);

  /// Forgets the active sets (the next solve is cold).
  void resetWarmStart();

  const HqpOptions& options() const;
  void setOptions(const HqpOptions& options);
  const HqpResult& result() const { return result_; }
  /// The x the last solve's cascade started from (HqpResult::start says which point it is).
  const Eigen::VectorXd& startPoint() const;

 private:
  const HqpResult& fail(const InputCheck& why, std::chrono::steady_clock::time_point t0);
  std::unique_ptr<detail::Cascade> cascade_;
  HqpResult result_;
};

}  // namespace mocca::qp
