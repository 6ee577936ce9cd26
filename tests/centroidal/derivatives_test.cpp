// The problem's analytic derivatives against central finite differences, at a random point near
// the naive start, on a plan with tilted surfaces, a point contact and a contact switch, set up for
// the humanoid (so with its hip-distance and vertical-acceleration rows), and on the same plan
// turned by a yaw (so that R_yaw of the hip points is not the identity).
#include <gtest/gtest.h>

#include <random>

#include "fixtures.hpp"
#include "mocca/centroidal/problem.hpp"

namespace mocca::centroidal {
namespace {

Eigen::MatrixXd dense(const std::vector<SparseBlock>& blocks, const std::vector<double>& values,
                      int rows, int cols) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, cols);
  for (const SparseBlock& b : blocks) {
    J.block(b.row, b.col, b.rows, b.cols) +=
        Eigen::Map<const Eigen::MatrixXd>(values.data() + b.offset, b.rows, b.cols);
  }
  return J;
}

class Derivatives : public ::testing::TestWithParam<double> {
 protected:
  void SetUp() override {
    c_ = testing::shippedCase("hands");
    const Eigen::Matrix3d R = Eigen::AngleAxisd(GetParam(), Eigen::Vector3d::UnitZ()).matrix();
    for (auto& e : c_.plan.effectors) {
      for (auto& ct : e.contacts) {
        ct.surface.p_WC = R * ct.surface.p_WC;
        ct.surface.R_WC = R * ct.surface.R_WC;
      }
    }
    if (c_.plan.initial_com) c_.plan.initial_com = R * *c_.plan.initial_com;
    c_.plan.duration = 2.5;  // keep it small: the hand contact starts at 1.0 s
    for (auto& e : c_.plan.effectors) {
      for (auto& ct : e.contacts) ct.t_end = std::min(ct.t_end, 2.5);
      std::erase_if(e.contacts, [](const contact::Contact& ct) { return ct.t_start >= 2.5; });
    }
    problem_ = std::make_unique<CentroidalProblem>(c_.plan, c_.params);
    std::mt19937 rng(11);
    std::normal_distribution<double> n(0.0, 1.0);
    z_ = problem_->initialGuess();
    for (Eigen::Index i = 0; i < z_.size(); ++i) z_(i) += 0.1 * n(rng);
  }
  testing::Case c_;
  std::unique_ptr<CentroidalProblem> problem_;
  Eigen::VectorXd z_;
};

TEST_P(Derivatives, CostGradientMatchesFiniteDifferences) {
  const CentroidalProblem& p = *problem_;
  Eigen::VectorXd grad;
  p.costGradient(z_, grad);
  const double h = 1e-6;
  double worst = 0.0;
  for (int i = 0; i < p.numVariables(); ++i) {
    Eigen::VectorXd a = z_, b = z_;
    a(i) += h;
    b(i) -= h;
    const double fd = (p.cost(a) - p.cost(b)) / (2 * h);
    worst = std::max(worst, std::abs(fd - grad(i)) / (1.0 + std::abs(grad(i))));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST_P(Derivatives, ConstraintJacobiansMatchFiniteDifferences) {
  const CentroidalProblem& p = *problem_;
  ASSERT_GT(p.numEqualities(), 0);
  ASSERT_GT(p.numInequalities(), 0);
  std::vector<double> jc, jg;
  p.equalityJacobian(z_, jc);
  p.inequalityJacobian(z_, jg);
  const Eigen::MatrixXd Jc =
      dense(p.equalityJacobianBlocks(), jc, p.numEqualities(), p.numVariables());
  const Eigen::MatrixXd Jg =
      dense(p.inequalityJacobianBlocks(), jg, p.numInequalities(), p.numVariables());
  const double h = 1e-6;
  double worst_c = 0.0, worst_g = 0.0;
  Eigen::VectorXd ca, cb, ga, gb;
  for (int i = 0; i < p.numVariables(); ++i) {
    Eigen::VectorXd a = z_, b = z_;
    a(i) += h;
    b(i) -= h;
    p.equalities(a, ca);
    p.equalities(b, cb);
    p.inequalities(a, ga);
    p.inequalities(b, gb);
    worst_c = std::max(worst_c, ((ca - cb) / (2 * h) - Jc.col(i)).lpNorm<Eigen::Infinity>() /
                                    (1.0 + Jc.col(i).lpNorm<Eigen::Infinity>()));
    worst_g = std::max(worst_g, ((ga - gb) / (2 * h) - Jg.col(i)).lpNorm<Eigen::Infinity>() /
                                    (1.0 + Jg.col(i).lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LT(worst_c, 1e-6);
  EXPECT_LT(worst_g, 1e-6);
  // Every kind of inequality row is there (and so was checked above).
  int hip = 0, low = 0, acc = 0, reach = 0;
  for (int i = 0; i < p.numInequalities(); ++i) {
    const std::string d = p.describeInequality(i);
    hip += d.rfind("hip distance", 0) == 0;
    low += d.rfind("hip height", 0) == 0;
    acc += d.rfind("vertical CoM acceleration", 0) == 0;
    reach += d.rfind("reach", 0) == 0;  // the hand keeps the CoM reach bound
  }
  EXPECT_GT(hip, 0);
  EXPECT_EQ(low, hip);
  EXPECT_GT(acc, 0);
  EXPECT_GT(reach, 0);
  EXPECT_NEAR(supportYaw(p.phases(), 0.0), GetParam(), 1e-9);
  // The bilinear terms are really there (the test would pass trivially on linear dynamics).
  Eigen::VectorXd z2 = z_;
  z2.head(3).array() += 0.5;
  std::vector<double> jc2;
  p.equalityJacobian(z2, jc2);
  EXPECT_GT((Eigen::Map<Eigen::VectorXd>(jc.data(), jc.size()) -
             Eigen::Map<Eigen::VectorXd>(jc2.data(), jc2.size()))
                .norm(),
            1e-3);
}

TEST_P(Derivatives, ConstraintHessianMatchesFiniteDifferences) {
  const CentroidalProblem& p = *problem_;
  const int n = p.numVariables();
  std::mt19937 rng(5);
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::VectorXd y(p.numEqualities()), lambda(p.numInequalities());
  for (auto& v : y) v = nd(rng);
  for (auto& v : lambda) v = std::abs(nd(rng));
  std::vector<double> hv;
  p.constraintHessian(y, lambda, true, hv);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  const auto& pattern = p.constraintHessianPattern();
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    const auto [r, c] = pattern[k];
    ASSERT_GE(r, c);
    H(r, c) += hv[k];
    if (r != c) H(c, r) += hv[k];
  }
  // Gradient of the Lagrangian terms y'c + lambda'g.
  auto lagGrad = [&](const Eigen::VectorXd& z) {
    std::vector<double> jc, jg;
    p.equalityJacobian(z, jc);
    p.inequalityJacobian(z, jg);
    return Eigen::VectorXd(
        dense(p.equalityJacobianBlocks(), jc, p.numEqualities(), n).transpose() * y +
        dense(p.inequalityJacobianBlocks(), jg, p.numInequalities(), n).transpose() * lambda);
  };
  const double h = 1e-6;
  double worst = 0.0, scale = 0.0;
  for (int i = 0; i < n; i += 3) {
    Eigen::VectorXd a = z_, b = z_;
    a(i) += h;
    b(i) -= h;
    const Eigen::VectorXd fd = (lagGrad(a) - lagGrad(b)) / (2 * h);
    worst = std::max(worst, (fd - H.col(i)).lpNorm<Eigen::Infinity>());
    scale = std::max(scale, H.col(i).lpNorm<Eigen::Infinity>());
  }
  EXPECT_GT(scale, 1e-3);  // there is curvature to check
  EXPECT_LT(worst, 1e-5 * (1.0 + scale));
  // Without the dynamics only the reach terms remain: 2 lambda on the CoM diagonal.
  std::vector<double> hr;
  p.constraintHessian(y, lambda, false, hr);
  for (int k = 0; k < p.reachHessianBegin(); ++k) EXPECT_EQ(hr[k], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Yaw, Derivatives, ::testing::Values(0.0, 0.7));

}  // namespace
}  // namespace mocca::centroidal
