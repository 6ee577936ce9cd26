// The motion generators on synthetic snapshots (the humanoid's kinematics at its nominal
// configuration, no simulation): ContactSlots; Standing's references, carry-along and planned
// wrenches (they balance ḣ* exactly); SingleLeg's schedule at given times (the smoothstep shift,
// the weight split, the unloading ramp from the measured force, lift-off, lift and sinusoidal
// swing); a reversed contact order gives the same references per foot; applyFeedback writes the
// law's output.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "generator_fixture.hpp"
#include "mocca/common/error.hpp"
#include "mocca/feedback/lqr.hpp"
#include "mocca/motion/single_leg.hpp"
#include "mocca/motion/standing.hpp"

namespace mocca::motion {
namespace {

using Eigen::Vector3d;
using fixture::footFrames;
using fixture::humanoid;
using fixture::StandingState;

// Σ over the active slots of the planned wrenches' total about r*, minus (ḣ* − [m g; 0]).
Vector6 plannedImbalance(const MotionOutput& out) {
  const auto& m = humanoid();
  Vector6 total = Vector6::Zero();
  for (std::size_t i = 0; i < out.contacts.size(); ++i) {
    if (!out.contacts[i].active) {
      EXPECT_EQ(out.momentum.wrench_C[i].norm(), 0.0) << "slot " << i;
      continue;
    }
    const auto& s = out.contacts[i].surface;
    const Vector3d f = s.R_WC * out.momentum.wrench_C[i].head<3>();
    total.head<3>() += f;
    total.tail<3>() +=
        s.R_WC * out.momentum.wrench_C[i].tail<3>() + (s.p_WC - out.momentum.state.r).cross(f);
  }
  Vector6 expected = out.momentum.rate;
  expected.head<3>() -= m.totalMass() * m.gravity();
  return total - expected;
}

TEST(ContactSlots, MapsSlotsToFeetBothWays) {
  const auto& m = humanoid();
  ASSERT_EQ(m.feet().size(), 2u);
  const auto frames = footFrames({1, 0});
  const ContactSlots s = ContactSlots::of(m, frames);
  ASSERT_EQ(s.size(), 2);
  EXPECT_EQ(s.foot[0], 1);
  EXPECT_EQ(s.foot[1], 0);
  EXPECT_EQ(s.frame[0], m.feet()[1]);
  EXPECT_EQ(s.slot_of_foot[1], 0);
  EXPECT_EQ(s.slot_of_foot[0], 1);
  const ContactSlots one = ContactSlots::of(m, footFrames({0}));
  EXPECT_EQ(one.slot_of_foot[1], -1);
}

TEST(ContactSlots, RejectsAFrameThatIsNotAFoot) {
  const auto& m = humanoid();
  const std::vector<int> frames{m.feet()[0], m.baseFrame()};
  try {
    ContactSlots::of(m, frames);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "contacts");
    EXPECT_NE(e.message().find(m.frames()[m.baseFrame()].name), std::string::npos);
  }
  const std::vector<int> twice{m.feet()[0], m.feet()[0]};
  EXPECT_THROW(ContactSlots::of(m, twice), InputError);
}

TEST(Standing, HoldsTheInitialComBaseAndPostureOnStaticGround) {
  const auto& m = humanoid();
  StandingState st(0.5 * m.totalMass() * 9.81);
  Standing gen(m, ContactSlots::of(m, footFrames({0, 1})), st.data);
  MotionOutput out = gen.makeOutput();
  std::vector<SupportMotion> support(2);
  for (double t : {0.0, 1.0, 7.5}) {
    st.sensors.time = t;
    gen.update(st.sensors, st.data, support, &out);
    EXPECT_EQ(out.momentum.state.r, st.data.com());
    EXPECT_EQ(out.momentum.state.l.norm(), 0.0);
    EXPECT_EQ(out.momentum.state.kappa.norm(), 0.0);
    EXPECT_EQ(out.momentum.rate.norm(), 0.0);
    EXPECT_TRUE(out.refs.R_base.isApprox(st.data.rotation(m.baseFrame()), 0.0));
    for (int a = 0; a < m.na(); ++a) {
      EXPECT_EQ(out.refs.q_posture[a], m.nominalConfiguration()[m.actuatedQposIndices()[a]]);
    }
    for (int s = 0; s < 2; ++s) {
      EXPECT_TRUE(out.refs.contacts[s].active);
      EXPECT_TRUE(out.contacts[s].active);
      EXPECT_FALSE(out.refs.contacts[s].has_preferred);
      EXPECT_FALSE(out.refs.contacts[s].has_swing);
      EXPECT_EQ(out.contacts[s].surface.p_WC, st.data.position(m.feet()[s]));
      EXPECT_EQ(out.contacts[s].surface.half_extents, m.frames()[m.feet()[s]].half_extents);
    }
    EXPECT_FALSE(out.swing_tracked);
    EXPECT_EQ(out.failure, nullptr);
    EXPECT_LT(plannedImbalance(out).norm(), 1e-9);
    // Both soles carry weight (the nominal CoM is between the feet).
    EXPECT_GT(out.momentum.wrench_C[0][2], 0.2 * m.totalMass() * 9.81);
    EXPECT_GT(out.momentum.wrench_C[1][2], 0.2 * m.totalMass() * 9.81);
  }
}

TEST(Standing, CarriesTheComReferenceAlongWithTheSupport) {
  const auto& m = humanoid();
  StandingState st;
  Standing gen(m, ContactSlots::of(m, footFrames({0, 1})), st.data);
  MotionOutput out = gen.makeOutput();
  std::vector<SupportMotion> support(2);
  for (auto& s : support) {
    s.X.translation() = Vector3d(0.1, -0.02, 0.0);
    s.V.head<3>() = Vector3d(0.3, 0.0, 0.0);
    s.A.head<3>() = Vector3d(-1.0, 0.5, 0.0);
  }
  gen.update(st.sensors, st.data, support, &out);
  const double mass = m.totalMass();
  EXPECT_TRUE(out.momentum.state.r.isApprox(st.data.com() + Vector3d(0.1, -0.02, 0.0), 1e-12));
  EXPECT_TRUE(out.momentum.state.l.isApprox(mass * Vector3d(0.3, 0.0, 0.0), 1e-12));
  EXPECT_TRUE(out.momentum.rate.head<3>().isApprox(mass * Vector3d(-1.0, 0.5, 0.0), 1e-12));
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(out.refs.contacts[s].X_surface.translation(), support[s].X.translation());
    EXPECT_EQ(out.refs.contacts[s].V_surface, support[s].V);
    EXPECT_EQ(out.refs.contacts[s].A_surface, support[s].A);
  }
  // The planned wrenches carry the support's acceleration too.
  EXPECT_LT(plannedImbalance(out).norm(), 1e-9);
}

TEST(Standing, ReversedContactOrderGivesTheSameReferencesPerFoot) {
  const auto& m = humanoid();
  StandingState st;
  Standing a(m, ContactSlots::of(m, footFrames({0, 1})), st.data);
  Standing b(m, ContactSlots::of(m, footFrames({1, 0})), st.data);
  MotionOutput oa = a.makeOutput(), ob = b.makeOutput();
  std::vector<SupportMotion> sa(2), sb(2);
  sa[0].X.translation() = sb[1].X.translation() = Vector3d(0.05, 0.0, 0.0);
  sa[1].X.translation() = sb[0].X.translation() = Vector3d(0.07, 0.0, 0.0);
  a.update(st.sensors, st.data, sa, &oa);
  b.update(st.sensors, st.data, sb, &ob);
  EXPECT_TRUE(oa.momentum.state.r.isApprox(ob.momentum.state.r, 1e-14));
  for (int foot = 0; foot < 2; ++foot) {
    const int ia = foot, ib = 1 - foot;
    EXPECT_TRUE(oa.momentum.wrench_C[ia].isApprox(ob.momentum.wrench_C[ib], 1e-12));
    EXPECT_EQ(oa.contacts[ia].surface.p_WC, ob.contacts[ib].surface.p_WC);
  }
}

SingleLegParams legParams() {
  SingleLegParams p;
  p.shift_start_s = 0.5;
  p.shift_duration_s = 1.0;
  p.unload_duration_s = 0.2;
  p.lift_height_m = 0.05;
  p.lift_duration_s = 0.4;
  p.swing_amplitude_m = 0.06;
  p.swing_frequency_hz = 0.5;
  return p;
}

TEST(SingleLeg, RejectsAnythingButTwoSlots) {
  const auto& m = humanoid();
  StandingState st;
  EXPECT_THROW(SingleLeg(m, ContactSlots::of(m, footFrames({0})), legParams(), 0, st.data),
               std::invalid_argument);
  EXPECT_THROW(SingleLeg(m, ContactSlots::of(m, footFrames({0, 1})), legParams(), 2, st.data),
               std::invalid_argument);
}

// The schedule of SingleLeg (support: feet()[support_foot], given as slot `support_slot` of
// the slot order `feet`) at the given times, per foot.
struct LegSample {
  Vector3d r;
  bool active[2];
  double bound[2];
  double preferred_fz[2];
  bool has_preferred[2];
  Vector3d p_swing;
  bool swing_tracked;
  double imbalance;
};

std::vector<LegSample> runLeg(std::initializer_list<int> feet, int support_slot,
                              const std::vector<double>& times) {
  const auto& m = humanoid();
  StandingState st(0.5 * m.totalMass() * 9.81);
  const ContactSlots slots = ContactSlots::of(m, footFrames(feet));
  SingleLeg gen(m, slots, legParams(), support_slot, st.data);
  MotionOutput out = gen.makeOutput();
  std::vector<SupportMotion> support(2);
  std::vector<LegSample> samples;
  for (double t : times) {
    st.sensors.time = t;
    // The swing foot's measured force at the first unloading tick sets the ramp's start.
    st.sensors.feet[slots.foot[gen.swingSlot()]].wrench_S[2] = 300.0;
    gen.update(st.sensors, st.data, support, &out);
    LegSample s;
    s.r = out.momentum.state.r;
    for (int foot = 0; foot < 2; ++foot) {
      const int c = slots.slot_of_foot[foot];
      s.active[foot] = out.refs.contacts[c].active;
      s.bound[foot] = out.refs.contacts[c].max_normal_force;
      s.preferred_fz[foot] = out.refs.contacts[c].preferred[2];
      s.has_preferred[foot] = out.refs.contacts[c].has_preferred;
      EXPECT_EQ(out.contacts[c].active, s.active[foot]);
    }
    s.p_swing = out.refs.contacts[gen.swingSlot()].p_swing;
    s.swing_tracked = out.swing_tracked;
    s.imbalance = plannedImbalance(out).norm();
    samples.push_back(s);
  }
  return samples;
}

TEST(SingleLeg, FollowsTheShiftUnloadLiftSwingSchedule) {
  const auto& m = humanoid();
  StandingState st;
  const SingleLegParams p = legParams();
  const double unload = p.shift_start_s + p.shift_duration_s;  // 1.5
  const double lift = p.liftOffTime();                         // 1.75
  const double lifted = p.liftedTime();                        // 2.15
  const std::vector<double> times{0.0, 1.0, 1.5, 1.6, lift - 1e-3, lift, 1.95, lifted + 1.0, 4.0};
  // Support: the left foot (feet()[0]); the right one swings.
  const auto s = runLeg({0, 1}, 0, times);
  const Vector3d com0 = st.data.com();
  Vector3d target = st.data.position(m.feet()[0]);
  target.z() = com0.z();
  const double weight = m.totalMass() * -m.gravity().z();
  // Before the shift: the initial CoM, both feet down, the weight split by where the CoM is.
  EXPECT_TRUE(s[0].r.isApprox(com0, 1e-14));
  EXPECT_TRUE(s[0].active[0] && s[0].active[1]);
  EXPECT_TRUE(s[0].has_preferred[0] && s[0].has_preferred[1]);
  EXPECT_NEAR(s[0].preferred_fz[0] + s[0].preferred_fz[1], weight, 1e-9);
  // Mid-shift (smoothstep at 1/2): half way; the support carries more than half.
  EXPECT_TRUE(s[1].r.isApprox(com0 + 0.5 * (target - com0), 1e-12));
  EXPECT_GT(s[1].preferred_fz[0], s[1].preferred_fz[1]);
  // Shift done: over the support sole, the swing foot's preferred share ~0.
  EXPECT_TRUE(s[2].r.isApprox(target, 1e-12));
  EXPECT_NEAR(s[2].preferred_fz[1], 0.0, 1e-6 * weight);
  // Unloading: the bound ramps down from the force measured at its first tick (300 N).
  EXPECT_NEAR(s[2].bound[1], 300.0, 1e-9);
  EXPECT_NEAR(s[3].bound[1], 300.0 * (1.0 - (1.6 - unload) / p.unload_duration_s), 1e-9);
  EXPECT_EQ(s[4].bound[1], 0.0);  // the hold before release
  EXPECT_TRUE(s[4].active[1]);
  EXPECT_EQ(s[4].bound[0], 1e9);
  // Lift-off: released, tracked, no preferred wrench; the swing starts at the sole.
  EXPECT_FALSE(s[5].active[1]);
  EXPECT_TRUE(s[5].active[0]);
  EXPECT_TRUE(s[5].swing_tracked);
  EXPECT_FALSE(s[5].has_preferred[0] || s[5].has_preferred[1]);
  const Vector3d p0 = st.data.position(m.feet()[1]);
  EXPECT_TRUE(s[5].p_swing.isApprox(p0, 1e-14));
  // Half way up (smoothstep 1/2).
  EXPECT_NEAR(s[6].p_swing.z(), p0.z() + 0.5 * p.lift_height_m, 1e-12);
  EXPECT_NEAR(s[6].p_swing.x(), p0.x(), 1e-14);
  // One second into the swing at 0.5 Hz: x = A sin²(π/2) = A forward, at the lift height.
  EXPECT_NEAR(s[7].p_swing.x(), p0.x() + p.swing_amplitude_m, 1e-12);
  EXPECT_NEAR(s[7].p_swing.z(), p0.z() + p.lift_height_m, 1e-14);
  for (std::size_t k = 0; k < s.size(); ++k) EXPECT_LT(s[k].imbalance, 1e-9) << times[k];
}

// The lift-off detection: a swing sole measured unloaded (f_z < 1 % m g for 3 ticks) while the
// schedule also asks less than 1 % m g of it is released at once, before the planned
// liftOffTime(), and the lift is timed from that release; a sole measured unloaded while the
// schedule still wants weight from it (mid-shift) stays in contact.
TEST(SingleLeg, ReleasesAnUnloadedSoleAtItsDetectedLiftoff) {
  const auto& m = humanoid();
  StandingState st(0.5 * m.totalMass() * 9.81);
  const ContactSlots slots = ContactSlots::of(m, footFrames({0, 1}));
  const SingleLegParams p = legParams();
  SingleLeg gen(m, slots, p, 0, st.data);
  MotionOutput out = gen.makeOutput();
  std::vector<SupportMotion> support(2);
  const double weight = m.totalMass() * -m.gravity().z();
  auto& fz = st.sensors.feet[slots.foot[1]].wrench_S[2];
  auto tick = [&](double t) {
    st.sensors.time = t;
    gen.update(st.sensors, st.data, support, &out);
  };
  // Mid-shift the schedule wants a good share of the weight on the swing foot: no release,
  // however long its sole reads zero.
  fz = 0.0;
  for (int k = 0; k < 20; ++k) tick(1.0 + 1e-3 * k);
  EXPECT_TRUE(out.refs.contacts[1].active);
  EXPECT_GT(out.refs.contacts[1].preferred[2], 0.1 * weight);
  // Near the end of the shift the preferred share drops below 1 % m g (smoothstep ≥ 0.99 from
  // x ≈ 0.942, t ≈ 1.442 s); the sole carries 300 N until 1.46 s, then nothing.
  int released_at = -1;
  double last_preferred = 0.0;
  for (int k = 0; k <= 60; ++k) {
    const double t = 1.43 + 1e-3 * k;
    fz = t < 1.46 - 1e-9 ? 300.0 : 0.0;
    tick(t);
    if (out.refs.contacts[1].active) {
      last_preferred = out.refs.contacts[1].preferred[2];
    } else if (released_at < 0) {
      released_at = k;
    }
  }
  // Released at the third unloaded tick (1.460, 1.461, 1.462), well before liftOffTime().
  ASSERT_EQ(released_at, 32);
  const double t_release = 1.43 + 1e-3 * released_at;
  EXPECT_LT(t_release, p.liftOffTime() - 0.2);
  // No force jump: the last scheduled share was below the lift-off threshold.
  EXPECT_LT(last_preferred, 0.01 * weight);
  EXPECT_GE(last_preferred, 0.0);
  // Released for good (a touch does not re-engage it); the lift runs from the release.
  fz = 50.0;
  const Vector3d p0 = st.data.position(m.feet()[1]);
  tick(t_release + 0.5 * p.lift_duration_s);
  EXPECT_FALSE(out.refs.contacts[1].active);
  EXPECT_TRUE(out.swing_tracked);
  EXPECT_FALSE(out.refs.contacts[0].has_preferred || out.refs.contacts[1].has_preferred);
  EXPECT_NEAR(out.refs.contacts[1].p_swing.z(), p0.z() + 0.5 * p.lift_height_m, 1e-12);
  EXPECT_NEAR(out.refs.contacts[1].p_swing.x(), p0.x(), 1e-14);
  tick(t_release + p.lift_duration_s + 1.0);  // 1 s into the swing at 0.5 Hz: A forward
  EXPECT_NEAR(out.refs.contacts[1].p_swing.x(), p0.x() + p.swing_amplitude_m, 1e-12);
  EXPECT_LT(plannedImbalance(out).norm(), 1e-9);
}

TEST(SingleLeg, ReversedContactOrderGivesTheSameSchedulePerFoot) {
  const std::vector<double> times{0.0, 0.9, 1.55, 1.8, 3.0};
  const auto a = runLeg({0, 1}, 0, times);  // left support, slot 0
  const auto b = runLeg({1, 0}, 1, times);  // left support, slot 1
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_TRUE(a[k].r.isApprox(b[k].r, 1e-14)) << times[k];
    for (int foot = 0; foot < 2; ++foot) {
      EXPECT_EQ(a[k].active[foot], b[k].active[foot]);
      EXPECT_EQ(a[k].bound[foot], b[k].bound[foot]);
      EXPECT_NEAR(a[k].preferred_fz[foot], b[k].preferred_fz[foot], 1e-9);
    }
    EXPECT_TRUE(a[k].p_swing.isApprox(b[k].p_swing, 1e-14));
  }
}

// A law that prefers a wrench for slot 1 only.
class PrefersSlotOne : public feedback::MomentumFeedback {
 public:
  void evaluate(double, const feedback::MomentumState& x, const feedback::MomentumReference&,
                std::span<const feedback::ContactMeasurement> contacts,
                feedback::FeedbackOutput* out) const override {
    out->momentum_rate << x.r, static_cast<double>(contacts.size()), 0, 0;
    out->has_preferred.fill(false);
    out->preferred[1] << 1, 2, 3, 4, 5, 6;
    out->has_preferred[1] = true;
  }
};

TEST(ApplyFeedback, WritesThePdLawsRateAndKeepsThePreferredWrenches) {
  const auto& m = humanoid();
  StandingState st;
  SingleLeg gen(m, ContactSlots::of(m, footFrames({0, 1})), legParams(), 0, st.data);
  MotionOutput out = gen.makeOutput();
  std::vector<SupportMotion> support(2);
  st.sensors.time = 1.0;
  gen.update(st.sensors, st.data, support, &out);
  // A measured state away from the reference.
  st.sensors.v[0] = 0.2;
  st.data.update(st.sensors.q, st.sensors.v);
  const feedback::MomentumPd pd(m.totalMass(), Vector3d(40, 40, 40), Vector3d(12, 12, 12),
                                Vector3d(4, 4, 4));
  feedback::FeedbackOutput direct, scratch;
  pd.evaluate(1.0, measuredState(st.data), out.momentum, out.contacts, &direct);
  const auto before = out.refs.contacts;
  applyFeedback(pd, 1.0, st.data, &scratch, &out);
  EXPECT_EQ(out.refs.momentum_rate, direct.momentum_rate);
  EXPECT_GT(out.refs.momentum_rate.head<3>().norm(), 1.0);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(out.refs.contacts[c].preferred, before[c].preferred);
    EXPECT_EQ(out.refs.contacts[c].has_preferred, before[c].has_preferred);
  }
  const auto x = measuredState(st.data);
  EXPECT_EQ(x.r, st.data.com());
  EXPECT_EQ(x.l, st.data.centroidalMomentum().head<3>());
  EXPECT_EQ(x.kappa, st.data.centroidalMomentum().tail<3>());
  // A law's preferred wrench replaces the slot's; the others stay.
  applyFeedback(PrefersSlotOne(), 1.0, st.data, &scratch, &out);
  EXPECT_EQ(out.refs.momentum_rate[3], 2.0);  // it saw both slots
  EXPECT_EQ(out.refs.contacts[0].preferred, before[0].preferred);
  EXPECT_EQ(out.refs.contacts[1].preferred, (Vector6() << 1, 2, 3, 4, 5, 6).finished());
  EXPECT_TRUE(out.refs.contacts[1].has_preferred);
}

TEST(ApplyFeedback, StationaryLqrAtTheReferenceReproducesThePlannedWrenches) {
  // At x = x* the LQR's feedback term vanishes: its preferred wrenches are u*, and ḣ_des the
  // planned rate (u* balances ḣ* about r* = the measured CoM).
  const auto& m = humanoid();
  StandingState st;
  Standing gen(m, ContactSlots::of(m, footFrames({0, 1})), st.data);
  MotionOutput out = gen.makeOutput();
  std::vector<SupportMotion> support(2);
  gen.update(st.sensors, st.data, support, &out);
  std::vector<contact::ContactSurface> soles{out.contacts[0].surface, out.contacts[1].surface};
  const feedback::StationaryLqr lqr(m.totalMass(), st.data.com(), soles, feedback::LqrCost{},
                                    {0.25, 0.1}, m.gravity());
  feedback::FeedbackOutput scratch;
  applyFeedback(lqr, 0.0, st.data, &scratch, &out);
  for (int c = 0; c < 2; ++c) {
    EXPECT_TRUE(out.refs.contacts[c].has_preferred);
    EXPECT_TRUE(out.refs.contacts[c].preferred.isApprox(out.momentum.wrench_C[c], 1e-9));
  }
  EXPECT_LT((out.refs.momentum_rate - out.momentum.rate).norm(), 1e-8);
}

// The lean (docs/motion.md): the light robot's hip-roll motors are too weak to hold the CoM over
// one sole with the pelvis upright (its model file: 1.40 × the limit; the estimate, from the
// initial state, 1.29); SingleLeg leans the base towards the support foot about the hip-roll
// axis, with the shift's smoothstep. The humanoid needs no lean: its base reference stays put.
TEST(SingleLeg, LeansWhereTheSupportLegCannotHoldTheShiftUpright) {
  const auto light = robot::RobotModel::fromYaml(mocca::sourceDir() / "robots/light.yaml");
  robot::RobotData d(light);
  d.update(light.nominalConfiguration(), Eigen::VectorXd::Zero(light.nv()));
  const std::vector<int> frames{light.feet()[0], light.feet()[1]};  // support: the left foot
  const SingleLegParams p = legParams();
  SingleLeg gen(light, ContactSlots::of(light, frames), p, 0, d);
  const StanceLoad& load = gen.stanceLoad();
  EXPECT_GT(load.ratio, 1.2);
  EXPECT_LT(load.ratio, 1.5);
  ASSERT_GE(load.joint, 0);
  EXPECT_STREQ(light.mj()->names + light.mj()->name_jntadr[load.joint], "left_hip_roll");
  EXPECT_GT(std::abs(load.lean_rad), 0.1);
  EXPECT_LE(std::abs(load.lean_rad), SingleLegParams::kMaxLean);
  EXPECT_LT(std::abs(load.axis_W.z()), 1e-9);  // a horizontal axis
  // The lean brings the upper body over the support foot (+y of the swing foot here).
  const Eigen::Matrix3d R0 = d.rotation(light.baseFrame());
  Eigen::Matrix3d R;
  Vector3d w;
  gen.baseReference(0.0, &R, &w);
  EXPECT_TRUE(R.isApprox(R0, 1e-14));
  EXPECT_EQ(w.norm(), 0.0);
  gen.baseReference(p.shift_start_s + p.shift_duration_s + 1.0, &R, &w);
  const Vector3d up = R * R0.transpose() * Vector3d::UnitZ();
  const double side = (d.position(frames[0]) - d.position(frames[1])).y();
  EXPECT_GT(up.y() * side, 0.0);
  EXPECT_NEAR(std::acos(std::clamp(up.z(), -1.0, 1.0)), std::abs(load.lean_rad), 1e-9);
  EXPECT_EQ(w.norm(), 0.0);
  // Mid-shift: the angular velocity is the rotation's rate (central difference).
  const double t = p.shift_start_s + 0.4 * p.shift_duration_s, h = 1e-6;
  Eigen::Matrix3d Rp, Rm;
  Vector3d wp, wm;
  gen.baseReference(t + h, &Rp, &wp);
  gen.baseReference(t - h, &Rm, &wm);
  gen.baseReference(t, &R, &w);
  const Eigen::AngleAxisd dR(Rp * Rm.transpose());
  EXPECT_LT((dR.angle() * dR.axis() / (2 * h) - w).norm(), 1e-6);
  EXPECT_GT(w.norm(), 0.01);

  // The humanoid: well within its limits, no lean.
  const auto& m = humanoid();
  StandingState st;
  SingleLeg hum(m, ContactSlots::of(m, footFrames({0, 1})), p, 0, st.data);
  EXPECT_GT(hum.stanceLoad().ratio, 0.1);
  EXPECT_LT(hum.stanceLoad().ratio, SingleLegParams::kLeanTorqueFraction);
  EXPECT_EQ(hum.stanceLoad().lean_rad, 0.0);
  hum.baseReference(p.shift_start_s + p.shift_duration_s, &R, &w);
  EXPECT_TRUE(R.isApprox(st.data.rotation(m.baseFrame()), 1e-14));
}

}  // namespace
}  // namespace mocca::motion
