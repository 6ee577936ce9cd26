#pragma once
// Per-call timings of `mocca bench model` and `mocca bench wbc` as the bench JSON of DESIGN.md:
// after one sort, median = t[n/2], p99 = t[n·99/100], max. (bench hqp and bench plan use their
// own percentile conventions; see bench/RESULTS.md.)

#include <algorithm>
#include <nlohmann/json.hpp>
#include <vector>

namespace mocca::cli {

/// {median_us, p99_us, max_us, n} of the timings [µs]; `us` must not be empty.
inline nlohmann::json timingCase(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  return {{"median_us", us[us.size() / 2]},
          {"p99_us", us[us.size() * 99 / 100]},
          {"max_us", us.back()},
          {"n", us.size()}};
}

}  // namespace mocca::cli
