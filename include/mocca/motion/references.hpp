#pragma once
// What the whole-body controller tracks at one tick: the motion layer's output (docs/motion.md),
// the whole-body controller's input (docs/controller.md). Per declared contact of the controller
// (its description's `contacts` order): whether it is active, the bound on its normal force, the
// motion of the surface it stands on, the swing references when it is not, a preferred wrench;
// and the desired momentum rate, the base orientation and the posture. Plain data, sized once.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace mocca::motion {

using Vector6 = Eigen::Matrix<double, 6, 1>;

/// The references of one declared contact.
struct ContactReference {
  bool active = true;             ///< in contact (its wrench may be non-zero)
  double max_normal_force = 1e9;  ///< upper bound on f_z [N]: ramped to 0 before lift-off
  /// Motion of the supporting surface since the contact was made: the target pose is
  /// X_surface · (pose at landing); twist and acceleration of the surface point under the foot,
  /// world-aligned [linear; angular] [m/s, rad/s; m/s², rad/s²]. Identity and zero: static ground.
  Eigen::Isometry3d X_surface = Eigen::Isometry3d::Identity();
  Vector6 V_surface = Vector6::Zero();
  Vector6 A_surface = Vector6::Zero();
  /// Swing references when inactive: pose, twist and acceleration of the sole frame (world).
  Eigen::Vector3d p_swing = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_swing = Eigen::Matrix3d::Identity();
  Vector6 V_swing = Vector6::Zero();
  Vector6 A_swing = Vector6::Zero();
  bool has_swing = false;
  /// Preferred wrench for the force regularisation (sole frame); used when `has_preferred`.
  Vector6 preferred = Vector6::Zero();
  bool has_preferred = false;
  /// Friction coefficient the controller's wrench cone uses for this contact; 0: the sole's own
  /// (the robot description's). A plan follower gives the planned surface's, with a margin.
  double friction = 0.0;
  /// How far inside the sole's edges the controller keeps the centre of pressure [m] (0: up to
  /// the edges).
  double cop_margin = 0.0;
};

struct References {
  Vector6 momentum_rate = Vector6::Zero();               ///< desired ḣ_G = [l̇; κ̇] [N, N·m]
  Eigen::Matrix3d R_base = Eigen::Matrix3d::Identity();  ///< base orientation reference
  Eigen::Vector3d w_base = Eigen::Vector3d::Zero();      ///< its angular velocity [rad/s]
  Eigen::VectorXd q_posture;               ///< actuated-joint posture reference (na) [rad]
  std::vector<ContactReference> contacts;  ///< one per declared contact
};

}  // namespace mocca::motion
