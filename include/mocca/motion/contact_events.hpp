#pragma once
// Contact events and the normal-force schedule of one foot (docs/motion.md): a fixed-size state
// machine fed each tick with the sole's measured wrench (sole frame, [f; τ]) and pose, and with
// the plan's numbers for the contact it is on or heading to. It reports touchdown, lift-off and
// stumble events (at most one per tick), whether the contact is active and the bound on its
// normal force. PlanClock holds the plan's time while a late touchdown is awaited.
//
// States (t_p: plan time; mg: the robot's weight):
//   kSwing ──f_z > 3 % mg──► kTouchingDown ──3rd tick, on target──► kLoaded (or kLanding, which
//   settle() ends in kLoaded; both kLoaded and kLanding go on to kUnloading)
//   kLoaded ──t_p ≥ t_end − fade_s──► kUnloading
//   kUnloading ──t_p ≥ t_end and f_z < 1 % mg for 3 ticks──► kLifted ──rearm_s──► kSwing
//   kTouchingDown ──3rd tick, off target──► kStumbled (terminal); f_z back below → kSwing.
// Touchdown and lift-off use different thresholds (3 % / 1 % of mg), each for several
// consecutive ticks, lift-off is armed only from the plan's contact end and touchdown only
// `rearm_s` after a lift-off: one touchdown and one lift-off per planned contact.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>

namespace mocca::motion {

using Vector6 = Eigen::Matrix<double, 6, 1>;

struct ContactEventParams {
  double weight = 0.0;                 ///< m g of the robot [N] (required, > 0)
  double touchdown_fraction = 0.03;    ///< touchdown when f_z > this · weight ...
  int touchdown_ticks = 3;             ///< ... for this many consecutive ticks
  double liftoff_fraction = 0.01;      ///< lift-off when f_z < this · weight ...
  int liftoff_ticks = 3;               ///< ... for this many consecutive ticks
  double position_tolerance = 0.03;    ///< touchdown on target: |n·(p − p_C)| ≤ this [m]
  double tangential_tolerance = 0.05;  ///< ... and the offset in the surface plane ≤ this [m]
  double angle_tolerance = 0.15;       ///< ... and the angle of R_Cᵀ R ≤ this [rad]
  double ramp_s = 0.05;                ///< bound ramp after the detected touchdown [s]
  double margin = 0.0;                 ///< bound above the plan's f_z* in support [N] (0: weight)
  double fade_s = 0.1;                 ///< the margin fades over the last fade_s of the contact [s]
  double rearm_s = 0.1;                ///< touchdown detection off this long after lift-off [s]
  /// An early touchdown (before the plan's t_start) carries at least this · weight [N] from the
  /// touchdown (ramped over ramp_s) until the contact's fade: the bound's floor and the force the
  /// motion layer prefers there (docs/motion.md "Early touchdown"). 0: the plan's f_z* alone
  /// (which is 0 until t_start: a sole resting unloaded on a surface higher than planned).
  double early_floor_fraction = 0.05;
  /// true: a touchdown leads to kLanding, which settle() (or the contact's fade) ends; false: to
  /// kLoaded at once.
  bool landing = false;
};

/// kLanding (only with ContactEventParams::landing): active as kLoaded, from the touchdown until
/// the sole has settled on the surface (settle(); SoleConformer) — not yet a stance.
enum class ContactPhaseState {
  kSwing,
  kTouchingDown,
  kLoaded,
  kUnloading,
  kLifted,
  kStumbled,
  kLanding
};
enum class ContactEvent { kNone, kTouchdown, kLiftoff, kStumble };

/// The plan's numbers for the contact the tracker is on (kLoaded, kUnloading) or heading to
/// (the others): ContactTracker::contact() says which. Times are plan times.
struct PlannedContact {
  bool exists = true;    ///< false: no further contact planned (the foot stays in swing)
  double t_start = 0.0;  ///< [s]
  double t_end = 0.0;    ///< [s]
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();      ///< contact frame (target surface) [m]
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();  ///< its z axis: the surface normal
  double fz = 0.0;  ///< the plan's normal force f_z*(t_plan) of this contact [N]
};

/// What one tick reports.
struct ContactStatus {
  ContactEvent event = ContactEvent::kNone;             ///< at most one per tick
  ContactPhaseState state = ContactPhaseState::kSwing;  ///< after this tick
  bool active = false;            ///< the controller's ContactReference::active
  double max_normal_force = 0.0;  ///< its bound on f_z [N]: continuous, 0 when inactive
  /// The plan should wait for this foot: awaitingTouchdown() and t_plan ≥ t_start.
  bool awaiting = false;
  /// At a kTouchdown, kLiftoff or kStumble event: the measured sole pose and the time [s]. At a
  /// touchdown, the contact is made there (wbc ContactState::p_land, R_land); at a lift-off, the
  /// swing trajectory starts there.
  Eigen::Vector3d p_event = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_event = Eigen::Matrix3d::Identity();
  double t_event = 0.0;
  /// At a touchdown: t_plan − t_start [s] (negative: early; ≈ 0 on time or after a held clock).
  double touchdown_offset = 0.0;
};

class ContactTracker {
 public:
  /// @throws mocca::InputError (field "contact_events.<name>") on a parameter out of range.
  explicit ContactTracker(const ContactEventParams& params);

  /// Starts in `state` on (or heading to) plan contact index `contact`. Starting kLoaded (the
  /// robot stands on it at t = 0) gives the full bound at once, without the touchdown ramp.
  void reset(ContactPhaseState state, int contact);

  /// One tick. t: the controller's time [s] (ramps, tick counting); t_plan: the plan clock's time
  /// (PlanClock) [s]; wrench_S: measured sole wrench [f; τ] in the sole frame [N, N·m]; p_WS, R_WS:
  /// measured sole pose; planned: the plan's numbers for contact() (read before this call).
  /// Allocation-free, no exceptions, finite output (a non-finite f_z or f_z* counts as 0; a
  /// non-finite t or t_plan changes nothing and returns the last tick's bound).
  ContactStatus update(double t, double t_plan, const Vector6& wrench_S,
                       const Eigen::Vector3d& p_WS, const Eigen::Matrix3d& R_WS,
                       const PlannedContact& planned);

  /// kLanding → kLoaded: the sole has settled on the surface (no-op in any other state).
  void settle() {
    if (state_ == ContactPhaseState::kLanding) state_ = ContactPhaseState::kLoaded;
  }

  ContactPhaseState state() const { return state_; }
  /// The plan contact index (of this effector) the tracker is on or heading to; it advances by
  /// one at each lift-off.
  int contact() const { return contact_; }
  /// true in kSwing and kLifted (no contact force yet): PlanClock's hold applies at the start of
  /// contact(). Not in kTouchingDown: while a touchdown is being confirmed the plan goes on, so
  /// the detection latency (touchdown_ticks) does not add to the hold.
  bool awaitingTouchdown() const {
    return state_ == ContactPhaseState::kSwing || state_ == ContactPhaseState::kLifted;
  }
  double lastBound() const { return bound_; }  ///< [N]
  /// The early touchdown's force floor at the last update [N] (0 unless the touchdown came before
  /// the plan's t_start): the bound is at least this, and the preferred f_z should be too.
  double lastFloor() const { return floor_; }
  const ContactEventParams& params() const { return params_; }

 private:
  double supportBound(double t, double t_plan, const PlannedContact& c);

  ContactEventParams params_;
  ContactPhaseState state_ = ContactPhaseState::kSwing;
  int contact_ = 0;
  int count_ = 0;             // consecutive ticks beyond the active threshold
  double t_touchdown_ = 0.0;  // detected touchdown [s]
  double t_liftoff_ = 0.0;    // detected lift-off [s]
  bool ramped_ = false;       // kLoaded from reset(): no touchdown ramp, no rise
  double bound_ = 0.0;
  double floor_ = 0.0;
  bool early_ = false;  // the current contact's touchdown came before its planned t_start
  bool active_ = false;
};

/// The plan's clock: t_plan = t − (time held so far). While a foot awaits a late touchdown the
/// caller passes that contact's t_start as `hold_at` and t_plan stops there; once the hold lasts
/// longer than max_hold_s, replanRequested() latches true (the clock stays held: re-plan).
class PlanClock {
 public:
  explicit PlanClock(double max_hold_s = 0.2) : max_hold_(max_hold_s) {}
  void reset(double t_plan0 = 0.0, double t0 = 0.0) {
    offset_ = t0 - t_plan0;
    held_ = replan_ = false;
    hold_ = 0.0;
  }
  /// The plan time at controller time t [s], never beyond hold_at [s] (+inf: no hold).
  double update(double t, double hold_at = std::numeric_limits<double>::infinity()) {
    double tp = t - offset_;
    if (tp > hold_at) {
      const double extra = tp - hold_at;
      if (!held_) hold_ = 0.0;
      // Only the time beyond the previous tick's hold counts (tp − hold_at grows with t).
      hold_ += extra;
      offset_ += extra;
      tp = hold_at;
      held_ = true;
      if (hold_ > max_hold_ + 1e-9) replan_ = true;  // (1 ns: summed ticks' rounding)
    } else {
      held_ = false;
    }
    return tp;
  }
  bool held() const { return held_; }            ///< held at the last update
  double holdDuration() const { return hold_; }  ///< of the current (or last) hold [s]
  bool replanRequested() const { return replan_; }
  double offset() const { return offset_; }  ///< t − t_plan [s]

 private:
  double max_hold_;
  double offset_ = 0.0;
  double hold_ = 0.0;
  bool held_ = false;
  bool replan_ = false;
};

/// Compliant touchdown (docs/motion.md "Conforming to the surface"): after a detected touchdown
/// the contact is active at the pose the sole had then, which on a surface off the plan (a tile
/// tilted or raised against the plan) is a sole resting on one edge. The conformer turns the
/// contact's target about the measured centre of pressure while it sits within `edge_band` of a
/// sole edge — heel bearing: toes down, an outer edge bearing: roll inwards — at up to
/// `max_rate`, until the CoP shows a flat, loaded sole (f_z > `settle_fraction`·weight, the CoP
/// out of every edge band, the sole at rest, for `settle_ticks` ticks) or `max_duration_s` passes;
/// the contact then holds the *measured* settled pose. Its output is a rigid displacement D of the
/// contact's target (world frame: target = D · pose at landing) with the target's twist and
/// acceleration, which the plan follower composes into the contact's surface motion
/// (ContactReference::X_surface). Allocation-free, no exceptions; non-finite input turns nothing.
struct ConformParams {
  bool enabled = true;
  double max_rate = 1.0;             ///< turn rate with the CoP on an edge [rad/s]
  double edge_band = 0.02;           ///< the CoP this close to an edge turns the sole [m]
  double min_force_fraction = 0.03;  ///< below f_z = this·weight the CoP is not used
  double settle_fraction = 0.03;     ///< settled: f_z above this·weight ...
  int settle_ticks = 10;             ///< ... with the CoP off the edges and the sole at rest
                                     ///< (rest_speed, rest_rate), this many ticks
  double rest_speed = 0.01;          ///< at rest: sole speed ≤ this [m/s] ...
  double rest_rate = 0.05;           ///< ... and its angular speed ≤ this [rad/s]
  /// Conforming ends this long after the touchdown [s]: the plan metrics' landing bound
  /// (scenario::PlanCriteria::max_landing_s), past which the stance CoP margin is judged again.
  double max_duration_s = 0.15;
  double max_angle = 0.2;     ///< the turn stops at this angle from the landing pose [rad]
  double filter_s = 0.01;     ///< first-order filter on the turn rate [s]
  double press_speed = 0.03;  ///< unloaded: the target presses along −n this fast [m/s] ...
  double max_press = 0.005;   ///< ... at most this far below the landing pose [m]
};

class SoleConformer {
 public:
  explicit SoleConformer(const ConformParams& params = {}, double weight = 1.0)
      : params_(params), weight_(weight) {}

  /// Starts conforming at the touchdown: t [s], the sole's pose then (the contact's landing
  /// pose), its half-extents [m].
  void start(double t, const Eigen::Vector3d& p_WS, const Eigen::Matrix3d& R_WS,
             const Eigen::Vector2d& half_extents);
  /// Ends conforming now: the target jumps to the measured pose (p_WS, R_WS) and stays there.
  void finish(const Eigen::Vector3d& p_WS, const Eigen::Matrix3d& R_WS);
  /// Ends it (lift-off): identity displacement, not conforming.
  void stop();
  /// One tick while the contact is active: the sole's measured wrench, pose and twist
  /// (world-aligned [v; ω], from the joint encoders). Returns true on
  /// the tick the sole settled (or the time ran out): the displacement then jumps to the one that
  /// puts the target at the measured pose, and stays.
  bool update(double t, const Vector6& wrench_S, const Eigen::Vector3d& p_WS,
              const Eigen::Matrix3d& R_WS, const Vector6& V_WS);

  bool conforming() const { return conforming_; }
  /// The displacement of the target since the landing (world frame).
  const Eigen::Isometry3d& displacement() const { return D_; }
  /// The target's twist and acceleration at the sole centre, world-aligned [v; ω], [a; α].
  const Vector6& twist() const { return V_; }
  const Vector6& acceleration() const { return A_; }
  /// The target pose (D · landing pose).
  Eigen::Vector3d targetPosition() const { return D_ * p0_; }
  Eigen::Matrix3d targetRotation() const { return D_.linear() * R0_; }

 private:
  ConformParams params_;
  double weight_;
  bool conforming_ = false;
  double t0_ = 0.0, t_last_ = 0.0;
  int settled_ = 0;
  Eigen::Vector2d half_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R0_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pivot_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_ = Eigen::Vector3d::Zero();          // filtered turn rate (world) [rad/s]
  Eigen::Vector3d w_latch_S_ = Eigen::Vector3d::Zero();  // last loaded turn rate (sole) [rad/s]
  double v_press_ = 0.0, press_ = 0.0;  // press speed (filtered) [m/s], depth so far [m]
  Eigen::Isometry3d D_ = Eigen::Isometry3d::Identity();
  Vector6 V_ = Vector6::Zero(), A_ = Vector6::Zero();
};

}  // namespace mocca::motion
