#pragma once
// What every whole-body task reads at one tick: the robot's state and model quantities, the
// contacts the controller manages, and the references. Decision vector x = [v̇ (nv); λ], with λ
// fixed-size: 6 per declared contact (a sole wrench [f; τ] at the sole frame, in the sole frame),
// active or not (DESIGN.md).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "mocca/robot/robot_data.hpp"

namespace mocca::wbc {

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
};

struct References {
  Vector6 momentum_rate = Vector6::Zero();               ///< desired ḣ_G = [l̇; κ̇] [N, N·m]
  Eigen::Matrix3d R_base = Eigen::Matrix3d::Identity();  ///< base orientation reference
  Eigen::Vector3d w_base = Eigen::Vector3d::Zero();      ///< its angular velocity [rad/s]
  Eigen::VectorXd q_posture;               ///< actuated-joint posture reference (na) [rad]
  std::vector<ContactReference> contacts;  ///< one per declared contact
};

/// One declared contact and the controller's memory of it.
struct ContactState {
  int frame = -1;  ///< robot frame (a foot)
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();
  double friction = 0.8;
  bool was_active = false;
  Eigen::Vector3d p_land = Eigen::Vector3d::Zero();  ///< sole pose when the contact was made
  Eigen::Matrix3d R_land = Eigen::Matrix3d::Identity();
};

struct Context {
  const robot::RobotModel* model = nullptr;
  const robot::RobotData* data = nullptr;
  const References* refs = nullptr;
  const std::vector<ContactState>* contacts = nullptr;
  /// Jλ (nv × 6·nc): the generalized force of λ, J_cᵀ diag(R_WS, R_WS) per contact.
  const Eigen::MatrixXd* J_lambda = nullptr;
  std::vector<int> unactuated;  ///< DoF without a motor (base first, then passive joints)
  double dt = 0.001;            ///< control period [s]
  int nv = 0;
  int nlambda = 0;
};

/// log(R) as a rotation vector [rad].
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R);

}  // namespace mocca::wbc
