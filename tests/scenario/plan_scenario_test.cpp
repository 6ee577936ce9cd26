// Scenarios with a plan: the `plan:` key (duration from the plan, the robot must be the plan's,
// the controller must be the whole-body one) and PlanMetrics on synthetic ticks (CoP margin,
// friction ratio, the unloading exemption, the push windows' CoP exemption and the sole rotation,
// fallback and non-foot contact counts, per-contact placement, verdicts).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/scenario/criteria.hpp"
#include "mocca/scenario/plan_metrics.hpp"
#include "mocca/scenario/scenario.hpp"
#include "support/temp.hpp"

namespace mocca::scenario {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  return test::writeYaml(name, text);
}

std::string scenario(const std::string& robot, const std::string& plan,
                     const std::string& extra = "") {
  return "name: t\nrobot: " + (mocca::sourceDir() / "robots" / robot).string() +
         "\nplan: " + (mocca::sourceDir() / "plans" / plan).string() + "\n" + extra +
         "controller:\n  type: wbc\n  description: " +
         (mocca::sourceDir() / "controllers/default.yaml").string() + "\n";
}

TEST(PlanScenario, ShippedScenariosLoadWithThePlansDuration) {
  const ScenarioSpec walk = loadScenario(mocca::sourceDir() / "scenarios/walk.yaml");
  ASSERT_TRUE(walk.plan_file.has_value());
  EXPECT_EQ(walk.plan_file->filename(), "walk-upright.yaml");
  EXPECT_DOUBLE_EQ(walk.duration_s, 30.0);
  EXPECT_EQ(walk.kind, ScenarioKind::kWalk);
  const ScenarioSpec stones = loadScenario(mocca::sourceDir() / "scenarios/stepping-stones.yaml");
  EXPECT_DOUBLE_EQ(stones.duration_s, 16.4);
  // duration_s given: it wins.
  const ScenarioSpec s =
      loadScenario(write("short", scenario("humanoid.yaml", "walk.yaml", "duration_s: 2.5\n")));
  EXPECT_DOUBLE_EQ(s.duration_s, 2.5);
}

// Every shipped scenario file (scenarios/ and scenarios/robustness/) loads: its robot, plan and
// controller files exist and every key is valid (walk-talos-replan.yaml once named a controller
// that had been removed). TALOS's scenarios need ../shared.
TEST(PlanScenario, EveryShippedScenarioLoads) {
  int loaded = 0;
  for (const char* dir : {"scenarios", "scenarios/robustness"}) {
    for (const auto& e : fs::directory_iterator(mocca::sourceDir() / dir)) {
      if (e.path().extension() != ".yaml") continue;
      if (!mocca::sharedDir() && e.path().filename().string().find("talos") != std::string::npos)
        continue;
      EXPECT_NO_THROW(loadScenario(e.path())) << e.path();
      ++loaded;
    }
  }
  EXPECT_GE(loaded, 20);
}

TEST(PlanScenario, APlanForAnotherRobotIsAnInputError) {
  try {
    loadScenario(write("talos", scenario("talos.yaml", "walk.yaml")));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "plan");
    EXPECT_NE(std::string(e.what()).find("humanoid.yaml"), std::string::npos) << e.what();
  }
}

TEST(PlanScenario, APlanNeedsTheWholeBodyController) {
  const std::string text =
      "name: t\nrobot: " + (mocca::sourceDir() / "robots/humanoid.yaml").string() +
      "\nplan: " + (mocca::sourceDir() / "plans/walk.yaml").string() +
      "\ncontroller:\n  type: joint_pd\n  gains:\n    - joints: \".*\"\n"
      "      kp: 100\n      kd: 4\n";
  EXPECT_THROW(loadScenario(write("pd", text)), InputError);
}

PlanTick stance(double fz, double cop_x, double ft) {
  PlanTick t;
  t.t_s = 1.0;
  t.slots.resize(1);
  auto& s = t.slots[0];
  s.state = motion::ContactPhaseState::kLoaded;
  s.half_extents = Eigen::Vector2d(0.1, 0.05);
  s.friction = 0.5;
  s.wrench_S << ft, 0.0, fz, 0.0, -cop_x * fz, 0.0;  // p_x = −τ_y / f_z
  return t;
}

TEST(PlanMetrics, CopMarginFrictionAndTheUnloadingExemption) {
  PlanMetrics m(700.0);
  m.observe(stance(700.0, 0.08, 140.0));  // margin 0.02 m; |f_t|/f_z/μ = 0.4
  EXPECT_NEAR(m.minCopMargin(), 0.02, 1e-12);
  EXPECT_NEAR(m.maxFrictionFraction(), 0.4, 1e-12);
  PlanTick unloading = stance(100.0, 0.099, 10.0);
  unloading.slots[0].state = motion::ContactPhaseState::kUnloading;
  m.observe(unloading);  // its CoP is exempt, its friction is not (0.2)
  EXPECT_NEAR(m.minCopMargin(), 0.02, 1e-12);
  m.observe(stance(10.0, 0.1, 9.0));  // below 3 % of m g: neither is judged
  EXPECT_NEAR(m.maxFrictionFraction(), 0.4, 1e-12);
  m.observe(stance(700.0, -0.097, 0.0));  // 3 mm from the heel
  EXPECT_NEAR(m.minCopMargin(), 0.003, 1e-12);
  PlanTick bad = stance(700.0, 0.0, 0.0);
  bad.controller_ok = false;
  bad.other_contacts = 2;
  bad.com_ref_m.x() = 0.04;
  m.observe(bad);
  EXPECT_EQ(m.fallbackTicks(), 1);
  EXPECT_EQ(m.nonFootContactTicks(), 1);
  EXPECT_NEAR(m.maxComError(), 0.04, 1e-12);

  std::vector<std::vector<motion::ContactOutcome>> outcomes(1);
  outcomes[0].resize(2);
  outcomes[0][0].reached = true;
  outcomes[0][1].reached = true;
  outcomes[0][1].position_error_m = 0.004;
  const nlohmann::json j = m.toJson(outcomes, {"left_foot"});
  const auto& c = j.at("criteria");
  EXPECT_EQ(c.at("all_contacts_reached").at("verdict"), "pass");
  EXPECT_EQ(c.at("max_placement_error_m").at("verdict"), "pass");
  EXPECT_EQ(c.at("min_stance_cop_margin_m").at("verdict"), "fail");  // 3 mm < 5 mm
  EXPECT_EQ(c.at("max_com_error_m").at("verdict"), "fail");          // 4 cm > 3 cm
  EXPECT_EQ(c.at("fallback_ticks").at("verdict"), "fail");
  EXPECT_EQ(c.at("non_foot_contact_ticks").at("verdict"), "fail");
  EXPECT_EQ(c.at("max_friction_ratio_fraction_of_mu").at("verdict"), "pass");
  EXPECT_FALSE(j.at("passed").get<bool>());
  EXPECT_EQ(j.at("contacts")[1].at("name"), "left_foot[1]");
  outcomes[0][1].reached = false;
  EXPECT_EQ(m.toJson(outcomes, {}).at("criteria").at("all_contacts_reached").at("verdict"), "fail");
}

PlanTick at(double t, PlanTick tick, motion::ContactPhaseState state,
            const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  tick.t_s = t;
  tick.slots[0].state = state;
  tick.slots[0].R_WS = R;
  return tick;
}

// The landing exemption (docs/scenario.md "Landing"): a landing sole's CoP is not judged for
// max_landing_s (0.15 s) from its touchdown, its friction is; the worst margin is reported.
TEST(PlanMetrics, LandingCopIsNotJudgedWithinItsBoundItsFrictionIs) {
  using S = motion::ContactPhaseState;
  PlanMetrics m(700.0);
  m.observe(at(1.0, stance(700.0, 0.08, 140.0), S::kLoaded));  // margin 0.02 m; friction 0.4
  m.observe(at(1.5, stance(0.0, 0.0, 0.0), S::kSwing));
  const PlanTick edge = stance(200.0, -0.1, 60.0);  // on the heel edge: margin 0; friction 0.6
  for (int k = 0; k <= 150; ++k) m.observe(at(2.0 + 1e-3 * k, edge, S::kLanding));
  EXPECT_NEAR(m.minCopMargin(), 0.02, 1e-12);
  EXPECT_NEAR(m.minLandingCopMargin(), 0.0, 1e-12);
  EXPECT_NEAR(m.maxFrictionFraction(), 0.6, 1e-12);
  EXPECT_NEAR(m.maxLandingDuration(), 0.15, 1e-9);
  // Settled (kLoaded): the same wrench is judged; the landing lasted its bound, no longer.
  m.observe(at(2.151, stance(200.0, -0.1, 0.0), S::kLoaded));
  EXPECT_NEAR(m.minCopMargin(), 0.0, 1e-12);
  const nlohmann::json c = m.toJson({}, {}).at("criteria");
  EXPECT_EQ(c.at("max_landing_duration_s").at("verdict"), "fail");  // 0.151 s > 0.15 s
  EXPECT_NEAR(c.at("max_landing_duration_s").at("value").get<double>(), 0.151, 1e-9);
}

// Past 0.15 s a landing that has not settled is judged again (and fails its duration).
TEST(PlanMetrics, TheLandingExemptionEndsAtItsBound) {
  using S = motion::ContactPhaseState;
  PlanMetrics m(700.0);
  const PlanTick edge = stance(200.0, -0.1, 0.0);
  for (int k = 0; k <= 150; ++k) m.observe(at(1.0 + 1e-3 * k, edge, S::kLanding));
  EXPECT_GT(m.minCopMargin(), 1e8);  // nothing judged yet
  m.observe(at(1.152, edge, S::kLanding));
  EXPECT_NEAR(m.minCopMargin(), 0.0, 1e-12);
  EXPECT_NEAR(m.maxLandingDuration(), 0.152, 1e-9);
  const nlohmann::json j = m.toJson({}, {});
  EXPECT_EQ(j.at("criteria").at("max_landing_duration_s").at("verdict"), "fail");
  EXPECT_EQ(j.at("criteria").at("min_stance_cop_margin_m").at("verdict"), "fail");
  EXPECT_NEAR(j.at("min_landing_cop_margin_m").get<double>(), 0.0, 1e-12);
}

// After the landing the sole must stay within 0.05 rad of its settled pose until it lifts off.
TEST(PlanMetrics, ASoleThatTurnsAfterItsLandingFails) {
  using S = motion::ContactPhaseState;
  const PlanTick flat = stance(700.0, 0.0, 0.0);
  auto run = [&](double angle) {
    PlanMetrics m(700.0);
    const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
    for (int k = 0; k < 50; ++k)
      m.observe(at(1.0 + 1e-3 * k, flat, S::kLanding, Eigen::Matrix3d::Identity()));
    m.observe(at(1.05, flat, S::kLoaded, R0));  // settled here, 0.3 rad from the touchdown pose
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix() * R0;
    m.observe(at(1.5, flat, S::kLoaded, R));
    m.observe(at(1.9, flat, S::kUnloading, R0));
    // Lifted: the swing's rotation is not the stance's.
    m.observe(at(2.0, stance(0.0, 0.0, 0.0), S::kLifted, Eigen::Matrix3d::Identity()));
    EXPECT_NEAR(m.maxSettledRotation(), angle, 1e-9);
    EXPECT_NEAR(m.maxLandingDuration(), 0.05, 1e-9);
    return m.toJson({}, {}).at("criteria").at("max_settled_sole_rotation_rad").at("verdict");
  };
  EXPECT_EQ(run(0.01), "pass");
  EXPECT_EQ(run(0.06), "fail");
}

TEST(PlanMetrics, TheFirstTenMillisecondsAreNotJudged) {
  PlanMetrics m(700.0);
  PlanTick t = stance(700.0, 0.1, 600.0);  // on the edge, sliding
  t.t_s = 0.005;
  m.observe(t);
  EXPECT_DOUBLE_EQ(m.maxFrictionFraction(), 0.0);
  t.t_s = 0.01;
  m.observe(t);
  EXPECT_GT(m.maxFrictionFraction(), 1.0);
  EXPECT_NEAR(m.minCopMargin(), 0.0, 1e-12);
}

TEST(PlanMetrics, AQuietRunPasses) {
  PlanMetrics m(700.0);
  for (int k = 0; k < 10; ++k) m.observe(stance(700.0, 0.01, 50.0));
  std::vector<std::vector<motion::ContactOutcome>> outcomes(1, {motion::ContactOutcome{}});
  outcomes[0][0].reached = true;
  EXPECT_TRUE(m.passed(outcomes));
  m.fail("stumble");
  EXPECT_FALSE(m.passed(outcomes));
}

// Two slots: the stance sole (slot 0, loaded, its CoP at cop_x) and the other foot (slot 1) in
// `other` (kSwing, or kLoaded once it has touched down).
PlanTick twoFeet(double t, double cop_x, motion::ContactPhaseState other) {
  PlanTick tick = stance(700.0, cop_x, 0.0);
  tick.t_s = t;
  tick.slots.resize(2);
  tick.slots[1] = tick.slots[0];
  tick.slots[1].state = other;
  tick.slots[1].wrench_S.setZero();
  return tick;
}

const std::vector<std::vector<motion::ContactOutcome>> kReached{
    {motion::ContactOutcome{.reached = true}}};

PlanCriteria pushAt(double start_s, double end_s) {
  PlanCriteria c;
  c.pushes = {{.start_s = start_s, .end_s = end_s}};
  return c;
}

TEST(PlanMetrics, APushExemptsTheCopMarginUntilTheFirstTouchdownAfterIt) {
  using S = motion::ContactPhaseState;
  PlanMetrics m(700.0, pushAt(1.0, 1.1));
  m.observe(twoFeet(0.9, 0.0, S::kSwing));      // centred: margin 0.05 m, judged
  m.observe(twoFeet(1.05, 0.0995, S::kSwing));  // 0.5 mm from the toe, during the push: exempt
  m.observe(twoFeet(1.2, 0.099, S::kSwing));    // after the push, before the touchdown: exempt
  m.observe(twoFeet(1.3, 0.0, S::kTouchingDown));
  EXPECT_TRUE(std::isnan(m.pushRecoveredAt(0)));
  EXPECT_NEAR(m.minCopMargin(), 0.05, 1e-12);  // the first tick's, centred (half-width 0.05)
  EXPECT_NEAR(m.minPushWindowCopMargin(), 0.0005, 1e-12);
  EXPECT_TRUE(m.passed(kReached));  // the margin violations lie in the push's window
  nlohmann::json j = m.toJson(kReached, {});
  EXPECT_NEAR(j.at("push_window_min_stance_cop_margin_m").get<double>(), 0.0005, 1e-12);
  EXPECT_DOUBLE_EQ(j.at("push_window_min_stance_cop_margin_t_s").get<double>(), 1.05);
  EXPECT_EQ(j.at("criteria").at("max_stance_sole_rotation_rad").at("verdict"), "pass");

  m.observe(twoFeet(1.31, 0.0, S::kLoaded));  // the touchdown: the robot has recovered
  EXPECT_DOUBLE_EQ(m.pushRecoveredAt(0), 1.31);
  m.observe(twoFeet(1.32, 0.098, S::kLoaded));  // 2 mm from the toe: judged, and fails
  EXPECT_NEAR(m.minCopMargin(), 0.002, 1e-12);
  EXPECT_NEAR(m.minPushWindowCopMargin(), 0.0005, 1e-12);
  j = m.toJson(kReached, {});
  EXPECT_EQ(j.at("criteria").at("min_stance_cop_margin_m").at("verdict"), "fail");
  EXPECT_FALSE(j.at("passed").get<bool>());
  EXPECT_DOUBLE_EQ(j.at("push_windows")[0].at("recovered_s").get<double>(), 1.31);
  EXPECT_EQ(j.at("push_windows")[0].at("recovered_by"), "touchdown");
}

TEST(PlanMetrics, APushWindowWithoutATouchdownEndsOneSecondAfterThePush) {
  using S = motion::ContactPhaseState;
  PlanMetrics m(700.0, pushAt(1.0, 1.1));
  m.observe(twoFeet(0.9, 0.0, S::kSwing));
  m.observe(twoFeet(2.09, 0.0999, S::kSwing));  // exempt: 0.99 s after the push's end
  EXPECT_TRUE(m.passed(kReached));
  m.observe(twoFeet(2.1, 0.099, S::kSwing));  // 1 s after: judged
  EXPECT_DOUBLE_EQ(m.pushRecoveredAt(0), 2.1);
  EXPECT_NEAR(m.minCopMargin(), 0.001, 1e-12);
  const nlohmann::json j = m.toJson(kReached, {});
  EXPECT_EQ(j.at("criteria").at("min_stance_cop_margin_m").at("verdict"), "fail");
  EXPECT_EQ(j.at("push_windows")[0].at("recovered_by"), "timeout");
}

TEST(PlanMetrics, AStanceSoleThatTurnsUnderAPushFailsTheRotation) {
  using S = motion::ContactPhaseState;
  PlanMetrics m(700.0, pushAt(1.0, 1.1));
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  PlanTick t = twoFeet(0.9, 0.0, S::kSwing);
  t.slots[0].R_WS = R0;  // its touchdown pose (here its first judged tick): a 0.3 rad stone
  m.observe(t);
  t = twoFeet(1.05, 0.1, S::kSwing);  // on its edge (exempt), and turning about it by 0.06 rad
  t.slots[0].R_WS = R0 * Eigen::AngleAxisd(0.06, Eigen::Vector3d::UnitX()).toRotationMatrix();
  m.observe(t);
  EXPECT_NEAR(m.maxSoleRotation(), 0.06, 1e-9);
  const nlohmann::json j = m.toJson(kReached, {});
  const auto& c = j.at("criteria");
  EXPECT_EQ(c.at("min_stance_cop_margin_m").at("verdict"), "pass");
  EXPECT_EQ(c.at("max_stance_sole_rotation_rad").at("verdict"), "fail");
  EXPECT_NEAR(c.at("max_stance_sole_rotation_rad").at("value").get<double>(), 0.06, 1e-9);
  EXPECT_FALSE(j.at("passed").get<bool>());
  // A sole that lands turned is judged from the pose it landed at.
  PlanMetrics n(700.0, pushAt(1.0, 1.1));
  t = twoFeet(0.9, 0.0, S::kSwing);
  n.observe(t);
  t.slots[0].state = S::kSwing;  // lifts off, lands turned by 0.2 rad
  n.observe(t);
  t.slots[0].state = S::kLoaded;
  t.slots[0].R_WS = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  n.observe(t);
  EXPECT_NEAR(n.maxSoleRotation(), 0.0, 1e-7);
}

TEST(PlanMetrics, WithoutPushesTheRotationIsNoCriterion) {
  PlanMetrics m(700.0);
  PlanTick t = stance(700.0, 0.0, 0.0);
  m.observe(t);
  t.slots[0].R_WS = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  m.observe(t);
  const nlohmann::json j = m.toJson(kReached, {});
  EXPECT_FALSE(j.at("criteria").contains("max_stance_sole_rotation_rad"));
  EXPECT_NEAR(j.at("max_stance_sole_rotation_rad").get<double>(), 0.1, 1e-9);
  EXPECT_TRUE(j.at("push_windows").empty());
}

}  // namespace
}  // namespace mocca::scenario
