// `mocca model info`, `mocca sim` and `mocca bench model` (push sweeps: cmd_sweep.cpp).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench_timing.hpp"
#include "commands.hpp"
#include "mocca/common/error.hpp"
#include "mocca/io/json.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/scenario.hpp"

namespace mocca::cli {

scenario::ScenarioSpec loadScenarioWith(const std::string& file, const std::string& controller) {
  auto spec = scenario::loadScenario(file);
  if (controller.empty()) return spec;
  if (spec.controller_type != "wbc") {
    throw InputError(file, "controller.type",
                     "'" + spec.controller_type + "': --controller needs a wbc scenario");
  }
  spec.wbc_description = std::filesystem::absolute(controller);
  return spec;
}

namespace {

std::string frameKind(robot::Frame::Role r) {
  switch (r) {
    case robot::Frame::Role::kFoot:
      return "foot";
    case robot::Frame::Role::kPointContact:
      return "point_contact";
    case robot::Frame::Role::kBase:
      return "base";
    default:
      return "other";
  }
}

int modelInfo(const std::string& file, bool json) {
  const auto model = robot::RobotModel::fromYaml(file);
  const mjModel* m = model.mj();
  robot::RobotData data(model);
  data.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()));
  nlohmann::json j;
  j["name"] = model.description().name;
  j["model_file"] = model.description().model_file.string();
  j["nq"] = model.nq();
  j["nv"] = model.nv();
  j["actuated"] = model.na();
  j["passive_joints"] = model.nPassiveJoints();
  j["equality_constraints"] = model.nEqualityConstraints();
  j["bodies"] = m->nbody - 1;
  j["total_mass_kg"] = model.totalMass();
  j["base"] = model.description().base_body;
  j["nominal_com_m"] = {data.com().x(), data.com().y(), data.com().z()};
  for (const auto& f : model.frames()) {
    nlohmann::json fj;
    fj["name"] = f.name;
    fj["kind"] = frameKind(f.role);
    fj["body"] = mj_id2name(m, mjOBJ_BODY, f.body);
    if (f.role == robot::Frame::Role::kFoot) {
      fj["sole_half_extents_m"] = {f.half_extents.x(), f.half_extents.y()};
      fj["friction"] = f.friction;
    }
    j["frames"].push_back(fj);
  }
  for (int i = 0; i < model.na(); ++i) {
    j["actuated_joints"].push_back({{"name", model.actuatedJointNames()[i]},
                                    {"torque_limit_nm", model.torqueLimits()[i]},
                                    {"lower_rad", model.positionLower()[i]},
                                    {"upper_rad", model.positionUpper()[i]}});
  }
  if (json) {
    std::printf("%s\n", io::encodeNonFinite(j).dump(2).c_str());
    return 0;
  }
  std::printf("robot           %s\n", model.description().name.c_str());
  std::printf("model file      %s\n", model.description().model_file.c_str());
  std::printf("DoF             nq = %d, nv = %d, actuated = %d, passive joints = %d\n", model.nq(),
              model.nv(), model.na(), model.nPassiveJoints());
  std::printf("equality constraints %d\n", model.nEqualityConstraints());
  std::printf("total mass      %.1f kg (%.3f)\n", model.totalMass(), model.totalMass());
  std::printf("base            %s\n", model.description().base_body.c_str());
  std::printf("nominal CoM     [%.3f, %.3f, %.3f] m\n", data.com().x(), data.com().y(),
              data.com().z());
  std::printf("frames:\n");
  for (const auto& f : model.frames()) {
    std::printf("  %-14s %-13s on %s", f.name.c_str(), frameKind(f.role).c_str(),
                mj_id2name(m, mjOBJ_BODY, f.body));
    if (f.role == robot::Frame::Role::kFoot) {
      std::printf(", sole half-extents %.3f x %.3f m, friction %.2f", f.half_extents.x(),
                  f.half_extents.y(), f.friction);
    }
    std::printf("\n");
  }
  std::printf("actuated joints (torque limit, range):\n");
  for (int i = 0; i < model.na(); ++i) {
    std::printf("  %-24s %7.1f N·m  [%+.3f, %+.3f]\n", model.actuatedJointNames()[i].c_str(),
                model.torqueLimits()[i], model.positionLower()[i], model.positionUpper()[i]);
  }
  return 0;
}

// The scenario with its whole-body controller description replaced by `controller` (relative
// to the working directory), if given. @throws InputError for a scenario that has no wbc.
int runSim(const std::string& file, const std::string& controller, const std::string& out,
           bool video) {
  const auto spec = loadScenarioWith(file, controller);
  const auto metrics = scenario::runScenario(spec, {.out_dir = out, .video = video});
  std::printf("%s\n", io::encodeNonFinite(metrics).dump(2).c_str());
  std::fprintf(stderr, "sim: wrote %s (metrics.json, log.csv, *.png%s)\n", out.c_str(),
               video ? ", video.mp4" : "");
  return metrics["success"].get<bool>() ? 0 : 1;
}

int benchModel(const std::string& file, int n) {
  const auto model = robot::RobotModel::fromYaml(file);
  robot::RobotData data(model);
  Eigen::VectorXd q = model.nominalConfiguration(), v = Eigen::VectorXd::Constant(model.nv(), 0.1);
  std::vector<double> us;
  for (int i = 0; i < n; ++i) {
    q[7] += 1e-6;
    const auto t0 = std::chrono::steady_clock::now();
    data.update(q, v);
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  nlohmann::json j;
  j["benchmark"] = "model";
  j["cases"][model.description().name] = timingCase(std::move(us));
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}

}  // namespace

void registerModel(CLI::App& app, Action& selected) {
  auto* model = app.add_subcommand("model", "Inspect robot descriptions");
  model->require_subcommand(1);
  auto* info = model->add_subcommand("info", "Print DoF, mass, feet, frames and limits of a robot");
  static std::string file;
  static bool json = false;
  info->add_option("ROBOT", file, "robot description YAML")->required();
  info->add_flag("--json", json, "print JSON");
  info->callback([&selected] { selected = [] { return modelInfo(file, json); }; });
}

void registerSim(CLI::App& app, Action& selected) {
  auto* sim = app.add_subcommand("sim", "Run a scenario in the simulated world");
  static std::string file, out, controller;
  static bool video = false;
  sim->add_option("SCENARIO", file, "scenario YAML")->required();
  sim->add_option("--out", out, "run directory (metrics.json, log.csv, plots)")->required();
  sim->add_flag("--video", video, "also render video.mp4 offscreen");
  sim->add_option("--controller", controller,
                  "controller description YAML replacing the scenario's (wbc scenarios)");
  sim->callback([&selected] { selected = [] { return runSim(file, controller, out, video); }; });
}

void registerBenchModel(CLI::App& bench, Action& selected) {
  auto* b = bench.add_subcommand("model", "Time one full model update (M, h, frames, A_G)");
  static std::string file;
  static int n = 20000;
  b->add_option("ROBOT", file, "robot description YAML")->required();
  b->add_option("-n", n, "number of updates");
  b->callback([&selected] { selected = [] { return benchModel(file, n); }; });
}

}  // namespace mocca::cli
