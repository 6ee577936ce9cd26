// Cost of the world's physics on TALOS standing on the ground (nominal posture): MuJoCo's
// collision detection alone and a whole physics step, with the collision prefilter off (/0) and
// on (/1). The same contacts either way (tests/sim: TalosCollisionPrefilterKeepsEveryContact).
// And World::step (physics plus sensing: contact wrenches, state, the sensor snapshot) for the
// humanoid (/0) and TALOS (/1).
//   ./build/sim_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "mocca/common/paths.hpp"
#include "mocca/robot/robot_model.hpp"
#include "mocca/sim/world.hpp"

namespace {

struct TalosWorld {
  mocca::robot::RobotModel model;
  mocca::sim::World world;
  mjData* d;
  TalosWorld(bool prefilter)
      : model(mocca::robot::RobotModel::fromYaml(mocca::sourceDir() / "robots/talos.yaml")),
        world(model, spec(prefilter)),
        d(mj_makeData(world.mj())) {
    reset();
  }
  ~TalosWorld() { mj_deleteData(d); }
  static mocca::sim::WorldSpec spec(bool prefilter) {
    mocca::sim::WorldSpec s;
    s.integrator = mocca::sim::WorldSpec::Integrator::kEuler;  // as the TALOS scenarios
    s.collision_prefilter = prefilter;
    return s;
  }
  void reset() {
    mj_resetData(world.mj(), d);
    mju_copy(d->qpos, world.mjData_()->qpos, world.mj()->nq);  // the world's standing start
    mj_forward(world.mj(), d);
  }
};

void BM_Collision_Talos(benchmark::State& state) {
  if (!mocca::sharedDir()) {
    state.SkipWithError("../shared (TALOS) is absent");
    return;
  }
  TalosWorld w(state.range(0) != 0);
  if (state.range(0) != 0 && !w.world.collisionPrefilterActive()) {
    state.SkipWithError("the prefilter could not be installed");
    return;
  }
  for (auto _ : state) {
    mj_collision(w.world.mj(), w.d);
    benchmark::DoNotOptimize(w.d->ncon);
  }
  state.counters["contacts"] = w.d->ncon;
}
BENCHMARK(BM_Collision_Talos)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A physics step with zero torques from standing, restarted every 100 steps (0.1 s: the robot
// sags on its soles, the contacts stay those of standing).
void BM_PhysicsStep_Talos(benchmark::State& state) {
  if (!mocca::sharedDir()) {
    state.SkipWithError("../shared (TALOS) is absent");
    return;
  }
  TalosWorld w(state.range(0) != 0);
  int k = 0;
  for (auto _ : state) {
    if (++k % 100 == 0) {
      state.PauseTiming();
      w.reset();
      state.ResumeTiming();
    }
    mj_step(w.world.mj(), w.d);
    benchmark::DoNotOptimize(w.d->qacc);
  }
}
BENCHMARK(BM_PhysicsStep_Talos)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// World::step with zero torques from standing, reset every 100 steps (0.1 s: the robot sags on
// its soles, the contacts stay those of standing): MuJoCo's step plus the world's sensing.
void BM_WorldStep(benchmark::State& state) {
  const bool talos = state.range(0) != 0;
  if (talos && !mocca::sharedDir()) {
    state.SkipWithError("../shared (TALOS) is absent");
    return;
  }
  const auto model = mocca::robot::RobotModel::fromYaml(
      mocca::sourceDir() / (talos ? "robots/talos.yaml" : "robots/humanoid.yaml"));
  mocca::sim::World world(model, TalosWorld::spec(true));
  const Eigen::VectorXd q0 = world.q(), v0 = world.v();
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.na());
  int k = 0;
  for (auto _ : state) {
    if (++k % 100 == 0) {
      state.PauseTiming();
      world.reset(q0, v0);
      state.ResumeTiming();
    }
    world.step(tau);
    benchmark::DoNotOptimize(world.q().data());
  }
}
BENCHMARK(BM_WorldStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
