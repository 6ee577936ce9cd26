#include "mocca/motion/step_adjustment.hpp"

#include <algorithm>
#include <cmath>

namespace mocca::motion {

Eigen::Vector3d capturePointShift(const Eigen::Vector3d& l_error, double mass, double com_height,
                                  double gravity) {
  if (!(mass > 0.0) || !(com_height > 0.0) || !(gravity > 0.0)) return Eigen::Vector3d::Zero();
  Eigen::Vector3d d = l_error / mass * std::sqrt(com_height / gravity);
  d.z() = 0.0;
  return d.allFinite() ? d : Eigen::Vector3d::Zero();
}

double hipShiftScale(const Eigen::Vector3d& p, const Eigen::Vector3d& shift,
                     const Eigen::Vector3d& hip, double max_distance) {
  const Eigen::Vector3d d = p - hip;
  const double c = d.squaredNorm() - max_distance * max_distance;
  if (c > 0.0) return 0.0;
  const double a = shift.squaredNorm();
  if (a <= 0.0) return 1.0;
  const double b = d.dot(shift);
  const double s = (-b + std::sqrt(std::max(0.0, b * b - a * c))) / a;
  return std::clamp(s, 0.0, 1.0);
}

double lateralShiftScale(const Eigen::Vector3d& p, const Eigen::Vector3d& shift,
                         const contact::ContactSurface& other, double min_distance) {
  const Eigen::Vector3d y = other.R_WC.col(1);
  const double y0 = y.dot(p - other.p_WC);
  const double side = y0 >= 0.0 ? 1.0 : -1.0;
  const double dy = side * y.dot(shift);  // > 0: away from `other`
  if (dy >= 0.0) return 1.0;
  if (std::abs(y0) <= min_distance) return 0.0;
  return std::clamp((std::abs(y0) - min_distance) / -dy, 0.0, 1.0);
}

bool levelPlan(const contact::ContactPlan& plan, const StepAdjustmentParams& params) {
  bool first = true;
  double z0 = 0.0;
  for (const auto& e : plan.effectors) {
    for (const auto& c : e.contacts) {
      const double nz = std::clamp(c.surface.R_WC(2, 2), -1.0, 1.0);
      if (std::acos(nz) > params.level_tolerance_rad) return false;
      if (first) z0 = c.surface.p_WC.z();
      first = false;
      if (std::abs(c.surface.p_WC.z() - z0) > params.level_tolerance_m) return false;
    }
  }
  return true;
}

bool adjustStep(const contact::ContactPlan& plan, int effector, int contact,
                const Eigen::Vector3d& shift, const Eigen::Vector3d& hip, double max_hip_distance,
                const StepAdjustmentParams& params, Eigen::Vector3d* p_WC) {
  if (effector < 0 || effector >= static_cast<int>(plan.effectors.size())) return false;
  const auto& contacts = plan.effectors[effector].contacts;
  if (contact < 0 || contact >= static_cast<int>(contacts.size())) return false;
  const contact::Contact& c = contacts[contact];
  Eigen::Vector3d d(shift.x(), shift.y(), 0.0);
  if (!d.allFinite()) return false;
  const double n = d.norm();
  if (n > params.max_shift_m) d *= params.max_shift_m / n;
  double s = hipShiftScale(c.surface.p_WC, d, hip, max_hip_distance);
  for (std::size_t e = 0; e < plan.effectors.size(); ++e) {
    if (static_cast<int>(e) == effector) continue;
    for (const auto& o : plan.effectors[e].contacts) {
      if (o.t_end <= c.t_start || o.t_start >= c.t_end) continue;
      const double min_distance =
          c.surface.half_extents.y() + o.surface.half_extents.y() + params.min_foot_gap_m;
      s = std::min(s, lateralShiftScale(c.surface.p_WC, d, o.surface, min_distance));
    }
  }
  d *= s;
  if (d.norm() < params.min_shift_m) return false;
  *p_WC = c.surface.p_WC + d;
  return true;
}

}  // namespace mocca::motion
