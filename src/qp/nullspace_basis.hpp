#pragma once
// The nullspace basis of the cascade (internal to mocca_qp; docs/qp.md, "Deferred
// eliminations"): an orthonormal Z (n × r) of the directions that keep every higher level
// optimal, kept as Z = Zb Q[:, S:]. The base Zb is columns [zOff, zOff + rBase) of Z, or I_n
// while `identity`; Q = H_0 ⋯ H_{S−1} are the S = nPend reflectors the levels' eliminations left
// since Z was last formed, H_i acting on base coordinates [i, rBase) (its vector in column i of
// V from row i, as a factorisation stores it; its τ in tau). r = rBase − nPend. Rows are
// projected through the pending reflectors until that costs more than forming Z (materialise()).
// Sized at construction; no allocation afterwards.

#include <Eigen/Core>

namespace mocca::qp::detail {

class NullspaceBasis {
 public:
  explicit NullspaceBasis(int n);

  int n;              ///< dimension of x
  Eigen::MatrixXd Z;  ///< the explicit base (columns [zOff, zOff + rBase)), unless identity
  int zOff = 0, r = 0, rBase = 0, nPend = 0;
  bool identity = true;  ///< the base is I_n (Z is not read)
  Eigen::MatrixXd V;     ///< the pending reflectors' vectors
  Eigen::VectorXd tau;   ///< their τ

  /// Z = I_n (the start of a solve).
  void reset() {
    identity = true;
    zOff = 0;
    r = rBase = n;
    nPend = 0;
  }
  /// No freedom left: Z is not needed any more.
  void clear() {
    r = rBase = nPend = 0;
    identity = false;
  }
  /// out ← (row Zb)ᵀ for a sparse row (nnz entries idx/val), Zb = the rBase columns of the
  /// base from zOff (Z itself when no elimination is pending); entries `stride` apart.
  void projectSparse(const int* idx, const double* val, int nnz, double* out, int stride) const;
  /// out[0..r) ← (a Z)ᵀ for the x-space row a (dense, or sparse: nnz ≥ 0 entries idx/val);
  /// out must hold rBase entries (the base coordinates are formed in place).
  void projectRow(const double* dense, int nnz, const int* idx, const double* val,
                  double* out) const;
  /// The m rows of X (column-major, leading dimension ldX) hold rows × Zb: applies the pending
  /// reflectors, leaving rows × Z in columns [0, r).
  void finishRows(double* X, long ldX, int m) const;
  /// out (n) ← Z z.
  void applyZ(const double* z, double* out);
  /// Flops a row with nnz non-zeros (−1: dense) costs more through the pending reflectors
  /// than through an explicit Z; and the flops of forming Z (materialise()).
  double pendingExtra(int nnz) const;
  double materialiseCost() const;
  /// Forms Z = Zb Q[:, S:] explicitly (the new base; nothing pending after).
  void materialise();
  /// Z ← Z Q₂ for the QR (rows · Z)ᵀ Π = Q R of rank rho whose reflectors are in N (leading
  /// dimension ldN, as pivotedQr() leaves them) and tauN: deferred, the reflectors join the
  /// pending ones. rho = r: no freedom left (clear()).
  void eliminate(const double* N, int ldN, const double* tauN, int rho);

 private:
  Eigen::MatrixXd pendingQ_;    // materialise(): Q[:, S:] of the pending reflectors (R₀ × r)
  Eigen::MatrixXd newBase_;     // materialise(): Zb Q[:, S:], the new base before it is copied
  Eigen::VectorXd baseCoords_;  // applyZ()'s base coordinates Q [0; z]
};

}  // namespace mocca::qp::detail
