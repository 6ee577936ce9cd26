// Plans set up from the robot (planForRobot): effectors checked against the robot's feet, the plan
// aligned with the measured soles, the initial CoM the robot's; the leg limits from its model.
#include "mocca/centroidal/robot_plan.hpp"

#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/robot/leg_geometry.hpp"
#include "support/robots.hpp"

namespace mocca::centroidal {
namespace {

using mocca::test::humanoid;

contact::ContactPlan walk() { return contact::loadContactPlan(testing::planPath("walk")); }

void expectRejected(const contact::ContactPlan& plan, const std::string& field,
                    const std::string& in_message) {
  try {
    planForRobot(plan, humanoid());
    ADD_FAILURE() << "accepted a plan that should fail at " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), plan.file.string());
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.message().find(in_message), std::string::npos) << e.what();
  }
}

TEST(RobotPlan, RejectsEffectorsThatAreNotTheRobots) {
  contact::ContactPlan p = walk();
  p.effectors[0].name = "left_paw";
  expectRejected(p, "effectors[0] (left_paw).name", "'left_paw' is not a foot");
  p = walk();
  p.effectors.pop_back();
  expectRejected(p, "effectors", "no effector for the foot 'right_foot'");
  p = walk();
  p.effectors[1].contacts[2].surface.half_extents = Eigen::Vector2d(0.12, 0.06);
  expectRejected(p, "effectors[1] (right_foot).contacts[2].half_extents_m",
                 "[0.12, 0.06] differs from the sole of 'right_foot'");
  p = walk();
  p.effectors[1].contacts[0].surface.type = contact::ContactType::kPoint;
  expectRejected(p, "effectors[1] (right_foot).contacts[0].type", "must be a surface");
  // A hand of the robot is accepted as a point contact (hands.yaml), not as a surface.
  contact::ContactPlan h = contact::loadContactPlan(testing::planPath("hands"));
  EXPECT_NO_THROW(planForRobot(h, humanoid()));
  h.effectors[2].contacts[0].surface.type = contact::ContactType::kSurface;
  h.effectors[2].contacts[0].surface.half_extents = Eigen::Vector2d(0.05, 0.05);
  try {
    planForRobot(h, humanoid());
    ADD_FAILURE() << "accepted a surface hand";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "effectors[2] (right_hand).contacts[0].type");
  }
}

// A plan written anywhere (here: yawed by 0.5 rad and shifted) comes out in the robot's frame.
TEST(RobotPlan, AlignsThePlanWithTheRobotsSoles) {
  const RobotPlan ref = planForRobot(walk(), humanoid());
  contact::ContactPlan moved = walk();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Vector3d t(1.0, 2.0, 0.3);
  for (auto& e : moved.effectors) {
    for (auto& c : e.contacts) {
      c.surface.p_WC = R * c.surface.p_WC + t;
      c.surface.R_WC = R * c.surface.R_WC;
    }
  }
  const RobotPlan rp = planForRobot(moved, humanoid());
  EXPECT_NEAR(rp.yaw, ref.yaw - 0.5, 1e-9);
  for (std::size_t e = 0; e < rp.plan.effectors.size(); ++e) {
    for (std::size_t c = 0; c < rp.plan.effectors[e].contacts.size(); ++c) {
      const auto& a = rp.plan.effectors[e].contacts[c].surface;
      const auto& b = ref.plan.effectors[e].contacts[c].surface;
      EXPECT_LT((a.p_WC - b.p_WC).norm(), 1e-9) << e << " " << c;
      EXPECT_LT((a.R_WC - b.R_WC).norm(), 1e-9) << e << " " << c;
    }
  }
  // The t = 0 feet are exactly at the nominal soles; the CoM is the nominal CoM, at rest.
  robot::RobotData d(humanoid());
  d.update(humanoid().nominalConfiguration(), Eigen::VectorXd::Zero(humanoid().nv()));
  for (int e = 0; e < 2; ++e) {
    const int f = humanoid().feet()[e];
    EXPECT_EQ(rp.plan.effectors[e].contacts[0].surface.p_WC, d.position(f));
  }
  ASSERT_TRUE(rp.plan.initial_com.has_value());
  EXPECT_EQ(*rp.plan.initial_com, d.com());
  EXPECT_DOUBLE_EQ(rp.params.mass, humanoid().totalMass());
  ASSERT_EQ(rp.params.legs.size(), 2u);
  EXPECT_TRUE(planMomentum(rp.plan, rp.params).success);
}

// From a measured state: the robot stands elsewhere, turned; the plan starts from its soles.
TEST(RobotPlan, StartsFromTheMeasuredState) {
  const robot::RobotModel& m = humanoid();
  Eigen::VectorXd q = m.nominalConfiguration();
  const int qb = m.mj()->jnt_qposadr[m.mj()->body_jntadr[m.baseBody()]];
  q.segment<3>(qb) += Eigen::Vector3d(0.4, -0.3, 0.0);
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  Eigen::Quaterniond qbase(q(qb + 3), q(qb + 4), q(qb + 5), q(qb + 6));
  qbase = yaw * qbase;
  q.segment<4>(qb + 3) << qbase.w(), qbase.x(), qbase.y(), qbase.z();
  robot::RobotData d(m);
  d.update(q, Eigen::VectorXd::Zero(m.nv()));
  const RobotPlan rp = planForRobot(walk(), m, &d);
  EXPECT_NEAR(rp.yaw, 0.3, 1e-6);
  for (int e = 0; e < 2; ++e) {
    const auto& s = rp.plan.effectors[e].contacts[0].surface;
    EXPECT_EQ(s.p_WC, d.position(m.feet()[e]));
    EXPECT_EQ(s.R_WC, d.rotation(m.feet()[e]));
  }
  EXPECT_EQ(*rp.plan.initial_com, d.com());
  // The walk now heads along the robot's yaw: the last left step is 2.5 m ahead of the first.
  const auto& l = rp.plan.effectors[0].contacts;
  const Eigen::Vector3d step = l.back().surface.p_WC - l.front().surface.p_WC;
  EXPECT_NEAR(std::atan2(step.y(), step.x()), 0.3, 1e-6);
  EXPECT_NEAR(step.norm(), 2.5, 1e-6);
  const PlanResult r = planMomentum(rp.plan, rp.params);
  ASSERT_TRUE(r.success);
  EXPECT_LT((r.trajectory.state(0.0).r - d.com()).norm(), 1e-12);
}

TEST(RobotPlan, RejectsAFirstContactFarFromTheMeasuredSole) {
  contact::ContactPlan p = walk();
  p.effectors[0].contacts[0].surface.p_WC.y() += 0.2;  // feet 0.4 m apart, the robot's 0.2 m
  expectRejected(p, "effectors[0] (left_foot).contacts[0].position_m", "from the measured sole");
  p = walk();
  p.effectors[1].contacts[0].surface.R_WC = contact::rotationFromRpy(0.3, 0.0, 0.0);
  expectRejected(p, "effectors[1] (right_foot).contacts[0].rpy_rad", "rad from the measured sole");
}

TEST(RobotPlan, LegLimitsAreTheModelsLegs) {
  const auto legs = legLimits(humanoid());
  const auto geo = robot::legGeometry(humanoid());
  ASSERT_EQ(legs.size(), geo.size());
  for (std::size_t i = 0; i < legs.size(); ++i) {
    EXPECT_EQ(legs[i].effector, geo[i].foot);
    EXPECT_EQ(legs[i].hip_offset, geo[i].hip_offset_Y);
    EXPECT_EQ(legs[i].length, geo[i].length);
  }
}

}  // namespace
}  // namespace mocca::centroidal
