// The report's verdict rules (mocca/scenario/report.hpp), without MuJoCo: each rule on results
// that pass, fail and sit at the rule's edge.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mocca/scenario/report.hpp"

namespace mocca::scenario {
namespace {

using nlohmann::json;

json sweep(const std::vector<double>& survived, double bound) {
  json d = json::array();
  for (double s : survived) d.push_back({{"survived_ns", s}, {"capture_point_bound_ns", bound}});
  return {{"directions", d}, {"success", true}};
}

json half(std::vector<double> peak, std::vector<double> recovery) {
  json d = json::array();
  for (std::size_t i = 0; i < peak.size(); ++i) {
    d.push_back({{"peak_com_deviation_m", peak[i]},
                 {"recovery_time_s", std::isnan(recovery[i]) ? json() : json(recovery[i])}});
  }
  return {{"directions", d}};
}

TEST(ReportRules, RunVerdictFollowsTheScenarioCriteria) {
  json m = {{"success", false},
            {"criteria",
             {{{"name", "fell"},
               {"comparison", "<="},
               {"value", 1.0},
               {"threshold", 0.0},
               {"pass", false}},
              {{"name", "rest_time_s"},
               {"comparison", "<="},
               {"value", 1.0},
               {"threshold", 3.0},
               {"pass", true}}}}};
  std::string why;
  EXPECT_EQ(runVerdict(m, &why), kFail);
  EXPECT_NE(why.find("fell"), std::string::npos);
  EXPECT_EQ(why.find("rest_time_s"), std::string::npos);  // only the failed criteria
  m["success"] = true;
  m["criteria"][0]["pass"] = true;
  EXPECT_EQ(runVerdict(m, &why), kPass);
  EXPECT_EQ(why, "all criteria pass");
}

TEST(ReportRules, SweepVerdict) {
  EXPECT_EQ(sweepVerdict({{"success", true}}), kPass);
  EXPECT_EQ(sweepVerdict({{"success", false}}), kFail);
  EXPECT_EQ(sweepVerdict({{"success", true}, {"failed_jobs", json::array({1})}}), kIncomplete);
}

TEST(ReportRules, LqrAcceptanceSurvivalAllowsOneBisectionStep) {
  // bound 10, 4 bisections: step 2 × 10 / 16 = 1.25 N·s.
  const json pd = sweep({10, 10, 10, 10}, 10.0);
  const json good = half({0.01, 0.01, 0.01, 0.01}, {0.5, 0.5, 0.5, 0.5});
  const json worse = half({0.02, 0.02, 0.02, 0.02}, {0.6, 0.6, 0.6, 0.6});
  auto a = lqrAcceptance(sweep({8.75, 10, 10, 10}, 10.0), pd, good, worse, 4);
  EXPECT_EQ(a["survive_misses"], 0);
  EXPECT_TRUE(a["ok"].get<bool>());
  a = lqrAcceptance(sweep({8.7, 10, 10, 10}, 10.0), pd, good, worse, 4);
  EXPECT_EQ(a["survive_misses"], 1);
  EXPECT_FALSE(a["ok"].get<bool>());
  // A direction without a result (NaN) is a miss.
  a = lqrAcceptance(sweep({std::numeric_limits<double>::quiet_NaN(), 10, 10, 10}, 10.0), pd, good,
                    worse, 4);
  EXPECT_EQ(a["survive_misses"], 1);
}

TEST(ReportRules, LqrAcceptanceNeedsThreeQuartersOfTheDirections) {
  const json s = sweep({10, 10, 10, 10}, 10.0);
  const json pd = half({0.02, 0.02, 0.02, 0.02}, {0.6, 0.6, 0.6, 0.6});
  // Better (peak and recovery) in 3 of 4: needed 3.
  auto a = lqrAcceptance(s, s, half({0.01, 0.01, 0.01, 0.03}, {0.5, 0.5, 0.5, 0.5}), pd, 4);
  EXPECT_EQ(a["directions_better"], 3);
  EXPECT_EQ(a["directions_needed"], 3);
  EXPECT_TRUE(a["ok"].get<bool>());
  // 2 of 4: not enough; a lower peak with a later recovery does not count.
  a = lqrAcceptance(s, s, half({0.01, 0.01, 0.01, 0.03}, {0.5, 0.5, 0.7, 0.5}), pd, 4);
  EXPECT_EQ(a["directions_better"], 2);
  EXPECT_FALSE(a["ok"].get<bool>());
  // Never recovering (NaN) is worse than any recovery time, and equal to the PD's never.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  a = lqrAcceptance(s, s, half({0.01, 0.01, 0.01, 0.01}, {nan, nan, 0.5, 0.5}), pd, 4);
  EXPECT_EQ(a["directions_better"], 2);
  a = lqrAcceptance(s, s, half({0.01, 0.01, 0.01, 0.01}, {nan, nan, 0.5, 0.5}),
                    half({0.02, 0.02, 0.02, 0.02}, {nan, nan, 0.6, 0.6}), 4);
  EXPECT_EQ(a["directions_better"], 4);
  // 8 directions need 6.
  const json s8 = sweep(std::vector<double>(8, 10.0), 10.0);
  a = lqrAcceptance(s8, s8, half(std::vector<double>(8, 0.01), std::vector<double>(8, 0.5)),
                    half(std::vector<double>(8, 0.02), std::vector<double>(8, 0.6)), 7);
  EXPECT_EQ(a["directions_needed"], 6);
  // Without half-bound results the half-bound part fails.
  a = lqrAcceptance(s, s, json(), pd, 4);
  EXPECT_FALSE(a["ok"].get<bool>());
}

TEST(ReportRules, PlanVerdict) {
  EXPECT_EQ(planVerdict({{"status", "solved"}, {"setup_time_ms", 10.0}, {"solve_time_ms", 990.0}},
                        1000.0),
            kPass);
  EXPECT_EQ(planVerdict({{"status", "solved"}, {"setup_time_ms", 10.0}, {"solve_time_ms", 991.0}},
                        1000.0),
            kFail);
  EXPECT_EQ(
      planVerdict({{"status", "max_iterations"}, {"setup_time_ms", 1.0}, {"solve_time_ms", 1.0}},
                  1000.0),
      kFail);
}

TEST(ReportRules, SteppingStonesVerdict) {
  const json ok = {{"success", true}}, bad = {{"success", false}};
  EXPECT_EQ(steppingStonesVerdict(ok, bad), kPass);
  EXPECT_EQ(steppingStonesVerdict(ok, ok), kPartly);
  EXPECT_EQ(steppingStonesVerdict(ok, json()), kPartly);
  EXPECT_EQ(steppingStonesVerdict(bad, bad), kFail);
  EXPECT_EQ(steppingStonesVerdict(bad, ok), kFail);
}

TEST(ReportRules, OffDiagonalAndMonteCarlo) {
  EXPECT_EQ(offDiagonalVerdict(1.0), kPass);
  EXPECT_EQ(offDiagonalVerdict(0.99), kFail);
  EXPECT_EQ(monteCarloVerdict({{"success_rate_wilson95_low", 0.81}}, 0.8), kPass);
  EXPECT_EQ(monteCarloVerdict({{"success_rate_wilson95_low", 0.79}}, 0.8), kFail);
  EXPECT_EQ(
      monteCarloVerdict({{"success_rate_wilson95_low", 0.9}, {"failed_jobs", json::array()}}, 0.8),
      kIncomplete);
}

TEST(ReportPage, TableHasEveryRowWithItsVerdictAndRelativeFigures) {
  std::vector<ClaimRow> rows = {
      {"Claim A", "talos", "paper a", "measured a", "rule a", kPass, {"figures/a.png"}},
      {"Claim <B>", "humanoid", "p", "m", "r", kFail, {"runs/x/video.mp4"}}};
  const json s = {{"quick", true},
                  {"robots", {"talos"}},
                  {"directions", 4},
                  {"bisections", 4},
                  {"monte_carlo_runs", 20},
                  {"jobs_total", 3},
                  {"jobs_cached", 1},
                  {"jobs_ran", 2},
                  {"jobs_not_done", 0},
                  {"wall_time_s", 1.0},
                  {"code_version", {{"commit", "abc"}}}};
  const std::string md = reportMarkdown(rows, s), html = reportHtml(rows, s);
  EXPECT_NE(md.find("| 1 | Claim A | TALOS |"), std::string::npos);
  EXPECT_NE(md.find("**fail**"), std::string::npos);
  EXPECT_NE(html.find("Claim &lt;B&gt;"), std::string::npos);
  EXPECT_NE(html.find("<video controls preload=\"metadata\" src=\"runs/x/video.mp4\">"),
            std::string::npos);
  EXPECT_NE(html.find("<img src=\"figures/a.png\""), std::string::npos);
  EXPECT_NE(html.find("class=\"v pass\""), std::string::npos);
}

}  // namespace
}  // namespace mocca::scenario
