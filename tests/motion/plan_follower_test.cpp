// motion::PlanFollower on synthetic sensor snapshots (no simulation): plans/walk.yaml planned for
// the shipped humanoid at its nominal posture; the feet's measured wrenches are set by hand and
// a touchdown on target is made by moving the floating base so that the swing sole lies on its
// next contact. Checks: the momentum reference against the trajectory (its rate computed
// independently of MomentumTrajectory::rate), the planned wrenches against Eq. 1 (Σ G u* + m g
// = ḣ*), the contact schedule through a lift-off, swing and touchdown (events, bounds, swing
// references, outcomes), the failures (stumble, late touchdown) and name mismatches (no allocation
// per tick: alloc_test.cpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/motion/plan_follower.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"
#include "support/robots.hpp"
#include "support/walk_plan.hpp"

namespace mocca::motion {
namespace {

using Eigen::Vector3d;

// The walk planned for the humanoid at rest in its nominal posture (tests/support/walk_plan.hpp).
struct Walk : mocca::test::WalkPlan {
  // One tick at time t with the base shifted by dx along x.
  void tick(PlanFollower& f, MotionOutput& out, double t, double dx = 0.0) {
    snap.time = t;
    snap.q = model.nominalConfiguration();
    snap.q[0] += dx;
    data.update(snap.q, snap.v);
    f.update(snap, data, support, &out);
  }
};

TEST(PlanFollower, MomentumReferenceIsThePlansStateRateAndWrenches) {
  Walk w;
  ASSERT_TRUE(w.result.success);
  PlanFollower f = w.follower();
  MotionOutput out = f.makeOutput();
  const auto& traj = w.result.trajectory;
  const double m = traj.mass();
  for (double t : {0.0, 0.5, 1.7, 1.95}) {
    w.setForce(w.left, 0.5 * w.weight);
    w.setForce(w.right, 0.5 * w.weight);
    w.tick(f, out, t);
    ASSERT_EQ(out.failure, nullptr);
    EXPECT_NEAR(f.planTime(), t, 1e-12);
    const auto x = traj.state(t);
    EXPECT_LT((out.momentum.state.r - x.r).norm(), 1e-12);
    EXPECT_LT((out.momentum.state.l - x.l).norm(), 1e-12);
    const auto rate = traj.rate(t);  // allocating reference
    EXPECT_LT((out.momentum.rate.head<3>() - rate.l_dot).norm(), 1e-9) << t;
    EXPECT_LT((out.momentum.rate.tail<3>() - rate.kappa_dot).norm(), 1e-9) << t;
    // Eq. 1 through the planned wrenches at the measured soles: Σ G u* + m g = ḣ*.
    Eigen::Matrix<double, 6, 1> h = Eigen::Matrix<double, 6, 1>::Zero();
    h.head<3>() = m * traj.gravity();
    for (int s = 0; s < 2; ++s) {
      EXPECT_TRUE(out.refs.contacts[s].active);
      EXPECT_FALSE(out.refs.contacts[s].has_swing);
      ASSERT_TRUE(out.refs.contacts[s].has_preferred);
      // The preferred wrench is the plan's, its CoP kept preferred_cop_margin inside the sole.
      const auto& pref = out.refs.contacts[s].preferred;
      const auto& u = out.momentum.wrench_C[s];
      EXPECT_EQ(pref.head<3>(), u.head<3>());
      EXPECT_EQ(pref(5), u(5));
      const Eigen::Vector2d he = w.model.frames()[w.slots.frame[s]].half_extents;
      const double inset = PlanFollowerParams{}.preferred_cop_margin;
      EXPECT_NEAR(pref(3), std::clamp(u(3), -(he.y() - inset) * u(2), (he.y() - inset) * u(2)),
                  1e-12);
      EXPECT_NEAR(pref(4), std::clamp(u(4), -(he.x() - inset) * u(2), (he.x() - inset) * u(2)),
                  1e-12);
      const auto& c = out.contacts[s].surface;
      const Vector3d f_W = c.R_WC * out.momentum.wrench_C[s].head<3>();
      h.head<3>() += f_W;
      h.tail<3>() += (c.p_WC - x.r).cross(f_W) + c.R_WC * out.momentum.wrench_C[s].tail<3>();
    }
    EXPECT_LT((h - out.momentum.rate).norm(), 1e-6 * w.weight) << t;
    // The normal-force bound follows the plan's f_z* plus the margin (one weight).
    const double fz_left = out.momentum.wrench_C[w.left][2];
    EXPECT_GE(out.refs.contacts[w.left].max_normal_force, fz_left - 1e-9);
    // Level base (yaw 0 throughout), nominal posture.
    EXPECT_LT((out.refs.R_base - w.data.rotation(w.model.baseFrame())).norm(), 1e-12);
    ASSERT_EQ(out.refs.q_posture.size(), w.model.na());
  }
}

// Right foot: contact 0 on [0, 2], lift-off, swing, contact 1 from t = 3 at x + 0.25 m.
TEST(PlanFollower, LiftOffSwingAndTouchdownOnTarget) {
  Walk w;
  PlanFollower f = w.follower();
  MotionOutput out = f.makeOutput();
  bool lifted = false, landed = false;
  double t_lift = 0.0, t_land = 0.0, last_bound = 0.0, max_bound_step = 0.0;
  double apex = 0.0;
  for (int k = 0; k <= 3200; ++k) {
    const double t = 1e-3 * k;
    const bool on_target = t >= 2.99;
    // The right foot carries weight until the plan's contact end, none in the swing, and
    // touches its next contact from 2.99 s (the base moved by the step: the sole is on target).
    const double fz_right = t < 2.0 ? 0.4 * w.weight : (on_target ? 0.2 * w.weight : 0.0);
    w.setForce(w.right, fz_right);
    w.setForce(w.left, w.weight - fz_right);
    w.tick(f, out, t, on_target ? 0.25 : 0.0);
    ASSERT_EQ(out.failure, nullptr) << t;
    const auto& cr = out.refs.contacts[w.right];
    if (!lifted && f.tracker(w.right).contact() == 1) {
      lifted = true;
      t_lift = t;
      EXPECT_NEAR(f.swing(w.right).touchdownTime(), 3.0, 2e-3);
    }
    if (lifted && !landed && cr.active) {
      landed = true;
      t_land = t;
      last_bound = cr.max_normal_force;
    }
    if (lifted && !landed) {  // until the touchdown tick
      EXPECT_FALSE(cr.active);
      EXPECT_TRUE(cr.has_swing);
      apex = std::max(apex, cr.p_swing.z());
    }
    if (landed) {
      max_bound_step = std::max(max_bound_step, std::abs(cr.max_normal_force - last_bound));
      last_bound = cr.max_normal_force;
    }
  }
  ASSERT_TRUE(lifted);
  ASSERT_TRUE(landed);
  EXPECT_NEAR(t_lift, 2.002, 1.5e-3);  // the third tick below 1 % m g from the contact end
  EXPECT_NEAR(t_land, 2.992, 1.5e-3);  // the third tick above 3 % m g
  EXPECT_GT(apex, 0.05);               // min_lift above the ground at least
  // The bound ramps from 0 over 50 ms: no jump (at most 1.875 (f* + margin)/ramp per ms).
  EXPECT_LT(max_bound_step, 1.875 * 2.0 * w.weight / 0.05 * 1e-3 + 1.0);
  const auto& o = f.outcomes()[w.right][1];
  EXPECT_TRUE(o.reached);
  EXPECT_LT(o.position_error_m, 1e-6);
  EXPECT_LT(o.angle_error_rad, 1e-6);
  EXPECT_NEAR(o.offset_s, 2.992 - 3.0, 1.5e-3);  // early
  EXPECT_FALSE(f.outcomes()[w.right][2].reached);
}

TEST(PlanFollower, ForceOffTargetIsAStumble) {
  Walk w;
  PlanFollower f = w.follower();
  MotionOutput out = f.makeOutput();
  const char* failure = nullptr;
  for (int k = 0; k <= 2600 && failure == nullptr; ++k) {
    const double t = 1e-3 * k;
    // The swing foot feels a force at 2.5 s while 0.25 m short of its next contact.
    w.setForce(w.right, t < 2.0 || t >= 2.5 ? 0.2 * w.weight : 0.0);
    w.setForce(w.left, 0.8 * w.weight);
    w.tick(f, out, t);
    failure = out.failure;
  }
  ASSERT_NE(failure, nullptr);
  EXPECT_NE(std::strstr(failure, "stumble"), nullptr) << failure;
}

TEST(PlanFollower, NoTouchdownHoldsThePlanThenFails) {
  Walk w;
  PlanFollower f = w.follower();
  MotionOutput out = f.makeOutput();
  const char* failure = nullptr;
  double t_fail = 0.0, tp_max = 0.0;
  for (int k = 0; k <= 4000 && failure == nullptr; ++k) {
    const double t = 1e-3 * k;
    w.setForce(w.right, t < 2.0 ? 0.4 * w.weight : 0.0);
    w.setForce(w.left, 0.6 * w.weight);
    w.tick(f, out, t);
    tp_max = std::max(tp_max, f.planTime());
    failure = out.failure;
    t_fail = t;
  }
  ASSERT_NE(failure, nullptr);
  EXPECT_NE(std::strstr(failure, "late touchdown"), nullptr) << failure;
  EXPECT_NEAR(tp_max, 3.0, 1e-9);  // held at the awaited contact's start
  EXPECT_NEAR(t_fail, 3.2, 2e-3);  // after max_hold_s
}

// A late touchdown: while the clock is held at the awaited contact's start t_h = 3 s, the CoM
// reference goes on with the plan's velocity and acceleration at t_h; after the touchdown the
// offset returns to zero over hold_recovery_s, continuously (r and l).
TEST(PlanFollower, AHeldClockMovesTheComReferenceOnThenBackToThePlan) {
  Walk w;
  PlanFollowerParams params;
  params.hold_recovery_s = 0.5;  // over before the left foot's next lift-off
  PlanFollower f(w.model, w.slots, w.rp.plan, w.result.trajectory, {groundBox()}, w.data, params);
  MotionOutput out = f.makeOutput();
  const auto& traj = w.result.trajectory;
  const double m = traj.mass();
  const auto x_h = traj.state(3.0);
  const Vector3d a_h = traj.rate(3.0).l_dot / m;
  const double T = params.hold_recovery_s;
  const double t_touch = 3.1;  // force on target from here: the hold ends at once
  Vector3d r_prev = Vector3d::Zero(), l_prev = Vector3d::Zero();
  double max_r_step = 0.0, max_l_step = 0.0, t_first_late = -1.0;
  for (int k = 0; k <= 3800; ++k) {
    const double t = 1e-3 * k;
    const bool on_target = t >= t_touch;
    const double fz_right = t < 2.0 ? 0.4 * w.weight : (on_target ? 0.2 * w.weight : 0.0);
    w.setForce(w.right, fz_right);
    w.setForce(w.left, w.weight - fz_right);
    w.tick(f, out, t, on_target ? 0.25 : 0.0);
    ASSERT_EQ(out.failure, nullptr) << t;
    const auto& ref = out.momentum.state;
    if (f.clockHeld()) {
      if (t_first_late < 0.0) t_first_late = t;
      const double tau = t - 3.0;  // the plan reached 3.0 s at t = 3.0 (no earlier hold)
      EXPECT_NEAR(f.planTime(), 3.0, 1e-9);
      EXPECT_LT((ref.r - (x_h.r + x_h.l / m * tau + 0.5 * a_h * tau * tau)).norm(), 1e-9) << t;
      EXPECT_LT((ref.l - (x_h.l + m * a_h * tau)).norm(), 1e-9) << t;
    }
    if (k > 2900) {
      max_r_step = std::max(max_r_step, (ref.r - r_prev).norm());
      max_l_step = std::max(max_l_step, (ref.l - l_prev).norm());
    }
    r_prev = ref.r;
    l_prev = ref.l;
  }
  EXPECT_NEAR(t_first_late, 3.001, 1.5e-3);
  // Back on the plan (its clock 0.1 s behind) once the return is over.
  const auto x_end = traj.state(f.planTime());
  EXPECT_LT((out.momentum.state.r - x_end.r).norm(), 1e-9);
  EXPECT_LT((out.momentum.state.l - x_end.l).norm(), 1e-9);
  EXPECT_GT(3.8 - t_touch, T);
  // No jump at the hold's start or end (a jump back to the plan would be the offset itself,
  // |v| · 0.1 s ≈ cm in r and m |a| · 0.1 s in l): per 1 ms r moves < 1 mm, l < 1 N·s.
  EXPECT_GT((x_h.l / m * 0.1).norm(), 5e-3);
  EXPECT_LT(max_r_step, 1e-3);
  EXPECT_LT(max_l_step, 1.0);
}

TEST(PlanFollower, EffectorsMustBeTheControllersContacts) {
  Walk w;
  contact::ContactPlan renamed = w.rp.plan;
  renamed.effectors[0].name = "left_hand";
  EXPECT_THROW(PlanFollower(w.model, w.slots, renamed, w.result.trajectory, {}, w.data),
               InputError);
  // One slot only (the controller manages the left foot): the right effector names no slot.
  const int left_frame = w.slots.frame[w.left];
  const ContactSlots one = ContactSlots::of(w.model, std::span<const int>(&left_frame, 1));
  EXPECT_THROW(PlanFollower(w.model, one, w.rp.plan, w.result.trajectory, {}, w.data), InputError);
}

}  // namespace
}  // namespace mocca::motion
