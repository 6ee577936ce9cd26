#pragma once
// motion::PlanFollower: follows a momentum plan (docs/motion.md "Plan following"). Built from the
// robot model, the controller's contact slots, a contact plan set up for the robot
// (centroidal::planForRobot: in the robot's world frame, the t = 0 feet at the measured soles),
// the momentum trajectory planned on it (centroidal::planMomentum) and the obstacle boxes the
// swing feet must clear. Each tick:
//   - a PlanClock gives the plan time t_p (held while a late touchdown is awaited, at most
//     max_hold_s: beyond, the run fails);
//   - per slot a ContactTracker turns the sole's measured wrench and pose into the contact's
//     schedule (active, normal-force bound) and its events; at each lift-off a SwingTrajectory is
//     planned from the measured lift-off pose to the next contact's frame, touchdown at its
//     planned start, and evaluated every tick into the slot's swing references; a stumble or a
//     missed step sets MotionOutput::failure; after each touchdown a SoleConformer lets the
//     sole conform to the surface it found (the contact's target turned about the loaded edge,
//     composed into ContactReference::X_surface) until it settles, the tracker in kLanding;
//   - the momentum reference is the trajectory's state and rate at t_p (while the clock is held
//     for a late touchdown, the CoM reference goes on at the plan's velocity and acceleration at
//     the held time, the robot's own motion, instead of stopping; that offset returns to zero over
//     hold_recovery_s after the touchdown), and per active slot the
//     planned wrench u* (the plan's contact-frame wrench rotated into the measured sole frame,
//     R_WSᵀ R_WC), which is also the slot's preferred wrench;
//   - the base orientation reference is the initial base orientation turned by the change of the
//     plan's support yaw (centroidal::supportYaw; level when the initial base is level), the
//     posture the nominal one.
// Re-planning (motion::Replanner) replaces the momentum trajectory at a given plan time
// (replaceTrajectory); everything else continues.
// update() allocates nothing and throws nothing once constructed.

#include <array>
#include <vector>

#include "mocca/centroidal/momentum_trajectory.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/motion/contact_events.hpp"
#include "mocca/motion/motion_generator.hpp"
#include "mocca/motion/swing_trajectory.hpp"

namespace mocca::motion {

struct PlanFollowerParams {
  /// Swing parameters; sole_half_extents is replaced per slot by the foot's (robot description).
  SwingParams swing;
  /// Contact-event parameters; weight 0 means m g of the model.
  ContactEventParams events;
  /// The compliant touchdown after each detected touchdown (SoleConformer).
  ConformParams conform;
  double max_hold_s = 0.2;  ///< longest hold of the plan clock for a late touchdown [s]
  /// After a hold of the plan clock, the CoM reference's offset from the plan (see
  /// PlanFollower: the plan's motion continued through the hold) returns to zero over this long
  /// (a C² quintic in r, so l and l̇ continuous) [s].
  double hold_recovery_s = 1.5;
  /// The controller's wrench cone on a contact uses this fraction of the planned surface's μ
  /// (ContactReference::friction): the measured ratio must stay ≤ 0.9 μ, and the sole's own μ
  /// (the robot description's) may be higher than the surface's.
  double friction_fraction = 0.8;
  /// The controller keeps each sole's CoP this far inside its edges
  /// (ContactReference::cop_margin) [m]: the stance margin must stay ≥ 5 mm.
  double cop_margin = 0.01;
  /// In double support (another slot active too), a stance sole (kLoaded: not landing, not
  /// unloading) keeps its CoP this far inside its edges instead [m]: with two soles the momentum
  /// task can spare the room, and a trailing sole commanded to cop_margin rolls onto its edge
  /// for single ticks (docs/motion.md "Early touchdown"). ≤ cop_margin: no change.
  double double_support_cop_margin = 0.015;
  /// The slot's preferred wrench (the plan's) has its CoP kept at least this far inside the
  /// sole's edges [m] (its torque clipped; the plan's wrench is unchanged in the momentum
  /// reference): the planner may put a lightly loaded contact's CoP on the sole's corner, which a
  /// sole that is not pressed by an impact (an early touchdown) then bears on its edge.
  double preferred_cop_margin = 0.02;
};

/// One planned contact reached (or not) by a slot: what the tracker measured at its touchdown.
struct ContactOutcome {
  bool reached = false;           ///< a touchdown was detected on it (t = 0 contacts: true)
  double t_touchdown = 0.0;       ///< controller time of the detected touchdown [s]
  double offset_s = 0.0;          ///< t_plan − t_start at touchdown [s] (negative: early)
  double position_error_m = 0.0;  ///< |p_touchdown − p_WC| [m]
  double angle_error_rad = 0.0;   ///< angle of R_WCᵀ R_touchdown [rad]
  bool stumbled = false;          ///< the force came off target (the run failed)
  /// The measured sole in the contact frame C: position [m] and rotation vector log(R_WCᵀ R)
  /// [rad]. At the touchdown (or stumble), then replaced by the settled pose once the sole has
  /// conformed to the surface (SoleConformer): placement is judged where the foot came to rest.
  /// position_error_m and angle_error_rad follow them.
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_C = Eigen::Vector3d::Zero();
  double t_settled = -1.0;         ///< when the sole settled [s] (−1: not yet, or t = 0 contact)
  double conform_angle_rad = 0.0;  ///< the turn from the touchdown pose to the settled one [rad]
};

/// A re-plan's step adjustment (motion::Replanner, docs/motion.md "Step adjustment"): the
/// effector's contact moved to p_WC (its orientation, size, friction and times unchanged).
struct ContactMove {
  int effector = -1;  ///< index into the plan's effectors (−1: no move)
  int contact = -1;   ///< index into its contacts (the full plan's, not the cut's)
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  ///< [m]
};

class PlanFollower : public MotionGenerator {
 public:
  /// @param plan the robot-aligned contact plan (its effector names are the slots' frame names)
  /// @param trajectory the momentum plan on `plan` (same effectors and contacts)
  /// @param obstacles boxes the swing soles must clear (stones and the ground)
  /// @param d0 the controller's model data at the initial state (base orientation)
  /// @throws InputError (the plan's file, "effectors", the name) when a slot has no effector of
  ///         its frame's name or an effector names no slot, or when the trajectory's phases are
  ///         not the plan's contacts
  PlanFollower(const robot::RobotModel& model, ContactSlots slots, const contact::ContactPlan& plan,
               const centroidal::MomentumTrajectory& trajectory,
               const std::vector<ObstacleBox>& obstacles, const robot::RobotData& d0,
               const PlanFollowerParams& params = {});

  MotionOutput makeOutput() const override;
  void update(const robot::SensorSnapshot& sensors, const robot::RobotData& data,
              std::span<const SupportMotion> support, MotionOutput* out) override;

  /// The plan time of the last update [s] (the contact plan's clock; held while a late touchdown
  /// is awaited).
  double planTime() const { return t_plan_; }
  /// The time at which to evaluate the feedback law of the current momentum trajectory [s]:
  /// planTime() − trajectoryStart() (they are equal until a re-plan).
  double trajectoryTime() const { return t_plan_ - t_traj0_; }
  /// The plan's duration [s] (the contact plan's clock).
  double duration() const { return t_traj0_ + trajectory_.duration(); }
  /// The momentum trajectory being followed (after a re-plan: the cut plan's, starting at
  /// trajectoryStart() of the plan's clock).
  const centroidal::MomentumTrajectory& trajectory() const { return trajectory_; }
  /// The plan time at which the current trajectory's t = 0 lies [s] (0 until a re-plan).
  double trajectoryStart() const { return t_traj0_; }
  /// Re-planning (receding horizon): from the next update() on, the momentum reference and the
  /// planned wrenches come from `trajectory`, planned on centroidal::cutPlan(plan(), t_start) (its
  /// phases the cut plan's contacts: those ending at or before t_start dropped, the others kept
  /// with their indices shifted). The clock, the contact trackers, the swings and the contact
  /// plan continue. Swaps: `*trajectory` receives the previous trajectory (to be freed off the
  /// 1 kHz path). Allocates nothing, throws nothing.
  /// With a `move` (step adjustment, its effector ≥ 0), the trajectory was planned with that
  /// contact moved: the contact plan's contact is moved too (so the tracker's target surface and
  /// the placement outcomes use it), and the swing in flight towards it is re-targeted from
  /// controller time `t` [s] on (SwingTrajectory::retarget: continuous in position, velocity and
  /// acceleration at t). The move needs the effector's slot in swing towards that contact (a
  /// planned swing, no touchdown yet).
  /// @return false (nothing changed) if the trajectory's phases are not those of the cut plan, or
  ///         the move cannot be made (see above, or the swing's retarget refused)
  bool replaceTrajectory(centroidal::MomentumTrajectory* trajectory, double t_start,
                         const ContactMove& move = {}, double t = 0.0);
  /// The contact event of a slot at the last update (kNone if none).
  ContactEvent lastEvent(int slot) const { return events_[slot]; }
  /// The plan clock is held (a late touchdown awaited) at the last update.
  bool clockHeld() const { return clock_.held(); }
  const ContactSlots& slots() const { return slots_; }
  /// Per slot, per planned contact of its effector: the outcome so far.
  const std::vector<std::vector<ContactOutcome>>& outcomes() const { return outcomes_; }
  /// The tracker of a slot (its state, for diagnostics and metrics).
  const ContactTracker& tracker(int slot) const { return trackers_[slot]; }
  /// The swing trajectory of a slot (the last one planned).
  const SwingTrajectory& swing(int slot) const { return swings_[slot]; }
  /// How many swings were retimed or planned without the full clearance, over the run.
  int retimedSwings() const { return retimed_; }
  int clearanceShortfalls() const { return clearance_short_; }
  /// The robot-aligned plan being followed.
  const contact::ContactPlan& plan() const { return plan_; }
  /// The effector of the plan for a slot.
  int effectorOf(int slot) const { return effector_[slot]; }

 private:
  struct SlotState {
    bool swing_planned = false;  ///< swings_[s] is the swing to contact() of the tracker
    bool holding = false;        ///< inactive, no swing yet: hold at p_hold, R_hold
    Eigen::Vector3d p_hold = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_hold = Eigen::Matrix3d::Identity();
  };
  PlannedContact planned(int slot, int contact, double tp) const;
  /// The phase index in trajectory_.phases() of the slot's contact k, or −1.
  int phaseOf(int slot, int k) const;
  void momentumReference(double tp, double t, MotionOutput* out);
  /// The CoM reference's offset from the plan at controller time t: r, ṙ, r̈ [m, m/s, m/s²].
  void holdOffset(double t, const centroidal::MomentumState& x, const Eigen::Vector3d& a,
                  Eigen::Vector3d* dr, Eigen::Vector3d* dv, Eigen::Vector3d* da);
  bool moveContact(const ContactMove& move, double t);
  void handleEvent(int slot, const ContactStatus& st, double t, double tp, MotionOutput* out);
  void swingReference(int slot, const ContactStatus& st, const robot::RobotData& data, double t,
                      MotionOutput* out);
  void conform(int slot, const ContactStatus& st, const Vector6& wrench_S,
               const robot::RobotData& data, double t, MotionOutput* out);

  const robot::RobotModel& model_;
  ContactSlots slots_;
  contact::ContactPlan plan_;
  centroidal::MomentumTrajectory trajectory_;
  PlanFollowerParams params_;
  std::vector<int> effector_;               ///< per slot: plan effector
  std::vector<std::vector<int>> phase_of_;  ///< per slot, per contact: trajectory phase
  std::vector<ContactTracker> trackers_;
  std::vector<SwingTrajectory> swings_;
  std::vector<SoleConformer> conformers_;
  std::vector<SlotState> state_;
  std::vector<std::vector<ContactOutcome>> outcomes_;
  PlanClock clock_;
  Eigen::Matrix3d R_base0_;
  double yaw0_ = 0.0;
  Eigen::VectorXd q_posture_;
  double t_plan_ = 0.0;
  double t_traj0_ = 0.0;  ///< plan time of trajectory_'s t = 0 [s]
  // The hold's offset (momentumReference): while the clock is held, the CoM reference goes on
  // with the plan's velocity and acceleration at the held time; after it, that offset (x0, v0,
  // a0 at t_off0_) returns to zero over hold_recovery_s.
  bool was_held_ = false;
  Eigen::Vector3d off_x0_ = Eigen::Vector3d::Zero(), off_v0_ = Eigen::Vector3d::Zero(),
                  off_a0_ = Eigen::Vector3d::Zero();
  double t_off0_ = -1.0;  ///< start of the offset's return (−1: none) [s]
  double mass_ = 0.0;
  std::vector<ContactEvent> events_;  ///< per slot, of the last update
  int retimed_ = 0, clearance_short_ = 0;
};

}  // namespace mocca::motion
