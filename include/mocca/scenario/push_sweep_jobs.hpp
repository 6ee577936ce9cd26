#pragma once
// The push sweep as jobs (docs/scenario.md "Sweeps as jobs"): stage 0 is the unpushed run, stage 1
// one job per (direction, body), each running its own bisection from the unpushed run's state at
// the push's start (its result); the merge writes what pushSweep() writes.

#include <nlohmann/json.hpp>

#include "mocca/scenario/jobs.hpp"
#include "mocca/scenario/scenario.hpp"

namespace mocca::scenario {

/// The sweep's jobs (the scenario as loaded from spec.file, its controller spec.wbc_description).
/// @throws InputError as pushSweep() does
JobStages pushSweepJobs(const ScenarioSpec& spec, const SweepOptions& options);

/// Writes sweep.csv, sweep.png and metrics.json into options.out_dir from the cached results of
/// pushSweepJobs(spec, options): the same files as pushSweep(); a job without a result leaves its
/// direction's figures NaN, and metrics.json then lists it in `failed_jobs` (key, kind, what,
/// problem) with `success` false and status "incomplete: ...". Returns the metrics.
nlohmann::json mergePushSweep(const ScenarioSpec& spec, const SweepOptions& options,
                              const JobCache& cache);

}  // namespace mocca::scenario
