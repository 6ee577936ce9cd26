// The dual start (src/qp/dual_start.hpp) on its own: on B = I its regularised QP's active set is
// the set of rows that the targets violate, with their sides and the caller's row indices; it
// declines without candidate rows or with B = 0.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>

#include "../../src/qp/dual_start.hpp"

namespace {

using mocca::qp::detail::DualStart;

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(DualStart, OnAnIdentityMatrixTheActiveRowsAreTheBoundsTheTargetsViolate) {
  const int r = 6;
  const Eigen::MatrixXd B = 2.0 * Eigen::MatrixXd::Identity(r, r);
  Eigen::MatrixXd store = Eigen::MatrixXd::Zero(r + 3, r);  // B in a larger column-major store
  store.topRows(r) = B;
  // min ½‖B z − d‖²: z = d / 2 unconstrained, i.e. (0.5, 3, −2, 1, −4, 0.2).
  const Eigen::VectorXd d = (Eigen::VectorXd(r) << 1.0, 6.0, -4.0, 2.0, -8.0, 0.4).finished();
  DualStart dual(r, 8);
  dual.clear(r);
  // Candidate rows z_i ∈ [−1, 1] on components 0..4, caller's indices 100 + i; 10 + z_5 ∈ [9, 11].
  for (int i = 0; i < 5; ++i) {
    Eigen::VectorXd normal = Eigen::VectorXd::Unit(r, i);
    dual.addRow(100 + i, normal.data(), 0.0, -1.0, 1.0, 1e-12);
  }
  Eigen::VectorXd normal = Eigen::VectorXd::Unit(r, 5);
  dual.addRow(7, normal.data(), 10.0, 9.0, 11.0, 1e-12);
  // A row without bounds never binds.
  dual.addRow(8, normal.data(), 0.0, -kInf, kInf, 1e-12);
  ASSERT_EQ(dual.numRows(), 7);
  EXPECT_EQ(dual.row(5), 7);
  ASSERT_TRUE(dual.solve(store.data(), static_cast<int>(store.rows()), r, d.data(), 50));
  // Rows 101 (z₁ = 3 > 1), 102 (z₂ = −2 < −1) and 104 (z₄ = −4 < −1) are active.
  ASSERT_EQ(dual.numActive(), 3);
  int seen = 0;
  for (int a = 0; a < dual.numActive(); ++a) {
    const int row = dual.activeRow(a);
    const int side = dual.activeSide(a);
    const int expected = row == 101 ? 1 : -1;
    EXPECT_TRUE(row == 101 || row == 102 || row == 104) << row;
    EXPECT_EQ(side, expected) << row;
    seen |= row == 101 ? 1 : row == 102 ? 2 : row == 104 ? 4 : 8;
  }
  EXPECT_EQ(seen, 7);
  EXPECT_EQ(dual.iterations(), 3);  // one addition per active row, no drop
}

TEST(DualStart, DeclinesWithoutCandidateRowsOrWithAZeroMatrix) {
  const int r = 3;
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(r, r);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(r, 5.0);
  DualStart dual(r, 4);
  dual.clear(r);
  EXPECT_FALSE(dual.solve(B.data(), r, r, d.data(), 50));
  EXPECT_EQ(dual.iterations(), 0);
  const Eigen::VectorXd normal = Eigen::VectorXd::Unit(r, 0);
  dual.addRow(0, normal.data(), 0.0, -1.0, 1.0, 1e-12);
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(r, r);
  EXPECT_FALSE(dual.solve(zero.data(), r, r, d.data(), 50));
  // The iteration limit: the row enters at the first iteration, which a limit of 0 forbids.
  EXPECT_FALSE(dual.solve(B.data(), r, r, d.data(), 0));
  EXPECT_TRUE(dual.solve(B.data(), r, r, d.data(), 50));
  ASSERT_EQ(dual.numActive(), 1);
  EXPECT_EQ(dual.activeSide(0), 1);
}

}  // namespace
