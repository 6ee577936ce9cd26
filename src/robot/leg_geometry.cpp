#include "mocca/robot/leg_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "mocca/common/error.hpp"

namespace mocca::robot {

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

std::vector<LegGeometry> legGeometry(const RobotModel& model, const RobotData& data) {
  const mjModel* m = model.mj();
  const mjData* d = data.mj();
  const int base = model.baseBody();
  const Eigen::Matrix3d& R_WB = data.rotation(model.baseFrame());
  const Eigen::Matrix3d R_WY = Eigen::AngleAxisd(yawOf(R_WB), Eigen::Vector3d::UnitZ()).matrix();
  std::vector<LegGeometry> out;
  for (std::size_t i = 0; i < model.feet().size(); ++i) {
    const int f = model.feet()[i];
    const Frame& frame = model.frames()[f];
    LegGeometry leg;
    leg.foot = frame.name;
    leg.frame = f;
    // Walk up from the sole's body to the base, collecting the joints (bottom up).
    for (int b = frame.body; b > 0 && b != base; b = m->body_parentid[b]) {
      for (int j = m->body_jntadr[b] + m->body_jntnum[b] - 1; j >= m->body_jntadr[b]; --j) {
        if (m->jnt_type[j] != mjJNT_FREE) leg.joints.push_back(j);
      }
    }
    if (leg.joints.empty()) {
      throw InputError(model.description().file.string(), "feet[" + std::to_string(i) + "]",
                       "foot '" + frame.name + "' has no joint between it and the base body");
    }
    std::reverse(leg.joints.begin(), leg.joints.end());
    auto anchor = [&](int j) { return Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * j); };
    leg.p_hip_W = anchor(leg.joints.front());
    for (std::size_t k = 0; k + 1 < leg.joints.size(); ++k) {
      leg.length += (anchor(leg.joints[k + 1]) - anchor(leg.joints[k])).norm();
    }
    leg.length += (data.position(f) - anchor(leg.joints.back())).norm();
    leg.hip_offset_Y = R_WY.transpose() * (leg.p_hip_W - data.com());
    out.push_back(std::move(leg));
  }
  return out;
}

std::vector<LegGeometry> legGeometry(const RobotModel& model) {
  RobotData data(model);
  data.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()));
  return legGeometry(model, data);
}

}  // namespace mocca::robot
