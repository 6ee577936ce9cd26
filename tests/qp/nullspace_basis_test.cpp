// The nullspace basis with deferred reflectors (src/qp/nullspace_basis.hpp) against the basis
// formed explicitly, Z ← Z Q₂ at every elimination: projections of dense and sparse rows, Z z,
// the rows' projections finished through the pending reflectors, and materialise(), on the
// identity base and on an explicit one; Z stays orthonormal and orthogonal to the rows
// eliminated.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "../../src/qp/householder.hpp"
#include "../../src/qp/nullspace_basis.hpp"

namespace {

using mocca::qp::detail::NullspaceBasis;

constexpr int kN = 14;
constexpr double kTol = 1e-12;

// Eliminates the m rows A (m × n) from both bases: the QR of (A Z)ᵀ by pivotedQr(), its
// reflectors deferred in `basis`, and Zref ← Zref Q[:, ρ:] with Q formed from the same
// reflectors.
int eliminate(NullspaceBasis& basis, Eigen::MatrixXd& Zref, const Eigen::MatrixXd& A) {
  const int r = static_cast<int>(Zref.cols()), m = static_cast<int>(A.rows());
  Eigen::MatrixXd P = (A * Zref).transpose();  // r × m
  std::vector<int> perm(m);
  std::vector<double> tau(m), norm2(2 * m + 2);
  const int rho = mocca::qp::detail::pivotedQr(P.data(), r, r, m, 0.0, 1e-9, perm.data(),
                                               tau.data(), norm2.data());
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(r, r);
  mocca::qp::detail::applyQToColumns(P.data(), r, r, rho, tau.data(), Q.data(), r, r);
  basis.eliminate(P.data(), r, tau.data(), rho);
  const Eigen::MatrixXd next = Zref * Q.rightCols(r - rho);
  Zref = next;
  return rho;
}

// Every operation of the basis against the explicit Zref.
void expectMatches(NullspaceBasis& basis, const Eigen::MatrixXd& Zref, std::mt19937& rng,
                   const char* step) {
  SCOPED_TRACE(step);
  const int r = static_cast<int>(Zref.cols());
  ASSERT_EQ(basis.r, r);
  std::normal_distribution<double> g(0.0, 1.0);
  // A dense row and a sparse one (three non-zeros).
  Eigen::VectorXd a(kN);
  for (int i = 0; i < kN; ++i) a[i] = g(rng);
  std::vector<int> idx = {1, 6, 11};
  std::vector<double> val = {g(rng), g(rng), g(rng)};
  Eigen::VectorXd sparse = Eigen::VectorXd::Zero(kN);
  for (int t = 0; t < 3; ++t) sparse[idx[t]] = val[t];
  Eigen::VectorXd out(kN);
  basis.projectRow(a.data(), -1, nullptr, nullptr, out.data());
  EXPECT_LE((out.head(r) - Zref.transpose() * a).cwiseAbs().maxCoeff(), kTol);
  basis.projectRow(sparse.data(), 3, idx.data(), val.data(), out.data());
  EXPECT_LE((out.head(r) - Zref.transpose() * sparse).cwiseAbs().maxCoeff(), kTol);
  // Z z.
  Eigen::VectorXd z(r), x(kN);
  for (int i = 0; i < r; ++i) z[i] = g(rng);
  basis.applyZ(z.data(), x.data());
  EXPECT_LE((x - Zref * z).cwiseAbs().maxCoeff(), kTol);
  // Rows × Zb finished through the pending reflectors.
  Eigen::MatrixXd rows(3, kN);
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < kN; ++c) rows(i, c) = g(rng);
  Eigen::MatrixXd X(3, kN);
  if (basis.identity)
    X.leftCols(kN) = rows;
  else
    X.leftCols(basis.rBase) = rows * basis.Z.middleCols(basis.zOff, basis.rBase);
  basis.finishRows(X.data(), X.rows(), 3);
  EXPECT_LE((X.leftCols(r) - rows * Zref).cwiseAbs().maxCoeff(), kTol);
  // The costs: through the pending reflectors, or through Z once formed.
  if (basis.nPend == 0) {
    EXPECT_EQ(basis.pendingExtra(-1), 0.0);
  } else {
    EXPECT_GT(basis.materialiseCost(), 0.0);
  }
}

TEST(NullspaceBasis, DeferredEliminationsMatchTheExplicitBasis) {
  for (int seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    auto randomRows = [&](int m) {
      Eigen::MatrixXd A(m, kN);
      for (int i = 0; i < m; ++i)
        for (int c = 0; c < kN; ++c) A(i, c) = g(rng);
      return A;
    };
    NullspaceBasis basis(kN);
    basis.reset();
    Eigen::MatrixXd Zref = Eigen::MatrixXd::Identity(kN, kN);
    expectMatches(basis, Zref, rng, "identity");
    // Two eliminations pending on the identity base; the second has a dependent row.
    Eigen::MatrixXd A1 = randomRows(3);
    EXPECT_EQ(eliminate(basis, Zref, A1), 3);
    Eigen::MatrixXd A2 = randomRows(3);
    A2.row(2) = 0.5 * A2.row(0) - A2.row(1);
    EXPECT_EQ(eliminate(basis, Zref, A2), 2);
    EXPECT_EQ(basis.nPend, 5);
    EXPECT_TRUE(basis.identity);
    expectMatches(basis, Zref, rng, "pending on the identity");
    basis.materialise();
    EXPECT_EQ(basis.nPend, 0);
    EXPECT_FALSE(basis.identity);
    EXPECT_LE((basis.Z.middleCols(basis.zOff, basis.r) - Zref).cwiseAbs().maxCoeff(), kTol);
    expectMatches(basis, Zref, rng, "formed");
    // Pending on an explicit base, then formed again.
    Eigen::MatrixXd A3 = randomRows(2);
    EXPECT_EQ(eliminate(basis, Zref, A3), 2);
    expectMatches(basis, Zref, rng, "pending on an explicit base");
    basis.materialise();
    expectMatches(basis, Zref, rng, "formed again");
    // Orthonormal, and orthogonal to every row eliminated.
    const Eigen::MatrixXd Z = basis.Z.middleCols(basis.zOff, basis.r);
    EXPECT_LE(
        (Z.transpose() * Z - Eigen::MatrixXd::Identity(basis.r, basis.r)).cwiseAbs().maxCoeff(),
        kTol);
    EXPECT_LE((A1 * Z).cwiseAbs().maxCoeff(), kTol);
    EXPECT_LE((A2 * Z).cwiseAbs().maxCoeff(), kTol);
    EXPECT_LE((A3 * Z).cwiseAbs().maxCoeff(), kTol);
    // Eliminating the rest leaves no freedom.
    eliminate(basis, Zref, randomRows(kN));
    EXPECT_EQ(basis.r, 0);
  }
}

}  // namespace
