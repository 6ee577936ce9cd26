#include "working_set_qr.hpp"

#include <algorithm>
#include <cmath>

#include "givens.hpp"
#include "householder.hpp"

namespace mocca::qp::detail {

WorkingSetQr::WorkingSetQr(int n, int maxCols, int maxK, int maxRows) {
  N.setZero(n, maxCols);
  tau.setZero(maxCols);
  perm.assign(maxCols, 0);
  Q.setZero(n, n);
  R.setZero(n, n);
  rows.assign(std::max(maxRows, 1), 0);
  K.setZero(maxK, n);
  work_.setZero(n + 1);
  dropPerm_.assign(maxCols, 0);
}

int WorkingSetQr::factorise(int r, int t, double rankTol) {
  rank = t > 0 ? deferredQr(N.data(), static_cast<int>(N.rows()), r, t, rankTol, perm.data(),
                            tau.data())
               : 0;
  explicitQ = false;
  kValid = false;
  implicitAdds = kImplicitAdds;
  return rank;
}

void WorkingSetQr::makeExplicit(int r) {
  const int ldN = static_cast<int>(N.rows());
  const int ldQ = static_cast<int>(Q.rows());
  Q.topLeftCorner(r, r).setIdentity();
  applyQtToRows(N.data(), ldN, r, rank, tau.data(), Q.data(), ldQ, r);
  for (int c = 0; c < rank; ++c) R.col(c).head(c + 1) = N.col(c).head(c + 1);
  explicitQ = true;
}

void WorkingSetQr::kLoseFirstColumn(int r) {
  for (int c = 0; c + 1 < r - rank; ++c) K.col(c).head(kRows) = K.col(c + 1).head(kRows);
  kValid = ++kUpdates < kMaxKUpdates;
}

bool WorkingSetQr::add(int r, const double* c, double cNorm, int row, double rankTol) {
  // The first row after a factorisation from scratch (on a warm tick, usually the one row that
  // completes the guess) joins the implicit Q as one more Householder column (Qᵀu, then a
  // reflector on its last r − ρ entries: what the QR does with a last column), without forming
  // Q, which costs about as much as that factorisation (bench hqp's momentum level: p99 tick
  // −8 µs). Later rows go by Givens rotations on the explicit Q: with Q implicit, each later
  // iteration's K = B Q₂ costs 4 mB r ρ flops instead of 2 mB r (r − ρ) (cold solves slower).
  const Eigen::Map<const Eigen::VectorXd> u(c, r);
  const int ldN = static_cast<int>(N.rows());
  if (!explicitQ && implicitAdds > 0) {
    --implicitAdds;
    if (rank >= r) return false;
    N.col(rank).head(r) = u * (1.0 / cNorm);
    double* col = N.data() + static_cast<long>(rank) * ldN;
    applyQt(N.data(), ldN, r, rank, tau.data(), col);
    if (!(N.col(rank).segment(rank, r - rank).norm() > rankTol)) return false;
    tau[rank] = makeReflector(col + rank, r - rank);
    if (kValid) {  // K = B Q₂ ← K H (the new reflector on Q₂'s columns)
      applyReflectorToRows(col + rank, tau[rank], K.data(), K.rows(), kRows, r - rank);
      kLoseFirstColumn(r);
    }
    rows[rank] = row;
    ++rank;
    return true;
  }
  if (!explicitQ) makeExplicit(r);
  work_.head(r - rank).noalias() = Q.block(0, rank, r, r - rank).transpose() * u;
  work_.head(r - rank) /= cNorm;
  for (int i = r - rank - 1; i >= 1; --i) {
    const double a = work_[i - 1], b = work_[i];
    if (b == 0.0) continue;
    const double h = givensNorm(a, b), cs = a / h, sn = b / h;
    work_[i - 1] = h;
    work_[i] = 0.0;
    rotateColumns(&Q(0, rank + i - 1), &Q(0, rank + i), r, cs, sn);
    if (kValid) rotateColumns(&K(0, i - 1), &K(0, i), kRows, cs, sn);
  }
  if (rank >= r || !(std::abs(work_[0]) > rankTol)) return false;
  if (kValid) kLoseFirstColumn(r);  // Q₂'s first column joins Q₁
  R.col(rank).head(rank).noalias() = Q.topLeftCorner(r, rank).transpose() * u;
  R.col(rank).head(rank) /= cNorm;
  R(rank, rank) = work_[0];
  rows[rank] = row;
  ++rank;
  return true;
}

void WorkingSetQr::drop(int r, int pos, const Eigen::MatrixXd& rowVectors,
                        const Eigen::VectorXd& rowNorms, const Eigen::MatrixXd& B, double rankTol) {
  // With Q implicit, the first pos reflectors are those of the rows before pos (the QR takes its
  // columns in order), so they are kept and only the rows after pos are factorised again,
  // through them: on a warm tick the row released is usually one of the last (rows in index
  // order, limits last), where forming Q for Givens rotations cost about as much as the working
  // set's factorisation (bench hqp's p99 ticks: the momentum level releases one limit row of its
  // guess).
  const int ldN = static_cast<int>(N.rows());
  const int ldQ = static_cast<int>(Q.rows());
  if (!explicitQ) {
    const int tail = rank - 1 - pos;
    double* T = N.data() + static_cast<long>(pos) * ldN;
    for (int c = 0; c < tail; ++c) {
      const int j = rows[pos + 1 + c];
      rows[pos + c] = j;
      N.col(pos + c).head(r) = rowVectors.col(j).head(r) * (1.0 / rowNorms[j]);
    }
    applyQtToColumns(N.data(), ldN, r, pos, tau.data(), T, ldN, tail);
    // The rows after pos stay independent of the others (to rounding): deferredQr() then
    // leaves them in their order. If it finds one dependent, the working set is factorised
    // from scratch at the next iteration instead, which drops it as usual.
    const int rk = tail > 0 ? deferredQr(T + pos, ldN, r - pos, tail, rankTol, dropPerm_.data(),
                                         tau.data() + pos)
                            : 0;
    if (rk < tail) updatable = false;
    rank = pos + rk;
    kValid = false;
    return;
  }
  for (int c = pos; c + 1 < rank; ++c) rows[c] = rows[c + 1];
  deleteTriangularColumn(R.data(), ldQ, rank, pos, Q.data(), ldQ, r);
  --rank;
  if (kValid) {  // Q₁'s last column joins Q₂ in front: K gains B q as its first column
    for (int c = r - rank - 1; c >= 1; --c) K.col(c).head(kRows) = K.col(c - 1).head(kRows);
    K.col(0).head(kRows).noalias() = B.topLeftCorner(kRows, r) * Q.col(rank).head(r);
    kValid = ++kUpdates < kMaxKUpdates;
  }
}

}  // namespace mocca::qp::detail
