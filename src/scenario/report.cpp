// `mocca report`: the job set of the paper's experiments, its execution on the jobs engine and the
// merge into the claims table (docs/report.md).
#include "mocca/scenario/report.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <thread>

#include "jobs_detail.hpp"
#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/io/json.hpp"
#include "mocca/robot/description.hpp"
#include "mocca/scenario/feedback_comparison.hpp"
#include "mocca/scenario/monte_carlo.hpp"
#include "mocca/scenario/push_sweep_jobs.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kPlanLimitMs = 1000.0;  // "milliseconds", against the paper's minutes
constexpr double kMonteCarloMinLow = 0.8;

struct RobotSet {
  std::string key, label;
  fs::path robot_file;
  std::string push, single, rolling, tilting, stones, walk;  ///< scenario files ("" if none)
  std::string torso;  ///< the upper-body point pushed besides the pelvis (a body of the model)
};

RobotSet robotSet(const std::string& key) {
  if (key == "talos") {
    return {key,
            "TALOS",
            "robots/talos.yaml",
            "push-talos.yaml",
            "single-leg-talos.yaml",
            "rolling-platform-talos.yaml",
            "tilting-platform-talos.yaml",
            "stepping-stones-talos.yaml",
            "walk-talos.yaml",
            "torso_2_link"};
  }
  if (key == "humanoid") {
    return {key,
            "humanoid",
            "robots/humanoid.yaml",
            "push.yaml",
            "single-leg.yaml",
            "rolling-platform.yaml",
            "tilting-platform.yaml",
            "stepping-stones.yaml",
            "walk.yaml",
            "torso"};
  }
  if (key == "light") {
    return {key,
            "light",
            "robots/light.yaml",
            "push-light.yaml",
            "single-leg-light.yaml",
            "rolling-platform-light.yaml",
            "tilting-platform-light.yaml",
            "",
            "",
            "torso"};
  }
  throw InputError("", "--robots", "unknown robot '" + key + "' (talos, humanoid, light)");
}

// TALOS's files live in ../shared: absent in a clone without it.
bool robotAvailable(const RobotSet& rs) {
  if (rs.key != "talos") return true;
  if (!sharedDir()) return false;
  try {
    robot::loadRobotDescription(sourceDir() / rs.robot_file);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

fs::path scenarioPath(const std::string& name) { return sourceDir() / "scenarios" / name; }
fs::path lqrController() { return sourceDir() / "controllers" / "default-lqr.yaml"; }

ScenarioSpec specWith(const std::string& scenario, const std::string& law) {
  ScenarioSpec s = loadScenario(scenarioPath(scenario));
  if (law == "lqr") s.wbc_description = lqrController();
  return s;
}

// The pieces of the report and where their results land.
struct Sweep {
  std::string robot, support, law;
  std::string point;  ///< "pelvis" (the base) or "torso" (RobotSet::torso)
  ScenarioSpec spec;
  SweepOptions options;
  JobStages stages;
};
struct Single {
  std::string robot, what, law;  ///< what: "single-leg", "stones", "plan-stones", ...
  Job job;
};
struct Half {
  std::string robot, support, law;
  Job job;
};

struct Plan {
  ReportOptions o;
  std::vector<std::string> robots;  ///< available
  std::vector<std::string> absent;
  int dirs = 8, bisections = 7, mc_runs = 100;
  std::vector<Sweep> sweeps;
  std::vector<Half> halves;
  std::vector<Single> singles;
  std::optional<ScenarioSpec> mc_spec;
  MonteCarloOptions mc;
  std::string mc_robot;
  JobStages stages = JobStages(3);

  void addSingle(const std::string& robot, const std::string& what, const std::string& law,
                 const std::string& kind, const ScenarioSpec& spec,
                 const json& extra = json::object()) {
    json p = detail::scenarioParams(spec);
    p.update(extra);
    Job j{.kind = kind, .params = p, .inputs = scenarioInputs(spec), .after = {}};
    stages[0].push_back(j);
    singles.push_back({robot, what, law, j});
  }
  const Single* single(const std::string& robot, const std::string& what,
                       const std::string& law = "") const {
    for (const auto& s : singles) {
      if (s.robot == robot && s.what == what && s.law == law) return &s;
    }
    return nullptr;
  }
};

void addSweeps(Plan& p, const RobotSet& rs, const std::string& support) {
  const bool single = support == "single";
  std::vector<std::string> pd_dirs;
  // The pelvis always; the torso too in the full report ("pushes at several points").
  std::vector<std::string> points = {"pelvis"};
  if (!p.o.quick) points.push_back("torso");
  for (const std::string& point : points) {
    for (const std::string law : {"pd", "lqr"}) {
      Sweep s{rs.key, support, law, point, specWith(single ? rs.single : rs.push, law), {}, {}};
      s.spec.world.pushes.resize(1);
      s.options.directions = p.dirs;
      s.options.bisections = p.bisections;
      s.options.bodies = {point == "pelvis" ? std::string("base") : rs.torso};
      s.options.duration_s = single ? 7.0 : 0.0;  // compare-feedback's: the push at 4 s, 3 s after
      s.options.progress = false;
      const std::string suffix = point == "pelvis" ? "" : "-" + point;  // pelvis: as before
      s.options.out_dir =
          p.o.out_dir / "sweeps" / (rs.key + "-" + support + "-" + law + suffix);  // merged here
      s.stages = pushSweepJobs(s.spec, s.options);
      for (const auto& j : s.stages[0]) p.stages[0].push_back(j);
      for (const auto& j : s.stages[1]) p.stages[1].push_back(j);
      if (law == "pd" && point == "pelvis") {
        for (const auto& j : s.stages[1]) pd_dirs.push_back(j.key());
      }
      p.sweeps.push_back(std::move(s));
    }
  }
  // The half-bound pushes of issue 20, both laws at half the PD's bound.
  for (const std::string law : {"pd", "lqr"}) {
    const ScenarioSpec spec = specWith(single ? rs.single : rs.push, law);
    json params = detail::scenarioParams(spec);
    if (single) params["duration_s"] = 7.0;
    Job j{.kind = "report_half_bound",
          .params = params,
          .inputs = scenarioInputs(spec),
          .after = pd_dirs};
    p.stages[2].push_back(j);
    p.halves.push_back({rs.key, support, law, j});
  }
}

Plan buildPlan(const ReportOptions& o) {
  Plan p;
  p.o = o;
  p.o.out_dir = fs::absolute(o.out_dir);
  p.dirs = o.directions > 0 ? o.directions : (o.quick ? 4 : 8);
  p.bisections = o.bisections > 0 ? o.bisections : (o.quick ? 4 : 7);
  p.mc_runs = o.mc_runs > 0 ? o.mc_runs : (o.quick ? 20 : 100);
  std::vector<std::string> keys = o.robots;
  if (keys.empty()) {
    keys = {"talos", "humanoid", "light"};
    if (o.quick) keys = {robotAvailable(robotSet("talos")) ? "talos" : "humanoid"};
  }
  for (const auto& k : keys) {
    const RobotSet rs = robotSet(k);  // throws on an unknown name
    (robotAvailable(rs) ? p.robots : p.absent).push_back(k);
  }
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    const RobotSet rs = robotSet(p.robots[i]);
    addSweeps(p, rs, "double");
    if (!o.quick) addSweeps(p, rs, "single");
    if (!rs.stones.empty()) {
      const bool video = o.videos && (i == 0 || !o.quick);
      p.addSingle(rs.key, "stones", "lqr", "report_sim", specWith(rs.stones, "lqr"),
                  {{"video", video}});
      if (!o.quick) p.addSingle(rs.key, "stones", "pd", "report_sim", specWith(rs.stones, "pd"));
      p.addSingle(rs.key, "gains", "lqr", "report_gains", specWith(rs.stones, "lqr"));
      p.addSingle(rs.key, "plan-stones", "", "report_plan", specWith(rs.stones, "pd"));
      if (!o.quick) p.addSingle(rs.key, "plan-walk", "", "report_plan", specWith(rs.walk, "pd"));
    }
    if (!o.quick) {
      p.addSingle(rs.key, "single-leg", "", "report_sim", specWith(rs.single, "pd"),
                  {{"video", o.videos}});
      p.addSingle(rs.key, "rolling", "", "report_sim", specWith(rs.rolling, "pd"));
      p.addSingle(rs.key, "tilting", "", "report_sim", specWith(rs.tilting, "pd"));
    }
  }
  if (!p.robots.empty()) {
    p.mc_robot = p.robots[0];
    p.mc_spec = specWith(robotSet(p.mc_robot).push, "pd");
    p.mc.runs = p.mc_runs;
    p.mc.out_dir = p.o.out_dir / "monte-carlo";
    const JobStages mc = monteCarloJobs(*p.mc_spec, p.mc);  // (a temporary's [0] would dangle)
    for (const auto& j : mc[0]) p.stages[0].push_back(j);
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// The progress bar: a thread counting the jobs the cache holds (done or failed) every 0.25 s,
// one line on stderr rewritten in place (write(2): no stdio lock a forked worker could inherit).

class ProgressBar {
 public:
  ProgressBar(const JobCache& cache, const JobStages& stages, bool on) : cache_(cache) {
    for (const auto& st : stages) {
      for (const auto& j : st) keys_.push_back(j.key());
    }
    if (on) thread_ = std::thread([this] { loop(); });
  }
  ~ProgressBar() { stop(); }
  void stop() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
    draw();
    const char nl = '\n';
    (void)!write(2, &nl, 1);
  }

 private:
  void draw() {
    std::size_t done = 0, failed = 0;
    for (const auto& k : keys_) {
      const JobState s = cache_.state(k);
      done += s == JobState::kDone;
      failed += s == JobState::kFailed;
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const std::size_t n = keys_.size();
    const std::size_t fill = n ? (done + failed) * 30 / n : 30;
    char line[160];
    const int len = std::snprintf(line, sizeof line, "\rreport: [%-30.*s] %zu/%zu jobs%s, %dm%02ds",
                                  static_cast<int>(fill), "##############################",
                                  done + failed, n, failed ? " (some failed)" : "",
                                  static_cast<int>(el) / 60, static_cast<int>(el) % 60);
    if (len <= 0 || last_ == line) return;  // redrawn when the count or the second changes
    last_ = line;
    (void)!write(2, line, static_cast<std::size_t>(len));
  }
  void loop() {
    std::unique_lock<std::mutex> l(m_);
    while (!stop_) {
      l.unlock();
      draw();
      l.lock();
      cv_.wait_for(l, std::chrono::milliseconds(250), [this] { return stop_; });
    }
  }
  const JobCache& cache_;
  std::vector<std::string> keys_;
  std::string last_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
};

// ---------------------------------------------------------------------------------------------
// The merge

// figures/<this>: the polar plot of one robot, support and push point (the pelvis's name as
// before the torso sweeps existed).
std::string polarName(const std::string& robot, const std::string& support,
                      const std::string& point) {
  return "polar-" + robot + "-" + support + (point == "pelvis" ? "" : "-" + point) + ".png";
}

std::string fmt(double x, const char* f = "%.2f") {
  if (!std::isfinite(x)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

// Copies the PNGs and the MP4 of a report_sim job's run into out/runs/<name>/; returns their
// paths relative to out.
std::vector<std::string> copyRun(const JobCache& cache, const Job& j, const fs::path& out,
                                 const std::string& name) {
  std::vector<std::string> figs;
  const fs::path src = cache.dir(j.key()) / "run";
  const fs::path dst = out / "runs" / name;
  std::error_code ec;
  fs::create_directories(dst, ec);
  if (!fs::is_directory(src, ec)) return figs;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(src, ec)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string ext = f.extension().string();
    if (ext != ".png" && ext != ".mp4" && f.filename() != "metrics.json") continue;
    fs::copy_file(f, dst / f.filename(), fs::copy_options::overwrite_existing, ec);
    if (ext == ".png" && f.filename() != "com_momentum.png" && f.filename() != "swing.png") {
      continue;  // the page shows the momentum/CoM traces (and the swing foot) and the video
    }
    if (ext != ".json") figs.push_back(fs::relative(dst / f.filename(), out).string());
  }
  return figs;
}

json resultOr(const JobCache& cache, const Job& j) {
  const auto r = cache.result(j.key());
  return r ? *r : json();
}

struct Merge {
  const Plan& p;
  const JobCache& cache;
  std::vector<ClaimRow> rows;
  std::map<std::string, json> sweeps;  ///< robot/support/point/law → merged metrics

  std::string label(const std::string& robot) const { return robotSet(robot).label; }
  ClaimRow incomplete(ClaimRow r, const Job& j) const {
    r.verdict = kIncomplete;
    r.measured = "no result: " + cache.problem(j.key());
    return r;
  }

  void plans() {
    for (const auto& robot : p.robots) {
      for (const std::string what : {"plan-stones", "plan-walk"}) {
        const Single* s = p.single(robot, what);
        if (!s) continue;
        ClaimRow r{"Momentum plan from a naive start (" +
                       std::string(what == "plan-stones" ? "stepping stones" : "walk") + ")",
                   robot,
                   "≈ 5 min with a naive initialisation (stepping stones)",
                   "",
                   "solved, setup + solve ≤ " + fmt(kPlanLimitMs, "%.0f") + " ms",
                   "",
                   {}};
        const json res = resultOr(cache, s->job);
        if (res.is_null()) {
          rows.push_back(incomplete(r, s->job));
          continue;
        }
        r.measured =
            res["plan"].get<std::string>() + ": " + res["status"].get<std::string>() + " in " +
            fmt(res["setup_time_ms"].get<double>() + res["solve_time_ms"].get<double>(), "%.1f") +
            " ms (setup " + fmt(res["setup_time_ms"].get<double>(), "%.1f") + " + solve " +
            fmt(res["solve_time_ms"].get<double>(), "%.1f") + "), " +
            std::to_string(res["iterations"].get<int>()) + " iterations, " +
            fmt(res["duration_s"].get<double>(), "%.1f") + " s horizon";
        r.verdict = planVerdict(res, kPlanLimitMs);
        rows.push_back(r);
      }
    }
  }

  void pushes();
  void lqrVsPd();
  void runs();
  void stones();
  void monteCarlo();
};

void Merge::pushes() {
  // Per robot/support/point: its first sweep (the plot's name and title) and the bound, PD, LQR.
  std::map<std::string, std::pair<const Sweep*, std::vector<PolarSeries>>> polar;
  for (const auto& s : p.sweeps) {
    const json m = mergePushSweep(s.spec, s.options, cache);
    const std::string tag = s.robot + "/" + s.support + "/" + s.point;
    sweeps[tag + "/" + s.law] = m;
    ClaimRow r{"Pushes at the " + s.point + ", " + s.support + " support, " +
                   (s.law == "pd" ? std::string("PD") : std::string("LQR")) +
                   ", as ratios to the capture-point bound",
               s.robot,
               "systematic pushes up to 9–9.5 N·s at several points, PD and LQR, no fall",
               "",
               "the sweep's own: the unpushed run survives and every direction survives ≥ 0.5 × "
               "the capture-point bound (" +
                   std::to_string(p.dirs) + " directions × " + std::to_string(p.bisections) +
                   " bisections)",
               sweepVerdict(m),
               {}};
    double lo = 1e9, hi = 0.0, jmax = 0.0;
    PolarSeries ps{s.law == "pd" ? "PD" : "LQR", {}, {}}, bound{"capture-point bound", {}, {}};
    for (const auto& d : m["directions"]) {
      const double ratio = io::toDouble(d["ratio"]), j = io::toDouble(d["survived_ns"]);
      if (std::isfinite(ratio)) lo = std::min(lo, ratio), hi = std::max(hi, ratio);
      if (std::isfinite(j)) jmax = std::max(jmax, j);
      ps.angle_rad.push_back(d["direction_rad"].get<double>());
      ps.value.push_back(j);
      bound.angle_rad.push_back(d["direction_rad"].get<double>());
      bound.value.push_back(io::toDouble(d["capture_point_bound_ns"]));
    }
    r.measured = "survived " + fmt(lo) + "–" + fmt(hi) + " × the bound; largest " + fmt(jmax) +
                 " N·s; " + m.value("status", std::string());
    auto& [first, v] = polar[tag];
    if (v.empty()) {
      first = &s;
      v.push_back(bound);
    }
    v.push_back(ps);
    const fs::path png = p.o.out_dir / "figures" / polarName(s.robot, s.support, s.point);
    r.figures.push_back(fs::relative(png, p.o.out_dir).string());
    rows.push_back(r);
  }
  fs::create_directories(p.o.out_dir / "figures");
  for (const auto& [tag, plot] : polar) {
    const auto& [s_ptr, series] = plot;
    const Sweep& s = *s_ptr;
    try {
      plotPolar(p.o.out_dir / "figures" / polarName(s.robot, s.support, s.point),
                label(s.robot) + ", " + s.support + " support, pushed at the " + s.point +
                    ": impulse survived per direction [N·s]",
                series);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "report: polar plot %s: %s\n", tag.c_str(), e.what());
    }
  }
}

void Merge::lqrVsPd() {
  for (std::size_t i = 0; i + 1 < p.halves.size(); i += 2) {
    const Half& pd = p.halves[i];
    const Half& lqr = p.halves[i + 1];
    const std::string tag = pd.robot + "/" + pd.support;
    ClaimRow r{"LQR recovers the CoM better than PD (" + pd.support + " support)",
               pd.robot,
               "with the LQR gains a significant improvement in recovering the CoG, pushed harder",
               "",
               "issue 20: LQR survives ≥ PD's impulse − one bisection step in every direction and "
               "push point, "
               "and at half the bound its peak CoM deviation and recovery time are ≤ PD's in ≥ "
               "3/4 of the directions",
               "",
               {}};
    const json hp = resultOr(cache, pd.job), hl = resultOr(cache, lqr.job);
    if (hp.is_null() || hl.is_null()) {
      rows.push_back(incomplete(r, hp.is_null() ? pd.job : lqr.job));
      continue;
    }
    std::vector<SweepPair> pairs;  // the pelvis, and the torso where it was swept
    for (const std::string point : {"pelvis", "torso"}) {
      const std::string k = tag + "/" + point;
      if (point == "pelvis" || sweeps.count(k + "/pd")) {
        pairs.push_back({point, sweeps[k + "/lqr"], sweeps[k + "/pd"]});
      }
    }
    const json a = feedbackAcceptance(pairs, hl, hp, p.bisections);
    r.verdict = a["ok"].get<bool>() ? kPass : kFail;
    r.measured = "survive misses " + std::to_string(a["survive_misses"].get<int>()) + " of " +
                 std::to_string(a["directions"].get<int>() * static_cast<int>(pairs.size())) +
                 (pairs.size() > 1 ? " (pelvis and torso)" : " (pelvis)") +
                 "; better at half the bound in " +
                 std::to_string(a["directions_better"].get<int>()) + " of " +
                 std::to_string(a["directions_compared"].get<int>()) + " (need " +
                 std::to_string(a["directions_needed"].get<int>()) + ")";
    r.figures.push_back("figures/" + polarName(pd.robot, pd.support, "pelvis"));
    if (pairs.size() > 1)
      r.figures.push_back("figures/" + polarName(pd.robot, pd.support, "torso"));
    rows.push_back(r);
  }
}

void Merge::runs() {
  struct What {
    const char *what, *claim, *paper;
  };
  const What whats[] = {
      {"single-leg", "Single-leg balance with a swinging leg under 290 N / 30 ms shocks",
       "swing tracking not visibly affected; forces and CoPs inside their bounds"},
      {"rolling", "Rolling platform", "balanced out rapid displacement of the support"},
      {"tilting", "Tilting platform", "balanced out rapid displacement of the support"}};
  for (const auto& w : whats) {
    for (const auto& robot : p.robots) {
      ClaimRow r{w.claim, robot, w.paper, "", "the scenario's own criteria (metrics.json)", "", {}};
      const Single* s = p.single(robot, w.what);
      if (!s) {
        r.verdict = kNotRun;
        r.measured = "not in --quick";
        rows.push_back(r);
        continue;
      }
      const json m = resultOr(cache, s->job);
      if (m.is_null()) {
        rows.push_back(incomplete(r, s->job));
        continue;
      }
      r.verdict = runVerdict(m, &r.measured);
      r.figures = copyRun(cache, s->job, p.o.out_dir, robot + "-" + w.what);
      rows.push_back(r);
    }
  }
}

void Merge::stones() {
  for (const auto& robot : p.robots) {
    ClaimRow r{"Stepping stones: the LQR succeeds where the PD does not",
               robot,
               "no PD parameters found stable over the horizon; the LQR traverses the terrain",
               "",
               "pass: LQR run passes its criteria and the PD run fails; partly: both pass (or "
               "the PD not run); fail: the LQR run fails",
               "",
               {}};
    const Single* l = p.single(robot, "stones", "lqr");
    if (!l) {
      r.verdict = kNotYet;
      r.measured = "no stepping-stones scenario for this robot in the tree";
      rows.push_back(r);
      continue;
    }
    const Single* d = p.single(robot, "stones", "pd");
    const json ml = resultOr(cache, l->job);
    const json md = d ? resultOr(cache, d->job) : json();
    if (ml.is_null() || (d && md.is_null())) {
      rows.push_back(incomplete(r, ml.is_null() ? l->job : d->job));
      continue;
    }
    std::string why_l, why_d;
    runVerdict(ml, &why_l);
    r.verdict = steppingStonesVerdict(ml, md);
    r.measured =
        "LQR " + std::string(ml.value("success", false) ? "passes" : "fails") + " (" + why_l + ")";
    if (d) {
      runVerdict(md, &why_d);
      r.measured += "; PD " + std::string(md.value("success", false) ? "passes" : "fails") + " (" +
                    why_d + ")";
    } else {
      r.measured += "; PD not run (--quick)";
    }
    r.figures = copyRun(cache, l->job, p.o.out_dir, robot + "-stones-lqr");
    if (d) {
      for (const auto& f : copyRun(cache, d->job, p.o.out_dir, robot + "-stones-pd")) {
        r.figures.push_back(f);
      }
    }
    rows.push_back(r);
    // The off-diagonal gains.
    const Single* g = p.single(robot, "gains", "lqr");
    ClaimRow gr{
        "The LQR's gains along the stepping-stones plan have off-diagonal terms (CoM "
        "error → angular-momentum rate)",
        robot,
        "time-varying gains with off-diagonal terms that change the angular momentum to "
        "correct CoM errors",
        "",
        "max |−K_W[τ, r]| (x, y) over the plan ≥ 1 N·m/m (the PD's is 0)",
        "",
        {}};
    const json mg = g ? resultOr(cache, g->job) : json();
    if (mg.is_null()) {
      rows.push_back(incomplete(gr, g->job));
      continue;
    }
    gr.verdict = offDiagonalVerdict(mg["max_feedback_torque_per_m"].get<double>());
    gr.measured =
        "max CoM → torque gain " + fmt(mg["max_feedback_torque_per_m"].get<double>(), "%.1f") +
        " N·m/m (same-axis pairs " +
        fmt(mg["max_feedback_torque_diag_nm_per_m"].get<double>(), "%.1f") + ", cross-axis " +
        fmt(mg["max_feedback_torque_cross_nm_per_m"].get<double>(), "%.1f") + ")";
    const fs::path png = p.o.out_dir / "figures" / ("gains-" + robot + ".png");
    std::error_code ec;
    fs::copy_file(cache.dir(g->job.key()) / "gains.png", png, fs::copy_options::overwrite_existing,
                  ec);
    if (!ec) gr.figures.push_back(fs::relative(png, p.o.out_dir).string());
    rows.push_back(gr);
  }
}

void Merge::monteCarlo() {
  if (!p.mc_spec) return;
  const json m = mergeMonteCarlo(*p.mc_spec, p.mc, cache);
  char rule[200];
  std::snprintf(rule, sizeof rule,
                "95 %% Wilson interval's lower end ≥ %.2f (%d runs; controller masses ±5 %%, CoM "
                "offset, friction, push timing and direction, sole-wrench noise)",
                kMonteCarloMinLow, p.mc.runs);
  ClaimRow r{"Monte-Carlo robustness of the push scenario",
             p.mc_robot,
             "(not in the paper: the robustness the claims rest on)",
             "",
             rule,
             monteCarloVerdict(m, kMonteCarloMinLow),
             {}};
  r.measured = std::to_string(m["successes"].get<int>()) + " of " +
               std::to_string(m["runs_with_result"].get<int>()) + " succeeded (rate " +
               fmt(io::toDouble(m["success_rate"]), "%.3f") + ", 95 % Wilson [" +
               fmt(m["success_rate_wilson95_low"].get<double>(), "%.3f") + ", " +
               fmt(m["success_rate_wilson95_high"].get<double>(), "%.3f") + "]), seed " +
               std::to_string(p.mc.seed);
  rows.push_back(r);
}

}  // namespace

ReportResult runReport(const ReportOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.out_dir.empty()) throw InputError("", "--out", "missing");
  const Plan p = buildPlan(options);
  fs::create_directories(p.o.out_dir);
  const JobCache cache(
      fs::absolute(options.cache_dir.empty() ? p.o.out_dir / "cache" : options.cache_dir));
  ReportResult res;
  {
    ProgressBar bar(cache, p.stages, options.progress);
    res.jobs = runLocal(cache, p.stages, options.jobs, false);
  }
  Merge m{p, cache, {}, {}};
  for (const auto& a : p.absent) {
    m.rows.push_back({"Every claim on this robot",
                      a,
                      "",
                      "not run: ../shared absent",
                      "TALOS's model is in ../shared (robots/talos.yaml)",
                      kNotRun,
                      {}});
  }
  m.plans();
  m.pushes();
  m.lqrVsPd();
  m.runs();
  m.stones();
  m.monteCarlo();
  res.rows = m.rows;
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json summary = {{"quick", p.o.quick},
                  {"robots", p.robots},
                  {"absent", p.absent},
                  {"directions", p.dirs},
                  {"bisections", p.bisections},
                  {"monte_carlo_runs", p.mc.runs},
                  {"jobs_total", res.jobs.total},
                  {"jobs_cached", res.jobs.cached},
                  {"jobs_ran", res.jobs.ran},
                  {"jobs_not_done", res.jobs.not_done.size()},
                  {"wall_time_s", res.wall_time_s},
                  {"code_version", codeVersion()}};
  json rows = json::array();
  for (const auto& r : res.rows) {
    rows.push_back({{"claim", r.claim},
                    {"robot", r.robot},
                    {"paper", r.paper},
                    {"measured", r.measured},
                    {"rule", r.rule},
                    {"verdict", r.verdict},
                    {"figures", r.figures}});
  }
  io::writeJsonFile(p.o.out_dir / "report.json", {{"summary", summary}, {"claims", rows}});
  std::ofstream(p.o.out_dir / "report.md") << reportMarkdown(res.rows, summary);
  std::ofstream(p.o.out_dir / "report.html") << reportHtml(res.rows, summary);
  return res;
}

}  // namespace mocca::scenario
