// The momentum planner on the shipped plans, set up for the robot each names (planForRobot: hip
// and vertical-acceleration bounds included): problem setup + the fast interior-point solve (the
// figure `mocca bench plan` reports), Ipopt on the same problem for comparison, and re-planning:
// the plan cut at mid-time (cutPlan) from the state its own trajectory reaches there, warm-started
// from that trajectory (and, for comparison, from the naive start).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/robot/robot_model.hpp"

namespace {

using namespace mocca;

centroidal::RobotPlan load(const std::string& name) {
  const contact::ContactPlan plan =
      contact::loadContactPlan(sourceDir() / "plans" / (name + ".yaml"));
  const robot::RobotModel model = robot::RobotModel::fromYaml(*plan.robot);
  return centroidal::planForRobot(plan, model);
}

void BM_Plan(benchmark::State& state, const std::string& name, centroidal::SolverKind solver) {
  const centroidal::RobotPlan rp = load(name);
  const centroidal::CentroidalProblem problem(rp.plan, rp.params);
  int iterations = 0;
  for (auto _ : state) {
    const centroidal::CentroidalProblem pr(rp.plan, rp.params);
    const centroidal::SolverResult r = solver == centroidal::SolverKind::kIpopt
                                           ? centroidal::solveIpopt(pr, pr.initialGuess())
                                           : centroidal::solveInteriorPoint(pr, pr.initialGuess());
    if (r.status != centroidal::SolveStatus::kOptimal) state.SkipWithError("not solved");
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["iterations"] = iterations;
  state.counters["knots"] = problem.numKnots();
  state.counters["variables"] = problem.numVariables();
}

// Re-planning at t_cut: setup + solve of the remaining plan from the previous trajectory's state.
void BM_Replan(benchmark::State& state, const std::string& name, double t_cut, bool warm) {
  const centroidal::RobotPlan rp = load(name);
  const centroidal::PlanResult full = centroidal::planMomentum(rp.plan, rp.params);
  if (!full.success) {
    state.SkipWithError("full plan not solved");
    return;
  }
  const contact::ContactPlan cut = centroidal::cutPlan(rp.plan, t_cut);
  centroidal::PlannerParameters p = rp.params;
  p.initial.state = full.trajectory.state(t_cut);
  int iterations = 0, knots = 0;
  for (auto _ : state) {
    const centroidal::CentroidalProblem pr(cut, p);
    const Eigen::VectorXd z0 = warm ? pr.initialGuess(full.trajectory, t_cut) : pr.initialGuess();
    const centroidal::SolverResult r = centroidal::solveInteriorPoint(pr, z0);
    if (r.status != centroidal::SolveStatus::kOptimal) state.SkipWithError("not solved");
    iterations = r.iterations;
    knots = pr.numKnots();
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["iterations"] = iterations;
  state.counters["knots"] = knots;
}

#define MOCCA_PLAN(label, name, solver) \
  BENCHMARK_CAPTURE(BM_Plan, label, name, solver)->Unit(benchmark::kMillisecond)
MOCCA_PLAN(stepping_stones, "stepping-stones", centroidal::SolverKind::kInteriorPoint);
MOCCA_PLAN(walk, "walk", centroidal::SolverKind::kInteriorPoint);
MOCCA_PLAN(hands, "hands", centroidal::SolverKind::kInteriorPoint);
MOCCA_PLAN(jump, "jump", centroidal::SolverKind::kInteriorPoint);
MOCCA_PLAN(stepping_stones_ipopt, "stepping-stones", centroidal::SolverKind::kIpopt);

// Mid-time cuts, in the middle of a double support: walk [13.4, 15.0] at 14.2, stepping stones
// [5.2, 5.6] at 5.4.
BENCHMARK_CAPTURE(BM_Replan, walk_warm, "walk", 14.2, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Replan, walk_cold, "walk", 14.2, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Replan, stepping_stones_warm, "stepping-stones", 5.4, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Replan, stepping_stones_cold, "stepping-stones", 5.4, false)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
