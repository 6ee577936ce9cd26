// The PD-vs-LQR comparison (mocca/scenario/feedback_comparison.hpp): the controller descriptions
// it generates, the matched PD, the runs (push sweeps and half-bound pushes) in a pool of worker
// processes, and the summary (JSON, Markdown, CSV, plots).
#include "mocca/scenario/feedback_comparison.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>

#include "feedback_comparison_detail.hpp"
#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/io/csv.hpp"
#include "mocca/io/json.hpp"
#include "mocca/io/plot.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/scenario.hpp"
#include "mocca/wbc/controller.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// The matched PD

MatchedPd matchedPd(const robot::RobotModel& model, const feedback::LqrCost& cost) {
  robot::RobotData d(model);
  d.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()));
  std::vector<contact::ContactSurface> soles;
  for (int f : model.feet()) {
    contact::ContactSurface c;
    c.p_WC = d.position(f);
    c.R_WC = d.rotation(f);
    c.half_extents = model.frames()[f].half_extents;
    c.friction = model.frames()[f].friction;
    c.type = contact::ContactType::kSurface;
    soles.push_back(c);
  }
  const feedback::StationaryLqr lqr(model.totalMass(), d.com(), soles, cost, {}, model.gravity());
  std::array<double, feedback::kMaxContacts> balanced{};
  balanced[0] = -1.0;
  const std::uint32_t all = (1u << soles.size()) - 1u;
  const auto* e = lqr.select(all, balanced);
  if (e == nullptr) throw std::runtime_error("matchedPd: the standing LQR did not converge");
  const feedback::Matrix9 Acl = e->model.A - e->model.S * e->P;
  MatchedPd m;
  m.K_W = feedback::totalWrenchGain(model.totalMass(), e->P, e->model);
  const Eigen::EigenSolver<feedback::Matrix9> all_es(Acl);
  for (int i = 0; i < 9; ++i) m.lqr_poles.push_back(all_es.eigenvalues()(i));
  // Subsystem a: (r_a, l_a, κ_k(a)), k = (y, x, z).
  const std::array<int, 3> kappa_of = {1, 0, 2};
  Eigen::Matrix<bool, 9, 9> inside = Eigen::Matrix<bool, 9, 9>::Constant(false);
  for (int a = 0; a < 3; ++a) {
    const std::array<int, 3> idx = {a, 3 + a, 6 + kappa_of[a]};
    Eigen::Matrix3d sub;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        sub(i, j) = Acl(idx[i], idx[j]);
        inside(idx[i], idx[j]) = true;
      }
    }
    const Eigen::EigenSolver<Eigen::Matrix3d> es(sub);
    // The κ pole: the real one beside a complex (CoM) pair; of three real poles, the one whose
    // eigenvector has the largest |κ| / |r|.
    int k = -1;
    double worst = -1.0;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(es.eigenvalues()(i).imag()) > 1e-9) continue;
      const auto v = es.eigenvectors().col(i);
      const double ratio = std::abs(v(2)) / std::max(1e-300, std::abs(v(0)));
      if (ratio > worst) {
        worst = ratio;
        k = i;
      }
    }
    if (k < 0) throw std::runtime_error("matchedPd: no real pole in a 3-state subsystem");
    std::array<std::complex<double>, 3> p{};
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      if (i != k) p[n++] = es.eigenvalues()(i);
    }
    p[2] = es.eigenvalues()(k);
    m.axis_poles[a] = p;
    m.kp_com(a) = (p[0] * p[1]).real();
    m.kd_com(a) = -(p[0] + p[1]).real();
    m.kd_kappa(kappa_of[a]) = -p[2].real();
  }
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) {
      if (!inside(i, j)) m.max_coupling = std::max(m.max_coupling, std::abs(Acl(i, j)));
    }
  }
  return m;
}

namespace {

// ---------------------------------------------------------------------------------------------
// Cases and controller descriptions

struct RobotCase {
  std::string key;
  fs::path robot_file;
  std::string double_scenario, single_scenario;
  std::string stones_scenario;  ///< the stepping-stones scenario (its plan, on this robot)
  std::string torso;            ///< the torso body pushed
};

RobotCase robotCase(const std::string& key) {
  const fs::path src = sourceDir();
  if (key == "humanoid") {
    return {key,
            src / "robots/humanoid.yaml",
            "push.yaml",
            "single-leg.yaml",
            "stepping-stones.yaml",
            "torso"};
  }
  if (key == "talos") {
    return {key,
            src / "robots/talos.yaml",
            "push-talos.yaml",
            "single-leg-talos.yaml",
            "stepping-stones-talos.yaml",
            "torso_2_link"};
  }
  throw InputError("", "--robots", "unknown robot '" + key + "' (humanoid, talos)");
}

const std::array<const char*, 3> kLaws = {"pd", "pd_matched", "lqr"};
const std::array<const char*, 2> kSupports = {"double", "single"};

YAML::Node sequence(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) n.push_back(v(i));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

// The paper's layout: the momentum task's linear rows get the angular ones too, and the
// angular-only momentum task (with the posture) goes.
void moveAngularRowsUp(YAML::Node* doc) {
  for (YAML::Node level : (*doc)["levels"]) {
    YAML::Node kept(YAML::NodeType::Sequence);
    for (YAML::Node task : level["tasks"]) {
      if (task["type"].as<std::string>() == "momentum") {
        const auto w = task["axis_weights"].as<std::vector<double>>();
        if (w[0] == 0.0 && w[1] == 0.0 && w[2] == 0.0) continue;
        YAML::Node all(YAML::NodeType::Sequence);
        for (int i = 0; i < 6; ++i) all.push_back(1.0);
        all.SetStyle(YAML::EmitterStyle::Flow);
        task["axis_weights"] = all;
      }
      kept.push_back(task);
    }
    level["tasks"] = kept;
  }
}

}  // namespace

// Writes the description of (law, layout) for a robot into dir; returns its path.
fs::path writeComparisonController(const fs::path& dir, const std::string& robot,
                                   const std::string& law, const std::string& layout,
                                   const MatchedPd& matched) {
  const fs::path src = sourceDir() / "controllers";
  YAML::Node doc = YAML::LoadFile((src / "default.yaml").string());
  if (law == "pd_matched") {
    // The horizontal CoM gains matched; the vertical ones and Kκ stay the shipped PD's.
    YAML::Node mf = doc["momentum_feedback"];
    Eigen::Vector3d kp, kd;
    for (int i = 0; i < 3; ++i) {
      kp(i) = mf["kp_com"][i].as<double>();
      kd(i) = mf["kd_com"][i].as<double>();
    }
    kp.head<2>() = matched.kp_com.head<2>();
    kd.head<2>() = matched.kd_com.head<2>();
    mf["kp_com"] = sequence(kp);
    mf["kd_com"] = sequence(kd);
  } else if (law == "lqr") {
    doc["momentum_feedback"] =
        YAML::LoadFile((src / "default-lqr.yaml").string())["momentum_feedback"];
  }
  if (layout == "level3") moveAngularRowsUp(&doc);
  const std::string name = law + "-" + layout + (law == "pd_matched" ? "-" + robot : "");
  doc["name"] = name;
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".yaml");
  YAML::Emitter e;
  e << doc;
  std::ofstream out(file);
  out << "# Generated by `mocca compare-feedback` from controllers/default.yaml"
      << (law == "lqr" ? " and default-lqr.yaml's momentum_feedback" : "") << ".\n"
      << e.c_str() << "\n";
  if (!out) throw std::runtime_error("cannot write " + file.string());
  return file;
}

namespace {

ScenarioSpec scenarioFor(const RobotCase& rc, bool single, const fs::path& controller) {
  ScenarioSpec spec =
      loadScenario(sourceDir() / "scenarios" / (single ? rc.single_scenario : rc.double_scenario));
  spec.world.pushes.resize(1);        // the first push: its start, duration and shape
  if (single) spec.duration_s = 7.0;  // the push at 4 s, 3 s to recover
  spec.wbc_description = controller;
  return spec;
}

// ---------------------------------------------------------------------------------------------
// The pool: each job runs in a forked child (MuJoCo's model compile is not thread-safe; a
// crash stays in its job); its results are the files it writes.

struct Job {
  std::string name;
  std::function<void()> run;
};

int runPool(const std::vector<Job>& jobs, int workers, bool progress) {
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  int failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (next < jobs.size() || !running.empty()) {
    while (static_cast<int>(running.size()) < std::max(1, workers) && next < jobs.size()) {
      std::fflush(nullptr);
      const pid_t pid = ::fork();
      if (pid == 0) {
        int rc = 0;
        try {
          jobs[next].run();
        } catch (const std::exception& e) {
          std::fprintf(stderr, "compare-feedback: %s: %s\n", jobs[next].name.c_str(), e.what());
          rc = 1;
        }
        std::fflush(nullptr);
        ::_exit(rc);
      }
      if (pid < 0) throw std::runtime_error("compare-feedback: fork failed");
      running[pid] = next++;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok) ++failed;
    ++done;
    if (progress) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "compare-feedback: [%zu/%zu, %.0f s] %s%s\n", done, jobs.size(), s,
                   jobs[it->second].name.c_str(), ok ? "" : " FAILED");
    }
    running.erase(it);
  }
  return failed;
}

// ---------------------------------------------------------------------------------------------
// Half-bound pushes

using Vector6 = Eigen::Matrix<double, 6, 1>;

struct Series {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> com;
  std::vector<Vector6> h;
};

RunResult runRecorded(const ScenarioSpec& spec, const fs::path& dir, Series* s) {
  return run(spec, {.out_dir = dir,
                    .video = false,
                    .progress = false,
                    .plots = false,
                    .on_tick = [s](double t, const robot::RobotData& d) {
                      s->t.push_back(t);
                      s->com.push_back(d.com());
                      s->h.push_back(d.centroidalMomentum());
                    }});
}

// From t_end on: the time after t_end of the last sample above `threshold`; 0 if none, NaN if the
// last sample is above it.
double lastAbove(const Series& s, const std::vector<double>& e, double t_end, double threshold) {
  double last = 0.0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (s.t[k] >= t_end && e[k] > threshold) last = s.t[k] - t_end;
  }
  if (!e.empty() && e.back() > threshold) return std::numeric_limits<double>::quiet_NaN();
  return last;
}

// The response to one push relative to the unpushed run (the same ticks).
json response(const Series& ref, const Series& s, double t_push, double t_end) {
  const std::size_t n = std::min(ref.t.size(), s.t.size());
  std::vector<double> dev(n, 0.0), el(n, 0.0), ea(n, 0.0);
  double peak = 0.0, peak_l = 0.0, peak_a = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (s.t[k] < t_push - 1e-9) continue;
    dev[k] = (s.com[k] - ref.com[k]).norm();
    el[k] = (s.h[k].head<3>() - ref.h[k].head<3>()).norm();
    ea[k] = (s.h[k].tail<3>() - ref.h[k].tail<3>()).norm();
    peak = std::max(peak, dev[k]);
    peak_l = std::max(peak_l, el[k]);
    peak_a = std::max(peak_a, ea[k]);
  }
  Series cut{{s.t.begin(), s.t.begin() + static_cast<std::ptrdiff_t>(n)}, {}, {}};
  return {{"peak_com_deviation_m", peak},
          {"recovery_time_s", io::toJson(lastAbove(cut, dev, t_end, 0.005))},
          {"peak_linear_momentum_deviation_ns", peak_l},
          {"linear_settling_time_s", io::toJson(lastAbove(cut, el, t_end, 0.1 * peak_l))},
          {"peak_angular_momentum_deviation_nms", peak_a},
          {"angular_settling_time_s", io::toJson(lastAbove(cut, ea, t_end, 0.1 * peak_a))}};
}

// The unpushed run and one push at half the bound per direction (at the base); result.json.
void halfBoundJob(const ScenarioSpec& spec, const std::vector<double>& bounds,
                  const fs::path& dir) {
  fs::create_directories(dir);
  Series ref;
  ScenarioSpec unpushed = spec;
  unpushed.world.pushes[0].peak_n = 0.0;
  const RunResult r0 = runRecorded(unpushed, dir / "trial", &ref);
  json out;
  out["unpushed"] = {{"survived", sweepTrialSurvived(r0.metrics)},
                     {"rms_linear_rate_error_n", r0.metrics.rms_linear_rate_error_n},
                     {"max_linear_rate_error_n", r0.metrics.max_linear_rate_error_n},
                     {"rms_angular_rate_error_nm", r0.metrics.rms_angular_rate_error_nm},
                     {"max_angular_rate_error_nm", r0.metrics.max_angular_rate_error_nm},
                     {"max_com_error_m", r0.metrics.max_com_error_m}};
  out["directions"] = json::array();
  const int nd = static_cast<int>(bounds.size());
  for (int i = 0; i < nd; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / nd;
    ScenarioSpec trial = spec;
    sim::PushSpec& p = trial.world.pushes[0];
    p.body = "base";
    p.direction = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
    p.peak_n = 1.0;
    p.peak_n = 0.5 * bounds[i] / p.impulse();
    Series s;
    const RunResult r = runRecorded(trial, dir / "trial", &s);
    json d = response(ref, s, p.start_s, p.start_s + p.duration_s);
    d["direction_rad"] = angle;
    d["impulse_ns"] = 0.5 * bounds[i];
    d["survived"] = sweepTrialSurvived(r.metrics);
    d["rms_linear_rate_error_n"] = r.metrics.rms_linear_rate_error_n;
    d["rms_angular_rate_error_nm"] = r.metrics.rms_angular_rate_error_nm;
    d["max_angular_rate_error_nm"] = r.metrics.max_angular_rate_error_nm;
    out["directions"].push_back(d);
  }
  std::error_code ec;
  fs::remove_all(dir / "trial", ec);
  io::writeJsonFile(dir / "result.json", out);
}

}  // namespace

namespace detail {
void halfBoundRun(const ScenarioSpec& spec, const std::vector<double>& bounds,
                  const fs::path& dir) {
  halfBoundJob(spec, bounds, dir);
}
}  // namespace detail

json compareFeedback(const FeedbackComparisonOptions& options) {
  FeedbackComparisonOptions o = options;
  if (o.robots.empty())
    o.robots = o.quick ? std::vector<std::string>{"humanoid"}
                       : std::vector<std::string>{"humanoid", "talos"};
  if (o.layouts.empty()) o.layouts = {"default", "level3"};
  for (const auto& l : o.layouts) {
    if (l != "default" && l != "level3") {
      throw InputError("", "--layouts", "unknown layout '" + l + "' (default, level3)");
    }
  }
  if (o.supports.empty()) o.supports = {kSupports.begin(), kSupports.end()};
  for (const auto& x : o.supports) {
    if (std::find(kSupports.begin(), kSupports.end(), x) == kSupports.end()) {
      throw InputError("", "--supports", "unknown support '" + x + "' (double, single)");
    }
  }
  if (o.laws.empty()) o.laws = {kLaws.begin(), kLaws.end()};
  for (const auto& x : o.laws) {
    if (std::find(kLaws.begin(), kLaws.end(), x) == kLaws.end()) {
      throw InputError("", "--laws", "unknown law '" + x + "' (pd, pd_matched, lqr)");
    }
  }
  const auto runs = [&o](const std::string& law) {
    return std::find(o.laws.begin(), o.laws.end(), law) != o.laws.end();
  };
  const int dirs = o.directions > 0 ? o.directions : (o.quick ? 4 : 8);
  const int bisections = o.bisections > 0 ? o.bisections : (o.quick ? 4 : 7);
  const auto wall0 = std::chrono::steady_clock::now();
  fs::create_directories(o.out_dir);

  // The descriptions, and the matched PD per robot.
  std::vector<detail::Group> groups;
  json matched_json;
  for (const auto& key : o.robots) {
    const RobotCase rc = robotCase(key);
    const robot::RobotModel model = robot::RobotModel::fromYaml(rc.robot_file);
    const auto lqr_desc =
        wbc::loadControllerDescription(sourceDir() / "controllers/default-lqr.yaml", model);
    const MatchedPd m = matchedPd(model, lqr_desc.lqr);
    json poles = json::array();
    for (const auto& p : m.lqr_poles) poles.push_back({p.real(), p.imag()});
    json axes = json::array();
    for (const auto& a : m.axis_poles) {
      json ax = json::array();
      for (const auto& p : a) ax.push_back({p.real(), p.imag()});
      axes.push_back(ax);
    }
    matched_json[key] = {{"kp_com", io::toJson(m.kp_com)},
                         {"kd_com", io::toJson(m.kd_com)},
                         {"kd_kappa", io::toJson(m.kd_kappa)},
                         {"lqr_poles", poles},
                         {"axis_poles_com_pair_then_kappa", axes},
                         {"max_coupling_outside_subsystems", m.max_coupling},
                         {"K_W_row_major", std::vector<double>(m.K_W.data(), m.K_W.data() + 54)}};
    // K(t) over the stepping-stones plan (the time-varying LQR with the same cost).
    const fs::path stones = sourceDir() / "scenarios" / rc.stones_scenario;
    const PlannedScenario ps = planScenario(stones);
    const GainSchedule gs = lqrGainSchedule(ps.trajectory, lqr_desc.lqr, ps.effectors, 0.01);
    writeGainSchedule(gs, o.out_dir / ("gains-" + key + "-stepping-stones.csv"),
                      o.out_dir / ("gains-" + key + "-stepping-stones.png"),
                      "time-varying LQR gains, " + ps.plan_file.filename().string() + " on the " +
                          key + " (controllers/default-lqr.yaml)");
    for (const auto& layout : o.layouts) {
      for (const std::string& support : o.supports) {
        for (const char* law : kLaws) {
          detail::Group g{key, layout, support, law, {}, {}, rc.torso};
          const fs::path ctrl =
              writeComparisonController(o.out_dir / "controllers", key, law, layout, m);
          g.dir = o.out_dir / "runs" / key / layout / support / law;
          g.spec = scenarioFor(rc, support == "single", ctrl);
          groups.push_back(g);
        }
      }
    }
  }
  io::writeJsonFile(o.out_dir / "matched_pd.json", matched_json);
  if (o.gains_only)
    return {{"matched_pd", matched_json},
            {"cases", json::array()},
            {"failed_jobs", 0},
            {"wall_time_s", 0.0}};

  // Phase 1: the sweeps, one job per group and body.
  std::vector<Job> jobs;
  for (const auto& g : groups) {
    if (!runs(g.law)) continue;
    for (const std::string& body : {std::string("base"), g.torso}) {
      const std::string tag = body == "base" ? "pelvis" : "torso";
      if (o.resume && fs::exists(g.dir / ("sweep-" + tag) / "metrics.json")) continue;
      jobs.push_back({g.robot + "/" + g.layout + "/" + g.support + "/" + g.law + " sweep " + tag,
                      [&g, body, tag, dirs, bisections] {
                        SweepOptions so;
                        so.out_dir = g.dir / ("sweep-" + tag);
                        so.directions = dirs;
                        so.bodies = {body};
                        so.bisections = bisections;
                        so.progress = false;
                        pushSweep(g.spec, so);
                      }});
    }
  }
  // Longest first (TALOS, single support) so that the two workers end together.
  std::stable_sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) {
    auto cost = [](const Job& j) {
      return (j.name.find("talos") != std::string::npos ? 2 : 0) +
             (j.name.find("/single/") != std::string::npos ? 1 : 0);
    };
    return cost(a) > cost(b);
  });
  int failed = o.summary_only ? 0 : runPool(jobs, o.workers, o.progress);

  // Phase 2: half the bound of the shipped PD's pelvis sweep, per direction, at the base.
  jobs.clear();
  for (const auto& g : groups) {
    if (!runs(g.law)) continue;
    if (o.resume && fs::exists(g.dir / "half" / "result.json")) continue;
    const bool have_default =
        std::find(o.layouts.begin(), o.layouts.end(), "default") != o.layouts.end();
    const fs::path pd_sweep = o.out_dir / "runs" / g.robot / (have_default ? "default" : g.layout) /
                              g.support / "pd" / "sweep-pelvis" / "metrics.json";
    jobs.push_back(
        {g.robot + "/" + g.layout + "/" + g.support + "/" + g.law + " half bound", [&g, pd_sweep] {
           const json m = io::readJsonFile(pd_sweep);
           std::vector<double> bounds;
           for (const auto& d : m["directions"]) {
             bounds.push_back(io::toDouble(d["capture_point_bound_ns"]));
           }
           halfBoundJob(g.spec, bounds, g.dir / "half");
         }});
  }
  if (!o.summary_only) failed += runPool(jobs, o.workers, o.progress);

  json summary = detail::summarise(groups, o, dirs, bisections);
  summary["matched_pd"] = matched_json;
  summary["failed_jobs"] = failed;
  summary["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  io::writeJsonFile(o.out_dir / "summary.json", summary);
  return summary;
}

}  // namespace mocca::scenario
