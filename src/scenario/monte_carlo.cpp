// Monte-Carlo robustness: N randomised runs of a scenario as jobs, and their success rate.
#include "mocca/scenario/monte_carlo.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>

#include "jobs_detail.hpp"
#include "mocca/common/error.hpp"
#include "mocca/io/json.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

std::uint64_t monteCarloSeed(std::uint64_t seed, int i) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (static_cast<std::uint64_t>(i) + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

MonteCarloDraw monteCarloDraw(const MonteCarloOptions& o, std::uint64_t seed,
                              double nominal_push_start_s) {
  std::mt19937_64 rng(seed);
  // Uniform on [a, b] from 53 random bits (the same numbers on every platform).
  auto u = [&rng](double a, double b) {
    return a + (b - a) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  };
  MonteCarloDraw d;
  d.seed = seed;
  d.controller_mass_scale = u(1.0 - o.mass_spread, 1.0 + o.mass_spread);
  d.com_offset_x_m = u(-o.com_offset_m, o.com_offset_m);
  d.com_offset_y_m = u(-o.com_offset_m, o.com_offset_m);
  d.ground_friction = u(o.friction_min, o.friction_max);
  d.push_start_s = nominal_push_start_s + u(-o.push_time_spread_s, o.push_time_spread_s);
  d.push_direction_rad = u(0.0, 2.0 * std::numbers::pi);
  d.noise_seed = rng() >> 11;  // below 2^53: exact in JSON and YAML
  return d;
}

namespace {

nlohmann::json drawJson(const MonteCarloDraw& d) {
  return {{"seed", d.seed},
          {"controller_mass_scale", d.controller_mass_scale},
          {"com_offset_x_m", d.com_offset_x_m},
          {"com_offset_y_m", d.com_offset_y_m},
          {"ground_friction", d.ground_friction},
          {"push_start_s", d.push_start_s},
          {"push_direction_rad", d.push_direction_rad},
          {"noise_seed", d.noise_seed}};
}

void checkOptions(const ScenarioSpec& spec, const MonteCarloOptions& o) {
  if (spec.controller_type != "wbc") {
    throw InputError(spec.file.string(), "controller.type",
                     "'" + spec.controller_type +
                         "': Monte-Carlo robustness perturbs the controller's model masses, which "
                         "needs a wbc scenario");
  }
  if (o.runs < 1) throw InputError("", "--runs", "must be positive, got " + std::to_string(o.runs));
  if (!(o.mass_spread >= 0.0 && o.mass_spread < 1.0))
    throw InputError("", "--mass-spread",
                     "must be in [0, 1), got " + std::to_string(o.mass_spread));
  if (!(o.friction_min > 0.0 && o.friction_min <= o.friction_max))
    throw InputError("", "--friction",
                     "needs 0 < min <= max, got " + std::to_string(o.friction_min) + ", " +
                         std::to_string(o.friction_max));
}

}  // namespace

JobStages monteCarloJobs(const ScenarioSpec& spec, const MonteCarloOptions& o) {
  checkOptions(spec, o);
  const nlohmann::json inputs = scenarioInputs(spec);
  nlohmann::json base = detail::scenarioParams(spec);
  base["duration_s"] = o.duration_s > 0.0 ? o.duration_s : spec.duration_s;
  base["wrench_noise_force_n"] = o.wrench_noise_force_n;
  base["wrench_noise_torque_nm"] = o.wrench_noise_torque_nm;
  const double push_start = spec.world.pushes.empty() ? 0.0 : spec.world.pushes[0].start_s;
  JobStages stages(1);
  for (int i = 0; i < o.runs; ++i) {
    nlohmann::json p = base;
    p["run"] = i;
    p["draw"] = drawJson(monteCarloDraw(o, monteCarloSeed(o.seed, i), push_start));
    stages[0].push_back({.kind = "monte_carlo_run", .params = p, .inputs = inputs, .after = {}});
  }
  return stages;
}

namespace detail {

nlohmann::json runMonteCarloJob(const Job& job, const fs::path& dir) {
  ScenarioSpec spec = jobScenario(job.params);
  const nlohmann::json& d = job.params.at("draw");
  spec.duration_s = job.params.at("duration_s").get<double>();
  Perturbations& p = spec.perturbations;
  p.controller_mass_scale *= d.at("controller_mass_scale").get<double>();
  const Eigen::Vector3d offset(d.at("com_offset_x_m").get<double>(),
                               d.at("com_offset_y_m").get<double>(), 0.0);
  p.initial.com_offset_m = p.initial.com_offset_m.value_or(Eigen::Vector3d::Zero()) + offset;
  p.ground_friction = d.at("ground_friction").get<double>();
  p.sole_wrench_noise = {.force_n = job.params.at("wrench_noise_force_n").get<double>(),
                         .torque_nm = job.params.at("wrench_noise_torque_nm").get<double>(),
                         .seed = d.at("noise_seed").get<std::uint64_t>()};
  if (!spec.world.pushes.empty()) {
    sim::PushSpec& push = spec.world.pushes[0];
    push.start_s = d.at("push_start_s").get<double>();
    const double a = d.at("push_direction_rad").get<double>();
    push.direction = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  }
  const fs::path run_dir = dir / "run";
  const RunResult r =
      run(spec, {.out_dir = run_dir, .video = false, .progress = false, .plots = false});
  std::error_code ec;
  fs::remove_all(run_dir, ec);
  nlohmann::json out = {{"success", r.json["success"]}, {"status", r.json["status"]}};
  for (const char* k : {"max_com_deviation_m", "max_torque_ratio"}) {
    if (r.json.contains(k)) out[k] = r.json[k];
  }
  return out;
}

}  // namespace detail

nlohmann::json mergeMonteCarlo(const ScenarioSpec& spec, const MonteCarloOptions& o,
                               const JobCache& cache) {
  const JobStages stages = monteCarloJobs(spec, o);
  fs::create_directories(o.out_dir);
  std::error_code ec;
  fs::remove(o.out_dir / "metrics.json", ec);
  std::ofstream csv(o.out_dir / "monte_carlo.csv");
  csv << "run,seed,controller_mass_scale,com_offset_x_m,com_offset_y_m,ground_friction,"
         "push_start_s,push_direction_rad,noise_seed,success\n";
  nlohmann::json runs = nlohmann::json::array(), failed = nlohmann::json::array();
  int successes = 0, done = 0;
  for (const Job& job : stages[0]) {
    const nlohmann::json& d = job.params["draw"];
    nlohmann::json rec = d;
    rec["run"] = job.params["run"];
    const auto r = cache.result(job.key());
    char row[512];
    std::snprintf(row, sizeof row, "%d,%llu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%llu,",
                  job.params["run"].get<int>(),
                  static_cast<unsigned long long>(d["seed"].get<std::uint64_t>()),
                  d["controller_mass_scale"].get<double>(), d["com_offset_x_m"].get<double>(),
                  d["com_offset_y_m"].get<double>(), d["ground_friction"].get<double>(),
                  d["push_start_s"].get<double>(), d["push_direction_rad"].get<double>(),
                  static_cast<unsigned long long>(d["noise_seed"].get<std::uint64_t>()));
    csv << row;
    if (r) {
      ++done;
      const bool ok = (*r)["success"].get<bool>();
      successes += ok ? 1 : 0;
      rec["success"] = ok;
      rec["status"] = (*r)["status"];
      csv << (ok ? 1 : 0) << "\n";
    } else {
      rec["success"] = nullptr;
      failed.push_back({{"key", job.key()},
                        {"kind", job.kind},
                        {"what", "run " + std::to_string(job.params["run"].get<int>())},
                        {"problem", cache.problem(job.key())}});
      csv << "nan\n";
    }
    runs.push_back(rec);
  }
  csv.close();
  if (!csv) throw std::runtime_error("cannot write " + (o.out_dir / "monte_carlo.csv").string());
  const WilsonInterval w = wilsonInterval(successes, done);
  nlohmann::json m;
  m["success"] = failed.empty();
  m["status"] = failed.empty() ? "ok"
                               : "incomplete: " + std::to_string(failed.size()) +
                                     " jobs without a result (failed_jobs)";
  if (!failed.empty()) m["failed_jobs"] = failed;
  m["scenario"] = spec.name;
  m["runs"] = o.runs;
  m["runs_with_result"] = done;
  m["successes"] = successes;
  m["success_rate"] =
      done > 0 ? static_cast<double>(successes) / done : std::numeric_limits<double>::quiet_NaN();
  m["success_rate_wilson95_low"] = w.low;
  m["success_rate_wilson95_high"] = w.high;
  m["seed"] = o.seed;
  m["run_duration_s"] = stages[0].empty() ? 0.0 : stages[0][0].params["duration_s"].get<double>();
  m["ranges"] = {{"controller_mass_scale", {1.0 - o.mass_spread, 1.0 + o.mass_spread}},
                 {"com_offset_m", o.com_offset_m},
                 {"ground_friction", {o.friction_min, o.friction_max}},
                 {"push_time_spread_s", o.push_time_spread_s},
                 {"push_direction_rad", {0.0, 2.0 * std::numbers::pi}},
                 {"wrench_noise_force_n", o.wrench_noise_force_n},
                 {"wrench_noise_torque_nm", o.wrench_noise_torque_nm}};
  m["run_results"] = runs;
  io::writeJsonFile(o.out_dir / "metrics.json", io::encodeNonFinite(m));
  return m;
}

}  // namespace mocca::scenario
