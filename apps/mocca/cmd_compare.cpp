// `mocca compare-feedback`: the PD-vs-LQR momentum-feedback comparison (issue 20; see
// mocca/scenario/feedback_comparison.hpp and docs/outputs.md "compare-feedback").
#include <cstdio>
#include <sstream>

#include "commands.hpp"
#include "mocca/io/json.hpp"
#include "mocca/scenario/feedback_comparison.hpp"

namespace mocca::cli {

namespace {

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');) {
    if (!x.empty()) v.push_back(x);
  }
  return v;
}

}  // namespace

void registerCompareFeedback(CLI::App& app, Action& selected) {
  auto* c = app.add_subcommand("compare-feedback",
                               "PD (shipped, matched bandwidth) vs LQR momentum feedback: push "
                               "sweeps and half-bound pushes");
  static std::string out, robots, layouts, supports, laws;
  static bool quick = false, gains_only = false, summary_only = false, resume = false;
  static int workers = 2, directions = 0, bisections = 0;
  c->add_option("--out", out, "output directory (summary.json, summary.md, *.csv, *.png, runs/)")
      ->required();
  c->add_flag("--quick", quick, "4 directions x 4 bisections, the humanoid only");
  c->add_option("--robots", robots,
                "comma-separated: humanoid,talos (default: both; quick: humanoid)");
  c->add_option("--layouts", layouts, "comma-separated: default,level3 (default: both)");
  c->add_option("--supports", supports, "comma-separated: double,single (default: both)");
  c->add_option("--laws", laws,
                "comma-separated laws to run: pd,pd_matched,lqr (default: all; the others are "
                "summarised from what --out already holds)");
  c->add_option("--directions", directions, "push directions (default 8, quick 4)")
      ->check(CLI::PositiveNumber);
  c->add_option("--bisections", bisections, "bisection steps (default 7, quick 4)")
      ->check(CLI::PositiveNumber);
  c->add_flag("--gains-only", gains_only,
              "write the controllers, matched_pd.json (LQR poles, matched PD) and K(t) over the "
              "stepping-stones plan (gains-ROBOT-stepping-stones.{csv,png}) only");
  c->add_flag("--summary-only", summary_only,
              "run nothing: summarise the runs already in --out (same options as the run)");
  c->add_flag("--resume", resume,
              "skip the runs whose results --out already holds (continue an interrupted run)");
  c->add_option("--workers", workers, "worker processes (default 2)")->check(CLI::PositiveNumber);
  c->callback([&selected] {
    selected = [] {
      scenario::FeedbackComparisonOptions o;
      o.out_dir = out;
      o.quick = quick;
      o.robots = splitList(robots);
      o.layouts = splitList(layouts);
      o.supports = splitList(supports);
      o.laws = splitList(laws);
      o.directions = directions;
      o.bisections = bisections;
      o.workers = workers;
      o.gains_only = gains_only;
      o.summary_only = summary_only;
      o.resume = resume;
      const auto s = scenario::compareFeedback(o);
      nlohmann::json brief;
      for (const auto& cs : s["cases"]) {
        brief.push_back({{"robot", cs["robot"]},
                         {"layout", cs["layout"]},
                         {"support", cs["support"]},
                         {"acceptance", cs["acceptance"]}});
      }
      std::printf("%s\n", io::encodeNonFinite({{"cases", brief},
                                               {"matched_pd", s["matched_pd"]},
                                               {"failed_jobs", s["failed_jobs"]},
                                               {"wall_time_s", s["wall_time_s"]}})
                              .dump(2)
                              .c_str());
      std::fprintf(stderr, "compare-feedback: wrote %s (summary.md, summary.json)\n", out.c_str());
      return s["failed_jobs"].get<int>() == 0 ? 0 : 1;
    };
  });
}

}  // namespace mocca::cli
