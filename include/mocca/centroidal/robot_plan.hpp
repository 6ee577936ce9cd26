#pragma once
// A contact plan set up for a robot (the plan starts from the robot): the plan's effectors checked
// against the robot's feet and point contacts, the plan aligned with the robot's measured soles,
// the contacts active at t = 0 placed at the measured sole poses, the initial CoM the robot's, and
// the planner's robot numbers (mass, reach, CoM height, leg limits) taken from its model.
//
// Alignment rule: the plan is a rigid motion (a yaw about z and a translation) away from the
// robot's world frame. The yaw is the mean of the yaw differences between the measured soles and
// the plan's feet contacts active at t = 0, the translation maps the mean of those contacts'
// positions onto the mean of the measured soles'. The whole plan (every contact) is moved by that
// motion; then each t = 0 foot contact must lie within `position_tolerance` and `angle_tolerance`
// of its measured sole (else InputError) and is set exactly to it.

#include <Eigen/Core>
#include <vector>

#include "mocca/centroidal/problem.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"

namespace mocca::centroidal {

struct RobotPlanOptions {
  double position_tolerance = 0.05;  ///< t = 0 contact vs measured sole, after alignment [m]
  double angle_tolerance = 0.15;     ///< the same for the orientation (rotation angle) [rad]
};

struct RobotPlan {
  contact::ContactPlan plan;  ///< in the robot's world frame; t = 0 feet at the measured soles
  PlannerParameters params;   ///< robot numbers, leg limits; the plan's planner: section
  /// The alignment applied: p_W = Rz(yaw) p_plan + translation.
  double yaw = 0.0;                                       ///< [rad]
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< [m]
  /// Largest distance a t = 0 foot contact moved, after the alignment, onto its measured sole [m].
  double max_first_contact_offset = 0.0;
};

/// Checks that the plan's effectors are the robot's: every effector a foot (type surface, every
/// contact's sole half-extents equal to the robot's) or a point contact (type point) of the robot,
/// and every foot of the robot present.
/// @throws mocca::InputError naming the plan file, the field (e.g.
/// "effectors[1] (right_foot).contacts[0].half_extents_m") and the mismatch
void checkEffectorsMatchRobot(const contact::ContactPlan& plan, const robot::RobotModel& model);

/// The planner's leg limits of every foot, from the model at its nominal posture
/// (robot::legGeometry): hip offset from the CoM in the base's yaw frame, leg length.
std::vector<LegLimits> legLimits(const robot::RobotModel& model);

/// Sets up `plan` for the robot. `measured`: the robot's measured state (its last update());
/// nullptr: the nominal posture at rest. Mass, reach and CoM height: the plan's overrides, else
/// the model's total mass and the description's planning numbers. The initial CoM is the
/// measured one (a plan's initial_com_m is replaced), the initial momentum zero.
/// @throws mocca::InputError for mismatched effectors (checkEffectorsMatchRobot) or a t = 0
/// contact beyond the tolerances from its measured sole
RobotPlan planForRobot(const contact::ContactPlan& plan, const robot::RobotModel& model,
                       const robot::RobotData* measured = nullptr,
                       const RobotPlanOptions& options = {});

}  // namespace mocca::centroidal
