// Staging of the cascade's rows (src/qp/cascade_rows.cpp) against a dense reference: the
// transposed store, each row's norm and its sparsity record (non-zeros when at most n/4, in
// order, exactly), the same from the one-pass transposing stageEq()/stageIneq() and from rows
// written into the store and analysed; non-finite entries detected (NaN and ±inf, in the paired
// SIMD rows and in a last odd row), huge finite rows accepted; row values C x from the records.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "../../src/qp/cascade.hpp"

namespace {

using mocca::qp::HqpOptions;
using mocca::qp::detail::Cascade;

// m × n rows: row i has i % 4 == 0 dense, 1 sparse (≤ n/4 non-zeros), 2 zero, 3 exactly n/4 + 1
// non-zeros (dense by the record).
Eigen::MatrixXd mixedRows(std::mt19937& rng, int m, int n) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int> col(0, n - 1);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m, n);
  for (int i = 0; i < m; ++i) {
    const int kind = i % 4;
    if (kind == 0) {
      for (int c = 0; c < n; ++c) M(i, c) = g(rng);
    } else if (kind == 1 || kind == 3) {
      const int want = kind == 1 ? std::max(1, n / 4) : n / 4 + 1;
      int have = 0;
      while (have < want) {
        const int c = col(rng);
        if (M(i, c) == 0.0) M(i, c) = g(rng), ++have;
      }
    }
  }
  return M;
}

void expectRecorded(const Cascade& cascade, bool eq, const Eigen::MatrixXd& rows) {
  const int n = static_cast<int>(rows.cols());
  const Eigen::MatrixXd& store = eq ? cascade.AeT : cascade.CiT;
  for (int i = 0; i < rows.rows(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(store.col(i).head(n), rows.row(i).transpose());
    EXPECT_NEAR(cascade.rowNorm(eq, i), rows.row(i).norm(), 1e-14 * (1.0 + rows.row(i).norm()));
    int count = 0;
    for (int c = 0; c < n; ++c) count += rows(i, c) != 0.0;
    if (count > n / 4) {
      EXPECT_EQ(cascade.rowNonZeros(eq, i), -1);
      continue;
    }
    ASSERT_EQ(cascade.rowNonZeros(eq, i), count);
    int t = 0;
    for (int c = 0; c < n; ++c) {
      if (rows(i, c) == 0.0) continue;
      EXPECT_EQ(cascade.rowIndices(eq, i)[t], c);
      EXPECT_EQ(cascade.rowValues(eq, i)[t], rows(i, c));
      ++t;
    }
  }
}

TEST(CascadeRows, StagingRecordsNormsAndSparsityOfEveryRow) {
  // n odd and even, below and above the 64 columns of one bit mask; m odd (a last single row).
  for (const int n : {5, 8, 37, 64, 70, 131}) {
    SCOPED_TRACE(n);
    std::mt19937 rng(n);
    const int m = 13;
    Cascade cascade(n, 2, m, m, HqpOptions{});
    const Eigen::MatrixXd E = mixedRows(rng, m, n), C = mixedRows(rng, m, n);
    ASSERT_TRUE(cascade.stageEq(0, E));
    ASSERT_TRUE(cascade.stageIneq(0, C));
    expectRecorded(cascade, true, E);
    expectRecorded(cascade, false, C);
    // The same rows written into the store directly and analysed.
    Cascade direct(n, 2, m, m, HqpOptions{});
    direct.AeT.leftCols(m).topRows(n) = E.transpose();
    direct.CiT.leftCols(m).topRows(n) = C.transpose();
    direct.analyseEq(0, m);
    direct.analyseIneq(0, m);
    expectRecorded(direct, true, E);
    expectRecorded(direct, false, C);
    // C x from the records equals the dense product.
    Eigen::VectorXd x(n), values(m);
    for (int c = 0; c < n; ++c) x[c] = std::sin(1.0 + c);
    cascade.rowValuesAt(0, m, x.data(), values.data());
    EXPECT_LE((values - C * x).cwiseAbs().maxCoeff(),
              1e-12 * (1.0 + (C * x).cwiseAbs().maxCoeff()));
  }
}

TEST(CascadeRows, NonFiniteEntriesAreDetectedAndHugeFiniteOnesAccepted) {
  const int n = 9, m = 5;  // rows 0–3 go in pairs, row 4 alone
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const int row : {0, 3, 4}) {
    for (const double bad : {nan, inf, -inf}) {
      Eigen::MatrixXd rows = Eigen::MatrixXd::Ones(m, n);
      rows(row, 7) = bad;
      Cascade cascade(n, 1, m, m, HqpOptions{});
      EXPECT_FALSE(cascade.stageEq(0, rows)) << row << " " << bad;
      EXPECT_FALSE(cascade.stageIneq(0, rows)) << row << " " << bad;
    }
  }
  Eigen::MatrixXd huge = Eigen::MatrixXd::Constant(m, n, 1e200);  // its squares overflow
  Cascade cascade(n, 1, m, m, HqpOptions{});
  EXPECT_TRUE(cascade.stageEq(0, huge));
  EXPECT_TRUE(cascade.stageIneq(0, huge));
}

}  // namespace
