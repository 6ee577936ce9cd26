// Linearisation of Eq. 1: the analytic A and B against central finite differences of
// centroidal::momentumRate, at a random multi-contact point (surfaces and a point contact) and
// along the planned stepping-stones trajectory; the static equilibrium balances gravity.

#include <gtest/gtest.h>

#include "fixtures.hpp"

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "mocca/feedback/linearisation.hpp"

namespace {

using namespace mocca;
using namespace mocca::feedback;

Eigen::Matrix<double, 9, 1> pack(const centroidal::MomentumRate& d) {
  Eigen::Matrix<double, 9, 1> v;
  v << d.r_dot, d.l_dot, d.kappa_dot;
  return v;
}

centroidal::MomentumState unpack(const Eigen::Matrix<double, 9, 1>& x) {
  centroidal::MomentumState s;
  s.r = x.head<3>();
  s.l = x.segment<3>(3);
  s.kappa = x.tail<3>();
  return s;
}

// ẋ of Eq. 1 at (x, u), u stacked as the linearisation orders it.
Eigen::Matrix<double, 9, 1> rate(const OperatingPoint& op, const Eigen::Matrix<double, 9, 1>& x,
                                 const Eigen::VectorXd& u) {
  std::vector<centroidal::WorldWrench> ws;
  int k = 0;
  for (const LinearContact& c : op.contacts) {
    centroidal::WorldWrench w;
    w.p_W = c.surface.p_WC;
    w.f_W = c.surface.R_WC * u.segment<3>(k);
    if (c.dim() == 6) w.tau_W = c.surface.R_WC * u.segment<3>(k + 3);
    ws.push_back(w);
    k += c.dim();
  }
  return pack(centroidal::momentumRate(op.mass, unpack(x), ws, op.gravity_W));
}

void expectMatchesFiniteDifferences(const OperatingPoint& op) {
  const Linearisation lin = linearise(op);
  Eigen::Matrix<double, 9, 1> x0;
  x0 << op.state.r, op.state.l, op.state.kappa;
  Eigen::VectorXd u0(lin.B.cols());
  int k = 0;
  for (const LinearContact& c : op.contacts) {
    u0.segment(k, c.dim()) = c.wrench_C.head(c.dim());
    k += c.dim();
  }
  const double h = 1e-5;
  for (int j = 0; j < 9; ++j) {
    Eigen::Matrix<double, 9, 1> e = Eigen::Matrix<double, 9, 1>::Zero();
    e[j] = h;
    const Eigen::Matrix<double, 9, 1> fd = (rate(op, x0 + e, u0) - rate(op, x0 - e, u0)) / (2 * h);
    for (int i = 0; i < 9; ++i) {
      EXPECT_NEAR(lin.A(i, j), fd[i], 1e-6 * (1.0 + std::abs(fd[i])))
          << "A(" << i << "," << j << ")";
    }
  }
  for (int j = 0; j < u0.size(); ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(u0.size());
    e[j] = h;
    const Eigen::Matrix<double, 9, 1> fd = (rate(op, x0, u0 + e) - rate(op, x0, u0 - e)) / (2 * h);
    for (int i = 0; i < 9; ++i) {
      EXPECT_NEAR(lin.B(i, j), fd[i], 1e-6 * (1.0 + std::abs(fd[i])))
          << "B(" << i << "," << j << ")";
    }
  }
  // B = [0; G]: the total wrench about r* of u.
  EXPECT_EQ(lin.B.topRows(3).norm(), 0.0);
  EXPECT_LT((lin.B.bottomRows(6) - lin.G).norm(), 1e-15);
}

TEST(Linearisation, MatchesFiniteDifferencesAtARandomMultiContactPoint) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  OperatingPoint op;
  op.mass = 73.6;
  op.state.r = {0.1, -0.05, 0.85};
  op.state.l = {3.0, -1.0, 0.5};
  op.state.kappa = {0.4, 1.2, -0.3};
  for (int i = 0; i < 3; ++i) {
    LinearContact c;
    c.slot = i;
    c.surface.p_WC = Eigen::Vector3d(n(rng), n(rng), 0.2 * n(rng));
    c.surface.R_WC = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    c.surface.type = i == 2 ? contact::ContactType::kPoint : contact::ContactType::kSurface;
    for (int j = 0; j < 6; ++j) c.wrench_C[j] = 100.0 * n(rng);
    if (i == 2) c.wrench_C.tail<3>().setZero();
    op.contacts.push_back(c);
  }
  const Linearisation lin = linearise(op);
  EXPECT_EQ(lin.B.cols(), 15);
  expectMatchesFiniteDifferences(op);
}

TEST(Linearisation, MatchesFiniteDifferencesAlongThePlannedSteppingStones) {
  const auto& traj = fixtures::plannedTrajectory("stepping-stones");
  for (double t : {0.0, 0.7, 2.05, 3.3, 5.5, 8.0, traj.duration()}) {
    SCOPED_TRACE(t);
    const OperatingPoint op = operatingPoint(traj, t);
    ASSERT_FALSE(op.contacts.empty());
    expectMatchesFiniteDifferences(op);
    // The planned wrenches reproduce the plan's rate (Eq. 1 along the plan).
    const Linearisation lin = linearise(op);
    Eigen::VectorXd u(lin.G.cols());
    int k = 0;
    for (const auto& c : op.contacts) {
      u.segment(k, c.dim()) = c.wrench_C.head(c.dim());
      k += c.dim();
    }
    const auto d = traj.rate(t);
    Eigen::Matrix<double, 6, 1> h_dot;
    h_dot << d.l_dot, d.kappa_dot;
    Eigen::Matrix<double, 6, 1> mg;
    mg << op.mass * op.gravity_W, Eigen::Vector3d::Zero();
    EXPECT_LT((mg + lin.G * u - h_dot).norm(), 1e-6 * op.mass * 9.81);
  }
}

TEST(Linearisation, StaticEquilibriumCancelsGravity) {
  std::vector<LinearContact> set(2);
  set[0].slot = 0;
  set[0].surface.p_WC = {0.0, 0.1, 0.0};
  set[1].slot = 1;
  set[1].surface.p_WC = {0.05, -0.1, 0.0};
  const OperatingPoint op = staticEquilibrium(73.6, {0.02, 0.0, 0.8}, set);
  const Linearisation lin = linearise(op);
  Eigen::VectorXd u(12);
  u << op.contacts[0].wrench_C, op.contacts[1].wrench_C;
  Eigen::Matrix<double, 6, 1> need;
  need << -73.6 * centroidal::kGravity_W, Eigen::Vector3d::Zero();
  EXPECT_LT((lin.G * u - need).norm(), 1e-9);
  EXPECT_LT((op.totalForce() + 73.6 * centroidal::kGravity_W).norm(), 1e-9);
  EXPECT_GT(op.contacts[0].wrench_C(2), 0.0);
  EXPECT_GT(op.contacts[1].wrench_C(2), 0.0);
}

}  // namespace
