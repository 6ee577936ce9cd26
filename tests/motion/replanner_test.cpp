// motion::Replanner and PlanFollower::replaceTrajectory on synthetic snapshots (no simulation):
// plans/walk.yaml planned for the humanoid at its nominal posture, both feet loaded, the measured
// state the plan's own (an unperturbed robot) or a pushed one. Checks: the install happens at
// exactly t_k + Δ with the trajectory planned on the plan cut at t_p + Δ; the reference does not
// jump at the install; the threaded and the in-thread solves give bit-identical references; a
// failed re-plan keeps the previous plan and is counted; a trajectory whose phases are not the
// cut plan's is refused; a re-plan from a pushed state keeps its CoP inside the soles shrunk by
// the controller's CoP margin (no allocation per tick: alloc_test.cpp).

#include <gtest/gtest.h>

#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/motion/plan_follower.hpp"
#include "mocca/motion/replanner.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"
#include "support/robots.hpp"
#include "support/walk_plan.hpp"

namespace mocca::motion {
namespace {

// plans/walk.yaml for the humanoid (tests/support/walk_plan.hpp), each foot carrying half the
// weight; its first 2 s are double support.
struct Walk : mocca::test::WalkPlan {
  Walk() {
    for (auto& f : snap.feet) {
      f.wrench_S.setZero();
      f.wrench_S[2] = 0.5 * weight;
    }
  }
};

struct Tick {
  double t;
  feedback::MomentumReference ref;
};

// Ticks 0 … n at 1 kHz with the replanner; the measured state is the plan's (+ dl on l from
// t_push on). Returns the references.
std::vector<Tick> run(Walk& w, PlanFollower& f, Replanner& rep, int n, double t_push = 1e9,
                      const Eigen::Vector3d& dl = Eigen::Vector3d::Zero()) {
  MotionOutput out = f.makeOutput();
  std::unique_ptr<feedback::MomentumFeedback> law;
  std::vector<Tick> ticks;
  for (int k = 0; k <= n; ++k) {
    const double t = 1e-3 * k;
    w.snap.time = t;
    rep.beforeUpdate(t, &f, &law);
    f.update(w.snap, w.data, w.support, &out);
    EXPECT_EQ(out.failure, nullptr);
    centroidal::MomentumState x = w.result.trajectory.state(t);
    if (t >= t_push) x.l += dl;
    rep.afterUpdate(t, x, f);
    ticks.push_back({t, out.momentum});
  }
  return ticks;
}

ReplanParams rateOnly(double rate_hz, bool threaded = true) {
  ReplanParams p;
  p.rate_hz = rate_hz;
  p.delay_s = 0.05;
  p.at_touchdown = p.at_liftoff = false;
  p.threaded = threaded;
  return p;
}

TEST(Replanner, InstallsAtExactlyTkPlusDelayAndTheReferenceDoesNotJump) {
  Walk w;
  PlanFollower f = w.follower();
  Replanner rep(w.rp.plan, w.rp.params, rateOnly(2.0));  // requests at 0.5 s and 1.0 s
  const std::vector<Tick> ticks = run(w, f, rep, 1200);
  EXPECT_EQ(rep.stats().requested, 2);
  EXPECT_EQ(rep.stats().installed, 2);
  EXPECT_EQ(rep.stats().failed, 0);
  // The last install: requested at 1.0 s with t_p = 1.0 s, the cut at 1.05 s.
  EXPECT_NEAR(f.trajectoryStart(), 1.05, 1e-9);
  EXPECT_NEAR(f.trajectory().duration(), w.rp.plan.duration - 1.05, 1e-9);
  EXPECT_NEAR(f.trajectoryTime(), 1.2 - 1.05, 1e-9);
  // The reference at 1.2 s is the new trajectory's at 1.2 − 1.05 s.
  const centroidal::MomentumState x = f.trajectory().state(f.trajectoryTime());
  EXPECT_EQ(ticks.back().ref.state.r, x.r);
  EXPECT_EQ(ticks.back().ref.state.l, x.l);
  // Unperturbed (the measured state is the plan's): the re-plans follow the plan closely, and no
  // tick's reference moves by more than a 1 kHz tick's worth plus 0.5 mm, 0.5 N·s.
  const double m = w.result.trajectory.mass();
  double max_dr = 0.0, max_dl = 0.0, max_step_r = 0.0;
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    const centroidal::MomentumState p = w.result.trajectory.state(ticks[k].t);
    max_dr = std::max(max_dr, (ticks[k].ref.state.r - p.r).norm());
    max_dl = std::max(max_dl, (ticks[k].ref.state.l - p.l).norm());
    if (k > 0) {
      const double v = ticks[k].ref.state.l.norm() / m;
      max_step_r =
          std::max(max_step_r, (ticks[k].ref.state.r - ticks[k - 1].ref.state.r).norm() - 1e-3 * v);
    }
  }
  EXPECT_LT(max_dr, 2e-3);      // [m]
  EXPECT_LT(max_dl, 0.02 * m);  // [N·s]
  EXPECT_LT(max_step_r, 5e-4);  // [m]
  EXPECT_LT(rep.stats().max_com_jump_m, 5e-4);
  EXPECT_LT(rep.stats().max_momentum_jump_ns, 0.5);
}

TEST(Replanner, ThreadedAndInThreadSolvesAreBitIdentical) {
  Walk w;
  PlanFollower a = w.follower(), b = w.follower();
  Replanner ra(w.rp.plan, w.rp.params, rateOnly(4.0, true));
  Replanner rb(w.rp.plan, w.rp.params, rateOnly(4.0, false));
  const Eigen::Vector3d push(0.0, 0.3 * w.result.trajectory.mass(), 0.0);
  const auto ta = run(w, a, ra, 800, 0.3, push);
  const auto tb = run(w, b, rb, 800, 0.3, push);
  ASSERT_EQ(ra.stats().installed, 3);
  ASSERT_EQ(rb.stats().installed, 3);
  for (std::size_t k = 0; k < ta.size(); ++k) {
    ASSERT_EQ(ta[k].ref.state.r, tb[k].ref.state.r) << ta[k].t;
    ASSERT_EQ(ta[k].ref.state.l, tb[k].ref.state.l) << ta[k].t;
    ASSERT_EQ(ta[k].ref.rate, tb[k].ref.rate) << ta[k].t;
  }
  // The pushed state: the re-planned reference moves towards the push (the plan's l_y is ~0).
  const double l_plan = w.result.trajectory.state(0.8).l.y();
  EXPECT_GT(ta.back().ref.state.l.y() - l_plan, 0.05 * w.result.trajectory.mass());
}

TEST(Replanner, AFailedReplanKeepsThePreviousPlan) {
  Walk w;
  PlanFollower f = w.follower();
  ReplanParams p = rateOnly(2.0);
  p.soft_initial_state = false;  // a hard initial state: 3 m/s sideways cannot be planned from
  Replanner rep(w.rp.plan, w.rp.params, p);
  const Eigen::Vector3d push(0.0, 3.0 * w.result.trajectory.mass(), -1.0);
  const auto ticks = run(w, f, rep, 700, 0.0, push);
  EXPECT_EQ(rep.stats().requested, 1);
  EXPECT_EQ(rep.stats().installed, 0);
  ASSERT_EQ(rep.stats().failed, 1);
  EXPECT_DOUBLE_EQ(rep.stats().failures[0].t_request_s, 0.5);
  EXPECT_FALSE(rep.stats().failures[0].mismatch);
  EXPECT_EQ(f.trajectoryStart(), 0.0);
  for (const Tick& t : ticks) {
    ASSERT_EQ(t.ref.state.r, w.result.trajectory.state(t.t).r) << t.t;
  }
}

TEST(Replanner, ReplaceTrajectoryRefusesPhasesThatAreNotTheCutPlans) {
  Walk w;
  PlanFollower f = w.follower();
  // The full plan's trajectory is not one of the plan cut at 2.5 s (a contact ended before).
  centroidal::MomentumTrajectory t = w.result.trajectory;
  EXPECT_FALSE(f.replaceTrajectory(&t, 2.5));
  EXPECT_EQ(f.trajectoryStart(), 0.0);
  // The cut plan's is accepted; the follower's old trajectory comes back.
  const contact::ContactPlan cut = centroidal::cutPlan(w.rp.plan, 2.5);
  centroidal::PlannerParameters p = w.rp.params;
  p.initial.state = w.result.trajectory.state(2.5);
  centroidal::MomentumTrajectory c = centroidal::planMomentum(cut, p).trajectory;
  const double T = c.duration();
  EXPECT_TRUE(f.replaceTrajectory(&c, 2.5));
  EXPECT_EQ(f.trajectoryStart(), 2.5);
  EXPECT_DOUBLE_EQ(f.trajectory().duration(), T);
  EXPECT_DOUBLE_EQ(c.duration(), w.result.trajectory.duration());
  EXPECT_DOUBLE_EQ(f.duration(), w.result.trajectory.duration());
}

// The largest |CoP| along x of the trajectory's surface phases over [0, T] [m] (contact frame).
double maxCopX(const centroidal::MomentumTrajectory& t, double T) {
  double worst = 0.0;
  for (std::size_t j = 0; j < t.phases().size(); ++j) {
    const auto& ph = t.phases()[j];
    for (double s = std::max(0.0, ph.t_start); s <= std::min(T, ph.t_end); s += 1e-3) {
      const Eigen::Matrix<double, 6, 1> w = t.wrench(static_cast<int>(j), s);
      if (w[2] > 10.0) worst = std::max(worst, std::abs(-w[4] / w[2]));  // p_x = −τ_y / f_z
    }
  }
  return worst;
}

TEST(Replanner, APushedReplanKeepsItsCopTheControllersMarginInsideTheSoles) {
  Walk w;
  const double m = w.result.trajectory.mass();
  const double half_x = w.rp.plan.effectors[0].contacts[0].surface.half_extents.x();
  const Eigen::Vector3d push(-0.4 * m, 0.0, 0.0);  // 0.4 m/s backwards in double support
  for (const double margin : {0.0, 0.01}) {
    PlanFollower f = w.follower();
    ReplanParams p = rateOnly(4.0, false);  // a request at 0.25 s, installed at 0.3 s
    p.cop_margin_m = margin;
    Replanner rep(w.rp.plan, w.rp.params, p);
    run(w, f, rep, 320, 0.2, push);
    ASSERT_EQ(rep.stats().installed, 1)
        << "failed " << rep.stats().failed << " at margin " << margin;
    const double cop = maxCopX(f.trajectory(), 1.0);
    // On the full soles the planner takes the heel edge; on the shrunk ones it stays inside.
    if (margin == 0.0) {
      EXPECT_GT(cop, half_x - 0.005);
    }
    EXPECT_LE(cop, half_x - margin + 1e-6) << margin;
  }
}

}  // namespace
}  // namespace mocca::motion
