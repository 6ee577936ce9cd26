// Scenario perturbations (docs/scenario.md "Perturbations"): each reaches the simulation or the
// controller (the controller model's mass, the stone's box top in the compiled world, the
// simulated robot's initial CoM, base pitch and soles, the push's impulse against an independent
// capture-point bound), and bad keys and values are input errors naming file, field and value.

#include "mocca/scenario/perturbations.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/scenario/capture_point.hpp"
#include "mocca/scenario/scenario.hpp"
#include "mocca/sim/world.hpp"
#include "support/temp.hpp"

namespace mocca::scenario {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  return test::writeYaml(name, text);
}

// A scenario following `plan` on the humanoid, with `extra` appended (e.g. a perturbations block).
std::string scenario(const std::string& plan, const std::string& extra) {
  return "name: t\nrobot: " + (mocca::sourceDir() / "robots/humanoid.yaml").string() +
         "\nplan: " + (mocca::sourceDir() / "plans" / plan).string() +
         "\ncontroller:\n  type: wbc\n  description: " +
         (mocca::sourceDir() / "controllers/default.yaml").string() + "\n" + extra;
}

void expectError(const std::string& name, const std::string& text, const std::string& field,
                 const std::string& in_message) {
  const fs::path f = write(name, text);
  try {
    loadScenario(f);
    ADD_FAILURE() << name << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), fs::absolute(f).lexically_normal().string()) << name;
    EXPECT_EQ(e.field(), field) << name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(in_message), std::string::npos)
        << name << ": " << e.what();
  }
}

TEST(Perturbations, ShippedRobustnessScenariosLoadAndPerturbSomething) {
  int n = 0;
  for (const auto& f : fs::directory_iterator(mocca::sourceDir() / "scenarios/robustness")) {
    const ScenarioSpec s = loadScenario(f.path());
    EXPECT_TRUE(s.perturbations.any()) << f.path();
    EXPECT_TRUE(s.plan_file.has_value()) << f.path();
    ++n;
  }
  EXPECT_GE(n, 20);
}

TEST(Perturbations, BadKeysAndValuesAreInputErrors) {
  expectError("unknown",
              scenario("walk-upright.yaml", "perturbations: {controller_mas_scale: 0.9}\n"),
              "perturbations.controller_mas_scale", "unknown key");
  expectError("scale0",
              scenario("walk-upright.yaml", "perturbations: {controller_mass_scale: 0}\n"),
              "perturbations.controller_mass_scale", "got 0");
  expectError(
      "body",
      scenario("walk-upright.yaml", "perturbations: {controller_body_mass_scale: {torso: -1}}\n"),
      "perturbations.controller_body_mass_scale.torso", "got -1");
  expectError("initial",
              scenario("walk-upright.yaml", "perturbations: {initial: {com: [0, 0, 0]}}\n"),
              "perturbations.initial.com", "unknown key");
  expectError(
      "com", scenario("walk-upright.yaml", "perturbations: {initial: {com_offset_m: [0.01, 0]}}\n"),
      "perturbations.initial.com_offset_m", "");
  expectError("both",
              scenario("walk-upright.yaml",
                       "perturbations: {stones: [{stone: 0, contact: {effector: left_foot, "
                       "index: 1}, height_m: 0.02}]}\n"),
              "perturbations.stones[0]", "exactly one");
  expectError("nothing", scenario("walk-upright.yaml", "perturbations: {stones: [{stone: 0}]}\n"),
              "perturbations.stones[0]", "non-zero");
  expectError("axis",
              scenario("walk-upright.yaml",
                       "perturbations: {stones: [{stone: 0, tilt_rad: 0.1, "
                       "tilt_axis: [0, 0, 1]}]}\n"),
              "perturbations.stones[0].tilt_axis", "horizontal");
  expectError("vertical",
              scenario("walk-upright.yaml",
                       "perturbations: {pushes: [{body: base, direction: [0, 0, 1], "
                       "start_s: 1, duration_s: 0.1, capture_bound_fraction: 0.3}]}\n"),
              "perturbations.pushes[0].direction", "horizontal");
  expectError("fraction",
              scenario("walk-upright.yaml",
                       "perturbations: {pushes: [{body: base, direction: [1, 0, 0], "
                       "start_s: 1, duration_s: 0.1, capture_bound_fraction: 3}]}\n"),
              "perturbations.pushes[0].capture_bound_fraction", "(0, 2]");
  expectError("pushkey",
              scenario("walk-upright.yaml",
                       "perturbations: {pushes: [{body: base, direction: [1, 0, 0], "
                       "start_s: 1, duration_s: 0.1, peak_n: 3}]}\n"),
              "perturbations.pushes[0].peak_n", "unknown key");
}

// The Monte-Carlo sweep's keys (docs/scenario.md "Monte-Carlo robustness").
TEST(Perturbations, GroundFrictionAndSoleWrenchNoise) {
  const ScenarioSpec spec = loadScenario(
      write("noise", scenario("walk-upright.yaml",
                              "perturbations: {ground_friction: 0.7, sole_wrench_noise: "
                              "{force_n: 5, torque_nm: 0.5, seed: 12345678901}}\n")));
  const Perturbations& p = spec.perturbations;
  ASSERT_TRUE(p.ground_friction.has_value());
  EXPECT_EQ(*p.ground_friction, 0.7);
  EXPECT_EQ(p.sole_wrench_noise.force_n, 5.0);
  EXPECT_EQ(p.sole_wrench_noise.torque_nm, 0.5);
  EXPECT_EQ(p.sole_wrench_noise.seed, 12345678901u);
  EXPECT_TRUE(p.any());
  expectError("friction0", scenario("walk-upright.yaml", "perturbations: {ground_friction: 0}\n"),
              "perturbations.ground_friction", "");
  expectError("noiseneg",
              scenario("walk-upright.yaml", "perturbations: {sole_wrench_noise: {force_n: -1}}\n"),
              "perturbations.sole_wrench_noise.force_n", "");
  expectError("noiseseed",
              scenario("walk-upright.yaml", "perturbations: {sole_wrench_noise: {seed: 1.5}}\n"),
              "perturbations.sole_wrench_noise.seed", "integer");
  expectError("noisekey",
              scenario("walk-upright.yaml", "perturbations: {sole_wrench_noise: {sigma: 1}}\n"),
              "perturbations.sole_wrench_noise.sigma", "unknown key");
}

TEST(Perturbations, TargetsThatDoNotExistAreInputErrorsOfTheRun) {
  const auto check = [](const std::string& name, const std::string& block, const std::string& field,
                        const std::string& in_message) {
    const ScenarioSpec s = loadScenario(write(name, scenario("stepping-stones-slow.yaml", block)));
    try {
      (void)simulatedWorld(s);
      ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), s.file.string());
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find(in_message), std::string::npos) << e.what();
    }
  };
  check("range", "perturbations: {stones: [{stone: 8, height_m: 0.02}]}\n",
        "perturbations.stones[0].stone", "has 8 stones");
  check("effector",
        "perturbations: {stones: [{contact: {effector: left_hand, index: 1}, "
        "height_m: 0.02}]}\n",
        "perturbations.stones[0].contact.effector", "left_hand");
  check("index",
        "perturbations: {stones: [{contact: {effector: left_foot, index: 5}, "
        "height_m: 0.02}]}\n",
        "perturbations.stones[0].contact.index", "has 5 contacts");
  check("lowered",
        "perturbations: {stones: [{contact: {effector: left_foot, index: 0}, "
        "height_m: -0.02}]}\n",
        "perturbations.stones[0].height_m", "only be raised");
  const ScenarioSpec torso = loadScenario(write(
      "torso",
      scenario("walk-upright.yaml", "perturbations: {controller_body_mass_scale: {tors: 2}}\n")));
  const robot::RobotModel truth = robot::RobotModel::fromYaml(torso.robot_file);
  EXPECT_THROW((void)controllerModel(torso, truth), InputError);
}

// The top face's centre of stone geom k of a compiled world.
Eigen::Vector3d stoneTop(const sim::World& w, int k) {
  const mjModel* m = w.mj();
  const int g = mj_name2id(m, mjOBJ_GEOM, ("mocca_stone_" + std::to_string(k)).c_str());
  EXPECT_GE(g, 0);
  const mjData* d = w.mjData_();
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * g);
  return Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g) +
         R.col(2) * m->geom_size[3 * g + 2];
}

Eigen::Matrix3d stoneRotation(const sim::World& w, int k) {
  const int g = mj_name2id(w.mj(), mjOBJ_GEOM, ("mocca_stone_" + std::to_string(k)).c_str());
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(w.mjData_()->geom_xmat +
                                                                        9 * g);
}

TEST(Perturbations, TheStoneInTheSimulatedWorldIsRaisedAndTilted) {
  const ScenarioSpec nominal = loadScenario(write("ss", scenario("stepping-stones-slow.yaml", "")));
  // right_foot's contact 2 (0.9, −0.12, 0.18), rolled 20°: 2 cm up and 5° steeper.
  const ScenarioSpec perturbed = loadScenario(write(
      "ss-up", scenario("stepping-stones-slow.yaml",
                        "perturbations: {stones: [{contact: {effector: right_foot, index: 2}, "
                        "height_m: 0.02, tilt_rad: 0.0873}]}\n")));
  const sim::WorldSpec a = simulatedWorld(nominal), b = simulatedWorld(perturbed);
  ASSERT_EQ(a.stones.size(), 8u);
  ASSERT_EQ(b.stones.size(), 8u);
  const robot::RobotModel robot = robot::RobotModel::fromYaml(nominal.robot_file);
  const sim::World wa(robot, a), wb(robot, b);
  int moved = -1;
  for (int k = 0; k < 8; ++k) {
    const double dz = stoneTop(wb, k).z() - stoneTop(wa, k).z();
    if (std::abs(dz) > 1e-9) {
      EXPECT_EQ(moved, -1) << "a second stone moved";
      moved = k;
      EXPECT_NEAR(dz, 0.02, 1e-9);
      EXPECT_LT((stoneTop(wb, k).head<2>() - stoneTop(wa, k).head<2>()).norm(), 1e-9);
    }
  }
  ASSERT_GE(moved, 0);
  // The planned contact sits on that stone; its normal tilts 5° further from vertical.
  EXPECT_NEAR(stoneTop(wa, moved).x(), 0.9, 0.05);
  const double tilt_a = std::acos(stoneRotation(wa, moved)(2, 2));
  const double tilt_b = std::acos(stoneRotation(wb, moved)(2, 2));
  EXPECT_NEAR(tilt_b - tilt_a, 0.0873, 1e-6);
  // The deeper box still reaches below the ground.
  const int g = mj_name2id(wb.mj(), mjOBJ_GEOM, ("mocca_stone_" + std::to_string(moved)).c_str());
  EXPECT_LT(wb.mjData_()->geom_xpos[3 * g + 2] - wb.mj()->geom_size[3 * g + 2], 0.0);
}

TEST(Perturbations, TheSurfaceMotionCarriesAFootholdOntoTheSimulatedFace) {
  // A stone rolled 0.2 rad, then tilted 0.1 rad about x and raised 2 cm.
  sim::StoneSpec stone;
  stone.top_center = Eigen::Vector3d(1.0, 0.5, 0.2);
  stone.half_extents = Eigen::Vector3d(0.14, 0.09, 0.2);
  stone.rpy = Eigen::Vector3d(0.2, 0.0, 0.0);
  Perturbations p;
  p.file = "f.yaml";
  StonePerturbation sp;
  sp.stone = 0;
  sp.height_m = 0.02;
  sp.tilt_rad = 0.1;
  sp.field = "s";
  p.stones.push_back(sp);
  std::vector<SurfaceMotion> motions;
  const auto out = perturbStones(p, {stone}, nullptr, 0.0, &motions);
  ASSERT_EQ(motions.size(), 1u);
  const Eigen::Matrix3d R0 = sim::rotationFromRpy(stone.rpy);
  const Eigen::Matrix3d R1 = sim::rotationFromRpy(out[0].rpy);
  EXPECT_NEAR(Eigen::AngleAxisd(R1 * R0.transpose()).angle(), 0.1, 1e-12);
  EXPECT_NEAR(std::acos(R1(2, 2)), 0.3, 1e-12);  // steeper about its own axis
  // A foothold off the centre of the nominal face: carried, and moved onto the simulated face.
  contact::ContactSurface c;
  c.p_WC = stone.top_center + R0 * Eigen::Vector3d(0.05, -0.03, 0.0);
  c.R_WC = R0;
  EXPECT_TRUE(motions[0].carries(c));
  const Eigen::Vector3d moved = motions[0].X * c.p_WC;
  const Eigen::Vector3d local = R1.transpose() * (moved - out[0].top_center);
  EXPECT_NEAR(local.z(), 0.0, 1e-12);
  EXPECT_NEAR(local.x(), 0.05, 1e-12);
  EXPECT_NEAR(local.y(), -0.03, 1e-12);
  EXPECT_LT((motions[0].X.linear() * c.R_WC - R1).norm(), 1e-12);
  // Not carried: a foothold above the face, one outside it, one tilted against it.
  contact::ContactSurface above = c, outside = c, tilted = c;
  above.p_WC += R0.col(2) * 0.01;
  outside.p_WC = stone.top_center + R0 * Eigen::Vector3d(0.2, 0.0, 0.0);
  tilted.R_WC = Eigen::Matrix3d::Identity();
  EXPECT_FALSE(motions[0].carries(above));
  EXPECT_FALSE(motions[0].carries(outside));
  EXPECT_FALSE(motions[0].carries(tilted));
  // Once per stone.
  p.stones.push_back(p.stones[0]);
  EXPECT_THROW((void)perturbStones(p, {stone}, nullptr, 0.0), InputError);
}

TEST(Perturbations, AGroundContactGetsARaisedTile) {
  const ScenarioSpec s = loadScenario(
      write("tile", scenario("walk-upright.yaml",
                             "perturbations: {stones: [{contact: {effector: right_foot, index: 2}, "
                             "height_m: 0.02}]}\n")));
  const sim::WorldSpec w = simulatedWorld(s);
  ASSERT_EQ(w.stones.size(), 1u);
  // The plan is moved onto the robot's nominal stance: right_foot's contact 2 is near (0.75, −0.1).
  // (The plan moved onto the measured soles, which the nominal posture puts within 1 µm of z = 0.)
  EXPECT_NEAR(w.stones[0].top_center.z(), 0.02, 1e-6);
  EXPECT_NEAR(w.stones[0].top_center.x(), 0.75, 0.05);
  EXPECT_NEAR(w.stones[0].half_extents.x(), 0.11 + 0.03, 1e-12);
  ASSERT_TRUE(w.stones[0].friction.has_value());
  EXPECT_EQ(*w.stones[0].friction, 0.7);
}

TEST(Perturbations, TheControllersModelHasTheScaledMassTheWorldTheTrueOne) {
  const ScenarioSpec s =
      loadScenario(write("m95", scenario("walk-upright.yaml",
                                         "perturbations: {controller_mass_scale: 0.95}\n"
                                         "duration_s: 0.01\n")));
  const robot::RobotModel truth = robot::RobotModel::fromYaml(s.robot_file);
  const auto c = controllerModel(s, truth);
  ASSERT_NE(c, nullptr);
  EXPECT_NEAR(c->totalMass(), 0.95 * truth.totalMass(), 1e-9);
  // In a run: the controller's model (the one its stack was built on) and the simulated robot's.
  const RunResult r =
      run(s, {.out_dir = test::tempDir() / "m95", .progress = false, .plots = false});
  const auto& p = r.json.at("perturbations");
  EXPECT_NEAR(p.at("controller_mass_kg").get<double>(),
              0.95 * p.at("simulated_mass_kg").get<double>(), 1e-9);
  EXPECT_NEAR(p.at("simulated_mass_kg").get<double>(), truth.totalMass(), 1e-12);
  // Unperturbed: no controller model of its own.
  const ScenarioSpec plain = loadScenario(write("plain", scenario("walk-upright.yaml", "")));
  EXPECT_EQ(controllerModel(plain, truth), nullptr);
}

TEST(Perturbations, TheSimulatedRobotStartsWithItsComOffAndItsBasePitched) {
  const robot::RobotModel model =
      robot::RobotModel::fromYaml(mocca::sourceDir() / "robots/humanoid.yaml");
  robot::RobotData nominal(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
  nominal.update(model.nominalConfiguration(), zero);
  const ScenarioSpec s = loadScenario(
      write("init",
            scenario("walk-upright.yaml",
                     "duration_s: 0.003\nperturbations: {initial: {com_offset_m: [0.01, 0.0, 0.0], "
                     "base_pitch_rad: 0.05}}\n")));
  robot::RobotData first(model);
  bool seen = false;
  (void)run(s, {.out_dir = test::tempDir() / "init",
                .progress = false,
                .plots = false,
                .on_tick = [&](double t, const robot::RobotData& d) {
                  if (seen || t > 1e-9) return;
                  first.update(d.q(), d.v());
                  seen = true;
                }});
  ASSERT_TRUE(seen);
  EXPECT_LT((first.com() - nominal.com() - Eigen::Vector3d(0.01, 0.0, 0.0)).norm(), 1e-6);
  const Eigen::Matrix3d dR =
      first.rotation(model.baseFrame()) * nominal.rotation(model.baseFrame()).transpose();
  const Eigen::AngleAxisd aa(dR);
  EXPECT_NEAR(aa.angle(), 0.05, 1e-9);
  EXPECT_NEAR(std::abs(aa.axis().y()), 1.0, 1e-9);
  EXPECT_GT(aa.axis().y() * dR(0, 2), 0.0);  // rotation about +y: x tips down (nose down)
  for (int f : model.feet()) {
    EXPECT_LT((first.position(f) - nominal.position(f)).norm(), 1e-9);
    EXPECT_LT((first.rotation(f) - nominal.rotation(f)).norm(), 1e-9);
  }
  EXPECT_EQ(first.v().norm(), 0.0);
}

TEST(Perturbations, APushIsSizedByTheCapturePointBoundAtItsStart) {
  const double start = 0.5;
  const ScenarioSpec s = loadScenario(
      write("push",
            scenario("walk-upright.yaml",
                     "duration_s: 0.7\nperturbations: {pushes: [{body: base, direction: [0, 1, 0], "
                     "shape: half_sine, start_s: 0.5, duration_s: 0.1, "
                     "capture_bound_fraction: 0.3}]}\n")));
  const robot::RobotModel model = robot::RobotModel::fromYaml(s.robot_file);
  robot::RobotData at_start(model);
  bool seen = false;
  const RunResult r = run(s, {.out_dir = test::tempDir() / "push",
                              .progress = false,
                              .plots = false,
                              .on_tick = [&](double t, const robot::RobotData& d) {
                                // The tick before the push's first step.
                                if (seen || t + 1e-3 < start - 1e-9) return;
                                at_start.update(d.q(), d.v());
                                seen = true;
                              }});
  ASSERT_TRUE(seen);
  const auto& p = r.json.at("perturbations").at("pushes").at(0);
  // Both feet carry the robot at 0.5 s (double support until 2 s).
  EXPECT_EQ(p.at("loaded_soles").size(), 2u);
  const double bound = capturePointBound(model, at_start, std::atan2(1.0, 0.0), model.feet());
  EXPECT_GT(bound, 1.0);
  EXPECT_NEAR(p.at("capture_bound_ns").get<double>(), bound, 1e-9 * bound);
  EXPECT_NEAR(p.at("impulse_ns").get<double>(), 0.3 * bound, 1e-9 * bound);
  // What the world applied (a half sine sampled at 1 ms) is that impulse to 1 %.
  EXPECT_NEAR(r.json.at("applied_impulse_ns").get<double>(), 0.3 * bound, 0.01 * 0.3 * bound);
}

}  // namespace
}  // namespace mocca::scenario
