// captureMargin: the CoP bound's shrink yields to the capture point (closed forms on a level
// rectangle, computed by hand and independently of the hull code), and the PD's bound with it
// keeps the implied ZMP on the edge of the rectangle shrunk by that margin.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mocca/feedback/momentum_feedback.hpp"

namespace {

using namespace mocca::feedback;

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
constexpr double kMass = 73.6, kHeight = 0.8;
const CopBound kBound{.enabled = true, .margin_m = 0.02, .min_margin_m = 0.005};

// One level sole (half-extents 0.11 × 0.06) centred at (x0, y0, z).
std::array<ContactMeasurement, 1> oneSole(double x0, double y0, double z) {
  std::array<ContactMeasurement, 1> c;
  c[0].active = true;
  c[0].surface.p_WC = Eigen::Vector3d(x0, y0, z);
  c[0].surface.half_extents = Eigen::Vector2d(0.11, 0.06);
  return c;
}

double omega() { return std::sqrt(9.81 / kHeight); }

// The linear momentum that puts the capture point at the CoM's ground point + offset.
Eigen::Vector3d momentumFor(const Eigen::Vector2d& offset) {
  return Eigen::Vector3d(kMass * omega() * offset.x(), kMass * omega() * offset.y(), 0.0);
}

TEST(CaptureMargin, HandComputedCases) {
  const auto sole = oneSole(0.0, 0.0, 0.0);
  const Eigen::Vector3d r(0.0, 0.0, kHeight);
  // At rest over the centre: ξ 0.06 from the side edges, 0.06 − 0.005 > 0.02: the margin.
  EXPECT_EQ(captureMargin(kMass, kGravity, r, Eigen::Vector3d::Zero(), sole, kBound), 0.02);
  // ξ at y = −0.045: 0.015 from the edge y = −0.06 → 0.015 − 0.005 = 0.010.
  EXPECT_NEAR(captureMargin(kMass, kGravity, r, momentumFor({0.0, -0.045}), sole, kBound), 0.010,
              1e-12);
  // ξ at x = 0.088: 0.022 from the toe → 0.017.
  EXPECT_NEAR(captureMargin(kMass, kGravity, r, momentumFor({0.088, 0.0}), sole, kBound), 0.017,
              1e-12);
  // ξ 2 cm outside the sole (y = 0.08): the least margin.
  EXPECT_EQ(captureMargin(kMass, kGravity, r, momentumFor({0.0, 0.08}), sole, kBound), 0.005);
  // ξ at (0.1, 0.05): 0.010 from both edges → 0.005 (the clamp meets the subtraction).
  EXPECT_NEAR(captureMargin(kMass, kGravity, r, momentumFor({0.1, 0.05}), sole, kBound), 0.005,
              1e-12);
  // The CoM off the sole centre and a raised sole: only r − p_sole and r_z − z_s count.
  const auto raised = oneSole(0.3, -0.2, 0.1);
  const Eigen::Vector3d r2(0.3 + 0.02, -0.2, 0.1 + kHeight);
  EXPECT_NEAR(captureMargin(kMass, kGravity, r2, momentumFor({0.07, 0.0}), raised, kBound),
              0.11 - 0.09 - 0.005, 1e-12);
}

TEST(CaptureMargin, OffOrDegenerateGivesTheMarginBitForBit) {
  const auto sole = oneSole(0.0, 0.0, 0.0);
  const Eigen::Vector3d r(0.0, 0.0, kHeight);
  const Eigen::Vector3d l = momentumFor({0.0, 0.058});  // would claim the room
  CopBound off = kBound;
  off.min_margin_m = 0.0;
  EXPECT_EQ(captureMargin(kMass, kGravity, r, l, sole, off), 0.02);
  off.min_margin_m = 0.02;  // not below the margin
  EXPECT_EQ(captureMargin(kMass, kGravity, r, l, sole, off), 0.02);
  const Eigen::Vector3d nan(std::nan(""), 0.0, 0.0);
  EXPECT_EQ(captureMargin(kMass, kGravity, r, nan, sole, kBound), 0.02);
  EXPECT_EQ(captureMargin(kMass, kGravity, nan, l, sole, kBound), 0.02);
  EXPECT_EQ(captureMargin(kMass, kGravity, Eigen::Vector3d(0.0, 0.0, -0.1), l, sole, kBound),
            0.02);  // the CoM below the sole
  std::array<ContactMeasurement, 1> none = sole;
  none[0].active = false;
  EXPECT_EQ(captureMargin(kMass, kGravity, r, l, none, kBound), 0.02);
  EXPECT_EQ(captureMargin(kMass, Eigen::Vector3d(0.0, 0.0, 9.81), r, l, sole, kBound), 0.02);
}

// Random states over a level rectangle: the margin is clamp(d − 0.005, 0.005, 0.02) with d the
// capture point's distance to the nearest edge line, computed here from the rectangle directly.
TEST(CaptureMargin, RandomStatesMatchTheRectangleClosedForm) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double x0 = 0.2 * u(rng), y0 = 0.2 * u(rng), z = 0.05 * u(rng);
    const auto sole = oneSole(x0, y0, z);
    const Eigen::Vector3d r(x0 + 0.05 * u(rng), y0 + 0.03 * u(rng), z + 0.7 + 0.2 * u(rng));
    const Eigen::Vector3d l(30.0 * u(rng), 30.0 * u(rng), 5.0 * u(rng));
    const double w = std::sqrt(9.81 / (r.z() - z));
    const double xi_x = r.x() + l.x() / (kMass * w) - x0, xi_y = r.y() + l.y() / (kMass * w) - y0;
    const double d = std::min(0.11 - std::abs(xi_x), 0.06 - std::abs(xi_y));
    const double expected = std::clamp(d - 0.005, 0.005, 0.02);
    EXPECT_NEAR(captureMargin(kMass, kGravity, r, l, sole, kBound), expected, 1e-12)
        << "trial " << trial;
  }
}

// Two soles: the depth is to the hull's outer edge, not to a sole's own edge.
TEST(CaptureMargin, DoubleSupportMeasuresToTheHullEdge) {
  std::array<ContactMeasurement, 2> soles;
  for (int i = 0; i < 2; ++i) {
    soles[i].active = true;
    soles[i].surface.p_WC = Eigen::Vector3d(0.0, i == 0 ? 0.1 : -0.1, 0.0);
    soles[i].surface.half_extents = Eigen::Vector2d(0.11, 0.06);
  }
  const Eigen::Vector3d r(0.0, 0.0, kHeight);
  // ξ at y = 0.1 (over the left sole's centre): 0.06 from the hull's edge y = 0.16.
  EXPECT_EQ(captureMargin(kMass, kGravity, r, momentumFor({0.0, 0.1}), soles, kBound), 0.02);
  // ξ at y = 0.148: 0.012 → 0.007.
  EXPECT_NEAR(captureMargin(kMass, kGravity, r, momentumFor({0.0, 0.148}), soles, kBound), 0.007,
              1e-12);
}

// The bound with the capture margin: a large sideways rate ends with its ZMP on the edge of the
// sole shrunk by the capture margin (here 0.010: the edge at y = −0.05, not −0.04).
TEST(CaptureMargin, BoundedZmpReachesTheEdgeTheCapturePointNeeds) {
  const auto sole = oneSole(0.0, 0.0, 0.0);
  const Eigen::Vector3d r(0.0, 0.0, kHeight);
  const Eigen::Vector3d l = momentumFor({0.0, -0.045});
  Vector6 rate;
  rate << 0.0, 500.0, 0.0, 0.0, 0.0, 0.0;  // decelerating: the ZMP far to −y
  Vector6 fixed = rate;
  boundRateByCop(kMass, kGravity, r, l, sole, kBound, Vector6::Zero(), &rate);
  boundRateByCop(kMass, kGravity, r, sole, kBound.margin_m, Vector6::Zero(), &fixed);
  // p_y = −0.8 l̇_y / (m g): −0.05 → l̇_y = 0.05 m g / 0.8.
  EXPECT_NEAR(rate[1], 0.05 * kMass * 9.81 / kHeight, 1e-9);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, r, 0.0, rate.head<3>()).y(), -0.05, 1e-12);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, r, 0.0, fixed.head<3>()).y(), -0.04, 1e-12);
}

// MomentumPd: with the capture point deep inside it is bit for bit the fixed-margin PD; near the
// edge its bounded ZMP lies beyond the fixed margin's edge, on the captureMargin one.
TEST(CaptureMargin, MomentumPdUsesTheCaptureMargin) {
  const auto sole = oneSole(0.0, 0.0, 0.0);
  const Eigen::Vector3d kp(40.0, 40.0, 40.0), kd(12.0, 12.0, 12.0), kk(4.0, 4.0, 4.0);
  CopBound fixed_bound = kBound;
  fixed_bound.min_margin_m = 0.0;
  const MomentumPd pd(kMass, kp, kd, kk, kBound), fixed(kMass, kp, kd, kk, fixed_bound);
  MomentumReference ref;
  ref.state.r = Eigen::Vector3d(0.0, 0.0, kHeight);
  MomentumState x = ref.state;
  FeedbackOutput a, b;
  // A CoM 0.03 m to −y at rest: ξ 0.03 from the edge (margin 0.02 kept), the PD's pull
  // (0.03 × 40 m = 88 N) puts the ZMP at −0.03 − 0.8 · 88 / (m g) = −0.128: bounded.
  x.r.y() = -0.03;
  pd.evaluate(0.0, x, ref, sole, &a);
  fixed.evaluate(0.0, x, ref, sole, &b);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(a.momentum_rate[i], b.momentum_rate[i]);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, x.r, 0.0, a.momentum_rate.head<3>()).y(), -0.04, 1e-12);
  // The same CoM moving to −y at 0.04 m/s: ξ_y = −0.03 − 0.04 / ω, 0.03 − 0.04 / ω from the edge.
  x.l.y() = -0.04 * kMass;
  const double m_eff = 0.03 - 0.04 / omega() - 0.005;
  EXPECT_NEAR(captureMargin(kMass, kGravity, x.r, x.l, sole, kBound), m_eff, 1e-12);
  pd.evaluate(0.0, x, ref, sole, &a);
  fixed.evaluate(0.0, x, ref, sole, &b);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, x.r, 0.0, a.momentum_rate.head<3>()).y(), -(0.06 - m_eff),
              1e-12);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, x.r, 0.0, b.momentum_rate.head<3>()).y(), -0.04, 1e-12);
}

}  // namespace
