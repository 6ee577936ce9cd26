#include "mocca/scenario/plan_metrics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "mocca/contact/wrench_cone.hpp"

namespace mocca::scenario {

namespace {

nlohmann::json criterion(double value, double threshold, bool pass) {
  return {{"value", value}, {"threshold", threshold}, {"verdict", pass ? "pass" : "fail"}};
}

struct Placement {
  int planned = 0, reached = 0;
  double max_position = 0.0, max_angle = 0.0;
};

Placement placement(const std::vector<std::vector<motion::ContactOutcome>>& outcomes) {
  Placement p;
  for (const auto& slot : outcomes) {
    for (const auto& o : slot) {
      ++p.planned;
      if (!o.reached) continue;
      ++p.reached;
      p.max_position = std::max(p.max_position, o.position_error_m);
      p.max_angle = std::max(p.max_angle, o.angle_error_rad);
    }
  }
  return p;
}

}  // namespace

bool PlanMetrics::inPushWindow(double t) const {
  for (std::size_t p = 0; p < criteria_.pushes.size(); ++p) {
    const PushInterval& w = criteria_.pushes[p];
    const double until =
        std::isnan(recovered_[p]) ? w.end_s + criteria_.push_recovery_s : recovered_[p];
    if (w.start_s <= t && t < until) return true;
  }
  return false;
}

void PlanMetrics::SoleRotation::resize(std::size_t slots) {
  has_reference.resize(slots, false);
  R_reference.resize(slots, Eigen::Matrix3d::Identity());
}

void PlanMetrics::SoleRotation::reference(std::size_t slot, const Eigen::Matrix3d& R_WS) {
  R_reference[slot] = R_WS;
  has_reference[slot] = true;
}

void PlanMetrics::SoleRotation::observe(std::size_t slot, const Eigen::Matrix3d& R_WS, double t) {
  if (!has_reference[slot]) return;
  const double angle = Eigen::AngleAxisd(R_reference[slot].transpose() * R_WS).angle();
  if (angle > max_rad) {
    max_rad = angle;
    t_max_s = t;
  }
}

bool PlanMetrics::trackLanding(std::size_t i, const PlanSlotTick& s, double t) {
  using S = motion::ContactPhaseState;
  SlotTrack* track = &tracks_[i];
  const bool support = s.state == S::kLoaded || s.state == S::kLanding || s.state == S::kUnloading;
  if (!support) {  // the stance is over (lift-off) or not started
    track->landing = false;
    settled_rotation_.drop(i);
    return false;
  }
  if (s.state == S::kLanding) {
    if (!track->landing) {
      track->landing = true;
      settled_rotation_.drop(i);
      track->t_land = t;
    }
    const double d = t - track->t_land;
    if (d > max_landing_) {
      max_landing_ = d;
      t_landing_ = t;
    }
    return d <= criteria_.max_landing_s + 1e-9;
  }
  if (track->landing) {  // the landing ended at this tick: the settled pose
    track->landing = false;
    settled_rotation_.reference(i, s.R_WS);
    const double d = t - track->t_land;
    if (d > max_landing_) {
      max_landing_ = d;
      t_landing_ = t;
    }
  }
  settled_rotation_.observe(i, s.R_WS, t);
  return false;
}

// Touchdowns (a slot entering kLoaded from a state out of contact) end the push windows whose
// pushes have ended; so does the recovery time. Sole rotation from the touchdown pose.
void PlanMetrics::trackPushes(const PlanTick& tick) {
  using S = motion::ContactPhaseState;
  bool touchdown = false;
  for (std::size_t i = 0; i < tick.slots.size(); ++i) {
    const PlanSlotTick& s = tick.slots[i];
    SlotTrack& tr = tracks_[i];
    const bool loaded = s.state == S::kLoaded || s.state == S::kUnloading;
    if (tr.seen && !tr.loaded && s.state == S::kLoaded) touchdown = true;
    if (!loaded) {
      stance_rotation_.drop(i);
    } else if (tick.t_s >= criteria_.judge_from_s) {
      if (!stance_rotation_.has_reference[i]) stance_rotation_.reference(i, s.R_WS);
      stance_rotation_.observe(i, s.R_WS, tick.t_s);
    }
    tr.seen = true;
    tr.loaded = loaded;
  }
  for (std::size_t p = 0; p < criteria_.pushes.size(); ++p) {
    if (!std::isnan(recovered_[p])) continue;
    const PushInterval& w = criteria_.pushes[p];
    if (touchdown && tick.t_s >= w.end_s) {
      recovered_[p] = tick.t_s;
      recovered_by_touchdown_[p] = true;
    } else if (tick.t_s >= w.end_s + criteria_.push_recovery_s) {
      recovered_[p] = w.end_s + criteria_.push_recovery_s;
    }
  }
}

void PlanMetrics::observe(const PlanTick& tick) {
  ++ticks_;
  if (!tick.controller_ok) ++fallback_ticks_;
  if (tick.other_contacts > 0) ++other_ticks_;
  const double com_error = (tick.com_m - tick.com_ref_m).norm();
  if (com_error > max_com_error_) {
    max_com_error_ = com_error;
    t_com_ = tick.t_s;
  }
  sum_l2_ += (tick.h - tick.h_ref).head<3>().squaredNorm();
  sum_k2_ += (tick.h - tick.h_ref).tail<3>().squaredNorm();
  max_hold_s_ = std::max(max_hold_s_, tick.t_s - tick.t_plan_s);
  if (tracks_.size() < tick.slots.size()) {
    tracks_.resize(tick.slots.size());
    settled_rotation_.resize(tick.slots.size());
    stance_rotation_.resize(tick.slots.size());
  }
  trackPushes(tick);
  const bool push_window = inPushWindow(tick.t_s);
  const double f_min = criteria_.min_judged_force_fraction * weight_;
  for (std::size_t i = 0; i < tick.slots.size(); ++i) {
    const auto& s = tick.slots[i];
    using S = motion::ContactPhaseState;
    // The landing's own criteria are kept from the first tick on (its duration, the settled
    // sole's rotation); friction and CoP from judge_from_s.
    const bool landing_exempt = trackLanding(i, s, tick.t_s);
    if (tick.t_s < criteria_.judge_from_s) continue;
    if (s.state != S::kLoaded && s.state != S::kLanding && s.state != S::kUnloading) continue;
    const double fz = s.wrench_S[2];
    if (!(fz > f_min)) continue;
    const double ratio = std::hypot(s.wrench_S[0], s.wrench_S[1]) / fz / s.friction;
    if (ratio > max_friction_) {
      max_friction_ = ratio;
      t_friction_ = tick.t_s;
    }
    if (s.state == S::kUnloading) continue;  // the CoP leaves the sole's centre as it unloads
    const double margin = contact::copMargin(s.wrench_S, s.half_extents);
    // Landing, within its bound: the sole conforms to its surface, first on an edge when the
    // surface is off the plan (docs/scenario.md "Landing"); reported, not judged.
    if (landing_exempt) {
      if (margin < min_landing_cop_) {
        min_landing_cop_ = margin;
        t_landing_cop_ = tick.t_s;
      }
      continue;
    }
    if (push_window) {  // for information: not judged (PlanCriteria::pushes)
      if (margin < push_cop_margin_) {
        push_cop_margin_ = margin;
        t_push_cop_ = tick.t_s;
      }
    } else if (margin < min_cop_margin_) {
      min_cop_margin_ = margin;
      t_cop_ = tick.t_s;
    }
  }
}

double PlanMetrics::rmsLinearMomentumError() const {
  return ticks_ > 0 ? std::sqrt(sum_l2_ / ticks_) : 0.0;
}
double PlanMetrics::rmsAngularMomentumError() const {
  return ticks_ > 0 ? std::sqrt(sum_k2_ / ticks_) : 0.0;
}

bool PlanMetrics::passed(const std::vector<std::vector<motion::ContactOutcome>>& outcomes) const {
  const nlohmann::json j = toJson(outcomes, {});
  return j.at("passed").get<bool>();
}

nlohmann::json PlanMetrics::toJson(const std::vector<std::vector<motion::ContactOutcome>>& outcomes,
                                   const std::vector<std::string>& slot_names) const {
  const Placement p = placement(outcomes);
  nlohmann::json contacts = nlohmann::json::array();
  for (std::size_t s = 0; s < outcomes.size(); ++s) {
    for (std::size_t k = 0; k < outcomes[s].size(); ++k) {
      const auto& o = outcomes[s][k];
      const std::string name = (s < slot_names.size() ? slot_names[s] : std::to_string(s)) + "[" +
                               std::to_string(k) + "]";
      contacts.push_back({{"name", name},
                          {"reached", o.reached},
                          {"t_touchdown_s", o.t_touchdown},
                          {"touchdown_offset_s", o.offset_s},
                          {"t_settled_s", o.t_settled},
                          {"conform_angle_rad", o.conform_angle_rad},
                          {"position_error_m", o.position_error_m},
                          {"angle_error_rad", o.angle_error_rad},
                          {"stumbled", o.stumbled},
                          {"sole_in_contact_frame_m", {o.p_C.x(), o.p_C.y(), o.p_C.z()}},
                          {"sole_rotation_in_contact_frame_rad",
                           {o.rotation_C.x(), o.rotation_C.y(), o.rotation_C.z()}}});
    }
  }
  const double cop = ticks_ > 0 && min_cop_margin_ < 1e8 ? min_cop_margin_ : 0.0;
  nlohmann::json c;
  c["all_contacts_reached"] = {{"value", p.reached},
                               {"threshold", p.planned},
                               {"verdict", p.reached == p.planned ? "pass" : "fail"}};
  c["max_placement_error_m"] = criterion(p.max_position, criteria_.max_position_error_m,
                                         p.max_position <= criteria_.max_position_error_m);
  c["max_placement_angle_error_rad"] = criterion(p.max_angle, criteria_.max_angle_error_rad,
                                                 p.max_angle <= criteria_.max_angle_error_rad);
  c["max_com_error_m"] = criterion(max_com_error_, criteria_.max_com_error_m,
                                   max_com_error_ <= criteria_.max_com_error_m);
  c["max_friction_ratio_fraction_of_mu"] =
      criterion(max_friction_, criteria_.max_friction_fraction,
                max_friction_ <= criteria_.max_friction_fraction);
  c["min_stance_cop_margin_m"] =
      criterion(cop, criteria_.min_cop_margin_m, cop >= criteria_.min_cop_margin_m);
  if (!criteria_.pushes.empty()) {
    c["max_stance_sole_rotation_rad"] =
        criterion(stance_rotation_.max_rad, criteria_.max_sole_rotation_rad,
                  stance_rotation_.max_rad < criteria_.max_sole_rotation_rad);
  }
  c["max_landing_duration_s"] = criterion(max_landing_, criteria_.max_landing_s,
                                          max_landing_ <= criteria_.max_landing_s + 1e-9);
  c["max_settled_sole_rotation_rad"] =
      criterion(settled_rotation_.max_rad, criteria_.max_settled_rotation_rad,
                settled_rotation_.max_rad < criteria_.max_settled_rotation_rad);
  c["fallback_ticks"] = criterion(fallback_ticks_, 0, fallback_ticks_ == 0);
  c["non_foot_contact_ticks"] = criterion(other_ticks_, 0, other_ticks_ == 0);
  c["motion_failure"] = {{"value", failure_.empty() ? "none" : failure_},
                         {"threshold", "none"},
                         {"verdict", failure_.empty() ? "pass" : "fail"}};
  bool pass = true;
  for (const auto& [key, v] : c.items()) pass = pass && v.at("verdict") == "pass";
  nlohmann::json windows = nlohmann::json::array();
  for (std::size_t k = 0; k < criteria_.pushes.size(); ++k) {
    const bool open = std::isnan(recovered_[k]);
    windows.push_back({{"start_s", criteria_.pushes[k].start_s},
                       {"end_s", criteria_.pushes[k].end_s},
                       {"recovered_s", open ? criteria_.pushes[k].end_s + criteria_.push_recovery_s
                                            : recovered_[k]},
                       {"recovered_by", open                         ? "end of run"
                                        : recovered_by_touchdown_[k] ? "touchdown"
                                                                     : "timeout"}});
  }
  const bool any_push_margin = push_cop_margin_ < 1e8;
  return {{"criteria", c},
          {"passed", pass},
          {"linear_momentum_rms_error_ns", rmsLinearMomentumError()},
          {"angular_momentum_rms_error_nms", rmsAngularMomentumError()},
          {"max_plan_clock_lag_s", max_hold_s_},
          {"max_com_error_t_s", t_com_},
          {"max_friction_ratio_t_s", t_friction_},
          {"min_stance_cop_margin_t_s", t_cop_},
          {"push_windows", windows},
          {"push_window_min_stance_cop_margin_m",
           any_push_margin ? push_cop_margin_ : std::numeric_limits<double>::quiet_NaN()},
          {"push_window_min_stance_cop_margin_t_s",
           any_push_margin ? t_push_cop_ : std::numeric_limits<double>::quiet_NaN()},
          {"max_stance_sole_rotation_rad", stance_rotation_.max_rad},
          {"max_stance_sole_rotation_t_s", stance_rotation_.t_max_s},
          {"min_landing_cop_margin_m",
           min_landing_cop_ < 1e8 ? nlohmann::json(min_landing_cop_) : nlohmann::json(nullptr)},
          {"min_landing_cop_margin_t_s", t_landing_cop_},
          {"max_landing_duration_t_s", t_landing_},
          {"max_settled_sole_rotation_t_s", settled_rotation_.t_max_s},
          {"contacts_planned", p.planned},
          {"contacts_reached", p.reached},
          {"contacts", contacts},
          {"ticks", ticks_}};
}

}  // namespace mocca::scenario
