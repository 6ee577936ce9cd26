#pragma once
// The dual start of a cold level (internal to mocca_qp; HqpOptions::dualStart, docs/qp.md step
// 2): the active set of the level's least-squares QP made strictly convex,
//
//   min ½‖B z − d‖² + ½ε‖z‖²   subject to   lo_j ≤ c_j + n_jᵀ z ≤ hi_j  (the candidate rows),
//
// with ε = kRegularisation × the largest diagonal entry of BᵀB, solved by the Goldfarb–Idnani
// dual method (dual_qp.hpp). The cascade's primal iterations start from that active set; ε
// chooses where they start, never the solution. Sized at construction; no allocation after.

#include <Eigen/Core>
#include <vector>

#include "dual_qp.hpp"

namespace mocca::qp::detail {

class DualStart {
 public:
  /// ε relative to the largest diagonal entry of BᵀB: small enough that the strictly convex
  /// QP's active set is one of the level's optima (bench hqp), large enough that H's condition
  /// number, at most 1 + r · 1e8 (BᵀB's largest eigenvalue is at most its trace, r times its
  /// largest diagonal entry), leaves the dual method's factors accurate.
  static constexpr double kRegularisation = 1e-8;

  /// n: the largest dimension of z; maxRows: the most candidate rows.
  DualStart(int n, int maxRows);

  /// Starts a new set of candidate rows, for z of dimension r.
  void clear(int r) {
    r_ = r;
    numRows_ = 0;
  }
  /// Adds a candidate row: the caller's index `row`, its normal n_j (r entries), its value at
  /// z = 0, its bounds (±inf allowed) and how far it may end outside them.
  void addRow(int row, const double* normal, double value, double lower, double upper,
              double tolerance);
  int numRows() const { return numRows_; }
  /// The caller's index of candidate c.
  int row(int c) const { return rows_[c]; }

  /// Solves the QP with the least-squares rows B (mB × r, a block of a column-major matrix
  /// with leading dimension ldB) and their targets d (mB). Returns false without solving when
  /// there is no candidate row or B is zero; else whether the dual method found the optimum
  /// within maxIterations (only then is the active set below meaningful).
  bool solve(const double* B, int ldB, int mB, const double* d, int maxIterations);
  /// Row additions and drops of the last solve (0 when it did not solve).
  int iterations() const { return iterations_; }
  int numActive() const { return dual_.numActive(); }
  /// The caller's index of the a-th active row, and its side (+1 upper bound, −1 lower).
  int activeRow(int a) const { return rows_[dual_.activeRow(a)]; }
  int activeSide(int a) const { return dual_.activeSide(a); }

 private:
  DualQp dual_;
  int r_ = 0, numRows_ = 0, iterations_ = 0;
  Eigen::MatrixXd hessian_;                             // BᵀB + ε I (r × r)
  Eigen::MatrixXd normals_;                             // column c: candidate c's normal
  Eigen::VectorXd gradient_;                            // −Bᵀd
  Eigen::VectorXd values_, lower_, upper_, tolerance_;  // per candidate
  std::vector<int> rows_;                               // per candidate: the caller's row index
};

}  // namespace mocca::qp::detail
