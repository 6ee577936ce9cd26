#pragma once
// A strict-priority hierarchy of least-squares tasks on one decision vector x ∈ Rⁿ.
//
// Level k holds equality tasks A x = b and inequality tasks l ≤ C x ≤ u (±inf for one side).
// Its objective is ½ Σᵢ wAᵢ (Aᵢx − bᵢ)² + ½ Σⱼ wCⱼ (dist(Cⱼx, [lⱼ, uⱼ]) / ‖Cⱼ‖)²: an inequality
// is met if it can be, and otherwise violated as little as possible, its violation measured as
// the distance of x from the row's slab (so that scaling a row changes nothing). Level k is
// minimised only among the minimisers of levels 1..k−1. Units of the equality tasks are those of
// the caller's rows.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace mocca::qp {

struct HqpLevel {
  std::string name;    ///< for reports and files only
  Eigen::MatrixXd A;   ///< mA × n equality rows (mA may be 0)
  Eigen::VectorXd b;   ///< mA targets
  Eigen::VectorXd wA;  ///< mA weights > 0, or empty for all 1
  Eigen::MatrixXd C;   ///< mC × n inequality rows (mC may be 0)
  Eigen::VectorXd l;   ///< mC lower bounds (−inf allowed)
  Eigen::VectorXd u;   ///< mC upper bounds (+inf allowed), l ≤ u
  Eigen::VectorXd wC;  ///< mC weights > 0 of the violations, or empty for all 1
};

struct HqpProblem {
  int n = 0;                     ///< number of variables
  std::vector<HqpLevel> levels;  ///< highest priority first
};

/// Result of checking a problem: `ok`, or the first offending level / field / row and why.
/// Holds only static strings so that checking never allocates.
struct InputCheck {
  bool ok = true;
  int level = -1;
  const char* field = "";
  int row = -1;
  const char* what = "";
};

/// Checks sizes, finiteness, weights and l ≤ u. Does not allocate.
InputCheck checkProblem(const HqpProblem& problem);

}  // namespace mocca::qp
