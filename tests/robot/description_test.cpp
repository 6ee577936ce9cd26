// The robot description: the shipped descriptions load with the right figures; bad input is
// rejected with an error that names the file, the field and the value.

#include <gtest/gtest.h>

#include "support/temp.hpp"

#include <fstream>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"
#include "support/robots.hpp"

namespace {

using mocca::InputError;
using mocca::robot::RobotModel;

TEST(RobotDescription, ShippedHumanoidFigures) {
  const auto model = RobotModel::fromYaml(mocca::test::robotYaml("humanoid"));
  EXPECT_EQ(model.nv(), 30);
  EXPECT_EQ(model.nq(), 31);
  EXPECT_GE(model.na(), 24);
  EXPECT_EQ(model.nPassiveJoints(), 0);
  EXPECT_GE(model.totalMass(), 60.0);
  EXPECT_LE(model.totalMass(), 100.0);
  ASSERT_EQ(model.feet().size(), 2u);
  EXPECT_DOUBLE_EQ(model.frames()[model.feet()[0]].half_extents.x(), 0.11);
  for (int i = 0; i < model.na(); ++i) {
    EXPECT_TRUE(std::isfinite(model.torqueLimits()[i])) << model.actuatedJointNames()[i];
    EXPECT_LT(model.positionLower()[i], model.positionUpper()[i]);
  }
}

// The light robot (issue 21), a loading check only: it is a benchmark that fails on purpose, so
// no closed-loop test runs it.
TEST(RobotDescription, ShippedLightRobotLoads) {
  const auto model = RobotModel::fromYaml(mocca::test::robotYaml("light"));
  EXPECT_EQ(model.nv(), 30);
  EXPECT_EQ(model.na(), 24);
  EXPECT_NEAR(model.totalMass(), 30.0, 1e-9);
  ASSERT_EQ(model.feet().size(), 2u);
  for (int f : model.feet()) {
    EXPECT_DOUBLE_EQ(model.frames()[f].half_extents.x(), 0.08);
    EXPECT_DOUBLE_EQ(model.frames()[f].half_extents.y(), 0.045);
  }
  // Keyframe `stand`: both soles on z = 0, the CoM over the feet midpoint.
  mocca::robot::RobotData data(model);
  data.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()));
  for (int f : model.feet()) EXPECT_NEAR(data.position(f).z(), 0.0, 1e-5);
  const Eigen::Vector3d mid =
      0.5 * (data.position(model.feet()[0]) + data.position(model.feet()[1]));
  EXPECT_NEAR(data.com().x(), mid.x(), 1e-5);
  EXPECT_NEAR(data.com().y(), mid.y(), 1e-5);
}

TEST(RobotDescription, TalosReducedAndFullFigures) {
  if (!mocca::sharedDir()) GTEST_SKIP() << "../shared (TALOS) is absent";
  const auto reduced = RobotModel::fromYaml(mocca::test::robotYaml("talos"));
  EXPECT_EQ(reduced.nv(), 36);
  EXPECT_EQ(reduced.na(), 30);
  EXPECT_NEAR(reduced.totalMass(), 94.0, 0.05);
  EXPECT_EQ(reduced.nEqualityConstraints(), 0);
  // Keyframe `stand`: both soles on z = 0.
  mocca::robot::RobotData data(reduced);
  data.update(reduced.nominalConfiguration(), Eigen::VectorXd::Zero(reduced.nv()));
  for (int f : reduced.feet()) EXPECT_NEAR(data.position(f).z(), 0.0, 1e-3);

  const auto full = RobotModel::fromYaml(mocca::test::robotYaml("talos_full"));
  EXPECT_EQ(full.nv(), 50);
  EXPECT_EQ(full.na(), 32);
  EXPECT_EQ(full.nPassiveJoints(), 12);
  EXPECT_EQ(full.nEqualityConstraints(), 6);
  EXPECT_NEAR(full.totalMass(), 94.0, 0.05);
}

class BadDescription : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& text) {
    const auto dir = mocca::test::tempDir();
    std::filesystem::create_directories(dir);
    const auto path = dir / "robot.yaml";
    std::ofstream(path) << text;
    return path;
  }
  std::string base(const std::string& feet_extra = "", const std::string& top_extra = "") {
    const std::string model = (mocca::sourceDir() / "models/humanoid/humanoid.xml").string();
    return "name: r\nmodel: " + model + "\nbase: pelvis\n" + top_extra +
           "feet:\n  - name: left_foot\n    site: left_sole\n    half_extents: [0.1, 0.05]\n" +
           feet_extra;
  }
  // Expects loading to fail with a message containing every fragment.
  void expectError(const std::string& text, std::initializer_list<std::string> fragments) {
    const auto path = write(text);
    try {
      RobotModel::fromYaml(path);
      FAIL() << "no error for:\n" << text;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
      for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << msg;
    }
  }
};

TEST_F(BadDescription, ValidBaseLoads) { EXPECT_NO_THROW(RobotModel::fromYaml(write(base()))); }

TEST_F(BadDescription, UnknownKey) {
  expectError(base("", "colour: red\n"), {"colour", "unknown key"});
}

TEST_F(BadDescription, WrongType) {
  expectError(base("    friction: lots\n"), {"feet[0].friction", "lots"});
}

TEST_F(BadDescription, MissingField) {
  expectError("name: r\nbase: pelvis\nfeet: []\n", {"model", "missing"});
}

TEST_F(BadDescription, UnknownSiteListsExistingNames) {
  auto text = base();
  text.replace(text.find("left_sole"), 9, "left_sol");
  expectError(text, {"feet[0].site", "left_sol", "right_sole"});
}

TEST_F(BadDescription, NonPositiveSole) {
  auto text = base();
  text.replace(text.find("[0.1, 0.05]"), 11, "[0.1, -0.05]");
  expectError(text, {"feet[0].half_extents", "-0.05"});
}

TEST_F(BadDescription, MissingModelFile) {
  auto text = base();
  text.replace(text.find("humanoid.xml"), 12, "nothere.xml");
  expectError(text, {"model", "nothere.xml"});
}

TEST_F(BadDescription, MalformedModelFile) {
  const auto dir = mocca::test::tempDir();
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "broken.xml") << "<mujoco><worldbody><body></mujoco>";
  expectError(
      "name: r\nmodel: broken.xml\nbase: pelvis\nfeet:\n  - name: f\n    site: s\n"
      "    half_extents: [0.1, 0.1]\n",
      {"broken.xml", "MuJoCo"});
}

TEST_F(BadDescription, MalformedYaml) { expectError("name: [unclosed\n", {"malformed YAML"}); }

TEST_F(BadDescription, UnknownJointInLimits) {
  expectError(base("", "limits:\n  torque:\n    knee_of_doom: 10\n"),
              {"limits.torque.knee_of_doom", "left_knee"});
}

TEST_F(BadDescription, UnknownKeyframe) {
  expectError(base("", "nominal_posture:\n  keyframe: sit\n"),
              {"nominal_posture.keyframe", "sit", "stand"});
}

}  // namespace
