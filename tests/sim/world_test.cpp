// The simulated world: contact sensing (sign, frame, current state), the Newton–Euler identity of
// the robot's centroidal dynamics from sensed wrenches, pushes (impulse and point correction),
// moving platforms following their profiles, stepping-stone placement and determinism; the
// integrator setting; a controller model copied from the world's equals the robot's own compile.

#include <gtest/gtest.h>

#include "support/temp.hpp"

#include <fstream>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/sim/world.hpp"
#include "sim/stand_controller.hpp"
#include "support/robots.hpp"

namespace {

using mocca::robot::RobotData;
using mocca::robot::RobotModel;
using mocca::test::StandController;
using mocca::sim::World;
using mocca::sim::WorldSpec;

using mocca::test::humanoid;

TEST(World, StandingRobotFeelsItsWeightUnderTheSoles) {
  const auto& model = humanoid();
  World world(model, WorldSpec{});
  StandController ctrl(model);
  for (int k = 0; k < 1000; ++k) world.step(ctrl(world.q(), world.v()));
  // After 1 s of standing still the soles carry the weight: Σ f_z = m g within 1 % (residual
  // sway), each sole pushed up (+z in its frame), CoP inside the sole, no other contact.
  double fz = 0.0;
  for (int i = 0; i < 2; ++i) {
    const auto& foot = world.foot(i);
    EXPECT_GE(foot.contacts, 3);
    EXPECT_GT(foot.wrench[2], 0.2 * model.totalMass() * 9.81);
    const Eigen::Vector2d cop = foot.cop();
    EXPECT_LT(std::abs(cop.x()), 0.11);
    EXPECT_LT(std::abs(cop.y()), 0.06);
    fz += (foot.R_WS * foot.wrench.head<3>()).z();
  }
  EXPECT_NEAR(fz, model.totalMass() * 9.81, 0.01 * model.totalMass() * 9.81);
  EXPECT_EQ(world.otherContacts(), 0);
}

TEST(World, NewtonEulerHoldsForSensedWrenchesAndPushes) {
  // ḣ_G = A_G v̇ + Ȧ_G v must equal [m g + Σ f + F; Σ (p − r) × f + τ + (p_F − r) × F] over every
  // physics step: the world's sensing (sign, sole frame, the step's own contact forces), the
  // push's point correction and the model's centroidal quantities all enter. The sensed forces
  // and qacc come from the step's one constraint solve at the state it started from, so the
  // identity is exact up to round-off there: 1e-6 of m g.
  const auto& model = humanoid();
  WorldSpec spec;
  mocca::sim::PushSpec push;
  push.body = "torso";
  push.point_B = Eigen::Vector3d(0.05, 0.1, 0.2);  // away from the torso's CoM
  push.direction = Eigen::Vector3d(1, 1, 0);
  push.peak_n = 150;
  push.start_s = 0.2;
  push.duration_s = 0.1;
  spec.pushes.push_back(push);
  World world(model, spec);
  StandController ctrl(model);
  RobotData data(model);
  const double mg = model.totalMass() * 9.81;
  double max_err = 0.0;
  int pushed = 0;
  const int torso = mj_name2id(world.mj(), mjOBJ_BODY, "torso");
  for (int k = 0; k < 500; ++k) {
    // The state the step starts from: configuration, soles and the torso's pose.
    const Eigen::VectorXd q = world.q(), v = world.v();
    const mocca::sim::FootContact start[2] = {world.foot(0), world.foot(1)};
    const Eigen::Vector3d torso_p =
        Eigen::Map<const Eigen::Vector3d>(world.mjData_()->xpos + 3 * torso);
    const Eigen::Matrix3d torso_R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
        world.mjData_()->xmat + 9 * torso);
    world.step(ctrl(q, v));
    data.update(q, v);
    const Eigen::VectorXd vdot =
        Eigen::Map<const Eigen::VectorXd>(world.mjData_()->qacc, model.nv());
    const Eigen::Matrix<double, 6, 1> hdot =
        data.centroidalMomentumMatrix() * vdot + data.centroidalDrift();
    Eigen::Matrix<double, 6, 1> ext = Eigen::Matrix<double, 6, 1>::Zero();
    ext.head<3>() = model.totalMass() * model.gravity();
    for (int i = 0; i < 2; ++i) {
      const auto& wrench = world.foot(i).wrench;
      const Eigen::Vector3d f = start[i].R_WS * wrench.head<3>();
      const Eigen::Vector3d t = start[i].R_WS * wrench.tail<3>();
      ext.head<3>() += f;
      ext.tail<3>() += (start[i].p_WS - data.com()).cross(f) + t;
    }
    if (world.pushForce().norm() > 0) {
      ++pushed;
      const Eigen::Vector3d p = torso_p + torso_R * push.point_B;
      ext.head<3>() += world.pushForce();
      ext.tail<3>() += (p - data.com()).cross(world.pushForce());
    }
    max_err = std::max(max_err, (hdot - ext).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(pushed, 100);
  EXPECT_LT(max_err, 1e-6 * mg);
  EXPECT_NEAR(world.appliedImpulse(), 15.0, 1e-9);
}

TEST(World, ContactWrenchSignDoesNotDependOnGeomOrder) {
  // A 10 kg box resting on a ground box, once with the ground declared first (geom1 = ground)
  // and once after (geom1 = the box): the sensed wrench on the box is +m g along z both times.
  for (const bool plane_first : {true, false}) {
    // World geoms are numbered before all others, so the ground sits in a static body: declared
    // after the box it gets the larger geom id and MuJoCo lists the box first.
    const std::string ground = "<geom type='box' size='1 1 0.1' pos='0 0 -0.1'/>";
    const std::string plane = plane_first ? ground : "<body name='ground'>" + ground + "</body>";
    const std::string box =
        "<body name='box' pos='0 0 0.1'><freejoint/><geom type='box' size='0.1 0.1 0.1' "
        "mass='10'/></body>";
    const std::string xml =
        "<mujoco><worldbody>" + (plane_first ? plane + box : box + plane) + "</worldbody></mujoco>";
    const auto path = mocca::test::tempDir() / "sign_test.xml";
    std::ofstream(path) << xml;
    auto m = mocca::robot::loadMjModel(path);
    mjData* d = mj_makeData(m.get());
    for (int k = 0; k < 500; ++k) mj_step(m.get(), d);
    mj_forward(m.get(), d);
    const int body = mj_name2id(m.get(), mjOBJ_BODY, "box");
    ASSERT_GT(d->ncon, 0);
    ASSERT_EQ(m->geom_bodyid[d->contact[0].geom1] == body, !plane_first)
        << "geom1 body " << m->geom_bodyid[d->contact[0].geom1] << " geom2 body "
        << m->geom_bodyid[d->contact[0].geom2];
    Eigen::Matrix<double, 6, 1> w;
    const Eigen::Vector3d p(0, 0, 0);
    const int robot_nbody = 2;  // body 1 (the box) is the "robot"; bodies 0 and 2 the environment
    const int n = mocca::sim::contactWrench(m.get(), d, body, robot_nbody, p,
                                            Eigen::Matrix3d::Identity(), &w);
    EXPECT_EQ(n, 4);
    EXPECT_NEAR(w[2], 10 * 9.81, 1e-3) << "plane first: " << plane_first;
    EXPECT_NEAR(w.head<2>().norm(), 0.0, 1e-3);
    EXPECT_NEAR(w.tail<3>().norm(), 0.0, 1e-3);  // centred on the box's footprint
    mj_deleteData(d);
  }
}

TEST(World, PushImpulses) {
  mocca::sim::PushSpec p;
  p.peak_n = 200;
  p.duration_s = 0.1;
  EXPECT_DOUBLE_EQ(p.impulse(), 20.0);
  p.shape = mocca::sim::PushSpec::Shape::kHalfSine;
  EXPECT_NEAR(p.impulse(), 200 * 0.1 * 2 / M_PI, 1e-12);
  // The applied half-sine, sampled at 1 ms, integrates to the closed form within O(dt²).
  double sum = 0.0;
  for (int k = 0; k < 2000; ++k) sum += p.magnitude(k * 1e-3 + 0.5e-3) * 1e-3;
  EXPECT_NEAR(sum, p.impulse(), 1e-3);
}

TEST(World, PlatformsFollowTheirProfiles) {
  const auto& model = humanoid();
  for (const auto kind :
       {mocca::sim::PlatformSpec::Kind::kRolling, mocca::sim::PlatformSpec::Kind::kTilting}) {
    WorldSpec spec;
    spec.ground_height = -0.3;
    mocca::sim::PlatformSpec platform;
    platform.kind = kind;
    const bool rolling = kind == mocca::sim::PlatformSpec::Kind::kRolling;
    platform.axis = rolling ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 1, 0);
    platform.profile.amplitude = rolling ? 0.1 : 5.0 * M_PI / 180.0;
    platform.profile.frequency_hz = 0.5;
    platform.profile.ramp_s = 0.5;
    spec.platform = platform;
    World world(model, spec);
    StandController ctrl(model);
    double max_err = 0.0;
    for (int k = 0; k < 2000; ++k) {
      world.step(ctrl(world.q(), world.v()));
      max_err = std::max(
          max_err, std::abs(world.platformPosition() - platform.profile.evaluate(world.time())[0]));
    }
    // The drive's stiffness (40 Hz with the robot's load) keeps tracking errors below 2 % of
    // the amplitude (1 mm for 0.1 m).
    EXPECT_LT(max_err, 0.02 * platform.profile.amplitude) << (rolling ? "rolling" : "tilting");
  }
}

// The board's contacts carry the board's own parameters, whatever the robot's geoms say (TALOS's
// have solref 0.001, which MuJoCo would otherwise average with the board's): the 3 ms time
// constant that keeps a loaded sole's creep on it small, and the world's friction
// (docs/scenario.md "The platforms").
void expectBoardContactParameters(const RobotModel& model) {
  WorldSpec spec;
  spec.ground_height = -0.3;
  spec.friction = 0.9;
  spec.platform = mocca::sim::PlatformSpec{};
  spec.platform->profile.amplitude = 0.05;
  World world(model, spec);
  StandController ctrl(model);
  for (int k = 0; k < 50; ++k) world.step(ctrl(world.q(), world.v()));
  const int board = mj_name2id(world.mj(), mjOBJ_GEOM, "mocca_platform_board");
  ASSERT_GE(board, 0);
  int on_board = 0;
  const mjData* d = world.mjData_();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom1 != board && c.geom2 != board) continue;
    ++on_board;
    EXPECT_DOUBLE_EQ(c.solref[0], 0.003);
    EXPECT_DOUBLE_EQ(c.solref[1], 1.0);
    EXPECT_DOUBLE_EQ(c.friction[0], 0.9);
  }
  EXPECT_GE(on_board, 4);  // both soles stand on it
}

TEST(World, PlatformBoardContactsHaveTheBoardsParameters) {
  expectBoardContactParameters(humanoid());
  if (mocca::sharedDir()) {
    expectBoardContactParameters(RobotModel::fromYaml(mocca::test::robotYaml("talos")));
  }
}

TEST(World, MotionProfileDerivativesMatchFiniteDifferences) {
  mocca::sim::MotionProfile p{0.1, 0.5, 0.2, 1.0};
  for (double t : {0.3, 0.7, 1.1, 2.5}) {
    const double h = 1e-5;
    const auto x = p.evaluate(t), xp = p.evaluate(t + h), xm = p.evaluate(t - h);
    EXPECT_NEAR(x[1], (xp[0] - xm[0]) / (2 * h), 1e-7);
    EXPECT_NEAR(x[2], (xp[1] - xm[1]) / (2 * h), 1e-6);
  }
}

TEST(World, SteppingStonesArePlacedByTheirTopFace) {
  const auto& model = humanoid();
  WorldSpec spec;
  mocca::sim::StoneSpec stone;
  stone.top_center = Eigen::Vector3d(1.0, 0.5, 0.15);
  stone.half_extents = Eigen::Vector3d(0.2, 0.15, 0.1);
  stone.rpy = Eigen::Vector3d(0.1, -0.2, 0.3);
  spec.stones.push_back(stone);
  World world(model, spec);
  const int g = mj_name2id(world.mj(), mjOBJ_GEOM, "mocca_stone_0");
  ASSERT_GE(g, 0);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(
      world.mjData_()->geom_xmat + 9 * g);
  const Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(world.mjData_()->geom_xpos + 3 * g);
  EXPECT_LT((c + R.col(2) * 0.1 - stone.top_center).norm(), 1e-9);
  EXPECT_LT((R - mocca::sim::rotationFromRpy(stone.rpy)).norm(), 1e-9);
  // R = Rz·Ry·Rx: the roll-only rotation turns y towards z.
  EXPECT_NEAR(mocca::sim::rotationFromRpy(Eigen::Vector3d(0.5, 0, 0))(2, 1), std::sin(0.5), 1e-15);
}

TEST(World, RunsAreDeterministic) {
  const auto& model = humanoid();
  WorldSpec spec;
  mocca::sim::PushSpec push;
  push.body = "pelvis";
  push.peak_n = 80;
  push.start_s = 0.1;
  spec.pushes.push_back(push);
  Eigen::VectorXd q[2];
  for (int run = 0; run < 2; ++run) {
    World world(model, spec);
    StandController ctrl(model);
    for (int k = 0; k < 300; ++k) world.step(ctrl(world.q(), world.v()));
    q[run] = world.q();
  }
  EXPECT_EQ(q[0], q[1]);
}

TEST(World, TalosStandsInItsWorld) {
  if (!mocca::sharedDir()) GTEST_SKIP() << "../shared (TALOS) is absent";
  const auto model = RobotModel::fromYaml(mocca::test::robotYaml("talos"));
  World world(model, WorldSpec{});
  StandController ctrl(model);
  for (int k = 0; k < 500; ++k) world.step(ctrl(world.q(), world.v()));
  double fz = 0.0;
  for (int i = 0; i < 2; ++i) fz += (world.foot(i).R_WS * world.foot(i).wrench.head<3>()).z();
  EXPECT_NEAR(fz, model.totalMass() * 9.81, 0.03 * model.totalMass() * 9.81);
  EXPECT_EQ(world.otherContacts(), 0);
}

TEST(World, IntegratorSettingSetsMujocosIntegrator) {
  // The humanoid's model file says integrator="implicit": `model` keeps it, the others force
  // theirs into the world's mjModel (not into the robot's).
  const auto& model = humanoid();
  ASSERT_EQ(model.mj()->opt.integrator, mjINT_IMPLICIT);
  const std::pair<WorldSpec::Integrator, int> cases[] = {
      {WorldSpec::Integrator::kModel, mjINT_IMPLICIT},
      {WorldSpec::Integrator::kEuler, mjINT_EULER},
      {WorldSpec::Integrator::kImplicit, mjINT_IMPLICIT},
      {WorldSpec::Integrator::kRk4, mjINT_RK4}};
  for (const auto& [setting, expected] : cases) {
    WorldSpec spec;
    spec.integrator = setting;
    World world(model, spec);
    EXPECT_EQ(world.mj()->opt.integrator, expected) << mocca::sim::integratorName(setting);
  }
  EXPECT_EQ(model.mj()->opt.integrator, mjINT_IMPLICIT);
  EXPECT_STREQ(mocca::sim::mujocoIntegratorName(mjINT_EULER), "euler");
  EXPECT_STREQ(mocca::sim::mujocoIntegratorName(mjINT_IMPLICIT), "implicit");
}

TEST(World, EulerAndImplicitStepDifferentlyAndEachDeterministically) {
  // The setting reaches the stepping: the same torques give another trajectory with Euler
  // (explicit Coriolis forces), the same one again with the same integrator.
  const auto& model = humanoid();
  Eigen::VectorXd q[3];
  const WorldSpec::Integrator settings[] = {WorldSpec::Integrator::kEuler,
                                            WorldSpec::Integrator::kImplicit,
                                            WorldSpec::Integrator::kEuler};
  for (int run = 0; run < 3; ++run) {
    WorldSpec spec;
    spec.integrator = settings[run];
    World world(model, spec);
    StandController ctrl(model);
    for (int k = 0; k < 200; ++k) world.step(ctrl(world.q(), world.v()));
    q[run] = world.q();
  }
  EXPECT_EQ(q[0], q[2]);
  EXPECT_GT((q[0] - q[1]).norm(), 1e-12);
  // ...but not a different motion: standing still either way.
  EXPECT_LT((q[0] - q[1]).norm(), 1e-3);
}

// A controller model built from a copy of the world's compiled model (no platform) equals the
// robot's own compile: the same sizes, mass, nominal posture, and bit for bit the same dynamics
// and Jacobians at random states.
void expectSharedModelEqualsOwnCompile(const std::string& robot) {
  const auto desc = mocca::robot::loadRobotDescription(mocca::test::robotYaml(robot));
  const RobotModel own(desc);
  WorldSpec spec;
  spec.stones.push_back({});
  spec.stones.back().top_center = Eigen::Vector3d(2.0, 0.0, 0.1);
  const auto world_mj = World::compileModel(desc, spec, 0.0);
  const RobotModel shared(
      desc, std::shared_ptr<mjModel>(mj_copyModel(nullptr, world_mj.get()), mj_deleteModel));
  ASSERT_EQ(shared.nq(), own.nq());
  ASSERT_EQ(shared.nv(), own.nv());
  ASSERT_EQ(shared.na(), own.na());
  EXPECT_EQ(shared.mj()->nbody, own.mj()->nbody);
  EXPECT_EQ(shared.mj()->nkey, own.mj()->nkey);  // keyframes kept without a platform
  EXPECT_EQ(shared.totalMass(), own.totalMass());
  EXPECT_EQ(shared.nominalConfiguration(), own.nominalConfiguration());
  EXPECT_EQ(shared.torqueLimits(), own.torqueLimits());
  EXPECT_EQ(shared.actuatorGears(), own.actuatorGears());
  RobotData a(own), b(shared);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q, v;
    mocca::test::randomState(own, rng, &q, &v);
    a.update(q, v);
    b.update(q, v);
    EXPECT_EQ(a.massMatrix(), b.massMatrix());
    EXPECT_EQ(a.nonlinearEffects(), b.nonlinearEffects());
    EXPECT_EQ(a.com(), b.com());
    for (int f : own.feet()) EXPECT_EQ(a.jacobian(f), b.jacobian(f));
  }
  // With a platform the world adds a joint: its keyframes are dropped, its sizes are the robot's
  // plus one.
  WorldSpec with_platform;
  with_platform.platform = mocca::sim::PlatformSpec{};
  const auto platform_mj = World::compileModel(desc, with_platform, own.totalMass());
  EXPECT_EQ(platform_mj->nkey, 0);
  EXPECT_EQ(platform_mj->nv, own.nv() + 1);
}

TEST(World, ControllerModelFromTheWorldsCompileEqualsTheRobotsOwn) {
  expectSharedModelEqualsOwnCompile("humanoid");
}

TEST(World, TalosModelFromTheWorldsCompileEqualsItsSceneCompile) {
  // TALOS's controller model file is a scene (floor, lights) around the file the world includes.
  if (!mocca::sharedDir()) GTEST_SKIP() << "../shared (TALOS) is absent";
  expectSharedModelEqualsOwnCompile("talos");
}

bool geomsCollide(const mjModel* m, int a, int b) {
  return (m->geom_contype[a] & m->geom_conaffinity[b]) != 0 ||
         (m->geom_contype[b] & m->geom_conaffinity[a]) != 0;
}

void expectOnlyRobotPairsFilteredOut(const RobotModel& model, bool has_self_collision) {
  WorldSpec spec;
  spec.stones.push_back({});
  spec.stones.back().top_center = Eigen::Vector3d(2.0, 0.0, 0.1);
  World with(model, spec);
  spec.self_collision = false;
  World without(model, spec);
  const mjModel* a = with.mj();
  const mjModel* b = without.mj();
  ASSERT_EQ(a->ngeom, b->ngeom);
  const int nbody = model.mj()->nbody;
  auto robot = [&](int g) { return a->geom_bodyid[g] > 0 && a->geom_bodyid[g] < nbody; };
  int robot_pairs = 0, environment_pairs = 0;
  for (int g = 0; g < a->ngeom; ++g) {
    for (int h = g + 1; h < a->ngeom; ++h) {
      if (robot(g) && robot(h)) {
        robot_pairs += geomsCollide(a, g, h);
        EXPECT_FALSE(geomsCollide(b, g, h)) << g << " " << h;
      } else {
        // Robot vs ground or stone, and the environment among itself: as before.
        environment_pairs += geomsCollide(a, g, h);
        EXPECT_EQ(geomsCollide(a, g, h), geomsCollide(b, g, h)) << g << " " << h;
      }
    }
  }
  // TALOS's own geoms collide by default (the humanoid's filter bits keep them apart already).
  EXPECT_EQ(robot_pairs > 0, has_self_collision) << robot_pairs;
  EXPECT_GT(environment_pairs, 10);  // every collision geom of the robot meets ground and stone
  // Standing still touches nothing but the soles: the same contacts, the same motion bit for bit.
  StandController ctrl(model);
  for (int k = 0; k < 300; ++k) {
    with.step(ctrl(with.q(), with.v()));
    without.step(ctrl(without.q(), without.v()));
    ASSERT_EQ(with.selfContacts(), 0);
  }
  EXPECT_EQ(with.q(), without.q());
  EXPECT_EQ(with.foot(0).wrench, without.foot(0).wrench);
}

TEST(World, WithoutSelfCollisionOnlyRobotPairsAreFilteredOut) {
  expectOnlyRobotPairsFilteredOut(humanoid(), false);
}

TEST(World, TalosWithoutSelfCollisionOnlyRobotPairsAreFilteredOut) {
  if (!mocca::sharedDir()) GTEST_SKIP() << "../shared (TALOS) is absent";
  expectOnlyRobotPairsFilteredOut(RobotModel::fromYaml(mocca::test::robotYaml("talos")), true);
}

TEST(World, UnknownPushBodyIsAnInputError) {
  WorldSpec spec;
  mocca::sim::PushSpec push;
  push.body = "tail";
  spec.pushes.push_back(push);
  try {
    World world(humanoid(), spec);
    FAIL();
  } catch (const mocca::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tail"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("pelvis"), std::string::npos);
  }
}

}  // namespace

// The collision prefilter discards only pairs the narrow phase finds no contact in: with TALOS's
// arms swept through their ranges (hitting the torso, the head and the thighs), the world moves
// the same, bit for bit, with it, without it, and with MuJoCo's own filter alone (no callback).
TEST(World, TalosCollisionPrefilterKeepsEveryContact) {
  if (!mocca::sharedDir()) GTEST_SKIP() << "../shared (TALOS) is absent";
  const auto model = RobotModel::fromYaml(mocca::test::robotYaml("talos"));
  const mjModel* r = model.mj();
  StandController stand(model);
  auto flail = [&](const World& w) {
    Eigen::VectorXd tau = stand(w.q(), w.v());
    for (int i = 0; i < model.na(); ++i) {
      const int dof = model.actuatedDofs()[i];
      const int j = r->dof_jntid[dof];
      if (std::string(mj_id2name(r, mjOBJ_JOINT, j)).rfind("arm_", 0) != 0) continue;
      const double lo = r->jnt_range[2 * j], hi = r->jnt_range[2 * j + 1];
      const double target = 0.5 * (lo + hi) + 0.45 * (hi - lo) * std::sin(4.0 * w.time() + i);
      const double t = 300.0 * (target - w.q()[model.actuatedQposIndices()[i]]) - 10.0 * w.v()[dof];
      tau[i] = std::clamp(t, -model.torqueLimits()[i], model.torqueLimits()[i]);
    }
    return tau;
  };
  constexpr int kSteps = 1200;
  auto run = [&](bool prefilter, std::vector<int>* selfContacts) {
    WorldSpec spec;
    spec.integrator = WorldSpec::Integrator::kEuler;
    spec.collision_prefilter = prefilter;
    World world(model, spec);
    EXPECT_EQ(world.collisionPrefilterActive(), prefilter);
    for (int k = 0; k < kSteps; ++k) {
      world.step(flail(world));
      selfContacts->push_back(world.selfContacts());
    }
    return world.q();
  };
  const mjfConFilt before = mjcb_contactfilter;
  mjcb_contactfilter = nullptr;  // MuJoCo's own filter only
  std::vector<int> selfA, selfB, selfC;
  const Eigen::VectorXd qA = run(false, &selfA);
  const Eigen::VectorXd qB = run(true, &selfB);   // installs the callback
  const Eigen::VectorXd qC = run(false, &selfC);  // callback installed, this model not registered
  mjcb_contactfilter = before;
  int touching = 0;
  for (int c : selfA) touching += c > 0;
  EXPECT_GT(touching, kSteps / 20)
      << touching << " steps with self-contacts: too few for this test";
  EXPECT_EQ(selfA, selfB);
  EXPECT_EQ(selfA, selfC);
  EXPECT_EQ(qA, qB);
  EXPECT_EQ(qA, qC);
}
