#include "mocca/motion/contact_events.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mocca/common/error.hpp"
#include "mocca/motion/ramp.hpp"

namespace mocca::motion {
namespace {

void check(bool ok, const char* field, double value, const char* what) {
  if (!ok) {
    throw InputError("", std::string("contact_events.") + field,
                     std::to_string(value) + ": " + what);
  }
}

}  // namespace

ContactTracker::ContactTracker(const ContactEventParams& p) : params_(p) {
  check(p.weight > 0.0 && std::isfinite(p.weight), "weight", p.weight, "must be positive");
  check(p.touchdown_fraction > p.liftoff_fraction, "touchdown_fraction", p.touchdown_fraction,
        "must exceed liftoff_fraction (hysteresis)");
  check(p.liftoff_fraction > 0.0, "liftoff_fraction", p.liftoff_fraction, "must be positive");
  check(p.touchdown_ticks >= 1, "touchdown_ticks", p.touchdown_ticks, "must be >= 1");
  check(p.liftoff_ticks >= 1, "liftoff_ticks", p.liftoff_ticks, "must be >= 1");
  check(p.position_tolerance > 0.0, "position_tolerance", p.position_tolerance, "must be positive");
  check(p.tangential_tolerance > 0.0, "tangential_tolerance", p.tangential_tolerance,
        "must be positive");
  check(p.angle_tolerance > 0.0, "angle_tolerance", p.angle_tolerance, "must be positive");
  check(p.ramp_s > 0.0, "ramp_s", p.ramp_s, "must be positive");
  check(p.margin >= 0.0, "margin", p.margin, "must be >= 0");
  check(p.fade_s > 0.0, "fade_s", p.fade_s, "must be positive");
  check(p.rearm_s >= 0.0, "rearm_s", p.rearm_s, "must be >= 0");
}

void ContactTracker::reset(ContactPhaseState state, int contact) {
  state_ = state;
  contact_ = contact;
  count_ = 0;
  ramped_ = state == ContactPhaseState::kLoaded || state == ContactPhaseState::kUnloading;
  t_touchdown_ = t_liftoff_ = -std::numeric_limits<double>::infinity();
  bound_ = 0.0;
  active_ = false;
}

double ContactTracker::supportBound(double t, double t_plan, const PlannedContact& c) const {
  const double fz = std::isfinite(c.fz) ? std::max(0.0, c.fz) : 0.0;
  const double margin = params_.margin > 0.0 ? params_.margin : params_.weight;
  const double rise = ramped_ ? 1.0 : smoothRamp(t_plan, c.t_start, c.t_start + params_.ramp_s).x;
  const double fade = 1.0 - smoothRamp(t_plan, c.t_end - params_.fade_s, c.t_end).x;
  const double ramp = ramped_ ? 1.0 : smoothRamp(t, t_touchdown_, t_touchdown_ + params_.ramp_s).x;
  return ramp * (fz + margin * std::min(rise, fade));
}

ContactStatus ContactTracker::update(double t, double t_plan, const Vector6& wrench_S,
                                     const Eigen::Vector3d& p_WS, const Eigen::Matrix3d& R_WS,
                                     const PlannedContact& planned) {
  using S = ContactPhaseState;
  ContactStatus out;
  if (!std::isfinite(t) || !std::isfinite(t_plan)) {
    // No clock, no decision: the state and bound of the last tick.
    out.state = state_;
    out.active = active_;
    out.max_normal_force = bound_;
    return out;
  }
  const double fz = std::isfinite(wrench_S(2)) ? wrench_S(2) : 0.0;
  const double touch = params_.touchdown_fraction * params_.weight;
  const double lift = params_.liftoff_fraction * params_.weight;
  auto record = [&](ContactEvent e) {
    out.event = e;
    out.p_event = p_WS;
    out.R_event = R_WS;
    out.t_event = t;
  };

  if (state_ == S::kLifted && t - t_liftoff_ >= params_.rearm_s) state_ = S::kSwing;
  switch (state_) {
    case S::kSwing:
    case S::kTouchingDown:
      if (!(fz > touch)) {
        count_ = 0;
        state_ = S::kSwing;
        break;
      }
      state_ = S::kTouchingDown;
      if (++count_ < params_.touchdown_ticks) break;
      count_ = 0;
      {
        bool on_target = planned.exists;
        if (on_target) {
          const Eigen::Vector3d n = planned.R_WC.col(2);
          const Eigen::Vector3d e = p_WS - planned.p_WC;
          const double normal = n.dot(e);
          const double tangential = (e - normal * n).norm();
          const double angle = logSO3(planned.R_WC.transpose() * R_WS).norm();
          on_target = std::abs(normal) <= params_.position_tolerance &&
                      tangential <= params_.tangential_tolerance &&
                      angle <= params_.angle_tolerance;
        }
        if (on_target) {
          record(ContactEvent::kTouchdown);
          out.touchdown_offset = t_plan - planned.t_start;
          state_ = S::kLoaded;
          t_touchdown_ = t;
          ramped_ = false;
        } else {
          record(ContactEvent::kStumble);
          state_ = S::kStumbled;
        }
      }
      break;
    case S::kLoaded:
    case S::kUnloading:
      if (t_plan >= planned.t_end - params_.fade_s) state_ = S::kUnloading;
      if (state_ == S::kUnloading && t_plan >= planned.t_end) {
        count_ = fz < lift ? count_ + 1 : 0;
        if (count_ >= params_.liftoff_ticks) {
          record(ContactEvent::kLiftoff);
          count_ = 0;
          state_ = S::kLifted;
          t_liftoff_ = t;
          ++contact_;
        }
      }
      break;
    case S::kLifted:
    case S::kStumbled:
      break;
  }

  const bool support = state_ == S::kLoaded || state_ == S::kUnloading;
  out.state = state_;
  out.active = active_ = support && t_plan < planned.t_end;
  bound_ = out.active ? supportBound(t, t_plan, planned) : 0.0;
  out.max_normal_force = bound_;
  // On the lift-off tick `planned` still describes the contact just left.
  out.awaiting = awaitingTouchdown() && out.event != ContactEvent::kLiftoff && planned.exists &&
                 t_plan >= planned.t_start;
  return out;
}

}  // namespace mocca::motion
