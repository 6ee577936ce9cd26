#include "mocca/centroidal/robot_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "mocca/centroidal/planner.hpp"
#include "mocca/common/error.hpp"
#include "mocca/robot/leg_geometry.hpp"

namespace mocca::centroidal {

namespace {
constexpr double kTimeEps = 1e-9;  // [s]

std::string effectorField(const contact::ContactPlan& plan, std::size_t e) {
  return "effectors[" + std::to_string(e) + "] (" + plan.effectors[e].name + ")";
}

std::string vec(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.4g", i ? ", " : "", v(i));
    s += buf;
  }
  return s + "]";
}

std::string names(const robot::RobotModel& model, const std::vector<int>& frames) {
  std::string s;
  for (int f : frames) s += (s.empty() ? "" : ", ") + model.frames()[f].name;
  return s.empty() ? "none" : s;
}
}  // namespace

void checkEffectorsMatchRobot(const contact::ContactPlan& plan, const robot::RobotModel& model) {
  const std::string file = plan.file.string();
  const std::string robot = model.description().file.filename().string();
  for (std::size_t e = 0; e < plan.effectors.size(); ++e) {
    const contact::EndEffector& eff = plan.effectors[e];
    const int f = model.frameIndex(eff.name);
    const auto role = f >= 0 ? model.frames()[f].role : robot::Frame::Role::kOther;
    if (role != robot::Frame::Role::kFoot && role != robot::Frame::Role::kPointContact) {
      throw InputError(file, effectorField(plan, e) + ".name",
                       "'" + eff.name + "' is not a foot or point contact of the robot " + robot +
                           " (feet: " + names(model, model.feet()) +
                           "; point contacts: " + names(model, model.pointContacts()) + ")");
    }
    const bool foot = role == robot::Frame::Role::kFoot;
    for (std::size_t c = 0; c < eff.contacts.size(); ++c) {
      const contact::ContactSurface& s = eff.contacts[c].surface;
      const std::string cf = effectorField(plan, e) + ".contacts[" + std::to_string(c) + "]";
      if (foot && s.type != contact::ContactType::kSurface) {
        throw InputError(file, cf + ".type",
                         "'" + eff.name + "' is a foot of " + robot + ": must be a surface");
      }
      if (!foot && s.type != contact::ContactType::kPoint) {
        throw InputError(file, cf + ".type",
                         "'" + eff.name + "' is a point contact of " + robot + ": must be a point");
      }
      const Eigen::Vector2d he = model.frames()[f].half_extents;
      if (foot && (s.half_extents - he).cwiseAbs().maxCoeff() > 1e-9) {
        throw InputError(file, cf + ".half_extents_m",
                         vec(s.half_extents) + " differs from the sole of '" + eff.name + "' in " +
                             robot + ", " + vec(he));
      }
    }
  }
  for (int f : model.feet()) {
    bool found = false;
    for (const auto& eff : plan.effectors) found = found || eff.name == model.frames()[f].name;
    if (!found) {
      throw InputError(file, "effectors",
                       "no effector for the foot '" + model.frames()[f].name + "' of " + robot);
    }
  }
}

std::vector<LegLimits> legLimits(const robot::RobotModel& model) {
  std::vector<LegLimits> out;
  for (const robot::LegGeometry& g : robot::legGeometry(model)) {
    out.push_back({g.foot, g.hip_offset_Y, g.length});
  }
  return out;
}

RobotPlan planForRobot(const contact::ContactPlan& plan, const robot::RobotModel& model,
                       const robot::RobotData* measured, const RobotPlanOptions& options) {
  checkEffectorsMatchRobot(plan, model);
  std::unique_ptr<robot::RobotData> nominal;
  if (measured == nullptr) {
    nominal = std::make_unique<robot::RobotData>(model);
    nominal->update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()));
    measured = nominal.get();
  }
  RobotPlan out;
  out.plan = plan;
  contact::ContactPlan& p = out.plan;
  // Pairs (plan contact, measured sole) of the feet at t = 0.
  struct Pair {
    std::size_t e, c;
    int frame;
  };
  std::vector<Pair> pairs;
  for (std::size_t e = 0; e < p.effectors.size(); ++e) {
    const int f = model.frameIndex(p.effectors[e].name);
    if (model.frames()[f].role != robot::Frame::Role::kFoot) continue;
    for (std::size_t c = 0; c < p.effectors[e].contacts.size(); ++c) {
      if (p.effectors[e].contacts[c].t_start <= kTimeEps) pairs.push_back({e, c, f});
    }
  }
  if (!pairs.empty()) {
    double sn = 0.0, cs = 0.0;
    Eigen::Vector3d mp = Eigen::Vector3d::Zero(), mm = Eigen::Vector3d::Zero();
    for (const Pair& q : pairs) {
      const auto& s = p.effectors[q.e].contacts[q.c].surface;
      const double d = robot::yawOf(measured->rotation(q.frame)) - robot::yawOf(s.R_WC);
      sn += std::sin(d);
      cs += std::cos(d);
      mp += s.p_WC;
      mm += measured->position(q.frame);
    }
    out.yaw = std::atan2(sn, cs);
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(out.yaw, Eigen::Vector3d::UnitZ()).matrix();
    out.translation = (mm - Rz * mp) / static_cast<double>(pairs.size());
    for (auto& eff : p.effectors) {
      for (auto& ct : eff.contacts) {
        ct.surface.p_WC = Rz * ct.surface.p_WC + out.translation;
        ct.surface.R_WC = Rz * ct.surface.R_WC;
      }
    }
  }
  for (const Pair& q : pairs) {
    contact::ContactSurface& s = p.effectors[q.e].contacts[q.c].surface;
    const std::string cf = effectorField(p, q.e) + ".contacts[" + std::to_string(q.c) + "]";
    const Eigen::Vector3d& p_meas = measured->position(q.frame);
    const Eigen::Matrix3d& R_meas = measured->rotation(q.frame);
    const double dist = (s.p_WC - p_meas).norm();
    if (dist > options.position_tolerance) {
      throw InputError(plan.file.string(), cf + ".position_m",
                       "is " + vec(s.p_WC) + " in the robot's frame after aligning the plan, " +
                           std::to_string(dist) + " m from the measured sole " + vec(p_meas) +
                           " (tolerance " + std::to_string(options.position_tolerance) + " m)");
    }
    const double angle = Eigen::AngleAxisd(s.R_WC.transpose() * R_meas).angle();
    if (angle > options.angle_tolerance) {
      throw InputError(plan.file.string(), cf + ".rpy_rad",
                       "the orientation is " + std::to_string(angle) +
                           " rad from the measured sole's after aligning the plan (tolerance " +
                           std::to_string(options.angle_tolerance) + " rad)");
    }
    out.max_first_contact_offset = std::max(out.max_first_contact_offset, dist);
    s.p_WC = p_meas;
    s.R_WC = R_meas;
  }
  p.initial_com = measured->com();
  const robot::RobotDescription& d = model.description();
  out.params = plannerParameters(p, p.mass.value_or(model.totalMass()),
                                 p.max_contact_distance.value_or(d.max_contact_distance),
                                 p.nominal_com_height.value_or(d.nominal_com_height));
  out.params.legs = legLimits(model);
  return out;
}

}  // namespace mocca::centroidal
