#pragma once
// motion::SupportEstimator: the motion of the surface under each contact slot, estimated from the
// sensor snapshot alone (docs/motion.md "Support estimation"), for a robot standing on a support
// that may move (a rolling or tilting platform) and whose motion it is not told.
//
// No-slip assumption: a sole in contact moves with the surface under it. So the surface's twist at
// the sole is the sole's measured twist — the controller's model kinematics at the snapshot's
// (q, v): J_WS v, the base's entries ground truth until a state estimator exists —, its
// acceleration a filtered difference of that twist, and its displacement since t = 0 the
// integral of the twist: the rigid motion X = (R̂, p̂ − R̂ p₀) that carries the tracked surface point
// p₀ (the sole's position at the first tick) to p̂, where
//   R̂ ← exp([ω dt]×) R̂,   p̂ ← p̂ + dt (v_S + ω × (p̂ − p_S))
// with [v_S; ω] the sole's twist at its origin p_S. The pose is integrated, never read from the
// very foot pose the contact task holds (which would make that task's error identically zero): it
// drifts from the sole's pose only by the integration's error, and from the surface's true pose by
// the sole's slip on it (what the no-slip assumption neglects).
//
// The acceleration: a = (V_k − V_{k−1}) / dt through two cascaded first-order low-passes of cutoff
// `accel_cutoff_hz` (a critically damped second-order filter: the difference of a twist that rings
// with the contact and the board's drive is noise at 1 kHz; the filter's group delay is 1/(π f_c),
// 32 ms at the default 10 Hz, 3° of phase at the platforms' 0.5 Hz).
//
// A slot that is not in contact (planned inactive, or its sole sensor reports no contact point or
// less than `min_normal_force_n`) is no witness of its surface: its estimate holds its pose and
// reports zero twist and acceleration until it is loaded again; it then goes on integrating from
// there (the tracked point moves with the rigid estimate, not with the re-placed sole).
//
// Real time: update() allocates nothing and throws nothing; the buffers are sized at
// construction.

#include <span>
#include <vector>

#include "mocca/motion/motion_generator.hpp"

namespace mocca::motion {

struct SupportEstimatorParams {
  double accel_cutoff_hz = 10.0;    ///< the acceleration filter's cutoff [Hz] (> 0)
  double min_normal_force_n = 5.0;  ///< a sole carrying less is not in contact [N]
};

class SupportEstimator {
 public:
  /// @param slots the controller's contact slots (their sole frames, in the controller's model)
  /// @param dt the control period [s] (> 0)
  /// @throws std::invalid_argument for dt or a cutoff that is not positive
  SupportEstimator(ContactSlots slots, double dt, SupportEstimatorParams params = {});

  /// One control tick: updates and writes the estimate of every slot into `support` (one per
  /// slot). `data` is the controller's model data at (sensors.q, sensors.v); `refs` the
  /// references in force (which slots are planned in contact). The first call starts the
  /// estimate: identity, the tick's twist, zero acceleration.
  void update(const robot::SensorSnapshot& sensors, const robot::RobotData& data,
              const References& refs, std::span<SupportMotion> support);

  /// The estimate of slot s (as last written).
  const SupportMotion& estimate(int s) const { return slot_[s].out; }

 private:
  struct Slot {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< R̂: the surface's rotation since t = 0
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();     ///< the tracked surface point at t = 0
    Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< p̂: where it is now
    Vector6 V_prev = Vector6::Zero();                 ///< last tick's twist (in contact)
    Vector6 lp1 = Vector6::Zero(), lp2 = Vector6::Zero();  ///< the filter's two stages
    bool had_twist = false;  ///< V_prev is valid (the previous tick was in contact)
    SupportMotion out;
  };
  bool inContact(const robot::SensorSnapshot& sensors, const References& refs, int s) const;

  ContactSlots slots_;
  double dt_;
  double alpha_;  ///< each low-pass stage's gain per tick
  SupportEstimatorParams params_;
  std::vector<Slot> slot_;
  bool started_ = false;
};

}  // namespace mocca::motion
