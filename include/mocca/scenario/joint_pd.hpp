#pragma once
// JointPdController: the stand-in controller of the early demo. τ = τ₀ + Kp (q_ref − q) − Kd v on
// the actuated joints, clamped to the torque limits, with τ₀ the torques that hold the nominal
// posture statically with the weight spread evenly over the feet (τ₀ = S (g − Σ J_fᵀ w_f)).
// Adding the free-floating robot's full bias torques instead pushes a standing robot over.

#include <Eigen/Core>

#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/scenario.hpp"

namespace mocca::scenario {

class JointPdController {
 public:
  /// @throws InputError (field controller.gains) if an actuated joint matches no rule.
  JointPdController(const robot::RobotModel& model, const JointPdSpec& spec,
                    const std::string& file = "");
  /// Joint torques (na, actuator order) [N·m]; finite and within the limits.
  /// @throws std::invalid_argument unless q has nq and v nv entries
  Eigen::VectorXd operator()(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  const Eigen::VectorXd& feedforward() const { return tau0_; }

 private:
  const robot::RobotModel& model_;
  Eigen::VectorXd kp_, kd_, q_ref_, tau0_;
};

}  // namespace mocca::scenario
