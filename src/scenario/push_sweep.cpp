// The push sweep: the largest impulse survived per direction, against the capture-point bound.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "mocca/common/error.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/io/json.hpp"
#include "mocca/io/plot.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/capture_point.hpp"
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

// One sweep: its trials run into out_dir/trial.
struct Sweep {
  const ScenarioSpec& spec;
  const SweepOptions& options;
  const robot::RobotModel& model;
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
    if (options.progress) {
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
    if (options.progress) {
      std::fprintf(stderr, "sweep %s: %s %.0f°: %.2f N·s %s\n", spec.name.c_str(), body.c_str(),
                   angle * 180 / std::numbers::pi, impulse, ok ? "survived" : "failed");
    }
    return ok;
  }
};

}  // namespace

nlohmann::json pushSweep(const ScenarioSpec& spec, const SweepOptions& options) {
  if (spec.world.pushes.empty()) {
    throw InputError(spec.file.string(), "world.pushes", "a push sweep needs a push to vary");
  }
  const robot::RobotModel model = robot::RobotModel::fromYaml(spec.robot_file);
  const sim::PushSpec base_push = spec.world.pushes.front();
  const double push_end = base_push.start_s + base_push.duration_s;
  const double duration = options.duration_s > 0.0 ? options.duration_s : spec.duration_s;
  if (!(duration > push_end)) {
    throw InputError("", "--duration",
                     "a trial of " + std::to_string(duration) + " s ends before the push (" +
                         std::to_string(push_end) + " s)");
  }
  const std::vector<int> support = supportSoles(spec, model, base_push);
  // The bodies come from the command line (--bodies), not the scenario file: check them here so
  // that the error names the option (body 0, MuJoCo's world, is no robot body).
  const std::vector<std::string> names = model.bodyNames();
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
                       "'" + body + "' is not a body of robot '" + model.description().name +
                           "' (its bodies: base, " + list + ")");
    }
  }
  fs::create_directories(options.out_dir);
  std::error_code ec;
  fs::remove(options.out_dir / "metrics.json", ec);
  Sweep sweep{.spec = spec,
              .options = options,
              .model = model,
              .base_push = base_push,
              .duration = duration,
              .trial_dir = options.out_dir / "trial",
              .trials = 0};

  robot::RobotData data(model);
  bool have_state = false;
  const bool unpushed_ok = sweep.unpushedRun(&data, &have_state);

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
  for (int i = 0; i < options.directions; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / options.directions;
    cell(angle, true);
    for (const auto& body : options.bodies) {
      const double bound = have_state ? capturePointBound(model, data, angle, support) : 0.0;
      double lo = 0.0, hi = 2.0 * bound;
      for (int k = 0; unpushed_ok && k < options.bisections; ++k) {
        const double mid = 0.5 * (lo + hi);
        (sweep.survives(body, angle, mid) ? lo : hi) = mid;
      }
      if (!unpushed_ok) hi = 0.0;
      const double ratio = bound > 0.0 ? lo / bound : 0.0;
      cell(lo);
      cell(bound);
      worst_ratio = std::min(worst_ratio, ratio);
      m["directions"].push_back({{"body", body},
                                 {"direction_rad", angle},
                                 {"survived_ns", lo},
                                 {"failed_ns", hi},
                                 {"capture_point_bound_ns", bound},
                                 {"ratio", ratio}});
    }
    csv << "\n";
  }
  csv.close();
  if (!csv) {
    throw std::runtime_error("cannot write " + (options.out_dir / "sweep.csv").string());
  }
  fs::remove_all(sweep.trial_dir, ec);
  io::plotCsv(options.out_dir / "sweep.csv", options.out_dir / "sweep.png",
              {.title = spec.name + ": largest impulse survived vs capture-point bound",
               .x_column = "direction_rad",
               .x_label = "push direction [rad]",
               .y_columns = std::vector<std::string>(cols.begin() + 1, cols.end())});
  const bool ok = unpushed_ok && worst_ratio >= 0.5;
  m["success"] = ok;
  m["status"] = !unpushed_ok ? "fails without a push"
                : ok         ? "ok"
                             : "below half the capture-point bound";
  m["scenario"] = spec.name;
  m["robot"] = model.description().name;
  m["support"] = support.size() == 1 ? "single" : "double";
  std::vector<std::string> soles;
  for (int f : support) soles.push_back(model.frames()[f].name);
  m["support_soles"] = soles;
  m["push_start_s"] = base_push.start_s;
  m["push_duration_s"] = base_push.duration_s;
  m["push_shape"] =
      base_push.shape == sim::PushSpec::Shape::kRectangular ? "rectangular" : "half_sine";
  m["trial_duration_s"] = duration;
  m["bisections"] = options.bisections;
  m["unpushed_survived"] = unpushed_ok;
  m["min_ratio_to_bound"] = worst_ratio;
  m["trials"] = sweep.trials;
  io::writeJsonFile(options.out_dir / "metrics.json", io::encodeNonFinite(m));
  return m;
}

}  // namespace mocca::scenario
