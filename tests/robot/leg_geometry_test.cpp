// Leg geometry read from the model: against the humanoid's MJCF numbers (closed form), against
// posture independence (the length of a hinge chain is constant) and against reachability (no
// posture puts the sole farther from the hip than the length).
#include "mocca/robot/leg_geometry.hpp"

#include <gtest/gtest.h>

#include <random>

#include "support/robots.hpp"

namespace {

using mocca::robot::legGeometry;
using mocca::robot::RobotData;
using mocca::robot::RobotModel;

TEST(LegGeometry, HumanoidMatchesItsModelFile) {
  const RobotModel model = RobotModel::fromYaml(mocca::test::robotYaml("humanoid"));
  const auto legs = legGeometry(model);
  ASSERT_EQ(legs.size(), 2u);
  for (const auto& leg : legs) {
    // models/humanoid/humanoid.xml: thigh 0.38, shin 0.38, ankle to sole 0.08; six hinges.
    EXPECT_NEAR(leg.length, 0.38 + 0.38 + 0.08, 1e-9) << leg.foot;
    EXPECT_EQ(leg.joints.size(), 6u);
    // The hip is 0.1 m to the side of the pelvis.
    EXPECT_NEAR(std::abs(leg.hip_offset_Y.y()), 0.1, 0.02) << leg.foot;
  }
  EXPECT_GT(legs[0].hip_offset_Y.y(), 0.0);  // left
  EXPECT_LT(legs[1].hip_offset_Y.y(), 0.0);  // right
}

TEST(LegGeometry, LengthIsPostureIndependentAndBoundsTheHipToSoleDistance) {
  for (const std::string& name : mocca::test::robotsUnderTest()) {
    const RobotModel model = RobotModel::fromYaml(mocca::test::robotYaml(name));
    const auto nominal = legGeometry(model);
    RobotData data(model);
    std::mt19937 rng(7);
    for (int s = 0; s < 5; ++s) {
      Eigen::VectorXd q, v;
      mocca::test::randomState(model, rng, &q, &v);
      data.update(q, v);
      const auto legs = legGeometry(model, data);
      ASSERT_EQ(legs.size(), nominal.size());
      for (std::size_t i = 0; i < legs.size(); ++i) {
        EXPECT_NEAR(legs[i].length, nominal[i].length, 1e-9) << name << " " << legs[i].foot;
        const double dist = (data.position(legs[i].frame) - legs[i].p_hip_W).norm();
        EXPECT_LE(dist, legs[i].length + 1e-9) << name << " " << legs[i].foot;
        // The offset is expressed in the base's yaw frame: rotating it back gives hip - CoM.
        const double yaw = mocca::robot::yawOf(data.rotation(model.baseFrame()));
        const Eigen::Vector3d back =
            Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * legs[i].hip_offset_Y;
        EXPECT_LT((back - (legs[i].p_hip_W - data.com())).norm(), 1e-12);
      }
    }
  }
}

}  // namespace
