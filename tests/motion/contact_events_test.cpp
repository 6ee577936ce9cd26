// Contact events and the normal-force schedule, on synthetic wrench and pose sequences at 1 kHz:
// on-time, early and late touchdown (and the 0.2 s clock-hold limit), stumbles, bound ramps
// without jumps, a single detection under chattering force, lift-off detection; the landing
// state and the compliant touchdown (SoleConformer) on a slope the plan does not know.

#include "mocca/motion/contact_events.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "mocca/common/error.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/motion/ramp.hpp"

namespace mocca::motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using S = ContactPhaseState;

constexpr double kWeight = 700.0;  // m g [N]
constexpr double kDt = 0.001;      // [s]

// A foot's plan: contact 0 on the ground on [0, 1.0]; contact 1 on a tilted stone on [1.5, 3.0];
// contact 2 on the ground on [3.5, 5.0]. f_z*: a trapezoid, 0 → W/2 over the first 0.1 s, W/2,
// → 0 over the last 0.2 s (continuous, zero outside the contact).
struct Plan {
  std::vector<PlannedContact> contacts;
  Plan() {
    PlannedContact c;
    c.t_start = 0.0;
    c.t_end = 1.0;
    contacts.push_back(c);
    c.t_start = 1.5;
    c.t_end = 3.0;
    c.p_WC = Vector3d(0.3, 0.0, 0.06);
    c.R_WC = contact::rotationFromRpy(0.2, -0.1, 0.0);
    contacts.push_back(c);
    c.t_start = 3.5;
    c.t_end = 5.0;
    c.p_WC = Vector3d(0.6, 0.0, 0.0);
    c.R_WC = Matrix3d::Identity();
    contacts.push_back(c);
  }
  PlannedContact at(int k, double tp) const {
    if (k >= static_cast<int>(contacts.size())) {
      PlannedContact none;
      none.exists = false;
      return none;
    }
    PlannedContact c = contacts[k];
    const double a = tp - c.t_start, b = c.t_end - tp;
    c.fz = (a < 0 || b < 0) ? 0.0 : 0.5 * kWeight * std::min({1.0, a / 0.1, b / 0.2});
    return c;
  }
};

struct Tick {
  double t, tp;
  ContactStatus st;
};

ContactEventParams defaults() {
  ContactEventParams p;
  p.weight = kWeight;
  return p;
}

// Runs the tracker (starting loaded on contact 0) and the plan clock as a caller would, on the
// measured force f(t) and sole pose pose(t), from 0 to t_end.
struct Harness {
  ContactTracker tracker{defaults()};
  PlanClock clock;
  Plan plan;
  std::vector<Tick> ticks;
  std::function<double(double)> force;
  std::function<Vector3d(double)> position = [](double) { return Vector3d::Zero(); };
  std::function<Matrix3d(double)> rotation = [](double) { return Matrix3d::Identity(); };

  explicit Harness(std::function<double(double)> f, const ContactEventParams& p = defaults())
      : tracker(p), force(std::move(f)) {
    tracker.reset(S::kLoaded, 0);
  }
  void run(double t_end) {
    for (int k = 0; k * kDt <= t_end + 1e-12; ++k) {
      const double t = k * kDt;
      const int c = tracker.contact();
      const double hold = tracker.awaitingTouchdown() && c < 3
                              ? plan.contacts[c].t_start
                              : std::numeric_limits<double>::infinity();
      const double tp = clock.update(t, hold);
      Vector6 w = Vector6::Zero();
      w(2) = force(t);
      const auto st = tracker.update(t, tp, w, position(t), rotation(t), plan.at(c, tp));
      ticks.push_back({t, tp, st});
    }
  }
  std::vector<Tick> events(ContactEvent e) const {
    std::vector<Tick> out;
    for (const auto& k : ticks) {
      if (k.st.event == e) out.push_back(k);
    }
    return out;
  }
  // Largest change of the bound between ticks [N].
  double largestStep() const {
    double m = 0.0;
    for (std::size_t i = 1; i < ticks.size(); ++i) {
      m = std::max(m, std::abs(ticks[i].st.max_normal_force - ticks[i - 1].st.max_normal_force));
    }
    return m;
  }
  const Tick& at(double t) const { return ticks[static_cast<std::size_t>(std::lround(t / kDt))]; }
};

// Measured pose on the stone of contact 1 (from t_on) or on the ground.
void onStoneFrom(Harness& r, double t_on) {
  const Plan plan;
  r.position = [plan, t_on](double t) {
    return t >= t_on - 0.01 ? Vector3d(plan.contacts[1].p_WC) : Vector3d(0.15, 0.0, 0.15);
  };
  r.rotation = [plan](double) { return Matrix3d(plan.contacts[1].R_WC); };
}

// Force: W/2 on contact 0 until t_lift, 0 in the air, W/2 (reached over 20 ms) from t_touch.
std::function<double(double)> stepForce(double t_lift, double t_touch) {
  return [=](double t) {
    if (t < t_lift) return 0.5 * kWeight;
    if (t < t_touch) return 0.0;
    return 0.5 * kWeight * std::min(1.0, (t - t_touch) / 0.02);
  };
}

// The bound's set rate: at most 100 W/s, i.e. 0.1 W per tick (the touchdown ramp's steepest
// slope is 1.875 (f_z* + margin)/ramp_s ≈ 56 W/s here, the plan's f_z* slope 5 W/s).
constexpr double kMaxStep = 0.1 * kWeight;

TEST(ContactTracker, OnTimeTouchdownAndLiftOff) {
  Harness r(stepForce(1.0, 1.5));
  onStoneFrom(r, 1.5);
  r.run(3.2);
  const auto td = r.events(ContactEvent::kTouchdown);
  const auto lo = r.events(ContactEvent::kLiftoff);
  ASSERT_EQ(td.size(), 1u);
  ASSERT_EQ(lo.size(), 1u);  // leaving contact 0 (the force stays on contact 1 past its end)
  EXPECT_TRUE(r.events(ContactEvent::kStumble).empty());
  // Lift-off: the third tick below 1 % mg from the plan's contact end; its pose is reported.
  EXPECT_NEAR(lo[0].t, 1.002, 1e-9);
  EXPECT_NEAR(lo[0].st.t_event, 1.002, 1e-9);
  EXPECT_EQ(lo[0].st.p_event, r.position(1.002));
  // Touchdown: the force passes 3 % mg (21 N) at 1.5 + 1.2 ms; detection on the third such tick.
  EXPECT_NEAR(td[0].t, 1.504, 1e-9);
  // The plan clock waited while no force was measured after t_start (ticks 1.501 and 1.502:
  // the clock reads the tracker's state of the tick before), not while confirming.
  EXPECT_NEAR(td[0].st.touchdown_offset, 0.002, 1e-9);
  EXPECT_EQ(td[0].st.p_event, r.plan.contacts[1].p_WC);
  EXPECT_TRUE(td[0].st.R_event.isApprox(r.plan.contacts[1].R_WC));
  for (const auto& k : r.ticks) {
    if (k.t <= 1.5) {
      EXPECT_DOUBLE_EQ(k.tp, k.t);
    } else if (k.t >= 1.503) {
      EXPECT_NEAR(k.tp, k.t - 0.002, 1e-9);
    }
  }
  EXPECT_FALSE(r.clock.replanRequested());
  // Inactive with zero bound in the air; active from the detection, ramping from 0.
  for (double t = 1.0; t < 1.504 - 1e-9; t += kDt) {
    EXPECT_EQ(r.at(t).st.max_normal_force, 0.0) << t;
    EXPECT_FALSE(r.at(t).st.active) << t;
  }
  EXPECT_TRUE(td[0].st.active);
  EXPECT_LT(td[0].st.max_normal_force, 0.01 * kWeight);
  // 50 ms after detection the ramp is done: bound = f_z* + margin (margin = weight by default).
  const auto& full = r.at(1.6);
  EXPECT_NEAR(full.st.max_normal_force, r.plan.at(1, full.tp).fz + kWeight, 1e-9);
  EXPECT_LT(r.largestStep(), kMaxStep);
  EXPECT_EQ(r.tracker.contact(), 1);
}

TEST(ContactTracker, EarlyTouchdownWithoutFloorKeepsTheBoundAtThePlansForce) {
  ContactEventParams p = defaults();
  p.early_floor_fraction = 0.0;
  Harness r(stepForce(1.0, 1.4), p);
  onStoneFrom(r, 1.4);
  r.run(2.0);
  const auto td = r.events(ContactEvent::kTouchdown);
  ASSERT_EQ(td.size(), 1u);
  EXPECT_NEAR(td[0].st.touchdown_offset, 1.404 - 1.5, 1e-9);
  // Active at once, but the bound is the plan's f_z* (zero before its contact start) ...
  for (double t = 1.404; t < 1.5; t += kDt) {
    EXPECT_TRUE(r.at(t).st.active) << t;
    EXPECT_EQ(r.at(t).st.max_normal_force, 0.0) << t;
    EXPECT_EQ(r.tracker.lastFloor(), 0.0);
  }
  // ... and ramps in from the plan's contact start as from an on-time touchdown:
  // S·(f_z* + margin·S), S = S((t − t_start)/ramp).
  for (double t = 1.5; t < 2.0; t += kDt) {
    const double fz = r.plan.at(1, t).fz;
    const double rise = smoothRamp(t, 1.5, 1.55).x;
    EXPECT_NEAR(r.at(t).st.max_normal_force, rise * (fz + kWeight * rise), 1e-9) << t;
  }
  EXPECT_LT(r.largestStep(), kMaxStep);
}

TEST(ContactTracker, EarlyTouchdownCarriesTheFloorUntilThePlanLoadsIt) {
  const ContactEventParams p = defaults();  // early_floor_fraction 0.05: 35 N
  const double floor = p.early_floor_fraction * kWeight;
  ASSERT_GT(floor, 0.0);
  Harness r(stepForce(1.0, 1.4), p);
  onStoneFrom(r, 1.4);
  r.run(3.2);
  const auto td = r.events(ContactEvent::kTouchdown);
  ASSERT_EQ(td.size(), 1u);
  EXPECT_NEAR(td[0].t, 1.404, 1e-9);
  // From the detected touchdown the bound ramps to the floor over ramp_s (no jump) ...
  for (double t = 1.404; t < 1.5; t += kDt) {
    EXPECT_TRUE(r.at(t).st.active) << t;
    EXPECT_NEAR(r.at(t).st.max_normal_force, floor * smoothRamp(t, 1.404, 1.454).x, 1e-9) << t;
  }
  // ... stays at least the floor once the plan's contact has started, the plan's load ramping in
  // from t_start ...
  for (double t = 1.5; t < 2.9 - 1e-9; t += kDt) {
    const double fz = r.plan.at(1, t).fz;
    const double rise = smoothRamp(t, 1.5, 1.55).x;
    EXPECT_NEAR(r.at(t).st.max_normal_force, std::max(floor, rise * (fz + kWeight * rise)), 1e-9)
        << t;
  }
  // ... and fades with the contact's margin over its last fade_s: 0 at t_end, inactive after.
  for (double t = 2.9; t < 3.0 - 1e-9; t += kDt) {
    const double fade = 1.0 - smoothRamp(t, 2.9, 3.0).x;
    EXPECT_NEAR(r.at(t).st.max_normal_force,
                std::max(floor * fade, r.plan.at(1, t).fz + kWeight * fade), 1e-9)
        << t;
  }
  EXPECT_LT(r.at(2.999).st.max_normal_force, 0.01 * kWeight);
  EXPECT_FALSE(r.at(3.0).st.active);
  EXPECT_LT(r.largestStep(), kMaxStep);
  // An on-time touchdown has no floor.
  Harness on(stepForce(1.0, 1.5), p);
  onStoneFrom(on, 1.5);
  on.run(1.6);
  EXPECT_EQ(on.tracker.lastFloor(), 0.0);
  EXPECT_NEAR(on.at(1.6).st.max_normal_force, on.plan.at(1, on.at(1.6).tp).fz + kWeight, 1e-9);
}

TEST(ContactTracker, LateTouchdownHoldsThePlanClock) {
  Harness r(stepForce(1.0, 1.65));
  onStoneFrom(r, 1.65);
  r.run(2.2);
  const auto td = r.events(ContactEvent::kTouchdown);
  ASSERT_EQ(td.size(), 1u);
  EXPECT_NEAR(td[0].t, 1.654, 1e-9);
  // The plan's time stopped at the contact start while no force was measured (to 1.651; the
  // clock's tick 1.652 still saw the swing state) ...
  for (double t = 1.5; t < 1.6525; t += kDt) EXPECT_DOUBLE_EQ(r.at(t).tp, 1.5) << t;
  for (double t = 1.5; t < 1.6515; t += kDt) EXPECT_TRUE(r.at(t).st.awaiting) << t;
  EXPECT_FALSE(r.at(1.652).st.awaiting);  // force measured: confirming
  EXPECT_LT(r.at(1.49).tp, 1.5);
  EXPECT_FALSE(r.at(1.49).st.awaiting);
  EXPECT_NEAR(td[0].st.touchdown_offset, 0.002, 1e-9);
  // ... and goes on from there, 0.152 s behind.
  EXPECT_NEAR(r.at(2.0).tp, 2.0 - 0.152, 1e-9);
  EXPECT_FALSE(r.clock.replanRequested());
  EXPECT_NEAR(r.clock.holdDuration(), 0.152, 1e-9);
  // The bound starts at the plan's f_z*(t_start) = 0 and ramps; then f_z* + margin.
  EXPECT_LT(r.largestStep(), kMaxStep);
  EXPECT_NEAR(r.at(2.0).st.max_normal_force, r.plan.at(1, r.at(2.0).tp).fz + kWeight, 1e-9);
}

TEST(ContactTracker, LateTouchdownBeyondTwoTenthsRequestsAReplan) {
  // No touchdown before 1.8: the hold begins at 1.5 and passes 0.2 s at 1.7.
  for (double t_end : {1.69, 1.72}) {
    Harness r(stepForce(1.0, 1.8));
    onStoneFrom(r, 1.8);
    r.run(t_end);
    EXPECT_EQ(r.clock.replanRequested(), t_end > 1.7) << t_end;
    EXPECT_NEAR(r.clock.holdDuration(), t_end - 1.5, 1e-9) << t_end;
    EXPECT_DOUBLE_EQ(r.ticks.back().tp, 1.5);
    EXPECT_TRUE(r.ticks.back().st.awaiting);
    EXPECT_TRUE(r.events(ContactEvent::kTouchdown).empty());
  }
}

// A caller that does not hold the plan (say after a re-plan request) touches down 0.15 s after
// the contact start: the plan's f_z* is already W/2, and the bound still ramps from 0 over 50 ms
// from the detection.
TEST(ContactTracker, TouchdownRampFromZeroWithoutTheClockHold) {
  ContactTracker tr(defaults());
  tr.reset(S::kSwing, 1);
  const Plan plan;
  Vector6 w = Vector6::Zero();
  w(2) = 0.5 * kWeight;
  double previous = 0.0, largest = 0.0, t_detect = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double t = 1.65 + k * kDt;
    const auto st = tr.update(t, t, w, plan.contacts[1].p_WC, plan.contacts[1].R_WC, plan.at(1, t));
    if (st.event == ContactEvent::kTouchdown) t_detect = t;
    largest = std::max(largest, std::abs(st.max_normal_force - previous));
    previous = st.max_normal_force;
    if (t_detect > 0.0) {
      const double expected =
          smoothRamp(t, t_detect, t_detect + 0.05).x * (0.5 * kWeight + kWeight);
      EXPECT_NEAR(st.max_normal_force, expected, 1e-9) << t;
    }
  }
  EXPECT_NEAR(t_detect, 1.652, 1e-9);
  EXPECT_LT(largest, kMaxStep);
  EXPECT_NEAR(previous, 1.5 * kWeight, 1e-9);
}

TEST(ContactTracker, StumbleWhenTheForceComesFarFromTheTarget) {
  // Force at 1.3 with the sole 10 cm above the stone's plane.
  Harness r(stepForce(1.0, 1.3));
  const Plan plan;
  r.position = [plan](double) { return Vector3d(plan.contacts[1].p_WC + Vector3d(0, 0, 0.1)); };
  r.rotation = [plan](double) { return Matrix3d(plan.contacts[1].R_WC); };
  r.run(2.0);
  const auto sb = r.events(ContactEvent::kStumble);
  ASSERT_EQ(sb.size(), 1u);
  EXPECT_NEAR(sb[0].t, 1.304, 1e-9);  // over 21 N from 1.302, third tick
  EXPECT_TRUE(r.events(ContactEvent::kTouchdown).empty());
  EXPECT_EQ(r.tracker.state(), S::kStumbled);
  for (double t = 1.304; t < 2.0; t += kDt) {
    EXPECT_FALSE(r.at(t).st.active);
    EXPECT_EQ(r.at(t).st.max_normal_force, 0.0);
  }
}

TEST(ContactTracker, PoseToleranceDecidesTouchdownOrStumble) {
  const Plan plan;
  const PlannedContact target = plan.at(1, 1.5);
  const Vector3d n = target.R_WC.col(2), tx = target.R_WC.col(0);
  struct Case {
    Vector3d offset;
    Vector3d rotvec;  // in the contact frame
    bool on_target;
  };
  const Case cases[] = {{0.025 * n, Vector3d::Zero(), true},
                        {-0.025 * n, Vector3d::Zero(), true},
                        {0.035 * n, Vector3d::Zero(), false},
                        {0.04 * tx, Vector3d(0.1, 0.05, 0.0), true},
                        {0.06 * tx, Vector3d::Zero(), false},
                        {Vector3d::Zero(), Vector3d(0.14, 0, 0), true},
                        {Vector3d::Zero(), Vector3d(0.1, 0.12, 0), false}};
  for (const auto& c : cases) {
    ContactTracker tr(defaults());
    tr.reset(S::kSwing, 1);
    Vector6 w = Vector6::Zero();
    w(2) = 100.0;
    const Matrix3d R = target.R_WC * expSO3(c.rotvec);
    ContactStatus st;
    for (int k = 0; k < 3; ++k)
      st = tr.update(1.5 + k * kDt, 1.5 + k * kDt, w, target.p_WC + c.offset, R, target);
    EXPECT_EQ(st.event, c.on_target ? ContactEvent::kTouchdown : ContactEvent::kStumble)
        << c.offset.transpose() << " / " << c.rotvec.transpose();
  }
}

TEST(ContactTracker, ChatteringForceGivesOneTouchdownAndOneLiftOffPerContact) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  // The force profile without noise: from each piece's start time [s], a fraction of the weight.
  struct Piece {
    double t_start_s, weight_fraction;
  };
  const std::array<Piece, 7> profile = {{
      {0.0, 0.5},    // loaded: half the weight
      {1.0, 0.0},    // in the air
      {1.45, 0.03},  // grazing: around the touchdown threshold
      {1.5, 0.5},    // loaded
      {2.9, 0.01},   // around the lift-off threshold
      {3.1, 0.017},  // between the thresholds (a sensor offset in the air)
      {3.45, 0.5},   // loaded
  }};
  std::vector<double> f(5200);
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double t = k * kDt;
    std::size_t i = 0;
    while (i + 1 < profile.size() && t >= profile[i + 1].t_start_s) ++i;
    f[k] = profile[i].weight_fraction * kWeight + 0.012 * kWeight * noise(rng);
  }
  Harness r([&f](double t) { return f[static_cast<std::size_t>(std::lround(t / kDt))]; });
  r.position = [](double t) {
    const Plan plan;
    return t < 2.0 ? Vector3d(plan.contacts[1].p_WC) : Vector3d(plan.contacts[2].p_WC);
  };
  r.rotation = [](double t) {
    const Plan plan;
    return t < 2.0 ? Matrix3d(plan.contacts[1].R_WC) : Matrix3d(plan.contacts[2].R_WC);
  };
  r.run(5.19);
  const auto td = r.events(ContactEvent::kTouchdown);
  const auto lo = r.events(ContactEvent::kLiftoff);
  ASSERT_EQ(td.size(), 2u);  // contact 1 and contact 2
  ASSERT_EQ(lo.size(), 2u);  // contacts 0 and 1 (the force stays on contact 2 past its end)
  EXPECT_TRUE(r.events(ContactEvent::kStumble).empty());
  EXPECT_GT(td[0].t, 1.45);
  EXPECT_LE(td[0].t, 1.5025);
  EXPECT_GT(lo[1].t, 3.0);
  EXPECT_LT(lo[1].t, 3.1);
  EXPECT_GT(td[1].t, 3.45);
  EXPECT_LT(r.largestStep(), kMaxStep);
}

TEST(ContactTracker, LiftOffOnlyFromThePlansContactEnd) {
  // The force is gone from 0.85 s (the plan unloads early), lift-off still waits for t_end = 1.
  Harness r(stepForce(0.85, 10.0));
  r.run(1.2);
  const auto lo = r.events(ContactEvent::kLiftoff);
  ASSERT_EQ(lo.size(), 1u);
  EXPECT_NEAR(lo[0].t, 1.002, 1e-9);
  EXPECT_TRUE(r.at(0.999).st.active);
  EXPECT_FALSE(r.at(1.0).st.active);
  EXPECT_EQ(r.at(1.002).st.state, S::kLifted);
  EXPECT_EQ(r.at(1.101).st.state, S::kLifted);
  EXPECT_EQ(r.at(1.102).st.state, S::kSwing);  // re-armed 0.1 s after lift-off
  EXPECT_FALSE(r.at(1.002).st.awaiting);
  // A force that does not go away keeps the contact unloading (inactive, bound 0).
  Harness stuck([](double) { return 0.2 * kWeight; });
  stuck.run(1.2);
  EXPECT_TRUE(stuck.events(ContactEvent::kLiftoff).empty());
  EXPECT_EQ(stuck.tracker.state(), S::kUnloading);
  EXPECT_FALSE(stuck.ticks.back().st.active);
  EXPECT_EQ(stuck.ticks.back().st.max_normal_force, 0.0);
}

TEST(ContactTracker, UnloadingBoundIsThePlansForcePlusAFadingMargin) {
  Harness r(stepForce(1.0, 10.0));
  r.run(1.0);
  EXPECT_EQ(r.at(0.899).st.state, S::kLoaded);
  EXPECT_EQ(r.at(0.9).st.state, S::kUnloading);
  for (double t = 0.5; t < 1.0 - 1e-9; t += kDt) {
    const double fade = 1.0 - smoothRamp(t, 0.9, 1.0).x;
    EXPECT_NEAR(r.at(t).st.max_normal_force, r.plan.at(0, t).fz + kWeight * fade, 1e-9) << t;
  }
  // Approaches f_z*(t_end) = 0 continuously.
  EXPECT_LT(r.at(0.999).st.max_normal_force, 0.01 * kWeight);
  EXPECT_LT(r.largestStep(), kMaxStep);
}

TEST(ContactTracker, ForceWithNoContactPlannedIsAStumble) {
  ContactTracker tr(defaults());
  tr.reset(S::kSwing, 3);
  PlannedContact none;
  none.exists = false;
  Vector6 w = Vector6::Zero();
  w(2) = 100.0;
  ContactStatus st;
  for (int k = 0; k < 3; ++k) {
    st = tr.update(6.0 + k * kDt, 6.0 + k * kDt, w, Vector3d::Zero(), Matrix3d::Identity(), none);
    EXPECT_FALSE(st.awaiting);
  }
  EXPECT_EQ(st.event, ContactEvent::kStumble);
}

TEST(ContactTracker, NonFiniteTimeKeepsTheLastBound) {
  ContactTracker tr(defaults());
  tr.reset(S::kLoaded, 0);
  const Plan plan;
  Vector6 w = Vector6::Zero();
  w(2) = 300.0;
  const auto a = tr.update(0.5, 0.5, w, Vector3d::Zero(), Matrix3d::Identity(), plan.at(0, 0.5));
  const auto b =
      tr.update(std::nan(""), 0.501, w, Vector3d::Zero(), Matrix3d::Identity(), plan.at(0, 0.501));
  EXPECT_EQ(b.max_normal_force, a.max_normal_force);
  EXPECT_TRUE(b.active);
  EXPECT_EQ(b.event, ContactEvent::kNone);
  EXPECT_EQ(tr.state(), S::kLoaded);
}

TEST(ContactTracker, NonFiniteForceIsNoForce) {
  ContactTracker tr(defaults());
  tr.reset(S::kSwing, 1);
  const Plan plan;
  Vector6 w = Vector6::Constant(std::nan(""));
  for (int k = 0; k < 10; ++k) {
    const auto st = tr.update(1.5 + k * kDt, 1.5, w, plan.contacts[1].p_WC, plan.contacts[1].R_WC,
                              plan.at(1, 1.5));
    EXPECT_EQ(st.event, ContactEvent::kNone);
    EXPECT_EQ(st.max_normal_force, 0.0);
    EXPECT_TRUE(st.awaiting);
  }
}

TEST(ContactTracker, RejectsBadParameters) {
  ContactEventParams p = defaults();
  p.weight = 0.0;
  EXPECT_THROW(ContactTracker{p}, InputError);
  p = defaults();
  p.liftoff_fraction = 0.05;  // above the touchdown threshold: no hysteresis
  try {
    ContactTracker tr(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "contact_events.touchdown_fraction");
  }
}

TEST(ContactTracker, LandingIsActiveAsLoadedUntilSettled) {
  ContactEventParams p = defaults();
  p.landing = true;
  Harness landing(stepForce(1.0, 1.4), p), loaded(stepForce(1.0, 1.4));
  onStoneFrom(landing, 1.4);
  onStoneFrom(loaded, 1.4);
  landing.run(1.6);
  loaded.run(1.6);
  EXPECT_EQ(landing.events(ContactEvent::kTouchdown).size(), 1u);
  for (double t = 1.404; t < 1.6; t += kDt) {
    // The same schedule: active, the same bound; the state says the sole has not settled.
    EXPECT_EQ(landing.at(t).st.state, S::kLanding) << t;
    EXPECT_EQ(landing.at(t).st.active, loaded.at(t).st.active) << t;
    EXPECT_EQ(landing.at(t).st.max_normal_force, loaded.at(t).st.max_normal_force) << t;
  }
  landing.tracker.settle();
  EXPECT_EQ(landing.tracker.state(), S::kLoaded);
  landing.tracker.settle();  // no-op outside kLanding
  EXPECT_EQ(landing.tracker.state(), S::kLoaded);
}

TEST(ContactTracker, LandingGoesOnToUnloadingAtTheContactsFade) {
  ContactEventParams p = defaults();
  p.landing = true;
  Harness r(stepForce(1.0, 1.4), p);
  onStoneFrom(r, 1.4);
  r.run(2.95);  // contact 1 ends at 3.0: unloading from 2.9, never settled
  EXPECT_EQ(r.at(2.89).st.state, S::kLanding);
  EXPECT_EQ(r.at(2.91).st.state, S::kUnloading);
}

// A sole landing level on a surface pitched by `slope` (toes down) about the sole's heel edge:
// the sole follows the conformer's target exactly (ideal tracking). Contact model: the heel edge
// alone carries 5 % W until the toe is within 0.5 mrad of the surface, then 20 % W at the centre.
struct SlopeLanding {
  double slope = 0.0873;
  double half_x = 0.11, half_y = 0.06;
  Vector3d p0 = Vector3d(0.0, 0.0, 0.0);
  SoleConformer conformer{ConformParams{}, kWeight};
  bool heel_only_unloaded = false;  // the heel force drops to 0 after 30 ms (a bounce)
  // The surface plane through the heel edge (x = −half_x) with normal R_y(slope)·e_z.
  Vector3d normal() const { return Vector3d(std::sin(slope), 0.0, std::cos(slope)); }
  Vector3d heel() const { return p0 + Vector3d(-half_x, 0.0, 0.0); }
  Vector6 wrench(const Matrix3d& R, double t_since) const {
    const Vector3d toe = R * Vector3d(half_x, 0.0, 0.0), back = R * Vector3d(-half_x, 0.0, 0.0);
    const double gap = normal().dot(toe - back);  // toe height above the surface [m]
    Vector6 w = Vector6::Zero();
    if (gap < 0.5e-3 * 2.0 * half_x) {
      w(2) = 0.2 * kWeight;
      return w;
    }
    if (heel_only_unloaded && t_since > 0.03) return w;
    w(2) = 0.05 * kWeight;
    w(4) = half_x * w(2);  // CoP x = −τ_y/f_z = −half_x
    return w;
  }
  // Runs from touchdown at t = 1; returns the settle time (−1: none within 1 s).
  double run(double* largest_rate, double* largest_accel_step) {
    conformer.start(1.0, p0, Matrix3d::Identity(), Eigen::Vector2d(half_x, half_y));
    Vector6 A_prev = Vector6::Zero();
    *largest_rate = *largest_accel_step = 0.0;
    for (int k = 1; k <= 1000; ++k) {
      const double t = 1.0 + k * kDt;
      const Vector3d p = conformer.targetPosition();
      const Matrix3d R = conformer.targetRotation();
      const Vector6 V = conformer.twist();
      const bool done = conformer.update(t, wrench(R, t - 1.0), p, R, V);
      *largest_rate = std::max(*largest_rate, conformer.twist().tail<3>().norm());
      *largest_accel_step =
          std::max(*largest_accel_step, (conformer.acceleration() - A_prev).norm());
      A_prev = conformer.acceleration();
      if (done) return t;
    }
    return -1.0;
  }
};

TEST(SoleConformer, HeelOnASlopeTurnsTheSoleOntoItAboutTheHeel) {
  SlopeLanding l;
  double rate = 0.0, step = 0.0;
  const double t_settled = l.run(&rate, &step);
  ASSERT_GT(t_settled, 0.0);
  // 5° at ≤ max_rate (1 rad/s) takes ≥ 0.087 s; settled (not timed out) within
  // max_duration_s (0.15 s, the plan metrics' landing bound) ...
  const ConformParams P;
  EXPECT_GT(t_settled - 1.0, 0.0873 / P.max_rate);
  EXPECT_LT(t_settled - 1.0, P.max_duration_s - 1e-3);
  // ... flat on the slope (the target's sole normal is the surface's; the ideal tracking here
  // lets the filtered rate carry the target ≈ max_rate·filter_s = 10 mrad past the surface, which
  // a real surface stops), the heel kept on it.
  const Matrix3d R = l.conformer.targetRotation();
  EXPECT_LT(std::acos(std::min(1.0, R.col(2).dot(l.normal()))), 1.25 * P.max_rate * P.filter_s);
  const Vector3d heel = l.conformer.targetPosition() + R * Vector3d(-l.half_x, 0.0, 0.0);
  // (the filtered rate lags the pivot, the CoP, by ≈ 1 mm of heel travel at 1 rad/s)
  EXPECT_LT((heel - l.heel()).norm(), 1.5e-3);
  // Turned about the sole's y axis only, toes down, never faster than max_rate; the target's
  // acceleration changes smoothly (first-order filtered rate: no step above 0.3/0.01 rad/s²·r).
  const Eigen::Vector3d phi = logSO3(l.conformer.displacement().linear());
  EXPECT_GT(phi.y(), 0.08);
  EXPECT_LT(std::abs(phi.x()) + std::abs(phi.z()), 1e-9);
  EXPECT_LE(rate, P.max_rate + 1e-12);
  EXPECT_LT(step, 2.0 * P.max_rate / P.filter_s);
  // Settled: the target is at rest at the measured pose.
  EXPECT_FALSE(l.conformer.conforming());
  EXPECT_EQ(l.conformer.twist().norm(), 0.0);
}

TEST(SoleConformer, KeepsTurningAndPressesWhenTheEdgeBouncesOff) {
  SlopeLanding l;
  l.heel_only_unloaded = true;
  double rate = 0.0, step = 0.0;
  const double t_settled = l.run(&rate, &step);
  ASSERT_GT(t_settled, 0.0);
  const Matrix3d R = l.conformer.targetRotation();
  EXPECT_LT(std::acos(std::min(1.0, R.col(2).dot(l.normal()))),
            1.25 * ConformParams{}.max_rate * ConformParams{}.filter_s);
  // Unloaded, the target pressed along the sole's normal, at most max_press below the heel.
  const Vector3d heel = l.conformer.targetPosition() + R * Vector3d(-l.half_x, 0.0, 0.0);
  const double depth = l.normal().dot(l.heel() - heel);
  // Deeper than the same landing without the bounce (turning about the heel alone, no press).
  SlopeLanding loaded;
  ASSERT_GT(loaded.run(&rate, &step), 0.0);
  const Matrix3d R1 = loaded.conformer.targetRotation();
  const Vector3d heel1 = loaded.conformer.targetPosition() + R1 * Vector3d(-l.half_x, 0.0, 0.0);
  const double depth_no_press = loaded.normal().dot(loaded.heel() - heel1);
  EXPECT_GT(depth - depth_no_press, 0.5e-3);
  EXPECT_LE(depth, ConformParams{}.max_press + 1e-6);
}

TEST(SoleConformer, FlatLoadedSoleSettlesWhereItIs) {
  SoleConformer c(ConformParams{}, kWeight);
  const Vector3d p(0.3, -0.1, 0.02);
  const Matrix3d R = contact::rotationFromRpy(0.05, -0.02, 0.3);
  c.start(0.0, p, R, Eigen::Vector2d(0.11, 0.06));
  Vector6 w = Vector6::Zero();
  w(2) = 0.3 * kWeight;
  w(3) = 0.02 * w(2);  // CoP y = 2 cm: inside the edge bands
  int settled_at = -1;
  for (int k = 1; k <= 100 && settled_at < 0; ++k)
    if (c.update(k * kDt, w, p, R, Vector6::Zero())) settled_at = k;
  EXPECT_EQ(settled_at, ConformParams{}.settle_ticks);
  EXPECT_LT((c.targetPosition() - p).norm(), 1e-12);
  EXPECT_LT((c.targetRotation() - R).norm(), 1e-12);
  // A moving sole does not settle; the time limit then ends the landing where the sole is.
  SoleConformer m(ConformParams{}, kWeight);
  m.start(0.0, p, R, Eigen::Vector2d(0.11, 0.06));
  Vector6 V = Vector6::Zero();
  V(2) = -0.05;
  int ended = -1;
  for (int k = 1; k <= 1000 && ended < 0; ++k)
    if (m.update(k * kDt, w, p, R, V)) ended = k;
  EXPECT_NEAR(ended, 150, 1);  // max_duration_s
}

TEST(SoleConformer, NonFiniteInputChangesNothing) {
  SoleConformer c(ConformParams{}, kWeight);
  c.start(0.0, Vector3d::Zero(), Matrix3d::Identity(), Eigen::Vector2d(0.11, 0.06));
  Vector6 w = Vector6::Zero();
  w(2) = std::nan("");
  EXPECT_FALSE(c.update(0.001, w, Vector3d::Zero(), Matrix3d::Identity(), Vector6::Zero()));
  EXPECT_TRUE(c.conforming());
  EXPECT_TRUE(c.displacement().matrix().isIdentity(0.0));
  EXPECT_TRUE(c.twist().allFinite());
}

TEST(PlanClock, HoldsAndResumes) {
  PlanClock clock(0.2);
  clock.reset(0.0, 10.0);  // plan time 0 at controller time 10
  EXPECT_DOUBLE_EQ(clock.update(10.5), 0.5);
  EXPECT_DOUBLE_EQ(clock.update(10.7, 0.6), 0.6);
  EXPECT_TRUE(clock.held());
  EXPECT_NEAR(clock.holdDuration(), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(clock.update(10.8, 0.6), 0.6);
  EXPECT_NEAR(clock.holdDuration(), 0.2, 1e-12);
  EXPECT_FALSE(clock.replanRequested());
  EXPECT_DOUBLE_EQ(clock.update(10.801, 0.6), 0.6);
  EXPECT_TRUE(clock.replanRequested());
  EXPECT_NEAR(clock.update(10.9), 0.699, 1e-12);
  EXPECT_FALSE(clock.held());
  EXPECT_TRUE(clock.replanRequested());  // latched until reset
  clock.reset(0.699, 10.9);
  EXPECT_FALSE(clock.replanRequested());
}

}  // namespace
}  // namespace mocca::motion
