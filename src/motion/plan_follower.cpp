#include "mocca/motion/plan_follower.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "generator_common.hpp"
#include "mocca/centroidal/problem.hpp"
#include "mocca/common/error.hpp"
#include "mocca/motion/ramp.hpp"
#include "mocca/motion/standing.hpp"

namespace mocca::motion {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double angleOf(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
}

}  // namespace

PlanFollower::PlanFollower(const robot::RobotModel& model, ContactSlots slots,
                           const contact::ContactPlan& plan,
                           const centroidal::MomentumTrajectory& trajectory,
                           const std::vector<ObstacleBox>& obstacles, const robot::RobotData& d0,
                           const PlanFollowerParams& params)
    : model_(model),
      slots_(std::move(slots)),
      plan_(plan),
      trajectory_(trajectory),
      params_(params),
      clock_(params.max_hold_s),
      R_base0_(d0.rotation(model.baseFrame())),
      q_posture_(nominalPosture(model)),
      mass_(model.totalMass()) {
  const std::string file = plan.file.string();
  if (params_.events.weight <= 0.0)
    params_.events.weight = model.totalMass() * -model.gravity().z();
  params_.events.landing = params_.conform.enabled;
  if (!(params_.hold_recovery_s > 0.0) || !std::isfinite(params_.hold_recovery_s)) {
    throw InputError(file, "hold_recovery_s",
                     std::to_string(params_.hold_recovery_s) + ": must be positive");
  }
  const int n = slots_.size();
  // Slots ↔ effectors by name: every slot needs an effector and every effector a slot.
  effector_.assign(n, -1);
  for (int s = 0; s < n; ++s) {
    const std::string& name = model.frames()[slots_.frame[s]].name;
    for (std::size_t e = 0; e < plan.effectors.size(); ++e)
      if (plan.effectors[e].name == name) effector_[s] = static_cast<int>(e);
    if (effector_[s] < 0) {
      throw InputError(file, "effectors",
                       "no effector for the controller's contact '" + name + "'");
    }
  }
  for (std::size_t e = 0; e < plan.effectors.size(); ++e) {
    if (std::find(effector_.begin(), effector_.end(), static_cast<int>(e)) == effector_.end()) {
      throw InputError(file, "effectors[" + std::to_string(e) + "]",
                       "'" + plan.effectors[e].name + "' is not a contact of the controller");
    }
  }
  phase_of_.resize(n);
  outcomes_.resize(n);
  const auto& phases = trajectory_.phases();
  for (int s = 0; s < n; ++s) {
    const auto& eff = plan.effectors[effector_[s]];
    phase_of_[s].assign(eff.contacts.size(), -1);
    outcomes_[s].assign(eff.contacts.size(), ContactOutcome{});
    for (std::size_t j = 0; j < phases.size(); ++j) {
      if (phases[j].effector != effector_[s]) continue;
      if (phases[j].contact < 0 || phases[j].contact >= static_cast<int>(eff.contacts.size())) {
        throw InputError(
            file, "effectors",
            "the trajectory's phase " + phases[j].name + " is not a contact of the plan");
      }
      phase_of_[s][phases[j].contact] = static_cast<int>(j);
    }
    for (std::size_t k = 0; k < eff.contacts.size(); ++k) {
      if (phase_of_[s][k] < 0) {
        throw InputError(file, "effectors",
                         eff.name + "[" + std::to_string(k) + "] has no phase in the trajectory");
      }
    }
  }
  for (int s = 0; s < n; ++s) {
    trackers_.emplace_back(params_.events);
    SwingParams sp = params_.swing;
    sp.sole_half_extents = model.frames()[slots_.frame[s]].half_extents;
    swings_.emplace_back(sp, obstacles);
    conformers_.emplace_back(params_.conform, params_.events.weight);
    state_.push_back(SlotState{});
    const auto& eff = plan.effectors[effector_[s]];
    const bool standing = !eff.contacts.empty() && eff.contacts[0].t_start <= 0.0;
    trackers_[s].reset(standing ? ContactPhaseState::kLoaded : ContactPhaseState::kSwing, 0);
    if (standing) {
      ContactOutcome& o = outcomes_[s][0];
      o.reached = true;
      o.position_error_m = (d0.position(slots_.frame[s]) - eff.contacts[0].surface.p_WC).norm();
      o.angle_error_rad =
          angleOf(eff.contacts[0].surface.R_WC.transpose() * d0.rotation(slots_.frame[s]));
    }
  }
  events_.assign(n, ContactEvent::kNone);
  clock_.reset(0.0, 0.0);
  yaw0_ = centroidal::supportYaw(phases, 0.0);
}

MotionOutput PlanFollower::makeOutput() const {
  return makeMotionOutput(model_, slots_.size(), R_base0_);
}

int PlanFollower::phaseOf(int slot, int k) const {
  if (k < 0 || k >= static_cast<int>(phase_of_[slot].size())) return -1;
  return phase_of_[slot][k];
}

// The plan's numbers for contact k of a slot at plan time tp. A contact that lasts to the plan's
// end never ends (the robot stays on it after the plan).
PlannedContact PlanFollower::planned(int slot, int k, double tp) const {
  PlannedContact pc;
  const auto& eff = plan_.effectors[effector_[slot]];
  if (k < 0 || k >= static_cast<int>(eff.contacts.size())) {
    pc.exists = false;
    return pc;
  }
  const contact::Contact& c = eff.contacts[k];
  const double T = duration();
  pc.t_start = c.t_start;
  pc.t_end = c.t_end >= T - 1e-9 ? kInf : c.t_end;
  pc.p_WC = c.surface.p_WC;
  pc.R_WC = c.surface.R_WC;
  // A contact a re-plan dropped (it had ended) has no phase: its planned force is zero.
  const int j = phaseOf(slot, k);
  pc.fz = j < 0 ? 0.0
                : trajectory_.wrench(j, std::clamp(tp - t_traj0_, 0.0, trajectory_.duration()))(2);
  return pc;
}

// x* and ḣ* at tp (clamped to the plan), and u* per measured-active slot: the plan's wrench of
// the slot's active phase, rotated from its contact frame into the measured sole frame; it is
// also the slot's preferred wrench.
void PlanFollower::momentumReference(double tp, double t, MotionOutput* out) {
  const double tq = std::clamp(tp - t_traj0_, 0.0, trajectory_.duration());
  auto& ref = out->momentum;
  ref.state = trajectory_.state(tq);
  const centroidal::MomentumRate rate = trajectory_.rate(tq, ref.state);
  const auto& phases = trajectory_.phases();
  ref.rate << rate.l_dot, rate.kappa_dot;
  Eigen::Vector3d dr, dv, da;
  holdOffset(t, ref.state, rate.l_dot / mass_, &dr, &dv, &da);
  ref.state.r += dr;
  ref.state.l += mass_ * dv;
  ref.rate.head<3>() += mass_ * da;
  for (auto& u : ref.wrench_C) u.setZero();
  for (int s = 0; s < slots_.size(); ++s) {
    auto& cr = out->refs.contacts[s];
    cr.has_preferred = false;
    cr.preferred.setZero();
    if (!out->contacts[s].active) continue;
    const int j = trajectory_.activePhase(effector_[s], tq);
    // An early touchdown's floor (ContactTracker::lastFloor): the sole is preferred to carry at
    // least that, the extra force at the sole centre.
    const double floor = trackers_[s].lastFloor();
    if (j < 0) {
      if (floor > 0.0) {
        cr.preferred(2) = floor;
        cr.has_preferred = true;
      }
      continue;
    }
    const Eigen::Matrix3d R_SC = out->contacts[s].surface.R_WC.transpose() * phases[j].surface.R_WC;
    const Vector6 w = trajectory_.wrench(j, tq);
    ref.wrench_C[s].head<3>() = R_SC * w.head<3>();
    ref.wrench_C[s].tail<3>() = R_SC * w.tail<3>();
    cr.preferred = ref.wrench_C[s];
    cr.has_preferred = true;
    // The preferred CoP (p_x = −τ_y/f_z, p_y = τ_x/f_z) kept preferred_cop_margin inside the sole.
    const Eigen::Vector2d& h = model_.frames()[slots_.frame[s]].half_extents;
    const double fz = std::max(0.0, cr.preferred(2));
    const double ty = std::max(0.0, h.x() - params_.preferred_cop_margin) * fz;
    const double tx = std::max(0.0, h.y() - params_.preferred_cop_margin) * fz;
    cr.preferred(3) = std::clamp(cr.preferred(3), -tx, tx);
    cr.preferred(4) = std::clamp(cr.preferred(4), -ty, ty);
    cr.preferred(2) = std::max(cr.preferred(2), floor);
  }
}

namespace {

// The quintic from (x0, v0, a0) at s = 0 to rest at zero at s = T: value, first and second
// derivative at s (clamped to [0, T]).
void quinticToRest(const Eigen::Vector3d& x0, const Eigen::Vector3d& v0, const Eigen::Vector3d& a0,
                   double T, double s, Eigen::Vector3d* x, Eigen::Vector3d* v, Eigen::Vector3d* a) {
  s = std::clamp(s, 0.0, T);
  const Eigen::Vector3d c2 = 0.5 * a0;
  const Eigen::Vector3d c3 = (-10.0 * x0 - 6.0 * T * v0 - 1.5 * T * T * a0) / (T * T * T);
  const Eigen::Vector3d c4 = (15.0 * x0 + 8.0 * T * v0 + 1.5 * T * T * a0) / (T * T * T * T);
  const Eigen::Vector3d c5 = (-6.0 * x0 - 3.0 * T * v0 - 0.5 * T * T * a0) / (T * T * T * T * T);
  *x = x0 + s * (v0 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
  *v = v0 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)));
  *a = 2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5));
}

}  // namespace

// While the plan clock is held (a late touchdown awaited), the plan stands still at its held
// time t_h but the robot does not: it goes on with the plan's velocity there, its stance foot
// pushing as planned at t_h. The CoM reference follows that motion, r*(t_h) + v* τ + a* τ²/2
// (τ the hold so far, v*, a* the plan's at t_h), rather than a point the CoM has passed. Once the
// foot has touched down the plan goes on from t_h and the offset returns to zero over
// hold_recovery_s (C², from its value, rate and acceleration then).
void PlanFollower::holdOffset(double t, const centroidal::MomentumState& x,
                              const Eigen::Vector3d& a, Eigen::Vector3d* dr, Eigen::Vector3d* dv,
                              Eigen::Vector3d* da) {
  const double T = params_.hold_recovery_s;
  Eigen::Vector3d rx = Eigen::Vector3d::Zero(), rv = Eigen::Vector3d::Zero(),
                  ra = Eigen::Vector3d::Zero();
  if (t_off0_ >= 0.0) {
    quinticToRest(off_x0_, off_v0_, off_a0_, T, t - t_off0_, &rx, &rv, &ra);
    if (t - t_off0_ >= T) t_off0_ = -1.0;
  }
  if (clock_.held()) {
    const double tau = clock_.holdDuration();
    const Eigen::Vector3d v = x.l / mass_;
    *dr = rx + v * tau + 0.5 * a * tau * tau;
    *dv = rv + a * tau;
    *da = ra;
    was_held_ = true;
    // The offset at this tick, where its return starts once the hold ends.
    off_x0_ = *dr;
    off_v0_ = *dv;
    off_a0_ = *da;
    return;
  }
  if (was_held_) {  // the hold ended at this tick: the offset starts its return
    was_held_ = false;
    t_off0_ = t;
    quinticToRest(off_x0_, off_v0_, off_a0_, T, 0.0, &rx, &rv, &ra);
  }
  *dr = rx;
  *dv = rv;
  *da = ra;
}

void PlanFollower::handleEvent(int slot, const ContactStatus& st, double t, double tp,
                               MotionOutput* out) {
  SlotState& ss = state_[slot];
  switch (st.event) {
    case ContactEvent::kLiftoff: {
      const PlannedContact next = planned(slot, trackers_[slot].contact(), tp);
      ss.holding = false;
      ss.swing_planned = next.exists;
      if (!next.exists) {
        ss.holding = true;
        ss.p_hold = st.p_event;
        ss.R_hold = st.R_event;
        break;
      }
      const auto status = swings_[slot].plan(t, st.p_event, st.R_event, t + (next.t_start - tp),
                                             next.p_WC, next.R_WC);
      if (status == SwingTrajectory::Status::kRetimed) ++retimed_;
      if (status == SwingTrajectory::Status::kClearanceNotMet) ++clearance_short_;
      if (status == SwingTrajectory::Status::kInvalid) out->failure = "swing could not be planned";
      break;
    }
    case ContactEvent::kTouchdown:
    case ContactEvent::kStumble: {
      const int k = trackers_[slot].contact();
      if (k >= 0 && k < static_cast<int>(outcomes_[slot].size())) {
        const contact::Contact& c = plan_.effectors[effector_[slot]].contacts[k];
        ContactOutcome& o = outcomes_[slot][k];
        o.stumbled = st.event == ContactEvent::kStumble;
        o.reached = !o.stumbled;
        o.p_C = c.surface.R_WC.transpose() * (st.p_event - c.surface.p_WC);
        o.rotation_C = logSO3(c.surface.R_WC.transpose() * st.R_event);
        o.t_touchdown = st.t_event;
        o.offset_s = st.touchdown_offset;
        o.position_error_m = (st.p_event - c.surface.p_WC).norm();
        o.angle_error_rad = angleOf(c.surface.R_WC.transpose() * st.R_event);
      }
      if (st.event == ContactEvent::kStumble) {
        out->failure = "stumble: a foot touched down off its target surface";
        break;
      }
      ss.swing_planned = false;
      ss.holding = false;
      conformers_[slot].start(t, st.p_event, st.R_event,
                              model_.frames()[slots_.frame[slot]].half_extents);
      break;
    }
    case ContactEvent::kNone:
      break;
  }
}

// The slot's swing references: none while active; the planned swing after a lift-off (a missed
// step fails the run); between the plan's contact end and the detected lift-off the sole's pose
// when it became inactive, at rest.
void PlanFollower::swingReference(int slot, const ContactStatus& st, const robot::RobotData& data,
                                  double t, MotionOutput* out) {
  SlotState& ss = state_[slot];
  auto& cr = out->refs.contacts[slot];
  cr.V_swing.setZero();
  cr.A_swing.setZero();
  if (st.active) {
    cr.has_swing = false;
    ss.holding = false;
    return;
  }
  cr.has_swing = true;
  if (ss.swing_planned) {
    SwingSample s;
    swings_[slot].evaluate(t, s);
    cr.p_swing = s.p_W;
    cr.R_swing = s.R_W;
    cr.V_swing = s.V_W;
    cr.A_swing = s.A_W;
    out->swing_tracked = true;
    out->swing_error_m =
        std::max(out->swing_error_m, (data.position(slots_.frame[slot]) - s.p_W).norm());
    if (trackers_[slot].awaitingTouchdown() && swings_[slot].missed(t)) {
      out->failure = "missed step: no touchdown by the swing's hold time";
    }
    return;
  }
  if (!ss.holding) {
    ss.holding = true;
    ss.p_hold = data.position(slots_.frame[slot]);
    ss.R_hold = data.rotation(slots_.frame[slot]);
  }
  cr.p_swing = ss.p_hold;
  cr.R_swing = ss.R_hold;
}

// The compliant touchdown of an active slot: the conformer turns the contact's target (composed
// into the surface motion) until the sole settles; the settled pose is the contact's outcome.
void PlanFollower::conform(int slot, const ContactStatus& st, const Vector6& wrench_S,
                           const robot::RobotData& data, double t, MotionOutput* out) {
  SoleConformer& c = conformers_[slot];
  if (!st.active) {
    c.stop();
    return;
  }
  const int f = slots_.frame[slot];
  bool settled = false;
  if (c.conforming() && st.state == ContactPhaseState::kUnloading) {
    // The contact fades out before the sole settled: it holds where it is.
    c.finish(data.position(f), data.rotation(f));
    settled = true;
  } else if (c.conforming() && st.event != ContactEvent::kTouchdown) {
    settled = c.update(t, wrench_S, data.position(f), data.rotation(f), data.twist(f));
    // An early touchdown (ContactEventParams::early_floor_fraction): the sole has rested on the
    // surface at the floor's force since its touchdown, its CoP where the controller put it (the
    // plan's corner), not where the surface tilts it. At rest once the plan's contact starts, it
    // has settled: turning it on that CoP would rock it as the plan loads it.
    const int k = trackers_[slot].contact();
    const auto& contacts = plan_.effectors[effector_[slot]].contacts;
    const Vector6& V = data.twist(f);
    if (!settled && k >= 0 && k < static_cast<int>(contacts.size()) &&
        outcomes_[slot][k].offset_s < 0.0 && t_plan_ >= contacts[k].t_start &&
        V.head<3>().norm() <= params_.conform.rest_speed &&
        V.tail<3>().norm() <= params_.conform.rest_rate) {
      c.finish(data.position(f), data.rotation(f));
      settled = true;
    }
  }
  if (settled) {
    trackers_[slot].settle();
    const int k = trackers_[slot].contact();
    if (k >= 0 && k < static_cast<int>(outcomes_[slot].size())) {
      const contact::ContactSurface& cs = plan_.effectors[effector_[slot]].contacts[k].surface;
      ContactOutcome& o = outcomes_[slot][k];
      const Eigen::Matrix3d R = c.targetRotation();
      o.p_C = cs.R_WC.transpose() * (c.targetPosition() - cs.p_WC);
      o.rotation_C = logSO3(cs.R_WC.transpose() * R);
      o.position_error_m = (c.targetPosition() - cs.p_WC).norm();
      o.angle_error_rad = angleOf(cs.R_WC.transpose() * R);
      o.t_settled = t;
      o.conform_angle_rad = logSO3(c.displacement().linear()).norm();
    }
  }
  auto& cr = out->refs.contacts[slot];
  cr.X_surface = c.displacement() * cr.X_surface;
  cr.V_surface += c.twist();
  cr.A_surface += c.acceleration();
}

void PlanFollower::update(const robot::SensorSnapshot& sensors, const robot::RobotData& data,
                          std::span<const SupportMotion> support, MotionOutput* out) {
  const double t = sensors.time;
  out->failure = nullptr;
  out->swing_error_m = 0.0;
  out->swing_tracked = false;
  detail::copySupport(support, &out->refs);
  const int n = slots_.size();
  double hold_at = kInf;
  for (int s = 0; s < n; ++s) {
    const int k = trackers_[s].contact();
    if (trackers_[s].awaitingTouchdown() && k < static_cast<int>(phase_of_[s].size())) {
      hold_at = std::min(hold_at, plan_.effectors[effector_[s]].contacts[k].t_start);
    }
  }
  const double tp = clock_.update(t, hold_at);
  t_plan_ = tp;
  if (clock_.replanRequested()) out->failure = "late touchdown: the plan held beyond max_hold_s";
  for (int s = 0; s < n; ++s) {
    const PlannedContact pc = planned(s, trackers_[s].contact(), tp);
    const int foot = slots_.foot[s];
    const Vector6 wrench = foot < static_cast<int>(sensors.feet.size())
                               ? sensors.feet[foot].wrench_S
                               : Vector6::Zero();
    const ContactStatus st = trackers_[s].update(t, tp, wrench, data.position(slots_.frame[s]),
                                                 data.rotation(slots_.frame[s]), pc);
    handleEvent(s, st, t, tp, out);
    events_[s] = st.event;
    auto& cr = out->refs.contacts[s];
    cr.active = st.active;
    cr.max_normal_force = st.max_normal_force;
    // The surface the sole is on or heading to (the tracker's contact).
    const int kc = std::min(trackers_[s].contact(), static_cast<int>(phase_of_[s].size()) - 1);
    cr.friction = kc >= 0 ? params_.friction_fraction *
                                plan_.effectors[effector_[s]].contacts[kc].surface.friction
                          : 0.0;
    cr.cop_margin = params_.cop_margin;
    conform(s, st, wrench, data, t, out);
    swingReference(s, st, data, t, out);
  }
  // Double support: the stance soles' CoP kept further inside.
  int active = 0;
  for (int s = 0; s < n; ++s) active += out->refs.contacts[s].active ? 1 : 0;
  if (active >= 2) {
    for (int s = 0; s < n; ++s) {
      if (trackers_[s].state() != ContactPhaseState::kLoaded) continue;
      auto& cr = out->refs.contacts[s];
      cr.cop_margin = std::max(cr.cop_margin, params_.double_support_cop_margin);
    }
  }
  detail::measureContacts(model_, slots_, data, out);
  momentumReference(tp, t, out);
  const double yaw = centroidal::supportYaw(trajectory_.phases(),
                                            std::clamp(tp - t_traj0_, 0.0, trajectory_.duration()));
  out->refs.R_base =
      Eigen::AngleAxisd(yaw - yaw0_, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_base0_;
  out->refs.w_base.setZero();
  out->refs.q_posture = q_posture_;
}

bool PlanFollower::replaceTrajectory(centroidal::MomentumTrajectory* trajectory, double t_start,
                                     const ContactMove& move, double t) {
  // centroidal::cutPlan's rule: the contacts ending at or before t_start are dropped.
  constexpr double kEps = 1e-9;  // [s]
  const auto& phases = trajectory->phases();
  std::size_t expected = 0;
  for (int s = 0; s < slots_.size(); ++s) {
    const auto& contacts = plan_.effectors[effector_[s]].contacts;
    for (const auto& c : contacts) expected += c.t_end > t_start + kEps ? 1 : 0;
  }
  if (phases.size() != expected) return false;
  for (const auto& ph : phases) {
    if (ph.effector < 0 || ph.effector >= static_cast<int>(plan_.effectors.size())) return false;
  }
  // Per slot: the number of dropped contacts d, then phase j of contact c ↔ plan contact c + d.
  // Checked in full before anything is written.
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1 && move.effector >= 0 && !moveContact(move, t)) return false;
    for (int s = 0; s < slots_.size(); ++s) {
      const auto& contacts = plan_.effectors[effector_[s]].contacts;
      int dropped = 0;
      for (const auto& c : contacts) dropped += c.t_end > t_start + kEps ? 0 : 1;
      if (pass == 1) {
        for (auto& j : phase_of_[s]) j = -1;
      }
      for (std::size_t j = 0; j < phases.size(); ++j) {
        if (phases[j].effector != effector_[s]) continue;
        const int k = phases[j].contact + dropped;
        if (k < 0 || k >= static_cast<int>(contacts.size())) return false;
        if (pass == 1) phase_of_[s][k] = static_cast<int>(j);
      }
    }
  }
  std::swap(trajectory_, *trajectory);
  t_traj0_ = t_start;
  return true;
}

// The step adjustment's move (replaceTrajectory): the slot must be in swing towards the contact.
bool PlanFollower::moveContact(const ContactMove& move, double t) {
  if (move.effector < 0 || move.effector >= static_cast<int>(plan_.effectors.size())) return false;
  auto& contacts = plan_.effectors[move.effector].contacts;
  if (move.contact < 0 || move.contact >= static_cast<int>(contacts.size())) return false;
  for (int s = 0; s < slots_.size(); ++s) {
    if (effector_[s] != move.effector) continue;
    if (!trackers_[s].awaitingTouchdown() || trackers_[s].contact() != move.contact ||
        !state_[s].swing_planned) {
      return false;
    }
    if (!swings_[s].retarget(t, move.p_WC)) return false;
    contacts[move.contact].surface.p_WC = move.p_WC;
    return true;
  }
  return false;
}

}  // namespace mocca::motion
