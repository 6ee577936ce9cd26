#pragma once
// Internal to the scenario module: a scenario's perturbations (mocca/scenario/perturbations.hpp)
// in a run after its set-up (simulatedWorld, controllerModel): the simulated robot's initial
// state, and the sizing of the capture pushes at their start.

#include <nlohmann/json.hpp>

#include <memory>
#include <vector>

#include "mocca/motion/plan_follower.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"
#include "mocca/scenario/perturbations.hpp"
#include "mocca/scenario/scenario.hpp"
#include "mocca/sim/world.hpp"

namespace mocca::scenario::detail {

/// A run's perturbations after the set-up: the initial state and the pushes sized on the way.
class PerturbationRun {
 public:
  /// `nominal_pushes`: the number of the scenario's own pushes (the capture pushes come after).
  PerturbationRun(const ScenarioSpec& spec, std::size_t nominal_pushes);

  /// Puts the simulated robot in its perturbed initial state (no-op without one).
  void applyInitialState(const robot::RobotModel& truth, sim::World* world) const;

  /// Before the world steps from time t by dt: sizes each capture push that starts within the
  /// step from the true state `data` and the soles loaded then (f_z > 3 % of m g).
  void beforeStep(double t, double dt, const robot::RobotModel& truth, const robot::RobotData& data,
                  sim::World* world);

  /// The follower's contact outcomes measured against the simulated surfaces: a reached contact
  /// on a perturbed stone gets its position and angle errors against the planned contact moved
  /// with its stone (SurfaceMotion::X); the others are unchanged. Remembers the largest errors
  /// against the nominal plan for report().
  std::vector<std::vector<motion::ContactOutcome>> onSimulatedSurfaces(
      const motion::PlanFollower& follower);

  /// The `perturbations` object of metrics.json: the scenario's block, the masses, each capture
  /// push's bound, impulse and peak.
  nlohmann::json report(const robot::RobotModel& truth, const robot::RobotModel& controller) const;

 private:
  const ScenarioSpec& spec_;
  std::size_t first_push_;
  struct Sized {
    bool done = false;
    double t_s = 0.0, bound_ns = 0.0, impulse_ns = 0.0, peak_n = 0.0;
    std::vector<std::string> loaded;
  };
  std::vector<Sized> sized_;
  std::vector<SurfaceMotion> motions_;  ///< of the perturbed stones
  double nominal_position_error_m_ = 0.0, nominal_angle_error_rad_ = 0.0;
  int contacts_on_moved_stones_ = 0;
};

}  // namespace mocca::scenario::detail
