#include "mocca/motion/motion_generator.hpp"

#include <algorithm>
#include <string>

#include "generator_common.hpp"
#include "mocca/common/error.hpp"

namespace mocca::motion {

ContactSlots ContactSlots::of(const robot::RobotModel& model, std::span<const int> frames) {
  if (static_cast<int>(frames.size()) > feedback::kMaxContacts) {
    throw InputError("", "contacts",
                     std::to_string(frames.size()) + " contacts, at most " +
                         std::to_string(feedback::kMaxContacts));
  }
  const auto& feet = model.feet();
  ContactSlots s;
  s.slot_of_foot.assign(feet.size(), -1);
  for (int frame : frames) {
    const auto it = std::find(feet.begin(), feet.end(), frame);
    if (it == feet.end()) {
      const std::string name = frame >= 0 && frame < static_cast<int>(model.frames().size())
                                   ? model.frames()[frame].name
                                   : std::to_string(frame);
      throw InputError("", "contacts", "'" + name + "' is not a foot of the robot");
    }
    const int foot = static_cast<int>(it - feet.begin());
    if (s.slot_of_foot[foot] >= 0) {
      throw InputError("", "contacts", "'" + model.frames()[frame].name + "' appears twice");
    }
    s.slot_of_foot[foot] = s.size();
    s.frame.push_back(frame);
    s.foot.push_back(foot);
  }
  return s;
}

centroidal::MomentumState measuredState(const robot::RobotData& data) {
  centroidal::MomentumState x;
  x.r = data.com();
  x.l = data.centroidalMomentum().head<3>();
  x.kappa = data.centroidalMomentum().tail<3>();
  return x;
}

void applyFeedback(const feedback::MomentumFeedback& law, double t, const robot::RobotData& data,
                   feedback::FeedbackOutput* scratch, MotionOutput* out) {
  law.evaluate(t, measuredState(data), out->momentum, out->contacts, scratch);
  out->refs.momentum_rate = scratch->momentum_rate;
  const int n = std::min(static_cast<int>(out->refs.contacts.size()), feedback::kMaxContacts);
  for (int i = 0; i < n; ++i) {
    if (!scratch->has_preferred[i]) continue;
    out->refs.contacts[i].preferred = scratch->preferred[i];
    out->refs.contacts[i].has_preferred = true;
  }
}

namespace detail {

void measureContacts(const robot::RobotModel& model, const ContactSlots& slots,
                     const robot::RobotData& data, MotionOutput* out) {
  for (int s = 0; s < slots.size(); ++s) {
    const robot::Frame& f = model.frames()[slots.frame[s]];
    auto& c = out->contacts[s];
    c.active = out->refs.contacts[s].active;
    c.surface.p_WC = data.position(slots.frame[s]);
    c.surface.R_WC = data.rotation(slots.frame[s]);
    c.surface.half_extents = f.half_extents;
    c.surface.friction = f.friction;
    c.surface.type = f.half_extents.minCoeff() > 0.0 ? contact::ContactType::kSurface
                                                     : contact::ContactType::kPoint;
  }
}

void copySupport(std::span<const SupportMotion> support, References* refs) {
  const std::size_t n = std::min(support.size(), refs->contacts.size());
  for (std::size_t c = 0; c < n; ++c) {
    refs->contacts[c].X_surface = support[c].X;
    refs->contacts[c].V_surface = support[c].V;
    refs->contacts[c].A_surface = support[c].A;
  }
}

void carryAlong(const References& refs, const Eigen::Vector3d& p0_W, Eigen::Vector3d* shift,
                Eigen::Vector3d* v, Eigen::Vector3d* a) {
  const int nc = static_cast<int>(refs.contacts.size());
  shift->setZero();
  v->setZero();
  a->setZero();
  for (int c = 0; c < nc; ++c) {
    const auto& cr = refs.contacts[c];
    *shift += (cr.X_surface * p0_W - p0_W) / nc;
    *v += cr.V_surface.head<3>() / nc;
    *a += cr.A_surface.head<3>() / nc;
  }
}

void plannedWrenches(double mass, const Eigen::Vector3d& gravity_W, std::span<const double> share,
                     MotionOutput* out) {
  auto& ref = out->momentum;
  const Eigen::Vector3d f_total = ref.rate.head<3>() - mass * gravity_W;
  const int n = static_cast<int>(out->contacts.size());
  Eigen::Vector3d moment = ref.rate.tail<3>();  // what the sole torques must add
  for (int i = 0; i < n; ++i) {
    if (!out->contacts[i].active) continue;
    moment -= (out->contacts[i].surface.p_WC - ref.state.r).cross(share[i] * f_total);
  }
  for (int i = 0; i < feedback::kMaxContacts; ++i) ref.wrench_C[i].setZero();
  for (int i = 0; i < n; ++i) {
    const auto& c = out->contacts[i];
    if (!c.active) continue;
    const Eigen::Matrix3d& R = c.surface.R_WC;
    ref.wrench_C[i].head<3>() = R.transpose() * (share[i] * f_total);
    if (c.surface.type == contact::ContactType::kSurface) {
      ref.wrench_C[i].tail<3>() = R.transpose() * (share[i] * moment);
    }
  }
}

void weightShares(const MotionOutput& out, const Eigen::Vector3d& r_W, std::span<double> share) {
  const int n = static_cast<int>(out.contacts.size());
  int active = 0, a = -1, b = -1;
  for (int i = 0; i < n; ++i) {
    share[i] = 0.0;
    if (!out.contacts[i].active) continue;
    (a < 0 ? a : b) = i;
    ++active;
  }
  if (active == 0) return;
  if (active == 2) {
    const Eigen::Vector3d& pa = out.contacts[a].surface.p_WC;
    const Eigen::Vector3d& pb = out.contacts[b].surface.p_WC;
    const Eigen::Vector2d d = (pa - pb).head<2>();
    const double sa = d.squaredNorm() > 0.0
                          ? std::clamp((r_W - pb).head<2>().dot(d) / d.squaredNorm(), 0.0, 1.0)
                          : 0.5;
    share[a] = sa;
    share[b] = 1.0 - sa;
    return;
  }
  for (int i = 0; i < n; ++i)
    if (out.contacts[i].active) share[i] = 1.0 / active;
}

}  // namespace detail

}  // namespace mocca::motion
