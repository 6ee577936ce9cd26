// Step adjustment (docs/motion.md "Step adjustment"): the capture-point foothold shift against its
// closed form, its clamps (the longest move, the hip-distance ball, the lateral gap to the other
// foot, the least move), the level-plan rule; the swing's re-target (continuity of position,
// velocity and acceleration at the switch, the planned swing shifted onto the new target from the
// descent on, velocity against central differences, refusals that change nothing); and the
// Replanner moving the swinging foot's contact after a push on synthetic snapshots (the move's
// size, the follower's and the re-planner's plans, the swing reference continuous at the install,
// the touchdown judged against the moved contact, threaded and in-thread runs bit-identical).

#include "mocca/motion/step_adjustment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mocca/motion/plan_follower.hpp"
#include "mocca/motion/replanner.hpp"
#include "mocca/motion/swing_trajectory.hpp"
#include "support/walk_plan.hpp"

namespace mocca::motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

TEST(StepAdjustment, CapturePointShiftIsTheVelocityErrorOverOmegaHorizontal) {
  const double m = 80.0, h = 0.9, g = 9.81;
  const Vector3d dl(-24.0, 8.0, 5.0);  // [N·s]
  const Vector3d d = capturePointShift(dl, m, h, g);
  EXPECT_NEAR(d.x(), -24.0 / m / std::sqrt(g / h), 1e-15);
  EXPECT_NEAR(d.y(), 8.0 / m / std::sqrt(g / h), 1e-15);
  EXPECT_EQ(d.z(), 0.0);
  EXPECT_EQ(capturePointShift(dl, 0.0, h, g), Vector3d::Zero());
}

TEST(StepAdjustment, HipScaleStopsTheMoveOnTheBall) {
  const Vector3d p = Vector3d::Zero(), hip(0.0, 0.0, 0.8), shift(0.5, 0.0, 0.0);
  const double R = 0.85;
  const double s = hipShiftScale(p, shift, hip, R);
  EXPECT_NEAR(s, std::sqrt(R * R - 0.64) / 0.5, 1e-12);  // 0.64 + 0.25 s² = R²
  EXPECT_NEAR((p + s * shift - hip).norm(), R, 1e-12);
  EXPECT_EQ(hipShiftScale(p, 0.1 * shift, hip, R), 1.0);       // inside all the way
  EXPECT_EQ(hipShiftScale(p, shift, hip, 0.7), 0.0);           // outside already
  EXPECT_EQ(hipShiftScale(p, Vector3d::Zero(), hip, R), 1.0);  // no move
  EXPECT_NEAR(hipShiftScale(p, -shift, hip, R), s, 1e-12);     // symmetric
}

TEST(StepAdjustment, LateralScaleKeepsTheGapToTheOtherFoot) {
  contact::ContactSurface other;
  other.p_WC = Vector3d(0.0, 0.1, 0.0);
  const Vector3d p(0.0, -0.1, 0.0);
  EXPECT_NEAR(lateralShiftScale(p, Vector3d(0.0, 0.2, 0.0), other, 0.15), 0.25, 1e-12);
  EXPECT_EQ(lateralShiftScale(p, Vector3d(0.3, -0.2, 0.0), other, 0.15), 1.0);  // away
  EXPECT_EQ(lateralShiftScale(Vector3d(0, 0.0, 0), Vector3d(0, 0.1, 0), other, 0.15), 0.0);
  // The other foot yawed by 90° at the origin: its y axis is world −x, so lateral is along x.
  other.p_WC.setZero();
  other.R_WC = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d q(0.2, 0.0, 0.0);
  EXPECT_NEAR(lateralShiftScale(q, Vector3d(-0.2, 0.0, 0.0), other, 0.15), 0.25, 1e-12);
  EXPECT_EQ(lateralShiftScale(q, Vector3d(0.0, 0.2, 0.0), other, 0.15), 1.0);
}

struct WalkPlanned : mocca::test::WalkPlan {};

TEST(StepAdjustment, AdjustStepClampsLengthGapAndLeastMove) {
  WalkPlanned w;
  const contact::ContactPlan& plan = w.rp.plan;
  int right = -1;
  for (std::size_t e = 0; e < plan.effectors.size(); ++e)
    if (plan.effectors[e].name == "right_foot") right = static_cast<int>(e);
  ASSERT_GE(right, 0);
  const contact::ContactSurface& c = plan.effectors[right].contacts[1].surface;
  const Vector3d far_hip = c.p_WC + Vector3d(0, 0, 10.0);  // the hip bound does not bind
  StepAdjustmentParams p;
  Vector3d moved;
  // Backwards: shortened to max_shift_m, height unchanged.
  ASSERT_TRUE(
      adjustStep(plan, right, 1, Vector3d(-2 * p.max_shift_m, 0, 0.2), far_hip, 20.0, p, &moved));
  EXPECT_NEAR((moved - c.p_WC).x(), -p.max_shift_m, 1e-12);
  EXPECT_EQ(moved.y(), c.p_WC.y());
  EXPECT_EQ(moved.z(), c.p_WC.z());
  // Towards the left foot (y +0.1, half-widths 0.06, gap 0.03): centre distance at least 0.15 m.
  ASSERT_TRUE(adjustStep(plan, right, 1, Vector3d(0, 0.12, 0), far_hip, 20.0, p, &moved));
  const double y_left = plan.effectors[1 - right].contacts[0].surface.p_WC.y();
  EXPECT_NEAR(y_left - moved.y(), 0.15, 1e-12);
  // The hip ball: the move stops on |p − h| = max distance.
  const Vector3d hip = c.p_WC + Vector3d(0.1, 0, 0.8);
  const double R = (c.p_WC - hip).norm() + 0.02;
  ASSERT_TRUE(adjustStep(plan, right, 1, Vector3d(-0.14, 0, 0), hip, R, p, &moved));
  EXPECT_NEAR((moved - hip).norm(), R, 1e-12);
  EXPECT_LT(moved.x(), c.p_WC.x() - p.min_shift_m);
  // Shorter than min_shift_m: no move.
  EXPECT_FALSE(adjustStep(plan, right, 1, Vector3d(0.004, 0, 0), far_hip, 20.0, p, &moved));
  EXPECT_FALSE(adjustStep(plan, right, 99, Vector3d(0.1, 0, 0), far_hip, 20.0, p, &moved));
  // The level rule: the walk is level; a contact 1 cm up (a stone) is not.
  EXPECT_TRUE(levelPlan(plan, p));
  contact::ContactPlan stone = plan;
  stone.effectors[right].contacts[2].surface.p_WC.z() += 0.01;
  EXPECT_FALSE(levelPlan(stone, p));
}

// A walk swing: right foot from (0, −0.1, 0) at 2 s to (0.25, −0.1, 0) at 3 s over the ground.
SwingTrajectory walkSwing(std::vector<ObstacleBox> boxes = {groundBox()}) {
  SwingTrajectory s(SwingParams{}, std::move(boxes));
  const Matrix3d I = Matrix3d::Identity();
  EXPECT_EQ(s.plan(2.0, Vector3d(0, -0.1, 0), I, 3.0, Vector3d(0.25, -0.1, 0), I),
            SwingTrajectory::Status::kOk);
  return s;
}

TEST(SwingRetarget, ContinuousAtTheSwitchAndThePlannedDescentOntoTheNewTarget) {
  const SwingTrajectory old = walkSwing();
  SwingTrajectory s = old;
  const double ts = 2.55;
  const Vector3d target(0.16, -0.08, 0.0);
  ASSERT_TRUE(s.retarget(ts, target));
  EXPECT_EQ(s.retargets(), 1);
  EXPECT_LT((s.landingPosition() - target).norm(), 1e-15);
  // At the switch: the same position, velocity and acceleration (the blend's β, β', β'' = 0).
  const SwingSample a = old.evaluate(ts), b = s.evaluate(ts);
  EXPECT_EQ(a.p_W, b.p_W);
  EXPECT_EQ(a.V_W, b.V_W);
  EXPECT_EQ(a.A_W, b.A_W);
  // Before it: unchanged; 10 µs steps across it: no jump in position or velocity.
  EXPECT_EQ(old.evaluate(2.3).p_W, s.evaluate(2.3).p_W);
  for (double t = ts - 0.001; t < ts + 0.001; t += 1e-5) {
    const SwingSample u = s.evaluate(t), v = s.evaluate(t + 1e-5);
    EXPECT_LT((v.p_W - u.p_W).norm(), 1e-5 * 3.0) << t;
    EXPECT_LT((v.V_W - u.V_W).norm(), 1e-5 * 50.0) << t;
  }
  // From the descent's start: the planned swing shifted onto the new target.
  const Vector3d d = target - Vector3d(0.25, -0.1, 0);
  for (double t = s.descentStartTime(); t < s.holdTime() + 0.1; t += 0.01) {
    const SwingSample u = old.evaluate(t), v = s.evaluate(t);
    EXPECT_LT((v.p_W - (u.p_W + d)).norm(), 1e-12) << t;
    EXPECT_LT((v.V_W - u.V_W).norm(), 1e-12) << t;
    EXPECT_LT((v.A_W - u.A_W).norm(), 1e-9) << t;
  }
  // Velocity and acceleration against central differences through the blend.
  const double h = 1e-6;
  for (double t = ts + 0.005; t < s.descentStartTime(); t += 0.013) {
    const SwingSample m = s.evaluate(t), lo = s.evaluate(t - h), hi = s.evaluate(t + h);
    EXPECT_LT((m.V_W.head<3>() - (hi.p_W - lo.p_W) / (2 * h)).norm(), 1e-5) << t;
    EXPECT_LT((m.A_W.head<3>() - (hi.V_W.head<3>() - lo.V_W.head<3>()) / (2 * h)).norm(), 1e-3)
        << t;
  }
  EXPECT_GE(s.minClearance(), s.params().clearance);
  EXPECT_EQ(s.depthBelowSurface(Vector3d(0.16, -0.08, -0.01)), 0.01);
  // A second retarget stacks on the first (continuous at its own switch).
  SwingTrajectory s2 = s;
  ASSERT_TRUE(s2.retarget(2.65, Vector3d(0.12, -0.08, 0.0)));
  EXPECT_EQ(s.evaluate(2.65).p_W, s2.evaluate(2.65).p_W);
  EXPECT_EQ(s.evaluate(2.65).V_W, s2.evaluate(2.65).V_W);
  EXPECT_LT((s2.evaluate(3.0).p_W - (s.evaluate(3.0).p_W + Vector3d(-0.04, 0, 0))).norm(), 1e-12);
}

TEST(SwingRetarget, RefusedTooLateOrOntoAnObstacleChangesNothing) {
  SwingTrajectory s = walkSwing();
  const SwingSample before = s.evaluate(2.9);
  EXPECT_FALSE(s.retarget(s.descentStartTime() - 0.5 * SwingTrajectory::kMinRetargetTime,
                          Vector3d(0.16, -0.1, 0)));
  EXPECT_EQ(s.retargets(), 0);
  EXPECT_EQ(s.evaluate(2.9).p_W, before.p_W);
  // A 2 cm slab beside the landing sole (its edge 8 cm out): a descent onto it would not clear
  // it; a move 2 cm sideways does.
  const ObstacleBox slab = boxFromTop(Vector3d(0.25, -0.27, 0.02), Vector3d(0.15, 0.03, 0.01));
  SwingTrajectory t = walkSwing({groundBox(), slab});
  const Vector3d landing = t.landingPosition();
  EXPECT_FALSE(t.retarget(2.5, Vector3d(0.25, -0.27, 0)));
  EXPECT_EQ(t.landingPosition(), landing);
  EXPECT_EQ(t.retargets(), 0);
  EXPECT_TRUE(t.retarget(2.5, Vector3d(0.25, -0.12, 0)));
  EXPECT_FALSE(SwingTrajectory().retarget(0.5, Vector3d::Zero()));  // not planned (kInvalid)
}

// The walk followed with the re-planner (in-thread or threaded), the measured state the plan's
// plus a backward push of dl from 2.4 s (right foot in swing over [2, 3] s); the right foot lands
// on its (moved) contact from 2.99 s. Returns the swing references p_swing per tick.
struct PushedWalk : mocca::test::WalkPlan {
  std::vector<Vector3d> p_swing, v_swing;
  Vector3d first_move = Vector3d::Constant(NAN);  // the right contact's first moved position
  double t_first_move = -1.0;
  SwingSample before_install, at_install;

  void run(PlanFollower& f, Replanner& rep, const Vector3d& dl) {
    MotionOutput out = f.makeOutput();
    std::unique_ptr<feedback::MomentumFeedback> law;
    const Vector3d p0 = f.plan().effectors[f.effectorOf(right)].contacts[1].surface.p_WC;
    for (int k = 0; k <= 3200; ++k) {
      const double t = 1e-3 * k;
      const Vector3d target = f.plan().effectors[f.effectorOf(right)].contacts[1].surface.p_WC;
      const bool on_target = t >= 2.99;
      const double fz_right = t < 2.0 ? 0.4 * weight : (on_target ? 0.2 * weight : 0.0);
      setForce(right, fz_right);
      setForce(left, weight - fz_right);
      snap.time = t;
      snap.q = model.nominalConfiguration();
      if (on_target) snap.q.head<2>() += (target - p0 + Vector3d(0.25, 0, 0)).head<2>();
      data.update(snap.q, snap.v);
      const SwingTrajectory swing_before = f.swing(right);
      rep.beforeUpdate(t, &f, &law);
      f.update(snap, data, support, &out);
      ASSERT_EQ(out.failure, nullptr) << t;
      centroidal::MomentumState x = result.trajectory.state(t);
      if (t >= 2.4) x.l += dl;
      rep.afterUpdate(t, x, f);
      const Vector3d moved = f.plan().effectors[f.effectorOf(right)].contacts[1].surface.p_WC;
      if (t_first_move < 0.0 && moved != p0) {
        t_first_move = t;
        first_move = moved;
        before_install = swing_before.evaluate(t);
        at_install = f.swing(right).evaluate(t);
      }
      if (out.refs.contacts[right].has_swing && !out.refs.contacts[right].active) {
        p_swing.push_back(out.refs.contacts[right].p_swing);
        v_swing.push_back(out.refs.contacts[right].V_swing.head<3>());
      }
    }
  }
};

ReplanParams pushReplan(bool threaded) {
  ReplanParams p;
  p.step.enabled = true;
  p.rate_hz = 0.0;
  p.at_touchdown = p.at_liftoff = false;
  p.error_velocity_mps = 0.1;
  p.threaded = threaded;
  return p;
}

TEST(StepAdjustment, ReplannerMovesTheSwingingFootsContactByTheCapturePoint) {
  PushedWalk w;
  PlanFollower f = w.follower();
  Replanner rep(w.rp.plan, w.rp.params, pushReplan(false));
  const double m = w.result.trajectory.mass();
  const Vector3d dl(-0.3 * m, 0.0, 0.0);  // 0.3 m/s backwards
  w.run(f, rep, dl);
  ASSERT_GE(rep.stats().steps_moved, 1);
  // The first move: installed at 2.4 s + Δ, by the closed form (the error is dl exactly).
  EXPECT_NEAR(w.t_first_move, 2.45, 1e-9);
  const int e = f.effectorOf(w.right);
  const Vector3d p0 = w.rp.plan.effectors[e].contacts[1].surface.p_WC;
  const Vector3d expected =
      p0 + capturePointShift(dl, m, w.rp.params.nominal_com_height, -w.rp.params.gravity.z());
  EXPECT_LT((w.first_move - expected).norm(), 1e-12);
  EXPECT_LT(w.first_move.x(), p0.x() - 0.08);
  // The swing reference continuous at the install; the follower's and re-planner's plans agree.
  EXPECT_EQ(w.before_install.p_W, w.at_install.p_W);
  EXPECT_EQ(w.before_install.V_W, w.at_install.V_W);
  double max_dp = 0.0, max_dv = 0.0;
  for (std::size_t k = 1; k < w.p_swing.size(); ++k) {
    max_dp = std::max(max_dp, (w.p_swing[k] - w.p_swing[k - 1]).norm());
    max_dv = std::max(max_dv, (w.v_swing[k] - w.v_swing[k - 1]).norm());
  }
  EXPECT_LT(max_dp, 2e-3);  // [m per ms]
  EXPECT_LT(max_dv, 0.05);  // [m/s per ms]
  const Vector3d moved = f.plan().effectors[e].contacts[1].surface.p_WC;
  EXPECT_EQ(rep.plan().effectors[e].contacts[1].surface.p_WC, moved);
  EXPECT_LT((f.swing(w.right).landingPosition() - moved).norm(), 1e-12);
  // The touchdown on the moved contact: reached, placement judged against it.
  const ContactOutcome& o = f.outcomes()[w.right][1];
  EXPECT_TRUE(o.reached);
  EXPECT_LT(o.position_error_m, 1e-6);
  // Every other contact where it was.
  for (std::size_t k = 2; k < f.plan().effectors[e].contacts.size(); ++k) {
    EXPECT_EQ(f.plan().effectors[e].contacts[k].surface.p_WC,
              w.rp.plan.effectors[e].contacts[k].surface.p_WC);
  }
}

TEST(StepAdjustment, ThreadedAndInThreadRunsAreBitIdentical) {
  PushedWalk a, b;
  PlanFollower fa = a.follower(), fb = b.follower();
  Replanner ra(a.rp.plan, a.rp.params, pushReplan(true));
  Replanner rb(b.rp.plan, b.rp.params, pushReplan(false));
  const Vector3d dl(-0.3 * a.result.trajectory.mass(), 0.1 * a.result.trajectory.mass(), 0.0);
  a.run(fa, ra, dl);
  b.run(fb, rb, dl);
  ASSERT_GE(ra.stats().steps_moved, 1);
  EXPECT_EQ(ra.stats().steps_moved, rb.stats().steps_moved);
  ASSERT_EQ(a.p_swing.size(), b.p_swing.size());
  for (std::size_t k = 0; k < a.p_swing.size(); ++k) ASSERT_EQ(a.p_swing[k], b.p_swing[k]) << k;
}

TEST(StepAdjustment, NoMoveOnAPlanThatIsNotLevelOrWhenDisabled) {
  for (int variant = 0; variant < 2; ++variant) {
    PushedWalk w;
    ReplanParams p = pushReplan(false);
    if (variant == 0) p.step.enabled = false;
    if (variant == 1) p.step.level_tolerance_m = -1.0;  // no plan is level
    PlanFollower f = w.follower();
    Replanner rep(w.rp.plan, w.rp.params, p);
    w.run(f, rep, Vector3d(-0.3 * w.result.trajectory.mass(), 0.0, 0.0));
    EXPECT_GE(rep.stats().installed, 1);
    EXPECT_EQ(rep.stats().steps_moved, 0);
    EXPECT_EQ(w.t_first_move, -1.0);
  }
}

}  // namespace
}  // namespace mocca::motion
