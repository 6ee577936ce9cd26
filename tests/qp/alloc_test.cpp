// No heap allocation in a warm or cold HqpSolver::solve() or in QpSolver::solve(): operator new
// and malloc/calloc/realloc are counted (support/alloc_counter.hpp), armed only around the
// solve calls.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "mocca/qp/hqp_solver.hpp"
#include "mocca/qp/qp_solver.hpp"
#include "mocca/testing/random_problems.hpp"
#include "random_qp.hpp"
#include "support/alloc_counter.hpp"

namespace mocca::qp::test {
namespace {

using Armed = mocca::test::AllocationCounter;

TEST(Allocation, CounterSeesAllocations) {
  // The hooks work: a vector (operator new) and an Eigen temporary (std::malloc: a product
  // wrapped in a negation is evaluated into one, noalias() or not) are counted.
  long seen;
  {
    Armed a;
    std::vector<double>* v = new std::vector<double>(100);
    delete v;
    seen = a.count();
  }
  EXPECT_GE(seen, 2);
  Eigen::MatrixXd M = Eigen::MatrixXd::Random(20, 20);
  Eigen::VectorXd x = Eigen::VectorXd::Random(20), y(20);
  {
    Armed a;
    y.noalias() = -(M * x);
    seen = a.count();
  }
  EXPECT_GE(seen, 1);
}

TEST(Allocation, WarmHqpSolveDoesNotAllocate) {
  // The saturated regime starts at x = 0; the balancing one at the crash start, cold and warm.
  for (auto regime :
       {TalosLikeGenerator::Regime::kSaturated, TalosLikeGenerator::Regime::kBalancing}) {
    const bool balancing = regime == TalosLikeGenerator::Regime::kBalancing;
    int L, E, I;
    TalosLikeGenerator::shape(L, E, I);
    HqpSolver solver(TalosLikeGenerator::kN, L, E, I);
    TalosLikeGenerator gen(3, regime);
    HqpProblem p;
    gen.sample(p);
    solver.solve(p);
    long total = 0;
    int optimal = 0, crashed = 0;
    for (int t = 0; t < 50; ++t) {
      gen.drift(p);  // outside the armed region: the caller's own work
      Armed a;
      const HqpResult& r = solver.solve(p);
      total += a.count();
      optimal += r.status == SolveStatus::kOptimal;
      crashed += r.start == StartPoint::kCrashReused;
    }
    EXPECT_EQ(total, 0) << balancing;
    EXPECT_EQ(optimal, 50) << balancing;
    EXPECT_EQ(crashed, balancing ? 50 : 0);
    // A cold solve (reset active sets) and a rejected input do not allocate either.
    solver.resetWarmStart();
    {
      Armed a;
      EXPECT_EQ(solver.solve(p).start, balancing ? StartPoint::kCrash : StartPoint::kZero);
      EXPECT_EQ(a.count(), 0) << balancing;
    }
    p.levels[1].l[0] = NAN;
    {
      Armed a;
      EXPECT_EQ(solver.solve(p).status, SolveStatus::kBadInput);
      EXPECT_EQ(a.count(), 0) << balancing;
    }
  }
}

TEST(Allocation, WarmQpSolveDoesNotAllocate) {
  std::mt19937_64 rng(5);
  RandomQpSpec spec{30, 5, 40, 20, true, true};
  QpProblem p = randomQp(rng, spec);
  QpSolver solver(30, 5, 40);
  solver.solve(p);
  long total = 0;
  for (int t = 0; t < 20; ++t) {
    p.g[t % 30] += 0.01;
    Armed a;
    solver.solve(p);
    total += a.count();
  }
  EXPECT_EQ(total, 0);
}

}  // namespace
}  // namespace mocca::qp::test
