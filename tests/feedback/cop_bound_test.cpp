// boundRateByCop: the bounded rate's implied ZMP lies inside the support polygon (checked against
// the rectangle the soles span, computed independently), its horizontal direction is kept, and a
// rate whose ZMP is already inside is returned bit for bit (also through MomentumPd).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mocca/feedback/momentum_feedback.hpp"

namespace {

using namespace mocca::feedback;

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
constexpr double kMass = 73.6, kMargin = 0.02;

// Two level soles (half-extents 0.11 × 0.06) at (x0, ±w, z); their hull, shrunk by kMargin, is
// the rectangle |x − x0| ≤ 0.09, |y| ≤ w + 0.04.
std::array<ContactMeasurement, 2> twoSoles(double x0, double w, double z) {
  std::array<ContactMeasurement, 2> c;
  for (int i = 0; i < 2; ++i) {
    c[i].active = true;
    c[i].surface.p_WC = Eigen::Vector3d(x0, i == 0 ? w : -w, z);
    c[i].surface.half_extents = Eigen::Vector2d(0.11, 0.06);
  }
  return c;
}

// Normalised distance of p from the rectangle's centre (≤ 1 inside, 1 on the edge).
double rectangleNorm(const Eigen::Vector2d& p, double x0, double w) {
  return std::max(std::abs(p.x() - x0) / 0.09, std::abs(p.y()) / (w + 0.04));
}

TEST(CopBound, SidewaysRateIsScaledToTheOuterEdgeKeepingItsDirection) {
  const auto soles = twoSoles(0.0, 0.1, 0.0);
  const Eigen::Vector3d r(0.0, 0.0, 0.8);
  Vector6 rate;
  rate << 30.0, -400.0, 20.0, 1.0, 2.0, 3.0;
  const Vector6 before = rate;
  const double s = boundRateByCop(kMass, kGravity, r, soles, kMargin, Vector6::Zero(), &rate);
  // p_y = −0.8 l̇_y / (m g + l̇_z) must be 0.14: l̇_y = −0.14 (m g + 20) / 0.8.
  const double fz = kMass * 9.81 + 20.0;
  EXPECT_NEAR(rate[1], -0.14 * fz / 0.8, 1e-9);
  EXPECT_NEAR(s, rate[1] / before[1], 1e-12);
  EXPECT_NEAR(rate[0] * before[1] - rate[1] * before[0], 0.0, 1e-9);  // direction kept
  for (int i = 2; i < 6; ++i) EXPECT_EQ(rate[i], before[i]);
  const Eigen::Vector2d p = impliedZmp(kMass, kGravity, r, 0.0, rate.head<3>());
  EXPECT_NEAR(p.y(), 0.14, 1e-9);
}

TEST(CopBound, RandomRatesEndInsideTheRectangleOrAreUntouched) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int clipped = 0, untouched = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double x0 = 0.05 * u(rng), w = 0.1 + 0.05 * u(rng), z = 0.1 * u(rng);
    const auto soles = twoSoles(x0, w, z);
    const Eigen::Vector3d r(x0 + 0.05 * u(rng), 0.1 * u(rng), z + 0.8 + 0.1 * u(rng));
    Vector6 ref = Vector6::Zero(), rate;
    if (trial % 2) ref.head<2>() << 20.0 * u(rng), 20.0 * u(rng);
    for (int i = 0; i < 6; ++i) rate[i] = 200.0 * u(rng);
    const Vector6 before = rate;
    const double z_s = z;
    const double n0 = rectangleNorm(impliedZmp(kMass, kGravity, r, z_s, before.head<3>()), x0, w);
    const Eigen::Vector3d lref(ref[0], ref[1], before[2]);
    const double nref = rectangleNorm(impliedZmp(kMass, kGravity, r, z_s, lref), x0, w);
    const double s = boundRateByCop(kMass, kGravity, r, soles, kMargin, ref, &rate);
    const double n1 = rectangleNorm(impliedZmp(kMass, kGravity, r, z_s, rate.head<3>()), x0, w);
    if (n0 <= 1.0 - 1e-9) {
      for (int i = 0; i < 6; ++i) EXPECT_EQ(rate[i], before[i]) << trial;  // bit for bit
      EXPECT_EQ(s, 1.0);
      ++untouched;
    } else if (nref < 1.0) {
      EXPECT_NEAR(n1, 1.0, 1e-9) << trial;  // on the edge, not beyond
      const Eigen::Vector2d a = ref.head<2>(), d0 = before.head<2>() - a, d1 = rate.head<2>() - a;
      EXPECT_NEAR(d1.x() * d0.y() - d1.y() * d0.x(), 0.0, 1e-7) << trial;
      EXPECT_GE(d1.dot(d0), 0.0);
      EXPECT_LT(s, 1.0);
      ++clipped;
    }
    for (int i = 2; i < 6; ++i) EXPECT_EQ(rate[i], before[i]);
  }
  EXPECT_GT(clipped, 200);
  EXPECT_GT(untouched, 200);
}

TEST(CopBound, RotatedSoleAndPointContacts) {
  // One sole turned by 45° about z: the bounded ZMP, in the sole frame, on the shrunk rectangle.
  std::array<ContactMeasurement, 1> sole;
  sole[0].active = true;
  sole[0].surface.R_WC = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sole[0].surface.half_extents = Eigen::Vector2d(0.11, 0.06);
  const Eigen::Vector3d r(0.0, 0.0, 0.8);
  Vector6 rate;
  rate << 150.0, 40.0, 0.0, 0.0, 0.0, 0.0;
  boundRateByCop(kMass, kGravity, r, sole, kMargin, Vector6::Zero(), &rate);
  const Eigen::Vector2d p = impliedZmp(kMass, kGravity, r, 0.0, rate.head<3>());
  const Eigen::Vector3d p_C = sole[0].surface.R_WC.transpose() * Eigen::Vector3d(p.x(), p.y(), 0);
  EXPECT_NEAR(std::max(std::abs(p_C.x()) / 0.09, std::abs(p_C.y()) / 0.04), 1.0, 1e-9);
  // Three point contacts (a triangle): the ZMP stops on the edge x = −0.2.
  std::array<ContactMeasurement, 3> pts;
  const Eigen::Vector3d where[] = {{-0.2, -0.2, 0}, {-0.2, 0.2, 0}, {0.3, 0.0, 0}};
  for (int i = 0; i < 3; ++i) {
    pts[i].active = true;
    pts[i].surface.type = mocca::contact::ContactType::kPoint;
    pts[i].surface.p_WC = where[i];
  }
  rate << 500.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  boundRateByCop(kMass, kGravity, r, pts, kMargin, Vector6::Zero(), &rate);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, r, 0.0, rate.head<3>()).x(), -0.2, 1e-9);
  // No support below the CoM's reach (all slots inactive): untouched.
  pts[0].active = pts[1].active = pts[2].active = false;
  rate[0] = 1e4;
  const Vector6 big = rate;
  EXPECT_EQ(boundRateByCop(kMass, kGravity, r, pts, kMargin, Vector6::Zero(), &rate), 1.0);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(rate[i], big[i]);
}

TEST(CopBound, MomentumPdUnclippedCaseIsBitForBitAndClippedCaseIsInside) {
  const Eigen::Vector3d kp(40, 40, 40), kd(12, 12, 12), kk(4, 4, 4);
  CopBound on;
  on.enabled = true;
  const MomentumPd plain(kMass, kp, kd, kk), bounded(kMass, kp, kd, kk, on, kGravity);
  const auto soles = twoSoles(0.0, 0.1, 0.0);
  MomentumReference ref;
  ref.state.r = Eigen::Vector3d(0.0, 0.0, 0.8);
  MomentumState x = ref.state;
  FeedbackOutput a, b;
  x.r.y() = 0.01;  // small: the ZMP stays inside
  x.l.y() = 5.0;
  plain.evaluate(0.0, x, ref, soles, &a);
  bounded.evaluate(0.0, x, ref, soles, &b);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(a.momentum_rate[i], b.momentum_rate[i]);
  x.l.y() = 40.0;  // a push's momentum: the PD asks for more than the soles give
  plain.evaluate(0.0, x, ref, soles, &a);
  bounded.evaluate(0.0, x, ref, soles, &b);
  EXPECT_GT(rectangleNorm(impliedZmp(kMass, kGravity, x.r, 0.0, a.momentum_rate.head<3>()), 0, 0.1),
            1.0);
  EXPECT_NEAR(
      rectangleNorm(impliedZmp(kMass, kGravity, x.r, 0.0, b.momentum_rate.head<3>()), 0, 0.1), 1.0,
      1e-9);
}

}  // namespace
