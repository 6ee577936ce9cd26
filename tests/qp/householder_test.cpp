// The Householder kernels the solver factorises with (src/qp/householder.hpp), against dense
// products with the explicit reflector H = I − τ v vᵀ, on every size class the kernels branch on
// (blocks of eight rows, pairs, a scalar remainder; pairs of columns and a last single one).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>
#include <vector>

#include "../../src/qp/householder.hpp"

namespace {

using mocca::qp::detail::applyQtToColumns;
using mocca::qp::detail::applyQtToRows;
using mocca::qp::detail::applyReflectorToColumns;
using mocca::qp::detail::applyReflectorToRows;
using mocca::qp::detail::applyTwoReflectorsToColumns;
using mocca::qp::detail::applyTwoReflectorsToRows;
using mocca::qp::detail::deferredQr;
using mocca::qp::detail::makeReflector;
using mocca::qp::detail::pivotedQr;
using mocca::qp::detail::applyQt;

// A reflector of length len stored as the solver stores it: v[0] holds something else (the
// kernels must treat it as 1), v[1..len) the tail. Returns the explicit H.
Eigen::MatrixXd reflector(std::mt19937& rng, int len, std::vector<double>& v, double& tau) {
  std::normal_distribution<double> n(0.0, 1.0);
  v.assign(len, 0.0);
  for (double& x : v) x = n(rng);
  tau = len > 1 ? makeReflector(v.data(), len) : 0.0;
  Eigen::VectorXd u(len);
  u[0] = 1.0;
  for (int i = 1; i < len; ++i) u[i] = v[i];
  v[0] = 1e300;  // the diagonal of R lives here in the solver's storage: never read
  return Eigen::MatrixXd::Identity(len, len) - tau * u * u.transpose();
}

TEST(Householder, ReflectorIsOrthogonalAndZeroesTheTail) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int len = 2; len <= 9; ++len) {
    Eigen::VectorXd x(len);
    for (int i = 0; i < len; ++i) x[i] = n(rng);
    std::vector<double> v(x.data(), x.data() + len);
    const double tau = makeReflector(v.data(), len);
    Eigen::VectorXd u(len);
    u[0] = 1.0;
    for (int i = 1; i < len; ++i) u[i] = v[i];
    const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(len, len) - tau * u * u.transpose();
    EXPECT_LT((H * H.transpose() - Eigen::MatrixXd::Identity(len, len)).norm(), 1e-14);
    const Eigen::VectorXd Hx = H * x;
    EXPECT_NEAR(Hx[0], v[0], 1e-14 * x.norm());
    EXPECT_NEAR(std::abs(Hx[0]), x.norm(), 1e-14 * x.norm());
    EXPECT_LT(Hx.tail(len - 1).norm(), 1e-14 * x.norm());
  }
}

TEST(Householder, ColumnKernelMatchesDenseProductAndTouchesNothingElse) {
  std::mt19937 rng(2);
  for (int len = 1; len <= 13; ++len) {
    for (int ncols = 0; ncols <= 7; ++ncols) {
      std::vector<double> v;
      double tau;
      const Eigen::MatrixXd H = reflector(rng, len, v, tau);
      const int ld = len + 3;
      Eigen::MatrixXd store = Eigen::MatrixXd::Random(ld, ncols + 1);
      const Eigen::MatrixXd before = store;
      applyReflectorToColumns(v.data(), tau, store.data() + 1, ld, len, ncols);
      Eigen::MatrixXd expected = before;
      expected.block(1, 0, len, ncols) = H * before.block(1, 0, len, ncols);
      EXPECT_LT((store - expected).cwiseAbs().maxCoeff(), 1e-14) << len << " × " << ncols;
    }
  }
}

TEST(Householder, RowKernelMatchesDenseProductAndTouchesNothingElse) {
  std::mt19937 rng(3);
  for (int len = 1; len <= 13; ++len) {
    for (int rows : {0, 1, 2, 3, 7, 8, 9, 10, 17, 19}) {
      std::vector<double> v;
      double tau;
      const Eigen::MatrixXd H = reflector(rng, len, v, tau);
      const int ld = rows + 5;
      Eigen::MatrixXd store = Eigen::MatrixXd::Random(ld, len + 2);
      const Eigen::MatrixXd before = store;
      applyReflectorToRows(v.data(), tau, store.data() + 2 + ld, ld, rows, len);
      Eigen::MatrixXd expected = before;
      expected.block(2, 1, rows, len) = before.block(2, 1, rows, len) * H;
      EXPECT_LT((store - expected).cwiseAbs().maxCoeff(), 1e-14) << rows << " × " << len;
    }
  }
}

TEST(Householder, TwoReflectorKernelMatchesTwoSingleOnes) {
  // H₁ on columns 0.., H₂ on columns 1.. (as consecutive reflectors of a factorisation), in one
  // pass, against the two products one after the other, for every row class of the kernel.
  std::mt19937 rng(6);
  for (int len = 2; len <= 11; ++len) {
    for (int rows : {0, 1, 2, 3, 4, 5, 7, 8, 9, 13}) {
      std::vector<double> v1, v2;
      double tau1, tau2;
      reflector(rng, len, v1, tau1);
      reflector(rng, len - 1, v2, tau2);
      const int ld = rows + 3;
      Eigen::MatrixXd X = Eigen::MatrixXd::Random(ld, len + 1), Y = X;
      applyTwoReflectorsToRows(v1.data(), tau1, v2.data(), tau2, X.data() + 1, ld, rows, len);
      applyReflectorToRows(v1.data(), tau1, Y.data() + 1, ld, rows, len);
      applyReflectorToRows(v2.data(), tau2, Y.data() + 1 + ld, ld, rows, len - 1);
      EXPECT_LT((X - Y).cwiseAbs().maxCoeff(), 1e-14) << rows << " × " << len;
    }
  }
}

TEST(Householder, TwoReflectorColumnKernelMatchesTwoSingleOnes) {
  // The same for columns: H₁ on rows 0.., H₂ on rows 1.., for every column class of the kernel
  // (pairs and a last single one) and every length class (pairs of rows, an odd one).
  std::mt19937 rng(8);
  for (int len = 2; len <= 11; ++len) {
    for (int cols : {0, 1, 2, 3, 4, 5}) {
      std::vector<double> v1, v2;
      double tau1, tau2;
      reflector(rng, len, v1, tau1);
      reflector(rng, len - 1, v2, tau2);
      const int ld = len + 3;
      Eigen::MatrixXd X = Eigen::MatrixXd::Random(ld, cols + 1), Y = X;
      applyTwoReflectorsToColumns(v1.data(), tau1, v2.data(), tau2, X.data() + 1, ld, len, cols);
      applyReflectorToColumns(v1.data(), tau1, Y.data() + 1, ld, len, cols);
      applyReflectorToColumns(v2.data(), tau2, Y.data() + 2, ld, len - 1, cols);
      EXPECT_LT((X - Y).cwiseAbs().maxCoeff(), 1e-14) << len << " × " << cols;
    }
  }
}

// deferredQr() leaves out, at the back, the columns within absTol of the span of those taken:
// on unit columns of random rank with duplicates and near-combinations in random places, the
// rank is the one pivotedQr() finds, Qᵀ A Π is R on the columns taken, and every left-out column
// has at most absTol outside the first ρ rows (all ρ reflectors applied to it too).
TEST(Householder, DeferredQrLeavesOutTheColumnsWithinTheToleranceOfTheOnesTaken) {
  std::mt19937 rng(12);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_int_distribution<int> u(0, 1 << 20);
  const double tol = 1e-9;
  for (int trial = 0; trial < 3000; ++trial) {
    const int m = 2 + u(rng) % 40, cols = 1 + u(rng) % 45;
    const int rank = 1 + u(rng) % std::min(m, cols);
    const bool noisy = trial % 2 == 1;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, cols);
    for (int c = 0; c < cols; ++c) {
      if (c < rank) {
        A.col(c) = Eigen::VectorXd::NullaryExpr(m, [&] { return n(rng); });
      } else if (u(rng) % 3 == 0) {
        A.col(c) = A.col(u(rng) % c);  // a duplicate
      } else {
        for (int q = 0; q < rank; ++q) A.col(c) += n(rng) * A.col(q);
        // Every other trial within the tolerance of the span, not in it: what is left out must
        // still have had every reflector (its entries in R's rows depend on that by more than
        // rounding).
        if (noisy)
          A.col(c) +=
              1e-11 * A.col(c).norm() * Eigen::VectorXd::NullaryExpr(m, [&] { return n(rng); });
      }
      if (A.col(c).norm() > 0) A.col(c).normalize();
    }
    std::vector<int> order(cols);  // dependent columns anywhere, not only last
    for (int c = 0; c < cols; ++c) order[c] = c;
    std::shuffle(order.begin(), order.end(), rng);
    const Eigen::MatrixXd ordered = A;
    for (int c = 0; c < cols; ++c) A.col(c) = ordered.col(order[c]);
    const int ld = m + 1;
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(ld, cols), P = W;
    W.topRows(m) = A;
    P.topRows(m) = A;
    std::vector<int> perm(cols), permP(cols);
    std::vector<double> tau(cols), tauP(cols), norm2(2 * cols);
    const int rho = deferredQr(W.data(), ld, m, cols, tol, perm.data(), tau.data());
    // Exact combinations: the rank pivoting finds. (With the noise, a column taken early with a
    // small remainder can tilt the span taken by noise / remainder, and a near-combination may
    // then stay above the tolerance: the rank is the one the order decides, as for rows entering
    // a working set one by one.)
    if (!noisy) {
      ASSERT_EQ(rho,
                pivotedQr(P.data(), ld, m, cols, 0.0, tol, permP.data(), tauP.data(), norm2.data()))
          << "trial " << trial;
    }
    for (int c = 0; c < rho; ++c) ASSERT_GT(std::abs(W(c, c)), tol);
    std::vector<int> seen(perm);
    std::sort(seen.begin(), seen.end());
    for (int c = 0; c < cols; ++c) ASSERT_EQ(seen[c], c);
    for (int c = 0; c < cols; ++c) {
      Eigen::VectorXd y = A.col(perm[c]);
      applyQt(W.data(), ld, m, rho, tau.data(), y.data());
      for (int i = 0; i < std::min(rho, c + 1); ++i)
        ASSERT_NEAR(y[i], W(i, c), 1e-13) << "trial " << trial << " column " << c;
      if (c < rho) {
        for (int i = c + 1; i < m; ++i) ASSERT_NEAR(y[i], 0.0, 1e-13);
      } else {
        ASSERT_LE(y.tail(m - rho).norm(), tol) << "trial " << trial << " column " << c;
      }
    }
  }
}

TEST(Householder, PivotedQrReconstructsAndRevealsRank) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto [m, cols, rank] :
       {std::tuple{9, 5, 5}, {5, 9, 5}, {12, 8, 3}, {7, 7, 7}, {31, 38, 31}, {38, 31, 20}}) {
    Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(m, rank, [&] { return n(rng); }) *
                        Eigen::MatrixXd::NullaryExpr(rank, cols, [&] { return n(rng); });
    const int ld = m + 2;
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(ld, cols);
    W.topRows(m) = A;
    std::vector<int> perm(cols);
    std::vector<double> tau(cols), norm2(2 * cols);
    const int rho =
        pivotedQr(W.data(), ld, m, cols, 1e-10, 0.0, perm.data(), tau.data(), norm2.data());
    EXPECT_EQ(rho, rank) << m << " × " << cols;
    // Q [R; 0] rebuilt column by column from the stored reflectors equals A Π on the first ρ
    // columns; the trailing block's remaining norm is at the rank tolerance.
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(m, cols);
    for (int c = 0; c < cols; ++c)
      for (int i = 0; i <= std::min(c, rho - 1); ++i) R(i, c) = W(i, c);
    Eigen::MatrixXd QR = R;
    for (int j = rho - 1; j >= 0; --j)
      applyReflectorToColumns(&W(j, j), tau[j], QR.data() + j, m, m - j, cols);
    Eigen::MatrixXd AP(m, cols);
    for (int c = 0; c < cols; ++c) AP.col(c) = A.col(perm[c]);
    EXPECT_LT((QR - AP).norm(), 1e-12 * A.norm()) << m << " × " << cols;
    for (int i = 1; i < rho; ++i)
      EXPECT_LE(std::abs(W(i, i)), std::abs(W(i - 1, i - 1)) * (1 + 1e-12));
  }
}

TEST(Householder, QtToRowsIsTheTransposeOfApplyingQtToEachRow) {
  // X Q row by row equals (Qᵀ xᵀ)ᵀ, the vector routine the solver uses elsewhere.
  std::mt19937 rng(5);
  const int m = 11, k = 6, rows = 13;
  Eigen::MatrixXd W = Eigen::MatrixXd::Random(m, k);
  std::vector<int> perm(k);
  std::vector<double> tau(k), norm2(2 * k);
  ASSERT_EQ(pivotedQr(W.data(), m, m, k, 0.0, 0.0, perm.data(), tau.data(), norm2.data()), k);
  const Eigen::MatrixXd X0 = Eigen::MatrixXd::Random(rows, m);
  Eigen::MatrixXd X = X0;
  applyQtToRows(W.data(), m, m, k, tau.data(), X.data(), rows, rows);
  for (int i = 0; i < rows; ++i) {
    Eigen::VectorXd y = X0.row(i).transpose();
    mocca::qp::detail::applyQt(W.data(), m, m, k, tau.data(), y.data());
    EXPECT_LT((X.row(i).transpose() - y).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Householder, QtToColumnsIsApplyingQtToEachColumn) {
  // Qᵀ X for a block of columns (odd and even counts: the kernel pairs columns) equals the vector
  // routine on each column; nothing outside the block moves.
  const int m = 11, k = 6, ld = 14;
  Eigen::MatrixXd W = Eigen::MatrixXd::Random(m, k);
  std::vector<int> perm(k);
  std::vector<double> tau(k), norm2(2 * k);
  ASSERT_EQ(pivotedQr(W.data(), m, m, k, 0.0, 0.0, perm.data(), tau.data(), norm2.data()), k);
  for (const int cols : {1, 4, 7}) {
    const Eigen::MatrixXd X0 = Eigen::MatrixXd::Random(ld, cols);
    Eigen::MatrixXd X = X0;
    applyQtToColumns(W.data(), m, m, k, tau.data(), X.data(), ld, cols);
    for (int c = 0; c < cols; ++c) {
      Eigen::VectorXd y = X0.col(c).head(m);
      applyQt(W.data(), m, m, k, tau.data(), y.data());
      EXPECT_LT((X.col(c).head(m) - y).cwiseAbs().maxCoeff(), 1e-14) << cols;
      EXPECT_EQ(X.col(c).tail(ld - m), X0.col(c).tail(ld - m)) << cols;
    }
  }
}

}  // namespace
