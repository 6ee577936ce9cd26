#pragma once
// Goldfarb–Idnani dual active-set method for a strictly convex QP with two-sided rows (internal
// to mocca_qp; the cascade uses it to find a cold level's active set, see docs/qp.md):
//
//   min ½ zᵀ H z + gᵀ z   subject to   lo_j ≤ c_j + N_jᵀ z ≤ hi_j,   j = 0 … m−1,
//
// with H symmetric positive definite, N an n × m matrix whose column j is row j's normal, and
// bounds ±inf allowed. The method starts at the unconstrained minimum and adds, one at a time,
// the row that is most violated (in its own scale, violation / ‖N_j‖), keeping the iterate optimal
// for the rows taken so far (dual feasible) and dropping a row whose multiplier would change sign
// (Goldfarb & Idnani, Math. Programming 27, 1983). The factors are those of the paper: H = L Lᵀ
// and J = L⁻ᵀ Q with Qᵀ-triangularised active normals, Jᵀ N_A = [R; 0], updated when a row
// enters (one Householder reflector on J's last columns) or leaves (Givens rotations), O(n²)
// each. Every iteration adds or drops one row, and the dual objective rises at every step of
// positive length; bench hqp's momentum level takes about 2.5 per row active at its optimum.
//
// All storage is sized at construction; solve() does not allocate.

#include <Eigen/Core>
#include <vector>

#include "mocca/qp/status.hpp"

namespace mocca::qp::detail {

class DualQp {
 public:
  DualQp(int maxN, int maxRows);

  /// Solves the QP above. H: n × n, leading dimension ldH, lower triangle read, positive
  /// definite with no Cholesky pivot below 1e-14 of its largest diagonal entry (a condition
  /// number up to about 1e14). N: n × m, leading dimension ldN. tol[j] ≥ 0: how far row j may be
  /// outside [lo_j, hi_j] at the solution; a violated row found dependent on the rows taken, with
  /// no multiplier able to give way, is passed over while it is within 10 tol[j] (rounding of z,
  /// accurate to about eps · cond(H)), so such a row may end up to 10 tol[j] outside.
  /// Returns kOptimal; kInfeasible when a violated row cannot be met with the rows taken (the
  /// constraints have no common point); kBadInput when H is not positive definite in that sense,
  /// an entry of g, c, N or tol is not finite (or tol < 0), an interval is empty or NaN
  /// (lo > hi, lo = +inf, hi = −inf), or a size exceeds the capacity; kMaxIterations after
  /// maxIterations row additions and drops. z, the active set and the multipliers describe the
  /// last iterate.
  SolveStatus solve(int n, int m, const double* H, int ldH, const double* g, const double* N,
                    int ldN, const double* c, const double* lo, const double* hi, const double* tol,
                    int maxIterations);

  /// The solution (first n entries).
  const Eigen::VectorXd& z() const { return z_; }
  int numActive() const { return numActive_; }
  /// Row of the i-th active constraint, i < numActive().
  int activeRow(int i) const { return activeRow_[i]; }
  /// +1: held at its upper bound hi, −1: at its lower bound lo.
  int activeSide(int i) const { return activeSide_[i]; }
  /// Multiplier of the i-th active constraint, ≥ 0 for the row oriented into its interval:
  /// ∇f(z) = Σ_i u_i σ_i N_row(i) with σ_i = −activeSide(i).
  double multiplier(int i) const { return multipliers_[i]; }
  /// Row additions and drops of the last solve.
  int iterations() const { return iterations_; }

 private:
  /// A row's part in the solve.
  enum class RowPart : signed char {
    kOpen,        ///< not taken (it may enter when violated)
    kTaken,       ///< active
    kPassedOver,  ///< violated, dependent on the rows taken, within kPassedOver tolerances
  };
  /// H = L Lᵀ and J = L⁻ᵀ; false if H is not positive definite (a pivot ≤ 1e-14 of H's
  /// largest diagonal entry, or a non-finite one).
  bool factorise(int n, const double* H, int ldH);
  // Removes active constraint l (R's column l, its row freed) and restores R's triangular form
  // with Givens rotations, which J's columns follow.
  void drop(int l, int n);

  int maxN_, maxRows_;
  Eigen::MatrixXd J_;                    // n × n: L⁻ᵀ Q
  Eigen::MatrixXd R_;                    // q × q upper triangular
  Eigen::VectorXd z_;                    // the iterate
  Eigen::VectorXd projected_;            // Jᵀ v of the entering row's normal (at the start: of g)
  Eigen::VectorXd primalStep_;           // z's direction, J₂ d₂
  Eigen::VectorXd multiplierStep_;       // how the active multipliers change, R⁻¹ d₁
  Eigen::VectorXd multipliers_;          // the active rows' multipliers
  Eigen::VectorXd rowValue_;             // c + Nᵀ z of every row
  Eigen::VectorXd rowNorm_;              // ‖N_j‖
  Eigen::VectorXd entering_;             // the entering row's normal, oriented into its interval
  std::vector<int> activeRow_;           // per active constraint: its row
  std::vector<signed char> activeSide_;  // per active constraint: +1 upper bound, −1 lower
  std::vector<RowPart> rowPart_;         // per row
  int numActive_ = 0, iterations_ = 0;
};

}  // namespace mocca::qp::detail
