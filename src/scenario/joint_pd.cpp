#include "mocca/scenario/joint_pd.hpp"

#include <regex>

#include "mocca/common/check.hpp"
#include "mocca/common/error.hpp"

namespace mocca::scenario {

JointPdController::JointPdController(const robot::RobotModel& model, const JointPdSpec& spec,
                                     const std::string& file)
    : model_(model) {
  const int na = model.na();
  kp_.resize(na);
  kd_.resize(na);
  q_ref_.resize(na);
  const Eigen::VectorXd& q0 = model.nominalConfiguration();
  for (int i = 0; i < na; ++i) {
    const std::string& joint = model.actuatedJointNames()[i];
    bool found = false;
    for (const auto& rule : spec.gains) {
      if (std::regex_search(joint, std::regex(rule.pattern))) {
        kp_[i] = rule.kp;
        kd_[i] = rule.kd;
        found = true;
        break;
      }
    }
    if (!found) {
      throw InputError(file, "controller.gains", "no rule matches actuated joint '" + joint + "'");
    }
    q_ref_[i] = q0[model.actuatedQposIndices()[i]];
  }
  tau0_.setZero(na);
  if (spec.static_feedforward) {
    robot::RobotData data(model);
    data.update(q0, Eigen::VectorXd::Zero(model.nv()));
    Eigen::VectorXd g = data.nonlinearEffects();
    const double fz = -model.totalMass() * model.gravity().z() / model.feet().size();
    for (int f : model.feet()) {
      Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
      w.head<3>() = Eigen::Vector3d(0, 0, fz);  // world-aligned vertical support force
      g -= data.jacobian(f).transpose() * w;
    }
    tau0_ = model.selection() * g;
  }
}

Eigen::VectorXd JointPdController::operator()(const Eigen::VectorXd& q,
                                              const Eigen::VectorXd& v) const {
  checkSize("JointPdController", "q (nq)", q.size(), model_.nq());
  checkSize("JointPdController", "v (nv)", v.size(), model_.nv());
  Eigen::VectorXd tau(model_.na());
  for (int i = 0; i < model_.na(); ++i) {
    const double t = tau0_[i] + kp_[i] * (q_ref_[i] - q[model_.actuatedQposIndices()[i]]) -
                     kd_[i] * v[model_.actuatedDofs()[i]];
    const double limit = model_.torqueLimits()[i];
    tau[i] = std::isfinite(t) ? std::clamp(t, -limit, limit) : 0.0;
  }
  return tau;
}

}  // namespace mocca::scenario
