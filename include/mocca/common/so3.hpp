#pragma once
// SO(3)'s log and exp, the one home of both (the controller's pose errors, the motion layer's
// swing orientations and contact checks, the metrics' foot rotation). Header only,
// allocation-free, no exceptions.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mocca {

/// Rotation vector of R (log on SO(3)) [rad], angle in [0, π]: Eigen's angle-axis of R (through
/// its quaternion, angle 2·atan2(|v|, |w|), so the scale of the quaternion does not matter).
inline Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// Rotation matrix of the rotation vector phi (exp on SO(3)).
inline Eigen::Matrix3d expSO3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

}  // namespace mocca
