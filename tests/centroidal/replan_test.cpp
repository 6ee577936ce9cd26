// Re-planning: a plan cut at t_k (cutPlan), started from a given state (hard or as a penalty),
// warm-started from the previous trajectory; and the hip and vertical-acceleration bounds doing
// what they are for.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "mocca/common/error.hpp"

namespace mocca::centroidal {
namespace {

using testing::Case;

TEST(CutPlan, DropsClipsAndShiftsTheContacts) {
  const Case c = testing::shippedCase("walk");
  const contact::ContactPlan cut = cutPlan(c.plan, 6.4);
  EXPECT_DOUBLE_EQ(cut.duration, 30.0 - 6.4);
  EXPECT_FALSE(cut.initial_com.has_value());
  ASSERT_EQ(cut.effectors.size(), 2u);
  // left: [0, 4.6] dropped, [5.6, 9.8] in progress -> [0, 3.4], the rest shifted.
  ASSERT_EQ(cut.effectors[0].contacts.size(), 5u);
  EXPECT_DOUBLE_EQ(cut.effectors[0].contacts[0].t_start, 0.0);
  EXPECT_NEAR(cut.effectors[0].contacts[0].t_end, 9.8 - 6.4, 1e-12);
  EXPECT_NEAR(cut.effectors[0].contacts[1].t_start, 10.8 - 6.4, 1e-12);
  EXPECT_EQ(cut.effectors[0].contacts[0].surface.p_WC,
            c.plan.effectors[0].contacts[1].surface.p_WC);
  // right: [0, 2] dropped, [3, 7.2] -> [0, 0.8].
  ASSERT_EQ(cut.effectors[1].contacts.size(), 5u);
  EXPECT_NEAR(cut.effectors[1].contacts[0].t_end, 0.8, 1e-12);
  EXPECT_NO_THROW(contact::validate(cut));
  EXPECT_THROW(cutPlan(c.plan, 30.0), InputError);
  EXPECT_THROW(cutPlan(c.plan, -0.1), InputError);
}

// Bellman: the remainder of an optimal plan, cut in the middle of a double support (where the
// reference and the knot grid of the cut plan are those of the full plan), is (nearly) optimal
// for the cut plan from the state the full plan reaches there.
void expectCutReproducesTheRemainder(const std::string& name, double t_cut) {
  SCOPED_TRACE(name);
  const Case c = testing::shippedCase(name);
  const PlanResult full = planMomentum(c.plan, c.params);
  ASSERT_TRUE(full.success);
  const contact::ContactPlan cut = cutPlan(c.plan, t_cut);
  PlannerParameters p = c.params;
  p.initial.state = full.trajectory.state(t_cut);
  const PlanResult cold = planMomentum(cut, p);
  PlanOptions opt;
  opt.warm_start = &full.trajectory;
  opt.warm_start_offset = t_cut;
  const PlanResult warm = planMomentum(cut, p, opt);
  ASSERT_TRUE(cold.success);
  ASSERT_TRUE(warm.success);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-6 * std::abs(cold.cost));
  EXPECT_LE(warm.iterations, cold.iterations);
  const double mg = c.params.mass * 9.81;
  double dr = 0.0, dl = 0.0;
  for (double t = 0.0; t <= cut.duration; t += 0.01) {
    const MomentumState a = warm.trajectory.state(t), b = full.trajectory.state(t + t_cut);
    dr = std::max(dr, (a.r - b.r).norm());
    dl = std::max(dl, (a.l - b.l).norm());
  }
  EXPECT_LT(dr, 2e-3);       // [m]
  EXPECT_LT(dl, 2e-3 * mg);  // [N·s]
  EXPECT_LT((warm.trajectory.state(0.0).r - full.trajectory.state(t_cut).r).norm(), 1e-12);
}

TEST(Replan, CutPlanReproducesTheRemainderOfTheWalk) {
  expectCutReproducesTheRemainder("walk", 6.4);
}
TEST(Replan, CutPlanReproducesTheRemainderOfTheSteppingStones) {
  expectCutReproducesTheRemainder("stepping-stones", 6.3 + 0.8);  // double support [6.7, 7.4]
}

// A push: the state at t_k gets 1 m/s sideways and 0.4 m/s down. As a hard initial state the
// problem cannot be solved; as a penalty it is, starts near the pushed state and recovers; the
// penalty weight decides how near.
TEST(Replan, PushedInitialStateWithThePenaltySolves) {
  const Case c = testing::shippedCase("walk");
  const PlanResult full = planMomentum(c.plan, c.params);
  ASSERT_TRUE(full.success);
  const double t_cut = 6.4;
  const contact::ContactPlan cut = cutPlan(c.plan, t_cut);
  MomentumState pushed = full.trajectory.state(t_cut);
  pushed.l += c.params.mass * Eigen::Vector3d(0.0, 1.0, -0.4);
  PlannerParameters p = c.params;
  p.initial.state = pushed;
  PlanOptions opt;
  opt.warm_start = &full.trajectory;
  opt.warm_start_offset = t_cut;
  EXPECT_FALSE(planMomentum(cut, p, opt).success);
  p.initial.soft = true;
  const PlanResult soft = planMomentum(cut, p, opt);
  ASSERT_TRUE(soft.success) << toString(soft.status);
  EXPECT_EQ(soft.num_equalities, 9 * (soft.num_knots - 1) + 6);  // no rows fix x_0
  const MomentumState x0 = soft.trajectory.state(0.0);
  EXPECT_LT((x0.r - pushed.r).norm(), 0.01);
  // It starts closer to the pushed velocity than to the unpushed one.
  const Eigen::Vector3d v_push = pushed.l / c.params.mass, v0 = x0.l / c.params.mass;
  const Eigen::Vector3d v_orig = full.trajectory.state(t_cut).l / c.params.mass;
  EXPECT_LT((v0 - v_push).norm(), (v0 - v_orig).norm());
  EXPECT_LT(soft.trajectory.state(cut.duration).l.norm(), 1e-6 * c.params.mass);  // recovered
  // A heavier penalty gets nearer the pushed state.
  p.initial.linear_momentum_weight *= 100.0;
  const PlanResult stiff = planMomentum(cut, p, opt);
  ASSERT_TRUE(stiff.success);
  EXPECT_LT((stiff.trajectory.state(0.0).l / c.params.mass - v_push).norm(), (v0 - v_push).norm());
}

// Without the vertical-acceleration bound the jump's take-off and landing exceed 0.5 g; with it
// the bound is attained (it is what shapes them), and only the exempt segments next to the flight
// (free fall, and the unloading/loading ramps into and out of it) go beyond it.
TEST(Bounds, VerticalAccelerationBoundShapesTheJump) {
  Case c = testing::shippedCase("jump");
  const PlanResult bounded = planMomentum(c.plan, c.params);
  ASSERT_TRUE(bounded.success);
  EXPECT_NEAR(bounded.check.max_vertical_acceleration, 0.5 * 9.81, 1e-4);
  double all = 0.0;
  for (double t = 0.0; t <= c.plan.duration; t += 1e-3) {
    all = std::max(all, std::abs(bounded.trajectory.rate(t).l_dot.z() / c.params.mass));
  }
  EXPECT_NEAR(all, 9.81, 1e-6);  // free fall during the flight
  c.params.max_vertical_acceleration = 0.0;
  const PlanResult free = planMomentum(c.plan, c.params);
  ASSERT_TRUE(free.success);
  EXPECT_GT(free.check.max_vertical_acceleration, 0.5 * 9.81 + 0.5);
}

// The jump as it was before these bounds (0.3 s of flight) cannot be done at 0.5 g within the
// leg's stroke: it is reported infeasible, with the violated constraints named.
TEST(Bounds, TheJumpWithAFlightOf0_3sIsInfeasibleForTheHumanoid) {
  Case c = testing::shippedCase("jump");
  for (auto& e : c.plan.effectors) e.contacts[1].t_start = 1.8;
  const PlanResult r = planMomentum(c.plan, c.params);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible) << toString(r.status);
  EXPECT_FALSE(r.worst_constraints.empty());
  // Either bound alone admits it; the two together rule it out.
  const std::vector<LegLimits> legs = c.params.legs;
  c.params.legs.clear();
  EXPECT_TRUE(planMomentum(c.plan, c.params).success);
  c.params.legs = legs;
  c.params.max_vertical_acceleration = 0.0;
  EXPECT_TRUE(planMomentum(c.plan, c.params).success);
}

// The upper hip bound binds on the jump's take-off and landing: with the CoM reach bound alone
// (no legs), the plan puts the feet beyond 0.95 L from the hips.
TEST(Bounds, UpperHipBoundBindsOnTheJump) {
  Case c = testing::shippedCase("jump");
  const PlanResult hips = planMomentum(c.plan, c.params);
  ASSERT_TRUE(hips.success);
  const std::vector<LegLimits> legs = c.params.legs;
  c.params.legs.clear();
  const PlanResult reach = planMomentum(c.plan, c.params);
  ASSERT_TRUE(reach.success);
  c.params.legs = legs;
  const TrajectoryCheck chk = checkTrajectory(reach.trajectory, c.params);
  EXPECT_GT(chk.max_hip_distance_above, 0.01);
  EXPECT_LE(hips.check.max_hip_distance_above, 1e-4);
}

// The lower hip bound stops a crouch deeper than 0.6 L: standing still with a reference CoM 0.45 m
// above the soles (the hips would be 0.32 m above them), the hips stay 0.6 L above the soles.
TEST(Bounds, LowerHipBoundStopsADeepCrouch) {
  Case c = testing::yamlCase(testing::kStaticPlan);
  c.params.legs = testing::shippedCase("walk").params.legs;
  ASSERT_EQ(c.params.legs.size(), 2u);
  c.params.nominal_com_height = 0.45;
  c.plan.initial_com = Eigen::Vector3d(-0.02, 0.0, 0.75);
  const PlanResult r = planMomentum(c.plan, c.params);
  ASSERT_TRUE(r.success) << toString(r.status);
  const LegLimits& leg = c.params.legs[0];
  // At the knots, where it is enforced, the bound holds and is attained; between them the CoM
  // (a cubic) dips below it by O(h^2 |z''|), a few mm (the 1 kHz check tolerates 5 mm).
  double lowest_knot = INFINITY, lowest = INFINITY;
  for (double t : r.trajectory.knots()) {
    lowest_knot = std::min(lowest_knot, r.trajectory.state(t).r.z() + leg.hip_offset.z());
  }
  for (double t = 0.0; t <= c.plan.duration; t += 1e-3) {
    lowest = std::min(lowest, r.trajectory.state(t).r.z() + leg.hip_offset.z());
  }
  EXPECT_NEAR(lowest_knot, 0.6 * leg.length, 1e-6);
  EXPECT_GT(lowest, 0.6 * leg.length - 5e-3);
  EXPECT_LE(r.check.max_hip_distance_below, 5e-3);
  // Without legs the CoM goes down towards the reference (which starts at the initial CoM and
  // reaches 0.45 m at the end, there being no contact event before).
  c.params.legs.clear();
  const PlanResult free = planMomentum(c.plan, c.params);
  ASSERT_TRUE(free.success);
  EXPECT_LT(free.trajectory.state(c.plan.duration).r.z(),
            0.6 * leg.length - leg.hip_offset.z() - 0.05);
}

}  // namespace
}  // namespace mocca::centroidal
