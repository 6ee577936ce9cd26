// The report's verdict rules (docs/report.md "Verdicts"): pure functions of the jobs' results.
#include <cmath>
#include <cstdio>
#include <limits>

#include "mocca/io/json.hpp"
#include "mocca/scenario/report.hpp"

namespace mocca::scenario {

using nlohmann::json;

namespace {

double num(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return io::toDouble(j[key]);
}

// NaN (never recovered) compares as +∞.
double orInf(double x) { return std::isnan(x) ? std::numeric_limits<double>::infinity() : x; }

std::string fmtValue(const json& v) {
  if (v.is_number()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v.get<double>());
    return b;
  }
  return v.dump();
}

}  // namespace

std::string runVerdict(const json& metrics, std::string* measured) {
  const bool ok = metrics.value("success", false);
  if (measured) {
    std::string failed;
    if (metrics.contains("criteria")) {
      for (const auto& c : metrics["criteria"]) {
        if (c.value("pass", true)) continue;
        if (!failed.empty()) failed += "; ";
        failed += c.value("name", std::string("?")) + " " + fmtValue(c["value"]) + " (" +
                  c.value("comparison", std::string("?")) + " " + fmtValue(c["threshold"]) + ")";
      }
    }
    *measured = failed.empty() ? "all criteria pass" : "failed: " + failed;
  }
  return ok ? kPass : kFail;
}

std::string sweepVerdict(const json& sweep) {
  if (sweep.contains("failed_jobs")) return kIncomplete;
  return sweep.value("success", false) ? kPass : kFail;
}

json lqrAcceptance(const json& lqr_sweep, const json& pd_sweep, const json& lqr_half,
                   const json& pd_half, int bisections) {
  int misses = 0, better = 0, compared = 0;
  const json& dl = lqr_sweep.at("directions");
  const json& db = pd_sweep.at("directions");
  const std::size_t dirs = std::min(dl.size(), db.size());
  for (std::size_t i = 0; i < dirs; ++i) {
    const double bound = num(db[i], "capture_point_bound_ns");
    const double step = 2.0 * bound / std::pow(2.0, bisections);
    const double jl = num(dl[i], "survived_ns");
    const double jb = num(db[i], "survived_ns");
    if (!(jl >= jb - step - 1e-9)) ++misses;  // NaN (no result) is a miss
  }
  const int need = (3 * static_cast<int>(dirs) + 3) / 4;  // 6 of 8, 3 of 4
  if (lqr_half.is_object() && pd_half.is_object()) {
    const json& hl = lqr_half.at("directions");
    const json& hb = pd_half.at("directions");
    for (std::size_t i = 0; i < std::min(hl.size(), hb.size()); ++i) {
      const bool p = num(hl[i], "peak_com_deviation_m") <= num(hb[i], "peak_com_deviation_m");
      const bool r = orInf(num(hl[i], "recovery_time_s")) <= orInf(num(hb[i], "recovery_time_s"));
      better += p && r;
      ++compared;
    }
  }
  const bool ok = dirs > 0 && misses == 0 && compared == static_cast<int>(dirs) && better >= need;
  return {{"survive_misses", misses},        {"directions", dirs},
          {"directions_better", better},     {"directions_needed", need},
          {"directions_compared", compared}, {"ok", ok}};
}

std::string planVerdict(const json& plan, double limit_ms) {
  const bool solved = plan.value("status", std::string()) == "solved";
  const double ms = num(plan, "setup_time_ms") + num(plan, "solve_time_ms");
  return solved && ms <= limit_ms ? kPass : kFail;
}

std::string steppingStonesVerdict(const json& lqr, const json& pd) {
  const bool l = lqr.value("success", false);
  if (!l) return kFail;
  if (pd.is_null()) return kPartly;
  return pd.value("success", false) ? kPartly : kPass;
}

std::string offDiagonalVerdict(double max_feedback_torque_per_m) {
  return max_feedback_torque_per_m >= 1.0 ? kPass : kFail;
}

std::string monteCarloVerdict(const json& mc, double min_low) {
  if (mc.contains("failed_jobs")) return kIncomplete;
  return num(mc, "success_rate_wilson95_low") >= min_low ? kPass : kFail;
}

}  // namespace mocca::scenario
