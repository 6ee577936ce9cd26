#pragma once
// motion::Replanner: re-planning (receding horizon) for a motion::PlanFollower (docs/motion.md
// "Re-planning"). At a touchdown, at a lift-off, at a fixed rate and (optionally) when the
// measured CoM velocity leaves the plan's by a threshold (a push), at controller time t_k with
// the follower at plan time t_p, it requests a plan of the remainder of the contact plan from
// τ = t_p + Δ (centroidal::cutPlan), started from the state predicted at t_k + Δ, and installs it
// at exactly t_k + Δ (PlanFollower::replaceTrajectory, and for a time-varying LQR its gains
// recomputed on the new plan). The solve runs on a worker thread while the simulation goes on;
// at t_k + Δ the caller waits for it if it is not done, so wall-clock timing never changes the
// results (the request is a function of the state at t_k alone).
//
// Prediction of the state at t_k + Δ: the measured x_k moved by the plan's own change over Δ
// under the planned wrenches, x̂ = x_k + (x*(t_p + Δ) − x*(t_p)), plus for the CoM the drift of
// the measured velocity error, (l_k − l*(t_p)) Δ / m: exact for r and l when the contact forces
// are the planned ones. κ: the plan's κ*(t_p + Δ) (ReplanParams::measured_angular_momentum).
//
// The new plan's initial state: the prediction as a weighted penalty (InitialStateOptions::soft,
// so that a pushed state still gives a feasible problem) or as a hard equality. Contacts in
// progress at τ start at t = 0 of the cut plan from the current plan's wrenches at τ (a weighted
// penalty, InitialStateOptions::wrenches), on soles shrunk by the controller's CoP margin
// (ReplanParams::cop_margin_m); the re-plan tracks the full plan's reference from τ on
// (PlannerParameters::reference), and is warm-started from the current plan. On failure
// (the solver's or a cut plan that does not match the follower) the previous plan is kept and the
// failure counted (stats(): metrics.json "plan.replan").
//
// No re-plan is requested while the plan clock is held (a late touchdown awaited: t_p + Δ would
// not be the plan time at t_k + Δ), nor when less than min_remaining_s of the plan would remain;
// one solve at a time: a trigger while one is in flight waits for its install.
//
// Step adjustment (ReplanParams::step, docs/motion.md "Step adjustment"): a disturbance re-plan
// requested while a foot swings towards a contact that starts after τ moves that contact by the
// capture point's offset (step_adjustment.hpp), plans the cut of the plan with the moved contact
// (tracking a reference rebuilt on it), and at the install the follower takes the move
// (PlanFollower::replaceTrajectory: the contact plan, the tracker's target, the swing
// re-targeted). Later re-plans cut the moved plan. Level plans only (levelPlan).
//
// beforeUpdate() and afterUpdate() (the 1 kHz path) allocate nothing and throw nothing with the
// worker thread; the worker allocates (the cut plan, the problem, the result) and the old
// trajectory and law are freed there.

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "mocca/centroidal/planner.hpp"
#include "mocca/feedback/lqr.hpp"
#include "mocca/motion/plan_follower.hpp"
#include "mocca/motion/step_adjustment.hpp"

namespace mocca::motion {

struct ReplanParams {
  double rate_hz = 1.0;   ///< fixed-rate re-plans [1/s] (0: at contact events only)
  double delay_s = 0.05;  ///< Δ: a plan takes over this long after its request [s] (> 0)
  bool at_touchdown = true;
  bool at_liftoff = true;
  /// The initial state as a weighted penalty (true) or a hard equality (false).
  bool soft_initial_state = true;
  /// The penalty's weights (InitialStateOptions: com, linear and angular momentum).
  double com_weight = 1e4;               ///< [1/m²]
  double linear_momentum_weight = 1e3;   ///< [s²/m²]
  double angular_momentum_weight = 1e3;  ///< [s²/m⁴]
  /// Whether the predicted κ starts from the measured one (true) or is the plan's κ*(τ)
  /// (false): a swing leg carries several N·m·s of angular momentum (the humanoid: κ_y ≈ −8
  /// N·m·s mid-swing) that the centroidal plan does not model; re-planned from it, the plan
  /// spends it through the stance CoP (to the sole's edge), while the feedback law's κ term
  /// only damps it.
  bool measured_angular_momentum = false;
  /// A disturbance trigger: a re-plan whenever the measured CoM velocity is more than this off
  /// the plan's, |l − l*(t_p)| / m [m/s] (0: none). Such a re-plan starts from the measured κ
  /// (a push's angular momentum is the plan's to spend, as the swing leg's is not).
  double error_velocity_mps = 0.0;
  double min_remaining_s = 1.0;  ///< no re-plan leaving less of the plan than this [s]
  /// The re-plan's soles are the plan's shrunk by this on every side [m] (≥ 0; at least a
  /// quarter of each half-extent is kept): the controller keeps each CoP this far inside its
  /// sole (PlanFollowerParams::cop_margin), so a re-plan after a push, whose CoP goes to the
  /// edge, plans a CoP the controller can realise. The initial plan keeps the full soles (its
  /// CoP stays well inside: the walk's stance margin is ≥ 13.9 mm).
  double cop_margin_m = 0.01;
  /// Step adjustment on disturbance re-plans (step_adjustment.hpp).
  StepAdjustmentParams step;
  /// true: solve on a worker thread; false: solve in the caller's thread at the install tick
  /// (the same results; allocates on the 1 kHz path: for tests).
  bool threaded = true;
};

/// What the re-planner did over a run (metrics.json "plan.replan").
struct ReplanStats {
  static constexpr int kMaxFailures = 32;
  struct Failure {
    double t_request_s = 0.0;  ///< controller time of the request [s]
    centroidal::SolveStatus status = centroidal::SolveStatus::kNumericalError;
    bool mismatch = false;  ///< the plan solved but its phases did not match the follower's
  };
  int requested = 0, installed = 0, failed = 0;
  int at_touchdown = 0, at_liftoff = 0, at_rate = 0, at_error = 0;  ///< requests by trigger
  double solve_ms_total = 0.0, solve_ms_max = 0.0;  ///< planMomentum's solve + set-up [ms]
  double lqr_ms_total = 0.0, lqr_ms_max = 0.0;      ///< the TimeVaryingLqr's set-up [ms]
  double wait_ms_total = 0.0;  ///< wall time the simulation waited at the installs [ms]
  /// The largest jump of the momentum reference at an install: |Δr| [m], |Δl| [N·s].
  double max_com_jump_m = 0.0, max_momentum_jump_ns = 0.0;
  int steps_moved = 0;             ///< installed re-plans that moved a contact
  double max_step_shift_m = 0.0;   ///< the largest such move [m]
  Failure failures[kMaxFailures];  ///< the first ones
};

class Replanner {
 public:
  /// @param plan the robot-aligned contact plan the follower follows (effectors in its order)
  /// @param params its planner parameters (centroidal::planForRobot)
  /// @param lqr the time-varying LQR's cost when the feedback law is one (its gains are
  ///        recomputed per plan), nullopt for a law without a plan of its own (the PD)
  /// @param lqr_cop_bound those LQRs' CoP bound (feedback::TimeVaryingLqr)
  Replanner(contact::ContactPlan plan, centroidal::PlannerParameters params,
            const ReplanParams& replan, std::optional<feedback::LqrCost> lqr = std::nullopt,
            const feedback::CopBound& lqr_cop_bound = {});
  ~Replanner();
  Replanner(const Replanner&) = delete;
  Replanner& operator=(const Replanner&) = delete;

  /// Before the follower's update at controller time t [s]: installs the plan due at t (waiting
  /// for its solve). `law`: the feedback law, replaced for a time-varying LQR.
  void beforeUpdate(double t, PlanFollower* follower,
                    std::unique_ptr<feedback::MomentumFeedback>* law);
  /// After the follower's update at t: requests a re-plan when one is due, from the measured
  /// state `x` (measuredState()).
  void afterUpdate(double t, const centroidal::MomentumState& x, const PlanFollower& follower);

  const ReplanStats& stats() const { return stats_; }
  const ReplanParams& params() const { return replan_; }
  /// A solve is in flight (requested, not installed).
  bool pending() const { return pending_; }
  /// The contact plan re-plans are cut from (the follower's: with the installed moves).
  const contact::ContactPlan& plan() const { return plan_; }

 private:
  struct Job {
    // Inputs (written by the caller while the worker is idle).
    double t_request = 0.0, t_switch = 0.0;  ///< controller times [s]
    double t_cut = 0.0;                      ///< plan time τ [s]
    double warm_offset = 0.0;                ///< τ in the warm start's time [s]
    const centroidal::MomentumTrajectory* warm = nullptr;
    centroidal::MomentumState x0;
    /// Step adjustment: the candidate contact (input) and the move made (output; −1: none).
    struct StepCandidate {
      int effector = -1, contact = -1;
      Eigen::Vector3d hip = Eigen::Vector3d::Zero();    ///< the hip point at its touchdown [m]
      double max_hip_distance = 0.0;                    ///< f_max L [m]
      Eigen::Vector3d shift = Eigen::Vector3d::Zero();  ///< the closed-form shift [m]
    } step;
    ContactMove move;
    // Outputs (written by the worker).
    centroidal::PlanResult result;
    std::unique_ptr<feedback::MomentumFeedback> law;
    /// The reference rebuilt on the moved plan (null: none); after an install the replaced one.
    std::shared_ptr<const centroidal::CentroidalReference> reference;
    double lqr_ms = 0.0;
  };
  using StepCandidate = Job::StepCandidate;
  /// The step adjustment's candidate of a disturbance re-plan switching at t_switch, cut at τ,
  /// with momentum error l_error = l − l*(t_p) [N·s] (effector −1: none).
  StepCandidate stepCandidate(double t_switch, double tau, const Eigen::Vector3d& l_error,
                              const PlanFollower& follower) const;
  centroidal::PlanResult planCut(
      const Job& job, const contact::ContactPlan& base,
      const std::shared_ptr<const centroidal::CentroidalReference>& reference) const;
  void solve(Job* job) const;
  void workerLoop();
  void install(double t, PlanFollower* follower, std::unique_ptr<feedback::MomentumFeedback>* law);

  /// The plan being followed: the robot-aligned plan with the installed step adjustments.
  contact::ContactPlan plan_;
  const centroidal::PlannerParameters params_;
  const ReplanParams replan_;
  const std::optional<feedback::LqrCost> lqr_;
  const feedback::CopBound lqr_cop_bound_;
  /// The full plan's reference, tracked by every re-plan from its cut on.
  std::shared_ptr<const centroidal::CentroidalReference> reference_;
  std::vector<int> leg_of_;  ///< per effector: its index in params_.legs, or −1
  bool level_ = false;       ///< levelPlan(plan_): step adjustment allowed
  Job job_;
  bool pending_ = false;  ///< caller's view: job_ requested, not installed
  bool event_due_ = false, rate_due_ = false, error_due_ = false;
  bool due_touchdown_ = false, due_liftoff_ = false;
  double next_rate_t_ = 0.0;
  ReplanStats stats_;
  // The worker: `start_` set by the caller, `done_` by the worker, under `mutex_`.
  std::mutex mutex_;
  std::condition_variable cv_;
  bool start_ = false, done_ = false, quit_ = false;
  std::thread worker_;
};

}  // namespace mocca::motion
