#include "mocca/motion/replanner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "mocca/centroidal/problem.hpp"

namespace mocca::motion {

namespace {
constexpr double kTimeEps = 1e-7;  // [s], well below a control tick

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Replanner::Replanner(contact::ContactPlan plan, centroidal::PlannerParameters params,
                     const ReplanParams& replan, std::optional<feedback::LqrCost> lqr,
                     const feedback::CopBound& lqr_cop_bound)
    : plan_(std::move(plan)),
      params_(std::move(params)),
      replan_(replan),
      lqr_(std::move(lqr)),
      lqr_cop_bound_(lqr_cop_bound),
      reference_(std::make_shared<const centroidal::CentroidalReference>(
          plan_, params_.mass, params_.nominal_com_height, params_.reference_smoothing)) {
  next_rate_t_ = replan_.rate_hz > 0.0 ? 1.0 / replan_.rate_hz : 0.0;
  leg_of_.assign(plan_.effectors.size(), -1);
  for (std::size_t e = 0; e < plan_.effectors.size(); ++e) {
    for (std::size_t i = 0; i < params_.legs.size(); ++i)
      if (params_.legs[i].effector == plan_.effectors[e].name) leg_of_[e] = static_cast<int>(i);
  }
  level_ = levelPlan(plan_, replan_.step);
  if (replan_.threaded) worker_ = std::thread([this] { workerLoop(); });
}

Replanner::~Replanner() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

// The plan of the cut of `base` at the job's τ, tracking `reference` (in the worker, or in the
// caller's thread when not threaded).
centroidal::PlanResult Replanner::planCut(
    const Job& job, const contact::ContactPlan& base,
    const std::shared_ptr<const centroidal::CentroidalReference>& reference) const {
  contact::ContactPlan cut = centroidal::cutPlan(base, job.t_cut);
  // The soles shrunk by the controller's CoP margin (ReplanParams::cop_margin_m; at least a
  // quarter of each half-extent is kept).
  for (auto& e : cut.effectors) {
    for (auto& c : e.contacts) {
      const Eigen::Array2d half = c.surface.half_extents.array();
      c.surface.half_extents = (half - replan_.cop_margin_m).max(0.25 * half).matrix();
    }
  }
  centroidal::PlannerParameters p = params_;
  p.initial.state = job.x0;
  p.initial.soft = replan_.soft_initial_state;
  p.initial.com_weight = replan_.com_weight;
  p.initial.linear_momentum_weight = replan_.linear_momentum_weight;
  p.initial.angular_momentum_weight = replan_.angular_momentum_weight;
  // The contacts in progress start from the current plan's wrenches at τ.
  for (std::size_t e = 0; e < cut.effectors.size(); ++e) {
    const auto& contacts = cut.effectors[e].contacts;
    if (contacts.empty() || contacts[0].t_start > 0.0) continue;
    const int j = job.warm->activePhase(static_cast<int>(e), job.warm_offset);
    if (j < 0) continue;
    p.initial.wrenches.push_back({static_cast<int>(e), 0, job.warm->wrench(j, job.warm_offset)});
  }
  p.reference = reference;
  p.reference_offset = job.t_cut;
  centroidal::PlanOptions opt;
  opt.warm_start = job.warm;
  opt.warm_start_offset = job.warm_offset;
  return centroidal::planMomentum(cut, p, opt);
}

// The job's plan (in the worker, or in the caller's thread when not threaded), with the step
// adjustment's move when the job has a candidate.
void Replanner::solve(Job* job) const {
  job->result = centroidal::PlanResult{};  // frees the previous job's (the replaced plan's)
  job->law.reset();
  job->lqr_ms = 0.0;
  job->reference.reset();  // frees the reference an install replaced
  job->move = ContactMove{};
  const StepCandidate& sc = job->step;
  bool planned = false;
  Eigen::Vector3d p_WC;
  if (sc.effector >= 0 && adjustStep(plan_, sc.effector, sc.contact, sc.shift, sc.hip,
                                     sc.max_hip_distance, replan_.step, &p_WC)) {
    job->move = {.effector = sc.effector, .contact = sc.contact, .p_WC = p_WC};
    contact::ContactPlan moved = plan_;
    moved.effectors[sc.effector].contacts[sc.contact].surface.p_WC = p_WC;
    if (replan_.step.rebuild_reference) {
      job->reference = std::make_shared<const centroidal::CentroidalReference>(
          moved, params_.mass, params_.nominal_com_height, params_.reference_smoothing);
    }
    job->result = planCut(*job, moved, job->reference ? job->reference : reference_);
    planned = true;
  }
  if (!planned) job->result = planCut(*job, plan_, reference_);
  if (job->result.success && lqr_) {
    const auto t0 = std::chrono::steady_clock::now();
    job->law = std::make_unique<feedback::TimeVaryingLqr>(
        job->result.trajectory, *lqr_, feedback::TimeVaryingOptions{}, lqr_cop_bound_);
    job->lqr_ms = msSince(t0);
  }
}

void Replanner::workerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return start_ || quit_; });
    if (quit_) return;
    start_ = false;
    lock.unlock();
    try {
      solve(&job_);
    } catch (...) {  // an InputError of the cut plan: a failed re-plan
      job_.result.success = false;
      job_.law.reset();
    }
    lock.lock();
    done_ = true;
    cv_.notify_all();
  }
}

void Replanner::install(double t, PlanFollower* follower,
                        std::unique_ptr<feedback::MomentumFeedback>* law) {
  const auto t0 = std::chrono::steady_clock::now();
  if (replan_.threaded) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return done_; });
    done_ = false;
  } else {
    try {
      solve(&job_);
    } catch (...) {
      job_.result.success = false;
    }
  }
  stats_.wait_ms_total += msSince(t0);
  pending_ = false;
  centroidal::PlanResult& r = job_.result;
  const double solve_ms = r.solve_time_ms + r.setup_time_ms;
  stats_.solve_ms_total += solve_ms;
  stats_.solve_ms_max = std::max(stats_.solve_ms_max, solve_ms);
  stats_.lqr_ms_total += job_.lqr_ms;
  stats_.lqr_ms_max = std::max(stats_.lqr_ms_max, job_.lqr_ms);
  bool ok = r.success && (!lqr_ || job_.law != nullptr);
  bool mismatch = false;
  if (ok) {
    const centroidal::MomentumTrajectory& old = follower->trajectory();
    const centroidal::MomentumState a =
        old.state(std::clamp(job_.t_cut - follower->trajectoryStart(), 0.0, old.duration()));
    const centroidal::MomentumState b = r.trajectory.state(0.0);
    ok = follower->replaceTrajectory(&r.trajectory, job_.t_cut, job_.move, t);
    mismatch = !ok;
    if (ok && job_.move.effector >= 0) {
      Eigen::Vector3d& p =
          plan_.effectors[job_.move.effector].contacts[job_.move.contact].surface.p_WC;
      stats_.max_step_shift_m = std::max(stats_.max_step_shift_m, (job_.move.p_WC - p).norm());
      ++stats_.steps_moved;
      p = job_.move.p_WC;
      if (job_.reference) std::swap(reference_, job_.reference);  // the old one freed by the worker
    }
    if (ok) {
      stats_.max_com_jump_m = std::max(stats_.max_com_jump_m, (a.r - b.r).norm());
      stats_.max_momentum_jump_ns = std::max(stats_.max_momentum_jump_ns, (a.l - b.l).norm());
      if (lqr_) std::swap(*law, job_.law);  // the old law is freed by the next solve
      ++stats_.installed;
    }
  }
  if (!ok) {
    if (stats_.failed < ReplanStats::kMaxFailures) {
      stats_.failures[stats_.failed] = {
          .t_request_s = job_.t_request, .status = r.status, .mismatch = mismatch};
    }
    ++stats_.failed;
  }
}

void Replanner::beforeUpdate(double t, PlanFollower* follower,
                             std::unique_ptr<feedback::MomentumFeedback>* law) {
  if (pending_ && t + kTimeEps >= job_.t_switch) install(t, follower, law);
}

void Replanner::afterUpdate(double t, const centroidal::MomentumState& x,
                            const PlanFollower& follower) {
  for (int s = 0; s < follower.slots().size(); ++s) {
    const ContactEvent e = follower.lastEvent(s);
    if (replan_.at_touchdown && e == ContactEvent::kTouchdown) due_touchdown_ = event_due_ = true;
    if (replan_.at_liftoff && e == ContactEvent::kLiftoff) due_liftoff_ = event_due_ = true;
  }
  if (replan_.rate_hz > 0.0 && t + kTimeEps >= next_rate_t_) {
    rate_due_ = true;
    while (t + kTimeEps >= next_rate_t_) next_rate_t_ += 1.0 / replan_.rate_hz;
  }
  const centroidal::MomentumTrajectory& traj = follower.trajectory();
  const double t0 = follower.trajectoryStart(), T = traj.duration();
  const centroidal::MomentumState a = traj.state(std::clamp(follower.planTime() - t0, 0.0, T));
  // A disturbance: the measured CoM velocity this far off the plan's.
  if (replan_.error_velocity_mps > 0.0 && !pending_ &&
      (x.l - a.l).norm() > replan_.error_velocity_mps * traj.mass()) {
    error_due_ = true;
  }
  if (!(event_due_ || rate_due_ || error_due_) || pending_ || follower.clockHeld()) return;
  const double tau = follower.planTime() + replan_.delay_s;
  const bool enough_left = tau + replan_.min_remaining_s <= follower.duration();
  if (enough_left) {
    // The prediction (header): x̂ = x_k + (x*(τ) − x*(t_p)) + (l_k − l*(t_p)) Δ / m on r.
    const centroidal::MomentumState b = traj.state(std::clamp(tau - t0, 0.0, T));
    job_.x0.r = x.r + (b.r - a.r) + (x.l - a.l) * (replan_.delay_s / traj.mass());
    job_.x0.l = x.l + (b.l - a.l);
    job_.x0.kappa = replan_.measured_angular_momentum || error_due_
                        ? Eigen::Vector3d(x.kappa + (b.kappa - a.kappa))
                        : b.kappa;
    job_.step = error_due_ && replan_.step.enabled && level_
                    ? stepCandidate(t + replan_.delay_s, tau, x.l - a.l, follower)
                    : StepCandidate{};
    job_.t_request = t;
    job_.t_switch = t + replan_.delay_s;
    job_.t_cut = tau;
    job_.warm = &traj;
    job_.warm_offset = tau - t0;
    pending_ = true;
    ++stats_.requested;
    stats_.at_touchdown += due_touchdown_ ? 1 : 0;
    stats_.at_liftoff += due_liftoff_ ? 1 : 0;
    stats_.at_rate += rate_due_ ? 1 : 0;
    stats_.at_error += error_due_ ? 1 : 0;
    if (replan_.threaded) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        start_ = true;
      }
      cv_.notify_all();
    }
  }
  event_due_ = rate_due_ = error_due_ = due_touchdown_ = due_liftoff_ = false;
}

// The candidate for a step adjustment (step_adjustment.hpp): the swinging foot's next contact,
// when its swing is planned, its contact starts after τ and the swing's descent starts at least
// min_lead_s after the switch. The hip point is the current plan's at the contact's touchdown.
Replanner::StepCandidate Replanner::stepCandidate(double t_switch, double tau,
                                                  const Eigen::Vector3d& l_error,
                                                  const PlanFollower& follower) const {
  const centroidal::MomentumTrajectory& traj = follower.trajectory();
  const Eigen::Vector3d shift =
      capturePointShift(l_error, traj.mass(), params_.nominal_com_height, -params_.gravity.z());
  for (int s = 0; s < follower.slots().size(); ++s) {
    const int e = follower.effectorOf(s);
    const int k = follower.tracker(s).contact();
    if (!follower.tracker(s).awaitingTouchdown() || leg_of_[e] < 0) continue;
    if (k < 0 || k >= static_cast<int>(plan_.effectors[e].contacts.size())) continue;
    const contact::Contact& c = plan_.effectors[e].contacts[k];
    const SwingTrajectory& swing = follower.swing(s);
    if (c.t_start <= tau || swing.status() == SwingTrajectory::Status::kInvalid) continue;
    if (swing.descentStartTime() - t_switch <
        std::max(replan_.step.min_lead_s, SwingTrajectory::kMinRetargetTime)) {
      continue;
    }
    const double tq = std::clamp(c.t_start - follower.trajectoryStart(), 0.0, traj.duration());
    const centroidal::LegLimits& leg = params_.legs[leg_of_[e]];
    const double yaw = centroidal::supportYaw(traj.phases(), tq);
    const Eigen::Vector3d hip =
        traj.state(tq).r + Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * leg.hip_offset;
    return {.effector = e,
            .contact = k,
            .hip = hip,
            .max_hip_distance = params_.max_leg_fraction * leg.length,
            .shift = shift};
  }
  return StepCandidate{};
}

}  // namespace mocca::motion
