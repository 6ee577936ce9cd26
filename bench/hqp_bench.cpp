// Google Benchmark of the qp module: the TALOS-sized hierarchy of `mocca bench hqp`, cold and warm,
// and a dense QP. Figures and machine in bench/RESULTS.md (## qp).
#include <benchmark/benchmark.h>

#include "mocca/qp/hqp_solver.hpp"
#include "mocca/qp/random_problems.hpp"

namespace {

using mocca::qp::HqpProblem;
using mocca::qp::HqpSolver;
using mocca::qp::TalosLikeGenerator;

HqpSolver makeSolver() {
  int levels, eq, ineq;
  TalosLikeGenerator::shape(levels, eq, ineq);
  return HqpSolver(TalosLikeGenerator::kN, levels, eq, ineq);
}

void BM_HqpTalosCold(benchmark::State& state) {
  HqpSolver solver = makeSolver();
  TalosLikeGenerator gen(1);
  std::vector<HqpProblem> problems(32);
  for (HqpProblem& p : problems) gen.sample(p);
  size_t i = 0;
  for (auto _ : state) {
    solver.resetWarmStart();
    benchmark::DoNotOptimize(solver.solve(problems[i++ % problems.size()]).x.data());
  }
}
BENCHMARK(BM_HqpTalosCold)->Unit(benchmark::kMicrosecond);

void BM_HqpTalosWarm(benchmark::State& state) {
  HqpSolver solver = makeSolver();
  TalosLikeGenerator gen(1);
  // A pre-generated drifting sequence, so that only the solve is timed.
  std::vector<HqpProblem> ticks(1000);
  HqpProblem p;
  gen.sample(p);
  for (HqpProblem& t : ticks) {
    gen.drift(p);
    t = p;
  }
  solver.solve(ticks.back());
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(solver.solve(ticks[i++ % ticks.size()]).x.data());
}
BENCHMARK(BM_HqpTalosWarm)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
