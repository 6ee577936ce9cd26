#pragma once
// motion::SingleLeg: the single-leg balance experiment (docs/motion.md "Motion generators"):
// shift the CoM over the support sole (smoothstep), unload the other foot (the weight split by
// the CoM reference in the preferred wrenches, its normal-force bound ramped to zero, a short
// hold), release it, lift it and swing it forward and back along a sinusoid, while the support
// foot stays down. A balance behaviour with no contact plan, hence its own generator rather than
// a plan for the plan-following one: it reacts to the measured state (the unloading starts from
// the force the foot carries, the swing from where the sole is at lift-off) and never steps.

#include "mocca/motion/contact_events.hpp"
#include "mocca/motion/motion_generator.hpp"

namespace mocca::motion {

/// The single-leg experiment's timing and shape (the scenario's single_leg block converts to it).
struct SingleLegParams {
  double shift_start_s = 0.5;  ///< CoM shift towards the support foot starts [s]
  double shift_duration_s = 1.5;
  double unload_duration_s = 0.3;  ///< the lifted foot's normal-force bound ramps to 0 [s]
  double lift_height_m = 0.05;
  double lift_duration_s = 0.5;
  double swing_amplitude_m = 0.05;  ///< forward-backward sinusoid of the swing foot (world x) [m]
  double swing_frequency_hz = 0.5;
  /// The zero-bound hold after unloading, before the contact is released [s].
  static constexpr double kReleaseHold = 0.05;
  /// The swing contact is released (lift-off starts) at this time at the latest [s]: earlier
  /// where the sole is measured unloaded before (SingleLeg: the lift-off detection).
  double liftOffTime() const {
    return shift_start_s + shift_duration_s + unload_duration_s + kReleaseHold;
  }
  /// The lean (docs/motion.md): where the support leg's static single-support torque would
  /// exceed this fraction of a joint's limit with the pelvis upright, the base leans (about
  /// that joint's axis, with the shift) so far that the estimate comes down to it.
  static constexpr double kLeanTorqueFraction = 0.7;
  static constexpr double kMaxLean = 0.3;  ///< the largest lean [rad]
  /// The swing foot has reached its lift height (the swing begins) at this time at the latest [s]
  /// (lift and swing are timed from the actual release).
  double liftedTime() const { return liftOffTime() + lift_duration_s; }
};

/// The support leg's static single-support load with the CoM over the support sole and the
/// pelvis upright (SingleLeg's estimate from the initial state), and the lean that relieves it.
struct StanceLoad {
  double ratio = 0.0;  ///< the worst |τ| / limit over the support leg's joints [-]
  int joint = -1;      ///< its MuJoCo joint id (-1: none)
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitX();  ///< its axis at the initial state (world)
  double lean_rad = 0.0;  ///< the base's lean about axis_W (0: none needed) [rad]
};

class SingleLeg : public MotionGenerator {
 public:
  /// @param slots exactly two slots; @param support_slot the one that stays down (the other
  ///        swings); @param d0 the controller's model data at the initial state.
  /// @throws std::invalid_argument for another slot count or support slot (the caller checks its
  ///         input and reports it as an InputError of its file)
  SingleLeg(const robot::RobotModel& model, ContactSlots slots, const SingleLegParams& params,
            int support_slot, const robot::RobotData& d0);

  MotionOutput makeOutput() const override;
  void update(const robot::SensorSnapshot& sensors, const robot::RobotData& data,
              std::span<const SupportMotion> support, MotionOutput* out) override;

  const ContactSlots& slots() const { return slots_; }
  int supportSlot() const { return support_; }
  int swingSlot() const { return swing_; }
  const SingleLegParams& params() const { return params_; }

  /// The support leg's static load and the lean (fixed at construction).
  const StanceLoad& stanceLoad() const { return stance_load_; }
  /// The base orientation reference and its angular velocity at time t (world).
  void baseReference(double t, Eigen::Matrix3d* R, Eigen::Vector3d* w) const;

  /// The CoM reference r*, ṙ*, r̈* at time t before the carry-along (world) [m, m/s, m/s²].
  void comReference(double t, Eigen::Vector3d* r, Eigen::Vector3d* rd, Eigen::Vector3d* rdd) const;

 private:
  StanceLoad estimateStanceLoad(const robot::RobotData& d0) const;
  double preferDistribution(double t, const robot::RobotData& data, double swing_max,
                            References* refs) const;
  bool holdSwingContact(double t, const robot::SensorSnapshot& sensors,
                        const robot::RobotData& data, References* refs);
  void scheduleContacts(double t, const robot::SensorSnapshot& sensors,
                        const robot::RobotData& data, MotionOutput* out);

  const robot::RobotModel& model_;
  ContactSlots slots_;
  SingleLegParams params_;
  int support_ = 0, swing_ = 1;
  Eigen::Vector3d com0_, com_target_, swing_p0_, feet_mid0_;
  Eigen::Matrix3d swing_R0_, R_base0_;
  Eigen::VectorXd q_posture_;
  double unload_from_ = -1.0;  ///< the swing foot's normal force when unloading began [N]
  double swing_error_ = 0.0;
  /// The lift-off rule (liftoff_fraction, liftoff_ticks of ContactEventParams' defaults;
  /// weight = m g).
  ContactEventParams liftoff_;
  int unloaded_ticks_ = 0;   ///< consecutive ticks with the swing sole and its schedule unloaded
  double t_release_ = -1.0;  ///< when the swing contact was released (< 0: not yet) [s]
  StanceLoad stance_load_;
};

}  // namespace mocca::motion
