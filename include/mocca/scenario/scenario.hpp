#pragma once
// Scenarios: a YAML file that names a robot, a world (terrain, platform, pushes), a controller and
// a duration; running one writes a run directory (CSV log, PNG plots, optional MP4, metrics.json).
// Schema: docs/scenario.md.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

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

struct ScenarioSpec {
  std::filesystem::path file;
  std::string name;
  std::filesystem::path robot_file;  ///< robot description YAML (absolute)
  double duration_s = 5.0;
  sim::WorldSpec world;
  JointPdSpec controller;
  VideoSpec video;
  /// A fall: the base below this fraction of its initial height, or a non-foot contact.
  double fall_height_fraction = 0.75;
};

/// Reads and validates a scenario. @throws InputError naming file, field and value.
ScenarioSpec loadScenario(const std::filesystem::path& file);

struct RunOptions {
  std::filesystem::path out_dir;
  bool video = false;
  bool progress = true;  ///< progress lines on stderr
};

/// Runs a scenario, writes the run directory and returns the metrics (also in metrics.json,
/// written last: a directory without metrics.json is an incomplete run).
nlohmann::json runScenario(const ScenarioSpec& spec, const RunOptions& options);

}  // namespace mocca::scenario
