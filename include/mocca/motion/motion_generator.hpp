#pragma once
// The motion layer's top level (docs/motion.md): a MotionGenerator turns the time, the sensor
// snapshot and a plan (or a simple behaviour: stand, shift onto one foot) into what the controller
// tracks at one tick: the centroidal reference and the planned wrenches (for the feedback law),
// and the whole-body controller's references (each contact's schedule, swing, base orientation,
// posture). applyFeedback() then evaluates the momentum feedback law on them and writes the
// desired momentum rate (and the law's preferred wrenches), so that the controller gets
// References it can track as they are.
//
// Index spaces: a generator's contact slots are the controller's declared contacts (its
// description's `contacts` order); the sensor snapshot's feet are the robot model's feet()
// order. ContactSlots maps between them; every per-slot array here is in slot order.
//
// Real time: update() and applyFeedback() allocate nothing and throw nothing; a generator reports
// a failure that must end the run (a stumble, a missed step) in MotionOutput::failure.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "mocca/feedback/momentum_feedback.hpp"
#include "mocca/motion/references.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/sensors.hpp"

namespace mocca::motion {

/// The controller's contact slots and the robot feet they are.
struct ContactSlots {
  std::vector<int> frame;  ///< per slot: the robot frame of the sole (a foot)
  std::vector<int> foot;   ///< per slot: its index in RobotModel::feet() (and the snapshot's feet)
  /// Per feet() index: its slot, or −1 (a foot the controller does not manage).
  std::vector<int> slot_of_foot;
  int size() const { return static_cast<int>(frame.size()); }
  /// Slots for the given sole frames (the controller's contacts). @throws InputError (field
  /// "contacts", the frame's name) for a frame that is not a foot of `model`.
  static ContactSlots of(const robot::RobotModel& model, std::span<const int> frames);
};

/// The motion of the surface under one contact slot since t = 0 (RobotModel-independent): the
/// displacement X, and the twist and acceleration of the surface point under the sole,
/// world-aligned [linear; angular]. Identity and zero: static ground.
struct SupportMotion {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Vector6 V = Vector6::Zero();
  Vector6 A = Vector6::Zero();
};

/// One tick of the motion layer.
struct MotionOutput {
  /// For the feedback law: x* = (r*, l*, κ*), ḣ* and u* per slot (sole frame).
  feedback::MomentumReference momentum;
  /// Per slot: active or not, and the measured sole (pose, size, friction) — the contacts the
  /// feedback law sees.
  std::vector<feedback::ContactMeasurement> contacts;
  /// The controller's references; momentum_rate is written by applyFeedback().
  References refs;
  /// Diagnostics (logs, metrics): the largest position error of a tracked swing foot [m] (0
  /// when none), and whether a swing foot is tracked.
  double swing_error_m = 0.0;
  bool swing_tracked = false;
  /// A failure that must end the run (static string), or nullptr.
  const char* failure = nullptr;
};

class MotionGenerator {
 public:
  virtual ~MotionGenerator() = default;
  /// An output sized for this generator (slots, posture).
  virtual MotionOutput makeOutput() const = 0;
  /// One tick: the references for the state in `sensors`. `data` is the controller's model data,
  /// already updated at (sensors.q, sensors.v). `support` (one per slot) is the motion of the
  /// surface under each slot. Writes every field of `out` but refs.momentum_rate.
  virtual void update(const robot::SensorSnapshot& sensors, const robot::RobotData& data,
                      std::span<const SupportMotion> support, MotionOutput* out) = 0;
};

/// The measured centroidal state (r, l, κ) of `data`.
centroidal::MomentumState measuredState(const robot::RobotData& data);

/// Evaluates `law` at time t for the measured state of `data` on out->momentum and
/// out->contacts, and writes out->refs.momentum_rate; where the law prefers a wrench for a slot,
/// it replaces that slot's preferred wrench. `scratch` holds the law's output (no allocation).
void applyFeedback(const feedback::MomentumFeedback& law, double t, const robot::RobotData& data,
                   feedback::FeedbackOutput* scratch, MotionOutput* out);

}  // namespace mocca::motion
