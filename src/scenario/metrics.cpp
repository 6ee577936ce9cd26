#include "mocca/scenario/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mocca/common/percentile.hpp"
#include "mocca/common/so3.hpp"
#include "mocca/contact/wrench_cone.hpp"

namespace mocca::scenario {

Eigen::Vector2d FootTick::cop() const {
  const double fz = wrench[2];
  if (!(fz > 0.0)) return Eigen::Vector2d::Constant(std::nan(""));
  return Eigen::Vector2d(-wrench[4] / fz, wrench[3] / fz);
}

TickRecord TickRecord::sized(int feet, int na) {
  TickRecord r;
  r.feet.resize(feet);
  r.tau_nm = Eigen::VectorXd::Zero(na);
  r.q_actuated_rad = Eigen::VectorXd::Zero(na);
  r.v_actuated_rad_s = Eigen::VectorXd::Zero(na);
  return r;
}

TimingSummary TimingSummary::of(std::vector<double> us) {
  TimingSummary s;
  std::sort(us.begin(), us.end());
  s.n = us.size();
  if (us.empty()) return s;
  s.median_us = percentileOfSorted(us, 0.5);
  s.p99_us = percentileOfSorted(us, 0.99);
  s.max_us = us.back();
  return s;
}

RunMetrics::RunMetrics(MetricsSetup setup) : setup_(std::move(setup)) {
  f_.min_base_height_m = setup_.base_z0_m;
  f_.controller_report = setup_.controller_report;
  f_.single_leg = setup_.single_leg;
  for (const auto& p : setup_.pushes) {
    last_push_end_ = std::max(last_push_end_, p.start_s + p.duration_s);
  }
  const std::size_t n = static_cast<std::size_t>(std::max(0, setup_.expected_ticks));
  times_.reserve(n);
  linear_norms_.reserve(n);
  angular_norms_.reserve(n);
  swing_errors_.reserve(n);
  foot_rotations_.reserve(n);
  if (setup_.controller_report) {
    solve_times_.reserve(n);
    tick_times_.reserve(n);
  }
  f_.feet.resize(setup_.feet.size());
  for (std::size_t i = 0; i < setup_.feet.size(); ++i) f_.feet[i].name = setup_.feet[i].name;
  tracks_.resize(setup_.feet.size());
}

// Per-foot contact quality: slip, rotation and CoP margin while planned in contact, touchdowns,
// lift-offs and gaps. @return the sole's rotation (0 when released).
double RunMetrics::observeFoot(std::size_t i, const FootTick& fc, double t, double dt) {
  const FootSetup& foot = setup_.feet[i];
  FootFigures& ff = f_.feet[i];
  FootTrack& tr = tracks_[i];
  const bool planned = !fc.released, touching = fc.contacts > 0;
  double rotation = 0.0;
  if (planned) {
    if (first_tick_ || !tr.planned) {
      ++ff.planned_contacts;
      tr.touched = false;
    }
    if (!first_tick_) {
      if (touching && !tr.touching) ++ff.touchdowns;
      if (!touching && tr.touching) ++ff.liftoffs;
    }
    if (touching) tr.touched = true;
    if (!touching && tr.touched) {  // a gap once the sole has touched in this phase
      if (tr.gap_start < 0.0) tr.gap_start = t;
      const double gap = t - tr.gap_start + dt;
      if (gap > setup_.max_contact_gap_s && gap - dt <= setup_.max_contact_gap_s)
        ++ff.long_gaps;  // once per gap, when it grows past the bound
      ff.max_contact_gap_s = std::max(ff.max_contact_gap_s, gap);
    } else {
      tr.gap_start = -1.0;
    }
    // Slip and rotation relative to the supporting surface (it moves on a platform).
    // Tangential only, in the sole's frame on the surface: sinking into MuJoCo's soft contact
    // is not slip.
    const Eigen::Isometry3d& X = fc.X_surface;
    const Eigen::Vector3d slip = (X.linear() * foot.R0_WS).transpose() * (fc.p_WS - X * foot.p0_WS);
    ff.max_slip_m = std::max(ff.max_slip_m, slip.head<2>().norm());
    rotation = logSO3(fc.R_WS * (X.linear() * foot.R0_WS).transpose()).norm();
    ff.max_rotation_rad = std::max(ff.max_rotation_rad, rotation);
    if (fc.wrench[2] >= setup_.loaded_fraction * setup_.weight_n &&
        t >= setup_.cop_margin_from_s - 1e-12) {
      const double margin = contact::copMargin(fc.wrench, foot.half_extents_m);
      if (std::isnan(ff.min_cop_margin_m) || margin < ff.min_cop_margin_m)
        ff.min_cop_margin_m = margin;
    }
  } else {
    tr.gap_start = -1.0;
  }
  tr.planned = planned;
  tr.touching = touching;
  // The friction ratio is judged on feet that carry at least 0.5 % of the weight: below that it
  // divides by MuJoCo's contact-softness residue (a released sole still rests with ~1 N while it
  // lifts off).
  if (fc.wrench[2] > 0.005 * setup_.weight_n) {
    const double ratio = fc.wrench.head<2>().norm() / fc.wrench[2];
    f_.max_friction_ratio = std::max(f_.max_friction_ratio, ratio);
    if (ratio > foot.friction) ++f_.friction_violations;
  }
  return rotation;
}

void RunMetrics::observe(const TickRecord& r) {
  const double t = r.t_s;
  const double dt = first_tick_ ? 0.0 : t - prev_t_;
  const double dev = (r.com_m - setup_.com0_m).norm();
  const double err = (r.com_m - r.com_ref_m).norm();
  f_.max_com_deviation_m = std::max(f_.max_com_deviation_m, dev);
  f_.final_com_deviation_m = dev;
  f_.max_com_error_m = std::max(f_.max_com_error_m, err);
  if (t > last_push_end_ && last_push_end_ > 0.0 && err > 0.005) {
    f_.recovery_time_s = t - last_push_end_;
  }
  f_.max_base_tilt_rad = std::max(f_.max_base_tilt_rad, r.base_tilt_rad);
  f_.min_base_height_m = std::min(f_.min_base_height_m, r.base_z_m);
  const double l_norm = r.momentum.head<3>().norm(), k_norm = r.momentum.tail<3>().norm();
  f_.max_linear_momentum_ns = std::max(f_.max_linear_momentum_ns, l_norm);
  f_.max_angular_momentum_nms = std::max(f_.max_angular_momentum_nms, k_norm);
  times_.push_back(t);
  linear_norms_.push_back(l_norm);
  angular_norms_.push_back(k_norm);
  swing_errors_.push_back(prev_swing_tracked_ ? prev_swing_error_ : std::nan(""));

  double foot_rot = 0.0;
  for (std::size_t i = 0; i < setup_.feet.size(); ++i) {
    foot_rot = std::max(foot_rot, observeFoot(i, r.feet[i], t, dt));
    f_.max_foot_slip_m = std::max(f_.max_foot_slip_m, f_.feet[i].max_slip_m);
  }
  f_.max_foot_rotation_rad = std::max(f_.max_foot_rotation_rad, foot_rot);
  foot_rotations_.push_back(foot_rot);
  f_.max_other_contacts = std::max(f_.max_other_contacts, r.other_contacts);
  f_.max_self_contacts = std::max(f_.max_self_contacts, r.self_contacts);
  if (setup_.swing_foot >= 0 && t >= setup_.swing_lifted_s &&
      r.feet[setup_.swing_foot].contacts > 0) {
    ++f_.swing_foot_contact_ticks;
  }
  if (!f_.fell &&
      (r.base_z_m < setup_.fall_height_fraction * setup_.base_z0_m || r.other_contacts > 0)) {
    f_.fell = true;
    f_.fall_time_s = t;
  }

  // At rest: |l|/m, |κ|/m and the judged joint speeds below their bounds.
  bool rest = setup_.mass_kg > 0.0 && l_norm / setup_.mass_kg < setup_.rest_linear_m_s &&
              k_norm / setup_.mass_kg < setup_.rest_angular_m2_s;
  for (Eigen::Index i = 0; rest && i < r.v_actuated_rad_s.size(); ++i) {
    const bool judged = setup_.rest_judged.empty() || setup_.rest_judged[i];
    if (judged && !(std::abs(r.v_actuated_rad_s[i]) < setup_.rest_joint_rad_s)) rest = false;
  }
  if (!rest) {
    rest_since_ = -1.0;
  } else if (rest_since_ < 0.0) {
    rest_since_ = t;
  }

  if (setup_.controller_report) {
    tick_times_.push_back(r.tick_us);
    solve_times_.push_back(r.solve_us);
    f_.max_hard_slack = std::max(f_.max_hard_slack, r.hard_slack);
    if (!r.controller_ok) {
      if (f_.fallback_ticks == 0) f_.first_fallback_reason = wbc::toString(r.fallback_reason);
      ++f_.fallback_ticks;
    }
    f_.max_com_error_m = std::max(f_.max_com_error_m, (r.com_m - r.com_ref_m).norm());
    const double el = r.momentum_rate_error.head<3>().norm();
    const double ea = r.momentum_rate_error.tail<3>().norm();
    sum_sq_linear_rate_error_ += el * el;
    sum_sq_angular_rate_error_ += ea * ea;
    f_.max_linear_rate_error_n = std::max(f_.max_linear_rate_error_n, el);
    f_.max_angular_rate_error_nm = std::max(f_.max_angular_rate_error_nm, ea);
    if (setup_.single_leg && r.swing_tracked) {
      f_.max_swing_error_m = std::max(f_.max_swing_error_m, r.swing_error_m);
    }
    f_.max_torque_ratio = std::max(f_.max_torque_ratio, r.torque_ratio_unclamped);
    if (r.torque_rows_at_limit > 0) ++f_.torque_saturation_ticks;
  } else {
    bool saturated = false;
    for (Eigen::Index i = 0; i < r.tau_nm.size(); ++i) {
      const double ratio = std::abs(r.tau_nm[i]) / setup_.torque_limits_nm[i];
      f_.max_torque_ratio = std::max(f_.max_torque_ratio, ratio);
      saturated = saturated || ratio >= 0.99;
    }
    if (saturated) ++f_.torque_saturation_ticks;
  }
  last_q_ = r.q_actuated_rad;
  if (setup_.posture_reference_at_s >= 0.0 && q_posture_.size() == 0 &&
      t >= setup_.posture_reference_at_s - 1e-9)
    q_posture_ = r.q_actuated_rad;
  prev_swing_tracked_ = r.swing_tracked;
  prev_swing_error_ = r.swing_error_m;
  prev_t_ = t;
  first_tick_ = false;
}

PushFigures RunMetrics::pushFigures(const PushWindow& p) const {
  // The momentum's peak and settling time (after the pulse, until |h_G| stays below 10 % of that
  // peak up to the next push; nan if it never does), and the swing foot's tracking error in the
  // 0.5 s before and the 1 s after.
  PushFigures pf;
  pf.push = p;
  const double end = p.start_s + p.duration_s;
  double next = setup_.duration_s + 1.0;  // the window ends at the next push
  for (const auto& o : setup_.pushes) {
    if (o.start_s > p.start_s) next = std::min(next, o.start_s);
  }
  double peak_l = 0.0, peak_k = 0.0, before = 0.0, after = 0.0, rotation = 0.0;
  for (std::size_t i = 0; i < times_.size(); ++i) {
    if (times_[i] >= p.start_s && times_[i] < next)
      rotation = std::max(rotation, foot_rotations_[i]);
    if (times_[i] >= p.start_s && times_[i] < end + 1.5) {
      peak_l = std::max(peak_l, linear_norms_[i]);
      peak_k = std::max(peak_k, angular_norms_[i]);
    }
    if (!std::isnan(swing_errors_[i])) {
      if (times_[i] >= p.start_s - 0.5 && times_[i] < p.start_s)
        before = std::max(before, swing_errors_[i]);
      if (times_[i] >= p.start_s && times_[i] < end + 1.0)
        after = std::max(after, swing_errors_[i]);
    }
  }
  double settled = std::nan("");
  for (std::size_t i = times_.size(); i-- > 0;) {
    if (times_[i] >= next) continue;
    if (times_[i] < end) break;
    if (linear_norms_[i] > 0.1 * peak_l || angular_norms_[i] > 0.1 * peak_k) {
      settled = i + 1 < times_.size() ? times_[i + 1] - end : std::nan("");
      break;
    }
  }
  pf.peak_linear_momentum_ns = peak_l;
  pf.peak_angular_momentum_nms = peak_k;
  pf.settling_time_s = settled;
  pf.max_foot_rotation_rad = rotation;
  pf.swing_error_before_m = before;
  pf.swing_error_after_m = after;
  return pf;
}

RunFigures RunMetrics::figures() const {
  RunFigures f = f_;
  if (setup_.controller_report) {
    f.solve_time = TimingSummary::of(solve_times_);
    f.controller_tick = TimingSummary::of(tick_times_);
    const double n = std::max<std::size_t>(1, tick_times_.size());
    f.rms_linear_rate_error_n = std::sqrt(sum_sq_linear_rate_error_ / n);
    f.rms_angular_rate_error_nm = std::sqrt(sum_sq_angular_rate_error_ / n);
  }
  for (const auto& p : setup_.pushes) f.pushes.push_back(pushFigures(p));
  for (const auto& ff : f.feet) {
    if (!std::isnan(ff.min_cop_margin_m) &&
        (std::isnan(f.min_cop_margin_m) || ff.min_cop_margin_m < f.min_cop_margin_m))
      f.min_cop_margin_m = ff.min_cop_margin_m;
    f.chatter_events += std::max(0, ff.touchdowns - ff.planned_contacts) +
                        std::max(0, ff.liftoffs - ff.planned_contacts) + ff.long_gaps;
  }
  // At rest after the last pulse (NaN while it still acts at the last tick).
  if (!setup_.pushes.empty() && rest_since_ >= 0.0 && !times_.empty() &&
      times_.back() >= last_push_end_) {
    f.rest_time_s = std::max(0.0, rest_since_ - last_push_end_);
  }
  for (const auto& pf : f.pushes) {
    f.swing_error_increase_m =
        std::max(f.swing_error_increase_m, pf.swing_error_after_m - pf.swing_error_before_m);
  }
  const Eigen::VectorXd& q_ref =
      setup_.posture_reference_at_s >= 0.0 ? q_posture_ : setup_.q_posture_rad;
  if (q_ref.size() > 0 && last_q_.size() == q_ref.size()) {
    for (Eigen::Index i = 0; i < last_q_.size(); ++i) {
      if (!setup_.posture_judged.empty() && !setup_.posture_judged[i]) continue;
      const double e = std::abs(last_q_[i] - q_ref[i]);
      if (e > f.posture_error_rad || !std::isfinite(e)) {
        f.posture_error_rad = e;
        f.posture_worst_joint =
            static_cast<std::size_t>(i) < setup_.joint_names.size() ? setup_.joint_names[i] : "";
      }
    }
  }
  f.criteria = evaluate(setup_.criteria, f);
  return f;
}

bool RunFigures::success() const {
  if (fell) return false;
  for (const auto& c : criteria)
    if (!c.pass) return false;
  return true;
}

std::string RunFigures::status() const {
  std::string s;
  auto add = [&](const std::string& what) { s += (s.empty() ? "failed: " : "; ") + what; };
  char buf[160];
  if (fell) {
    std::snprintf(buf, sizeof buf, "fell at %.3f s", fall_time_s);
    add(buf);
  }
  for (const auto& c : criteria) {
    if (c.pass || (c.criterion.name == "fell" && fell)) continue;
    std::snprintf(buf, sizeof buf, "%s = %.6g (needs %s %.6g)", c.criterion.name.c_str(), c.value,
                  std::string(toString(c.criterion.comparison)).c_str(), c.criterion.threshold);
    std::string what = buf;
    if (c.criterion.name == "fallback_ticks" && !first_fallback_reason.empty())
      what += ", first: " + std::string(first_fallback_reason);
    if (c.criterion.name == "posture_error_rad" && !posture_worst_joint.empty())
      what += ", worst: " + posture_worst_joint;
    add(what);
  }
  return s.empty() ? "ok" : s;
}

nlohmann::json RunMetrics::toJson(const RunInfo& info) const {
  return metricsJson(figures(), info);
}

namespace {

nlohmann::json timingJson(const TimingSummary& s) {
  return {{"median_us", s.median_us}, {"p99_us", s.p99_us}, {"max_us", s.max_us}, {"n", s.n}};
}

}  // namespace

nlohmann::json metricsJson(const RunFigures& f, const RunInfo& info) {
  nlohmann::json m;
  m["success"] = f.success();
  m["status"] = f.status();
  m["criteria"] = nlohmann::json::array();
  for (const auto& c : f.criteria) {
    m["criteria"].push_back({{"name", c.criterion.name},
                             {"value", c.value},
                             {"threshold", c.criterion.threshold},
                             {"comparison", std::string(toString(c.criterion.comparison))},
                             {"pass", c.pass}});
  }
  m["scenario"] = info.scenario;
  m["robot"] = info.robot;
  m["controller"] = info.controller;
  m["duration_s"] = info.duration_s;
  m["fall_time_s"] = f.fall_time_s;
  m["push_impulse_ns"] = info.push_impulse_ns;
  m["applied_impulse_ns"] = info.applied_impulse_ns;
  m["max_com_deviation_m"] = f.max_com_deviation_m;
  m["final_com_deviation_m"] = f.final_com_deviation_m;
  m["recovery_time_s"] = f.recovery_time_s;
  m["max_base_tilt_rad"] = f.max_base_tilt_rad;
  m["min_base_height_m"] = f.min_base_height_m;
  m["max_foot_slip_m"] = f.max_foot_slip_m;
  m["max_foot_rotation_rad"] = f.max_foot_rotation_rad;
  m["max_torque_ratio"] = f.max_torque_ratio;
  m["max_other_contacts"] = f.max_other_contacts;
  m["max_self_contacts"] = f.max_self_contacts;
  m["torque_saturation_ticks"] = f.torque_saturation_ticks;
  m["max_linear_momentum_ns"] = f.max_linear_momentum_ns;
  m["max_angular_momentum_nms"] = f.max_angular_momentum_nms;
  m["com_drift_m"] = f.max_com_error_m;
  m["cop_margin_m"] = f.min_cop_margin_m;
  m["chatter_events"] = f.chatter_events;
  m["rest_time_s"] = f.rest_time_s;
  m["posture_error_rad"] = f.posture_error_rad;
  m["posture_worst_joint"] = f.posture_worst_joint;
  m["feet"] = nlohmann::json::array();
  for (const auto& ff : f.feet) {
    m["feet"].push_back({{"name", ff.name},
                         {"min_cop_margin_m", ff.min_cop_margin_m},
                         {"max_rotation_rad", ff.max_rotation_rad},
                         {"max_slip_m", ff.max_slip_m},
                         {"planned_contacts", ff.planned_contacts},
                         {"touchdowns", ff.touchdowns},
                         {"liftoffs", ff.liftoffs},
                         {"max_contact_gap_s", ff.max_contact_gap_s}});
  }
  m["measured_friction_violations"] = f.friction_violations;
  m["max_friction_ratio"] = f.max_friction_ratio;
  if (f.controller_report) {
    m["max_com_error_m"] = f.max_com_error_m;
    m["fallback_ticks"] = f.fallback_ticks;
    m["first_fallback_reason"] = std::string(f.first_fallback_reason);
    m["max_hard_slack"] = f.max_hard_slack;
    m["rms_linear_rate_error_n"] = f.rms_linear_rate_error_n;
    m["max_linear_rate_error_n"] = f.max_linear_rate_error_n;
    m["rms_angular_rate_error_nm"] = f.rms_angular_rate_error_nm;
    m["max_angular_rate_error_nm"] = f.max_angular_rate_error_nm;
    m["solve_time"] = timingJson(f.solve_time);
    m["controller_tick"] = timingJson(f.controller_tick);
    if (f.single_leg) {
      m["max_swing_error_m"] = f.max_swing_error_m;
      m["swing_foot_contact_ticks"] = f.swing_foot_contact_ticks;
      m["swing_error_increase_m"] = f.swing_error_increase_m;
    }
    m["levels_at_end"] = info.levels_at_end.value_or(nlohmann::json::array());
  }
  for (const auto& pf : f.pushes) {
    const auto& p = pf.push;
    nlohmann::json pj = {{"body", p.body},
                         {"direction", {p.direction.x(), p.direction.y(), p.direction.z()}},
                         {"start_s", p.start_s},
                         {"impulse_ns", p.impulse_ns},
                         {"peak_linear_momentum_ns", pf.peak_linear_momentum_ns},
                         {"peak_angular_momentum_nms", pf.peak_angular_momentum_nms},
                         {"settling_time_s", pf.settling_time_s},
                         {"max_foot_rotation_rad", pf.max_foot_rotation_rad}};
    if (f.single_leg) {
      pj["swing_error_before_m"] = pf.swing_error_before_m;
      pj["swing_error_after_m"] = pf.swing_error_after_m;
    }
    m["pushes"].push_back(pj);
  }
  m["physics_integrator"] = info.physics_integrator;
  m["video"] = info.video;
  m["wall_time_s"] = info.wall_time_s;
  m["real_time_factor"] = info.duration_s / info.wall_time_s;
  m["wall_time_split"] = info.wall_time_split;
  return m;
}

}  // namespace mocca::scenario
