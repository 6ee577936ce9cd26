// The crash start (src/qp/crash_start.hpp) on its own, on rows staged in a Cascade: its point is
// the weighted least-squares point of the equality rows (against a dense QR of √W A, sparse and
// dense rows mixed), and it is taken exactly when the inequality rows are violated less there
// than at x = 0.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>

#include "../../src/qp/cascade.hpp"
#include "../../src/qp/crash_start.hpp"

namespace {

using mocca::qp::HqpOptions;
using mocca::qp::detail::Cascade;
using mocca::qp::detail::CrashStart;

constexpr double kInf = std::numeric_limits<double>::infinity();

// m × n rows, every other one sparse (two non-zeros, ≤ n/4 for n ≥ 8).
Eigen::MatrixXd rows(std::mt19937& rng, int m, int n) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m, n);
  for (int i = 0; i < m; ++i) {
    if (i % 2 == 0) {
      for (int c = 0; c < n; ++c) M(i, c) = g(rng);
    } else {
      M(i, i % n) = g(rng);
      M(i, (3 * i + 1) % n) = g(rng);
    }
  }
  return M;
}

TEST(CrashStart, ItsPointIsTheWeightedLeastSquaresPointOfTheEqualityRows) {
  for (const int n : {8, 13, 40}) {
    SCOPED_TRACE(n);
    std::mt19937 rng(n);
    const int mE = 3 * n, mI = 6;  // overdetermined, well conditioned: a unique least squares
    Cascade cascade(n, 1, mE, mI, HqpOptions{});
    const Eigen::MatrixXd A = rows(rng, mE, n);
    ASSERT_TRUE(cascade.stageEq(0, A));
    std::uniform_real_distribution<double> u(0.5, 2.0);
    for (int e = 0; e < mE; ++e) {
      cascade.be[e] = 3.0 * u(rng) - 3.0;
      cascade.sqrtWe[e] = u(rng);
    }
    // Rows x_i ≥ 1: violated at x = 0; with a huge target the least-squares point meets them.
    const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(mI, n);
    ASSERT_TRUE(cascade.stageIneq(0, C));
    cascade.li.head(mI).setConstant(1.0);
    cascade.ui.head(mI).setConstant(kInf);
    // x★ = argmin ‖√W (A x − b)‖, by a dense QR; the targets are chosen so that x★ ≥ 1.
    const Eigen::VectorXd sw = cascade.sqrtWe.head(mE);
    const Eigen::VectorXd xTarget = Eigen::VectorXd::Constant(n, 5.0);
    cascade.be.head(mE) = A * xTarget + 0.01 * cascade.be.head(mE);
    const Eigen::VectorXd b = cascade.be.head(mE);
    const Eigen::VectorXd expected =
        (sw.asDiagonal() * A).colPivHouseholderQr().solve(sw.cwiseProduct(b));
    CrashStart crash(n);
    Eigen::VectorXd scratch(mI);
    ASSERT_TRUE(crash.compute(cascade, mE, mI, scratch.data()));
    // The ridge (1e-10 of the largest diagonal entry) moves it by about 1e-10 cond.
    EXPECT_LE((crash.point().head(n) - expected).cwiseAbs().maxCoeff(), 1e-7 * expected.norm());
    EXPECT_LE((scratch - C * crash.point().head(n)).cwiseAbs().maxCoeff(), 1e-12 * expected.norm());
  }
}

TEST(CrashStart, IsTakenOnlyWhereTheInequalityRowsAreViolatedLessThanAtZero) {
  const int n = 8, mE = 8, mI = 1;
  Cascade cascade(n, 1, mE, mI, HqpOptions{});
  ASSERT_TRUE(cascade.stageEq(0, Eigen::MatrixXd::Identity(mE, n)));
  cascade.be.head(mE).setConstant(2.0);  // x₀ = 2 (every component)
  ASSERT_TRUE(cascade.stageIneq(0, Eigen::MatrixXd::Identity(mI, n)));
  CrashStart crash(n);
  double scratch = 0.0;
  // x₀ meets x₀ ≥ 1, x = 0 does not: taken.
  cascade.li[0] = 1.0;
  cascade.ui[0] = kInf;
  EXPECT_TRUE(crash.compute(cascade, mE, mI, &scratch));
  EXPECT_NEAR(crash.point()[0], 2.0, 1e-8);
  EXPECT_NEAR(scratch, crash.point()[0], 1e-15);
  // −1 ≤ x₀ ≤ 0.5: violated by 0 at 0, so there is nothing to gain: not computed.
  cascade.li[0] = -1.0;
  cascade.ui[0] = 0.5;
  EXPECT_FALSE(crash.compute(cascade, mE, mI, &scratch));
  // x₀ ≤ −0.5: violated by 0.5 at 0 and by 2.5 at x₀: not taken.
  cascade.li[0] = -kInf;
  cascade.ui[0] = -0.5;
  EXPECT_FALSE(crash.compute(cascade, mE, mI, &scratch));
  // No equality or no inequality row: nothing to compute.
  EXPECT_FALSE(crash.compute(cascade, 0, mI, &scratch));
  EXPECT_FALSE(crash.compute(cascade, mE, 0, &scratch));
  // Zero weights everywhere: the normal matrix is its ridge alone and the point is 0, no better
  // than x = 0 itself.
  cascade.li[0] = 1.0;
  cascade.ui[0] = kInf;
  cascade.sqrtWe.head(mE).setZero();
  EXPECT_FALSE(crash.compute(cascade, mE, mI, &scratch));
}

}  // namespace
