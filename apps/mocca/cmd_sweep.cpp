// `mocca push-sweep`, `mocca monte-carlo` and `mocca job run`: sweeps as jobs, run in this process
// (--jobs 0), on local cores (the default) or on Slurm (--slurm); docs/scenario.md "Sweeps as
// jobs".
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "mocca/common/error.hpp"
#include "mocca/io/json.hpp"
#include "mocca/scenario/jobs.hpp"
#include "mocca/scenario/monte_carlo.hpp"
#include "mocca/scenario/push_sweep_jobs.hpp"

namespace mocca::cli {

namespace fs = std::filesystem;

namespace {

// The options every sweep command shares: how its jobs run.
struct JobCli {
  int jobs = -1;
  std::string cache;
  bool slurm = false, wait = false, merge_only = false, quiet = false;
  std::vector<std::string> sbatch_args;
};

void addJobOptions(CLI::App* app, JobCli& j) {
  app->add_option("--jobs,-j", j.jobs,
                  "worker processes (default: all cores); 0: today's sequential sweep in this "
                  "process, without the cache");
  app->add_option("--cache", j.cache,
                  "job cache directory (default: OUT/cache): results are keyed by a hash of "
                  "every input and the code's version; only missing jobs run");
  app->add_flag("--slurm", j.slurm,
                "submit the missing jobs as Slurm job arrays (sbatch --array), the merge as a "
                "dependent job (--dependency=afterany) that writes OUT");
  app->add_option("--sbatch-arg", j.sbatch_args,
                  "an extra sbatch option for every submitted job (repeatable), e.g. "
                  "--sbatch-arg=--partition=batch")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app->add_flag("--wait", j.wait, "with --slurm: wait for the merge job; its exit code");
  app->add_flag("--merge-only", j.merge_only,
                "run nothing: merge what the cache holds (the Slurm merge job)");
  app->add_flag("--quiet", j.quiet, "no progress lines on stderr");
}

std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

fs::path selfExe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the mocca executable (/proc/self/exe)");
  return p;
}

fs::path cacheDir(const JobCli& j, const std::string& out) {
  return fs::absolute(j.cache.empty() ? fs::path(out) / "cache" : fs::path(j.cache));
}

// Runs a sweep's jobs as `j` says and merges; or submits them to Slurm (the merge job re-runs
// this command with `merge_args` + --merge-only). Returns the exit code: the merge's, 0 after a
// submission without --wait.
int execute(const JobCli& j, const std::string& out, const scenario::JobStages& stages,
            std::vector<std::string> merge_args, const std::function<int()>& merge) {
  const scenario::JobCache cache(cacheDir(j, out));
  if (j.merge_only) return merge();
  if (j.slurm) {
    std::error_code ec;
    fs::create_directories(out);
    fs::remove(fs::path(out) / "metrics.json", ec);
    scenario::SlurmOptions so;
    so.mocca = selfExe();
    so.work_dir = fs::absolute(out);
    so.sbatch_args = j.sbatch_args;
    so.wait = j.wait;
    merge_args.insert(merge_args.end(), {"--cache", cache.root().string(), "--merge-only"});
    so.merge_command = shellQuote(so.mocca.string());
    for (const auto& a : merge_args) so.merge_command += " " + shellQuote(a);
    return scenario::submitSlurm(cache, stages, so);
  }
  const scenario::JobAccounting acc = scenario::runLocal(cache, stages, j.jobs, !j.quiet);
  nlohmann::json a = {{"total", acc.total}, {"cached", acc.cached}, {"ran", acc.ran}};
  a["not_done"] = nlohmann::json::array();
  for (const auto& k : acc.not_done) {
    a["not_done"].push_back({{"key", k}, {"problem", cache.problem(k)}});
  }
  fs::create_directories(out);
  io::writeJsonFile(fs::path(out) / "jobs.json", a);
  if (!j.quiet) {
    std::fprintf(stderr, "jobs: %d in all, %d cached, %d ran, %zu without a result (%s)\n",
                 acc.total, acc.cached, acc.ran, acc.not_done.size(), cache.root().c_str());
  }
  return merge();
}

int sweepExit(const nlohmann::json& m) {
  if (m.contains("failed_jobs")) return 3;
  return m["success"].get<bool>() ? 0 : 1;
}

}  // namespace

void registerPushSweep(CLI::App& app, Action& selected) {
  auto* sw = app.add_subcommand(
      "push-sweep",
      "Bisect the largest push survived per direction, vs the capture-point bound. Each "
      "(direction, body) is a job (after one unpushed run); exit 0 on success, 1 if the sweep "
      "fails, 2 on bad input, 3 if jobs failed or were killed (metrics.json: failed_jobs)");
  static std::string file, out, bodies = "base", controller;
  static int directions = 8, bisections = 6;
  static double duration = 0.0;
  static JobCli j;
  sw->add_option("SCENARIO", file,
                 "scenario YAML with a push (the first push's start, duration and shape are used)")
      ->required();
  sw->add_option("--out", out, "output directory (sweep.csv, sweep.png, metrics.json)")->required();
  sw->add_option("--directions", directions, "number of horizontal directions")
      ->check(CLI::PositiveNumber);
  sw->add_option("--bisections", bisections, "bisection steps per direction")
      ->check(CLI::NonNegativeNumber);
  sw->add_option("--controller", controller,
                 "controller description YAML replacing the scenario's (wbc scenarios)");
  sw->add_option("--bodies", bodies, "comma-separated bodies to push ('base' = floating base)");
  sw->add_option("--duration", duration,
                 "simulated time of each trial [s] (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  addJobOptions(sw, j);
  sw->callback([&selected] {
    selected = [] {
      const auto spec = loadScenarioWith(file, controller);
      scenario::SweepOptions o;
      o.out_dir = out;
      o.directions = directions;
      o.bisections = bisections;
      o.duration_s = duration;
      o.progress = !j.quiet;
      o.bodies.clear();
      std::stringstream ss(bodies);
      for (std::string b; std::getline(ss, b, ',');) o.bodies.push_back(b);
      auto print = [](const nlohmann::json& m) {
        std::printf("%s\n", io::encodeNonFinite(m).dump(2).c_str());
        return sweepExit(m);
      };
      if (j.jobs == 0 && !j.slurm && !j.merge_only) return print(scenario::pushSweep(spec, o));
      const scenario::JobStages stages = scenario::pushSweepJobs(spec, o);
      std::vector<std::string> args = {"push-sweep",   fs::absolute(file).string(),
                                       "--out",        fs::absolute(out).string(),
                                       "--directions", std::to_string(directions),
                                       "--bisections", std::to_string(bisections),
                                       "--bodies",     bodies};
      if (duration > 0.0) args.insert(args.end(), {"--duration", num(duration)});
      if (!controller.empty()) {
        args.insert(args.end(), {"--controller", fs::absolute(controller).string()});
      }
      return execute(j, out, stages, args, [&] {
        return print(scenario::mergePushSweep(spec, o, scenario::JobCache(cacheDir(j, out))));
      });
    };
  });
}

void registerMonteCarlo(CLI::App& app, Action& selected) {
  auto* mc = app.add_subcommand(
      "monte-carlo",
      "Monte-Carlo robustness: N runs of a wbc scenario with the controller's masses (±5 %), the "
      "initial CoM, the ground friction, the first push's timing and direction and the sole "
      "wrenches' noise randomised (seeded); the success rate with its 95 % Wilson interval. "
      "Exit 0 if every run has a result, 2 on bad input, 3 if jobs failed or were killed");
  static std::string file, out, controller;
  static scenario::MonteCarloOptions o;
  static bool quick = false;
  static JobCli j;
  mc->add_option("SCENARIO", file, "scenario YAML (wbc controller)")->required();
  mc->add_option("--out", out, "output directory (monte_carlo.csv, metrics.json)")->required();
  mc->add_option("--runs", o.runs, "number of runs (default 100)")->check(CLI::PositiveNumber);
  mc->add_flag("--quick", quick, "20 runs (unless --runs is given)");
  mc->add_option("--seed", o.seed, "the sweep's seed (run i's: SplitMix64(seed + i))");
  mc->add_option("--duration", o.duration_s,
                 "simulated time of each run [s] (default: the "
                 "scenario's)")
      ->check(CLI::PositiveNumber);
  mc->add_option("--controller", controller,
                 "controller description YAML replacing the "
                 "scenario's");
  mc->add_option("--mass-spread", o.mass_spread,
                 "controller_mass_scale ~ U[1 - s, 1 + s] (default 0.05)");
  mc->add_option("--com-offset", o.com_offset_m, "initial CoM offset x, y ~ U[-c, c] [m]");
  mc->add_option("--friction-min", o.friction_min, "ground friction ~ U[min, max]");
  mc->add_option("--friction-max", o.friction_max, "ground friction ~ U[min, max]");
  mc->add_option("--push-time-spread", o.push_time_spread_s, "push start + U[-t, t] [s]");
  mc->add_option("--noise-force", o.wrench_noise_force_n, "σ of the sole forces' noise [N]");
  mc->add_option("--noise-torque", o.wrench_noise_torque_nm, "σ of the sole torques' noise [N·m]");
  addJobOptions(mc, j);
  mc->callback([&selected, mc] {
    selected = [mc] {
      const auto spec = loadScenarioWith(file, controller);
      if (quick && mc->count("--runs") == 0) o.runs = 20;
      o.out_dir = out;
      if (j.jobs == 0) j.jobs = 1;  // jobs always: one worker
      const scenario::JobStages stages = scenario::monteCarloJobs(spec, o);
      std::vector<std::string> args = {"monte-carlo",
                                       fs::absolute(file).string(),
                                       "--out",
                                       fs::absolute(out).string(),
                                       "--runs",
                                       std::to_string(o.runs),
                                       "--seed",
                                       std::to_string(o.seed),
                                       "--mass-spread",
                                       num(o.mass_spread),
                                       "--com-offset",
                                       num(o.com_offset_m),
                                       "--friction-min",
                                       num(o.friction_min),
                                       "--friction-max",
                                       num(o.friction_max),
                                       "--push-time-spread",
                                       num(o.push_time_spread_s),
                                       "--noise-force",
                                       num(o.wrench_noise_force_n),
                                       "--noise-torque",
                                       num(o.wrench_noise_torque_nm)};
      if (o.duration_s > 0.0) args.insert(args.end(), {"--duration", num(o.duration_s)});
      if (!controller.empty()) {
        args.insert(args.end(), {"--controller", fs::absolute(controller).string()});
      }
      return execute(j, out, stages, args, [&] {
        const auto m = scenario::mergeMonteCarlo(spec, o, scenario::JobCache(cacheDir(j, out)));
        std::fprintf(stderr,
                     "monte-carlo %s: %d of %d runs succeeded (rate %.3f, 95 %% Wilson "
                     "[%.3f, %.3f])\n",
                     spec.name.c_str(), m["successes"].get<int>(), m["runs_with_result"].get<int>(),
                     io::toDouble(m["success_rate"]), m["success_rate_wilson95_low"].get<double>(),
                     m["success_rate_wilson95_high"].get<double>());
        nlohmann::json summary = m;
        summary.erase("run_results");
        std::printf("%s\n", io::encodeNonFinite(summary).dump(2).c_str());
        return sweepExit(m);
      });
    };
  });
}

void registerJob(CLI::App& app, Action& selected) {
  auto* job = app.add_subcommand("job", "Sweep jobs (what local workers and Slurm tasks run)");
  job->require_subcommand(1);
  auto* run = job->add_subcommand(
      "run",
      "Run one job of a cache (CACHE/<key>/job.json): writes result.json or failed.json; "
      "exit 0 iff it succeeded");
  static std::string dir;
  run->add_option("DIR", dir, "the job's cache directory")->required();
  run->callback([&selected] { selected = [] { return scenario::runJob(dir); }; });
}

}  // namespace mocca::cli
