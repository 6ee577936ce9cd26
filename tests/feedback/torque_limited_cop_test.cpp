// The torque-limited CoP bound (supportPolygonOf with SoleTorqueLimit): the polygon against closed
// forms on two level soles (one sole alone keeps its corners), against a support function computed
// independently over a fine grid of load splits, unchanged bit for bit when no limit binds, and the
// PD's bound putting the ZMP where the ankle's torque leaves it.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mocca/feedback/momentum_feedback.hpp"

namespace {

using namespace mocca::feedback;

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
constexpr double kMass = 30.0, kHeight = 0.68;
constexpr double kWeight = kMass * 9.81;  // 294.3 N
using Hull = std::array<Eigen::Vector2d, kMaxPolygon + 1>;

// The light robot's soles: half-extents 0.08 × 0.045 at (0, ±y0), level, yawed by psi.
ContactMeasurement sole(double x0, double y0, double psi = 0.0) {
  ContactMeasurement c;
  c.active = true;
  c.surface.p_WC = Eigen::Vector3d(x0, y0, 0.0);
  c.surface.R_WC = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.surface.half_extents = Eigen::Vector2d(0.08, 0.045);
  return c;
}

SoleTorqueLimit ankle(double pitch_nm, double roll_nm, double ax = 0.0, double ay = 0.0) {
  SoleTorqueLimit l;
  l.torque_nm = Eigen::Vector2d(pitch_nm, roll_nm);
  l.axis_C = Eigen::Vector2d(ax, ay);
  return l;
}

double support(const Hull& h, int m, const Eigen::Vector2d& d) {
  double s = -1e300;
  for (int i = 0; i < m; ++i) s = std::max(s, d.dot(h[i]));
  return s;
}

// The support function of the exact set, independently: max over a grid of load splits w of
// d·(w c_a + (1 − w) c_b) + Σ per sole and axis the interval end that d's component picks.
double supportByGrid(const std::array<ContactMeasurement, 2>& soles,
                     const std::array<SoleTorqueLimit, 2>& lim, double f_z, double margin,
                     const Eigen::Vector2d& d) {
  double best = -1e300;
  for (int g = 0; g <= 20000; ++g) {
    const double w = g / 20000.0;
    double s = 0.0;
    for (int i = 0; i < 2; ++i) {
      const double wi = i == 0 ? w : 1.0 - w;
      const auto& c = soles[i].surface;
      s += wi * d.dot(c.p_WC.head<2>());
      for (int k = 0; k < 2; ++k) {
        const double h = std::max(c.half_extents(k) - margin, 0.5 * c.half_extents(k));
        const double t = lim[i].torque_nm(k) / f_z, a = lim[i].axis_C(k);
        const double lo = std::max(-wi * h, wi * a - t), hi = std::min(wi * h, wi * a + t);
        const double dk = d.dot(c.R_WC.col(k).head<2>());
        s += dk > 0.0 ? dk * hi : dk * lo;
      }
    }
    best = std::max(best, s);
  }
  return best;
}

// One sole alone: the corners' hull bit for bit, binding limits or not (a ZMP beyond the ankle's
// reach is the hip strategy's there).
TEST(TorqueLimitedCop, OneSoleKeepsTheCornersHull) {
  const std::array<ContactMeasurement, 1> c{sole(0.1, 0.07, 0.2)};
  const std::array<SoleTorqueLimit, 1> lim{ankle(11.0, 6.0)};
  Hull a, b;
  double za = 0.0, zb = 0.0;
  const int ma = supportPolygonOf(c, 0.02, {}, kWeight, &a, &za);
  const int mb = supportPolygonOf(c, 0.02, lim, kWeight, &b, &zb);
  ASSERT_EQ(ma, 4);
  ASSERT_EQ(mb, 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a[i].x(), b[i].x());
    EXPECT_EQ(a[i].y(), b[i].y());
  }
}

TEST(TorqueLimitedCop, NoBindingLimitGivesTheCornersHullBitForBit) {
  const std::array<ContactMeasurement, 2> c{sole(0.0, 0.07, 0.1), sole(0.02, -0.07, -0.2)};
  const std::array<SoleTorqueLimit, 2> strong{ankle(200.0, 150.0), ankle(200.0, 150.0)};
  Hull a, b;
  double za = 0.0, zb = 0.0;
  const int ma = supportPolygonOf(c, 0.02, {}, kWeight, &a, &za);
  const int mb = supportPolygonOf(c, 0.02, strong, kWeight, &b, &zb);
  ASSERT_EQ(ma, mb);
  for (int i = 0; i < ma; ++i) {
    EXPECT_EQ(a[i].x(), b[i].x());
    EXPECT_EQ(a[i].y(), b[i].y());
  }
  // Infinite limits (SoleTorqueLimit's default) and no normal force: the same.
  const std::array<SoleTorqueLimit, 2> none{};
  EXPECT_EQ(supportPolygonOf(c, 0.02, none, kWeight, &b, &zb), ma);
  EXPECT_EQ(supportPolygonOf(c, 0.02, strong, 0.0, &b, &zb), ma);
  for (int i = 0; i < ma; ++i) EXPECT_EQ(a[i].x(), b[i].x());
}

// Two level soles 0.14 m apart: the lateral edge at the sole centre + τ_roll / F (all the load on
// one sole), the front edge in the middle at 2 τ_pitch / F (both ankles, half the load each).
TEST(TorqueLimitedCop, DoubleSupportClosedForms) {
  const std::array<ContactMeasurement, 2> c{sole(0.0, 0.07), sole(0.0, -0.07)};
  const std::array<SoleTorqueLimit, 2> lim{ankle(11.0, 6.0), ankle(11.0, 6.0)};
  Hull h;
  double z_s = 0.0;
  const int m = supportPolygonOf(c, 0.0, lim, kWeight, &h, &z_s);
  ASSERT_GE(m, 4);
  const double tx = 11.0 / kWeight, ty = 6.0 / kWeight;
  EXPECT_NEAR(support(h, m, {0.0, 1.0}), 0.07 + ty, 1e-15);
  EXPECT_NEAR(support(h, m, {0.0, -1.0}), 0.07 + ty, 1e-15);
  EXPECT_NEAR(support(h, m, {1.0, 0.0}), 2.0 * tx, 1e-15);  // 0.0748 < 0.08
  EXPECT_NEAR(support(h, m, {-1.0, 0.0}), 2.0 * tx, 1e-15);
  // Twice the load: the lateral reach halves.
  const int m2 = supportPolygonOf(c, 0.0, lim, 2.0 * kWeight, &h, &z_s);
  EXPECT_NEAR(support(h, m2, {0.0, 1.0}), 0.07 + 0.5 * ty, 1e-15);
  // Pitch axes 1 cm forward of the sole centres, 4 N·m (t = 0.0136 m), half-lengths shrunk to
  // 0.04: front edge 2 t + a (both ankles, each w a + t), back edge −(2 t − a).
  const std::array<SoleTorqueLimit, 2> fwd{ankle(4.0, 6.0, 0.01), ankle(4.0, 6.0, 0.01)};
  const int m3 = supportPolygonOf(c, 0.04, fwd, kWeight, &h, &z_s);
  const double t4 = 4.0 / kWeight;
  EXPECT_NEAR(support(h, m3, {1.0, 0.0}), 2.0 * t4 + 0.01, 1e-15);
  EXPECT_NEAR(support(h, m3, {-1.0, 0.0}), 2.0 * t4 - 0.01, 1e-15);
  // Without limits the front edge is the sole's 0.08 and the side 0.07 + 0.045.
  const int m0 = supportPolygonOf(c, 0.0, {}, kWeight, &h, &z_s);
  EXPECT_NEAR(support(h, m0, {1.0, 0.0}), 0.08, 1e-15);
  EXPECT_NEAR(support(h, m0, {0.0, 1.0}), 0.115, 1e-15);
}

// Random soles, yaws, limits, axis offsets, margins and loads: the polygon's support function
// in 64 directions equals the grid's (to the grid's resolution), so the hull is the exact set.
TEST(TorqueLimitedCop, RandomPairsMatchTheSupportFunction) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const std::array<ContactMeasurement, 2> c{
        sole(0.05 * u(rng), 0.07 + 0.03 * u(rng), 0.3 * u(rng)),
        sole(0.05 * u(rng), -0.07 + 0.03 * u(rng), 0.3 * u(rng))};
    const std::array<SoleTorqueLimit, 2> lim{
        ankle(2.0 + 20.0 * pos(rng), 1.0 + 10.0 * pos(rng), 0.01 * u(rng), 0.005 * u(rng)),
        ankle(2.0 + 20.0 * pos(rng), 1.0 + 10.0 * pos(rng), 0.01 * u(rng), 0.005 * u(rng))};
    const double f_z = kWeight * (0.5 + pos(rng)), margin = 0.02 * pos(rng);
    Hull h;
    double z_s = 0.0;
    const int m = supportPolygonOf(c, margin, lim, f_z, &h, &z_s);
    ASSERT_GE(m, 3) << "trial " << trial;
    for (int k = 0; k < 64; ++k) {
      const double a = 2.0 * M_PI * k / 64;
      const Eigen::Vector2d d(std::cos(a), std::sin(a));
      // The grid misses a kink by at most 1/20000 of a load split (< 3e-5 m of a 0.5 m span).
      EXPECT_NEAR(support(h, m, d), supportByGrid(c, lim, f_z, margin, d), 2e-5)
          << "trial " << trial << " direction " << k;
    }
  }
}

// The PD's bound with torque limits in double support: a large sideways rate ends with its ZMP at
// the loaded sole's ankle-roll reach, 0.07 + τ / f_z, inside the 0.07 + 0.025 that the 20 mm
// shrink alone allows; the LQR's scale with the same limits puts it there too.
TEST(TorqueLimitedCop, BoundsPutTheZmpAtTheAnklesReach) {
  const std::array<ContactMeasurement, 2> c{sole(0.0, 0.07), sole(0.0, -0.07)};
  CopBound bound{.enabled = true, .margin_m = 0.02, .min_margin_m = 0.0};
  Vector6 rate, plain;
  rate << 0.0, -500.0, 0.0, 0.0, 0.0, 0.0;  // the ZMP far to +y
  plain = rate;
  const Eigen::Vector3d r(0.0, 0.0, kHeight);
  boundRateByCop(kMass, kGravity, r, Eigen::Vector3d::Zero(), c, bound, Vector6::Zero(), &plain);
  bound.torque_limits = true;
  bound.soles[0] = bound.soles[1] = ankle(11.0, 6.0);
  const double s =
      boundRateByCop(kMass, kGravity, r, Eigen::Vector3d::Zero(), c, bound, Vector6::Zero(), &rate);
  EXPECT_GT(s, 0.0);
  EXPECT_LT(s, 1.0);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, r, 0.0, plain.head<3>()).y(), 0.095, 1e-12);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, r, 0.0, rate.head<3>()).y(), 0.07 + 6.0 / kWeight, 1e-12);
  // With l̇_z = 0.2 m g the normal force is 1.2 m g: the reach shrinks to τ / (1.2 m g).
  rate << 0.0, -500.0, 0.2 * kWeight, 0.0, 0.0, 0.0;
  boundRateByCop(kMass, kGravity, r, Eigen::Vector3d::Zero(), c, bound, Vector6::Zero(), &rate);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, r, 0.0, rate.head<3>()).y(), 0.07 + 6.0 / (1.2 * kWeight),
              1e-12);
  const Eigen::Vector3d ff(0.0, 0.0, 0.0), full(0.0, -500.0, 0.0);
  const double alpha = copFeedbackScale(kMass, kGravity, r, c, 0.02, ff, full, bound.soles);
  EXPECT_GT(alpha, 0.0);
  EXPECT_LT(alpha, 1.0);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, r, 0.0, alpha * full).y(), 0.07 + 6.0 / kWeight, 1e-12);
  // One sole alone (the right one lifted): the rate is bounded as without limits.
  std::array<ContactMeasurement, 2> one = c;
  one[1].active = false;
  Vector6 a, b;
  a << 0.0, -500.0, 0.0, 0.0, 0.0, 0.0;
  b = a;
  const Eigen::Vector3d r1(0.0, 0.07, kHeight);
  CopBound off = bound;
  off.torque_limits = false;
  boundRateByCop(kMass, kGravity, r1, Eigen::Vector3d::Zero(), one, bound, Vector6::Zero(), &a);
  boundRateByCop(kMass, kGravity, r1, Eigen::Vector3d::Zero(), one, off, Vector6::Zero(), &b);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(a[i], b[i]);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, r1, 0.0, a.head<3>()).y(), 0.095, 1e-12);
}

}  // namespace
