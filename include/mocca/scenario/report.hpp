#pragma once
// `mocca report`: the founding paper's experiments on every shipped robot, as jobs of the sweep
// engine (mocca/scenario/jobs.hpp: one cache keyed by every input and the code's version, so a
// re-run computes only what is missing), and one page (DIR/report.html, DIR/report.md) with a
// table of the paper's claims, what we measured and a verdict by a stated rule (docs/report.md).
// The experiments are the existing ones: push sweeps (pushSweepJobs), the half-bound pushes of the
// PD-vs-LQR comparison, scenario runs (their own criteria in metrics.json), plan solves, the
// time-varying LQR's gains and Monte-Carlo robustness (monteCarloJobs). Sources: report.cpp (the
// job set and the merge), report_jobs.cpp (the report's job kinds), report_rules.cpp (the verdict
// rules, no MuJoCo), report_page.cpp (Markdown, HTML, the polar plot).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "mocca/scenario/jobs.hpp"

namespace mocca::scenario {

struct ReportOptions {
  std::filesystem::path out_dir;
  /// The reduced set: the first robot only, pelvis pushes in double support, 4 directions × 4
  /// bisections, PD and LQR, one stepping-stones run (LQR) with the one video, 20 Monte-Carlo runs.
  bool quick = false;
  /// "talos", "humanoid", "light"; empty: all three (quick: talos, or the humanoid without it).
  std::vector<std::string> robots;
  int directions = 0;  ///< 0: 8 (quick 4)
  int bisections = 0;  ///< 0: 7 (quick 4)
  int mc_runs = 0;     ///< 0: 100 (quick 20)
  bool videos = true;  ///< MP4 videos of the stepping-stones (and, full, single-leg) runs
  int jobs = -1;       ///< worker processes (≤ 0: all cores)
  std::filesystem::path cache_dir;  ///< empty: out_dir/cache
  bool progress = true;             ///< a progress bar on stderr
};

/// One row of the claims table.
struct ClaimRow {
  std::string claim;                 ///< the paper's claim, short
  std::string robot;                 ///< "talos", "humanoid", "light" or "" (all)
  std::string paper;                 ///< what the paper reports
  std::string measured;              ///< what we measured
  std::string rule;                  ///< the rule the verdict follows
  std::string verdict;               ///< kPass, kFail, kPartly, kNotRun, kNotYet or kIncomplete
  std::vector<std::string> figures;  ///< paths relative to out_dir (PNG, MP4)
};

inline constexpr const char* kPass = "pass";
inline constexpr const char* kFail = "fail";
inline constexpr const char* kPartly = "partly";
inline constexpr const char* kNotRun = "not run";
inline constexpr const char* kNotYet = "not yet";
inline constexpr const char* kIncomplete = "incomplete";

struct ReportResult {
  std::vector<ClaimRow> rows;
  JobAccounting jobs;
  double wall_time_s = 0.0;
};

/// Runs (or finds in the cache) every job of the report and writes out_dir/report.{html,md},
/// report.json, figures/ and videos/. Jobs without a result leave their rows "incomplete".
/// @throws InputError for an unknown robot name or an option out of range
ReportResult runReport(const ReportOptions& options);

// ---------------------------------------------------------------------------------------------
// The verdict rules (report_rules.cpp; pure functions of the jobs' results, tested without MuJoCo)

/// A scenario run: kPass iff its metrics.json says `success` (every criterion of the scenario's
/// kind passed), else kFail; `measured` lists the criteria that failed (name, value, threshold).
std::string runVerdict(const nlohmann::json& metrics, std::string* measured);

/// A push sweep (mergePushSweep's metrics): kIncomplete if it lists failed_jobs, kPass iff
/// `success` (the unpushed run survives and every direction survives ≥ half the capture-point
/// bound), else kFail.
std::string sweepVerdict(const nlohmann::json& sweep);

/// A plan from the naive start: kPass iff it solved and setup + solve ≤ limit_ms.
std::string planVerdict(const nlohmann::json& plan, double limit_ms);

/// Stepping stones, "LQR succeeds where PD does not": kPass iff the LQR run passes and the PD run
/// fails; kPartly if both pass (the LQR succeeds, the contrast is not reproduced); kFail if the
/// LQR run fails. `pd` null: kPass/kFail from the LQR run alone is not enough, kPartly if it
/// passes.
std::string steppingStonesVerdict(const nlohmann::json& lqr, const nlohmann::json& pd);

/// The time-varying LQR couples CoM errors into the angular-momentum rate (the off-diagonal
/// gains the PD lacks): kPass iff the largest |∂κ̇_des/∂r| feedback entry (−K_W[T, r], x and y)
/// over the plan is ≥ 1 N·m/m.
std::string offDiagonalVerdict(double max_feedback_torque_per_m);

/// Monte-Carlo robustness: kPass iff the 95 % Wilson interval's lower end ≥ min_low
/// (kIncomplete if jobs failed).
std::string monteCarloVerdict(const nlohmann::json& mc, double min_low);

// ---------------------------------------------------------------------------------------------
// The page (report_page.cpp)

/// The claims table and the figures as Markdown / HTML (figure paths relative to the page).
std::string reportMarkdown(const std::vector<ClaimRow>& rows, const nlohmann::json& summary);
std::string reportHtml(const std::vector<ClaimRow>& rows, const nlohmann::json& summary);

/// One polar curve: impulse [N·s] per direction [rad] (closed: the first point is repeated).
struct PolarSeries {
  std::string title;
  std::vector<double> angle_rad, value;
};
/// A gnuplot polar plot of the series into png. @throws std::runtime_error if gnuplot fails
void plotPolar(const std::filesystem::path& png, const std::string& title,
               const std::vector<PolarSeries>& series);

}  // namespace mocca::scenario
