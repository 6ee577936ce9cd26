// motion::SupportEstimator against closed forms: the whole humanoid carried as one rigid body (its
// joints still) by a known rigid motion, as a board carries the robot standing on it without
// slipping. The estimate integrates the soles' twists; the motion's displacement, twist and
// acceleration are known exactly.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

#include "generator_fixture.hpp"
#include "mocca/motion/support_estimator.hpp"

namespace mocca::motion {
namespace {

using Eigen::Vector3d;

// The rigid motion x ↦ c + u t + exp([ω]× t)(x − c) applied to the nominal standing robot: the
// base's pose and velocity at time t (MuJoCo's free joint: world linear velocity, body angular
// velocity), the joints at rest.
struct RigidCarry {
  Vector3d c, u, w;
  Eigen::VectorXd q0;
  Eigen::Matrix3d rotation(double t) const {
    const double a = w.norm() * t;
    return a > 0 ? Eigen::AngleAxisd(a, w.normalized()).toRotationMatrix()
                 : Eigen::Matrix3d::Identity();
  }
  Vector3d map(double t, const Vector3d& x) const { return c + u * t + rotation(t) * (x - c); }
  void state(double t, Eigen::VectorXd* q, Eigen::VectorXd* v) const {
    *q = q0;
    v->setZero(q0.size() - 1);
    const Vector3d p0 = q0.head<3>();
    const Eigen::Quaterniond r0(q0[3], q0[4], q0[5], q0[6]);
    const Vector3d p = map(t, p0);
    const Eigen::Quaterniond r(rotation(t) * r0.toRotationMatrix());
    q->head<3>() = p;
    (*q)[3] = r.w();
    (*q)[4] = r.x();
    (*q)[5] = r.y();
    (*q)[6] = r.z();
    v->head<3>() = u + w.cross(p - c - u * t);
    v->segment<3>(3) = r.toRotationMatrix().transpose() * w;
  }
};

// The humanoid standing still with 300 N on each sole, an estimator of both soles at 1 kHz, both
// contacts planned on, and the estimates (m, st, slots, dt, est, refs, support, q0).
class SupportEstimatorOnTheHumanoid : public ::testing::Test {
 protected:
  SupportEstimatorOnTheHumanoid() { refs.contacts.resize(2); }
  const robot::RobotModel& m = fixture::humanoid();
  fixture::StandingState st{300.0};
  const ContactSlots slots = ContactSlots::of(m, fixture::footFrames({0, 1}));
  const double dt = 0.001;
  motion::SupportEstimator est{slots, dt};
  References refs;
  std::vector<SupportMotion> support = std::vector<SupportMotion>(2);
  const Eigen::VectorXd q0 = m.nominalConfiguration();
};

TEST_F(SupportEstimatorOnTheHumanoid, IntegratesARigidCarryOfTheSolesToItsClosedForm) {
  // A board tilting at 0.2 rad/s about an axis through a point below the feet while it slides.
  const RigidCarry carry{Vector3d(0.1, 0.0, -0.05), Vector3d(0.2, -0.1, 0.0),
                         Vector3d(0.05, 0.2, 0.0), m.nominalConfiguration()};
  std::vector<Vector3d> p0;
  p0.reserve(2);
  for (int s = 0; s < 2; ++s) p0.push_back(st.data.position(slots.frame[s]));
  Eigen::VectorXd q, v;
  double err_p = 0.0, err_R = 0.0, err_V = 0.0;
  const int steps = 1000;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    carry.state(t, &q, &v);
    st.sensors.time = t;
    st.sensors.q = q;
    st.sensors.v = v;
    st.data.update(q, v);
    est.update(st.sensors, st.data, refs, support);
    for (int s = 0; s < 2; ++s) {
      err_p = std::max(err_p, (support[s].X * p0[s] - carry.map(t, p0[s])).norm());
      err_R = std::max(
          err_R, Eigen::AngleAxisd(support[s].X.linear() * carry.rotation(t).transpose()).angle());
      // The surface point's twist under the sole: the rigid motion's at the sole.
      const Vector3d x = st.data.position(slots.frame[s]);
      Vector6 V_true;
      V_true << carry.u + carry.w.cross(x - carry.c - carry.u * t), carry.w;
      err_V = std::max(err_V, (support[s].V - V_true).norm());
    }
  }
  // The board carried the soles 0.22 m and turned them 0.21 rad; the integral is exact for the
  // rotation (a constant ω) and first order in dt for the translation.
  EXPECT_GT((support[0].X * p0[0] - p0[0]).norm(), 0.2);
  EXPECT_LT(err_p, 2e-4);
  EXPECT_LT(err_R, 1e-9);
  EXPECT_LT(err_V, 1e-9);
}

TEST_F(SupportEstimatorOnTheHumanoid, AccelerationIsTheFilteredDifferenceOfTheTwist) {
  // A board accelerating uniformly along x: after the filter's transient the estimate's
  // acceleration is the board's, exactly (the difference of a linear velocity is constant).
  const Vector3d a(0.8, -0.3, 0.0);
  double at_20ms = 0.0;
  for (int k = 0; k <= 500; ++k) {
    const double t = k * dt;
    st.sensors.q = q0;
    st.sensors.q.head<3>() += 0.5 * a * t * t;
    st.sensors.v.setZero();
    st.sensors.v.head<3>() = a * t;
    st.data.update(st.sensors.q, st.sensors.v);
    est.update(st.sensors, st.data, refs, support);
    if (k == 20) at_20ms = support[0].A.head<3>().norm();
  }
  // The filter lags (two 16 ms stages at 10 Hz): at 20 ms it has not reached the step yet.
  EXPECT_LT(at_20ms, 0.7 * a.norm());
  for (int s = 0; s < 2; ++s) {
    EXPECT_LT((support[s].A.head<3>() - a).norm(), 1e-6 * a.norm());
    EXPECT_LT(support[s].A.tail<3>().norm(), 1e-9);
  }
}

TEST_F(SupportEstimatorOnTheHumanoid, AnUnloadedSoleHoldsItsEstimate) {
  // A sole that is released (or reports no contact) is no witness of the surface: its estimate
  // holds while the robot moves, with zero twist and acceleration; the loaded one follows.
  const Vector3d u(0.1, 0.0, 0.0);
  for (int k = 0; k <= 200; ++k) {
    const double t = k * dt;
    if (k == 100) {
      refs.contacts[1].active = false;              // slot 1 planned off
      st.sensors.feet[slots.foot[0]].contacts = 0;  // and slot 0's sensor reads no contact
      st.sensors.feet[slots.foot[0]].wrench_S.setZero();
    }
    st.sensors.q = q0;
    st.sensors.q.head<3>() += u * t;
    st.sensors.v.setZero();
    st.sensors.v.head<3>() = u;
    st.data.update(st.sensors.q, st.sensors.v);
    est.update(st.sensors, st.data, refs, support);
  }
  for (int s = 0; s < 2; ++s) {
    // Held at the displacement of tick 99 (0.099 s · 0.1 m/s).
    EXPECT_NEAR(support[s].X.translation().x(), 0.0099, 1e-9);
    EXPECT_TRUE(support[s].V.isZero());
    EXPECT_TRUE(support[s].A.isZero());
  }
}

}  // namespace
}  // namespace mocca::motion
