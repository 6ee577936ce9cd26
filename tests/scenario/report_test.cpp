// The report's verdict rules (mocca/scenario/report.hpp), without MuJoCo: each rule on results
// that pass, fail and sit at the rule's edge.
#include <gtest/gtest.h>

#include "mocca/scenario/report.hpp"

namespace mocca::scenario {
namespace {

using nlohmann::json;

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

// report.json's summary of a quick report (the page's header line).
json quickSummary() {
  return {{"quick", true},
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
}

TEST(ReportPage, TableHasEveryRowWithItsVerdictAndRelativeFigures) {
  std::vector<ClaimRow> rows = {
      {"Claim A", "talos", "paper a", "measured a", "rule a", kPass, {"figures/a.png"}},
      {"Claim <B>", "humanoid", "p", "m", "r", kFail, {"runs/x/video.mp4"}}};
  const json s = quickSummary();
  const std::string md = reportMarkdown(rows, s), html = reportHtml(rows, s);
  EXPECT_NE(md.find("| 1 | Claim A | TALOS |"), std::string::npos);
  EXPECT_NE(md.find("**fail**"), std::string::npos);
  EXPECT_NE(html.find("Claim &lt;B&gt;"), std::string::npos);
  EXPECT_NE(html.find("<video controls preload=\"metadata\" src=\"runs/x/video.mp4\">"),
            std::string::npos);
  EXPECT_NE(html.find("<img src=\"figures/a.png\""), std::string::npos);
  EXPECT_NE(html.find("class=\"v pass\""), std::string::npos);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(ReportPage, AFigureSharedByRowsIsShownOnce) {
  const std::vector<ClaimRow> rows = {
      {"LQR pushes", "talos", "p", "m", "r", kFail, {"figures/polar.png"}},
      {"LQR better", "talos", "p", "m", "r", kFail, {"figures/polar.png", "figures/b.png"}}};
  const json s = quickSummary();
  const std::string md = reportMarkdown(rows, s), html = reportHtml(rows, s);
  EXPECT_EQ(count(md, "![figures/polar.png]"), 1u);
  EXPECT_EQ(count(md, "See [figures/polar.png](figures/polar.png) above."), 1u);
  EXPECT_EQ(count(md, "![figures/b.png]"), 1u);
  EXPECT_EQ(count(html, "<img src=\"figures/polar.png\""), 1u);
  EXPECT_EQ(count(html, "See <a href=\"figures/polar.png\">"), 1u);
}

}  // namespace
}  // namespace mocca::scenario
