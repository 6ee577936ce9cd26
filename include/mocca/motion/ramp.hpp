#pragma once
// Small smooth building blocks of the motion layer: the quintic smoothstep (a C² ramp from 0 to 1
// with zero first and second derivatives at both ends) and SO(3)'s exp and log. Header only,
// allocation-free, no exceptions.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace mocca::motion {

/// Value and first two derivatives of a scalar function of time.
struct Scalar3 {
  double x = 0.0;    ///< value
  double dx = 0.0;   ///< d/dt [1/s]
  double ddx = 0.0;  ///< d²/dt² [1/s²]
};

/// The quintic smoothstep S(u) = 10u³ − 15u⁴ + 6u⁵ of u = (t − t_a)/(t_b − t_a), clamped to [0, 1]
/// outside [t_a, t_b], with its time derivatives. S', S'' vanish at both ends, so the ramp is C².
/// t_b ≤ t_a gives a step at t_a (value 0 before, 1 from t_a on).
inline Scalar3 smoothRamp(double t, double t_a, double t_b) {
  Scalar3 r;
  if (!(t_b > t_a)) {
    r.x = t >= t_a ? 1.0 : 0.0;
    return r;
  }
  if (t <= t_a) return r;
  if (t >= t_b) {
    r.x = 1.0;
    return r;
  }
  const double T = t_b - t_a;
  const double u = (t - t_a) / T;
  const double u2 = u * u;
  r.x = u2 * u * (10.0 + u * (-15.0 + 6.0 * u));
  r.dx = 30.0 * u2 * (1.0 - u) * (1.0 - u) / T;
  r.ddx = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (T * T);
  return r;
}

/// Rotation vector of R (log on SO(3)) [rad], angle in [0, π].
inline Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  double angle = aa.angle();
  Eigen::Vector3d axis = aa.axis();
  if (angle > M_PI) {
    angle = 2.0 * M_PI - angle;
    axis = -axis;
  }
  return angle * axis;
}

/// Rotation matrix of the rotation vector phi (exp on SO(3)).
inline Eigen::Matrix3d expSO3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

}  // namespace mocca::motion
