#pragma once
// RobotData: the per-state workspace of a RobotModel (an mjData and every buffer), allocated at
// construction. update(q, v) computes, without heap allocation, everything a whole-body
// controller needs at one state. Conventions (DESIGN.md): spatial vectors are linear first;
// Jacobians are 6×nv, world-aligned at the frame origin; h = qfrc_bias − qfrc_passive.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "mocca/robot/robot_model.hpp"

namespace mocca::robot {

class RobotData {
 public:
  using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;

  explicit RobotData(const RobotModel& model);
  RobotData(const RobotData&) = delete;
  RobotData& operator=(const RobotData&) = delete;

  /// Computes kinematics, M, h, every frame's placement, Jacobian and drift, the CoM, its
  /// Jacobian, the centroidal momentum, A_G and Ȧ_G v at (q, v). No heap allocation.
  /// @throws std::invalid_argument unless q has nq and v nv entries (in every build type)
  void update(const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  const RobotModel& model() const { return *model_; }
  /// The underlying MuJoCo data (kinematics and velocities of the last update()).
  const mjData* mj() const { return data_.get(); }

  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }

  /// Joint-space inertia matrix M(q) (nv × nv) [kg, kg·m, kg·m²].
  const Eigen::MatrixXd& massMatrix() const { return M_; }
  /// h(q, v) = qfrc_bias − qfrc_passive: Coriolis, centrifugal, gravity, minus joint damping and
  /// springs (nv) [N or N·m].
  const Eigen::VectorXd& nonlinearEffects() const { return h_; }

  /// Frame placement in world: origin p_WF [m] and rotation R_WF.
  const Eigen::Vector3d& position(int frame) const { return frames_[frame].p_WF; }
  const Eigen::Matrix3d& rotation(int frame) const { return frames_[frame].R_WF; }
  /// Frame Jacobian J_WF (6 × nv), rows [linear; angular], world-aligned at the frame origin:
  /// [v_WF; w_WF] = J_WF v.
  const Matrix6X& jacobian(int frame) const { return frames_[frame].J; }
  /// Frame twist [v_WF; w_WF] = J_WF v [m/s, rad/s].
  const Vector6& twist(int frame) const { return frames_[frame].twist; }
  /// Classical acceleration drift J̇_WF v: the frame origin's linear and angular acceleration
  /// when v̇ = 0 [m/s², rad/s²]. The frame's acceleration is J_WF v̇ + J̇_WF v.
  const Vector6& drift(int frame) const { return frames_[frame].drift; }

  /// Centre of mass p_WG [m], its Jacobian (3 × nv) and velocity [m/s].
  const Eigen::Vector3d& com() const { return com_; }
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& comJacobian() const { return J_com_; }
  Eigen::Vector3d comVelocity() const { return h_G_.head<3>() / model_->totalMass(); }

  /// Centroidal momentum h_G = [l; κ] about the CoM in world axes [N·s, N·m·s].
  const Vector6& centroidalMomentum() const { return h_G_; }
  /// Centroidal momentum matrix A_G (6 × nv): h_G = A_G v.
  const Matrix6X& centroidalMomentumMatrix() const { return A_G_; }
  /// Ȧ_G v: the rate of centroidal momentum when v̇ = 0 [N, N·m]; ḣ_G = A_G v̇ + Ȧ_G v.
  const Vector6& centroidalDrift() const { return A_G_dot_v_; }

 private:
  struct FrameData {
    Eigen::Vector3d p_WF;
    Eigen::Matrix3d R_WF;
    Matrix6X J;
    Vector6 twist;
    Vector6 drift;
  };

  void computeFrames();
  void computeCentroidal();

  const RobotModel* model_;
  std::unique_ptr<mjData, void (*)(mjData*)> data_;
  Eigen::VectorXd q_, v_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd h_;
  std::vector<FrameData> frames_;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp_, jacr_;
  Eigen::Vector3d com_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_com_;
  Vector6 h_G_;
  Matrix6X A_G_;
  Vector6 A_G_dot_v_;
  // Composite (subtree) quantities about the CoM, per body.
  Eigen::VectorXd sub_mass_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> sub_first_;  // Σ m_k (c_k − G)
  std::vector<Eigen::Matrix3d> sub_inertia_;            // Σ I_k + m_k [d_k]ₓᵀ[d_k]ₓ
  Eigen::Matrix<double, 6, Eigen::Dynamic> cacc_;       // body accelerations at v̇ = 0 (com-based)
};

}  // namespace mocca::robot
