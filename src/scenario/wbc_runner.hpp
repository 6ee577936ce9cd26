#pragma once
// Internal to the scenario module: the whole-body controller, its momentum feedback and the
// references a scenario gives it (the CoM reference and its smoothstep shift, the single-leg
// contact schedule and swing trajectory, the weight split while unloading, the carry-along on a
// platform). The run loop sees only tick() and the accessors below; a motion layer is to replace
// it behind the same narrow seam.
//
// Index spaces: the run loop and the world index feet in the robot model's feet() order; the
// controller indexes its contacts in its description's order. The runner maps between them
// (footOfContact) and answers the loop in feet() indices only.

#include <Eigen/Core>
#include <vector>

#include "mocca/feedback/momentum_feedback.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/scenario.hpp"
#include "mocca/sim/world.hpp"
#include "mocca/wbc/controller.hpp"

namespace mocca::scenario::detail {

class WbcRunner {
 public:
  /// @param d0 the model data at the initial state. @throws InputError (the scenario's file) for
  ///        a controller contact that is not a robot foot or a single-leg support that is not a
  ///        controller contact.
  WbcRunner(const robot::RobotModel& model, const ScenarioSpec& spec, const robot::RobotData& d0);

  /// The torques (na, actuator order) [N·m] for time t: schedules the contacts from the world's
  /// sensed feet and surface, sets the momentum-rate reference and runs the controller on `d`,
  /// the model data already updated at the world's sensed state (the controller reads it).
  const Eigen::VectorXd& tick(double t, const sim::World& world, const robot::RobotData& d);

  /// The CoM reference of the last tick (world) [m].
  const Eigen::Vector3d& comReference() const { return com_ref_; }
  /// The swing foot's position error at the last tick (0 before the swing) [m].
  double swingError() const { return swing_error_; }
  /// Single leg: the swing contact is released (the swing foot is tracked) in the current
  /// references (those of the last tick).
  bool swingTracked() const;
  /// Single leg: the swing foot's feet() index; −1 otherwise.
  int swingFoot() const;
  /// The controller's contact for robot foot `foot` (feet() index) is released in the current
  /// references.
  bool footReleased(int foot) const;
  /// The feet() index of controller contact c.
  int footOfContact(int c) const { return world_foot_[c]; }

  const wbc::ControllerReport& report() const { return controller_.report(); }
  const wbc::ControllerDescription& description() const { return desc_; }

 private:
  void preferDistribution(double t, const sim::World& world, double swing_max);
  void comReference(double t, Eigen::Vector3d* r, Eigen::Vector3d* rd, Eigen::Vector3d* rdd) const;
  void scheduleContacts(double t, const sim::World& world);

  const robot::RobotModel& model_;
  const ScenarioSpec& spec_;
  wbc::ControllerDescription desc_;
  wbc::WholeBodyController controller_;
  feedback::MomentumPd pd_;
  feedback::FeedbackOutput feedback_out_;
  wbc::References refs_;
  Eigen::Vector3d com0_, com_target_, com_ref_, swing_p0_, feet_mid0_;
  Eigen::Matrix3d swing_R0_;
  int support_ = -1, swing_ = -1;     ///< controller contact indices (single leg)
  std::vector<int> world_foot_;       ///< per controller contact: its feet() index
  std::vector<int> contact_of_foot_;  ///< per feet() index: its controller contact or −1
  double swing_error_ = 0.0;
  double unload_from_ = -1.0;  ///< the swing foot's normal force when unloading began [N]
};

}  // namespace mocca::scenario::detail
