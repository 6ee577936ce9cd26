// No heap allocation in a warm HqpSolver::solve() or QpSolver::solve(): the global operator
// new/delete are replaced by counting versions, armed only around the solve calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "mocca/qp/hqp_solver.hpp"
#include "mocca/qp/qp_solver.hpp"
#include "mocca/qp/random_problems.hpp"
#include "random_qp.hpp"

namespace {
std::atomic<bool> gArmed{false};
std::atomic<long> gAllocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (gArmed.load(std::memory_order_relaxed)) gAllocations.fetch_add(1);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (gArmed.load(std::memory_order_relaxed)) gAllocations.fetch_add(1);
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept {
  return operator new(size, t);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace mocca::qp::test {
namespace {

struct Armed {
  Armed() {
    gAllocations = 0;
    gArmed = true;
  }
  ~Armed() { gArmed = false; }
};

TEST(Allocation, CounterSeesAllocations) {
  // The hook works: a vector allocation while armed is counted.
  long seen;
  {
    Armed a;
    std::vector<double>* v = new std::vector<double>(100);
    delete v;
    seen = gAllocations;
  }
  EXPECT_GE(seen, 2);
}

TEST(Allocation, WarmHqpSolveDoesNotAllocate) {
  int L, E, I;
  TalosLikeGenerator::shape(L, E, I);
  HqpSolver solver(TalosLikeGenerator::kN, L, E, I);
  TalosLikeGenerator gen(3);
  HqpProblem p;
  gen.sample(p);
  solver.solve(p);
  long total = 0;
  int optimal = 0;
  for (int t = 0; t < 50; ++t) {
    gen.drift(p);  // outside the armed region: the caller's own work
    Armed a;
    const HqpResult& r = solver.solve(p);
    total += gAllocations;
    optimal += r.status == SolveStatus::kOptimal;
  }
  EXPECT_EQ(total, 0);
  EXPECT_EQ(optimal, 50);
  // A cold solve (reset active sets) and a rejected input do not allocate either.
  solver.resetWarmStart();
  {
    Armed a;
    solver.solve(p);
    EXPECT_EQ(gAllocations.load(), 0);
  }
  p.levels[1].l[0] = NAN;
  {
    Armed a;
    EXPECT_EQ(solver.solve(p).status, SolveStatus::kBadInput);
    EXPECT_EQ(gAllocations.load(), 0);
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
    total += gAllocations;
  }
  EXPECT_EQ(total, 0);
}

}  // namespace
}  // namespace mocca::qp::test
