// `mocca report --out DIR`: the founding paper's experiments on every shipped robot, as jobs of
// the sweep engine (cached), and one page of the claims with verdicts (docs/report.md).
#include <cstdio>
#include <sstream>

#include "commands.hpp"
#include "mocca/scenario/report.hpp"

namespace mocca::cli {

void registerReport(CLI::App& app, Action& selected) {
  auto* c = app.add_subcommand(
      "report",
      "Run the founding paper's experiments (plans, push sweeps PD and LQR, half-bound pushes, "
      "single-leg, platforms, stepping stones, LQR gains, Monte-Carlo) on TALOS, the humanoid and "
      "the light robot as cached jobs; write DIR/report.html and DIR/report.md (the claims, what "
      "we measured, verdicts by stated rules). Exit 0 if the report was written (whatever the "
      "verdicts), 2 on bad input, 3 if jobs failed or were killed (their rows: incomplete)");
  static std::string out, cache, robots;
  static scenario::ReportOptions o;
  static bool quiet = false, no_videos = false;
  c->add_option("--out", out, "output directory (report.html, report.md, report.json, figures/)")
      ->required();
  c->add_flag("--quick", o.quick,
              "reduced set: TALOS (the humanoid without ../shared), pelvis, double support, 4 "
              "directions x 4 bisections, PD and LQR, one stepping-stones run, one video, 20 "
              "Monte-Carlo runs");
  c->add_option("--jobs,-j", o.jobs, "worker processes (default: all cores)")
      ->check(CLI::PositiveNumber);
  c->add_option("--cache", cache,
                "job cache directory (default: OUT/cache): results are keyed by a hash of every "
                "input and the code's version; only missing jobs run");
  c->add_flag("--quiet", quiet, "no progress bar on stderr");
  // Reduced runs for tests (not for claims).
  c->add_option("--robots", robots, "comma-separated: talos,humanoid,light")->group("");
  c->add_option("--directions", o.directions, "push directions")
      ->check(CLI::PositiveNumber)
      ->group("");
  c->add_option("--bisections", o.bisections, "bisection steps")
      ->check(CLI::PositiveNumber)
      ->group("");
  c->add_option("--mc-runs", o.mc_runs, "Monte-Carlo runs")->check(CLI::PositiveNumber)->group("");
  c->add_flag("--no-videos", no_videos, "no MP4 videos")->group("");
  c->callback([&selected] {
    selected = [] {
      o.out_dir = out;
      o.cache_dir = cache;
      o.progress = !quiet;
      o.videos = !no_videos;
      o.robots.clear();
      std::stringstream ss(robots);
      for (std::string r; std::getline(ss, r, ',');) {
        if (!r.empty()) o.robots.push_back(r);
      }
      const auto res = scenario::runReport(o);
      int counts[6] = {0, 0, 0, 0, 0, 0};
      const char* names[6] = {scenario::kPass,   scenario::kFail,   scenario::kPartly,
                              scenario::kNotRun, scenario::kNotYet, scenario::kIncomplete};
      for (const auto& r : res.rows) {
        for (int i = 0; i < 6; ++i) counts[i] += r.verdict == names[i];
      }
      std::fprintf(stderr,
                   "report: %zu claims (%d pass, %d fail, %d partly, %d not run, %d not yet, %d "
                   "incomplete); jobs %d (%d cached, %d ran, %zu without a result); %.1f s; "
                   "wrote %s/report.html\n",
                   res.rows.size(), counts[0], counts[1], counts[2], counts[3], counts[4],
                   counts[5], res.jobs.total, res.jobs.cached, res.jobs.ran,
                   res.jobs.not_done.size(), res.wall_time_s, out.c_str());
      return res.jobs.not_done.empty() ? 0 : 3;
    };
  });
}

}  // namespace mocca::cli
