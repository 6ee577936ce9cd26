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

// Cut just after a touchdown (the walk's left foot lands at 16.0 s; its load ramps up over the
// first knot interval): the cut plan's own reference, smoothed over a window truncated at the cut,
// lies ahead of the full plan's, and the landing contact's wrench at t = 0 is free, so the re-plan
// jumps (over 100 N sideways, the new contact loaded at once). Tracking the full plan's reference
// from the cut on (PlannerParameters::reference, CentroidalReference::shifted) and starting the
// contacts in progress from the full plan's wrenches (InitialStateOptions::wrenches), it continues
// the full plan.
TEST(Replan, TheFullPlansReferenceAndWrenchesContinueAPlanCutAfterATouchdown) {
  const Case c = testing::shippedCase("walk");
  const PlanResult full = planMomentum(c.plan, c.params);
  ASSERT_TRUE(full.success);
  const double t_cut = 16.05;
  const contact::ContactPlan cut = cutPlan(c.plan, t_cut);
  PlannerParameters p = c.params;
  p.initial.state = full.trajectory.state(t_cut);
  p.initial.soft = true;
  PlanOptions opt;
  opt.warm_start = &full.trajectory;
  opt.warm_start_offset = t_cut;
  // The largest wrench difference to the full plan at t = 0 and over [0, 0.5] s [N].
  auto wrenchJump = [&](const PlanResult& r, double until) {
    double d = 0.0;
    for (double t = 0.0; t <= until + 1e-12; t += 0.01) {
      for (std::size_t j = 0; j < r.trajectory.phases().size(); ++j) {
        const ContactPhase& ph = r.trajectory.phases()[j];
        if (t < ph.t_start || t > ph.t_end) continue;
        const int jf = full.trajectory.activePhase(ph.effector, t + t_cut);
        if (jf < 0) continue;
        d = std::max(d, (r.trajectory.wrench(static_cast<int>(j), t).head<3>() -
                         full.trajectory.wrench(jf, t + t_cut).head<3>())
                            .norm());
      }
    }
    return d;
  };
  const PlanResult plain = planMomentum(cut, p, opt);
  ASSERT_TRUE(plain.success);
  EXPECT_GT(wrenchJump(plain, 0.0), 100.0);
  p.reference = std::make_shared<CentroidalReference>(c.plan, p.mass, p.nominal_com_height,
                                                      p.reference_smoothing);
  p.reference_offset = t_cut;
  for (std::size_t e = 0; e < cut.effectors.size(); ++e) {
    const int j = full.trajectory.activePhase(static_cast<int>(e), t_cut);
    ASSERT_GE(j, 0);  // both feet carry load at the cut
    p.initial.wrenches.push_back({static_cast<int>(e), 0, full.trajectory.wrench(j, t_cut)});
  }
  const PlanResult cont = planMomentum(cut, p, opt);
  ASSERT_TRUE(cont.success);
  EXPECT_LT(wrenchJump(cont, 0.0), 1.0);
  EXPECT_LT(wrenchJump(cont, 0.5), 0.15 * c.params.mass * 9.81);
  double dr = 0.0;
  for (double t = 0.0; t <= 2.0; t += 0.01) {
    dr = std::max(dr, (cont.trajectory.state(t).r - full.trajectory.state(t + t_cut).r).norm());
  }
  EXPECT_LT(dr, 2e-3);  // [m]
  // The shifted reference is the full one, moved in time.
  const CentroidalReference ref(c.plan, p.mass, p.nominal_com_height, p.reference_smoothing);
  EXPECT_EQ(ref.shifted(t_cut).com(0.3), ref.com(t_cut + 0.3));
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
