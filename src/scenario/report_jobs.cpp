// The report's job kinds (runJob dispatches every "report_*" kind here; docs/report.md):
//   report_sim        one scenario run with its plots (and video), kept in the job's directory
//                     (CACHE/<key>/run/) for the page; result: its metrics.json
//   report_plan       the scenario's plan solved from the naive start; result: status and times
//   report_half_bound the PD-vs-LQR comparison's half-bound pushes (one per direction, at half
//                     the capture-point bound of the PD's sweep, read from its jobs' results)
//   report_gains      the time-varying LQR's K(t) over the scenario's plan (gains.{csv,png})
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "feedback_comparison_detail.hpp"
#include "jobs_detail.hpp"
#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/io/json.hpp"
#include "mocca/robot/description.hpp"
#include "mocca/robot/robot_model.hpp"
#include "mocca/scenario/feedback_comparison.hpp"
#include "mocca/scenario/scenario.hpp"
#include "mocca/wbc/controller.hpp"

namespace mocca::scenario::detail {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json simJob(const Job& job, const fs::path& dir) {
  ScenarioSpec spec = jobScenario(job.params);
  if (job.params.contains("duration_s")) spec.duration_s = job.params["duration_s"].get<double>();
  const fs::path out = dir / "run";
  std::error_code ec;
  fs::remove_all(out, ec);
  const RunResult r = run(spec, {.out_dir = out,
                                 .video = job.params.value("video", false),
                                 .progress = false,
                                 .plots = true,
                                 .on_tick = nullptr});
  fs::remove(out / "log.csv", ec);  // the page shows the plots; the log is large
  return r.json;
}

json planJob(const Job& job) {
  const ScenarioSpec spec = jobScenario(job.params);
  if (!spec.plan_file) throw std::runtime_error(spec.file.string() + ": no plan");
  const robot::RobotModel model(robot::loadRobotDescription(spec.robot_file));
  const centroidal::RobotPlan rp =
      centroidal::planForRobot(contact::loadContactPlan(*spec.plan_file), model);
  const centroidal::PlanResult r = centroidal::planMomentum(rp.plan, rp.params);  // naive start
  return {{"plan", spec.plan_file->filename().string()},
          {"status", r.success ? "solved" : centroidal::toString(r.status)},
          {"setup_time_ms", r.setup_time_ms},
          {"solve_time_ms", r.solve_time_ms},
          {"iterations", r.iterations},
          {"knots", r.num_knots},
          {"duration_s", rp.plan.duration}};
}

json halfBoundJobKind(const Job& job, const fs::path& dir, const JobCache& cache) {
  ScenarioSpec spec = jobScenario(job.params);
  spec.world.pushes.resize(1);
  if (job.params.contains("duration_s")) spec.duration_s = job.params["duration_s"].get<double>();
  std::vector<double> bounds;
  for (const auto& key : job.after) {
    const auto r = cache.result(key);
    if (!r) throw std::runtime_error("the PD sweep's job " + key + " has no result");
    bounds.push_back((*r)["capture_point_bound_ns"].get<double>());
  }
  halfBoundRun(spec, bounds, dir / "half");
  json out = io::readJsonFile(dir / "half" / "result.json");
  std::error_code ec;
  fs::remove_all(dir / "half", ec);
  return out;
}

json gainsJob(const Job& job, const fs::path& dir) {
  const ScenarioSpec spec = jobScenario(job.params);
  const robot::RobotModel model = robot::RobotModel::fromYaml(spec.robot_file);
  const auto desc = wbc::loadControllerDescription(spec.wbc_description, model);
  const PlannedScenario ps = planScenario(spec.file);
  const GainSchedule gs = lqrGainSchedule(ps.trajectory, desc.lqr, ps.effectors, 0.01);
  writeGainSchedule(gs, dir / "gains.csv", dir / "gains.png",
                    "time-varying LQR gains over " + ps.plan_file.filename().string());
  // The CoM → κ̇ feedback torque, −K_W[T, r] (x, y): its largest entry, diagonal and off.
  double diag = 0.0, off = 0.0;
  for (const auto& k : gs.K_W) {
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) {
        const double v = std::abs(k(3 + a, b));
        (a == b ? diag : off) = std::max(a == b ? diag : off, v);
      }
    }
  }
  return {{"max_feedback_torque_per_m", std::max(diag, off)},
          {"max_feedback_torque_diag_nm_per_m", diag},
          {"max_feedback_torque_cross_nm_per_m", off},
          {"samples", gs.t.size()},
          {"plan", ps.plan_file.filename().string()}};
}

}  // namespace

json runReportJob(const Job& job, const fs::path& dir, const JobCache& cache) {
  if (job.kind == "report_sim") return simJob(job, dir);
  if (job.kind == "report_plan") return planJob(job);
  if (job.kind == "report_half_bound") return halfBoundJobKind(job, dir, cache);
  if (job.kind == "report_gains") return gainsJob(job, dir);
  throw std::runtime_error("unknown job kind '" + job.kind + "'");
}

}  // namespace mocca::scenario::detail
