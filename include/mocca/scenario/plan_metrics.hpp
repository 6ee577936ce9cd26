#pragma once
// The figures of a plan-following run (docs/outputs.md "plan"): PlanMetrics observes every
// control tick through a plain-data PlanTick (no MuJoCo, no controller: a test feeds synthetic
// ticks) and, with the follower's per-contact outcomes, writes metrics.json's "plan" object:
// each criterion with its value, threshold and verdict.

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "mocca/motion/plan_follower.hpp"

namespace mocca::scenario {

/// A push's time window [s] (controller time).
struct PushInterval {
  double start_s = 0.0;
  double end_s = 0.0;
};

/// The thresholds of a plan-following run (issue 19, item 8).
struct PlanCriteria {
  double max_position_error_m = 0.01;  ///< placement error per contact
  double max_angle_error_rad = 0.03;
  double max_com_error_m = 0.03;       ///< |r − r*(t_p)|
  double max_friction_fraction = 0.9;  ///< |f_t| / f_z ≤ this · μ
  double min_cop_margin_m = 0.005;     ///< stance CoP margin, except while unloading or landing
  /// The landing exemption (docs/scenario.md "Landing"): while a contact is landing
  /// (motion::ContactPhaseState::kLanding, the sole conforming to its surface) its CoP margin is
  /// not judged for at most this long after the detected touchdown [s]; past it, it is judged
  /// again, and a landing that lasts longer fails `max_landing_duration_s`.
  double max_landing_s = 0.15;
  /// After the landing, for the rest of the stance, the sole may turn at most this far from its
  /// settled pose [rad] (less than): a sole that had not settled rocks or slaps onto the surface.
  double max_settled_rotation_rad = 0.05;
  /// Force below which a sole's friction ratio and CoP are not judged (fraction of m g): the
  /// touchdown detection's threshold.
  double min_judged_force_fraction = 0.03;
  /// Friction and CoP are judged from this time on [s]: before, the wrenches answer the initial
  /// placement (TALOS's soles start on their edge for 3 ms; as the run's cop_margin_m criterion).
  double judge_from_s = 0.01;
  /// The run's pushes (the scenario's and the perturbations'). Under a push the controller's
  /// cone lets the stance CoP reach its edge by design (issue 21 item 1): the stance CoP margin
  /// is not judged from a push's start until the robot has recovered from it, i.e. until the
  /// first touchdown detected after the push's end or push_recovery_s after its end, whichever
  /// comes first; the sole rotation (max_sole_rotation_rad) is judged instead, throughout.
  std::vector<PushInterval> pushes;
  double push_recovery_s = 1.0;
  /// With pushes: a loaded sole's rotation from its pose at its touchdown (the pose its contact
  /// was made at; t = 0 contacts: their first judged tick) must stay below this [rad].
  double max_sole_rotation_rad = 0.05;
};

/// One slot at one tick.
struct PlanSlotTick {
  motion::ContactPhaseState state = motion::ContactPhaseState::kLoaded;
  Eigen::Matrix<double, 6, 1> wrench_S = Eigen::Matrix<double, 6, 1>::Zero();  ///< measured
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();                      ///< sole [m]
  double friction = 0.7;
  Eigen::Matrix3d R_WS = Eigen::Matrix3d::Identity();  ///< measured sole orientation
};

/// One tick.
struct PlanTick {
  double t_s = 0.0;       ///< controller time [s]
  double t_plan_s = 0.0;  ///< plan time [s]
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero(), com_ref_m = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 1> h = Eigen::Matrix<double, 6, 1>::Zero();      ///< [l; κ] measured
  Eigen::Matrix<double, 6, 1> h_ref = Eigen::Matrix<double, 6, 1>::Zero();  ///< [l*; κ*]
  std::vector<PlanSlotTick> slots;
  bool controller_ok = true;  ///< false: a fallback tick
  int other_contacts = 0;     ///< contacts of non-foot bodies with the world
};

class PlanMetrics {
 public:
  PlanMetrics(double weight_n, const PlanCriteria& criteria = {})
      : weight_(weight_n),
        criteria_(criteria),
        recovered_(criteria.pushes.size(), std::numeric_limits<double>::quiet_NaN()),
        recovered_by_touchdown_(criteria.pushes.size(), false) {}
  void observe(const PlanTick& tick);
  /// A failure reported by the motion layer (the first one is kept).
  void fail(const std::string& reason) {
    if (failure_.empty()) failure_ = reason;
  }
  /// The "plan" object: per-contact outcomes from the follower, the tick figures, the criteria.
  nlohmann::json toJson(const std::vector<std::vector<motion::ContactOutcome>>& outcomes,
                        const std::vector<std::string>& slot_names) const;
  /// Whether every criterion passed (same figures as toJson).
  bool passed(const std::vector<std::vector<motion::ContactOutcome>>& outcomes) const;

  double maxComError() const { return max_com_error_; }
  double maxFrictionFraction() const { return max_friction_; }
  /// The least stance CoP margin judged (outside the push windows) [m] (1e9: none yet).
  double minCopMargin() const { return min_cop_margin_; }
  /// The least stance CoP margin inside the push windows, not judged (1e9: none) [m].
  double minPushWindowCopMargin() const { return push_cop_margin_; }
  /// The largest loaded sole rotation from its touchdown pose [rad].
  double maxSoleRotation() const { return stance_rotation_.max_rad; }
  /// When push p's window ends (its recovery) [s]; NaN while not determined yet.
  double pushRecoveredAt(std::size_t p) const { return recovered_[p]; }
  int fallbackTicks() const { return fallback_ticks_; }
  int nonFootContactTicks() const { return other_ticks_; }
  double rmsLinearMomentumError() const;
  double rmsAngularMomentumError() const;
  /// The longest landing so far (detected touchdown to settled) [s]; a landing still going on
  /// counts with its duration so far.
  double maxLandingDuration() const { return max_landing_; }
  /// The worst CoP margin of a landing sole within the exemption (for information) [m]; 1e9
  /// when none was seen.
  double minLandingCopMargin() const { return min_landing_cop_; }
  /// The largest rotation of a sole from its settled pose, after its landing [rad].
  double maxSettledRotation() const { return settled_rotation_.max_rad; }

 private:
  /// Per slot: the landing in progress, and the previous tick's state (touchdowns).
  struct SlotTrack {
    bool landing = false;               ///< in kLanding since t_land
    double t_land = 0.0;                ///< the detected touchdown [s]
    bool seen = false, loaded = false;  ///< observed before; kLoaded or kUnloading then
  };
  /// The soles' rotation from a reference pose each holds (per slot, from reference() until
  /// drop()), and the largest one over the slots and when it occurred.
  struct SoleRotation {
    std::vector<bool> has_reference;
    std::vector<Eigen::Matrix3d> R_reference;
    double max_rad = 0.0, t_max_s = 0.0;
    void resize(std::size_t slots);
    void reference(std::size_t slot, const Eigen::Matrix3d& R_WS);
    void drop(std::size_t slot) { has_reference[slot] = false; }
    /// The sole's rotation from its reference at time t [s], if it holds one.
    void observe(std::size_t slot, const Eigen::Matrix3d& R_WS, double t);
  };
  /// Updates slot i's landing bookkeeping; true if its CoP is exempt at this tick.
  bool trackLanding(std::size_t i, const PlanSlotTick& s, double t);

  double weight_;
  PlanCriteria criteria_;
  int ticks_ = 0, fallback_ticks_ = 0, other_ticks_ = 0;
  double max_com_error_ = 0.0, max_friction_ = 0.0, min_cop_margin_ = 1e9;
  double sum_l2_ = 0.0, sum_k2_ = 0.0;
  double max_hold_s_ = 0.0;
  std::vector<SlotTrack> tracks_;
  double max_landing_ = 0.0, min_landing_cop_ = 1e9;
  double t_landing_ = 0.0, t_landing_cop_ = 0.0;  // when [s]
  SoleRotation settled_rotation_;  ///< from the pose a landing settled in, for its stance
  double t_friction_ = 0.0, t_cop_ = 0.0, t_com_ = 0.0;  // when the extremes occurred [s]
  std::string failure_;
  /// From the pose of a loaded sole's first judged tick (its touchdown), for its stance.
  SoleRotation stance_rotation_;
  // Per push: when the exemption ends [s] (NaN: not yet), and whether by a touchdown.
  std::vector<double> recovered_;
  std::vector<bool> recovered_by_touchdown_;
  double push_cop_margin_ = 1e9, t_push_cop_ = 0.0;
  bool inPushWindow(double t) const;
  void trackPushes(const PlanTick& tick);
};

}  // namespace mocca::scenario
