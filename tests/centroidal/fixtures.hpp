#pragma once
// Shared inputs of the centroidal tests: the shipped plans set up for the robot they name
// (planForRobot: aligned with its soles, its CoM, mass and leg limits), plans written here with the
// mocca humanoid's numbers (robots/humanoid.yaml: 73.6 kg, reach 1.0 m, CoM 0.80 m above the
// support), a static plan and an infeasible one.

#include <filesystem>
#include <string>

#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/robot/robot_model.hpp"

namespace mocca::centroidal::testing {

inline constexpr double kHumanoidMass = 73.6;       // [kg]
inline constexpr double kHumanoidReach = 1.0;       // [m]
inline constexpr double kHumanoidComHeight = 0.80;  // [m]

inline std::filesystem::path planPath(const std::string& name) {
  return std::filesystem::path(MOCCA_SOURCE_DIR) / "plans" / (name + ".yaml");
}

struct Case {
  contact::ContactPlan plan;
  PlannerParameters params;
};

inline Case shippedCase(const std::string& name) {
  Case c;
  c.plan = contact::loadContactPlan(planPath(name));
  if (c.plan.robot) {
    const robot::RobotModel model = robot::RobotModel::fromYaml(*c.plan.robot);
    RobotPlan rp = planForRobot(c.plan, model);
    c.plan = std::move(rp.plan);
    c.params = std::move(rp.params);
    return c;
  }
  c.params = plannerParameters(c.plan, c.plan.mass.value_or(kHumanoidMass),
                               c.plan.max_contact_distance.value_or(kHumanoidReach),
                               c.plan.nominal_com_height.value_or(kHumanoidComHeight));
  return c;
}

inline Case yamlCase(const std::string& text) {
  Case c;
  c.plan = contact::parseContactPlan(text, "test-plan.yaml");
  c.params = plannerParameters(c.plan, kHumanoidMass, kHumanoidReach, kHumanoidComHeight);
  return c;
}

// Both feet down for 3 s: nothing to do.
inline const char* kStaticPlan = R"(
duration_s: 3.0
effectors:
  - name: left_foot
    half_extents_m: [0.11, 0.06]
    contacts: [{start_s: 0, end_s: 3, position_m: [0, 0.1, 0]}]
  - name: right_foot
    half_extents_m: [0.11, 0.06]
    contacts: [{start_s: 0, end_s: 3, position_m: [0, -0.1, 0]}]
)";

// One foot on a 50 deg slope with friction 0.3 and the final state at rest: the mean contact force
// must cancel gravity, which lies outside the friction cone. No CoM motion can balance over it.
inline const char* kInfeasiblePlan = R"(
duration_s: 2.0
effectors:
  - name: left_foot
    half_extents_m: [0.11, 0.06]
    friction: 0.3
    contacts: [{start_s: 0, end_s: 2, position_m: [0, 0, 0], rpy_rad: [0, 0.8727, 0]}]
)";

}  // namespace mocca::centroidal::testing
