// `mocca plan PLAN.yaml --out DIR` and `mocca bench plan`: the momentum planner from the command
// line. When the plan names a robot (`robot:`), the plan is set up for it
// (centroidal::planForRobot): effectors checked against its feet, the plan aligned with its soles
// at the nominal posture, the initial CoM its nominal CoM, leg limits from its model; mass, reach
// and nominal CoM height from the description unless the plan overrides them (mass_kg,
// max_contact_distance_m, nominal_com_height_m; see docs/contact-plan.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_timing.hpp"
#include "commands.hpp"
#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/io/csv.hpp"
#include "mocca/io/json.hpp"
#include "mocca/io/plot.hpp"
#include "mocca/robot/description.hpp"
#include "mocca/robot/robot_model.hpp"

namespace mocca::cli {

namespace {

namespace fs = std::filesystem;
using centroidal::PlannerParameters;
using centroidal::PlanResult;

struct PlanSetup {
  contact::ContactPlan plan;
  PlannerParameters params;
  std::optional<centroidal::RobotPlan> robot;  ///< the set-up for the robot, if the plan names one
};

PlanSetup setup(const fs::path& file) {
  PlanSetup s;
  s.plan = contact::loadContactPlan(file);
  const contact::ContactPlan& p = s.plan;
  if (p.robot) {
    const robot::RobotModel model(robot::loadRobotDescription(*p.robot));
    s.robot = centroidal::planForRobot(p, model);
    s.plan = s.robot->plan;
    s.params = s.robot->params;
    return s;
  }
  if (!p.mass) {
    throw InputError(file.string(), "robot",
                     "the plan names no robot description and gives no mass_kg");
  }
  s.params = centroidal::plannerParameters(p, *p.mass, p.max_contact_distance.value_or(1.0),
                                           p.nominal_com_height.value_or(0.85));
  return s;
}

std::vector<std::string> effectorColumns(const std::string& name) {
  return {name + "_fx_n",  name + "_fy_n",    name + "_fz_n",    name + "_tx_nm", name + "_ty_nm",
          name + "_tz_nm", name + "_cop_x_m", name + "_cop_y_m", name + "_active"};
}

void writeCsv(const fs::path& path, const contact::ContactPlan& plan, const PlanResult& r,
              const centroidal::CentroidalReference& ref) {
  std::vector<std::string> cols{"t_s"};
  // The momentum columns are named as in the simulated runs' logs (scenario::LogSchema):
  // l, κ and their rates l̇ (ldot), κ̇ (kdot).
  for (const char* q :
       {"com_%c_m", "com_ref_%c_m", "l_%c_ns", "kappa_%c_nms", "ldot_%c_n", "kdot_%c_nm"}) {
    for (char a : {'x', 'y', 'z'}) {
      char buf[64];
      std::snprintf(buf, sizeof buf, q, a);
      cols.push_back(buf);
    }
  }
  for (const auto& e : plan.effectors) {
    for (const auto& c : effectorColumns(e.name)) cols.push_back(c);
  }
  io::CsvWriter csv(path, cols);
  const auto& traj = r.trajectory;
  // Rows every 1 ms before T, then one at T exactly: never past the horizon (where every contact
  // is inactive), whether or not T is a multiple of 1 ms.
  const double T = traj.duration();
  const int n = static_cast<int>(std::floor((T - 1e-9) * 1000.0)) + 2;
  for (int i = 0; i < n; ++i) {
    const double t = i + 1 < n ? std::min(i * 1e-3, T) : T;
    const centroidal::MomentumState x = traj.state(t);
    const centroidal::MomentumRate d = traj.rate(t);
    csv.add(t);
    csv.add(x.r);
    csv.add(ref.com(t));
    csv.add(x.l);
    csv.add(x.kappa);
    csv.add(d.l_dot);
    csv.add(d.kappa_dot);
    for (std::size_t e = 0; e < plan.effectors.size(); ++e) {
      const int ph = traj.activePhase(static_cast<int>(e), t);
      Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
      Eigen::Vector2d cop = Eigen::Vector2d::Zero();
      if (ph >= 0) {
        w = traj.wrench(ph, t);
        cop = traj.cop(ph, t);
      }
      csv.add(w);
      csv.add(cop);
      csv.add(ph >= 0 ? 1.0 : 0.0);
    }
    csv.endRow();
  }
  csv.close();
}

void writePlots(const fs::path& csv, const fs::path& dir, const contact::ContactPlan& plan) {
  io::MultiPlotSpec com{"Centre of mass (planned and reference)", "t_s", "", {}, 1000, 260};
  for (char a : {'x', 'y', 'z'}) {
    const std::string s(1, a);
    com.panels.push_back(
        {"com " + s, {"com_" + s + "_m", "com_ref_" + s + "_m"}, "[m]", {"planned", "reference"}});
  }
  io::plotCsvPanels(csv, dir / "com.png", com);
  io::MultiPlotSpec mom{"Momentum", "t_s", "", {}, 1000, 300};
  mom.panels.push_back(
      {"linear momentum", {"l_x_ns", "l_y_ns", "l_z_ns"}, "[N·s]", {"x", "y", "z"}});
  mom.panels.push_back({"angular momentum about the CoM",
                        {"kappa_x_nms", "kappa_y_nms", "kappa_z_nms"},
                        "[N·m·s]",
                        {"x", "y", "z"}});
  io::plotCsvPanels(csv, dir / "momentum.png", mom);
  io::MultiPlotSpec forces{"Contact forces (contact frame)", "t_s", "", {}, 1000, 240};
  io::MultiPlotSpec cops{"Centres of pressure (sole frame)", "t_s", "", {}, 1000, 240};
  for (const auto& e : plan.effectors) {
    forces.panels.push_back({e.name,
                             {e.name + "_fx_n", e.name + "_fy_n", e.name + "_fz_n"},
                             "[N]",
                             {"f_x", "f_y", "f_z"}});
    if (e.type == contact::ContactType::kSurface) {
      cops.panels.push_back(
          {e.name, {e.name + "_cop_x_m", e.name + "_cop_y_m"}, "[m]", {"cop_x", "cop_y"}});
    }
  }
  io::plotCsvPanels(csv, dir / "forces.png", forces);
  if (!cops.panels.empty()) io::plotCsvPanels(csv, dir / "cops.png", cops);
}

nlohmann::json metrics(const PlanSetup& s, const PlanResult& r) {
  nlohmann::json j;
  j["success"] = r.success;
  j["status"] = r.success ? "solved" : centroidal::toString(r.status);
  if (r.status == centroidal::SolveStatus::kOptimal && !r.success) j["status"] = "check_failed";
  j["plan"] = s.plan.file.string();
  j["solver"] = r.solver;
  j["mass_kg"] = s.params.mass;
  j["duration_s"] = s.plan.duration;
  j["num_knots"] = r.num_knots;
  j["num_variables"] = r.num_variables;
  j["num_equalities"] = r.num_equalities;
  j["num_inequalities"] = r.num_inequalities;
  j["iterations"] = r.iterations;
  j["solve_time_ms"] = io::toJson(r.solve_time_ms);
  j["setup_time_ms"] = io::toJson(r.setup_time_ms);
  j["cost"] = io::toJson(r.cost);
  j["max_com_residual_m"] = io::toJson(r.max_com_residual);
  j["max_linear_momentum_residual_ns"] = io::toJson(r.max_linear_momentum_residual);
  j["max_angular_momentum_residual_nms"] = io::toJson(r.max_angular_momentum_residual);
  j["max_friction_violation_n"] = io::toJson(r.check.max_friction_violation);
  j["max_cop_violation_m"] = io::toJson(r.check.max_cop_violation);
  j["max_normal_torque_violation_nm"] = io::toJson(r.check.max_normal_torque_violation);
  j["max_reach_violation_m"] = io::toJson(r.check.max_reach_violation);
  j["max_inactive_wrench_n"] = io::toJson(r.check.max_inactive_wrench);
  j["max_hip_distance_below_m"] = io::toJson(r.check.max_hip_distance_below);
  j["max_hip_distance_above_m"] = io::toJson(r.check.max_hip_distance_above);
  j["max_vertical_acceleration_m_s2"] = io::toJson(r.check.max_vertical_acceleration);
  j["max_vertical_acceleration_violation_m_s2"] =
      io::toJson(r.check.max_vertical_acceleration_violation);
  j["vertical_acceleration_bound_m_s2"] = io::toJson(s.params.max_vertical_acceleration);
  if (s.robot) {
    j["plan_alignment"] = {
        {"yaw_rad", io::toJson(s.robot->yaw)},
        {"translation_m",
         {io::toJson(s.robot->translation.x()), io::toJson(s.robot->translation.y()),
          io::toJson(s.robot->translation.z())}},
        {"max_first_contact_offset_m", io::toJson(s.robot->max_first_contact_offset)}};
    nlohmann::json legs = nlohmann::json::array();
    for (const auto& l : s.params.legs) {
      legs.push_back({{"effector", l.effector},
                      {"length_m", io::toJson(l.length)},
                      {"hip_offset_m",
                       {io::toJson(l.hip_offset.x()), io::toJson(l.hip_offset.y()),
                        io::toJson(l.hip_offset.z())}}});
    }
    j["legs"] = legs;
  }
  j["check_samples"] = r.check.samples;
  nlohmann::json worst = nlohmann::json::array();
  for (const auto& w : r.worst_constraints) {
    worst.push_back(
        {{"constraint", w.description}, {"residual", io::toJson(w.value)}, {"unit", w.unit}});
  }
  j["worst_constraints"] = worst;
  return j;
}

int runPlan(const fs::path& file, const fs::path& out, const std::string& solver, bool verbose) {
  const PlanSetup s = setup(file);
  centroidal::PlanOptions opt;
  opt.solver =
      solver == "ipopt" ? centroidal::SolverKind::kIpopt : centroidal::SolverKind::kInteriorPoint;
  opt.solver_options.verbose = verbose;
  const PlanResult r = centroidal::planMomentum(s.plan, s.params, opt);
  fs::create_directories(out);
  io::writeJsonFile(out / "metrics.json", metrics(s, r));
  std::fprintf(stderr, "mocca plan: %s: %s in %.1f ms (%d iterations, %d knots)\n",
               file.string().c_str(), r.success ? "solved" : centroidal::toString(r.status),
               r.solve_time_ms + r.setup_time_ms, r.iterations, r.num_knots);
  if (!r.success) {
    std::fprintf(stderr, "mocca plan: no valid trajectory; largest constraint residuals:\n");
    for (const auto& w : r.worst_constraints) {
      std::fprintf(stderr, "  %s: %.3g %s\n", w.description.c_str(), w.value, w.unit.c_str());
    }
    return 1;
  }
  const centroidal::CentroidalReference ref(s.plan, s.params.mass, s.params.nominal_com_height,
                                            s.params.reference_smoothing);
  writeCsv(out / "trajectory.csv", s.plan, r, ref);
  writePlots(out / "trajectory.csv", out, s.plan);
  return 0;
}

int runBench(int runs, const std::vector<std::string>& only) {
  const fs::path dir = sourceDir() / "plans";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  nlohmann::json cases = nlohmann::json::object();
  for (const fs::path& f : files) {
    const std::string name = f.stem().string();
    if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
    const PlanSetup s = setup(f);
    std::vector<double> ms;
    int iterations = 0;
    bool ok = true;
    for (int i = 0; i < runs; ++i) {
      const PlanResult r = centroidal::planMomentum(s.plan, s.params);
      ms.push_back(r.setup_time_ms + r.solve_time_ms);
      iterations = r.iterations;
      ok = ok && r.success;
    }
    cases[name] = timingCase(ms, "ms");
    cases[name]["iterations"] = iterations;
    cases[name]["success"] = ok;
    std::fprintf(stderr, "bench plan: %s median %.1f ms\n", name.c_str(),
                 cases[name]["median_ms"].get<double>());
  }
  nlohmann::json j{{"benchmark", "plan"}, {"cases", cases}};
  std::cout << io::encodeNonFinite(j).dump(2) << std::endl;
  return 0;
}

}  // namespace

void registerPlan(CLI::App& app, Action& selected) {
  auto* cmd = app.add_subcommand("plan", "Plan momentum and contact wrenches over a contact plan");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto solver = std::make_shared<std::string>("fast");
  auto verbose = std::make_shared<bool>(false);
  cmd->add_option("plan", *file, "contact plan YAML (docs/contact-plan.md)")->required();
  cmd->add_option("--out", *out, "output directory (metrics.json, trajectory.csv, PNG plots)")
      ->required();
  cmd->add_option("--solver", *solver, "fast (structured interior point) or ipopt")
      ->check(CLI::IsMember({"fast", "ipopt"}));
  cmd->add_flag("--verbose", *verbose, "print solver iterations on stderr");
  cmd->callback([&selected, file, out, solver, verbose] {
    selected = [file, out, solver, verbose] { return runPlan(*file, *out, *solver, *verbose); };
  });
}

void registerBenchPlan(CLI::App& bench, Action& selected) {
  auto* cmd =
      bench.add_subcommand("plan", "Time the planner on the shipped plans (JSON on stdout)");
  auto runs = std::make_shared<int>(20);
  auto only = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--runs", *runs, "solves per plan")->check(CLI::PositiveNumber);
  cmd->add_option("--case", *only, "only these plans (file stems), repeatable");
  cmd->callback(
      [&selected, runs, only] { selected = [runs, only] { return runBench(*runs, *only); }; });
}

}  // namespace mocca::cli
