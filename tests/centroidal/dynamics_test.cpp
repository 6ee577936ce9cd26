// Eq. 1 and its exact integral: the trajectory a plan returns is checked against an independent
// RK4 integration of Eq. 1 at 1 kHz driven by the trajectory's own wrenches.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fixtures.hpp"
#include "mocca/centroidal/momentum_dynamics.hpp"

namespace mocca::centroidal {
namespace {

TEST(MomentumRate, IsEquationOne) {
  MomentumState x;
  x.r = {0.1, 0.2, 0.9};
  x.l = {7.0, -3.0, 1.0};
  const std::vector<WorldWrench> w{{{0.0, 0.1, 0.0}, {10.0, 0.0, 400.0}, {1.0, 2.0, 3.0}},
                                   {{0.3, -0.1, 0.2}, {-5.0, 20.0, 300.0}, {0.0, 0.0, -1.0}}};
  const MomentumRate d = momentumRate(70.0, x, w);
  EXPECT_LT((d.r_dot - x.l / 70.0).norm(), 1e-15);
  EXPECT_LT((d.l_dot - (70.0 * kGravity_W + w[0].f_W + w[1].f_W)).norm(), 1e-12);
  const Eigen::Vector3d k =
      w[0].tau_W + w[1].tau_W + (w[0].p_W - x.r).cross(w[0].f_W) + (w[1].p_W - x.r).cross(w[1].f_W);
  EXPECT_LT((d.kappa_dot - k).norm(), 1e-12);
}

MomentumRate rateAt(const MomentumTrajectory& traj, const MomentumState& x, double t) {
  std::vector<WorldWrench> ws;
  for (std::size_t j = 0; j < traj.phases().size(); ++j) {
    ws.push_back(traj.worldWrench(static_cast<int>(j), t));
  }
  return momentumRate(traj.mass(), x, ws, traj.gravity());
}

MomentumState add(const MomentumState& x, const MomentumRate& d, double h) {
  return {x.r + h * d.r_dot, x.l + h * d.l_dot, x.kappa + h * d.kappa_dot};
}

// RK4 at 1 kHz of Eq. 1 under the returned wrenches, against the returned r, l, kappa. Tolerances
// scale with m g T (momentum), m g T * 1 m (angular momentum) and g T^2 (position): 1e-9 of those.
void expectForwardIntegrationMatches(const std::string& name) {
  SCOPED_TRACE(name);
  const testing::Case c = testing::shippedCase(name);
  const PlanResult r = planMomentum(c.plan, c.params);
  ASSERT_TRUE(r.success) << toString(r.status);
  const MomentumTrajectory& traj = r.trajectory;
  const double T = traj.duration(), m = traj.mass(), g = 9.81;
  const double tol_l = 1e-9 * m * g * T, tol_k = 1e-9 * m * g * T * 1.0, tol_r = 1e-9 * g * T * T;
  const double h = 1e-3;
  MomentumState x = traj.state(0.0);
  double err_r = 0.0, err_l = 0.0, err_k = 0.0;
  const int steps = static_cast<int>(std::round(T / h));
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const MomentumRate k1 = rateAt(traj, x, t);
    const MomentumRate k2 = rateAt(traj, add(x, k1, h / 2), t + h / 2);
    const MomentumRate k3 = rateAt(traj, add(x, k2, h / 2), t + h / 2);
    const MomentumRate k4 = rateAt(traj, add(x, k3, h), t + h);
    x.r += h / 6 * (k1.r_dot + 2 * k2.r_dot + 2 * k3.r_dot + k4.r_dot);
    x.l += h / 6 * (k1.l_dot + 2 * k2.l_dot + 2 * k3.l_dot + k4.l_dot);
    x.kappa += h / 6 * (k1.kappa_dot + 2 * k2.kappa_dot + 2 * k3.kappa_dot + k4.kappa_dot);
    const MomentumState ref = traj.state(t + h);
    err_r = std::max(err_r, (x.r - ref.r).lpNorm<Eigen::Infinity>());
    err_l = std::max(err_l, (x.l - ref.l).lpNorm<Eigen::Infinity>());
    err_k = std::max(err_k, (x.kappa - ref.kappa).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LE(err_r, tol_r);
  EXPECT_LE(err_l, tol_l);
  EXPECT_LE(err_k, tol_k);
  // The trajectory's rates are Eq. 1 at its own state, and r' = l / m is the derivative of r.
  for (double t : {0.37, 1.01, T / 2 + 0.013, T - 0.217}) {  // away from knots (kinks)
    const double dt = 1e-6;
    const Eigen::Vector3d dr = (traj.state(t + dt).r - traj.state(t - dt).r) / (2 * dt);
    const Eigen::Vector3d dl = (traj.state(t + dt).l - traj.state(t - dt).l) / (2 * dt);
    const Eigen::Vector3d dk = (traj.state(t + dt).kappa - traj.state(t - dt).kappa) / (2 * dt);
    const MomentumRate d = traj.rate(t);
    EXPECT_LT((dr - d.r_dot).norm(), 1e-6);
    EXPECT_LT((dl - d.l_dot).norm(), 1e-6 * m * g);
    EXPECT_LT((dk - d.kappa_dot).norm(), 1e-6 * m * g);
  }
  // The solver's own knot residual (reported in metrics) is small too.
  EXPECT_LE(r.max_linear_momentum_residual, 1e-6 * m * g * T);
  EXPECT_LE(r.max_angular_momentum_residual, 1e-6 * m * g * T);
}

TEST(MomentumTrajectory, ForwardIntegrationMatchesJump) { expectForwardIntegrationMatches("jump"); }
TEST(MomentumTrajectory, ForwardIntegrationMatchesSteppingStones) {
  expectForwardIntegrationMatches("stepping-stones");
}
TEST(MomentumTrajectory, ForwardIntegrationMatchesHands) {
  expectForwardIntegrationMatches("hands");
}

}  // namespace
}  // namespace mocca::centroidal
