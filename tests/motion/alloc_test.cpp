// The motion layer's per-tick calls allocate nothing: SwingTrajectory::plan() and evaluate(),
// ContactTracker::update() and PlanClock::update(), Standing::update() and SingleLeg::update()
// with applyFeedback() (PD and stationary LQR), and SupportEstimator::update() (malloc, calloc,
// realloc and operator new counted: support/alloc_counter.hpp).

#include <gtest/gtest.h>

#include "generator_fixture.hpp"
#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/feedback/lqr.hpp"
#include "mocca/motion/contact_events.hpp"
#include "mocca/motion/plan_follower.hpp"
#include "mocca/motion/replanner.hpp"
#include "mocca/motion/single_leg.hpp"
#include "mocca/motion/standing.hpp"
#include "mocca/motion/support_estimator.hpp"
#include "mocca/motion/swing_trajectory.hpp"
#include "mocca/robot/robot_data.hpp"
#include "support/alloc_counter.hpp"
#include "support/walk_plan.hpp"

namespace mocca::motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

TEST(MotionAllocation, SwingPlanAndEvaluateAllocateNothing) {
  const Vector3d p0(0, 0, 0.1), p1(0.5, 0.05, 0.2);
  const Matrix3d R0 = Matrix3d::Identity(), R1 = contact::rotationFromRpy(0.2, -0.3, 0.1);
  std::vector<ObstacleBox> boxes{groundBox(), boxFromTop(p0, Vector3d(0.15, 0.1, 0.1)),
                                 boxFromTop(p1, Vector3d(0.15, 0.1, 0.15), R1),
                                 boxFromTop(Vector3d(0.25, 0, 0.25), Vector3d(0.05, 0.2, 0.1))};
  SwingTrajectory traj({}, boxes);
  SwingSample s;
  double sum = 0.0;
  long count = 0;
  {
    test::AllocationCounter counter;
    traj.plan(0.0, p0, R0, 0.7, p1, R1);
    for (double t = 0.0; t < 1.0; t += 0.001) {
      traj.evaluate(t, s);
      sum += s.p_W.sum() + s.V_W.sum() + s.A_W.sum() + s.R_W.sum() + traj.depthBelowSurface(t);
    }
    count = counter.count();
  }
  EXPECT_EQ(traj.status(), SwingTrajectory::Status::kOk);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(count, 0);
}

TEST(MotionAllocation, ContactTrackerAndClockAllocateNothing) {
  ContactEventParams params;
  params.weight = 700.0;
  ContactTracker tracker(params);
  tracker.reset(ContactPhaseState::kLoaded, 0);
  PlanClock clock;
  PlannedContact c;
  c.t_start = 0.0;
  c.t_end = 0.5;
  Vector6 w = Vector6::Zero();
  double sum = 0.0;
  long count = 0;
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 1500; ++k) {
      const double t = 0.001 * k;
      const double tp = clock.update(t, tracker.awaitingTouchdown() ? 1.0 : 1e9);
      if (tracker.contact() == 1) {
        c.t_start = 1.0;
        c.t_end = 2.0;
      }
      w(2) = (t < 0.5 || t > 1.1) ? 350.0 : 0.0;
      const auto st = tracker.update(t, tp, w, Vector3d::Zero(), Matrix3d::Identity(), c);
      sum += st.max_normal_force;
    }
    count = counter.count();
  }
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(tracker.state(), ContactPhaseState::kLoaded);
  EXPECT_EQ(count, 0);
}

TEST(MotionAllocation, SoleConformerAllocatesNothing) {
  SoleConformer c(ConformParams{}, 700.0);
  Vector6 w = Vector6::Zero();
  double sum = 0.0;
  long count = 0;
  {
    test::AllocationCounter counter;
    c.start(0.0, Vector3d::Zero(), Matrix3d::Identity(), Eigen::Vector2d(0.11, 0.06));
    for (int k = 1; k < 500; ++k) {
      // The heel edge loaded for 50 ms, then unloaded (turning and pressing), then flat.
      w(2) = k < 50 ? 35.0 : (k < 300 ? 0.0 : 200.0);
      w(4) = k < 50 ? 0.11 * w(2) : 0.0;
      c.update(0.001 * k, w, c.targetPosition(), c.targetRotation(), Vector6::Zero());
      sum += c.twist().sum() + c.acceleration().sum() + c.displacement().matrix().sum();
    }
    count = counter.count();
  }
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_FALSE(c.conforming());  // settled
  EXPECT_EQ(count, 0);
}

// PlanFollower::update() over plans/walk.yaml's first right step, synthetic wrenches: double
// support, lift-off (the swing is planned inside update()), swing, touchdown.
TEST(MotionAllocation, PlanFollowerUpdateAllocatesNothing) {
  test::WalkPlan walk;  // tests/support/walk_plan.hpp
  ASSERT_TRUE(walk.result.success);
  const robot::RobotModel& model = walk.model;
  robot::RobotData& data = walk.data;
  const ContactSlots& slots = walk.slots;
  PlanFollower f = walk.follower();
  MotionOutput out = f.makeOutput();
  robot::SensorSnapshot snap(model);
  const std::vector<SupportMotion> support(2);
  const double weight = model.totalMass() * -model.gravity().z();
  const int right = model.frames()[slots.frame[0]].name == "right_foot" ? 0 : 1;
  long count = 0;
  int events = 0;
  for (int k = 0; k <= 3100; ++k) {
    const double t = 1e-3 * k;
    const double fz = t < 2.0 ? 0.4 * weight : (t >= 2.99 ? 0.2 * weight : 0.0);
    snap.time = t;
    snap.q = model.nominalConfiguration();
    if (t >= 2.99) snap.q[0] += 0.25;  // the right sole on its next contact
    data.update(snap.q, snap.v);
    snap.feet[slots.foot[right]].wrench_S[2] = fz;
    snap.feet[slots.foot[1 - right]].wrench_S[2] = weight - fz;
    const bool was_active = out.refs.contacts[right].active;
    {
      test::AllocationCounter counter;
      f.update(snap, data, support, &out);
      count += counter.count();
    }
    if (was_active != out.refs.contacts[right].active) ++events;
    ASSERT_EQ(out.failure, nullptr);
  }
  EXPECT_EQ(events, 2);  // released at the contact end, active again at the touchdown
  EXPECT_TRUE(f.outcomes()[right][1].reached);
  EXPECT_EQ(count, 0);
}

// Re-planning on the 1 kHz path: Replanner::beforeUpdate (the install: waiting for the worker,
// swapping the trajectory and the time-varying LQR) and afterUpdate (the request), with
// PlanFollower::update and applyFeedback, allocate nothing on the control thread (the worker
// thread's solves allocate, off the path: counted on this thread only).
TEST(MotionAllocation, ReplanRequestAndInstallAllocateNothing) {
  test::WalkPlan walk;  // tests/support/walk_plan.hpp
  ASSERT_TRUE(walk.result.success);
  const robot::RobotModel& model = walk.model;
  robot::RobotData& data = walk.data;
  const centroidal::PlanResult& result = walk.result;
  PlanFollower f = walk.follower();
  const feedback::LqrCost cost;
  std::unique_ptr<feedback::MomentumFeedback> law =
      std::make_unique<feedback::TimeVaryingLqr>(result.trajectory, cost);
  ReplanParams p;
  p.rate_hz = 4.0;
  Replanner rep(walk.rp.plan, walk.rp.params, p, cost);
  MotionOutput out = f.makeOutput();
  feedback::FeedbackOutput fb;
  robot::SensorSnapshot snap(model);
  snap.q = model.nominalConfiguration();
  const std::vector<SupportMotion> support(2);
  const double weight = model.totalMass() * -model.gravity().z();
  for (auto& foot : snap.feet) foot.wrench_S[2] = 0.5 * weight;
  long count = 0;
  for (int k = 0; k <= 1100; ++k) {
    const double t = 1e-3 * k;
    snap.time = t;
    const centroidal::MomentumState x = result.trajectory.state(t);
    {
      test::AllocationCounter counter(test::kThisThread);
      rep.beforeUpdate(t, &f, &law);
      f.update(snap, data, support, &out);
      rep.afterUpdate(t, x, f);
      applyFeedback(*law, f.trajectoryTime(), data, &fb, &out);
      count += counter.count();
    }
    ASSERT_EQ(out.failure, nullptr);
  }
  EXPECT_EQ(rep.stats().installed, 4);  // requested at 0.25, 0.5, 0.75, 1.0 s
  EXPECT_EQ(rep.stats().failed, 0);
  EXPECT_GT(rep.stats().lqr_ms_max, 0.0);
  EXPECT_EQ(count, 0);
}

// Every phase of SingleLeg (shift, unload, hold, lift-off, lift, swing) and Standing on a moving
// support, each followed by applyFeedback with the PD and the stationary LQR.
TEST(MotionAllocation, GeneratorUpdateAndFeedbackAllocateNothing) {
  const auto& m = fixture::humanoid();
  fixture::StandingState st(300.0);
  const ContactSlots slots = ContactSlots::of(m, fixture::footFrames({0, 1}));
  Standing standing(m, slots, st.data);
  SingleLeg leg(m, slots, SingleLegParams{}, 0, st.data);
  MotionOutput out_s = standing.makeOutput(), out_l = leg.makeOutput();
  std::vector<SupportMotion> support(2);
  for (auto& s : support) s.V[0] = 0.1;
  const feedback::MomentumPd pd(m.totalMass(), Vector3d(40, 40, 40), Vector3d(12, 12, 12),
                                Vector3d(4, 4, 4));
  std::vector<contact::ContactSurface> soles(2);
  standing.update(st.sensors, st.data, support, &out_s);
  for (int c = 0; c < 2; ++c) soles[c] = out_s.contacts[c].surface;
  const feedback::StationaryLqr lqr(m.totalMass(), st.data.com(), soles, feedback::LqrCost{},
                                    {0.25, 0.1}, m.gravity());
  feedback::FeedbackOutput scratch;
  double sum = 0.0;
  long count = 0;
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 5000; ++k) {
      st.sensors.time = 0.001 * k;
      for (auto& s : support) s.X.translation().x() = 0.1 * st.sensors.time;
      standing.update(st.sensors, st.data, support, &out_s);
      applyFeedback(k % 2 ? static_cast<const feedback::MomentumFeedback&>(pd) : lqr,
                    st.sensors.time, st.data, &scratch, &out_s);
      leg.update(st.sensors, st.data, support, &out_l);
      applyFeedback(k % 2 ? static_cast<const feedback::MomentumFeedback&>(lqr) : pd,
                    st.sensors.time, st.data, &scratch, &out_l);
      sum += out_s.refs.momentum_rate.sum() + out_l.refs.momentum_rate.sum() +
             out_l.refs.contacts[1].p_swing.sum() + out_l.swing_error_m;
    }
    count = counter.count();
  }
  EXPECT_TRUE(out_l.swing_tracked);  // the swing was reached
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(count, 0);
}

TEST(MotionAllocation, SupportEstimatorUpdateAllocatesNothing) {
  const auto& m = fixture::humanoid();
  fixture::StandingState st(300.0);
  const ContactSlots slots = ContactSlots::of(m, fixture::footFrames({0, 1}));
  SupportEstimator est(slots, 0.001);
  References refs;
  refs.contacts.resize(2);
  std::vector<SupportMotion> support(2);
  double sum = 0.0;
  long count = 0;
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 2000; ++k) {
      st.sensors.time = 0.001 * k;
      st.sensors.v[0] = 0.1 * std::sin(0.01 * k);
      st.sensors.v[4] = 0.05;
      st.sensors.feet[0].contacts = k % 300 < 150 ? 4 : 0;  // a sole lifting and landing
      st.data.update(st.sensors.q, st.sensors.v);
      est.update(st.sensors, st.data, refs, support);
      sum += support[0].X.translation().sum() + support[1].A.sum();
    }
    count = counter.count();
  }
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(count, 0);
}

}  // namespace
}  // namespace mocca::motion
