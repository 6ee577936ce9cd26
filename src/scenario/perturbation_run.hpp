#pragma once
// Internal to the scenario module: a scenario's perturbations (mocca/scenario/perturbations.hpp)
// in a run. The simulated world (perturbed stones, the capture pushes appended at zero force),
// the controller's model (masses scaled; the world keeps the true model), the simulated robot's
// initial state, and the sizing of the capture pushes at their start.

#include <nlohmann/json.hpp>

#include <memory>
#include <vector>

#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"
#include "mocca/scenario/perturbations.hpp"
#include "mocca/scenario/scenario.hpp"
#include "mocca/sim/world.hpp"

namespace mocca::scenario::detail {

/// The world the simulation runs: spec.world (with the plan's stones already, withPlanTerrain)
/// with its stones perturbed and the capture pushes appended (peak 0 until sized).
/// @throws InputError (the scenario's file, the perturbation's field)
sim::WorldSpec simulatedWorld(const ScenarioSpec& spec);

/// The controller's model: `truth` with its masses scaled (robot::scaleMasses on a copy of its
/// MuJoCo model), or nullptr when the scenario does not perturb it.
std::unique_ptr<robot::RobotModel> controllerModel(const ScenarioSpec& spec,
                                                   const robot::RobotModel& truth);

/// A run's perturbations after the set-up: the initial state and the pushes sized on the way.
class PerturbationRun {
 public:
  /// `nominal_pushes`: the number of the scenario's own pushes (the capture pushes come after).
  PerturbationRun(const ScenarioSpec& spec, std::size_t nominal_pushes);

  /// Puts the simulated robot in its perturbed initial state (no-op without one).
  void applyInitialState(const robot::RobotModel& truth, sim::World* world) const;

  /// Before the world steps from time t by dt: sizes each capture push that starts within the
  /// step from the true state `data` and the soles loaded then (f_z > 3 % of m g).
  void beforeStep(double t, double dt, const robot::RobotModel& truth,
                  const robot::RobotData& data, sim::World* world);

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
};

}  // namespace mocca::scenario::detail
