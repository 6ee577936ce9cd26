// The least-norm least-squares step of the cascade's iterations (src/qp/cascade_lsq.cpp,
// Cascade::minNormLsq) on its own: for tall, square, wide and rank-deficient K it is
// q = −K⁺e, the least-norm minimiser of ½‖K q + e‖² (against Eigen's complete orthogonal
// decomposition), with a linear term h in K's row space the least-norm minimiser of
// ½‖K q + e‖² + hᵀq, and with h off it a descent ray in K's nullspace.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "../../src/qp/cascade.hpp"

namespace mocca::qp::detail {

// Reaches the buffers minNormLsq() reads and writes (a friend of Cascade).
struct CascadeTestAccess {
  Cascade cascade;
  explicit CascadeTestAccess(int n) : cascade(n, 1, n, n, HqpOptions{}) {}
  // Solves with K (mB × kdim), e (mB) and, when h is non-empty, the linear term h (kdim).
  bool solve(const Eigen::MatrixXd& K, const Eigen::VectorXd& e, const Eigen::VectorXd& h,
             double rayTol = 1e-12) {
    const int mB = static_cast<int>(K.rows()), kdim = static_cast<int>(K.cols());
    cascade.lsqMatrix_.topLeftCorner(mB, kdim) = K;
    cascade.lsqResidual_.head(mB) = e;
    if (h.size() > 0) cascade.linearQ2_.head(kdim) = h;
    return cascade.minNormLsq(mB, kdim, h.size() > 0, rayTol);
  }
  Eigen::VectorXd step(int kdim) const { return cascade.stepQ2_.head(kdim); }
  int rank() const { return cascade.lsqRank_; }
};

namespace {

// An m × k matrix of rank ρ with singular values spread over a few decades.
Eigen::MatrixXd matrixOfRank(std::mt19937& rng, int m, int k, int rho) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd U(m, rho), V(k, rho);
  for (int i = 0; i < m; ++i)
    for (int c = 0; c < rho; ++c) U(i, c) = g(rng);
  for (int i = 0; i < k; ++i)
    for (int c = 0; c < rho; ++c) V(i, c) = g(rng) * std::pow(10.0, -c * 3.0 / std::max(rho, 1));
  return U * V.transpose();
}

TEST(CascadeLsq, TheStepIsTheLeastNormLeastSquaresSolution) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 12;
  struct Shape {
    int m, k, rho;
  };
  // Tall, square, wide (the QR of Kᵀ), and rank-deficient ones of each.
  for (const Shape sh : {Shape{10, 6, 6}, Shape{8, 8, 8}, Shape{4, 9, 4}, Shape{10, 6, 3},
                         Shape{7, 7, 5}, Shape{4, 9, 2}, Shape{1, 5, 1}, Shape{0, 4, 0}}) {
    SCOPED_TRACE(::testing::Message() << sh.m << " × " << sh.k << ", rank " << sh.rho);
    const Eigen::MatrixXd K = matrixOfRank(rng, sh.m, sh.k, sh.rho);
    Eigen::VectorXd e(sh.m);
    for (int i = 0; i < sh.m; ++i) e[i] = g(rng);
    CascadeTestAccess access(n);
    EXPECT_FALSE(access.solve(K, e, Eigen::VectorXd()));
    EXPECT_EQ(access.rank(), sh.rho);
    const Eigen::VectorXd q = access.step(sh.k);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(sh.k);
    if (sh.m > 0) expected = -K.completeOrthogonalDecomposition().solve(e);
    EXPECT_LE((q - expected).norm(), 1e-9 * (1.0 + expected.norm()));
  }
}

TEST(CascadeLsq, ALinearTermInTheRowSpaceShiftsTheMinimiserOneOffItIsARay) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 12, m = 9, k = 7, rho = 4;
  const Eigen::MatrixXd K = matrixOfRank(rng, m, k, rho);
  Eigen::VectorXd e(m), y(m);
  for (int i = 0; i < m; ++i) e[i] = g(rng), y[i] = g(rng);
  // h = Kᵀy: the objective is bounded; its least-norm minimiser solves KᵀK q = −Kᵀe − h.
  const Eigen::VectorXd h = K.transpose() * y;
  CascadeTestAccess access(n);
  EXPECT_FALSE(access.solve(K, e, h));
  const Eigen::MatrixXd KtK = K.transpose() * K;
  const Eigen::VectorXd expected =
      KtK.completeOrthogonalDecomposition().solve(-K.transpose() * e - h);
  EXPECT_LE((access.step(k) - expected).norm(), 1e-8 * (1.0 + expected.norm()));
  // h with a component in K's nullspace: the objective decreases without bound along the
  // descent direction −P h (P the projector on the nullspace), which the step returns.
  Eigen::VectorXd off = h;
  for (int i = 0; i < k; ++i) off[i] += g(rng);
  const Eigen::MatrixXd P =
      Eigen::MatrixXd::Identity(k, k) - K.completeOrthogonalDecomposition().pseudoInverse() * K;
  CascadeTestAccess rayAccess(n);
  EXPECT_TRUE(rayAccess.solve(K, e, off));
  const Eigen::VectorXd ray = rayAccess.step(k);
  EXPECT_LE((ray + P * off).norm(), 1e-9 * (P * off).norm());
  EXPECT_LE((K * ray).norm(), 1e-9 * ray.norm() * K.norm());
  EXPECT_LT(off.dot(ray), 0.0);
}

}  // namespace
}  // namespace mocca::qp::detail
