#pragma once
// A stand-in controller for the simulator's tests: holds the nominal posture on flat ground.

#include <algorithm>

#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"

namespace mocca::test {

// A stiff joint PD about the nominal posture plus the constant torques that hold the nominal
// posture with the weight spread evenly over the feet: enough to stand still for these tests.
class StandController {
 public:
  explicit StandController(const robot::RobotModel& model) : model_(model), data_(model) {
    const Eigen::VectorXd& q0 = model.nominalConfiguration();
    data_.update(q0, Eigen::VectorXd::Zero(model.nv()));
    Eigen::VectorXd g = data_.nonlinearEffects();
    const double fz = model.totalMass() * -model.gravity().z() / model.feet().size();
    for (int f : model.feet()) {
      Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
      w.head<3>() = data_.rotation(f) * Eigen::Vector3d(0, 0, fz);
      g -= data_.jacobian(f).transpose() * w;
    }
    tau0_ = model.selection() * g;
    q_ref_.resize(model.na());
    for (int i = 0; i < model.na(); ++i) q_ref_[i] = q0[model.actuatedQposIndices()[i]];
  }
  Eigen::VectorXd operator()(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
    Eigen::VectorXd tau(model_.na());
    for (int i = 0; i < model_.na(); ++i) {
      const double kp = model_.torqueLimits()[i] >= 100 ? 1500.0 : 100.0;
      const double kd = model_.torqueLimits()[i] >= 100 ? 60.0 : 4.0;
      tau[i] = tau0_[i] + kp * (q_ref_[i] - q[model_.actuatedQposIndices()[i]]) -
               kd * v[model_.actuatedDofs()[i]];
      tau[i] = std::clamp(tau[i], -model_.torqueLimits()[i], model_.torqueLimits()[i]);
    }
    return tau;
  }

 private:
  const robot::RobotModel& model_;
  robot::RobotData data_;
  Eigen::VectorXd tau0_, q_ref_;
};

}  // namespace mocca::test
