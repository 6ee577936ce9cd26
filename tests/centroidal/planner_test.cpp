#include "mocca/centroidal/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fixtures.hpp"
#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"

namespace mocca::centroidal {
namespace {

using testing::Case;

class ShippedPlan : public ::testing::TestWithParam<std::string> {};

// Every shipped plan solves, and its trajectory meets every wrench constraint at every 1 kHz
// sample (not only at knots); inactive contacts carry exactly zero wrench.
TEST_P(ShippedPlan, SolvesAndHoldsConstraintsAtEverySample) {
  // A TALOS plan is set up from TALOS's model, read from ../shared.
  if (GetParam().find("talos") != std::string::npos && !mocca::sharedDir())
    GTEST_SKIP() << "../shared (TALOS) is absent";
  const Case c = testing::shippedCase(GetParam());
  const PlanResult r = planMomentum(c.plan, c.params);
  ASSERT_TRUE(r.success) << toString(r.status);
  EXPECT_EQ(r.status, SolveStatus::kOptimal);
  const double mg = c.params.mass * 9.81;
  EXPECT_EQ(r.check.samples, static_cast<int>(std::floor(c.plan.duration * 1000 + 1e-9)) + 1);
  EXPECT_LE(r.check.max_friction_violation, 1e-8 * mg);
  EXPECT_LE(r.check.max_cop_violation, 1e-8);
  EXPECT_LE(r.check.max_normal_torque_violation, 1e-8 * mg);
  EXPECT_LE(r.check.max_reach_violation, 1e-4);  // enforced at knots; sampled here at 1 kHz
  EXPECT_EQ(r.check.max_inactive_wrench, 0.0);
  // Plans the robot can follow: every foot within [0.6, 0.95] of its leg from its hip, |z''| within
  // 0.5 g outside the segments touching flight.
  ASSERT_EQ(c.params.legs.size(), 2u);
  EXPECT_LE(r.check.max_hip_distance_below, 1e-4);
  EXPECT_LE(r.check.max_hip_distance_above, 1e-4);
  EXPECT_LE(r.check.max_vertical_acceleration, 0.5 * 9.81 + 1e-6);
  EXPECT_LE(r.check.max_vertical_acceleration_violation, 1e-6);
  EXPECT_GT(r.check.max_vertical_acceleration, 0.0);
  EXPECT_TRUE(r.worst_constraints.empty());
  // Inactive means exactly zero, at any time, not only on the 1 kHz grid.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, c.plan.duration);
  for (int i = 0; i < 2000; ++i) {
    const double t = u(rng);
    for (std::size_t j = 0; j < r.trajectory.phases().size(); ++j) {
      const ContactPhase& ph = r.trajectory.phases()[j];
      if (t >= ph.t_start && t <= ph.t_end) continue;
      ASSERT_TRUE((r.trajectory.wrench(static_cast<int>(j), t).array() == 0.0).all())
          << ph.name << " at " << t;
    }
  }
  // Starts where asked, at rest; ends at rest.
  EXPECT_LT(r.trajectory.state(0.0).l.norm(), 1e-12);
  EXPECT_LT(r.trajectory.state(c.plan.duration).l.norm(), 1e-6 * mg);
  EXPECT_LT(r.trajectory.state(c.plan.duration).kappa.norm(), 1e-6 * mg);
}

INSTANTIATE_TEST_SUITE_P(Plans, ShippedPlan,
                         ::testing::Values("walk", "stepping-stones", "hands", "jump",
                                           "stepping-stones-talos"),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& ch : s) ch = ch == '-' ? '_' : ch;
                           return s;
                         });

TEST(Planner, StaticPlanGivesStaticEquilibrium) {
  const Case c = testing::yamlCase(testing::kStaticPlan);
  const PlanResult r = planMomentum(c.plan, c.params);
  ASSERT_TRUE(r.success);
  const double m = c.params.mass, mg = m * 9.81, T = c.plan.duration;
  const Eigen::Vector3d r_expected(0.0, 0.0, testing::kHumanoidComHeight);
  for (int i = 0; i <= 3000; i += 7) {
    const double t = i * 1e-3;
    const MomentumState x = r.trajectory.state(t);
    EXPECT_LT((x.r - r_expected).norm(), 1e-7) << t;
    EXPECT_LT(x.l.norm(), 1e-7 * mg * T) << t;
    EXPECT_LT(x.kappa.norm(), 1e-7 * mg * T) << t;
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (int j = 0; j < 2; ++j) f += r.trajectory.worldWrench(j, t).f_W;
    EXPECT_LT((f - Eigen::Vector3d(0, 0, mg)).norm(), 1e-6 * mg) << t;
    // Symmetric feet share the weight.
    EXPECT_NEAR(r.trajectory.wrench(0, t)(2), 0.5 * mg, 1e-5 * mg) << t;
  }
}

// The reach bound binds: with a reach shorter than the nominal CoM height the CoM stays within
// reach of both feet (at every knot) instead of rising to the reference.
TEST(Planner, ReachBoundKeepsTheComNearTheContacts) {
  std::string text = testing::kStaticPlan;
  text += "initial_com_m: [0, 0, 0.6]\n";
  testing::Case c = testing::yamlCase(text);
  c.params.max_contact_distance = 0.7;
  const PlanResult r = planMomentum(c.plan, c.params);
  ASSERT_TRUE(r.success) << toString(r.status);
  double highest = 0.0;
  for (double t : r.trajectory.knots()) {
    const Eigen::Vector3d com = r.trajectory.state(t).r;
    for (const ContactPhase& ph : r.trajectory.phases()) {
      EXPECT_LE((com - ph.surface.p_WC).norm(), 0.7 + 1e-6) << ph.name << " at " << t;
    }
    highest = std::max(highest, com.z());
  }
  // Between knots (where it is not enforced) the CoM may exceed it slightly, within the 5 mm the
  // planner tolerates before it reports failure.
  EXPECT_GT(r.check.max_reach_violation, 0.0);
  EXPECT_LE(r.check.max_reach_violation, 5e-3);
  // Active: the CoM rises to the bound (about sqrt(0.7^2 - 0.1^2) = 0.693 m), not to 0.8 m.
  EXPECT_GT(highest, 0.68);
  EXPECT_LT(highest, std::sqrt(0.7 * 0.7 - 0.1 * 0.1) + 1e-6);
}

// Robust from the naive start: random stepping-stone climbs (tilts up to 20 deg, random rises and
// step lengths, random timing) all solve, with every constraint met at 1 kHz.
TEST(Planner, RandomSteppingStonesSolveFromTheNaiveStart) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> tilt(-0.349, 0.349), rise(0.0, 0.1), len(0.2, 0.35),
      ss(0.6, 1.0), ds(0.3, 0.6);
  for (int trial = 0; trial < 8; ++trial) {
    SCOPED_TRACE(trial);
    contact::ContactPlan plan;
    plan.file = "random-stones";
    plan.effectors.resize(2);
    plan.effectors[0].name = "left_foot";
    plan.effectors[1].name = "right_foot";
    double t = 1.0, x = 0.0, z = 0.0;
    double start[2] = {0.0, 0.0};
    contact::ContactSurface cur[2];
    for (int f = 0; f < 2; ++f) {
      cur[f].half_extents = {0.11, 0.06};
      cur[f].p_WC = {0.0, f == 0 ? 0.12 : -0.12, 0.0};
    }
    for (int step = 0; step < 6; ++step) {
      const int f = step % 2 == 0 ? 1 : 0;
      plan.effectors[f].contacts.push_back({start[f], t, cur[f]});
      x += len(rng);
      z += rise(rng);
      cur[f].p_WC = {x, f == 0 ? 0.12 : -0.12, z};
      cur[f].R_WC = contact::rotationFromRpy(tilt(rng), tilt(rng), 0.0);
      start[f] = t + ss(rng);
      t = start[f] + ds(rng);
    }
    plan.duration = t + 1.0;
    for (int f = 0; f < 2; ++f) {
      plan.effectors[f].contacts.push_back({start[f], plan.duration, cur[f]});
    }
    const PlannerParameters p = plannerParameters(plan, 73.6, 1.0, 0.8);
    const PlanResult r = planMomentum(plan, p);
    ASSERT_TRUE(r.success) << toString(r.status);
    EXPECT_LE(r.check.max_friction_violation, 1e-8 * 73.6 * 9.81);
    EXPECT_LE(r.check.max_cop_violation, 1e-8);
    EXPECT_EQ(r.check.max_inactive_wrench, 0.0);
    EXPECT_LE(r.iterations, 30);
  }
}

TEST(Planner, IsDeterministic) {
  const Case c = testing::shippedCase("hands");
  const PlanResult a = planMomentum(c.plan, c.params);
  const PlanResult b = planMomentum(c.plan, c.params);
  ASSERT_TRUE(a.success);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.cost, b.cost);
  for (std::size_t j = 0; j < a.trajectory.knotWrenches().size(); ++j) {
    EXPECT_TRUE(
        (a.trajectory.knotWrenches()[j].array() == b.trajectory.knotWrenches()[j].array()).all());
  }
}

TEST(Planner, InfeasiblePlanReportsInfeasibleAndNamesConstraints) {
  const Case c = testing::yamlCase(testing::kInfeasiblePlan);
  const PlanResult r = planMomentum(c.plan, c.params);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  ASSERT_FALSE(r.worst_constraints.empty());
  for (std::size_t i = 0; i < r.worst_constraints.size(); ++i) {
    EXPECT_GT(r.worst_constraints[i].value, 0.0);
    EXPECT_FALSE(r.worst_constraints[i].description.empty());
    EXPECT_FALSE(r.worst_constraints[i].unit.empty());
  }
  // The same plan on flat ground is feasible: the slope is what makes it infeasible.
  std::string flat = testing::kInfeasiblePlan;
  flat.replace(flat.find("0.8727"), 6, "0");
  const Case f = testing::yamlCase(flat);
  EXPECT_TRUE(planMomentum(f.plan, f.params).success);
}

TEST(Planner, WarmStartFromItsOwnSolutionConvergesFaster) {
  const Case c = testing::shippedCase("stepping-stones");
  const PlanResult cold = planMomentum(c.plan, c.params);
  ASSERT_TRUE(cold.success);
  PlanOptions opt;
  opt.warm_start = &cold.trajectory;
  const PlanResult warm = planMomentum(c.plan, c.params, opt);
  ASSERT_TRUE(warm.success);
  EXPECT_LE(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-6 * std::abs(cold.cost));
}

// Re-planning: a stone moved by 3 cm, warm-started from the plan before the change.
TEST(Planner, WarmStartReplansAfterAChangeOfTheContactPlan) {
  const Case c = testing::shippedCase("stepping-stones");
  const PlanResult before = planMomentum(c.plan, c.params);
  ASSERT_TRUE(before.success);
  Case moved = c;
  moved.plan.effectors[1].contacts[2].surface.p_WC += Eigen::Vector3d(0.03, -0.02, 0.01);
  PlanOptions opt;
  opt.warm_start = &before.trajectory;
  const PlanResult warm = planMomentum(moved.plan, moved.params, opt);
  const PlanResult cold = planMomentum(moved.plan, moved.params);
  ASSERT_TRUE(warm.success);
  ASSERT_TRUE(cold.success);
  EXPECT_LE(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-6 * std::abs(cold.cost));
  EXPECT_GT(std::abs(warm.cost - before.cost), 1e-6 * std::abs(before.cost));  // it did change
}

TEST(Planner, ReadsAndChecksThePlannerSection) {
  std::string text = testing::kStaticPlan;
  text +=
      "planner:\n  knot_dt_s: 0.05\n  friction_facets: 8\n  friction_fraction: 0.8\n"
      "  weights: {com: 10}\n";
  const Case c = testing::yamlCase(text);
  EXPECT_DOUBLE_EQ(c.params.knot_dt, 0.05);
  EXPECT_EQ(c.params.friction_facets, 8);
  EXPECT_DOUBLE_EQ(c.params.friction_fraction, 0.8);
  EXPECT_DOUBLE_EQ(c.params.weights.com, 10.0);
  EXPECT_TRUE(planMomentum(c.plan, c.params).success);
  for (const char* bad :
       {"planner:\n  knot_dt_s: -1\n", "planner:\n  colour: 1\n",
        "planner:\n  friction_facets: 2.5\n", "planner:\n  weights: {speed: 1}\n",
        "planner:\n  friction_fraction: 0\n", "planner:\n  friction_fraction: 1.5\n"}) {
    try {
      testing::yamlCase(std::string(testing::kStaticPlan) + bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "test-plan.yaml");
      EXPECT_NE(e.field().find("planner."), std::string::npos) << e.what();
    }
  }
  PlannerParameters p = testing::yamlCase(testing::kStaticPlan).params;
  p.mass = -1.0;
  EXPECT_THROW(CentroidalProblem(c.plan, p), InputError);
}

// planner.friction_fraction: the humanoid's stepping stones (stones tilted up to 20 deg, mu 0.7)
// planned with the full cone use more than 0.8 mu somewhere; planned at 0.8 every 1 kHz sample
// stays inside the pyramid of 0.8 mu, the surfaces' own mu unchanged.
TEST(Planner, FrictionFractionPlansWithinTheReducedCone) {
  Case c = testing::shippedCase("stepping-stones");
  const PlanResult full = planMomentum(c.plan, c.params);
  ASSERT_TRUE(full.success);
  const double mg = c.params.mass * 9.81;
  PlannerParameters reduced = c.params;
  reduced.friction_fraction = 0.8;
  EXPECT_GT(checkTrajectory(full.trajectory, reduced).max_friction_violation, 1e-3 * mg);
  const PlanResult r = planMomentum(c.plan, reduced);
  ASSERT_TRUE(r.success) << toString(r.status);
  EXPECT_LE(r.check.max_friction_violation, 1e-8 * mg);
  for (const ContactPhase& ph : r.trajectory.phases()) EXPECT_DOUBLE_EQ(ph.surface.friction, 0.7);
}

TEST(Reference, PutsTheComOverTheSupport) {
  Case c = testing::shippedCase("walk");
  c.plan.initial_com.reset();  // the reference from the contacts alone
  const CentroidalReference ref(c.plan, c.params.mass, 0.8, c.params.reference_smoothing);
  // At rest in double support at the start: midway between the feet, 0.8 m up, not moving.
  const Eigen::Vector3d mid = 0.5 * (c.plan.effectors[0].contacts[0].surface.p_WC +
                                     c.plan.effectors[1].contacts[0].surface.p_WC);
  EXPECT_LT((mid - Eigen::Vector3d(0.0, 0.0, 0.0)).norm(), 1e-3);  // the robot's soles at rest
  EXPECT_LT((ref.com(0.0) - (mid + Eigen::Vector3d(0.0, 0.0, 0.8))).norm(), 1e-9);
  EXPECT_LT(ref.linearMomentum(0.0).norm(), 1e-9);
  // In the middle of the first single support (right foot swinging): over the left foot.
  const auto& left = c.plan.effectors[0].contacts[0];
  const double t = 2.5;
  ASSERT_GT(left.t_end, t);
  EXPECT_NEAR(ref.com(t).y(), left.surface.p_WC.y(), 0.03);
  EXPECT_EQ(ref.angularMomentum(t), Eigen::Vector3d::Zero());
}

// From a given initial CoM (the robot's, 0.93 m above its soles) the reference moves to the
// support-based one over the first phase (the walk's first 2 s of double support), not at once.
TEST(Reference, StartsAtTheInitialComAndBlendsIntoTheSupport) {
  const Case c = testing::shippedCase("walk");
  ASSERT_TRUE(c.plan.initial_com.has_value());
  const Eigen::Vector3d r0 = *c.plan.initial_com;
  const CentroidalReference blended(c.plan, c.params.mass, 0.8, 0.0);  // no smoothing
  Case plain = c;
  plain.plan.initial_com.reset();
  const CentroidalReference support(plain.plan, c.params.mass, 0.8, 0.0);
  EXPECT_GT(r0.z() - support.com(0.0).z(), 0.1);  // the robot stands higher than the reference
  EXPECT_LT((blended.com(0.0) - r0).norm(), 1e-9);
  EXPECT_LT((blended.com(1.0) - 0.5 * (r0 + support.com(1.0))).norm(), 1e-9);
  for (double t : {2.0, 2.5, 10.0}) EXPECT_LT((blended.com(t) - support.com(t)).norm(), 1e-9) << t;
}

}  // namespace
}  // namespace mocca::centroidal
