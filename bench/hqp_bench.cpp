// Google Benchmark of the qp module: the TALOS-sized hierarchy of `mocca bench hqp`, cold and warm,
// and the Goldfarb–Idnani solver of a cold level's dual start on a QP of the momentum level's
// shape. Figures and machine in bench/RESULTS.md (## qp).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <random>

#include "../src/qp/dual_qp.hpp"

#include "mocca/qp/hqp_solver.hpp"
#include "mocca/testing/random_problems.hpp"

namespace {

using mocca::qp::HqpProblem;
using mocca::qp::HqpSolver;
using mocca::qp::TalosLikeGenerator;

HqpSolver makeSolver() {
  int levels, eq, ineq;
  TalosLikeGenerator::shape(levels, eq, ineq);
  return HqpSolver(TalosLikeGenerator::kN, levels, eq, ineq);
}

// Argument 0: the balancing regime (`bench hqp`'s cold and warm), 1: the saturated one.
TalosLikeGenerator::Regime regimeOf(const benchmark::State& state) {
  return state.range(0) == 0 ? TalosLikeGenerator::Regime::kBalancing
                             : TalosLikeGenerator::Regime::kSaturated;
}

void BM_HqpTalosCold(benchmark::State& state) {
  HqpSolver solver = makeSolver();
  TalosLikeGenerator gen(1, regimeOf(state));
  std::vector<HqpProblem> problems(32);
  for (HqpProblem& p : problems) gen.sample(p);
  size_t i = 0;
  for (auto _ : state) {
    solver.resetWarmStart();
    benchmark::DoNotOptimize(solver.solve(problems[i++ % problems.size()]).x.data());
  }
}
BENCHMARK(BM_HqpTalosCold)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_HqpTalosWarm(benchmark::State& state) {
  HqpSolver solver = makeSolver();
  TalosLikeGenerator gen(1, regimeOf(state));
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
BENCHMARK(BM_HqpTalosWarm)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The dual start's QP at the saturated bench hqp's momentum level: 38 free directions, a
// least-squares objective of rank 12 made strictly convex by ε = 1e-8 of its largest diagonal
// entry, 86 two-sided random rows that z = 0 meets, a target outside them: 35 rows end active after
// 115 iterations (more than the momentum level's 31 and 77: random normals make more rows matter).
void BM_DualQpMomentumLevelShape(benchmark::State& state) {
  const int n = 38, m = 86, mB = 12;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N01(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.2, 1.0);
  Eigen::MatrixXd B(mB, n), Nt(n, m);
  Eigen::VectorXd d(mB), c = Eigen::VectorXd::Zero(m), lo(m), hi(m), tol(m);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < mB; ++i) B(i, j) = N01(rng);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) Nt(i, j) = N01(rng);
  for (int i = 0; i < mB; ++i) d[i] = 3.0 * N01(rng);
  for (int j = 0; j < m; ++j) {
    lo[j] = -U(rng);
    hi[j] = U(rng);
    tol[j] = 1e-9;
  }
  Eigen::MatrixXd H = B.transpose() * B;
  H.diagonal().array() += 1e-8 * H.diagonal().maxCoeff();
  const Eigen::VectorXd g = -(B.transpose() * d);
  mocca::qp::detail::DualQp solver(n, m);
  int iterations = 0, active = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.solve(n, m, H.data(), n, g.data(), Nt.data(), n, c.data(),
                                          lo.data(), hi.data(), tol.data(), 1000));
    iterations = solver.iterations();
    active = solver.numActive();
  }
  state.counters["iterations"] = iterations;
  state.counters["active"] = active;
}
BENCHMARK(BM_DualQpMomentumLevelShape)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
