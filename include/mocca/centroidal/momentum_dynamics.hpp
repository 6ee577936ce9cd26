#pragma once
// The momentum dynamics of the paper's Eq. 1, in the world frame W:
//   m r' = l,   l' = m g + sum_i f_i,   kappa' = sum_i tau_i + sum_i (p_i - r) x f_i,
// with r the CoM [m], l the linear momentum [N·s], kappa the angular momentum about the CoM
// [N·m·s], and each contact wrench (f_i [N], tau_i [N·m]) applied at the point p_i [m].

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

#include "mocca/common/gravity.hpp"

namespace mocca::centroidal {

/// Standard gravity in W [m/s^2] (mocca/common/gravity.hpp's).
using mocca::kGravity_W;

/// The state x = (r, l, kappa) of Eq. 1.
struct MomentumState {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();  ///< CoM position in W [m]
  Eigen::Vector3d l = Eigen::Vector3d::Zero();  ///< linear momentum in W [N·s]
  Eigen::Vector3d kappa =
      Eigen::Vector3d::Zero();  ///< angular momentum about the CoM, W axes [N·m·s]
};

/// The time derivative of a MomentumState.
struct MomentumRate {
  Eigen::Vector3d r_dot = Eigen::Vector3d::Zero();      ///< [m/s]
  Eigen::Vector3d l_dot = Eigen::Vector3d::Zero();      ///< [N]
  Eigen::Vector3d kappa_dot = Eigen::Vector3d::Zero();  ///< [N·m]
};

/// A contact wrench in world axes, applied at a point.
struct WorldWrench {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();    ///< application point in W [m]
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();    ///< force, W axes [N]
  Eigen::Vector3d tau_W = Eigen::Vector3d::Zero();  ///< torque at p_W, W axes [N·m]
};

/// Eq. 1: the rate of the momentum state under the given wrenches.
/// @param mass total mass m [kg], > 0
/// @param gravity_W gravity acceleration g in W [m/s^2]
/// Adds one wrench's share of Eq. 1 to `rate`: f to l̇, τ + (p − r) × f to κ̇ (r = x.r).
/// Allocation-free, for callers that visit their wrenches one at a time.
void addWrench(const MomentumState& x, const WorldWrench& w, MomentumRate* rate);

MomentumRate momentumRate(double mass, const MomentumState& x,
                          std::span<const WorldWrench> wrenches,
                          const Eigen::Vector3d& gravity_W = kGravity_W);

}  // namespace mocca::centroidal
