// Cost of one full model update (RobotData::update: kinematics, M, h, every frame's placement,
// Jacobian and drift, CoM, A_G, Ȧ_G v) on the shipped humanoid and on TALOS (reduced model).
//   ./build/model_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "mocca/common/paths.hpp"
#include "mocca/robot/robot_data.hpp"

namespace {

void runUpdate(benchmark::State& state, const char* robot) {
  if (std::string(robot) != "humanoid" && !mocca::sharedDir()) {
    state.SkipWithError("../shared (TALOS) is absent");
    return;
  }
  const auto model = mocca::robot::RobotModel::fromYaml(mocca::sourceDir() / "robots" /
                                                        (std::string(robot) + ".yaml"));
  mocca::robot::RobotData data(model);
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 0.1);
  Eigen::VectorXd q = model.nominalConfiguration();
  Eigen::VectorXd v(model.nv());
  for (int i = 0; i < model.nv(); ++i) v[i] = n(rng);
  for (auto _ : state) {
    q[7] += 1e-9;  // a different state each time, as in a control loop
    data.update(q, v);
    benchmark::DoNotOptimize(data.centroidalDrift().data());
  }
  state.counters["frames"] = static_cast<double>(model.frames().size());
  state.counters["nv"] = model.nv();
}

void BM_ModelUpdate_Humanoid(benchmark::State& s) { runUpdate(s, "humanoid"); }
void BM_ModelUpdate_Talos(benchmark::State& s) { runUpdate(s, "talos"); }
BENCHMARK(BM_ModelUpdate_Humanoid)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ModelUpdate_Talos)->Unit(benchmark::kMicrosecond);

// MuJoCo's full mj_forward on the same model, for scale (it also runs collision detection and
// the constraint solver, which the controller's model does not need).
void BM_MujocoForward_Talos(benchmark::State& state) {
  if (!mocca::sharedDir()) {
    state.SkipWithError("../shared (TALOS) is absent");
    return;
  }
  const auto model = mocca::robot::RobotModel::fromYaml(mocca::sourceDir() / "robots/talos.yaml");
  mjData* d = mj_makeData(model.mj());
  mju_copy(d->qpos, model.nominalConfiguration().data(), model.nq());
  for (auto _ : state) {
    d->qpos[7] += 1e-9;
    mj_forward(model.mj(), d);
    benchmark::DoNotOptimize(d->qacc);
  }
  mj_deleteData(d);
}
BENCHMARK(BM_MujocoForward_Talos)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
