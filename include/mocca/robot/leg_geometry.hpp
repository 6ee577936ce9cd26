#pragma once
// Leg geometry for planners, read generically from a RobotModel (no robot-specific code): for each
// foot, the chain of joints from the base down to the sole, the hip point (the anchor of the
// chain's first joint below the base), its offset from the CoM in the base's yaw frame, and the leg
// length at full extension.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"

namespace mocca::robot {

struct LegGeometry {
  std::string foot;         ///< the foot's name (description)
  int frame = -1;           ///< frame index of the sole
  std::vector<int> joints;  ///< MuJoCo joint ids of the chain, from the hip down to the foot
  Eigen::Vector3d p_hip_W = Eigen::Vector3d::Zero();  ///< hip point (first joint's anchor) in W [m]
  /// Hip point minus the CoM, in the base's yaw frame (W rotated by the base's yaw about z) [m].
  Eigen::Vector3d hip_offset_Y = Eigen::Vector3d::Zero();
  /// Length at full extension [m]: the sum of the distances between successive joint anchors from
  /// the hip down to the last joint, plus the distance from it to the sole origin. For hinge chains
  /// every term is constant (both anchors are fixed in one body), so the length does not depend on
  /// the posture; it is the largest hip-to-sole distance the chain can reach.
  double length = 0.0;
};

/// Yaw of a rotation [rad]: the heading of its x axis projected on the horizontal plane.
double yawOf(const Eigen::Matrix3d& R_WB);

/// The legs of every foot at the state last passed to data.update().
/// @throws mocca::InputError (naming the description file and the foot) if a foot has no joint
/// between it and the base.
std::vector<LegGeometry> legGeometry(const RobotModel& model, const RobotData& data);

/// The same at the nominal posture (nominalConfiguration(), zero velocity).
std::vector<LegGeometry> legGeometry(const RobotModel& model);

}  // namespace mocca::robot
