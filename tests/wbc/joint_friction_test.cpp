// Joint dry-friction compensation (ControllerDescription::joint_friction): the feed-forward is
// the model's frictionloss in the direction the solution moves the joint, nothing on a model
// without frictionloss, and in the simulator it lets a light joint that stiction holds follow its
// posture reference (TALOS, whose MJCF gives every joint frictionloss 1 N·m; skipped without
// ../shared).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "mocca/common/paths.hpp"
#include "mocca/sim/world.hpp"
#include "mocca/wbc/controller.hpp"

namespace {

using mocca::robot::RobotModel;
using mocca::wbc::ControllerDescription;
using mocca::wbc::WholeBodyController;

ControllerDescription defaultDescription(const RobotModel& model, bool compensate) {
  auto d =
      mocca::wbc::loadControllerDescription(mocca::sourceDir() / "controllers/default.yaml", model);
  d.joint_friction.enabled = compensate;
  return d;
}

// One tick at a random state: the solutions with and without compensation are the same (the
// feed-forward is added after the solve), and the torques differ by exactly
// f_loss · clamp((v + T v̇) / v_s, −1, 1) per actuated joint.
void expectFeedForward(const RobotModel& model, bool has_friction) {
  WholeBodyController on(model, defaultDescription(model, true));
  WholeBodyController off(model, defaultDescription(model, false));
  auto refs = on.makeReferences();
  refs.momentum_rate << 3.0, -2.0, 1.0, 0.2, -0.1, 0.1;
  const Eigen::VectorXd& q = model.nominalConfiguration();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.1);
  for (int i = 6; i < model.nv(); ++i) v[i] = n(rng);
  const Eigen::VectorXd tau_on = on.update(q, v, refs);
  const Eigen::VectorXd tau_off = off.update(q, v, refs);
  ASSERT_TRUE(on.report().ok && off.report().ok);
  ASSERT_EQ(on.solution(), off.solution());
  const auto& jf = on.description().joint_friction;
  double largest = 0.0;
  for (int a = 0; a < model.na(); ++a) {
    const int i = model.actuatedDofs()[a];
    const double f = model.mj()->dof_frictionloss[i];
    EXPECT_EQ(f > 0.0, has_friction) << model.actuatedJointNames()[a];
    const double heading = v[i] + jf.lookahead_s * on.solution()[i];
    const double expected = f * std::clamp(heading / jf.velocity_scale, -1.0, 1.0);
    const double lim = model.torqueLimits()[a];
    if (std::abs(tau_off[a]) + f < lim) {  // neither clamped
      EXPECT_NEAR(tau_on[a] - tau_off[a], expected, 1e-9) << model.actuatedJointNames()[a];
    }
    largest = std::max(largest, std::abs(expected));
  }
  EXPECT_NEAR(on.report().max_friction_torque, largest, 1e-12);
  if (has_friction) {
    EXPECT_GT(largest, 0.5);  // at least half a joint's frictionloss (1 N·m)
  } else {
    EXPECT_EQ(tau_on, tau_off);
    EXPECT_EQ(on.report().max_friction_torque, 0.0);
  }
}

TEST(JointFriction, NothingToCompensateOnTheHumanoid) {
  const RobotModel model = RobotModel::fromYaml(mocca::sourceDir() / "robots/humanoid.yaml");
  expectFeedForward(model, false);
}

TEST(JointFriction, TalosGetsItsFrictionlossInTheDirectionOfMotion) {
  if (!mocca::sharedDir()) GTEST_SKIP() << "../shared (TALOS) not available";
  const RobotModel model = RobotModel::fromYaml(mocca::sourceDir() / "robots/talos.yaml");
  expectFeedForward(model, true);
}

// TALOS standing, its left wrist's posture reference 0.1 rad away: the posture task asks for
// I·kp·0.1 ≈ 0.01 N·m, a tenth of what its 1 N·m dry friction holds, so without compensation
// the wrist creeps; with it the wrist follows. Returns the wrist's error after 1.5 s [rad].
double wristErrorAfterStep(const RobotModel& model, bool compensate) {
  mocca::sim::WorldSpec spec;
  spec.integrator = mocca::sim::WorldSpec::Integrator::kEuler;
  spec.self_collision = false;
  mocca::sim::World world(model, spec);
  WholeBodyController ctrl(model, defaultDescription(model, compensate));
  auto refs = ctrl.makeReferences();
  int wrist = -1;
  for (int a = 0; a < model.na(); ++a)
    if (model.actuatedJointNames()[a] == "arm_left_7_joint") wrist = a;
  EXPECT_GE(wrist, 0);
  refs.q_posture[wrist] += 0.1;
  const int qi = model.actuatedQposIndices()[wrist];
  const Eigen::VectorXd& q0 = model.nominalConfiguration();
  world.reset(q0, Eigen::VectorXd::Zero(model.nv()));
  const double m = model.totalMass();
  Eigen::Vector3d r0 = Eigen::Vector3d::Zero();
  for (int k = 0; k < 1500; ++k) {
    const Eigen::VectorXd& tau = ctrl.update(world.q(), world.v(), refs);
    const auto& d = ctrl.data();
    if (k == 0) r0 = d.com();
    // The momentum PD of default.yaml about the initial CoM.
    refs.momentum_rate.head<3>() =
        m * 40.0 * (r0 - d.com()) - 12.0 * d.centroidalMomentum().head<3>();
    refs.momentum_rate.tail<3>() = -4.0 * d.centroidalMomentum().tail<3>();
    EXPECT_TRUE(ctrl.report().ok) << "tick " << k;
    world.step(tau);
  }
  return std::abs(refs.q_posture[wrist] - world.q()[qi]);
}

TEST(JointFriction, TalosWristFollowsItsPostureOnlyWithCompensation) {
  if (!mocca::sharedDir()) GTEST_SKIP() << "../shared (TALOS) not available";
  const RobotModel model = RobotModel::fromYaml(mocca::sourceDir() / "robots/talos.yaml");
  const double stuck = wristErrorAfterStep(model, false);
  const double free = wristErrorAfterStep(model, true);
  std::printf("wrist error: stuck %.4f free %.4f rad\n", stuck, free);
  EXPECT_GT(stuck, 0.05);
  EXPECT_LT(free, 0.01);
}

}  // namespace
