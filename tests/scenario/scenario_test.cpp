// Scenario files and runs: validation errors, the stand-in controller's static torques, and a short
// run whose metrics follow the output rules.

#include <gtest/gtest.h>

#include "support/temp.hpp"

#include <fstream>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/io/json.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/joint_pd.hpp"
#include "mocca/scenario/scenario.hpp"

namespace {

namespace fs = std::filesystem;
using mocca::InputError;

fs::path writeScenario(const std::string& name, const std::string& text) {
  const fs::path dir = mocca::test::tempDir();
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

std::string scenarioText(const std::string& controller_extra = "", const std::string& world = "") {
  return "name: t\nrobot: " + (mocca::sourceDir() / "robots/humanoid.yaml").string() +
         "\nduration_s: 0.2\n" + world +
         "controller:\n  type: joint_pd\n  gains:\n    - joints: \"hip|knee|ankle|torso\"\n"
         "      kp: 1000\n      kd: 60\n    - joints: \".*\"\n      kp: 100\n      kd: 4\n" +
         controller_extra;
}

void expectError(const std::string& name, const std::string& text, const std::string& fragment) {
  const auto path = writeScenario(name, text);
  try {
    mocca::scenario::loadScenario(path);
    FAIL() << "no error for " << name;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Scenario, ShippedDemoLoads) {
  const auto spec = mocca::scenario::loadScenario(mocca::sourceDir() / "scenarios/demo.yaml");
  EXPECT_EQ(spec.name, "demo");
  ASSERT_EQ(spec.world.pushes.size(), 1u);
  EXPECT_DOUBLE_EQ(spec.world.pushes[0].impulse(), 12.0);
}

TEST(Scenario, InvalidFilesAreRejected) {
  expectError("type", scenarioText() + "colour: red\n", "unknown key 'colour'");
  auto t = scenarioText();
  t.replace(t.find("joint_pd"), 8, "magic");
  expectError("ctrl", t, "unknown controller type 'magic'");
  t = scenarioText();
  t.replace(t.find("\".*\""), 4, "\"(\"");
  expectError("regex", t, "not a valid regular expression");
  expectError("platform",
              scenarioText("", "world:\n  platform:\n    type: spinning\n    amplitude: 1\n"),
              "world.platform.type: must be 'rolling' or 'tilting'");
  expectError("stone",
              scenarioText("",
                           "world:\n  stones:\n    - top_center_m: [0, 0, 0]\n"
                           "      half_extents_m: [0.1, 0, 0.1]\n"),
              "world.stones[0].half_extents_m: sizes must be positive");
  expectError("duration", "name: t\nrobot: x.yaml\nduration_s: 1\ncontroller: {}\n",
              "robot description not found");
}

TEST(Scenario, JointPdStaticTorquesBalanceTheNominalPosture) {
  // With the weight split over the feet, τ₀ makes the actuated rows of M v̇ + h = Sᵀτ + Σ Jᵀw hold
  // exactly at rest, and the base's linear rows too (Σ f = −m g); the base's angular rows are the
  // moment the even split leaves, small because the nominal CoM is over the feet' midpoint.
  const auto model =
      mocca::robot::RobotModel::fromYaml(mocca::sourceDir() / "robots/humanoid.yaml");
  const auto spec = mocca::scenario::loadScenario(writeScenario("pd", scenarioText()));
  mocca::scenario::JointPdController pd(model, spec.controller);
  mocca::robot::RobotData data(model);
  data.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()));
  Eigen::VectorXd residual =
      model.selection().transpose() * pd.feedforward() - data.nonlinearEffects();
  for (int f : model.feet()) {
    Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
    w[2] = model.totalMass() * 9.81 / 2;
    residual += data.jacobian(f).transpose() * w;
  }
  const double mg = model.totalMass() * 9.81;
  EXPECT_LT(residual.tail(model.na()).cwiseAbs().maxCoeff(), 1e-9 * mg);
  EXPECT_LT(residual.head<3>().cwiseAbs().maxCoeff(), 1e-9 * mg);
  EXPECT_LT(residual.segment<3>(3).cwiseAbs().maxCoeff(), 0.01 * mg * 0.1);
  // The controller's output at the nominal state is τ₀, within limits.
  const Eigen::VectorXd tau = pd(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()));
  EXPECT_LT((tau - pd.feedforward()).norm(), 1e-12);
  EXPECT_TRUE((tau.cwiseAbs().array() <= model.torqueLimits().array()).all());
}

TEST(Scenario, ShortRunWritesValidMetricsLast) {
  const auto spec = mocca::scenario::loadScenario(writeScenario("run", scenarioText()));
  const fs::path out = mocca::test::tempDir() / "run";
  fs::remove_all(out);
  const auto m =
      mocca::scenario::runScenario(spec, {.out_dir = out, .video = false, .progress = false});
  EXPECT_TRUE(m["success"].get<bool>());
  const auto read = mocca::io::readJsonFile(out / "metrics.json");
  EXPECT_TRUE(mocca::io::checkMetrics(read).empty());
  EXPECT_EQ(read["status"], "ok");
  EXPECT_EQ(read["fall_time_s"], "nan");
  EXPECT_LT(mocca::io::toDouble(read["max_com_deviation_m"]), 0.005);
}

}  // namespace
