// The CoP bound on the LQR law (evaluateLaw with a CopBound, copFeedbackScale): the whole feedback
// term is scaled by one α, so that the bounded rate's implied ZMP lies on the edge of the support
// polygon (the rectangle the soles span, computed independently here); the preferred wrenches are
// scaled by the same α and still sum to ḣ_des (re-summed here by hand); a rate whose ZMP is
// already inside is returned bit for bit, also through StationaryLqr and TimeVaryingLqr.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fixtures.hpp"
#include "mocca/feedback/lqr.hpp"

namespace {

using namespace mocca;
using namespace mocca::feedback;

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
constexpr double kMass = fixtures::kMass, kMargin = 0.02;
const Eigen::Vector3d kCom(0.0, 0.0, 0.8);

// fixtures::staticPlan's soles: (0, ±0.1, 0), half-extents 0.11 × 0.06; shrunk by kMargin their
// hull is the rectangle |x| ≤ 0.09, |y| ≤ 0.14.
std::vector<contact::ContactSurface> soles() {
  std::vector<contact::ContactSurface> s(2);
  for (int i = 0; i < 2; ++i) {
    s[i].p_WC = Eigen::Vector3d(0.0, i == 0 ? 0.1 : -0.1, 0.0);
    s[i].half_extents = Eigen::Vector2d(0.11, 0.06);
  }
  return s;
}

std::vector<ContactMeasurement> measured() {
  std::vector<ContactMeasurement> c(2);
  const auto s = soles();
  for (int i = 0; i < 2; ++i) c[i] = {true, s[i]};
  return c;
}

double rectangleNorm(const Eigen::Vector2d& p) {
  return std::max(std::abs(p.x()) / 0.09, std::abs(p.y()) / 0.14);
}

MomentumReference standing() {
  MomentumReference ref;
  ref.state.r = kCom;
  for (int i = 0; i < 2; ++i) ref.wrench_C[i] << 0.0, 0.0, 0.5 * kMass * 9.81, 0.0, 0.0, 0.0;
  return ref;
}

// ḣ of the preferred wrenches about r, summed by hand (level soles: R = I).
Vector6 rateOf(const FeedbackOutput& out, const std::vector<ContactMeasurement>& c,
               const Eigen::Vector3d& r) {
  Vector6 h = Vector6::Zero();
  h.head<3>() = kMass * kGravity;
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d f = out.preferred[i].head<3>();
    h.head<3>() += f;
    h.tail<3>() += out.preferred[i].tail<3>() + (c[i].surface.p_WC - r).cross(f);
  }
  return h;
}

// The bounded output is one scale of the free one's feedback term: its rate is the rate of its
// preferred wrenches (by hand), and rate − feed-forward = α (free rate − feed-forward).
void expectOneScale(const FeedbackOutput& bounded, const FeedbackOutput& free,
                    const FeedbackOutput& ff, double alpha,
                    const std::vector<ContactMeasurement>& c, const Eigen::Vector3d& r,
                    double tol) {
  const Vector6 by_hand = rateOf(bounded, c, r);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(bounded.momentum_rate[k], by_hand[k], tol) << k;
    EXPECT_NEAR(bounded.momentum_rate[k] - ff.momentum_rate[k],
                alpha * (free.momentum_rate[k] - ff.momentum_rate[k]), tol)
        << k;
  }
}

CopBound bounded() {
  CopBound b;
  b.enabled = true;
  b.margin_m = kMargin;
  return b;
}

class LqrCopBound : public ::testing::Test {
 protected:
  LqrCopBound()
      : lqr_(kMass, kCom, soles(), LqrCost{}, {}, kGravity),
        entry_(lqr_.select(3u, {-1.0})),
        gains_(lawGains(kMass, entry_->P, entry_->model)) {}
  StationaryLqr lqr_;
  const StationaryLqr::Entry* entry_;
  LawGains gains_;
  const std::vector<ContactMeasurement> contacts_ = measured();
  const CopBound bound_ = bounded();
};

TEST_F(LqrCopBound, ForwardRunawayIsScaledOntoTheEdgeWithConsistentWrenches) {
  const MomentumReference ref = standing();
  MomentumState x = ref.state;
  x.l = kMass * Eigen::Vector3d(0.8, 0.0, 0.0);
  FeedbackOutput free, bounded, ff;
  EXPECT_EQ(evaluateLaw(kMass, kGravity, x, ref, contacts_, gains_, &free), 1.0);
  const double alpha = evaluateLaw(kMass, kGravity, x, ref, contacts_, gains_, &bounded, bound_);
  evaluateLaw(kMass, kGravity, x, ref, contacts_, LawGains{}, &ff);  // no feedback term: α = 0
  ASSERT_GT(rectangleNorm(impliedZmp(kMass, kGravity, x.r, 0.0, free.momentum_rate.head<3>())),
            1.0);
  ASSERT_GT(alpha, 0.0);
  ASSERT_LT(alpha, 1.0);
  const Eigen::Vector2d p = impliedZmp(kMass, kGravity, x.r, 0.0, bounded.momentum_rate.head<3>());
  EXPECT_NEAR(p.x(), 0.09, 1e-9);  // the front edge: the law brakes the forward velocity
  EXPECT_NEAR(p.y(), 0.0, 1e-9);
  expectOneScale(bounded, free, ff, alpha, contacts_, x.r, 1e-9);  // one α, κ̇ included
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(bounded.has_preferred[i]);
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(bounded.preferred[i][k] - ref.wrench_C[i][k],
                  alpha * (free.preferred[i][k] - ref.wrench_C[i][k]), 1e-9);
    }
  }
  // Through the law object: the same output as evaluateLaw with the bound.
  const StationaryLqr lqr(kMass, kCom, soles(), LqrCost{}, {}, kGravity, bound_);
  FeedbackOutput via;
  lqr.evaluate(0.0, x, ref, contacts_, &via);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(via.momentum_rate[k], bounded.momentum_rate[k]);
}

TEST_F(LqrCopBound, RandomErrorsEndOnTheEdgeOrAreUntouchedBitForBit) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const MomentumReference ref = standing();
  int clipped = 0, untouched = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    MomentumState x = ref.state;
    x.r += Eigen::Vector3d(0.04 * u(rng), 0.04 * u(rng), 0.02 * u(rng));
    x.l = kMass * Eigen::Vector3d(0.4 * u(rng), 0.4 * u(rng), 0.2 * u(rng));
    x.kappa = Eigen::Vector3d(2.0 * u(rng), 2.0 * u(rng), 1.0 * u(rng));
    FeedbackOutput free, bounded, ff;
    evaluateLaw(kMass, kGravity, x, ref, contacts_, gains_, &free);
    const double alpha = evaluateLaw(kMass, kGravity, x, ref, contacts_, gains_, &bounded, bound_);
    evaluateLaw(kMass, kGravity, x, ref, contacts_, LawGains{}, &ff);
    const double n_free =
        rectangleNorm(impliedZmp(kMass, kGravity, x.r, 0.0, free.momentum_rate.head<3>()));
    const double n_ff =
        rectangleNorm(impliedZmp(kMass, kGravity, x.r, 0.0, ff.momentum_rate.head<3>()));
    ASSERT_LT(n_ff, 1.0);  // the plan's wrenches put the ZMP under the (measured) CoM
    if (n_free <= 1.0 - 1e-9) {
      EXPECT_EQ(alpha, 1.0) << trial;
      for (int k = 0; k < 6; ++k) EXPECT_EQ(bounded.momentum_rate[k], free.momentum_rate[k]);
      for (int i = 0; i < 2; ++i) {
        for (int k = 0; k < 6; ++k) EXPECT_EQ(bounded.preferred[i][k], free.preferred[i][k]);
      }
      ++untouched;
      continue;
    }
    if (n_free < 1.0 + 1e-9) continue;  // on the edge to rounding: either answer is right
    ++clipped;
    EXPECT_GE(alpha, 0.0);
    EXPECT_LT(alpha, 1.0);
    const double n =
        rectangleNorm(impliedZmp(kMass, kGravity, x.r, 0.0, bounded.momentum_rate.head<3>()));
    EXPECT_NEAR(n, 1.0, 1e-9) << trial;  // on the edge: the largest α inside
    SCOPED_TRACE(trial);
    expectOneScale(bounded, free, ff, alpha, contacts_, x.r, 1e-8);
  }
  EXPECT_GT(clipped, 100);
  EXPECT_GT(untouched, 100);
}

TEST_F(LqrCopBound, DegenerateInputsAreNotBounded) {
  const MomentumReference ref = standing();
  MomentumState x = ref.state;
  x.l = kMass * Eigen::Vector3d(0.8, 0.0, 0.0);
  FeedbackOutput free, bounded;
  evaluateLaw(kMass, kGravity, x, ref, contacts_, gains_, &free);
  // The plan's own ZMP outside the polygon (CoM measured beyond the toes): nothing to scale to.
  MomentumState far = x;
  far.r.x() = 0.2;
  EXPECT_EQ(evaluateLaw(kMass, kGravity, far, ref, contacts_, gains_, &bounded, bound_), 1.0);
  // No active contact, a non-finite CoM: α = 1 and a finite output.
  std::vector<ContactMeasurement> none = contacts_;
  for (auto& c : none) c.active = false;
  EXPECT_EQ(evaluateLaw(kMass, kGravity, x, ref, none, gains_, &bounded, bound_), 1.0);
  MomentumState nan = x;
  nan.r.x() = std::nan("");
  EXPECT_EQ(evaluateLaw(kMass, kGravity, nan, ref, contacts_, gains_, &bounded, bound_), 1.0);
  EXPECT_TRUE(bounded.momentum_rate.allFinite());
  // copFeedbackScale directly: f_z ≤ 0 with the feedback (a lift-off request) is not bounded.
  const Eigen::Vector3d ff = Eigen::Vector3d::Zero();  // l̇ = 0: the soles carry m g
  const Eigen::Vector3d up(-2000.0, 0.0, -kMass * 9.81 - 1.0);
  EXPECT_EQ(copFeedbackScale(kMass, kGravity, kCom, contacts_, kMargin, ff, up), 1.0);
  // A sideways push to exactly twice the edge's force: α = ½ when f_z does not change.
  const Eigen::Vector3d side(0.0, -2.0 * 0.14 * kMass * 9.81 / 0.8, 0.0);
  EXPECT_NEAR(copFeedbackScale(kMass, kGravity, kCom, contacts_, kMargin, ff, side), 0.5, 1e-12);
}

// With min_margin_m the LQR's polygon shrinks by captureMargin(), as the PD's: a capture point
// deep inside keeps the fixed margin bit for bit; one beyond the toes (0.8 m/s forward, ξ_x ≈ 0.23)
// leaves min_margin_m, so the bounded ZMP reaches x = 0.11 − 0.005 instead of 0.09.
TEST_F(LqrCopBound, CaptureMarginWidensTheBoundWhenTheCapturePointNeedsIt) {
  CopBound capture = bound_;
  capture.min_margin_m = 0.005;
  const MomentumReference ref = standing();
  MomentumState x = ref.state;
  x.l = kMass * Eigen::Vector3d(0.8, 0.0, 0.0);
  ASSERT_EQ(captureMargin(kMass, kGravity, x.r, x.l, contacts_, capture), 0.005);
  FeedbackOutput fixed, wide, ff;
  evaluateLaw(kMass, kGravity, x, ref, contacts_, gains_, &fixed, bound_);
  const double alpha = evaluateLaw(kMass, kGravity, x, ref, contacts_, gains_, &wide, capture);
  evaluateLaw(kMass, kGravity, x, ref, contacts_, LawGains{}, &ff);
  ASSERT_LT(alpha, 1.0);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, x.r, 0.0, fixed.momentum_rate.head<3>()).x(), 0.09, 1e-9);
  EXPECT_NEAR(impliedZmp(kMass, kGravity, x.r, 0.0, wide.momentum_rate.head<3>()).x(), 0.105, 1e-9);
  FeedbackOutput free;
  evaluateLaw(kMass, kGravity, x, ref, contacts_, gains_, &free);
  expectOneScale(wide, free, ff, alpha, contacts_, x.r, 1e-9);
  // A small forward velocity, the CoM 3 cm back: ξ well inside, the output is the fixed bound's.
  x.l = kMass * Eigen::Vector3d(0.05, 0.0, 0.0);
  x.r.x() = -0.03;
  ASSERT_EQ(captureMargin(kMass, kGravity, x.r, x.l, contacts_, capture), kMargin);
  evaluateLaw(kMass, kGravity, x, ref, contacts_, gains_, &fixed, bound_);
  evaluateLaw(kMass, kGravity, x, ref, contacts_, gains_, &wide, capture);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(fixed.momentum_rate[k], wide.momentum_rate[k]);
}

TEST(LqrCopBoundTimeVarying, InBoundIsBitForBitAndOutOfBoundEndsOnTheEdge) {
  const auto traj = fixtures::staticTrajectory(2.0);
  const TimeVaryingLqr free(traj, LqrCost{}), law(traj, LqrCost{}, {}, bounded());
  const auto contacts = measured();
  MomentumReference ref;
  const double t = 1.0;
  ref.state = traj.state(t);
  const auto rt = traj.rate(t);
  ref.rate << rt.l_dot, rt.kappa_dot;
  for (int i = 0; i < 2; ++i) ref.wrench_C[i] = traj.wrench(i, t);
  for (double v : {0.05, 0.8}) {
    MomentumState x = ref.state;
    x.l += kMass * Eigen::Vector3d(v, 0.5 * v, 0.0);
    FeedbackOutput a, b;
    free.evaluate(t, x, ref, contacts, &a);
    law.evaluate(t, x, ref, contacts, &b);
    const double n_free =
        rectangleNorm(impliedZmp(kMass, kGravity, x.r, 0.0, a.momentum_rate.head<3>()));
    const double n =
        rectangleNorm(impliedZmp(kMass, kGravity, x.r, 0.0, b.momentum_rate.head<3>()));
    if (v < 0.1) {
      ASSERT_LT(n_free, 1.0);
      for (int k = 0; k < 6; ++k) EXPECT_EQ(a.momentum_rate[k], b.momentum_rate[k]);
      for (int i = 0; i < 2; ++i) {
        for (int k = 0; k < 6; ++k) EXPECT_EQ(a.preferred[i][k], b.preferred[i][k]);
      }
    } else {
      ASSERT_GT(n_free, 1.0);
      EXPECT_NEAR(n, 1.0, 1e-9);
      const Vector6 by_hand = rateOf(b, contacts, x.r);
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(b.momentum_rate[k], by_hand[k], 1e-9);
    }
  }
}

}  // namespace
