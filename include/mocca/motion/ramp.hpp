#pragma once
// Small smooth building blocks of the motion layer: the quintic smoothstep (a C² ramp from 0 to 1
// with zero first and second derivatives at both ends; mocca/common/smoothstep.hpp) and SO(3)'s
// exp and log. Header only, allocation-free, no exceptions.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "mocca/common/smoothstep.hpp"

namespace mocca::motion {

/// The quintic smoothstep and its value-and-derivatives type live in mocca/common/smoothstep.hpp
/// (the one home of the smoothsteps).
using mocca::Scalar3;
using mocca::smoothRamp;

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
