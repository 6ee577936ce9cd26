#pragma once
// Internal to the PD-vs-LQR comparison (feedback_comparison*.cpp): one run group — a robot, a
// layout of the momentum rows, a support and a law — and the summary over all groups.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "mocca/scenario/feedback_comparison.hpp"
#include "mocca/scenario/scenario.hpp"

namespace mocca::scenario::detail {

struct Group {
  std::string robot, layout, support, law;  ///< e.g. humanoid, level3, single, pd_matched
  std::filesystem::path dir;                ///< runs/<robot>/<layout>/<support>/<law>
  ScenarioSpec spec;                        ///< its scenario, with the generated controller
  std::string torso;                        ///< the torso body pushed
};

/// The number `key` of direction i in a sweep's or half-bound run's result ({"directions": [...]}),
/// NaN where the result, its direction i or the key is missing (feedback_acceptance.cpp).
double directionNumber(const nlohmann::json& result, std::size_t i, const char* key);

/// Reads every group's results; writes summary.md, the per-case CSVs and plots; returns
/// summary.json's document (without the matched PD and timings).
nlohmann::json summarise(const std::vector<Group>& groups, const FeedbackComparisonOptions& o,
                         int dirs, int bisections);

/// The half-bound pushes of one group: the unpushed run, then one push at the base at half of
/// `bounds[i]` from direction i (of bounds.size(), evenly spaced); writes dir/result.json (the
/// response per direction: peak CoM deviation, recovery time, ...). Also `mocca report`'s.
void halfBoundRun(const ScenarioSpec& spec, const std::vector<double>& bounds,
                  const std::filesystem::path& dir);

}  // namespace mocca::scenario::detail
