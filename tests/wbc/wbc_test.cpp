// The whole-body controller: task rows against physics (the momentum rows agree with A_G through
// the Newton–Euler rows), viability of the joint-limit bounds, the hierarchy's report, fallbacks,
// bad descriptions, and no heap allocation in update() (operator new and malloc counted).

#include <gtest/gtest.h>

#include "support/alloc_counter.hpp"
#include "support/temp.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <new>
#include <random>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/wrench_cone.hpp"
#include "mocca/wbc/controller.hpp"
#include "support/robots.hpp"

namespace {

namespace fs = std::filesystem;
using mocca::robot::RobotData;
using mocca::robot::RobotModel;
using mocca::wbc::WholeBodyController;

using mocca::test::humanoid;

mocca::wbc::ControllerDescription description(const std::string& name) {
  return mocca::wbc::loadControllerDescription(
      mocca::sourceDir() / "controllers" / (name + ".yaml"), humanoid());
}

TEST(Wbc, SolutionSatisfiesDynamicsConesAndLimitsAndMomentumRowsAgreeWithAG) {
  const auto& model = humanoid();
  WholeBodyController ctrl(model, description("default"));
  auto refs = ctrl.makeReferences();
  refs.momentum_rate << 5.0, -3.0, 2.0, 0.5, -0.4, 0.2;
  const Eigen::VectorXd& q = model.nominalConfiguration();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.05);
  for (int i = 6; i < model.nv(); ++i) v[i] = n(rng);
  const Eigen::VectorXd tau = ctrl.update(q, v, refs);
  ASSERT_TRUE(ctrl.report().ok) << ctrl.report().reason;
  const Eigen::VectorXd& x = ctrl.solution();
  const int nv = model.nv();
  const Eigen::VectorXd vdot = x.head(nv), lambda = x.tail(x.size() - nv);
  const RobotData& d = ctrl.data();
  // Full dynamics with the recovered torques: M v̇ + h = Sᵀτ + Σ J_cᵀ [R f; R τ_c].
  Eigen::VectorXd gen =
      model.selection().transpose() * tau - d.nonlinearEffects() - d.massMatrix() * vdot;
  Eigen::Matrix<double, 6, 1> hdot = Eigen::Matrix<double, 6, 1>::Zero();
  hdot.head<3>() = model.totalMass() * model.gravity();
  for (std::size_t c = 0; c < ctrl.contacts().size(); ++c) {
    const int f = ctrl.contacts()[c].frame;
    const Eigen::Matrix3d& R = d.rotation(f);
    Eigen::Matrix<double, 6, 1> w;
    w << R * lambda.segment<3>(6 * c), R * lambda.segment<3>(6 * c + 3);
    gen += d.jacobian(f).transpose() * w;
    hdot.head<3>() += w.head<3>();
    hdot.tail<3>() += (d.position(f) - d.com()).cross(w.head<3>()) + w.tail<3>();
    // Every contact wrench inside its cone (to the solver's feasibility tolerance).
    const auto cone = mocca::contact::surfaceWrenchCone(ctrl.contacts()[c].half_extents,
                                                        ctrl.contacts()[c].friction);
    EXPECT_LT((cone * lambda.segment<6>(6 * c)).maxCoeff(), 1e-6);
  }
  const double mg = model.totalMass() * 9.81;
  EXPECT_LT(gen.cwiseAbs().maxCoeff(), 1e-8 * mg);
  // The momentum task's rows (through λ and gravity) equal the true rate A_G v̇ + Ȧ_G v.
  const Eigen::Matrix<double, 6, 1> true_rate =
      d.centroidalMomentumMatrix() * vdot + d.centroidalDrift();
  EXPECT_LT((hdot - true_rate).cwiseAbs().maxCoeff(), 1e-7 * mg);
  // Linear momentum is at level 3 and achieved exactly.
  EXPECT_LT((hdot.head<3>() - refs.momentum_rate.head<3>()).norm(), 1e-6 * mg);
  EXPECT_TRUE((tau.cwiseAbs().array() <= model.torqueLimits().array() + 1e-9).all());
  // Contacts hold: at landing (no pose error) each sole's acceleration is −Kd times its twist
  // (Kd = 12 in controllers/default.yaml).
  for (const auto& c : ctrl.contacts()) {
    const Eigen::Matrix<double, 6, 1> a = d.jacobian(c.frame) * vdot + d.drift(c.frame);
    EXPECT_LT((a + 12.0 * d.twist(c.frame)).norm(), 1e-6);
  }
}

TEST(Wbc, InactiveContactCarriesNoWrench) {
  const auto& model = humanoid();
  WholeBodyController ctrl(model, description("default"));
  auto refs = ctrl.makeReferences();
  refs.contacts[1].active = false;
  ctrl.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()), refs);
  const Eigen::VectorXd lambda = ctrl.solution().tail(12);
  EXPECT_LT(lambda.segment<6>(6).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(lambda[2], 0.5 * model.totalMass() * 9.81);
  // Its six contact rows say λ_c = 0 (the default description's contact task comes first in
  // the contacts level): identity on its wrench, zero elsewhere, target 0.
  const auto& L = ctrl.problem().levels[1];
  ASSERT_EQ(L.name, "contacts_and_limits");
  const int col = model.nv() + 6;
  EXPECT_EQ(L.A.block(6, col, 6, 6), (Eigen::Matrix<double, 6, 6>::Identity()));
  EXPECT_EQ(L.A.block(6, 0, 6, col).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(L.b.segment<6>(6).cwiseAbs().maxCoeff(), 0.0);
  // A normal-force bound between 0 and the weight caps f_z (ramping before lift-off).
  refs.contacts[1].active = true;
  refs.contacts[1].max_normal_force = 100.0;
  ctrl.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()), refs);
  EXPECT_LE(ctrl.solution()[model.nv() + 6 + 2], 100.0 + 1e-6);
  // Active again: its rows are the sole's acceleration, nothing on the wrench.
  EXPECT_EQ(ctrl.problem().levels[1].A.block(6, col, 6, 6).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(ctrl.problem().levels[1].A.block(6, 0, 6, model.nv()).cwiseAbs().maxCoeff(), 0.1);
}

// The rows of contact 1's cone in the contacts level (the wrench cone is its first inequality
// task: 17 rows per contact with 4 facets).
Eigen::MatrixXd secondConeRows(const WholeBodyController& ctrl, int level) {
  const int rows = mocca::contact::surfaceWrenchConeRows(4) + 1;
  return ctrl.problem().levels[level].C.middleRows(rows, rows);
}

TEST(Wbc, InactiveConeIsDroppedOnlyWhereTheContactTaskFixesTheWrench) {
  const auto& model = humanoid();
  // Default: the contact task shares the cone's level and says λ_c = 0, so the inactive contact's
  // cone rows are zero rows (not 17 rows active at the cone's vertex).
  {
    WholeBodyController ctrl(model, description("default"));
    auto refs = ctrl.makeReferences();
    refs.contacts[1].active = false;
    ctrl.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()), refs);
    ASSERT_TRUE(ctrl.report().ok) << ctrl.report().reason;
    EXPECT_EQ(secondConeRows(ctrl, 1).cwiseAbs().maxCoeff(), 0.0);
    refs.contacts[1].active = true;
    ctrl.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()), refs);
    EXPECT_GT(secondConeRows(ctrl, 1).cwiseAbs().maxCoeff(), 0.5);  // active: the cone is back
  }
  // The contact task one level below the cone: the cone (f_z ≤ 0) is what keeps λ_c = 0 there.
  {
    auto desc = description("default");
    auto& tasks = desc.levels[1].tasks;
    ASSERT_EQ(tasks.front().type, "contact");
    desc.levels[2].tasks.push_back(tasks.front());
    tasks.erase(tasks.begin());
    WholeBodyController ctrl(model, desc);
    auto refs = ctrl.makeReferences();
    refs.contacts[1].active = false;
    ctrl.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()), refs);
    ASSERT_TRUE(ctrl.report().ok) << ctrl.report().reason;
    EXPECT_GT(secondConeRows(ctrl, 1).cwiseAbs().maxCoeff(), 0.5);
    EXPECT_LT(ctrl.solution().segment<6>(model.nv() + 6).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Wbc, AnInactiveContactCarryingAWrenchFallsBack) {
  // Nothing says λ_c = 0 for an inactive contact (no contact task, no cone): the least-norm
  // Newton–Euler solution spreads the weight over both feet, which the controller must not send.
  const auto& model = humanoid();
  auto desc = description("default");
  auto& tasks = desc.levels[1].tasks;
  tasks.erase(
      std::remove_if(tasks.begin(), tasks.end(),
                     [](const auto& t) { return t.type == "contact" || t.type == "wrench_cone"; }),
      tasks.end());
  ASSERT_FALSE(tasks.empty());
  WholeBodyController ctrl(model, desc);
  auto refs = ctrl.makeReferences();
  refs.contacts[1].active = false;
  ctrl.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()), refs);
  EXPECT_FALSE(ctrl.report().ok);
  EXPECT_NE(ctrl.report().reason.find("inactive contact"), std::string::npos)
      << ctrl.report().reason;
}

TEST(Wbc, JointLimitBoundsAreViable) {
  // A joint driven at its upper acceleration bound from high speed towards its limit stops
  // before it (the bound is viable, not a one-step bound).
  const auto& model = humanoid();
  mocca::wbc::JointLimitTask task;
  task.max_deceleration = 20.0;
  RobotData data(model);
  mocca::wbc::Context ctx;
  ctx.model = &model;
  ctx.data = &data;
  ctx.nv = model.nv();
  ctx.dt = 0.001;
  Eigen::VectorXd q = model.nominalConfiguration(), v = Eigen::VectorXd::Zero(model.nv());
  const int a = 3;  // left knee
  const int qi = model.actuatedQposIndices()[a], vi = model.actuatedDofs()[a];
  q[qi] = model.positionUpper()[a] - 0.3;
  v[vi] = 3.0;
  const int na = model.na();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(na, model.nv());
  Eigen::VectorXd l(na), u(na);
  double max_q = q[qi];
  for (int k = 0; k < 2000; ++k) {
    data.update(q, v);
    C.setZero();
    task.inequalities(ctx, C.block(0, 0, na, model.nv()), l.segment(0, na), u.segment(0, na));
    ASSERT_LE(l[a], u[a]);
    v[vi] += u[a] * ctx.dt;  // push as hard as allowed (semi-implicit Euler, as MuJoCo)
    q[qi] += v[vi] * ctx.dt;
    max_q = std::max(max_q, q[qi]);
  }
  EXPECT_LE(max_q, model.positionUpper()[a] + 1e-6);
  EXPECT_GT(max_q, model.positionUpper()[a] - 0.01);  // and it gets close: not overly cautious
}

// skip_constrained_chains: the posture rows of a leg whose sole is active or swinging are zero
// rows (the leg joints named by the model: its six-joint chain is fixed by the contact or swing
// task and the base), every other joint keeps its row; off, every joint has its row.
TEST(Wbc, PostureSkipsOnlyTheJointsOfLegsWhoseSoleIsConstrained) {
  const auto& model = humanoid();
  RobotData data(model);
  Eigen::VectorXd q = model.nominalConfiguration(), v = Eigen::VectorXd::Zero(model.nv());
  // Every joint off its reference, so that each kept row has a non-zero b.
  for (int a = 0; a < model.na(); ++a) q[model.actuatedQposIndices()[a]] += 0.1;
  data.update(q, v);
  std::vector<mocca::wbc::ContactState> contacts(2);
  contacts[0].frame = model.feet()[0];  // left_foot
  contacts[1].frame = model.feet()[1];  // right_foot
  mocca::wbc::References refs;
  refs.contacts.resize(2);
  refs.q_posture = Eigen::VectorXd::Zero(model.na());
  for (int a = 0; a < model.na(); ++a)
    refs.q_posture[a] = model.nominalConfiguration()[model.actuatedQposIndices()[a]];
  mocca::wbc::Context ctx;
  ctx.model = &model;
  ctx.data = &data;
  ctx.refs = &refs;
  ctx.contacts = &contacts;
  ctx.nv = model.nv();
  const int na = model.na();
  auto rowsKept = [&](bool skip) {
    mocca::wbc::PostureTask task;
    task.skip_constrained_chains = skip;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(na, model.nv());
    Eigen::VectorXd b = Eigen::VectorXd::Zero(na);
    task.equalities(ctx, A.block(0, 0, na, model.nv()), b.segment(0, na));
    std::vector<bool> kept(na);
    for (int a = 0; a < na; ++a) {
      kept[a] = A.row(a).norm() > 0.0;
      EXPECT_EQ(kept[a], b[a] != 0.0) << model.actuatedJointNames()[a];
    }
    return kept;
  };
  auto isLeg = [&](int a, const std::string& side) {
    const std::string& n = model.actuatedJointNames()[a];
    return n.rfind(side, 0) == 0 &&
           (n.find("hip") != std::string::npos || n.find("knee") != std::string::npos ||
            n.find("ankle") != std::string::npos);
  };
  refs.contacts[0].active = true;  // left stance, right neither active nor swinging
  refs.contacts[1].active = false;
  auto kept = rowsKept(true);
  int legs = 0;
  for (int a = 0; a < na; ++a) {
    legs += isLeg(a, "left_") ? 1 : 0;
    EXPECT_EQ(kept[a], !isLeg(a, "left_")) << model.actuatedJointNames()[a];
  }
  EXPECT_EQ(legs, 6);
  refs.contacts[1].has_swing = true;  // right swinging too
  kept = rowsKept(true);
  for (int a = 0; a < na; ++a) {
    EXPECT_EQ(kept[a], !isLeg(a, "left_") && !isLeg(a, "right_")) << model.actuatedJointNames()[a];
  }
  kept = rowsKept(false);
  for (int a = 0; a < na; ++a) EXPECT_TRUE(kept[a]) << model.actuatedJointNames()[a];
}

TEST(Wbc, DefaultHierarchyHasNoDeadLevelAndPaperShowsItsDeadLevels) {
  const auto& model = humanoid();
  for (const std::string name : {"default", "paper"}) {
    WholeBodyController ctrl(model, description(name));
    auto refs = ctrl.makeReferences();
    ctrl.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()), refs);
    ASSERT_TRUE(ctrl.report().ok) << name << ": " << ctrl.report().reason;
    const auto& res = *ctrl.report().result;
    // A dead level has no freedom left that its rows can use: rank 0.
    int dead = 0;
    for (int k = 0; k < res.numLevels; ++k) dead += res.levels[k].rank == 0 ? 1 : 0;
    if (name == "default") {
      EXPECT_EQ(dead, 0);
    } else {
      // The low-weight posture at level 3 takes every joint-motion direction: the base
      // orientation (level 4) is dead; only internal forces are left for level 5.
      EXPECT_EQ(dead, 1);
      EXPECT_EQ(res.levels[3].rank, 0);
      EXPECT_GT(res.levels[4].rank, 0);
    }
  }
}

TEST(Wbc, BadStateGivesFallbackTorquesWithinLimits) {
  const auto& model = humanoid();
  WholeBodyController ctrl(model, description("default"));
  auto refs = ctrl.makeReferences();
  const Eigen::VectorXd good =
      ctrl.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()), refs);
  ASSERT_TRUE(ctrl.report().ok);
  Eigen::VectorXd q = model.nominalConfiguration();
  q[9] = std::nan("");
  const Eigen::VectorXd tau = ctrl.update(q, Eigen::VectorXd::Zero(model.nv()), refs);
  EXPECT_FALSE(ctrl.report().ok);
  EXPECT_TRUE(tau.allFinite());
  EXPECT_TRUE((tau.cwiseAbs().array() <= model.torqueLimits().array()).all());
  EXPECT_LT((tau - good).norm(), 1e-12);  // the last good torques
}

TEST(Wbc, UpdateDoesNotAllocate) {
  const auto& model = humanoid();
  WholeBodyController ctrl(model, description("default"));
  auto refs = ctrl.makeReferences();
  Eigen::VectorXd q = model.nominalConfiguration(), v = Eigen::VectorXd::Zero(model.nv());
  ctrl.update(q, v, refs);  // warm-up
  q[9] += 1e-3;
  long allocations;
  {
    mocca::test::AllocationCounter counter;
    ctrl.update(q, v, refs);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
}

TEST(Wbc, FallbackTicksDoNotAllocate) {
  // The first fallback of each kind (a bad state, an inactive contact carrying a wrench) in a
  // fresh controller: the reason is a static string and the fallback torques are set in place
  // (a std::string reason allocated on the first fallback).
  const auto& model = humanoid();
  auto desc = description("default");
  auto& tasks = desc.levels[1].tasks;
  tasks.erase(
      std::remove_if(tasks.begin(), tasks.end(),
                     [](const auto& t) { return t.type == "contact" || t.type == "wrench_cone"; }),
      tasks.end());
  for (const auto reason :
       {mocca::wbc::FallbackReason::kBadState, mocca::wbc::FallbackReason::kInactiveWrench}) {
    WholeBodyController ctrl(model, desc);
    auto refs = ctrl.makeReferences();
    Eigen::VectorXd q = model.nominalConfiguration(), v = Eigen::VectorXd::Zero(model.nv());
    if (reason == mocca::wbc::FallbackReason::kBadState) {
      ctrl.update(q, v, refs);  // warm-up (a good tick)
      ASSERT_TRUE(ctrl.report().ok);
      q[9] = std::nan("");
    } else {
      ctrl.update(q, v, refs);  // warm-up (a good tick): no fallback before the measured one
      ASSERT_TRUE(ctrl.report().ok);
      refs.contacts[1].active = false;
      q[9] += 1e-4;
    }
    long allocations;
    {
      mocca::test::AllocationCounter counter;
      ctrl.update(q, v, refs);
      allocations = counter.count();
    }
    EXPECT_FALSE(ctrl.report().ok);
    EXPECT_EQ(ctrl.report().fallback, reason);
    EXPECT_EQ(ctrl.report().reason, mocca::wbc::toString(reason));
    EXPECT_EQ(allocations, 0) << ctrl.report().reason;
  }
}

TEST(Wbc, ReportsTheTorqueRatioBeforeClamping) {
  // Standing: the report's ratio is max |τ_i| / τ_i,max of the torques returned (not clamped
  // here), and no joint is at its limit.
  const auto& model = humanoid();
  WholeBodyController free_ctrl(model, description("default"));
  auto refs = free_ctrl.makeReferences();
  const Eigen::VectorXd& q = model.nominalConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  const Eigen::VectorXd tau = free_ctrl.update(q, v, refs);
  ASSERT_TRUE(free_ctrl.report().ok);
  Eigen::Index worst = 0;
  const double ratio = (tau.cwiseAbs().array() / model.torqueLimits().array()).maxCoeff(&worst);
  EXPECT_NEAR(free_ctrl.report().max_torque_ratio, ratio, 1e-12);
  EXPECT_LT(ratio, 0.99);
  EXPECT_EQ(free_ctrl.report().torque_rows_at_limit, 0);
}

// Every shipped controller description on the humanoid and (with ../shared) TALOS: no heap
// allocation in any tick, double support and, after a lift-off, single support with a swing
// foot (operator new and malloc counted: contact::surfaceWrenchCone once allocated 4 times a
// tick through malloc, which an operator-new hook alone did not see).
TEST(Wbc, NoTickAllocatesOnAnyShippedRobotOrController) {
  std::vector<std::string> robots = {"humanoid"};
  if (mocca::sharedDir()) robots.push_back("talos");
  for (const std::string& robot : robots) {
    for (const char* name : {"default", "paper"}) {
      const RobotModel model =
          RobotModel::fromYaml(mocca::sourceDir() / "robots" / (robot + ".yaml"));
      WholeBodyController ctrl(
          model, mocca::wbc::loadControllerDescription(
                     mocca::sourceDir() / "controllers" / (std::string(name) + ".yaml"), model));
      auto refs = ctrl.makeReferences();
      Eigen::VectorXd q = model.nominalConfiguration(), v = Eigen::VectorXd::Zero(model.nv());
      ctrl.update(q, v, refs);  // warm-up
      ASSERT_GE(refs.contacts.size(), 2u);
      for (int k = 0; k < 20; ++k) {
        if (k == 10) {  // lift-off: single support with a swing foot from here on
          refs.contacts[1].active = false;
          refs.contacts[1].has_swing = true;
          refs.contacts[1].p_swing = ctrl.data().position(ctrl.contacts()[1].frame);
        }
        q[9] += 1e-4;
        long allocations;
        {
          mocca::test::AllocationCounter counter;
          ctrl.update(q, v, refs);
          allocations = counter.count();
        }
        EXPECT_EQ(allocations, 0) << robot << " " << name << " tick " << k;
        EXPECT_TRUE(ctrl.report().ok) << robot << " " << name << " tick " << k;
      }
    }
  }
}

TEST(Wbc, CallersModelDataGivesTheSameTorquesWithoutAllocating) {
  // update(data, refs) with data the caller updated at (q, v) must equal update(q, v, refs)
  // bit for bit, tick after tick (the contacts' landing memory included), and read the caller's
  // data rather than a copy.
  const auto& model = humanoid();
  WholeBodyController own(model, description("default")), shared(model, description("default"));
  auto refs = own.makeReferences();
  refs.momentum_rate << 4.0, -2.0, 1.0, 0.3, -0.2, 0.1;
  RobotData data(model);
  Eigen::VectorXd q = model.nominalConfiguration(), v = Eigen::VectorXd::Zero(model.nv());
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.02);
  for (int k = 0; k < 5; ++k) {
    if (k == 3) {
      refs.contacts[1].active = false;  // a lift-off and its swing references
      refs.contacts[1].has_swing = true;
      refs.contacts[1].p_swing = data.position(own.contacts()[1].frame);
    }
    for (int i = 6; i < model.nv(); ++i) v[i] = n(rng);
    q[9] += 1e-3;
    const Eigen::VectorXd a = own.update(q, v, refs);
    data.update(q, v);
    mocca::test::AllocationCounter counter;
    const Eigen::VectorXd& b = shared.update(data, refs);
    EXPECT_EQ(counter.count(), 0) << "tick " << k;
    ASSERT_TRUE(own.report().ok && shared.report().ok) << shared.report().reason;
    EXPECT_EQ(a, b) << "tick " << k;
    EXPECT_EQ(&shared.data(), &data);
  }
  // Data of another model object (even of the same robot) is refused, with the last good torques.
  const RobotModel other = RobotModel::fromYaml(mocca::sourceDir() / "robots/humanoid.yaml");
  RobotData foreign(other);
  foreign.update(q, v);
  const Eigen::VectorXd good = shared.update(data, refs);
  const Eigen::VectorXd tau = shared.update(foreign, refs);
  EXPECT_FALSE(shared.report().ok);
  EXPECT_NE(shared.report().reason.find("another model"), std::string::npos);
  EXPECT_LT((tau - good).norm(), 1e-12);
}

void expectBad(const std::string& name, const std::string& text, const std::string& fragment) {
  const fs::path p = mocca::test::tempDir() / (name + ".yaml");
  std::ofstream(p) << text;
  try {
    mocca::wbc::loadControllerDescription(p, humanoid());
    FAIL() << name;
  } catch (const mocca::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Wbc, BadDescriptionsFailAtLoad) {
  const std::string head = "name: t\ncontacts: [left_foot, right_foot]\n";
  expectBad("task", head + "levels:\n  - name: a\n    tasks:\n      - type: dance\n",
            "unknown task 'dance'");
  expectBad(
      "contact",
      "name: t\ncontacts: [left_hand]\nlevels:\n  - name: a\n    tasks:\n      - type: contact\n",
      "'left_hand' is not a foot");
  expectBad("empty", head + "levels:\n  - name: a\n    tasks: []\n", "has no tasks");
  expectBad("gain",
            head + "levels:\n  - name: a\n    tasks:\n      - type: posture\n        kp: -1\n",
            "levels[0].tasks[0].kp");
  expectBad("key", head + "levels: []\ncolour: red\n", "unknown key 'colour'");
  const std::string level = "levels:\n  - name: a\n    tasks:\n      - type: posture\n";
  expectBad("friction_scale", head + "joint_friction: {velocity_scale: 0}\n" + level,
            "joint_friction.velocity_scale");
  expectBad("friction_lookahead", head + "joint_friction: {lookahead_s: -0.1}\n" + level,
            "joint_friction.lookahead_s");
  expectBad("friction_key", head + "joint_friction: {stiction: 1}\n" + level,
            "unknown key 'stiction'");
  expectBad("skip",
            head + "levels:\n  - name: a\n    tasks:\n      - type: contact\n" +
                "        skip_constrained_chains: true\n",
            "a posture task key");
}

}  // namespace

namespace {

// Sizes are checked in every build type without throwing (the 1 kHz path): a posture reference,
// q or v of the wrong size is a fallback with its own reason, and the torques stay the last good.
TEST(Wbc, WrongSizesAreAFallbackNamingThem) {
  const auto& model = humanoid();
  WholeBodyController ctrl(model, description("default"));
  const auto good_refs = ctrl.makeReferences();
  const Eigen::VectorXd& q = model.nominalConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  const Eigen::VectorXd good = ctrl.update(q, v, good_refs);
  ASSERT_TRUE(ctrl.report().ok);
  auto short_posture = good_refs;
  short_posture.q_posture.resize(model.na() - 1);
  const auto expectWrongSize = [&](const Eigen::VectorXd& tau) {
    EXPECT_FALSE(ctrl.report().ok);
    EXPECT_EQ(ctrl.report().fallback, mocca::wbc::FallbackReason::kWrongSize);
    EXPECT_NE(ctrl.report().reason.find("posture reference (na)"), std::string_view::npos);
    EXPECT_LT((tau - good).norm(), 1e-12);
  };
  expectWrongSize(ctrl.update(q, v, short_posture));
  expectWrongSize(ctrl.update(q.head(model.nq() - 1), v, good_refs));
  expectWrongSize(ctrl.update(q, Eigen::VectorXd::Zero(model.nv() + 1), good_refs));
  RobotData data(model);
  data.update(q, v);
  expectWrongSize(ctrl.update(data, short_posture));
  ctrl.update(q, v, good_refs);
  EXPECT_TRUE(ctrl.report().ok);
}

}  // namespace
