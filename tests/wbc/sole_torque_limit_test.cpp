// wbc::soleTorqueLimit: the ankle joints found from the model (the light robot's model README:
// ankle pitch 11 N·m, ankle roll 6 N·m, both axes 0.06 m straight above the sole centre; the
// humanoid's 200 and 150 N·m), and `cop_bound_torque_limits` filling the controller
// description's per-slot limits in its contacts' order.

#include <gtest/gtest.h>

#include "support/temp.hpp"

#include <fstream>

#include "mocca/common/paths.hpp"
#include "mocca/wbc/controller.hpp"

namespace {

using mocca::robot::RobotModel;

TEST(SoleTorqueLimit, LightRobotsAnklesFromTheModel) {
  const RobotModel model = RobotModel::fromYaml(mocca::sourceDir() / "robots/light.yaml");
  for (const char* foot : {"left_foot", "right_foot"}) {
    const auto lim = mocca::wbc::soleTorqueLimit(model, model.frameIndex(foot));
    EXPECT_NEAR(lim.torque_nm.x(), 11.0, 1e-9) << foot;  // ankle pitch bounds the CoP's x
    EXPECT_NEAR(lim.torque_nm.y(), 6.0, 1e-9) << foot;   // ankle roll its y
    EXPECT_NEAR(lim.axis_C.x(), 0.0, 1e-9) << foot;
    EXPECT_NEAR(lim.axis_C.y(), 0.0, 1e-9) << foot;
  }
  const auto none = mocca::wbc::soleTorqueLimit(model, -1);
  EXPECT_TRUE(std::isinf(none.torque_nm.x()) && std::isinf(none.torque_nm.y()));
}

TEST(SoleTorqueLimit, HumanoidAndDescriptionKey) {
  const RobotModel model = RobotModel::fromYaml(mocca::sourceDir() / "robots/humanoid.yaml");
  const auto lim = mocca::wbc::soleTorqueLimit(model, model.frameIndex("right_foot"));
  EXPECT_NEAR(lim.torque_nm.x(), 200.0, 1e-9);
  EXPECT_NEAR(lim.torque_nm.y(), 150.0, 1e-9);
  const auto p = mocca::test::tempDir() / "torque_limits.yaml";
  std::ofstream(p) << "name: t\ncontacts: [right_foot, left_foot]\nmomentum_feedback:\n"
                      "  cop_bound: true\n  cop_bound_torque_limits: true\n"
                      "levels:\n  - name: a\n    tasks:\n      - type: newton_euler\n";
  const auto d = mocca::wbc::loadControllerDescription(p, model);
  EXPECT_TRUE(d.cop_bound.torque_limits);
  EXPECT_EQ(d.cop_bound.soles[0].torque_nm, lim.torque_nm);
  EXPECT_EQ(d.cop_bound.soles[0].axis_C, lim.axis_C);
  EXPECT_TRUE(std::isinf(d.cop_bound.soles[2].torque_nm.x()));  // no third contact
  // Off by default: no limits filled.
  const auto q = mocca::test::tempDir() / "no_torque_limits.yaml";
  std::ofstream(q) << "name: t\ncontacts: [right_foot, left_foot]\nmomentum_feedback:\n"
                      "  cop_bound: true\n"
                      "levels:\n  - name: a\n    tasks:\n      - type: newton_euler\n";
  const auto off = mocca::wbc::loadControllerDescription(q, model);
  EXPECT_FALSE(off.cop_bound.torque_limits);
  EXPECT_TRUE(std::isinf(off.cop_bound.soles[0].torque_nm.x()));
}

TEST(SoleTorqueLimit, TalosAnkles) {
  const RobotModel model = RobotModel::fromYaml(mocca::sourceDir() / "robots/talos.yaml");
  const auto lim = mocca::wbc::soleTorqueLimit(model, model.frameIndex("left_foot"));
  // 160 / |u_y| and 100 / |u_x|: in the nominal posture the axes are within 2 mrad of the sole's.
  EXPECT_NEAR(lim.torque_nm.x(), 160.0, 1e-3);  // leg_left_5_joint
  EXPECT_NEAR(lim.torque_nm.y(), 100.0, 1e-3);  // leg_left_6_joint
  EXPECT_NEAR(lim.axis_C.x(), 0.005, 1e-3);     // the ankle 5 mm forward of the sole centre
  EXPECT_NEAR(lim.axis_C.y(), 0.0, 1e-3);
}

}  // namespace
