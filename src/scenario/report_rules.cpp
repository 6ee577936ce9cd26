// The report's verdict rules (docs/report.md "Verdicts"): pure functions of the jobs' results.
#include <cstdio>

#include "mocca/io/json.hpp"
#include "mocca/scenario/report.hpp"

namespace mocca::scenario {

using nlohmann::json;

namespace {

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

std::string planVerdict(const json& plan, double limit_ms) {
  const bool solved = plan.value("status", std::string()) == "solved";
  const double ms = io::numberOr(plan, "setup_time_ms") + io::numberOr(plan, "solve_time_ms");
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
  return io::numberOr(mc, "success_rate_wilson95_low") >= min_low ? kPass : kFail;
}

}  // namespace mocca::scenario
