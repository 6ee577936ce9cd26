// MomentumPd through the new interface gives the old desiredRate() outputs bit for bit.

#include <gtest/gtest.h>

#include <random>

#include "mocca/feedback/momentum_feedback.hpp"

namespace {

using namespace mocca::feedback;

// The formula of the former MomentumPd::desiredRate(t, x, ref), verbatim.
Vector6 oldDesiredRate(double mass, const Eigen::Vector3d& kp, const Eigen::Vector3d& kd,
                       const Eigen::Vector3d& kk, const MomentumState& x,
                       const MomentumState& ref_state, const Vector6& ref_rate) {
  Vector6 out = ref_rate;
  out.head<3>() += mass * kp.cwiseProduct(ref_state.r - x.r) + kd.cwiseProduct(ref_state.l - x.l);
  out.tail<3>() += kk.cwiseProduct(ref_state.kappa - x.kappa);
  return out;
}

TEST(MomentumPd, NewInterfaceGivesTheOldOutputsBitForBit) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  auto v3 = [&] { return Eigen::Vector3d(n(rng), n(rng), n(rng)); };
  for (int trial = 0; trial < 200; ++trial) {
    const double mass = 50.0 + 40.0 * std::abs(n(rng));
    const Eigen::Vector3d kp = 30.0 * v3().cwiseAbs(), kd = 10.0 * v3().cwiseAbs(),
                          kk = 5.0 * v3().cwiseAbs();
    const MomentumPd pd(mass, kp, kd, kk);
    MomentumState x;
    x.r = v3();
    x.l = 20.0 * v3();
    x.kappa = 3.0 * v3();
    MomentumReference ref;
    ref.state.r = v3();
    ref.state.l = 20.0 * v3();
    ref.state.kappa = 3.0 * v3();
    for (int i = 0; i < 6; ++i) ref.rate[i] = 100.0 * n(rng);
    ContactMeasurement c;
    c.active = true;
    const ContactMeasurement contacts[] = {c, c};
    FeedbackOutput out;
    out.has_preferred.fill(true);
    pd.evaluate(0.1 * trial, x, ref, contacts, &out);
    const Vector6 old = oldDesiredRate(mass, kp, kd, kk, x, ref.state, ref.rate);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(out.momentum_rate[i], old[i]);
    for (bool h : out.has_preferred) EXPECT_FALSE(h);
  }
}

}  // namespace
