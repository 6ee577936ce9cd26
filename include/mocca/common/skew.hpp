#pragma once
// The cross-product matrix: skew(a) b = a × b.

#include <Eigen/Core>

namespace mocca {

/// [a]×, the 3 × 3 skew-symmetric matrix with skew(a) · b = a × b.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

}  // namespace mocca
