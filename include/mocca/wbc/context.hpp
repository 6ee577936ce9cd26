#pragma once
// What every whole-body task reads at one tick: the robot's state and model quantities, the
// contacts the controller manages, and the references. Decision vector x = [v̇ (nv); λ], with λ
// fixed-size: 6 per declared contact (a sole wrench [f; τ] at the sole frame, in the sole frame),
// active or not (DESIGN.md).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "mocca/motion/references.hpp"
#include "mocca/robot/robot_data.hpp"

namespace mocca::wbc {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// The references the controller tracks are the motion layer's output type (the motion module sits
// below wbc in the data flow: DESIGN.md).
using ContactReference = motion::ContactReference;
using References = motion::References;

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

}  // namespace mocca::wbc
