#pragma once
// Per-call timings of the CLI's benchmarks (`mocca bench model`, `wbc`, `hqp`, `plan`) as the
// bench JSON of DESIGN.md: after one sort, the percentiles by mocca::percentileOfSorted (the one
// rule, shared with metrics.json's timing keys) and the maximum.

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mocca/common/percentile.hpp"

namespace mocca::cli {

/// {median_<unit>, p99_<unit>, max_<unit>, n} of the timings (in that unit: "us" or "ms");
/// `t` must not be empty.
inline nlohmann::json timingCase(std::vector<double> t, const std::string& unit = "us") {
  std::sort(t.begin(), t.end());
  return {{"median_" + unit, percentileOfSorted(t, 0.5)},
          {"p99_" + unit, percentileOfSorted(t, 0.99)},
          {"max_" + unit, t.back()},
          {"n", t.size()}};
}

}  // namespace mocca::cli
