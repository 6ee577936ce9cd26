#pragma once
// Scenarios: a YAML file that names a robot, a world (terrain, platform, pushes), a controller and
// a duration; running one writes a run directory (CSV log, PNG plots, optional MP4, metrics.json).
// Schema: docs/scenario.md. Sources: scenario_file.cpp (loading), run.cpp (the run loop),
// metrics.{hpp,cpp} (typed metrics), log_schema.{hpp,cpp} (log.csv), capture_point.{hpp,cpp},
// push_sweep.cpp, criteria.{hpp,cpp} (scenario kinds and their pass/fail criteria),
// perturbations.{hpp,cpp} and perturbation_run.{hpp,cpp} (the `perturbations:` block); the
// references a wbc scenario tracks come from the motion generators (mocca/motion/standing.hpp,
// single_leg.hpp).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "mocca/motion/replanner.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/capture_point.hpp"
#include "mocca/scenario/criteria.hpp"
#include "mocca/scenario/metrics.hpp"
#include "mocca/scenario/perturbations.hpp"
#include "mocca/sim/world.hpp"

namespace mocca::scenario {

/// Gains for the actuated joints whose names match `pattern` (ECMAScript regex, searched).
struct GainRule {
  std::string pattern;
  double kp = 0.0;  ///< [N·m/rad]
  double kd = 0.0;  ///< [N·m·s/rad]
};

/// The stand-in controller until the whole-body controller lands: joint PD about the nominal
/// posture plus (optionally) the constant torques that hold the nominal posture with the weight
/// spread evenly over the feet.
struct JointPdSpec {
  std::vector<GainRule> gains;  ///< first matching rule wins; every actuated joint needs one
  bool static_feedforward = true;
};

struct VideoSpec {
  double fps = 30.0;
  int width = 800;
  int height = 600;
  double distance_m = 3.0;
  double azimuth_rad = 2.2;
  double elevation_rad = -0.3;
};

/// A single-leg phase: shift the CoM over `support`, unload and lift the other foot, then swing
/// it along a sinusoid.
struct SingleLegSpec {
  std::string support;         ///< the foot that stays down
  double shift_start_s = 0.5;  ///< CoM shift towards the support foot starts [s]
  double shift_duration_s = 1.5;
  double unload_duration_s = 0.3;  ///< the lifted foot's normal-force bound ramps to 0 [s]
  double lift_height_m = 0.05;
  double lift_duration_s = 0.5;
  double swing_amplitude_m = 0.05;  ///< forward-backward sinusoid of the swing foot [m]
  double swing_frequency_hz = 0.5;

  /// The zero-bound hold after unloading, before the contact is released [s].
  static constexpr double kReleaseHold = 0.05;
  /// The swing contact is released (lift-off starts) at this time [s].
  double liftOffTime() const {
    return shift_start_s + shift_duration_s + unload_duration_s + kReleaseHold;
  }
  /// The swing foot has reached its lift height (the swing begins) at this time [s].
  double liftedTime() const { return liftOffTime() + lift_duration_s; }
};

struct ScenarioSpec {
  std::filesystem::path file;
  std::string name;
  std::filesystem::path robot_file;  ///< robot description YAML (absolute)
  double duration_s = 5.0;
  sim::WorldSpec world;
  std::string controller_type = "joint_pd";  ///< "joint_pd" or "wbc"
  JointPdSpec controller;                    ///< for joint_pd
  std::filesystem::path wbc_description;     ///< for wbc: a controller description YAML
  std::optional<SingleLegSpec> single_leg;
  /// A contact plan to follow (absolute; docs/scenario.md `plan:`): planned from the robot's
  /// initial state and executed by motion::PlanFollower. Its robot must be the scenario's; the
  /// duration defaults to the plan's; without `world.stones` the stones come from the plan.
  std::optional<std::filesystem::path> plan_file;
  /// How the simulated world differs from what the controller and the plan assume (robustness
  /// cases; docs/scenario.md "Perturbations"). Default: not at all.
  Perturbations perturbations;
  /// Re-planning while following the plan (docs/scenario.md `replan:`; motion::Replanner).
  std::optional<motion::ReplanParams> replan;
  VideoSpec video;
  /// A fall: the base below this fraction of its initial height, or a non-foot contact.
  double fall_height_fraction = 0.75;
  /// What the scenario is an experiment of (scenarioKind(), set on load).
  ScenarioKind kind = ScenarioKind::kBalance;
  /// The kind's criteria, as the file's `criteria:` block tightened them (docs/scenario.md).
  std::vector<Criterion> criteria;
};

/// Reads and validates a scenario. @throws InputError naming file, field and value.
ScenarioSpec loadScenario(const std::filesystem::path& file);

struct RunOptions {
  std::filesystem::path out_dir;
  bool video = false;
  bool progress = true;  ///< progress lines on stderr
  bool plots = true;     ///< PNG plots of the log
  /// Called every control tick after the model update, before the controller: the time and the
  /// robot's model data at the sensed state (for sweeps and tests; may be empty).
  std::function<void(double t, const robot::RobotData& data)> on_tick = nullptr;
};

/// A finished run: its figures, typed, and the metrics.json document written from them.
struct RunResult {
  RunFigures metrics;
  nlohmann::json json;
};

/// Runs a scenario, writes the run directory and returns the metrics (also in metrics.json,
/// written last: a directory without metrics.json is an incomplete run).
RunResult run(const ScenarioSpec& spec, const RunOptions& options);
/// run(spec, options).json.
nlohmann::json runScenario(const ScenarioSpec& spec, const RunOptions& options);

struct SweepOptions {
  std::filesystem::path out_dir;
  int directions = 8;
  std::vector<std::string> bodies = {"base"};
  int bisections = 6;       ///< bisection steps per direction
  double duration_s = 0.0;  ///< simulated time of each trial [s]; 0: the scenario's
  bool progress = true;
};

/// Runs the scenario's first push (its start, duration and shape; the scenario's other pushes
/// are dropped) from `directions` horizontal directions on each body and bisects on [0, 2 × the
/// capture-point bound] the largest impulse survived: a trial survives iff its run passes the
/// scenario's criteria (the push kind's, or the single-leg kind's; sweepTrialSurvived()).
/// A single_leg sweep pushes on one foot: the push must start after the swing foot has lifted,
/// and the bound uses the stance sole alone. The bound is taken at the state of an unpushed run
/// at the push's start; that run must survive too. Writes sweep.csv, sweep.png and metrics.json
/// into out_dir; returns the metrics. @throws InputError for a scenario that cannot be swept.
nlohmann::json pushSweep(const ScenarioSpec& spec, const SweepOptions& options);

/// A sweep trial survived: it had a push and its run passed every criterion (success()).
bool sweepTrialSurvived(const RunFigures& figures);

}  // namespace mocca::scenario
