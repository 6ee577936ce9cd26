#pragma once
// motion::Standing: quiet standing, pushes and platforms (docs/motion.md "Motion generators").
// The CoM reference is the initial CoM, carried along with the support (the feet's midpoint as
// the surfaces move it); every slot is active on its surface; the base orientation reference is
// the initial base orientation, the posture the nominal one. The planned wrenches u* split the
// weight between the soles by where the CoM reference lies between them (for an LQR's gain
// selection and feedforward; the PD law ignores them). No preferred wrench of its own.

#include "mocca/motion/motion_generator.hpp"

namespace mocca::motion {

class Standing : public MotionGenerator {
 public:
  /// @param d0 the controller's model data at the initial state (the CoM, the soles and the base
  ///        orientation to hold)
  Standing(const robot::RobotModel& model, ContactSlots slots, const robot::RobotData& d0);

  MotionOutput makeOutput() const override;
  void update(const robot::SensorSnapshot& sensors, const robot::RobotData& data,
              std::span<const SupportMotion> support, MotionOutput* out) override;

  const ContactSlots& slots() const { return slots_; }

 private:
  const robot::RobotModel& model_;
  ContactSlots slots_;
  Eigen::Vector3d com0_, feet_mid0_;
  Eigen::Matrix3d R_base0_;
  Eigen::VectorXd q_posture_;
};

/// The actuated-joint nominal posture of `model` (na) [rad].
Eigen::VectorXd nominalPosture(const robot::RobotModel& model);

/// A MotionOutput sized for `slots` with the nominal posture and `R_base` (every contact active,
/// static ground).
MotionOutput makeMotionOutput(const robot::RobotModel& model, int slots,
                              const Eigen::Matrix3d& R_base);

}  // namespace mocca::motion
