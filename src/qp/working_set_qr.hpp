#pragma once
// The QR factorisation of an active-set working set and its updates (internal to mocca_qp; the
// cascade's iterations, cascade_iterate.cpp; docs/qp.md, step 2). The working set's rows are
// unit-scaled projected rows u = C_j Z / ‖C_j Z‖ of length r, taken as the columns of
// Nᵀ = Q R. Q is kept implicit (Householder reflectors in N and tau, as deferredQr() leaves them)
// from a factorisation from scratch until an update needs it explicit (Q, R, updated by Givens
// rotations). Alongside, a product K = B Q₂ (B: the least-squares rows) can be tracked through
// the same updates, so that the next least-squares step need not form it again.
// Sized at construction; no allocation afterwards.

#include <Eigen/Core>
#include <vector>

namespace mocca::qp::detail {

class WorkingSetQr {
 public:
  /// n: the largest r; maxCols: the most rows factorised at once (columns of N); maxK: the most
  /// rows of a tracked product K; maxRows: the largest row index + 1 (rows[]).
  WorkingSetQr(int n, int maxCols, int maxK, int maxRows);

  // ---- the factorisation (read by the iterations' least-squares step and multipliers) ----
  /// Implicit form: columns [0, rank) hold the reflectors below the diagonal and R on and above
  /// it (also the caller's scratch for other QRs between working sets, e.g. a level's equality
  /// rows: the direct step and the elimination).
  Eigen::MatrixXd N;
  Eigen::VectorXd tau;     ///< the reflectors' τ
  std::vector<int> perm;   ///< factorise()'s column permutation (and the caller's scratch)
  Eigen::MatrixXd Q, R;    ///< explicit form (r × r and rank × rank), when explicitQ
  std::vector<int> rows;   ///< rows[0..rank): the row (caller's index) of each column
  int rank = 0;            ///< ρ: the number of independent rows held
  bool updatable = false;  ///< the factorisation may be updated (else refactorise)
  bool explicitQ = false;  ///< Q and R are explicit (else N, tau)
  int implicitAdds = 0;    ///< rows the implicit Q may still take as reflectors
  // ---- the tracked product K = B Q₂ (columns [0, r − rank)) ----
  Eigen::MatrixXd K;
  bool kValid = false;
  int kRows = 0;     ///< B's rows
  int kSoft = 0;     ///< soft rows among them (the caller's check that B is unchanged)
  int kUpdates = 0;  ///< updates since K was formed (it is formed afresh after kMaxKUpdates)

  /// Rows added to the implicit Q before it is formed (see add()).
  static constexpr int kImplicitAdds = 1;
  /// Updates before the tracked K is formed afresh (rounding).
  static constexpr int kMaxKUpdates = 32;

  /// Empties the working set (no factorisation, no tracked K): the state at a stage's start.
  void reset() {
    rank = 0;
    updatable = explicitQ = kValid = false;
    implicitAdds = kRows = kSoft = kUpdates = 0;
  }
  /// Factorises the t columns the caller wrote into N (unit-scaled rows, r entries each) by
  /// deferredQr(): columns within rankTol of those taken before are left out. Returns the rank;
  /// perm[i] is the column now at position i (those from the rank on are dependent). Sets the
  /// implicit form, K invalid; rows[] is the caller's to fill (in perm order).
  int factorise(int r, int t, double rankTol);
  /// Forms Q and R explicitly from the implicit form.
  void makeExplicit(int r);
  /// Appends the row c (r entries, not scaled; cNorm its norm) as column `rank`, for row index
  /// `row`: the first after a factorisation joins the implicit Q as one more reflector, later
  /// ones go by Givens rotations on the explicit Q. False if it is within rankTol of the others
  /// (nothing changes then but the rotations within Q₂, which K follows).
  bool add(int r, const double* c, double cNorm, int row, double rankTol);
  /// Removes the column at position pos. Implicit Q: the reflectors before pos are kept and the
  /// columns after it (rows `rowVectors` col rows[i], scaled by 1 / rowNorms[rows[i]]) are
  /// factorised again through them (updatable becomes false if one turns out dependent).
  /// Explicit Q: Givens rotations re-triangularise R; K gains B q (B: the kRows × r block of
  /// `B`) as its first column.
  void drop(int r, int pos, const Eigen::MatrixXd& rowVectors, const Eigen::VectorXd& rowNorms,
            const Eigen::MatrixXd& B, double rankTol);
  /// Q₂'s first column joined Q₁ (a row entered): K loses its first column.
  void kLoseFirstColumn(int r);

 private:
  Eigen::VectorXd work_;       // add()'s Q₂ᵀu
  std::vector<int> dropPerm_;  // drop()'s deferredQr permutation
};

}  // namespace mocca::qp::detail
