#pragma once
// Outcome of a QP or hierarchical QP solve.

namespace mocca::qp {

enum class SolveStatus {
  kOptimal,        ///< converged: KKT conditions hold to the tolerances of the options
  kInfeasible,     ///< dense QP only: the constraints have no common point (x is least-violating)
  kUnbounded,      ///< the objective decreases without bound on the feasible set
  kMaxIterations,  ///< the iteration limit was reached; x is feasible for higher levels
  kBadInput,       ///< NaN/Inf where not allowed, mismatched sizes, l > u, too large; x = 0
};

/// Lower-case name of a status ("optimal", "infeasible", ...), for logs and files.
const char* toString(SolveStatus status);

}  // namespace mocca::qp
