// The world's sensor snapshot: the IMU at rest (+g up, no rate) and in free fall (0), against
// MuJoCo's own accelerometer computation (mj_rnePostConstraint + mj_objectAcceleration) while the
// robot moves; the gyro, q, v and the sole sensors equal the world's ground truth; and a world
// step (the snapshot's fill included) allocates nothing.

#include <gtest/gtest.h>

#include <random>

#include "mocca/robot/sensors.hpp"
#include "mocca/sim/world.hpp"
#include "sim/stand_controller.hpp"
#include "support/alloc_counter.hpp"
#include "support/robots.hpp"

namespace {

using mocca::robot::SensorSnapshot;
using mocca::sim::World;
using mocca::sim::WorldSpec;
using mocca::test::StandController;

using mocca::test::humanoid;

Eigen::Matrix3d baseRotation(const SensorSnapshot& s) {
  return s.imu.orientation().normalized().toRotationMatrix();
}

TEST(Sensors, SnapshotIsSizedForTheModel) {
  const auto& model = humanoid();
  const SensorSnapshot s(model);
  EXPECT_EQ(s.q.size(), model.nq());
  EXPECT_EQ(s.v.size(), model.nv());
  EXPECT_EQ(s.feet.size(), model.feet().size());
  EXPECT_EQ(s.imu.orientation().w(), 1.0);
}

TEST(Sensors, ImuAtRestReadsGravityUpAndNoRate) {
  const auto& model = humanoid();
  World world(model, WorldSpec{});
  StandController ctrl(model);
  for (int k = 0; k < 1000; ++k) world.step(ctrl(world.q(), world.v()));
  const auto& imu = world.sensors().imu;
  // Standing still after 1 s: the specific force is +g along the world's up axis (residual sway
  // below 0.05 m/s²), (0, 0, +9.81) in the world; the base is nearly level, so also in its frame.
  const Eigen::Matrix3d R_WB = baseRotation(world.sensors());
  EXPECT_LT((R_WB * imu.specific_force_B - Eigen::Vector3d(0, 0, 9.81)).norm(), 0.05)
      << (R_WB * imu.specific_force_B).transpose();
  EXPECT_NEAR(imu.specific_force_B.z(), 9.81, 0.05);
  EXPECT_LT(imu.w_B.norm(), 1e-2);
}

TEST(Sensors, AccelerometerReadsZeroInFreeFall) {
  // No ground, zero torques, at rest: the robot falls rigidly (uniform gravity leaves no
  // internal forces), the base accelerates at g and the accelerometer reads 0.
  const auto& model = humanoid();
  WorldSpec spec;
  spec.ground = false;
  World world(model, spec);
  EXPECT_LT(world.sensors().imu.specific_force_B.norm(), 1e-9);  // the reset state
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.na());
  for (int k = 0; k < 200; ++k) {
    world.step(tau);
    ASSERT_LT(world.sensors().imu.specific_force_B.norm(), 1e-9) << "step " << k;
  }
  EXPECT_NEAR(world.v()[model.baseDof() + 2], -9.81 * world.time(), 1e-6);
  EXPECT_DOUBLE_EQ(world.sensors().time, world.time());
  EXPECT_EQ(world.sensors().feet[0].contacts, 0);
}

// The world's accelerometer against MuJoCo's: the state before each step is copied, the step's
// controls applied, mj_forward, mj_rnePostConstraint and mj_objectAcceleration (the base body's
// frame, flg_local: what MuJoCo's accelerometer sensor computes, gravity included through its
// cacc) give the specific force at the base origin; the world's, after the step, must equal it.
// The robot starts moving (base twist, joint velocities) so that ω × v and the joints matter.
TEST(Sensors, AccelerometerMatchesMujocosObjectAcceleration) {
  const auto& model = humanoid();
  World world(model, WorldSpec{});
  StandController ctrl(model);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < model.nv(); ++i) v[i] = u(rng);
  world.reset(model.nominalConfiguration(), v);
  const mjModel* m = world.mj();
  mjData* copy = mj_makeData(m);
  double max_err = 0.0, max_f = 0.0, max_w = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd tau = ctrl(world.q(), world.v());
    mj_copyData(copy, m, world.mjData_());
    for (int i = 0; i < model.na(); ++i) {
      copy->ctrl[model.actuatorIds()[i]] = tau[i] / model.actuatorGears()[i];
    }
    mj_forward(m, copy);
    mj_rnePostConstraint(m, copy);
    mjtNum acc[6];  // [angular; linear]
    mj_objectAcceleration(m, copy, mjOBJ_XBODY, model.baseBody(), acc, 1);
    world.step(tau);
    const Eigen::Vector3d expected(acc[3], acc[4], acc[5]);
    max_err = std::max(max_err, (world.sensors().imu.specific_force_B - expected).norm());
    max_f = std::max(max_f, (expected - Eigen::Vector3d(0, 0, 9.81)).norm());
    max_w = std::max(max_w, world.sensors().imu.w_B.norm());
  }
  mj_deleteData(copy);
  EXPECT_GT(max_f, 1.0);  // a real test: far from the reading at rest
  EXPECT_GT(max_w, 0.1);
  EXPECT_LT(max_err, 1e-6) << "largest difference [m/s^2]";
  RecordProperty("max_difference_m_s2", std::to_string(max_err));
}

TEST(Sensors, SnapshotEqualsTheWorldsGroundTruth) {
  const auto& model = humanoid();
  WorldSpec spec;
  mocca::sim::PushSpec push;
  push.body = "torso";
  push.direction = Eigen::Vector3d(1, 1, 0);
  push.peak_n = 150;
  push.start_s = 0.05;
  spec.pushes.push_back(push);
  World world(model, spec);
  StandController ctrl(model);
  const int b = model.baseDof();
  double max_w = 0.0;
  for (int k = 0; k < 300; ++k) {
    world.step(ctrl(world.q(), world.v()));
    const SensorSnapshot& s = world.sensors();
    ASSERT_EQ(s.time, world.time());
    ASSERT_EQ(s.q, world.q());
    ASSERT_EQ(s.v, world.v());
    // The gyro reads the free joint's angular velocity (base frame), the orientation its
    // quaternion; the quaternion's rotation maps base to world as MuJoCo's xmat does.
    ASSERT_EQ(s.imu.w_B, world.v().segment<3>(b + 3));
    ASSERT_EQ(s.imu.quat_WB, world.q().segment<4>(3));
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WB(
        world.mjData_()->xmat + 9 * model.baseBody());
    ASSERT_LT((baseRotation(s) - R_WB).norm(), 1e-9);
    ASSERT_EQ(s.feet.size(), 2u);
    for (int i = 0; i < 2; ++i) {
      ASSERT_EQ(s.feet[i].wrench_S, world.foot(i).wrench);
      ASSERT_EQ(s.feet[i].contacts, world.foot(i).contacts);
    }
    max_w = std::max(max_w, s.imu.w_B.norm());
  }
  EXPECT_GT(world.sensors().feet[0].contacts, 0);
  EXPECT_GT(world.sensors().feet[0].wrench_S[2], 100.0);
  EXPECT_GT(max_w, 0.05);  // the push turned the base
}

TEST(Sensors, WorldStepFillsTheSnapshotWithoutAllocating) {
  const auto& model = humanoid();
  World world(model, WorldSpec{});
  StandController ctrl(model);
  Eigen::VectorXd tau = ctrl(world.q(), world.v());
  world.step(tau);  // warm
  long allocations = 0;
  for (int k = 0; k < 100; ++k) {
    tau = ctrl(world.q(), world.v());
    mocca::test::AllocationCounter counter;
    world.step(tau);
    allocations += counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(world.sensors().feet[1].contacts, 0);
  // The counter sees an Eigen allocation (the test program is linked with --wrap=malloc).
  mocca::test::AllocationCounter counter;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.nv());
  EXPECT_GT(counter.count(), 0);
  EXPECT_EQ(x.size(), model.nv());
}

}  // namespace
