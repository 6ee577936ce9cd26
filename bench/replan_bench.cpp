// One re-plan as motion::Replanner makes it in the closed loop (docs/motion.md "Re-planning"):
// the walk cut at τ (cutPlan), from its own trajectory's state there as a penalty (soft), the
// contacts in progress starting from its wrenches at τ, the full plan's reference shifted to τ,
// warm-started from it: planMomentum's set-up, solve and 1 kHz check. Early cuts (most of the
// plan left, the costliest) just after the first lift-off (2.05 s) and touchdown (3.05 s), and a
// late one (20.05 s). And the time-varying LQR's gains on the re-planned trajectory (what a
// re-plan adds for `momentum_feedback: {type: lqr}`).

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/feedback/lqr.hpp"
#include "mocca/robot/robot_model.hpp"

namespace {

using namespace mocca;

struct Replan {
  contact::ContactPlan cut;
  centroidal::PlannerParameters params;
  centroidal::PlanResult full;
  double t_cut = 0.0;
  bool ok = false;

  Replan(const std::string& name, double t) : t_cut(t) {
    const contact::ContactPlan plan =
        contact::loadContactPlan(sourceDir() / "plans" / (name + ".yaml"));
    const robot::RobotModel model = robot::RobotModel::fromYaml(*plan.robot);
    const centroidal::RobotPlan rp = centroidal::planForRobot(plan, model);
    full = centroidal::planMomentum(rp.plan, rp.params);
    if (!full.success) return;
    cut = centroidal::cutPlan(rp.plan, t);
    params = rp.params;
    params.initial.state = full.trajectory.state(t);
    params.initial.soft = true;
    params.reference = std::make_shared<const centroidal::CentroidalReference>(
        rp.plan, params.mass, params.nominal_com_height, params.reference_smoothing);
    params.reference_offset = t;
    for (std::size_t e = 0; e < cut.effectors.size(); ++e) {
      const auto& c = cut.effectors[e].contacts;
      if (c.empty() || c[0].t_start > 0.0) continue;
      const int j = full.trajectory.activePhase(static_cast<int>(e), t);
      if (j >= 0)
        params.initial.wrenches.push_back({static_cast<int>(e), 0, full.trajectory.wrench(j, t)});
    }
    ok = true;
  }
  centroidal::PlanResult solve() const {
    centroidal::PlanOptions opt;
    opt.warm_start = &full.trajectory;
    opt.warm_start_offset = t_cut;
    return centroidal::planMomentum(cut, params, opt);
  }
};

void BM_ReplanInLoop(benchmark::State& state, const std::string& name, double t_cut) {
  const Replan r(name, t_cut);
  if (!r.ok) {
    state.SkipWithError("full plan not solved");
    return;
  }
  int iterations = 0, knots = 0;
  for (auto _ : state) {
    const centroidal::PlanResult res = r.solve();
    if (!res.success) state.SkipWithError("not solved");
    iterations = res.iterations;
    knots = res.num_knots;
    benchmark::DoNotOptimize(res.cost);
  }
  state.counters["iterations"] = iterations;
  state.counters["knots"] = knots;
}

void BM_ReplanLqrGains(benchmark::State& state, const std::string& name, double t_cut) {
  const Replan r(name, t_cut);
  const centroidal::PlanResult res = r.ok ? r.solve() : centroidal::PlanResult{};
  if (!res.success) {
    state.SkipWithError("not solved");
    return;
  }
  const feedback::LqrCost cost;
  for (auto _ : state) {
    const feedback::TimeVaryingLqr lqr(res.trajectory, cost);
    benchmark::DoNotOptimize(lqr.numNodes());
  }
}

BENCHMARK_CAPTURE(BM_ReplanInLoop, walk_upright_liftoff, "walk-upright", 2.05)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReplanInLoop, walk_upright_touchdown, "walk-upright", 3.05)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReplanInLoop, walk_upright_late, "walk-upright", 20.05)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReplanInLoop, walk_talos_liftoff, "walk-talos", 2.05)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReplanLqrGains, walk_upright_liftoff, "walk-upright", 2.05)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
