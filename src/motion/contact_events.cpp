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
  check(p.early_floor_fraction >= 0.0 && p.early_floor_fraction < 1.0, "early_floor_fraction",
        p.early_floor_fraction, "must be in [0, 1)");
}

void ContactTracker::reset(ContactPhaseState state, int contact) {
  state_ = state;
  contact_ = contact;
  count_ = 0;
  ramped_ = state == ContactPhaseState::kLoaded || state == ContactPhaseState::kUnloading;
  t_touchdown_ = t_liftoff_ = -std::numeric_limits<double>::infinity();
  bound_ = floor_ = 0.0;
  early_ = false;
  active_ = false;
}

double ContactTracker::supportBound(double t, double t_plan, const PlannedContact& c) {
  const double fz = std::isfinite(c.fz) ? std::max(0.0, c.fz) : 0.0;
  const double margin = params_.margin > 0.0 ? params_.margin : params_.weight;
  const double rise = ramped_ ? 1.0 : smoothRamp(t_plan, c.t_start, c.t_start + params_.ramp_s).x;
  const double fade = 1.0 - smoothRamp(t_plan, c.t_end - params_.fade_s, c.t_end).x;
  const double ramp = ramped_ ? 1.0 : smoothRamp(t, t_touchdown_, t_touchdown_ + params_.ramp_s).x;
  // An early touchdown: the sole carries a small load from its touchdown on (ramped as the
  // bound), so that it stays on the surface until the plan loads it; it fades with the contact.
  // The plan's load (f_z* may start above 0 at t_start) then ramps in over ramp_s from the plan's
  // t_start as it would from an on-time touchdown: the touchdown ramp is over by then.
  floor_ = early_ ? ramp * fade * params_.early_floor_fraction * params_.weight : 0.0;
  const double start = early_ ? rise : 1.0;
  return std::max(floor_, ramp * start * (fz + margin * std::min(rise, fade)));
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
          state_ = params_.landing ? S::kLanding : S::kLoaded;
          t_touchdown_ = t;
          ramped_ = false;
          early_ = t_plan < planned.t_start;
        } else {
          record(ContactEvent::kStumble);
          state_ = S::kStumbled;
        }
      }
      break;
    case S::kLoaded:
    case S::kLanding:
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

  const bool support = state_ == S::kLoaded || state_ == S::kLanding || state_ == S::kUnloading;
  out.state = state_;
  out.active = active_ = support && t_plan < planned.t_end;
  floor_ = 0.0;
  bound_ = out.active ? supportBound(t, t_plan, planned) : 0.0;
  out.max_normal_force = bound_;
  // On the lift-off tick `planned` still describes the contact just left.
  out.awaiting = awaitingTouchdown() && out.event != ContactEvent::kLiftoff && planned.exists &&
                 t_plan >= planned.t_start;
  return out;
}

void SoleConformer::start(double t, const Eigen::Vector3d& p_WS, const Eigen::Matrix3d& R_WS,
                          const Eigen::Vector2d& half_extents) {
  stop();
  if (!params_.enabled || !std::isfinite(t) || !p_WS.allFinite() || !R_WS.allFinite()) return;
  conforming_ = true;
  t0_ = t_last_ = t;
  half_ = half_extents;
  p0_ = pivot_ = p_WS;
  R0_ = R_WS;
}

void SoleConformer::finish(const Eigen::Vector3d& p_WS, const Eigen::Matrix3d& R_WS) {
  if (!conforming_) return;
  Eigen::Isometry3d X_meas = Eigen::Isometry3d::Identity(), X0 = Eigen::Isometry3d::Identity();
  X_meas.linear() = R_WS;
  X_meas.translation() = p_WS;
  X0.linear() = R0_;
  X0.translation() = p0_;
  D_ = X_meas * X0.inverse();
  w_.setZero();
  w_latch_S_.setZero();
  v_press_ = 0.0;
  V_.setZero();
  A_.setZero();
  conforming_ = false;
}

void SoleConformer::stop() {
  conforming_ = false;
  settled_ = 0;
  w_.setZero();
  w_latch_S_.setZero();
  v_press_ = press_ = 0.0;
  D_.setIdentity();
  V_.setZero();
  A_.setZero();
}

bool SoleConformer::update(double t, const Vector6& wrench_S, const Eigen::Vector3d& p_WS,
                           const Eigen::Matrix3d& R_WS, const Vector6& V_WS) {
  if (!conforming_) return false;
  if (!std::isfinite(t) || !wrench_S.allFinite() || !p_WS.allFinite() || !R_WS.allFinite() ||
      !V_WS.allFinite())
    return false;
  const double dt = std::max(0.0, t - t_last_);
  t_last_ = t;
  const double fz = wrench_S(2);
  const double band = params_.edge_band;
  // The turn rate in the sole frame: the CoP within `band` of an edge turns the sole about the
  // CoP so that the opposite edge comes down (heel bearing, p_x < 0: toes down, ω_y > 0; the
  // +y edge bearing: ω_x > 0), proportionally to how far into the band the CoP is.
  Eigen::Vector3d w_S = Eigen::Vector3d::Zero();
  bool on_edge = false;
  if (fz > params_.min_force_fraction * weight_) {
    const double px = std::clamp(-wrench_S(4) / fz, -half_.x(), half_.x());
    const double py = std::clamp(wrench_S(3) / fz, -half_.y(), half_.y());
    auto into_band = [band](double c, double h) {
      const double e = std::abs(c) - (h - band);
      return e > 0.0 ? std::copysign(std::min(1.0, e / band), c) : 0.0;
    };
    const double ex = into_band(px, half_.x()), ey = into_band(py, half_.y());
    on_edge = ex != 0.0 || ey != 0.0;
    w_S << ey * params_.max_rate, -ex * params_.max_rate, 0.0;
    pivot_ = p_WS + R_WS * Eigen::Vector3d(px, py, 0.0);
    w_latch_S_ = w_S;
  } else {
    // Unloaded (the sole bounced off its edge, or the plan's contact has not started and the
    // bound is still 0): keep turning the way the last loaded edge said, about that edge, so
    // that the other side comes down to the surface.
    w_S = w_latch_S_;
  }
  if (logSO3(D_.linear()).norm() >= params_.max_angle) w_S.setZero();
  const Eigen::Vector3d w_prev = w_;
  const double a = dt / (params_.filter_s + dt);
  w_ += a * (R_WS * w_S - w_);
  const Eigen::Vector3d alpha =
      dt > 0.0 ? Eigen::Vector3d((w_ - w_prev) / dt) : Eigen::Vector3d::Zero();
  // Off the surface (no force at all: it bounced): press the sole gently along its normal (at
  // most max_press below the landing pose) so that it comes back instead of hovering. A sole
  // that rests on the surface lightly (an early touchdown, the plan's bound still 0) is not
  // pressed: pressing it would only build up a tracking error for the load to release.
  constexpr double kOffSurfaceFraction = 0.002;  // of the weight: ≈ 1.4 N on the humanoid
  const double v_cmd =
      fz > kOffSurfaceFraction * weight_ || press_ >= params_.max_press ? 0.0 : params_.press_speed;
  const double v_prev = v_press_;
  v_press_ += a * (v_cmd - v_press_);
  const double a_press = dt > 0.0 ? (v_press_ - v_prev) / dt : 0.0;
  const Eigen::Vector3d n = targetRotation().col(2);
  const double dpress = std::min(v_press_ * dt, params_.max_press - press_);
  if (dpress > 0.0) {
    press_ += dpress;
    D_.pretranslate(-dpress * n);
  }
  const double turn = w_.norm() * dt;
  if (turn > 0.0) {
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = Eigen::AngleAxisd(turn, w_.normalized()).toRotationMatrix();
    step.translation() = pivot_ - step.linear() * pivot_;
    D_ = step * D_;
  }
  const Eigen::Vector3d r = targetPosition() - pivot_;
  V_ << w_.cross(r) - v_press_ * n, w_;
  A_ << alpha.cross(r) + w_.cross(w_.cross(r)) - a_press * n, alpha;
  const bool flat = fz > params_.settle_fraction * weight_ && !on_edge &&
                    V_WS.head<3>().norm() <= params_.rest_speed &&
                    V_WS.tail<3>().norm() <= params_.rest_rate;
  settled_ = flat ? settled_ + 1 : 0;
  // (1 ns: t − t0 summed from 1 ms ticks may fall short of max_duration_s by rounding, which
  // would let the landing last a tick beyond its bound.)
  if (settled_ < params_.settle_ticks && t - t0_ < params_.max_duration_s - 1e-9) return false;
  // Settled (or out of time): the measured pose becomes the contact's target, at rest.
  finish(p_WS, R_WS);
  return true;
}

}  // namespace mocca::motion
