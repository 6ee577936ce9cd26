// The push sweep: the largest impulse survived per direction, against the capture-point bound.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "jobs_detail.hpp"
#include "mocca/common/error.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/io/json.hpp"
#include "mocca/io/plot.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/capture_point.hpp"
#include "mocca/scenario/push_sweep_jobs.hpp"
#include "mocca/scenario/scenario.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

bool sweepTrialSurvived(const RunFigures& f) { return !f.pushes.empty() && f.success(); }

namespace {

// The soles that support the robot when the push hits: the stance sole of a single_leg scenario
// (the push must then come once the swing foot has lifted), else every foot.
std::vector<int> supportSoles(const ScenarioSpec& spec, const robot::RobotModel& model,
                              const sim::PushSpec& base_push) {
  if (spec.plan_file) {
    // A plan: the feet whose planned contacts cover the push's start (its single support's
    // stance sole, or both in double support).
    const contact::ContactPlan plan = contact::loadContactPlan(*spec.plan_file);
    std::vector<int> soles;
    for (int f : model.feet()) {
      for (const auto& e : plan.effectors) {
        if (e.name != model.frames()[f].name) continue;
        for (const auto& c : e.contacts) {
          if (c.t_start <= base_push.start_s && base_push.start_s <= c.t_end) {
            soles.push_back(f);
            break;
          }
        }
      }
    }
    if (soles.empty()) {
      throw InputError(spec.file.string(), "world.pushes[0].start_s",
                       "no foot of the plan is in contact at the push's start (" +
                           std::to_string(base_push.start_s) + " s)");
    }
    return soles;
  }
  if (!spec.single_leg) return model.feet();
  const std::string& stance = spec.single_leg->support;
  const int sole = model.frameIndex(stance);
  if (sole < 0 || model.frames()[sole].role != robot::Frame::Role::kFoot) {
    throw InputError(spec.file.string(), "single_leg.support",
                     "'" + stance + "' is not a foot of robot '" + model.description().name + "'");
  }
  if (base_push.start_s < spec.single_leg->liftedTime()) {
    throw InputError(spec.file.string(), "world.pushes[0].start_s",
                     "a single-support sweep pushes on one foot: the push must start once the "
                     "swing foot has lifted (t >= " +
                         std::to_string(spec.single_leg->liftedTime()) + " s), got " +
                         std::to_string(base_push.start_s));
  }
  return {sole};
}

// One sweep: its trials run into trial_dir.
struct Sweep {
  const ScenarioSpec& spec;
  bool progress = true;
  sim::PushSpec base_push;
  double duration = 0.0;  ///< of each trial [s]
  fs::path trial_dir;
  int trials = 0;

  // "Survived": the trial's run passed the scenario's criteria; on a plan also without a motion
  // failure (a stumble, a missed step, a late touchdown end the run early, without a fall), a
  // fallback tick or a non-foot contact, and with the stance sole's rotation below its bound
  // (the plan's other criteria, the CoM error to the plan among them, are for unpushed runs).
  bool survived(const RunResult& r) const {
    if (!sweepTrialSurvived(r.metrics)) return false;
    if (!r.json.contains("plan")) return true;
    const auto& c = r.json["plan"]["criteria"];
    for (const char* k : {"motion_failure", "fallback_ticks", "non_foot_contact_ticks"}) {
      if (!c.contains(k) || c[k]["verdict"] != "pass") return false;
    }
    // The push criterion of a plan (issue 21 item 1): the stance sole's rotation.
    const char* rotation = "max_stance_sole_rotation_rad";
    return !c.contains(rotation) || c[rotation]["verdict"] == "pass";
  }

  // The unpushed run (the push with zero force): whether it survives (and got to the push's
  // start), and into `data` its state there, which gives the bound (*have_state: it got there).
  bool unpushedRun(robot::RobotData* data, bool* have_state_out) {
    bool& have_state = *have_state_out;
    have_state = false;
    ScenarioSpec unpushed = spec;
    unpushed.duration_s = duration;
    unpushed.world.pushes = {base_push};
    unpushed.world.pushes[0].peak_n = 0.0;
    const auto r0 = run(unpushed, {.out_dir = trial_dir,
                                   .video = false,
                                   .progress = false,
                                   .plots = false,
                                   .on_tick = [&](double t, const robot::RobotData& d) {
                                     if (have_state || t < base_push.start_s - 1e-9) return;
                                     data->update(d.q(), d.v());
                                     have_state = true;
                                   }});
    ++trials;
    const bool ok = survived(r0) && have_state;
    if (progress) {
      std::fprintf(stderr, "sweep %s: unpushed run %s\n", spec.name.c_str(),
                   ok ? "survived" : "failed");
    }
    return ok;
  }

  // A trial: the scenario's pulse (shape and duration) on `body` along `angle` with `impulse`.
  bool survives(const std::string& body, double angle, double impulse) {
    ScenarioSpec trial = spec;
    trial.duration_s = duration;
    sim::PushSpec p = base_push;
    p.body = body;
    p.direction = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
    p.peak_n = 1.0;
    p.peak_n = impulse / p.impulse();  // the scenario's pulse shape and duration
    trial.world.pushes = {p};
    const auto r =
        run(trial, {.out_dir = trial_dir, .video = false, .progress = false, .plots = false});
    ++trials;
    const bool ok = survived(r);
    if (progress) {
      std::fprintf(stderr, "sweep %s: %s %.0f°: %.2f N·s %s\n", spec.name.c_str(), body.c_str(),
                   angle * 180 / std::numbers::pi, impulse, ok ? "survived" : "failed");
    }
    return ok;
  }
};

// The checked set-up of a sweep: the robot, the scenario's first push, the trials' duration and
// the support soles. @throws InputError for a scenario that cannot be swept or an unknown body.
struct SweepSetup {
  robot::RobotModel model;
  sim::PushSpec base_push;
  double duration = 0.0;
  std::vector<int> support;
};

SweepSetup prepareSweep(const ScenarioSpec& spec, const SweepOptions& options) {
  if (spec.world.pushes.empty()) {
    throw InputError(spec.file.string(), "world.pushes", "a push sweep needs a push to vary");
  }
  SweepSetup s{.model = robot::RobotModel::fromYaml(spec.robot_file),
               .base_push = spec.world.pushes.front(),
               .duration = 0.0,
               .support = {}};
  const double push_end = s.base_push.start_s + s.base_push.duration_s;
  s.duration = options.duration_s > 0.0 ? options.duration_s : spec.duration_s;
  if (!(s.duration > push_end)) {
    throw InputError("", "--duration",
                     "a trial of " + std::to_string(s.duration) + " s ends before the push (" +
                         std::to_string(push_end) + " s)");
  }
  s.support = supportSoles(spec, s.model, s.base_push);
  // The bodies come from the command line (--bodies), not the scenario file: check them here so
  // that the error names the option (body 0, MuJoCo's world, is no robot body).
  const std::vector<std::string> names = s.model.bodyNames();
  for (const auto& body : options.bodies) {
    if (body == "base") continue;
    bool known = false;
    std::string list;
    for (std::size_t k = 1; k < names.size(); ++k) {
      known = known || names[k] == body;
      list += (list.empty() ? "" : ", ") + names[k];
    }
    if (!known) {
      throw InputError("", "--bodies",
                       "'" + body + "' is not a body of robot '" + s.model.description().name +
                           "' (its bodies: base, " + list + ")");
    }
  }
  return s;
}

// The trial runner of a prepared sweep; its trials write into trial_dir.
Sweep makeSweep(const ScenarioSpec& spec, const SweepSetup& setup, bool progress,
                fs::path trial_dir) {
  return Sweep{.spec = spec,
               .progress = progress,
               .base_push = setup.base_push,
               .duration = setup.duration,
               .trial_dir = std::move(trial_dir),
               .trials = 0};
}

double directionAngle(int i, int directions) { return 2.0 * std::numbers::pi * i / directions; }

// One (direction, body) of the sweep: the bisection's bracket and the bound; `problem` says why a
// job left it without a result.
struct DirectionOutcome {
  std::string body;
  double angle = 0.0, lo = 0.0, hi = 0.0, bound = 0.0;
  std::string problem;  ///< "" if computed
};

// The bisection on [0, 2 bound] of the largest impulse survived (none after a failed unpushed
// run: the bracket is [0, 0]).
DirectionOutcome bisect(Sweep& sweep, const std::string& body, double angle, double bound,
                        bool unpushed_ok, int bisections) {
  double lo = 0.0, hi = 2.0 * bound;
  for (int k = 0; unpushed_ok && k < bisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    (sweep.survives(body, angle, mid) ? lo : hi) = mid;
  }
  if (!unpushed_ok) hi = 0.0;
  return {.body = body, .angle = angle, .lo = lo, .hi = hi, .bound = bound, .problem = ""};
}

// Writes sweep.csv, sweep.png and metrics.json from the outcomes (directions × bodies, in that
// order) and returns the metrics. `failed_jobs`: the jobs without a result (jobs only).
nlohmann::json writeSweep(const ScenarioSpec& spec, const SweepOptions& options,
                          const SweepSetup& setup, bool unpushed_ok, int trials,
                          const std::vector<DirectionOutcome>& outcomes,
                          const nlohmann::json& failed_jobs) {
  // sweep.csv is a table over directions, not a time series: its first column is its abscissa,
  // direction_rad (DESIGN.md's t_s-first rule, which io::CsvWriter enforces, is for time
  // series; docs/outputs.md). Written here, row by row.
  std::vector<std::string> cols = {"direction_rad"};
  for (const auto& b : options.bodies) {
    cols.push_back(b + "_survived_ns");
    cols.push_back(b + "_bound_ns");
  }
  std::ofstream csv(options.out_dir / "sweep.csv");
  for (std::size_t c = 0; c < cols.size(); ++c) csv << (c ? "," : "") << cols[c];
  csv << "\n";
  auto cell = [&csv](double v, bool first = false) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    csv << (first ? "" : ",") << buf;
  };
  nlohmann::json m;
  m["directions"] = nlohmann::json::array();
  double worst_ratio = 1e9;
  const std::size_t nb = options.bodies.size();
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const DirectionOutcome& o = outcomes[i];
    if (i % nb == 0) cell(o.angle, true);
    const double ratio = o.bound > 0.0 ? o.lo / o.bound : 0.0;
    cell(o.lo);
    cell(o.bound);
    if (o.problem.empty()) worst_ratio = std::min(worst_ratio, ratio);
    m["directions"].push_back({{"body", o.body},
                               {"direction_rad", o.angle},
                               {"survived_ns", o.lo},
                               {"failed_ns", o.hi},
                               {"capture_point_bound_ns", o.bound},
                               {"ratio", o.problem.empty() ? ratio : o.lo}});
    if (i % nb == nb - 1) csv << "\n";
  }
  csv.close();
  if (!csv) {
    throw std::runtime_error("cannot write " + (options.out_dir / "sweep.csv").string());
  }
  // No plot when no job gave a result (gnuplot cannot draw all-NaN columns).
  bool any = false;
  for (const auto& o : outcomes) any = any || o.problem.empty();
  std::error_code ec;
  fs::remove(options.out_dir / "sweep.png", ec);
  if (any) {
    io::plotCsv(options.out_dir / "sweep.csv", options.out_dir / "sweep.png",
                {.title = spec.name + ": largest impulse survived vs capture-point bound",
                 .x_column = "direction_rad",
                 .x_label = "push direction [rad]",
                 .y_columns = std::vector<std::string>(cols.begin() + 1, cols.end())});
  }
  const bool complete = failed_jobs.empty();
  const bool ok = complete && unpushed_ok && worst_ratio >= 0.5;
  m["success"] = ok;
  m["status"] = !complete ? "incomplete: " + std::to_string(failed_jobs.size()) +
                                " jobs without a result (failed_jobs)"
                : !unpushed_ok ? "fails without a push"
                : ok           ? "ok"
                               : "below half the capture-point bound";
  if (!complete) m["failed_jobs"] = failed_jobs;
  m["scenario"] = spec.name;
  m["robot"] = setup.model.description().name;
  m["support"] = setup.support.size() == 1 ? "single" : "double";
  std::vector<std::string> soles;
  for (int f : setup.support) soles.push_back(setup.model.frames()[f].name);
  m["support_soles"] = soles;
  m["push_start_s"] = setup.base_push.start_s;
  m["push_duration_s"] = setup.base_push.duration_s;
  m["push_shape"] =
      setup.base_push.shape == sim::PushSpec::Shape::kRectangular ? "rectangular" : "half_sine";
  m["trial_duration_s"] = setup.duration;
  m["bisections"] = options.bisections;
  m["unpushed_survived"] = unpushed_ok;
  m["min_ratio_to_bound"] = worst_ratio;
  m["trials"] = trials;
  io::writeJsonFile(options.out_dir / "metrics.json", io::encodeNonFinite(m));
  return m;
}

void clearOutputs(const fs::path& out) {
  fs::create_directories(out);
  std::error_code ec;
  fs::remove(out / "metrics.json", ec);
}

nlohmann::json vectorJson(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd jsonVector(const nlohmann::json& j) {
  const auto x = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
}

SweepOptions jobSweepOptions(const nlohmann::json& params) {
  SweepOptions o;
  o.duration_s = params.at("trial_duration_s").get<double>();
  o.bodies.clear();
  if (params.contains("body")) o.bodies = {params["body"].get<std::string>()};
  return o;
}

}  // namespace

nlohmann::json pushSweep(const ScenarioSpec& spec, const SweepOptions& options) {
  const SweepSetup setup = prepareSweep(spec, options);
  clearOutputs(options.out_dir);
  Sweep sweep = makeSweep(spec, setup, options.progress, options.out_dir / "trial");
  robot::RobotData data(setup.model);
  bool have_state = false;
  const bool unpushed_ok = sweep.unpushedRun(&data, &have_state);
  std::vector<DirectionOutcome> outcomes;
  for (int i = 0; i < options.directions; ++i) {
    const double angle = directionAngle(i, options.directions);
    for (const auto& body : options.bodies) {
      const double bound =
          have_state ? capturePointBound(setup.model, data, angle, setup.support) : 0.0;
      outcomes.push_back(bisect(sweep, body, angle, bound, unpushed_ok, options.bisections));
    }
  }
  std::error_code ec;
  fs::remove_all(sweep.trial_dir, ec);
  return writeSweep(spec, options, setup, unpushed_ok, sweep.trials, outcomes,
                    nlohmann::json::array());
}

JobStages pushSweepJobs(const ScenarioSpec& spec, const SweepOptions& options) {
  const SweepSetup setup = prepareSweep(spec, options);
  const nlohmann::json inputs = scenarioInputs(spec);
  nlohmann::json base = detail::scenarioParams(spec);
  base["trial_duration_s"] = setup.duration;
  const Job unpushed{.kind = "push_unpushed", .params = base, .inputs = inputs, .after = {}};
  JobStages stages(2);
  stages[0].push_back(unpushed);
  for (int i = 0; i < options.directions; ++i) {
    for (const auto& body : options.bodies) {
      nlohmann::json p = base;
      p["direction_index"] = i;
      p["directions"] = options.directions;
      p["body"] = body;
      p["bisections"] = options.bisections;
      stages[1].push_back(
          {.kind = "push_direction", .params = p, .inputs = inputs, .after = {unpushed.key()}});
    }
  }
  return stages;
}

nlohmann::json mergePushSweep(const ScenarioSpec& spec, const SweepOptions& options,
                              const JobCache& cache) {
  const SweepSetup setup = prepareSweep(spec, options);
  const JobStages stages = pushSweepJobs(spec, options);
  clearOutputs(options.out_dir);
  nlohmann::json failed = nlohmann::json::array();
  auto problem = [&](const Job& job, const std::string& what) {
    failed.push_back({{"key", job.key()},
                      {"kind", job.kind},
                      {"what", what},
                      {"problem", cache.problem(job.key())}});
  };
  const Job& unpushed = stages[0][0];
  const auto u = cache.result(unpushed.key());
  if (!u) problem(unpushed, "the unpushed run");
  const bool unpushed_ok = u && (*u)["survived"].get<bool>();
  int trials = u ? (*u)["trials"].get<int>() : 0;
  std::vector<DirectionOutcome> outcomes;
  for (const Job& job : stages[1]) {
    const int i = job.params["direction_index"].get<int>();
    const std::string body = job.params["body"].get<std::string>();
    DirectionOutcome o{.body = body, .angle = directionAngle(i, options.directions), .problem = ""};
    if (const auto r = cache.result(job.key())) {
      o.lo = (*r)["survived_ns"].get<double>();
      o.hi = (*r)["failed_ns"].get<double>();
      o.bound = (*r)["capture_point_bound_ns"].get<double>();
      trials += (*r)["trials"].get<int>();
    } else {
      o.lo = o.hi = o.bound = std::numeric_limits<double>::quiet_NaN();
      o.problem = cache.problem(job.key());
      char what[96];
      std::snprintf(what, sizeof what, "direction %d (%.17g rad), body %s", i, o.angle,
                    body.c_str());
      problem(job, what);
    }
    outcomes.push_back(o);
  }
  return writeSweep(spec, options, setup, unpushed_ok, trials, outcomes, failed);
}

namespace detail {

nlohmann::json runPushUnpushedJob(const Job& job, const fs::path& dir) {
  const ScenarioSpec spec = jobScenario(job.params);
  const SweepSetup setup = prepareSweep(spec, jobSweepOptions(job.params));
  Sweep sweep = makeSweep(spec, setup, false, dir / "trial");
  robot::RobotData data(setup.model);
  bool have_state = false;
  const bool ok = sweep.unpushedRun(&data, &have_state);
  std::error_code ec;
  fs::remove_all(sweep.trial_dir, ec);
  nlohmann::json r = {{"survived", ok}, {"have_state", have_state}, {"trials", sweep.trials}};
  // The state at the push's start, which gives the bound (doubles round-trip through JSON).
  r["q"] = vectorJson(data.q());
  r["v"] = vectorJson(data.v());
  return r;
}

nlohmann::json runPushDirectionJob(const Job& job, const fs::path& dir, const JobCache& cache) {
  const ScenarioSpec spec = jobScenario(job.params);
  const SweepSetup setup = prepareSweep(spec, jobSweepOptions(job.params));
  const auto u = cache.result(job.after.at(0));
  if (!u) {
    throw std::runtime_error("the unpushed run (job " + job.after[0] +
                             ") has no result: " + cache.problem(job.after[0]));
  }
  robot::RobotData data(setup.model);
  const bool have_state = (*u)["have_state"].get<bool>();
  if (have_state) data.update(jsonVector((*u)["q"]), jsonVector((*u)["v"]));
  const double angle =
      directionAngle(job.params["direction_index"].get<int>(), job.params["directions"].get<int>());
  const double bound =
      have_state ? capturePointBound(setup.model, data, angle, setup.support) : 0.0;
  Sweep sweep = makeSweep(spec, setup, false, dir / "trial");
  const DirectionOutcome o =
      bisect(sweep, job.params["body"].get<std::string>(), angle, bound,
             (*u)["survived"].get<bool>(), job.params["bisections"].get<int>());
  std::error_code ec;
  fs::remove_all(sweep.trial_dir, ec);
  return {{"survived_ns", o.lo},
          {"failed_ns", o.hi},
          {"capture_point_bound_ns", o.bound},
          {"trials", sweep.trials}};
}

}  // namespace detail

}  // namespace mocca::scenario
