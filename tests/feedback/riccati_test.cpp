// The CARE solver (matrix sign function) against closed forms (scalar, double integrator), its
// residual on the humanoid's stance model, and its refusal of an unstabilisable system.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "mocca/feedback/lqr.hpp"
#include "mocca/feedback/riccati.hpp"

namespace {

using namespace mocca::feedback;

TEST(Riccati, ScalarClosedForm) {
  // ẋ = a x + b u, cost q x² + r u²: P = r (a + √(a² + b² q / r)) / b².
  for (double a : {-2.0, 0.0, 0.5, 3.0}) {
    const double b = 1.5, q = 4.0, r = 0.3;
    const CareResult c =
        solveCare(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b * b / r),
                  Eigen::MatrixXd::Constant(1, 1, q));
    ASSERT_TRUE(c.converged) << a;
    const double P = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
    EXPECT_NEAR(c.P(0, 0), P, 1e-12 * P) << a;
  }
}

TEST(Riccati, DoubleIntegratorClosedForm) {
  // A = [0 1; 0 0], B = [0; 1], Q = diag(q1, q2), R = r:
  // P12 = √(q1 r), P22 = √(r (q2 + 2 P12)), P11 = P12 P22 / r.
  for (double q1 : {1.0, 100.0, 1e4}) {
    const double q2 = 3.0, r = 0.5;
    Eigen::MatrixXd A(2, 2), S = Eigen::MatrixXd::Zero(2, 2), Q = Eigen::MatrixXd::Zero(2, 2);
    A << 0, 1, 0, 0;
    S(1, 1) = 1.0 / r;
    Q(0, 0) = q1;
    Q(1, 1) = q2;
    const CareResult c = solveCare(A, S, Q);
    ASSERT_TRUE(c.converged);
    const double p12 = std::sqrt(q1 * r), p22 = std::sqrt(r * (q2 + 2 * p12)), p11 = p12 * p22 / r;
    EXPECT_NEAR(c.P(0, 0), p11, 1e-11 * p11);
    EXPECT_NEAR(c.P(0, 1), p12, 1e-11 * p12);
    EXPECT_NEAR(c.P(1, 0), p12, 1e-11 * p12);
    EXPECT_NEAR(c.P(1, 1), p22, 1e-11 * p22);
  }
}

TEST(Riccati, StanceSolutionSatisfiesItsEquation) {
  std::vector<LinearContact> set(2);
  set[0].slot = 0;
  set[0].surface.p_WC = {0.0, 0.1, 0.0};
  set[0].surface.half_extents = {0.11, 0.06};
  set[1].slot = 1;
  set[1].surface.p_WC = {0.1, -0.1, 0.05};
  set[1].surface.half_extents = {0.11, 0.06};
  for (int n = 1; n <= 2; ++n) {
    const std::vector<LinearContact> s(set.begin(), set.begin() + n);
    const LqrCost cost;
    const ScaledModel m = scaledModel(staticEquilibrium(73.6, {0.05, 0.0, 0.8}, s), cost);
    const CareResult c = solveStationary(m, cost);
    ASSERT_TRUE(c.converged);
    const Eigen::MatrixXd R = riccatiResidual(m.A, m.S, cost.Q(), c.P);
    EXPECT_LT(R.norm(), 1e-9 * (cost.Q().norm() + c.P.norm())) << n;
    EXPECT_LT((c.P - c.P.transpose()).norm(), 1e-12 * c.P.norm());
    // Stabilising: A − S P Hurwitz.
    const Eigen::MatrixXd Acl = m.A - m.S * c.P;
    EXPECT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(Acl).eigenvalues().real().maxCoeff(), 0.0);
  }
}

TEST(Riccati, UnstabilisableSystemIsReportedNotSolved) {
  // ẋ = x with no input: no stabilising solution.
  const CareResult c = solveCare(Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Zero(1, 1),
                                 Eigen::MatrixXd::Identity(1, 1));
  EXPECT_FALSE(c.converged);
  // ẋ = 0 with no input: the Hamiltonian has a double eigenvalue at 0.
  EXPECT_FALSE(solveCare(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                         Eigen::MatrixXd::Identity(1, 1))
                   .converged);
}

}  // namespace
