// `mocca bench wbc`: per-tick cost of the whole-body controller (model update + tasks +
// hierarchical solve) on a robot standing in double support and in single support, with the
// state changing slightly every tick as in a control loop.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>

#include "bench_timing.hpp"
#include "commands.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/wbc/controller.hpp"

namespace mocca::cli {

namespace {

nlohmann::json timeCase(const robot::RobotModel& model, const wbc::ControllerDescription& desc,
                        bool single_support, int ticks) {
  wbc::WholeBodyController ctrl(model, desc);
  auto refs = ctrl.makeReferences();
  if (single_support && refs.contacts.size() > 1) {
    refs.contacts[1].active = false;
    refs.contacts[1].has_swing = true;
  }
  robot::RobotData data(model);
  const Eigen::VectorXd& q = model.nominalConfiguration();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  data.update(q, v);
  if (single_support) {
    const int f = ctrl.contacts()[1].frame;
    refs.contacts[1].p_swing = data.position(f) + Eigen::Vector3d(0, 0, 0.05);
    refs.contacts[1].R_swing = data.rotation(f);
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> us, solve;
  std::vector<std::vector<double>> levelUs;
  std::vector<long> levelIterations;
  int failures = 0;
  long iterations = 0;
  int maxIterations = 0;
  for (int k = 0; k < ticks; ++k) {
    for (int i = 6; i < model.nv(); ++i) v[i] = 0.05 * std::sin(0.01 * k + i);
    refs.momentum_rate << 5 * std::sin(0.003 * k), 5 * std::cos(0.002 * k), 0, 0, 0, 0;
    const auto t0 = std::chrono::steady_clock::now();
    ctrl.update(q, v, refs);
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (!ctrl.report().ok) ++failures;
    solve.push_back(ctrl.report().solve_us);
    if (const qp::HqpResult* r = ctrl.report().result) {
      iterations += r->iterations;
      maxIterations = std::max(maxIterations, r->iterations);
      levelUs.resize(r->numLevels);
      levelIterations.resize(r->numLevels, 0);
      for (int l = 0; l < r->numLevels; ++l) {
        levelUs[l].push_back(r->levels[l].timeUs);
        levelIterations[l] += r->levels[l].iterations;
      }
    }
  }
  // Where the tick goes: the hierarchical solve and, inside it, each level (medians).
  nlohmann::json levels = nlohmann::json::array();
  // With the shape of the last tick: freedom on entry, freedom consumed, rows at a bound.
  const qp::HqpResult* last = ctrl.report().result;
  for (size_t l = 0; l < levelUs.size(); ++l) {
    nlohmann::json lv = {{"level", ctrl.problem().levels[l].name},
                         {"median_us", timingCase(levelUs[l])["median_us"]},
                         {"mean_iterations", static_cast<double>(levelIterations[l]) / ticks}};
    if (last != nullptr && static_cast<int>(l) < last->numLevels) {
      lv["freedom"] = last->levels[l].freedom;
      lv["rank"] = last->levels[l].rank;
      lv["active_constraints"] = last->levels[l].activeConstraints;
    }
    levels.push_back(lv);
  }
  nlohmann::json c = timingCase(std::move(us));
  c["fallbacks"] = failures;
  c["solve_median_us"] = timingCase(std::move(solve))["median_us"];
  // Active-set iterations of the solve per tick, all levels (warm: about one per level).
  c["mean_iterations"] = static_cast<double>(iterations) / ticks;
  c["max_iterations"] = maxIterations;
  c["levels"] = levels;
  return c;
}

int benchWbc(const std::string& robot_file, const std::string& controller_file, int ticks) {
  const auto model = robot::RobotModel::fromYaml(robot_file);
  const auto desc = wbc::loadControllerDescription(controller_file, model);
  nlohmann::json j;
  j["benchmark"] = "wbc";
  j["robot"] = model.description().name;
  j["controller"] = desc.name;
  j["cases"]["double_support"] = timeCase(model, desc, false, ticks);
  j["cases"]["single_support"] = timeCase(model, desc, true, ticks);
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}

}  // namespace

void registerBenchWbc(CLI::App& bench, Action& selected) {
  auto* b = bench.add_subcommand("wbc", "Per-tick cost of the whole-body controller");
  static std::string robot = (sourceDir() / "robots/talos.yaml").string();
  static std::string controller = (sourceDir() / "controllers/default.yaml").string();
  static int ticks = 2000;
  b->add_option("--robot", robot, "robot description YAML (default: TALOS)");
  b->add_option("--controller", controller, "controller description YAML");
  b->add_option("-n", ticks, "ticks per case");
  b->callback([&selected] { selected = [] { return benchWbc(robot, controller, ticks); }; });
}

}  // namespace mocca::cli
