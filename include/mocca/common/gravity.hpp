#pragma once
// The one gravity constant: standard gravity as MuJoCo's default `opt.gravity` has it, for the
// places that need a number before (or without) a model: the planner's default, the controller's
// force thresholds, the QP test fixtures. A robot's own value is RobotModel::gravity().

#include <Eigen/Core>

namespace mocca {

/// |g| [m/s²].
inline constexpr double kStandardGravity = 9.81;

/// g in world axes, z up [m/s²].
inline const Eigen::Vector3d kGravity_W{0.0, 0.0, -kStandardGravity};

}  // namespace mocca
