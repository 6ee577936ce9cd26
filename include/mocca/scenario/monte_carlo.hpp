#pragma once
// Monte-Carlo robustness (docs/scenario.md "Monte-Carlo robustness"): N runs of a wbc scenario,
// each a job (the same cache and execution as the push sweep: mocca/scenario/jobs.hpp), with the
// controller's model masses, the initial CoM, the ground friction, the first push's timing and
// direction and the noise on the sole wrenches drawn from the run's seed; the merge gives the
// success rate with its 95 % Wilson interval.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>

#include "mocca/scenario/jobs.hpp"
#include "mocca/scenario/scenario.hpp"

namespace mocca::scenario {

struct MonteCarloOptions {
  std::filesystem::path out_dir;
  int runs = 100;
  std::uint64_t seed = 1;      ///< run i's seed: monteCarloSeed(seed, i)
  double duration_s = 0.0;     ///< of each run [s]; 0: the scenario's
  double mass_spread = 0.05;   ///< controller_mass_scale ~ U[1 − s, 1 + s]
  double com_offset_m = 0.01;  ///< initial CoM offset x, y ~ U[−c, c] each [m]
  double friction_min = 0.6;   ///< ground_friction ~ U[min, max] (acting alone)
  double friction_max = 1.0;
  double push_time_spread_s = 0.1;      ///< the first push's start + U[−t, t] [s]
  double wrench_noise_force_n = 5.0;    ///< σ of the sole forces' noise [N]
  double wrench_noise_torque_nm = 0.5;  ///< σ of the sole torques' noise [N·m]
};

/// The seed of run `i` (SplitMix64 of seed + i): independent streams for every run.
std::uint64_t monteCarloSeed(std::uint64_t seed, int i);

/// The draws of one run from its seed: the perturbations applied to the scenario.
struct MonteCarloDraw {
  std::uint64_t seed = 0;
  double controller_mass_scale = 1.0;
  double com_offset_x_m = 0.0, com_offset_y_m = 0.0;
  double ground_friction = 1.0;
  double push_start_s = 0.0, push_direction_rad = 0.0;  ///< if the scenario has a push
  std::uint64_t noise_seed = 0;
};
MonteCarloDraw monteCarloDraw(const MonteCarloOptions& options, std::uint64_t seed,
                              double nominal_push_start_s);

/// One stage of `runs` jobs. @throws InputError if the scenario is not wbc-controlled (the
/// controller's masses are perturbed) or the options are out of range.
JobStages monteCarloJobs(const ScenarioSpec& spec, const MonteCarloOptions& options);

/// Writes monte_carlo.csv (one row per run: its seed, draws and verdict) and metrics.json
/// (`runs`, `successes`, `success_rate`, `success_rate_wilson95_low`/`_high`, the options, the
/// runs' records, `failed_jobs` if any) into options.out_dir; returns the metrics. `success`: every
/// run's job has a result (the rate is the finding, not a verdict).
nlohmann::json mergeMonteCarlo(const ScenarioSpec& spec, const MonteCarloOptions& options,
                               const JobCache& cache);

}  // namespace mocca::scenario
