// Scenario files and runs: validation errors, the stand-in controller's static torques, and a short
// run whose metrics follow the output rules.

#include <gtest/gtest.h>

#include "support/temp.hpp"

#include <cmath>
#include <fstream>
#include <iterator>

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

TEST(Scenario, KindsAndTheirDefaultCriteria) {
  using mocca::scenario::ScenarioKind;
  auto load = [](const char* f) {
    return mocca::scenario::loadScenario(mocca::sourceDir() / "scenarios" / f);
  };
  EXPECT_EQ(load("balance.yaml").kind, ScenarioKind::kBalance);
  EXPECT_EQ(load("push.yaml").kind, ScenarioKind::kPush);
  EXPECT_EQ(load("rolling-platform.yaml").kind, ScenarioKind::kPlatform);
  EXPECT_EQ(load("single-leg.yaml").kind, ScenarioKind::kSingleLeg);
  const auto b = load("balance.yaml").criteria;
  std::vector<std::string> names;
  names.reserve(b.size());
  for (const auto& c : b) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"fell", "fallback_ticks", "com_drift_m", "foot_slip_m",
                                             "cop_margin_m"}));
  EXPECT_EQ(b[2].threshold, 0.001);
  EXPECT_EQ(b[4].comparison, mocca::scenario::Comparison::kGreaterEqual);
  EXPECT_EQ(b[4].threshold, 0.015);
}

TEST(Scenario, CriteriaMayOnlyBeTightened) {
  // Tighter: a smaller "<" bound, a larger ">=" bound.
  const auto spec = mocca::scenario::loadScenario(writeScenario(
      "tight", scenarioText() + "criteria:\n  com_drift_m: 0.0005\n  cop_margin_m: 0.02\n"));
  for (const auto& c : spec.criteria) {
    if (c.name == "com_drift_m") {
      EXPECT_EQ(c.threshold, 0.0005);
    }
    if (c.name == "cop_margin_m") {
      EXPECT_EQ(c.threshold, 0.02);
    }
  }
  expectError("loose_lt", scenarioText() + "criteria:\n  com_drift_m: 0.002\n",
              "criteria.com_drift_m: 0.002 is looser than the balance kind's default < 0.001");
  expectError("loose_ge", scenarioText() + "criteria:\n  cop_margin_m: 0.01\n",
              "criteria.cop_margin_m: 0.01 is looser");
  expectError("loose_eq", scenarioText() + "criteria:\n  fallback_ticks: 3\n",
              "criteria.fallback_ticks: 3 is looser");
  expectError("unknown", scenarioText() + "criteria:\n  rest_time_s: 1.0\n",
              "'rest_time_s' is not a criterion of a balance scenario (its criteria: fell, "
              "fallback_ticks, com_drift_m, foot_slip_m, cop_margin_m)");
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
  // The integrator: the error names the field and the bad value, and lists the good ones.
  expectError("integrator", scenarioText("", "world:\n  integrator: verlet\n"),
              "world.integrator: must be 'model' (the robot model's own), 'euler', 'implicit' or "
              "'rk4', got 'verlet'");
  expectError("integrator_case", scenarioText("", "world:\n  integrator: Euler\n"), "got 'Euler'");
  expectError("integrator_type", scenarioText("", "world:\n  integrator: [euler]\n"),
              "world.integrator");
  expectError("self_collision", scenarioText("", "world:\n  self_collision: sometimes\n"),
              "world.self_collision");
}

TEST(Scenario, RobotModelThatDoesNotCompileIsTheDescriptionsInputError) {
  // The world is compiled first (and the controller's model copied from it): a broken robot
  // model must still be reported against the robot description, as its own compile reports it.
  const fs::path dir = mocca::test::tempDir();
  std::ofstream(dir / "bad.xml") << "<mujoco><worldbody><body name=\"b\"><freejoint/><geom "
                                    "type=\"sphere\" size=\"0.1\"/><joint name=\"x\" "
                                    "typo=\"1\"/></body></worldbody></mujoco>\n";
  std::ofstream(dir / "bad.yaml") << "name: bad\nmodel: bad.xml\nbase: b\nfeet:\n  - {name: f, "
                                     "body: b, half_extents: [0.1, 0.05]}\n";
  auto spec = mocca::scenario::loadScenario(writeScenario("bad_robot", scenarioText()));
  spec.robot_file = dir / "bad.yaml";
  try {
    mocca::scenario::runScenario(spec, {.out_dir = dir / "out", .progress = false, .plots = false});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "bad.yaml").string()) << e.what();
    EXPECT_EQ(e.field(), "model") << e.what();
    EXPECT_NE(std::string(e.what()).find("typo"), std::string::npos) << e.what();
  }
}

// Runs a scenario without video, progress or plots (metrics, log) into the test's temp dir.
nlohmann::json runQuietly(const mocca::scenario::ScenarioSpec& spec, const fs::path& out) {
  return mocca::scenario::runScenario(
      spec, {.out_dir = out, .video = false, .progress = false, .plots = false});
}

// No fall, no fallback torques, no measured CoP more than 1 mm outside a loaded sole and no
// friction violations. (Not `success`: that is now the conjunction of the scenario kind's
// criteria, which these short runs are not built to meet.)
void expectCleanRun(const nlohmann::json& m) {
  EXPECT_TRUE(std::isnan(m["fall_time_s"].get<double>())) << m["status"];
  EXPECT_EQ(m["fallback_ticks"].get<int>(), 0);
  for (const auto& foot : m["feet"]) {
    const double margin = foot["min_cop_margin_m"].get<double>();
    EXPECT_TRUE(std::isnan(margin) || margin >= -1e-3) << foot["name"] << " " << margin;
  }
  EXPECT_EQ(m["measured_friction_violations"].get<int>(), 0);
}

TEST(Scenario, IntegratorSettingIsReadAndReachesTheRun) {
  using Integrator = mocca::sim::WorldSpec::Integrator;
  EXPECT_EQ(mocca::scenario::loadScenario(writeScenario("integ_default", scenarioText()))
                .world.integrator,
            Integrator::kModel);
  const std::pair<const char*, Integrator> cases[] = {{"model", Integrator::kModel},
                                                      {"euler", Integrator::kEuler},
                                                      {"implicit", Integrator::kImplicit},
                                                      {"rk4", Integrator::kRk4}};
  for (const auto& [name, expected] : cases) {
    const auto spec = mocca::scenario::loadScenario(
        writeScenario(std::string("integ_") + name,
                      scenarioText("", std::string("world:\n  integrator: ") + name + "\n")));
    EXPECT_EQ(spec.world.integrator, expected) << name;
  }
  EXPECT_TRUE(mocca::scenario::loadScenario(writeScenario("self_default", scenarioText()))
                  .world.self_collision);
  EXPECT_FALSE(mocca::scenario::loadScenario(
                   writeScenario("self_off", scenarioText("", "world:\n  self_collision: false\n")))
                   .world.self_collision);
  // A run reports the integrator MuJoCo used: the humanoid's file says implicit, the scenario
  // says euler.
  auto spec = mocca::scenario::loadScenario(
      writeScenario("integ_run", scenarioText("", "world:\n  integrator: euler\n")));
  spec.duration_s = 0.02;
  const auto dir = mocca::test::tempDir() / "integ_run";
  EXPECT_EQ(runQuietly(spec, dir)["physics_integrator"], "euler");
  spec.world.integrator = Integrator::kModel;
  EXPECT_EQ(runQuietly(spec, dir)["physics_integrator"], "implicit");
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

TEST(Scenario, RollingPlatformNeedsNoFallbackTorques) {
  // The shipped humanoid on the rolling platform, first second: the hierarchical solve must
  // succeed at every tick. (With an experimental force regularisation that weighted the soles'
  // torques by 1/half-length, at t ≈ 0.76 s its level released and re-added the same row until
  // the iteration limit: multipliers of rounding size against a residual the remaining freedom
  // could not reduce, and a dual-tolerance floor that had cancelled; three fallback ticks. With
  // the shipped regularisation this run did not hit it; the test keeps the property.)
  auto spec = mocca::scenario::loadScenario(mocca::sourceDir() / "scenarios/rolling-platform.yaml");
  spec.duration_s = 1.0;
  expectCleanRun(runQuietly(spec, mocca::test::tempDir() / "rolling"));
}

TEST(Scenario, ShippedSingleLegNeedsNoFallbackTorques) {
  // The shipped humanoid single-leg scenario, whole: shocks on one foot with a swinging leg. At
  // t = 10.169 s a warm start once stepped the force-regularisation level through five torque
  // rows of the contact level (a dependent row passed over while pending warm rows moved it),
  // and the controller fell back twice (qp test WarmGuessContradictedByADependentRowIsDropped).
  auto spec = mocca::scenario::loadScenario(mocca::sourceDir() / "scenarios/single-leg.yaml");
  expectCleanRun(runQuietly(spec, mocca::test::tempDir() / "single_leg_full"));
}

TEST(Scenario, SingleLegCountsSwingFootContactsOnceLifted) {
  // With a lift of −1 cm and no swing, the "swing" foot is pressed into the ground after its
  // release: the ticks after the lift time count; before that (a support, then lifting) nothing.
  // (The release comes at the detected lift-off, here at the unloading's start, 0.6 s; pressed
  // 2 cm down from there the foot tilted the robot until it left the ground at 0.92 s.)
  // The controller is the shipped one without the CoP bound on l̇: with the bound, the rate it
  // clips tilts the robot the other way and the pressed foot leaves the ground at once, which
  // is not the counting this test is about.
  std::ifstream shipped(mocca::sourceDir() / "controllers/default.yaml");
  std::string controller((std::istreambuf_iterator<char>(shipped)),
                         std::istreambuf_iterator<char>());
  const std::string on = "cop_bound: true";
  ASSERT_NE(controller.find(on), std::string::npos);
  controller.replace(controller.find(on), on.size(), "cop_bound: false");
  const fs::path description = writeScenario("flat_swing_controller", controller);
  const std::string text =
      "name: t\nrobot: " + (mocca::sourceDir() / "robots/humanoid.yaml").string() +
      "\nduration_s: 1.1\ncontroller:\n  type: wbc\n  description: " + description.string() +
      "\nsingle_leg:\n  support: left_foot\n  shift_start_s: 0.1\n"
      "  shift_duration_s: 0.5\n  unload_duration_s: 0.1\n"
      "  lift_height_m: -0.01\n  lift_duration_s: 0.2\n"
      "  swing_amplitude_m: 0.0\n";
  const auto spec = mocca::scenario::loadScenario(writeScenario("flat_swing", text));
  ASSERT_TRUE(spec.single_leg);
  EXPECT_NEAR(spec.single_leg->liftedTime(), 0.1 + 0.5 + 0.1 + 0.05 + 0.2, 1e-12);
  const fs::path out = mocca::test::tempDir() / "flat_swing";
  int ticks_seen = 0;
  const auto m = mocca::scenario::runScenario(
      spec, {.out_dir = out,
             .video = false,
             .progress = false,
             .plots = false,
             .on_tick = [&](double, const mocca::robot::RobotData&) { ++ticks_seen; }});
  EXPECT_EQ(ticks_seen, 1101);
  const int contact_ticks = m["swing_foot_contact_ticks"].get<int>();
  // Ticks from 0.95 to 1.1 s: 151 at most (counted from the release at 0.6 s: up to 501).
  EXPECT_GT(contact_ticks, 100);
  EXPECT_LE(contact_ticks, 151);
}

}  // namespace
namespace {

// One index space for feet: a controller that lists its contacts in the reverse order of the
// robot's feet must give the run the same metrics (up to the solver's rounding in another
// variable order). The old loop compared a foot's index with the swing contact's: with the
// reverse order it judged the lifted swing foot's slip (centimetres) and skipped the stance's.
TEST(Scenario, ControllerContactOrderDoesNotChangeTheMetrics) {
  const fs::path dir = mocca::test::tempDir();
  std::ifstream in(mocca::sourceDir() / "controllers/default.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string normal = "contacts: [left_foot, right_foot]";
  ASSERT_NE(text.find(normal), std::string::npos);
  text.replace(text.find(normal), normal.size(), "contacts: [right_foot, left_foot]");
  std::ofstream(dir / "reversed.yaml") << text;
  auto scenario = [&](const fs::path& controller) {
    // A 0.8 s shift: over 0.5 s the shift threw the arms to their limits (posture error 2.9 rad)
    // and the stance sole slipped by 3.4 mm (6.3 mm with default.yaml's posture at kp 100).
    return "name: t\nrobot: " + (mocca::sourceDir() / "robots/humanoid.yaml").string() +
           "\nduration_s: 2.3\ncontroller:\n  type: wbc\n  description: " + controller.string() +
           "\nsingle_leg:\n  support: left_foot\n  shift_start_s: 0.1\n"
           "  shift_duration_s: 0.8\n  unload_duration_s: 0.1\n"
           "  lift_height_m: 0.05\n  lift_duration_s: 0.2\n"
           "  swing_amplitude_m: 0.05\n  swing_frequency_hz: 1.0\n";
  };
  const auto a =
      runQuietly(mocca::scenario::loadScenario(writeScenario(
                     "order_normal", scenario(mocca::sourceDir() / "controllers/default.yaml"))),
                 dir / "normal");
  const auto b = runQuietly(mocca::scenario::loadScenario(
                                writeScenario("order_reversed", scenario(dir / "reversed.yaml"))),
                            dir / "reversed");
  expectCleanRun(a);
  expectCleanRun(b);
  EXPECT_EQ(a["swing_foot_contact_ticks"], b["swing_foot_contact_ticks"]);
  // The swing foot lifts 5 cm and swings ±5 cm: judged as slip it would show centimetres.
  EXPECT_LT(a["max_foot_slip_m"].get<double>(), 0.005);
  for (const char* key : {"max_foot_slip_m", "max_foot_rotation_rad", "max_swing_error_m",
                          "max_com_deviation_m", "max_friction_ratio", "max_torque_ratio"}) {
    EXPECT_NEAR(a[key].get<double>(), b[key].get<double>(), 1e-6) << key;
  }
}

}  // namespace
