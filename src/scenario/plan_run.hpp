#pragma once
// Internal to the scenario module: a scenario with a `plan:` (docs/scenario.md). The terrain from
// the plan (sim::stonesFromPlan on the plan aligned with the robot's nominal stance), and the plan
// stack of the run: the plan set up for the robot at its measured initial state
// (centroidal::planForRobot), its effectors ordered as the controller's contacts, the momentum
// trajectory (centroidal::planMomentum), the motion::PlanFollower, the momentum feedback law on
// the trajectory (feedback::TimeVaryingLqr for `momentum_feedback: {type: lqr}`, else the PD with
// the plan's rate as feed-forward), the re-planner of a `replan:` and the plan's metrics.

#include <memory>
#include <string>
#include <vector>

#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/feedback/momentum_feedback.hpp"
#include "mocca/motion/plan_follower.hpp"
#include "mocca/motion/replanner.hpp"
#include "mocca/scenario/plan_metrics.hpp"
#include "mocca/scenario/scenario.hpp"
#include "mocca/wbc/controller.hpp"

namespace mocca::scenario::detail {

/// The scenario's plan moved rigidly onto the robot's nominal stance (planForRobot's yaw and
/// translation), its t = 0 contacts not set onto the soles: the frame of the plan's stones.
contact::ContactPlan alignedPlan(const ScenarioSpec& spec);

/// `spec` with the stones of its plan when it has a plan and no `world.stones` of its own (else
/// `spec` unchanged). @throws InputError (the plan's or the scenario's file)
ScenarioSpec withPlanTerrain(const ScenarioSpec& spec);

struct PlanStack {
  centroidal::RobotPlan robot_plan;  ///< effectors in the controller's contact order
  centroidal::PlanResult result;
  motion::PlanFollower* follower = nullptr;  ///< owned by the caller (the generator)
  std::unique_ptr<feedback::MomentumFeedback> law;
  std::unique_ptr<PlanMetrics> metrics;
  std::vector<std::string> slot_names;
  std::string law_name;  ///< "tv_lqr" or "pd"
  /// The scenario's `replan:` (else null). Destroyed before the follower (it may be solving on
  /// the follower's trajectory).
  std::unique_ptr<motion::Replanner> replanner;
  /// The plan's summary for metrics.json (solver, cost, checks).
  nlohmann::json summary() const;
  /// The re-planner's figures for metrics.json (plan.replan; {"enabled": false} without one).
  nlohmann::json replanSummary() const;
};

/// Plans and builds the follower (returned; `stack->follower` points to it).
/// @throws InputError for a plan that does not match the robot or the controller, or that the
///         planner cannot solve (naming the scenario's plan)
std::unique_ptr<motion::PlanFollower> makePlanStack(const robot::RobotModel& model,
                                                    const motion::ContactSlots& slots,
                                                    const ScenarioSpec& spec,
                                                    const wbc::ControllerDescription& desc,
                                                    const robot::RobotData& d0, PlanStack* stack);

/// One tick of the plan's metrics: the follower's state, the measured feet, the controller.
void observePlanTick(const motion::PlanFollower& follower, const motion::MotionOutput& out,
                     const robot::RobotModel& model, const robot::RobotData& data,
                     const robot::SensorSnapshot& sensors, bool controller_ok, int other_contacts,
                     PlanTick* scratch, PlanMetrics* metrics);

}  // namespace mocca::scenario::detail
