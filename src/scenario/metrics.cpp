#include "mocca/scenario/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "mocca/wbc/context.hpp"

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
  return r;
}

TimingSummary TimingSummary::of(std::vector<double> us) {
  TimingSummary s;
  std::sort(us.begin(), us.end());
  s.n = us.size();
  if (us.empty()) return s;
  auto at = [&](double p) {
    return us[std::min(us.size() - 1, static_cast<std::size_t>(p * us.size()))];
  };
  s.median_us = us[us.size() / 2];
  s.p99_us = at(0.99);
  s.max_us = at(1.0);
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
  momentum_norms_.reserve(n);
  swing_errors_.reserve(n);
  foot_rotations_.reserve(n);
  if (setup_.controller_report) {
    solve_times_.reserve(n);
    tick_times_.reserve(n);
  }
}

void RunMetrics::observe(const TickRecord& r) {
  const double t = r.t_s;
  const double dev = (r.com_m - setup_.com0_m).norm();
  f_.max_com_deviation_m = std::max(f_.max_com_deviation_m, dev);
  f_.final_com_deviation_m = dev;
  if (t > last_push_end_ && last_push_end_ > 0.0 && dev > 0.005) {
    f_.recovery_time_s = t - last_push_end_;
  }
  f_.max_base_tilt_rad = std::max(f_.max_base_tilt_rad, r.base_tilt_rad);
  f_.min_base_height_m = std::min(f_.min_base_height_m, r.base_z_m);
  const double h_norm = r.momentum.norm();
  f_.max_momentum_norm = std::max(f_.max_momentum_norm, h_norm);
  times_.push_back(t);
  momentum_norms_.push_back(h_norm);
  swing_errors_.push_back(prev_swing_tracked_ ? prev_swing_error_ : std::nan(""));

  // Measured contact quality of the feet that carry load.
  double foot_rot = 0.0;
  for (std::size_t i = 0; i < setup_.feet.size(); ++i) {
    const FootTick& fc = r.feet[i];
    const FootSetup& foot = setup_.feet[i];
    // CoP and friction ratio are judged on feet that carry at least 0.5 % of the weight: below
    // that they divide by MuJoCo's contact-softness residue (a sole released by the controller
    // still rests with ~1 N while it lifts off).
    const bool loaded = fc.wrench[2] > 0.005 * setup_.weight_n;
    if (!fc.released) {
      // Slip and rotation relative to the supporting surface (it moves on a platform).
      // Tangential only, in the sole's frame on the surface: sinking into MuJoCo's soft contact
      // is not slip.
      const Eigen::Isometry3d& X = fc.X_surface;
      const Eigen::Vector3d slip =
          (X.linear() * foot.R0_WS).transpose() * (fc.p_WS - X * foot.p0_WS);
      f_.max_foot_slip_m = std::max(f_.max_foot_slip_m, slip.head<2>().norm());
      foot_rot = std::max(foot_rot,
                          wbc::rotationLog(fc.R_WS * (X.linear() * foot.R0_WS).transpose()).norm());
    }
    if (!loaded) continue;
    const Eigen::Vector2d cop = fc.cop();
    const double excess = std::max(std::abs(cop.x()) - foot.half_extents_m.x(),
                                   std::abs(cop.y()) - foot.half_extents_m.y());
    f_.max_cop_excess_m = std::max(f_.max_cop_excess_m, excess);
    if (excess > 1e-3) ++f_.cop_violations;
    const double ratio = fc.wrench.head<2>().norm() / fc.wrench[2];
    f_.max_friction_ratio = std::max(f_.max_friction_ratio, ratio);
    if (ratio > foot.friction) ++f_.friction_violations;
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

  if (setup_.controller_report) {
    tick_times_.push_back(r.tick_us);
    solve_times_.push_back(r.solve_us);
    f_.max_hard_slack = std::max(f_.max_hard_slack, r.hard_slack);
    if (!r.controller_ok) ++f_.fallback_ticks;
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
  }
  for (Eigen::Index i = 0; i < r.tau_nm.size(); ++i) {
    f_.max_torque_ratio =
        std::max(f_.max_torque_ratio, std::abs(r.tau_nm[i]) / setup_.torque_limits_nm[i]);
  }
  prev_swing_tracked_ = r.swing_tracked;
  prev_swing_error_ = r.swing_error_m;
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
  double peak = 0.0, before = 0.0, after = 0.0, rotation = 0.0;
  for (std::size_t i = 0; i < times_.size(); ++i) {
    if (times_[i] >= p.start_s && times_[i] < next)
      rotation = std::max(rotation, foot_rotations_[i]);
    if (times_[i] >= p.start_s && times_[i] < end + 1.5) peak = std::max(peak, momentum_norms_[i]);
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
    if (momentum_norms_[i] > 0.1 * peak) {
      settled = i + 1 < times_.size() ? times_[i + 1] - end : std::nan("");
      break;
    }
  }
  pf.peak_momentum_norm = peak;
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
  return f;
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
  m["max_momentum_norm"] = f.max_momentum_norm;
  m["measured_cop_violations"] = f.cop_violations;
  m["max_cop_excess_m"] = f.max_cop_excess_m;
  m["measured_friction_violations"] = f.friction_violations;
  m["max_friction_ratio"] = f.max_friction_ratio;
  if (f.controller_report) {
    m["max_com_error_m"] = f.max_com_error_m;
    m["fallback_ticks"] = f.fallback_ticks;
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
    }
    m["levels_at_end"] = info.levels_at_end.value_or(nlohmann::json::array());
  }
  for (const auto& pf : f.pushes) {
    const auto& p = pf.push;
    nlohmann::json pj = {{"body", p.body},
                         {"direction", {p.direction.x(), p.direction.y(), p.direction.z()}},
                         {"start_s", p.start_s},
                         {"impulse_ns", p.impulse_ns},
                         {"peak_momentum_norm", pf.peak_momentum_norm},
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
