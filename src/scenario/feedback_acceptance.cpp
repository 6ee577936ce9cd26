// Issue 20's acceptance of a feedback law against a base law (compare-feedback's summary and
// `mocca report`): a pure function of the sweeps' and half-bound jobs' results.
#include <cmath>
#include <limits>
#include <numbers>

#include "feedback_comparison_detail.hpp"
#include "mocca/io/json.hpp"
#include "mocca/scenario/feedback_comparison.hpp"

namespace mocca::scenario {

using nlohmann::json;

namespace {

// NaN (never recovered) compares as +∞.
double orInf(double x) { return std::isnan(x) ? std::numeric_limits<double>::infinity() : x; }

// Entry i of j["directions"], null if there is none.
json directionAt(const json& j, std::size_t i) {
  if (!j.is_object() || !j.contains("directions")) return nullptr;
  const json& d = j["directions"];
  return d.is_array() && i < d.size() ? d[i] : json(nullptr);
}

std::size_t directionCount(const json& j) {
  if (!j.is_object() || !j.contains("directions") || !j["directions"].is_array()) return 0;
  return j["directions"].size();
}

}  // namespace

namespace detail {

double directionNumber(const json& result, std::size_t i, const char* key) {
  return io::numberOr(directionAt(result, i), key);
}

}  // namespace detail

json feedbackAcceptance(const std::vector<SweepPair>& sweeps, const json& law_half,
                        const json& base_half, int bisections) {
  const std::size_t dirs = sweeps.empty() ? 0 : directionCount(sweeps.front().base);
  int misses = 0, sweeps_missing = 0;
  json miss_list = json::array();
  for (const SweepPair& s : sweeps) {
    const std::size_t n = directionCount(s.base);
    if (n == 0) {
      ++sweeps_missing;
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const json b = directionAt(s.base, i);
      const json l = directionAt(s.law, i);
      const double bound = io::numberOr(b, "capture_point_bound_ns");
      const double step = 2.0 * bound / std::pow(2.0, bisections);
      const double jb = io::numberOr(b, "survived_ns");
      const double jl = io::numberOr(l, "survived_ns");
      if (jl >= jb - step - 1e-9) continue;  // false for NaN: a missing result is a miss
      ++misses;
      miss_list.push_back(
          {{"body", s.body},
           {"direction_rad",
            io::numberOr(b, "direction_rad",
                         2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n))},
           {"survived_ns", io::toJson(jl)},
           {"base_survived_ns", io::toJson(jb)},
           {"step_ns", io::toJson(step)}});
    }
  }
  int better = 0, peak_le = 0, recovery_le = 0, compared = 0;
  for (std::size_t i = 0; i < dirs; ++i) {
    const json a = directionAt(law_half, i);
    const json c = directionAt(base_half, i);
    if (a.is_null() || c.is_null()) continue;
    const bool p =
        io::numberOr(a, "peak_com_deviation_m") <= io::numberOr(c, "peak_com_deviation_m");
    const bool r =
        orInf(io::numberOr(a, "recovery_time_s")) <= orInf(io::numberOr(c, "recovery_time_s"));
    peak_le += p;
    recovery_le += r;
    better += p && r;
    ++compared;
  }
  const int n = static_cast<int>(dirs);
  const int need = (3 * n + 3) / 4;  // 6 of 8, 3 of 4
  const bool survive_ok = n > 0 && misses == 0 && sweeps_missing == 0;
  const bool half_ok = n > 0 && compared == n && better >= need;
  return {{"survive_misses", misses},
          {"survive_miss_list", miss_list},
          {"sweeps_missing", sweeps_missing},
          {"survive_ok", survive_ok},
          {"directions", n},
          {"directions_better", better},
          {"directions_peak_le", peak_le},
          {"directions_recovery_le", recovery_le},
          {"directions_compared", compared},
          {"directions_needed", need},
          {"half_bound_ok", half_ok},
          {"ok", survive_ok && half_ok}};
}

}  // namespace mocca::scenario
