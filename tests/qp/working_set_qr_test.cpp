// The working set's QR (src/qp/working_set_qr.hpp): after every add and drop, implicit and
// explicit, the factors are those of a fresh QR of the same rows in the same order (Q₁ R = Nᵀ,
// Q orthogonal, R equal to the fresh R up to the signs of its rows, Q₂ orthogonal to every row),
// a row that depends on the others is refused, and the tracked product K = B Q₂ equals B Q₂
// formed afresh.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "../../src/qp/householder.hpp"
#include "../../src/qp/working_set_qr.hpp"

namespace {

using mocca::qp::detail::WorkingSetQr;

constexpr int kDim = 12;   // r
constexpr int kRows = 10;  // candidate rows
constexpr int kBRows = 7;  // least-squares rows of the tracked product
constexpr double kTol = 1e-12;

struct Fixture {
  Eigen::MatrixXd U;      // r × kRows: the rows (not scaled), one per column
  Eigen::VectorXd norms;  // their norms
  Eigen::MatrixXd B;      // kBRows × r
  explicit Fixture(std::mt19937& rng) {
    std::normal_distribution<double> g(0.0, 1.0);
    U.resize(kDim, kRows);
    B.resize(kBRows, kDim);
    for (int c = 0; c < kRows; ++c)
      for (int i = 0; i < kDim; ++i) U(i, c) = g(rng) * (1.0 + c);  // rows of different sizes
    for (int i = 0; i < kBRows; ++i)
      for (int c = 0; c < kDim; ++c) B(i, c) = g(rng);
    norms = U.colwise().norm().transpose();
  }
};

// Q (r × r) and R (ρ × ρ) of the factorisation, whichever form it is in.
void factors(const WorkingSetQr& ws, int r, Eigen::MatrixXd& Q, Eigen::MatrixXd& R) {
  const int rho = ws.rank;
  if (ws.explicitQ) {
    Q = ws.Q.topLeftCorner(r, r);
    R = ws.R.topLeftCorner(rho, rho).triangularView<Eigen::Upper>();
    return;
  }
  Q = Eigen::MatrixXd::Identity(r, r);
  mocca::qp::detail::applyQToColumns(ws.N.data(), static_cast<int>(ws.N.rows()), r, rho,
                                     ws.tau.data(), Q.data(), r, r);
  R = ws.N.topLeftCorner(rho, rho).triangularView<Eigen::Upper>();
}

// The unit-scaled rows held, in the factorisation's order (columns).
Eigen::MatrixXd heldRows(const WorkingSetQr& ws, const Fixture& f) {
  Eigen::MatrixXd Nt(kDim, ws.rank);
  for (int i = 0; i < ws.rank; ++i) Nt.col(i) = f.U.col(ws.rows[i]) / f.norms[ws.rows[i]];
  return Nt;
}

void expectConsistent(const WorkingSetQr& ws, const Fixture& f, const char* step) {
  SCOPED_TRACE(step);
  const int r = kDim, rho = ws.rank;
  Eigen::MatrixXd Q, R;
  factors(ws, r, Q, R);
  const Eigen::MatrixXd Nt = heldRows(ws, f);
  EXPECT_LE((Q.transpose() * Q - Eigen::MatrixXd::Identity(r, r)).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LE((Q.leftCols(rho) * R - Nt).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LE((Nt.transpose() * Q.rightCols(r - rho)).cwiseAbs().maxCoeff(), kTol);
  // A fresh QR of the same rows in the same order: R is unique up to the signs of its rows.
  if (rho > 0) {
    Eigen::HouseholderQR<Eigen::MatrixXd> fresh(Nt);
    const Eigen::MatrixXd Rf =
        fresh.matrixQR().topLeftCorner(rho, rho).triangularView<Eigen::Upper>();
    for (int i = 0; i < rho; ++i) {
      const double sign = (R(i, i) > 0) == (Rf(i, i) > 0) ? 1.0 : -1.0;
      EXPECT_LE((R.row(i) - sign * Rf.row(i)).cwiseAbs().maxCoeff(), 1e-11) << "row " << i;
    }
  }
  if (ws.kValid) {
    const Eigen::MatrixXd K = f.B * Q.rightCols(r - rho);
    EXPECT_LE((ws.K.topLeftCorner(kBRows, r - rho) - K).cwiseAbs().maxCoeff(), kTol);
  }
}

// Factorises rows[0..t) from scratch, as the cascade does (unit-scaled columns of N).
void factorise(WorkingSetQr& ws, const Fixture& f, const std::vector<int>& rows) {
  const int t = static_cast<int>(rows.size());
  for (int c = 0; c < t; ++c) ws.N.col(c).head(kDim) = f.U.col(rows[c]) / f.norms[rows[c]];
  const int rho = ws.factorise(kDim, t, 1e-9);
  ASSERT_EQ(rho, t);
  for (int i = 0; i < rho; ++i) ws.rows[i] = rows[ws.perm[i]];
  ws.updatable = true;
}

// Starts tracking K = B Q₂.
void trackK(WorkingSetQr& ws, const Fixture& f) {
  Eigen::MatrixXd Q, R;
  factors(ws, kDim, Q, R);
  ws.K.topLeftCorner(kBRows, kDim - ws.rank) = f.B * Q.rightCols(kDim - ws.rank);
  ws.kValid = true;
  ws.kRows = kBRows;
  ws.kUpdates = 0;
}

bool add(WorkingSetQr& ws, const Fixture& f, int row) {
  return ws.add(kDim, f.U.col(row).data(), f.norms[row], row, 1e-9);
}

TEST(WorkingSetQr, AddsAndDropsMatchAFreshFactorisation) {
  for (int seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    const Fixture f(rng);
    WorkingSetQr ws(kDim, kDim + 2, kBRows, kRows);
    ws.reset();
    factorise(ws, f, {0, 1, 2, 3});
    trackK(ws, f);
    expectConsistent(ws, f, "factorised");
    ASSERT_TRUE(add(ws, f, 4));  // joins the implicit Q as a reflector
    EXPECT_FALSE(ws.explicitQ);
    expectConsistent(ws, f, "implicit add");
    ASSERT_TRUE(add(ws, f, 5));  // Givens rotations on the explicit Q
    EXPECT_TRUE(ws.explicitQ);
    expectConsistent(ws, f, "explicit add");
    ws.drop(kDim, 1, f.U, f.norms, f.B, 1e-9);
    expectConsistent(ws, f, "explicit drop");
    EXPECT_EQ(ws.rank, 5);
    ASSERT_TRUE(add(ws, f, 6));
    ASSERT_TRUE(add(ws, f, 7));
    ws.drop(kDim, ws.rank - 1, f.U, f.norms, f.B, 1e-9);  // the last
    ws.drop(kDim, 0, f.U, f.norms, f.B, 1e-9);            // the first
    expectConsistent(ws, f, "explicit adds and drops");
    EXPECT_EQ(ws.rank, 5);
    // Implicit drop: the rows after the one dropped are factorised again through the
    // reflectors before it, in their order.
    factorise(ws, f, {0, 1, 2, 3, 4, 5});
    ws.drop(kDim, 2, f.U, f.norms, f.B, 1e-9);
    EXPECT_FALSE(ws.explicitQ);
    EXPECT_TRUE(ws.updatable);
    EXPECT_EQ(ws.rank, 5);
    EXPECT_EQ(ws.rows[2], 3);
    EXPECT_EQ(ws.rows[4], 5);
    expectConsistent(ws, f, "implicit drop");
    ASSERT_TRUE(add(ws, f, 8));  // the implicit add was not used since the factorisation
    expectConsistent(ws, f, "implicit add after a drop");
  }
}

TEST(WorkingSetQr, RefusesARowThatDependsOnTheOthers) {
  std::mt19937 rng(7);
  Fixture f(rng);
  // Row 9 is a combination of rows 0 and 2.
  f.U.col(9) = 0.3 * f.U.col(0) - 2.0 * f.U.col(2);
  f.norms[9] = f.U.col(9).norm();
  for (const bool explicitForm : {false, true}) {
    SCOPED_TRACE(explicitForm);
    WorkingSetQr ws(kDim, kDim + 2, kBRows, kRows);
    ws.reset();
    factorise(ws, f, {0, 1, 2});
    if (explicitForm) ws.makeExplicit(kDim);
    trackK(ws, f);
    EXPECT_FALSE(add(ws, f, 9));
    EXPECT_EQ(ws.rank, 3);
    expectConsistent(ws, f, "refused");
    EXPECT_TRUE(add(ws, f, 4));
    expectConsistent(ws, f, "accepted");
  }
}

TEST(WorkingSetQr, TrackedProductIsFormedAfreshAfterItsUpdateLimit) {
  std::mt19937 rng(3);
  const Fixture f(rng);
  WorkingSetQr ws(kDim, kDim + 2, kBRows, kRows);
  ws.reset();
  factorise(ws, f, {0});
  ws.makeExplicit(kDim);
  trackK(ws, f);
  int updates = 0;
  for (int cycle = 0; ws.kValid && cycle < 40; ++cycle) {
    ASSERT_TRUE(add(ws, f, 1 + cycle % 8));
    ++updates;
    if (ws.kValid) expectConsistent(ws, f, "add");
    ws.drop(kDim, ws.rank - 1, f.U, f.norms, f.B, 1e-9);
    ++updates;
  }
  EXPECT_FALSE(ws.kValid);
  EXPECT_EQ(updates, WorkingSetQr::kMaxKUpdates);
}

}  // namespace
