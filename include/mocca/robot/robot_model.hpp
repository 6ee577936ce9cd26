#pragma once
// RobotModel: the immutable description of a robot's rigid-body model (MuJoCo's mjModel) plus
// what mocca adds to it: named frames (feet soles, point contacts, the base), the actuation map,
// limits and the nominal posture. Built once; every per-state buffer lives in RobotData.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mocca/robot/description.hpp"

namespace mocca::robot {

/// A frame rigidly attached to a body: origin p_BF and orientation R_BF in the body frame.
struct Frame {
  enum class Role { kFoot, kPointContact, kBase, kOther };
  std::string name;
  Role role = Role::kOther;
  int body = -1;                                           ///< MuJoCo body id
  Eigen::Vector3d p_BF = Eigen::Vector3d::Zero();          ///< origin in the body frame [m]
  Eigen::Matrix3d R_BF = Eigen::Matrix3d::Identity();      ///< orientation in the body frame
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();  ///< feet: sole half-extents [m]
  double friction = 0.0;                                   ///< contacts: friction coefficient [-]
};

/// Loads an MJCF or URDF file with MuJoCo, from the compiled-model cache when it holds this
/// content (model_cache.hpp). @throws InputError with MuJoCo's message.
std::shared_ptr<mjModel> loadMjModel(const std::filesystem::path& file);

class RobotModel {
 public:
  /// Builds the model from a description; checks every name against the model.
  /// @throws InputError naming the description file, the field and the bad value (and the names
  /// that exist), for unknown bodies, sites, joints or keyframes, or an unsupported model.
  explicit RobotModel(const RobotDescription& description);
  /// Builds the model from a description and a MuJoCo model of that robot compiled already (its
  /// bodies, joints and actuators those of the description's model, e.g. a copy of a simulated
  /// world that adds only geoms to it), which saves compiling the model file again.
  /// @throws InputError as above.
  RobotModel(const RobotDescription& description, std::shared_ptr<mjModel> model);
  /// Reads the description and builds the model.
  static RobotModel fromYaml(const std::filesystem::path& yaml_file);

  const RobotDescription& description() const { return desc_; }
  const mjModel* mj() const { return model_.get(); }

  int nq() const { return model_->nq; }
  int nv() const { return model_->nv; }
  /// Number of actuated degrees of freedom (one per motor on a joint).
  int na() const { return static_cast<int>(actuated_dofs_.size()); }
  /// Number of passive (unactuated) joint DoF, excluding the 6 of the floating base.
  int nPassiveJoints() const { return nv() - 6 - na(); }
  int nEqualityConstraints() const { return model_->neq; }

  /// Total mass [kg].
  double totalMass() const { return total_mass_; }
  /// Gravity in world [m/s²].
  Eigen::Vector3d gravity() const { return Eigen::Map<const Eigen::Vector3d>(model_->opt.gravity); }

  int baseBody() const { return base_body_; }
  /// Velocity index of the first base DoF (MuJoCo free joint: v[0:3] linear in world, v[3:6]
  /// angular in base frame).
  int baseDof() const { return base_dof_; }

  const std::vector<Frame>& frames() const { return frames_; }
  /// Index into frames() of a named frame; -1 if absent.
  int frameIndex(const std::string& name) const;
  /// Frame indices of the feet, in description order.
  const std::vector<int>& feet() const { return feet_; }
  const std::vector<int>& pointContacts() const { return point_contacts_; }
  /// Frame index of the base body's frame.
  int baseFrame() const { return base_frame_; }

  /// Actuated DoF: velocity index of each actuated joint, in actuator order.
  const std::vector<int>& actuatedDofs() const { return actuated_dofs_; }
  /// Name of the joint behind each actuated DoF.
  const std::vector<std::string>& actuatedJointNames() const { return actuated_names_; }
  /// MuJoCo actuator id of each actuated DoF and its gear (tau_joint = gear * ctrl).
  const std::vector<int>& actuatorIds() const { return actuator_ids_; }
  const Eigen::VectorXd& actuatorGears() const { return gears_; }
  /// Selection matrix S (na × nv): v_actuated = S v and generalized force = Sᵀ τ.
  const Eigen::MatrixXd& selection() const { return S_; }

  /// Joint-torque limits of the actuated DoF: |τ_i| ≤ torqueLimits()[i] [N·m or N].
  const Eigen::VectorXd& torqueLimits() const { return tau_max_; }
  /// Position limits of the actuated joints [rad or m] (±inf when unlimited).
  const Eigen::VectorXd& positionLower() const { return q_min_; }
  const Eigen::VectorXd& positionUpper() const { return q_max_; }
  /// Velocity limits of the actuated joints [rad/s or m/s] (inf when not given).
  const Eigen::VectorXd& velocityLimits() const { return v_max_; }
  /// qpos index of each actuated joint.
  const std::vector<int>& actuatedQposIndices() const { return actuated_qpos_; }

  /// The nominal configuration (nq): keyframe, then per-joint overrides.
  const Eigen::VectorXd& nominalConfiguration() const { return q_nominal_; }

  /// Names of all bodies, joints and sites (for listings and error messages).
  std::vector<std::string> bodyNames() const;
  std::vector<std::string> jointNames() const;
  std::vector<std::string> siteNames() const;

  /// q_out = q ⊕ v·dt (MuJoCo's mj_integratePos; quaternions stay normalised).
  /// @throws std::invalid_argument unless q has nq and v nv entries (so for difference: q0, q1)
  Eigen::VectorXd integrate(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double dt) const;
  /// v such that q1 = q0 ⊕ v·dt (MuJoCo's mj_differentiatePos).
  Eigen::VectorXd difference(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, double dt) const;

 private:
  int resolveFrame(const FrameRef& ref, const std::string& field, Eigen::Vector3d* p_BF,
                   Eigen::Matrix3d* R_BF) const;
  int requireId(int type, const std::string& name, const std::string& field,
                const std::vector<std::string>& existing) const;

  RobotDescription desc_;
  std::shared_ptr<mjModel> model_;
  double total_mass_ = 0.0;
  int base_body_ = -1;
  int base_dof_ = -1;
  std::vector<Frame> frames_;
  std::vector<int> feet_, point_contacts_;
  int base_frame_ = -1;
  std::vector<int> actuated_dofs_, actuated_qpos_, actuator_ids_;
  std::vector<std::string> actuated_names_;
  Eigen::VectorXd gears_, tau_max_, q_min_, q_max_, v_max_, q_nominal_;
  Eigen::MatrixXd S_;
};

}  // namespace mocca::robot
