#pragma once
// The job kinds (runJob dispatches on Job::kind): each runs one job in this process and returns
// its result; it throws on failure (recorded in failed.json). `dir` is the job's cache directory
// (scratch space for its runs: removed afterwards).

#include <nlohmann/json.hpp>

#include <filesystem>

#include "mocca/scenario/jobs.hpp"

namespace mocca::scenario::detail {

/// "push_unpushed": the push sweep's unpushed run (push_sweep.cpp).
nlohmann::json runPushUnpushedJob(const Job& job, const std::filesystem::path& dir);
/// "push_direction": one (direction, body)'s bisection (push_sweep.cpp).
nlohmann::json runPushDirectionJob(const Job& job, const std::filesystem::path& dir,
                                   const JobCache& cache);
/// "monte_carlo_run": one randomised run (monte_carlo.cpp).
nlohmann::json runMonteCarloJob(const Job& job, const std::filesystem::path& dir);

/// "report_sim", "report_plan", "report_half_bound", "report_gains": the report's
/// (report_jobs.cpp).
nlohmann::json runReportJob(const Job& job, const std::filesystem::path& dir,
                            const JobCache& cache);

/// The scenario a job names: params "scenario" (absolute) and, for wbc, "controller" (absolute).
ScenarioSpec jobScenario(const nlohmann::json& params);
/// The params that jobScenario reads back.
nlohmann::json scenarioParams(const ScenarioSpec& spec);

}  // namespace mocca::scenario::detail
