// The `momentum_feedback` block of a controller description: the PD keys stay valid and the type
// defaults to pd; `type: lqr` with an `lqr:` cost block; bad LQR keys fail at load time naming
// the file, the field and the value.

#include <gtest/gtest.h>

#include "support/temp.hpp"

#include <fstream>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/wbc/controller.hpp"

namespace {

namespace fs = std::filesystem;
using mocca::robot::RobotModel;
using mocca::wbc::MomentumFeedbackType;

const RobotModel& robot() {
  static const RobotModel m = RobotModel::fromYaml(mocca::sourceDir() / "robots/humanoid.yaml");
  return m;
}

const std::string kHead = "name: t\ncontacts: [left_foot, right_foot]\n";
const std::string kLevels = "levels:\n  - name: a\n    tasks:\n      - type: newton_euler\n";

mocca::wbc::ControllerDescription load(const std::string& name, const std::string& feedback) {
  const fs::path p = mocca::test::tempDir() / (name + ".yaml");
  std::ofstream(p) << kHead << feedback << kLevels;
  return mocca::wbc::loadControllerDescription(p, robot());
}

void expectBad(const std::string& name, const std::string& feedback, const std::string& field,
               const std::string& fragment) {
  const fs::path p = mocca::test::tempDir() / (name + ".yaml");
  try {
    load(name, feedback);
    FAIL() << name;
  } catch (const mocca::InputError& e) {
    EXPECT_EQ(e.file(), p.string()) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(MomentumFeedbackDescription, PdKeysStayValidAndTheTypeDefaultsToPd) {
  const auto d = load("pd", "momentum_feedback:\n  kp_com: [40, 41, 42]\n  kd_kappa: [4, 4, 4]\n");
  EXPECT_EQ(d.feedback_type, MomentumFeedbackType::kPd);
  EXPECT_EQ(d.kp_com, Eigen::Vector3d(40, 41, 42));
  EXPECT_EQ(d.kd_kappa, Eigen::Vector3d(4, 4, 4));
  EXPECT_EQ(load("none", "").feedback_type, MomentumFeedbackType::kPd);
  EXPECT_EQ(load("pd2", "momentum_feedback: {type: pd}\n").feedback_type,
            MomentumFeedbackType::kPd);
}

TEST(MomentumFeedbackDescription, LqrBlockIsParsed) {
  const auto d = load("lqr",
                      "momentum_feedback:\n  type: lqr\n  lqr:\n    q_com: [100, 200, 300]\n"
                      "    q_com_velocity: [1, 2, 3]\n    q_angular: [7, 8, 9]\n"
                      "    r_force: [0.5, 0.25]\n    r_torque: [2, 3]\n    min_load: 0.05\n"
                      "    r_angular_rate: [0, 1.5, 2]\n");
  EXPECT_EQ(d.feedback_type, MomentumFeedbackType::kLqr);
  EXPECT_EQ(d.lqr.q_com, Eigen::Vector3d(100, 200, 300));
  EXPECT_EQ(d.lqr.q_com_velocity, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(d.lqr.q_angular, Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(d.lqr.r_force, Eigen::Vector2d(0.5, 0.25));
  EXPECT_EQ(d.lqr.r_torque, Eigen::Vector2d(2, 3));
  EXPECT_EQ(d.lqr.min_load, 0.05);
  EXPECT_EQ(d.lqr.r_angular_rate, Eigen::Vector3d(0, 1.5, 2));  // 0 allowed: κ̇ free
  // Type lqr without a block: the default cost.
  const auto e = load("lqr_default", "momentum_feedback: {type: lqr}\n");
  EXPECT_EQ(e.feedback_type, MomentumFeedbackType::kLqr);
  EXPECT_EQ(e.lqr.q_com, mocca::feedback::LqrCost{}.q_com);
  EXPECT_EQ(e.lqr.r_angular_rate, Eigen::Vector3d::Zero());
}

TEST(MomentumFeedbackDescription, BadLqrKeysFailAtLoad) {
  const std::string lqr = "momentum_feedback:\n  type: lqr\n  lqr:\n";
  expectBad("type", "momentum_feedback: {type: mpc}\n", "momentum_feedback.type",
            "unknown momentum feedback 'mpc'");
  expectBad("zero", lqr + "    q_com: [100, 0, 100]\n", "momentum_feedback.lqr.q_com[1]", "got 0");
  expectBad("negative", lqr + "    r_force: [-1, 1]\n", "momentum_feedback.lqr.r_force[0]",
            "got -1");
  expectBad("size", lqr + "    q_angular: [1, 2]\n", "momentum_feedback.lqr.q_angular",
            "expected 3 numbers, got 2");
  expectBad("size2", lqr + "    r_torque: [1, 2, 3]\n", "momentum_feedback.lqr.r_torque",
            "expected 2 numbers, got 3");
  expectBad("rate", lqr + "    r_angular_rate: [1, -2, 1]\n",
            "momentum_feedback.lqr.r_angular_rate[1]", "must be non-negative, got -2");
  expectBad("rate_size", lqr + "    r_angular_rate: [1, 1]\n",
            "momentum_feedback.lqr.r_angular_rate", "expected 3 numbers, got 2");
  expectBad("load", lqr + "    min_load: 1.5\n", "momentum_feedback.lqr.min_load", "1.5");
  expectBad("load0", lqr + "    min_load: 0\n", "momentum_feedback.lqr.min_load", "0");
  expectBad("key", lqr + "    q_kappa: [1, 1, 1]\n", "momentum_feedback.lqr.q_kappa",
            "unknown key 'q_kappa'");
  expectBad("pd_with_lqr", "momentum_feedback:\n  lqr: {q_com: [1, 1, 1]}\n",
            "momentum_feedback.lqr", "needs momentum_feedback.type: lqr");
}

TEST(MomentumFeedbackDescription, CopBoundKeys) {
  const auto off = load("cb_off", "");
  EXPECT_FALSE(off.cop_bound.enabled);
  const auto on =
      load("cb_on", "momentum_feedback:\n  cop_bound: true\n  cop_bound_margin_m: 0.015\n");
  EXPECT_TRUE(on.cop_bound.enabled);
  EXPECT_EQ(on.cop_bound.margin_m, 0.015);
  expectBad("cb_neg", "momentum_feedback:\n  cop_bound_margin_m: -0.01\n",
            "momentum_feedback.cop_bound_margin_m", "-0.01");
  // The shipped default hierarchy has the bound on.
  const auto d = mocca::wbc::loadControllerDescription(
      mocca::sourceDir() / "controllers/default.yaml", robot());
  EXPECT_TRUE(d.cop_bound.enabled);
  EXPECT_EQ(d.cop_bound.margin_m, 0.02);
  EXPECT_EQ(d.cop_bound.min_margin_m, 0.005);
  EXPECT_EQ(off.cop_bound.min_margin_m, 0.0);  // off unless asked for
  const auto least = load("cb_min", "momentum_feedback:\n  cop_bound_min_margin_m: 0.004\n");
  EXPECT_EQ(least.cop_bound.min_margin_m, 0.004);
  expectBad("cb_min_neg", "momentum_feedback:\n  cop_bound_min_margin_m: -0.001\n",
            "momentum_feedback.cop_bound_min_margin_m", "-0.001");
}

}  // namespace
