// The momentum planner on the shipped plans: problem setup + the fast interior-point solve (the
// figure `mocca bench plan` reports), and Ipopt on the same problem for comparison.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "mocca/centroidal/planner.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"

namespace {

using namespace mocca;

// The mocca humanoid's numbers (robots/humanoid.yaml), unless the plan overrides them.
centroidal::PlannerParameters params(const contact::ContactPlan& plan) {
  return centroidal::plannerParameters(plan, plan.mass.value_or(73.6),
                                       plan.max_contact_distance.value_or(1.0),
                                       plan.nominal_com_height.value_or(0.80));
}

void BM_Plan(benchmark::State& state, const std::string& name, centroidal::SolverKind solver) {
  const contact::ContactPlan plan =
      contact::loadContactPlan(sourceDir() / "plans" / (name + ".yaml"));
  const centroidal::PlannerParameters p = params(plan);
  const centroidal::CentroidalProblem problem(plan, p);
  const Eigen::VectorXd z0 = problem.initialGuess();
  int iterations = 0;
  for (auto _ : state) {
    const centroidal::CentroidalProblem pr(plan, p);
    const centroidal::SolverResult r = solver == centroidal::SolverKind::kIpopt
                                           ? centroidal::solveIpopt(pr, pr.initialGuess())
                                           : centroidal::solveInteriorPoint(pr, pr.initialGuess());
    if (r.status != centroidal::SolveStatus::kSolved) state.SkipWithError("not solved");
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["iterations"] = iterations;
  state.counters["knots"] = problem.numKnots();
  state.counters["variables"] = problem.numVariables();
}

BENCHMARK_CAPTURE(BM_Plan, stepping_stones, "stepping-stones",
                  centroidal::SolverKind::kInteriorPoint)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, walk, "walk", centroidal::SolverKind::kInteriorPoint)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, hands, "hands", centroidal::SolverKind::kInteriorPoint)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, jump, "jump", centroidal::SolverKind::kInteriorPoint)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, stepping_stones_ipopt, "stepping-stones", centroidal::SolverKind::kIpopt)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
