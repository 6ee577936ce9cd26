// Hierarchical solver: warm starts (a guessed active set, the previous optimum) reach the cold
// solves' optimum, on random and degenerate hierarchies and on the corner cases that broke them.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>

#include "hqp_test_util.hpp"

namespace mocca::qp::test {
namespace {

TEST(HqpSolver, WarmSequenceMatchesColdSolves) {
  for (Regime regime : kRegimes) {
    SCOPED_TRACE(regimeName(regime));
    TalosLikeGenerator gen(11, regime);
    HqpProblem p;
    gen.sample(p);
    HqpSolver warm = makeSolver(p);
    HqpOptions coldOpt;
    coldOpt.warmStart = false;
    HqpSolver cold = makeSolver(p, coldOpt);
    int warmIt = 0, coldIt = 0;
    for (int t = 0; t < 100; ++t) {
      gen.drift(p);
      const HqpResult& rw = warm.solve(p);
      const HqpResult& rc = cold.solve(p);
      ASSERT_EQ(rw.status, SolveStatus::kOptimal);
      ASSERT_EQ(rc.status, SolveStatus::kOptimal);
      for (int k = 0; k < 5; ++k) {
        const double fw = levelObjective(p.levels[k], rw.x), fc = levelObjective(p.levels[k], rc.x);
        // Same exact lexicographic optimum reached from different active sets: rounding only.
        EXPECT_LE(std::abs(fw - fc), 1e-9 * std::max(1.0, fc)) << "tick " << t << " level " << k;
      }
      warmIt += rw.iterations;
      coldIt += rc.iterations;
    }
    // Warm starts must pay off on slow drift. In the balancing regime the crash start already
    // takes a cold solve through one iteration a level (400 over the 100 ticks: without it, the
    // contacts level walked from the Newton–Euler level's free-fall point, 7,984), which no warm
    // start can beat: there, it must not cost more.
    if (regime == Regime::kSaturated) {
      EXPECT_LT(warmIt * 3, coldIt);
    } else {
      EXPECT_LE(warmIt, coldIt);
    }
  }
}

// A warm level whose remembered rows are not all met yet first steps towards them; that step may
// be blocked (by a row already at its bound, or near its end). The guess must not be thrown away
// then: on slow drift every level of every tick needs only a few iterations. Dropping the guess
// at each block took ticks of seed 1 up to 98 iterations at the momentum level; dropping it when
// the first step was blocked early (α < ½) still took 53–98 on every seed here; adding the first
// row crossed (rather than the row the step's end violates most) took 38–58 on seeds 3, 6, 9, 10.
TEST(HqpSolver, WarmGuessSurvivesABlockedFirstStep) {
  // Ten seeds: session 4's solver passed seeds 1–3 only.
  for (int seed = 1; seed <= 10; ++seed) {
    TalosLikeGenerator gen(seed, TalosLikeGenerator::Regime::kSaturated);
    HqpProblem p;
    gen.sample(p);
    HqpSolver s = makeSolver(p);
    s.solve(p);
    int worst = 0, worstTick = -1, worstLevel = -1;
    for (int t = 0; t < 2000; ++t) {
      gen.drift(p);
      const HqpResult& r = s.solve(p);
      ASSERT_EQ(r.status, SolveStatus::kOptimal) << "seed " << seed << " tick " << t;
      for (int k = 0; k < 5; ++k) {
        if (r.levels[k].iterations > worst) {
          worst = r.levels[k].iterations;
          worstTick = t;
          worstLevel = k;
        }
      }
    }
    EXPECT_LE(worst, 30) << "seed " << seed << " tick " << worstTick << " level " << worstLevel;
  }
}

// A warm guess that a higher level's row now contradicts: level 1 holds x₁ ≤ 1, x₂ ≤ 1 and
// x₁ + x₂ ≤ c; level 2 pulls x towards (3, 3). With c = 2.5 its optimum is (1, 1) on the first
// two rows; with c = 1.5 next tick, the step towards the remembered (1, 1) is blocked by the
// third row, which depends on the two remembered ones. Passing that row over (as a dependent row
// may be when the step stays in the working set's nullspace) let the step reach (1, 1),
// 0.5 beyond it; the optimum is (0.75, 0.75).
TEST(HqpSolver, WarmGuessContradictedByADependentRowIsDropped) {
  Eigen::MatrixXd C(3, 2);
  C << 1, 0, 0, 1, 1, 1;
  HqpProblem p;
  p.n = 2;
  p.levels.push_back(
      level(none(2), Eigen::VectorXd(0), C, vec({-kInf, -kInf, -kInf}), vec({1.0, 1.0, 2.5})));
  p.levels.push_back(level(Eigen::Matrix2d::Identity(), vec({3.0, 3.0}), none(2),
                           Eigen::VectorXd(0), Eigen::VectorXd(0)));
  HqpSolver warm = makeSolver(p);
  ASSERT_EQ(warm.solve(p).status, SolveStatus::kOptimal);
  EXPECT_NEAR((warm.result().x - vec({1.0, 1.0})).norm(), 0.0, 1e-12);
  p.levels[0].u[2] = 1.5;
  const HqpResult& r = warm.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_LE(r.levels[0].slackNorm, 1e-12);
  EXPECT_NEAR((r.x - vec({0.75, 0.75})).norm(), 0.0, 1e-12) << r.x.transpose();
}

// A consistent level that reached a higher level's row by chance does not keep it in its guess
// for ever. Level 1 holds x₁ ≤ 1; level 2 asks x₁ + x₂ = b. With b = 2.5 the least-norm step
// crosses x₁ = 1, so the row blocks and joins level 2's working set; with b = 1.5 from
// then on the least-norm optimum (0.75, 0.75) is inside, but a guess that keeps the row steps to
// it first and stays at (1, 0.5), weakly active, tick after tick. Remembered for the rows that
// blocked (100 solves), it is left out afterwards; the solution is the same either way.
TEST(HqpSolver, ConsistentLevelForgetsAWeaklyActiveRowItNoLongerMeets) {
  Eigen::MatrixXd C(1, 3);
  C << 1, 0, 0;
  Eigen::MatrixXd A(1, 3);
  A << 1, 1, 0;
  HqpProblem p;
  p.n = 3;
  p.levels.push_back(level(none(3), Eigen::VectorXd(0), C, vec({-kInf}), vec({1.0})));
  p.levels.push_back(level(A, vec({2.5}), none(3), Eigen::VectorXd(0), Eigen::VectorXd(0)));
  HqpSolver warm = makeSolver(p);
  ASSERT_EQ(warm.solve(p).status, SolveStatus::kOptimal);
  EXPECT_EQ(warm.result().levels[1].activeConstraints, 1);
  p.levels[1].b[0] = 1.5;
  HqpSolver cold = makeSolver(p);
  const Eigen::VectorXd expected = cold.solve(p).x;
  EXPECT_NEAR((expected - vec({0.75, 0.75, 0.0})).norm(), 0.0, 1e-12);
  std::vector<int> active;
  for (int t = 0; t < 150; ++t) {
    const HqpResult& r = warm.solve(p);
    ASSERT_EQ(r.status, SolveStatus::kOptimal);
    EXPECT_NEAR((r.x - expected).norm(), 0.0, 1e-12) << "tick " << t;
    active.push_back(r.levels[1].activeConstraints);
  }
  EXPECT_EQ(active.front(), 1);  // the row that blocked is kept for a while
  EXPECT_EQ(active.back(), 0);   // then forgotten
}

// HqpOptions::warmStartFromSolution: the cascade starts at the previous x with its active set.
// Level 1 asks x₁ − x₂ = 2 with x₂ ≥ −0.5; level 2 asks x₂ = 1. From x = 0 the least-norm step
// of level 1 reaches (1, −1) across x₂ = −0.5, so the row blocks and level 1 ends at (1.5, −0.5)
// with it held, weakly active; level 2 then moves to (3, 1), where no row is active. A level's
// own guess keeps that row at level 1 call after call; from the solution, level 1 starts at
// (3, 1), where its rows hold, and steps nowhere. Same x either way; after resetWarmStart() the
// next solve starts from x = 0 again.
TEST(HqpSolver, WarmStartFromSolutionStartsAtThePreviousOptimum) {
  Eigen::MatrixXd A1(1, 2), C1(1, 2), A2(1, 2);
  A1 << 1, -1;
  C1 << 0, 1;
  A2 << 0, 1;
  HqpProblem p;
  p.n = 2;
  p.levels.push_back(level(A1, vec({2.0}), C1, vec({-0.5}), vec({kInf})));
  p.levels.push_back(level(A2, vec({1.0}), none(2), Eigen::VectorXd(0), Eigen::VectorXd(0)));
  HqpOptions fromSolution;
  fromSolution.warmStartFromSolution = true;
  HqpSolver levelGuess = makeSolver(p), solution = makeSolver(p, fromSolution);
  for (int t = 0; t < 3; ++t) {
    const HqpResult& g = levelGuess.solve(p);
    const HqpResult& s = solution.solve(p);
    ASSERT_EQ(g.status, SolveStatus::kOptimal);
    ASSERT_EQ(s.status, SolveStatus::kOptimal);
    EXPECT_NEAR((g.x - vec({3.0, 1.0})).norm(), 0.0, 1e-12) << "call " << t;
    EXPECT_NEAR((s.x - vec({3.0, 1.0})).norm(), 0.0, 1e-12) << "call " << t;
    EXPECT_EQ(g.levels[0].activeConstraints, 1) << "call " << t;
    EXPECT_EQ(s.levels[0].activeConstraints, t == 0 ? 1 : 0) << "call " << t;
  }
  solution.resetWarmStart();
  EXPECT_EQ(solution.solve(p).levels[0].activeConstraints, 1);
  EXPECT_EQ(solution.solve(p).levels[0].activeConstraints, 0);
  // A problem of another shape (a third level) starts from x = 0 too.
  p.levels.push_back(
      level(none(2), Eigen::VectorXd(0), none(2), Eigen::VectorXd(0), Eigen::VectorXd(0)));
  HqpSolver grown = makeSolver(p, fromSolution);
  grown.solve(p);
  EXPECT_EQ(grown.solve(p).levels[0].activeConstraints, 0);
  p.levels.pop_back();
  const HqpResult& r = grown.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_EQ(r.levels[0].activeConstraints, 1);
  EXPECT_NEAR((r.x - vec({3.0, 1.0})).norm(), 0.0, 1e-12);
}

// Started from the solution, a level of independent rows whose guess holds a row at its bound
// steps to meet both: level 1 asks x₁ + x₂ = b with x₁ ≤ 1, level 2 pulls x₁ to 5. With b = 2
// the solution is (1, 1), x₁ ≤ 1 active; with b = 3 level 1's least-norm step from (1, 1) alone
// would reach (1.5, 1.5), across the row its guess holds; meeting the row too gives (1, 2),
// where level 1's objective is zero (a step that left the row out would relax x₁ ≤ 1 by 0.5 for
// level 2, which would then end at (1.5, 1.5)).
TEST(HqpSolver, WarmStartFromSolutionMeetsItsGuessRowsOnTheDirectStep) {
  Eigen::MatrixXd A1(1, 2), C1(1, 2), A2(1, 2);
  A1 << 1, 1;
  C1 << 1, 0;
  A2 << 1, 0;
  HqpProblem p;
  p.n = 2;
  p.levels.push_back(level(A1, vec({2.0}), C1, vec({-kInf}), vec({1.0})));
  p.levels.push_back(level(A2, vec({5.0}), none(2), Eigen::VectorXd(0), Eigen::VectorXd(0)));
  HqpOptions fromSolution;
  fromSolution.warmStartFromSolution = true;
  HqpSolver s = makeSolver(p, fromSolution);
  const HqpResult& r0 = s.solve(p);
  ASSERT_EQ(r0.status, SolveStatus::kOptimal);
  EXPECT_NEAR((r0.x - vec({1.0, 1.0})).norm(), 0.0, 1e-14);
  EXPECT_EQ(r0.active[0], 1);
  p.levels[0].b[0] = 3.0;
  for (int t = 0; t < 2; ++t) {
    const HqpResult& r = s.solve(p);
    ASSERT_EQ(r.status, SolveStatus::kOptimal);
    EXPECT_NEAR((r.x - vec({1.0, 2.0})).norm(), 0.0, 1e-14)
        << "call " << t << ": " << r.x.transpose();
    EXPECT_LE(r.levels[0].slackNorm, 1e-14);
    EXPECT_LE(r.levels[0].residualNorm, 1e-14);
    EXPECT_EQ(r.levels[0].iterations, 1);
    EXPECT_EQ(r.levels[0].activeConstraints, 1);
  }
}

// A consistent level steps onto its guess directly, even from a start its own rows do not meet.
// x = (u, v, w, y). Level 1: u + v = b₁. Level 2: w = 1, u − y ≥ 1.5, u − y + 3w ≥ 4.5 (with
// w = 1 the same row: the two depend on each other there), v ≤ c. With b₁ = 1.6 the start
// (0.8, 0.8, 0, 0) meets v ≤ 0.9 and level 2 ends with the pair at its bounds (its objective
// zero). With b₁ = 2 the start (1, 1, 0, 0) violates v ≤ 0.9; the direct step from the guess (the
// pair at its bounds; the second left to the first, and met) is the least-norm change meeting
// w = 1 and u − y = 1.5 along the freedom level 1 left,
// (1, −1, 0, 0)/√2 and e_w, e_y: (7/6, 5/6, 1, −1/3), where v ≤ 0.9 holds strictly, so it is
// level 2's optimum. (The active-set iterations, which put the violated row into the objective,
// end at (1.1, 0.9, 1, −0.4), also optimal; minimalNorm is off to see which point was taken.)
// With c = 0.8 that step ends outside v ≤ 0.8: the iterations take over and reach
// (1.2, 0.8, 1, −0.3). With the second row's bound at 4.6 instead, the step meeting the first
// leaves the second 0.1 short: the iterations take over too, and meet both.
TEST(HqpSolver, AConsistentLevelStepsOntoItsGuessFromAStartItsRowsDoNotMeet) {
  Eigen::MatrixXd A1(1, 4), A2(1, 4), C2(3, 4);
  A1 << 1, 1, 0, 0;
  A2 << 0, 0, 1, 0;
  C2 << 1, 0, 0, -1,  //
      1, 0, 3, -1,    //
      0, 1, 0, 0;
  HqpProblem p;
  p.n = 4;
  p.levels.push_back(level(A1, vec({1.6}), none(4), Eigen::VectorXd(0), Eigen::VectorXd(0)));
  p.levels.push_back(level(A2, vec({1.0}), C2, vec({1.5, 4.5, -kInf}), vec({kInf, kInf, 0.9})));
  const HqpProblem first = p;
  HqpOptions options;
  options.minimalNorm = false;
  // Without the least-norm stage x is not unique: the points below are those reached from x = 0
  // (the crash start would begin at the equality rows' least-squares point instead).
  options.crashStart = false;
  HqpSolver s = makeSolver(p, options), s2 = makeSolver(p, options);
  const HqpResult& r0 = s.solve(p);
  ASSERT_EQ(r0.status, SolveStatus::kOptimal);
  EXPECT_EQ(r0.active[0], -1);
  EXPECT_EQ(r0.active[1], -1);
  EXPECT_EQ(r0.active[2], 0);
  EXPECT_LE(r0.levels[1].slackNorm, 1e-14);
  p.levels[0].b[0] = 2.0;
  for (int t = 0; t < 2; ++t) {
    const HqpResult& r = s.solve(p);
    ASSERT_EQ(r.status, SolveStatus::kOptimal);
    EXPECT_NEAR((r.x - vec({7.0 / 6, 5.0 / 6, 1.0, -1.0 / 3})).norm(), 0.0, 1e-14)
        << "call " << t << ": " << r.x.transpose();
    EXPECT_LE(r.levels[1].slackNorm, 1e-14);
    EXPECT_LE(r.levels[1].residualNorm, 1e-14);
    EXPECT_EQ(r.levels[1].iterations, 1);
    EXPECT_EQ(r.levels[1].activeConstraints, 2);
  }
  p.levels[1].u[2] = 0.8;
  const HqpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR((r.x - vec({1.2, 0.8, 1.0, -0.3})).norm(), 0.0, 1e-14) << r.x.transpose();
  EXPECT_LE(r.levels[1].slackNorm, 1e-14);
  ASSERT_EQ(s2.solve(first).status, SolveStatus::kOptimal);
  p = first;
  p.levels[0].b[0] = 2.0;
  p.levels[1].l[1] = 4.6;
  const HqpResult& r2 = s2.solve(p);
  ASSERT_EQ(r2.status, SolveStatus::kOptimal);
  EXPECT_LE(r2.levels[1].slackNorm, 1e-14) << r2.x.transpose();
  EXPECT_LE(r2.levels[1].residualNorm, 1e-14);
  EXPECT_NEAR(r2.x[0] - r2.x[3], 1.6, 1e-14);
}

// Warm starts from the solution reach the cold solves' lexicographic optimum on TALOS-like drift
// (six seeds, 300 ticks each, every level's objective), pay off as the level guesses do, and
// take no level of any tick after the first through more than a few iterations.
TEST(HqpSolver, WarmStartFromSolutionMatchesColdSolves) {
  for (int run = 0; run < 9; ++run) {
    // Seeds 1–6 of the saturated regime, 1–3 of the balancing one (the controller's kind).
    const int seed = run < 6 ? run + 1 : run - 5;
    const Regime regime = run < 6 ? Regime::kSaturated : Regime::kBalancing;
    SCOPED_TRACE(regimeName(regime));
    TalosLikeGenerator gen(seed, regime);
    HqpProblem p;
    gen.sample(p);
    HqpOptions fromSolution;
    fromSolution.warmStartFromSolution = true;
    HqpSolver warm = makeSolver(p, fromSolution);
    HqpOptions coldOpt;
    coldOpt.warmStart = false;
    HqpSolver cold = makeSolver(p, coldOpt);
    long warmIt = 0, coldIt = 0;
    int worst = 0;
    for (int t = 0; t < 300; ++t) {
      gen.drift(p);
      const HqpResult& rw = warm.solve(p);
      const HqpResult& rc = cold.solve(p);
      ASSERT_EQ(rw.status, SolveStatus::kOptimal) << "seed " << seed << " tick " << t;
      ASSERT_EQ(rc.status, SolveStatus::kOptimal) << "seed " << seed << " tick " << t;
      for (int k = 0; k < 5; ++k) {
        const double fw = levelObjective(p.levels[k], rw.x), fc = levelObjective(p.levels[k], rc.x);
        ASSERT_LE(std::abs(fw - fc), 1e-9 * std::max(1.0, fc))
            << "seed " << seed << " tick " << t << " level " << k;
      }
      warmIt += rw.iterations;
      coldIt += rc.iterations;
      for (int k = 0; k < 5 && t > 0; ++k) worst = std::max(worst, rw.levels[k].iterations);
    }
    // Balancing: cold solves from the crash start take 1.1–3 iterations a level, warm ones 1.
    if (regime == Regime::kSaturated) {
      EXPECT_LT(warmIt * 3, coldIt) << "seed " << seed;
    } else {
      EXPECT_LE(warmIt, coldIt) << "seed " << seed;
    }
    EXPECT_LE(worst, 30) << "seed " << seed;  // after the first (cold) solve; 4–6 here
  }
}

// Warm = cold on hierarchies whose first level has rows that are sums and differences of its other
// rows (as torque, friction and CoP rows of a controller depend on each other), with bounds and
// targets drifting: 40 random problems × 400 ticks, every level's objective. Session 3's solver
// differed at 2,037 of these ticks (a dependent row passed over while pending warm rows moved it).
TEST(HqpSolver, WarmEqualsColdWithDependentRows) {
  constexpr int n = 4, m1 = 7;
  int differing = 0;
  for (int seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    Eigen::MatrixXd C(m1, n);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < n; ++j) C(i, j) = gauss(rng);
    C.row(4) = C.row(0) + C.row(1);
    C.row(5) = C.row(1) - C.row(2);
    C.row(6) = C.row(0) + C.row(2) + C.row(3);
    Eigen::VectorXd lo(m1), hi(m1);
    for (int i = 0; i < m1; ++i) {
      lo[i] = -uniform(rng, 0.2, 1.0);
      hi[i] = uniform(rng, 0.2, 1.0);
    }
    const Eigen::Vector3d target(3 * gauss(rng), 3 * gauss(rng), 3 * gauss(rng));
    HqpProblem p;
    p.n = n;
    p.levels.push_back(level(none(n), Eigen::VectorXd(0), C, lo, hi));
    p.levels.push_back(level(Eigen::MatrixXd::Identity(3, n), target, none(n), Eigen::VectorXd(0),
                             Eigen::VectorXd(0)));
    p.levels.push_back(level(Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n), none(n),
                             Eigen::VectorXd(0), Eigen::VectorXd(0)));
    HqpSolver warm = makeSolver(p);
    HqpOptions coldOptions;
    coldOptions.warmStart = false;
    HqpSolver cold = makeSolver(p, coldOptions);
    for (int t = 0; t < 400; ++t) {
      for (int i = 0; i < m1; ++i) {
        p.levels[0].u[i] = hi[i] * (1.0 + 0.5 * std::sin(0.05 * t + i));
        p.levels[0].l[i] = lo[i] * (1.0 + 0.5 * std::cos(0.04 * t + i));
      }
      for (int i = 0; i < 3; ++i) p.levels[1].b[i] = target[i] * std::cos(0.03 * t + 2 * i);
      const Eigen::VectorXd xw = warm.solve(p).x;
      const HqpResult& rc = cold.solve(p);
      ASSERT_EQ(rc.status, SolveStatus::kOptimal);
      for (int k = 0; k < 3; ++k) {
        const double fw = levelObjective(p.levels[k], xw), fc = levelObjective(p.levels[k], rc.x);
        if (std::abs(fw - fc) > 1e-9 * std::max(1.0, fc)) {
          ++differing;
          ADD_FAILURE() << "seed " << seed << " tick " << t << " level " << k << ": warm " << fw
                        << ", cold " << fc;
          break;
        }
      }
      if (differing > 5) return;
    }
  }
}

// Random hierarchies full of degeneracy: inequality rows that are sums or differences of others,
// duplicates with other bounds, rows opposite to others with disjoint ranges (unsatisfiable, least
// violation), repeated equality rows (qp::degenerateHierarchy); 2–4 levels on 3–8 variables, bounds
// and targets drifting. Warm and cold solves must agree at every tick and match the Ipopt cascade.
// Before this test a soft row that the working set's nullspace annihilated kept its rounding
// remainder in the least squares (steps of 1e16, cold answers 1e9 off, iteration limits), and rows
// found dependent were skipped by the ratio test even when the step moved pending warm rows: 4,909
// of 90,000 ticks of this generator differed from the reference, 1,151 hit the iteration limit;
// without factorisation updates, warm solves cycled on dependent rows that blocked the pending
// rows' motion (3,512 of 90,000 at the iteration limit).
TEST(HqpSolver, DegenerateHierarchiesWarmAndColdAgainstIpopt) {
  std::mt19937_64 rng(2026);
  int oracleFailures = 0, compared = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 3 + trial % 6, L = 2 + trial % 3;
    HqpProblem p = degenerateHierarchy(rng, n, L);
    const HqpProblem p0 = p;
    HqpOptions options;  // the non-default settings too
    options.holdSoftRows = trial % 5 != 0;
    options.factorizationUpdates = trial % 7 != 0;
    options.minimalNorm = trial % 3 != 0;
    options.warmStartFromSolution = trial % 2 != 0;
    options.dualStart = trial % 4 != 1;
    HqpSolver warm = makeSolver(p, options);
    HqpOptions coldOptions = options;
    coldOptions.warmStart = false;
    HqpSolver cold = makeSolver(p, coldOptions);
    const double speed = uniform(rng, 0.02, 0.12);
    for (int t = 0; t < 60; ++t) {
      for (int k = 0; k < L; ++k) {
        HqpLevel& lv = p.levels[k];
        for (int i = 0; i < lv.C.rows(); ++i) {
          const double s = 0.5 * std::sin(speed * t + i + k);
          lv.u[i] = p0.levels[k].u[i] + s;
          lv.l[i] = std::min(p0.levels[k].l[i] + s, lv.u[i]);
        }
        for (int i = 0; i < lv.A.rows(); ++i)
          lv.b[i] = p0.levels[k].b[i] * std::cos(speed * t + 3 * i);
      }
      const HqpResult& rw = warm.solve(p);
      ASSERT_EQ(rw.status, SolveStatus::kOptimal) << "trial " << trial << " tick " << t;
      const Eigen::VectorXd xw = rw.x;
      const HqpResult& rc = cold.solve(p);
      ASSERT_EQ(rc.status, SolveStatus::kOptimal) << "trial " << trial << " tick " << t;
      for (int k = 0; k < L; ++k) {
        const double fw = levelObjective(p.levels[k], xw), fc = levelObjective(p.levels[k], rc.x);
        ASSERT_LE(std::abs(fw - fc), kLexTol * std::max(1.0, fc))
            << "trial " << trial << " tick " << t << " level " << k;
      }
      if (t != 37 || trial % 3 != 0) continue;  // Ipopt on every third problem, mid-drift
      const CascadeOracle o = ipoptCascade(p);
      if (!o.ok) {
        ++oracleFailures;
        continue;
      }
      ++compared;
      EXPECT_LE(lexicographicError(p, rc.x, o.objectives), kLexTol)
          << "trial " << trial << " tick " << t;
    }
  }
  EXPECT_GE(compared, 30);
  EXPECT_LE(oracleFailures, 4);
}

// A solve that did not end optimal is not started from: after a TALOS-sized solve cut short by
// the iteration limit, a solver warm-started from the solution solves the next call exactly as one
// without that option (from x = 0 with the levels' own guesses, which both kept from the cut
// solve): same x, bit for bit, same iterations. Started from the cut solve's x and active set it
// would take another path (mutation: iterations and x differ).
TEST(HqpSolver, WarmStartFromSolutionDoesNotStartFromAFailedSolve) {
  TalosLikeGenerator gen(9, TalosLikeGenerator::Regime::kSaturated);
  HqpProblem p;
  gen.sample(p);
  HqpOptions cut, fromSolution;
  cut.maxIterations = 2;
  cut.warmStartFromSolution = true;
  fromSolution.warmStartFromSolution = true;
  HqpOptions cutLevels = cut, levels = fromSolution;
  cutLevels.warmStartFromSolution = levels.warmStartFromSolution = false;
  HqpSolver a = makeSolver(p, cut), b = makeSolver(p, cutLevels);
  ASSERT_EQ(a.solve(p).status, SolveStatus::kMaxIterations);
  ASSERT_EQ(b.solve(p).status, SolveStatus::kMaxIterations);
  EXPECT_EQ(a.result().x, b.result().x);
  a.setOptions(fromSolution);
  b.setOptions(levels);
  gen.drift(p);
  const HqpResult& ra = a.solve(p);
  const HqpResult& rb = b.solve(p);
  ASSERT_EQ(ra.status, SolveStatus::kOptimal);
  ASSERT_EQ(rb.status, SolveStatus::kOptimal);
  EXPECT_EQ(ra.x, rb.x);
  EXPECT_EQ(ra.iterations, rb.iterations);
}

}  // namespace
}  // namespace mocca::qp::test
