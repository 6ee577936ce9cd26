// The push sweep as jobs (docs/scenario.md "Sweeps as jobs"): scenarios/push.yaml, the default 8
// directions × 6 bisections, 3 s trials (49 runs: the unpushed one, then 8 direction jobs of 6
// trials), with a
// fresh cache every iteration: today's sequential sweep in this process (workers 0), and the
// local pool with 1 and 2 workers. Wall time (UseRealTime) and CPU time of the whole process tree
// (getrusage of this process and its reaped children); counters per trial. Issue 23: on 2 idle
// cores, 2 workers ≥ 1.8× faster than 1 (the serial unpushed run bounds it at 49/25 = 1.96× here),
// CPU per trial unchanged. Run alone: `build/sweep_jobs_bench` (one iteration each).

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>

#include "mocca/common/paths.hpp"
#include "mocca/scenario/jobs.hpp"
#include "mocca/scenario/push_sweep_jobs.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mocca::scenario;

double cpuSeconds() {
  double s = 0.0;
  for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    getrusage(who, &u);
    s += u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return s;
}

void BM_PushSweep(benchmark::State& state) {
  const int workers = static_cast<int>(state.range(0));
  const ScenarioSpec spec = loadScenario(mocca::sourceDir() / "scenarios/push.yaml");
  const fs::path dir =
      fs::temp_directory_path() / ("mocca_sweep_bench_" + std::to_string(getpid()));
  SweepOptions o;
  o.out_dir = dir / "out";
  o.directions = 8;
  o.bisections = 6;
  o.duration_s = 3.0;
  o.progress = false;
  int trials = 0;
  double cpu = 0.0;
  for (auto _ : state) {
    fs::remove_all(dir);
    const double c0 = cpuSeconds();
    nlohmann::json m;
    if (workers == 0) {
      m = pushSweep(spec, o);
    } else {
      const JobCache cache(dir / "cache");
      runLocal(cache, pushSweepJobs(spec, o), workers, false);
      m = mergePushSweep(spec, o, cache);
    }
    cpu += cpuSeconds() - c0;
    trials += m["trials"].get<int>();
  }
  fs::remove_all(dir);
  state.counters["trials"] = benchmark::Counter(trials, benchmark::Counter::kAvgIterations);
  state.counters["cpu_s_per_trial"] = cpu / trials;
}
BENCHMARK(BM_PushSweep)
    ->ArgName("workers")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
