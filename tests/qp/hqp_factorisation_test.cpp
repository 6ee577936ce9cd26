// Hierarchical solver: Givens updates of the working set's factors against refactorisation, and
// the dual and crash starts against the primal start's optimum.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>

#include "hqp_test_util.hpp"

namespace mocca::qp::test {
namespace {

// dozens of row additions and removals.
TEST(HqpSolver, FactorizationUpdatesMatchRefactorisation) {
  // Without the dual start: its guess leaves cold levels a few iterations, not the dozens the
  // updates are to be checked on.
  HqpOptions upOptions, noUpd;
  upOptions.dualStart = noUpd.dualStart = false;
  noUpd.factorizationUpdates = false;
  std::mt19937_64 rng(2027);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 7;
    const HqpProblem p = randomHierarchy(rng, n, 1 + trial % 4, trial % 3 == 0, trial % 2 == 0);
    HqpSolver upd = makeSolver(p, upOptions), ref = makeSolver(p, noUpd);
    const HqpResult& ru = upd.solve(p);
    const HqpResult& rf = ref.solve(p);
    expectSameOptimum(p, ru, rf, "random trial " + std::to_string(trial));
  }
  TalosLikeGenerator gen(5, TalosLikeGenerator::Regime::kSaturated);
  HqpProblem p;
  gen.sample(p);
  HqpSolver upd = makeSolver(p, upOptions), ref = makeSolver(p, noUpd);
  int updatedIterations = 0;
  for (int t = 0; t < 40; ++t) {
    if (t % 10 == 0) {
      gen.sample(p);  // cold: many additions and removals per level
      upd.resetWarmStart();
      ref.resetWarmStart();
    } else {
      gen.drift(p, 1e-2);
    }
    const HqpResult& ru = upd.solve(p);
    const HqpResult& rf = ref.solve(p);
    ASSERT_EQ(ru.status, SolveStatus::kOptimal);
    expectSameOptimum(p, ru, rf, "talos tick " + std::to_string(t));
    updatedIterations += ru.iterations;
  }
  EXPECT_GT(updatedIterations, 200);  // the update path was exercised
}

// The dual start (HqpOptions::dualStart): a cold level whose objective is its equality tasks
// starts from the active set of its ε-regularised QP (Goldfarb–Idnani). The optimum is the one
// the primal start reaches (per-level objectives, and x, unique after the least-norm stage), on
// random hierarchies and cold TALOS-sized problems; there the momentum level's guess is its
// optimal active set, which the primal iterations confirm in one or two iterations (with every
// other row of the dual solve's left out of the guess they needed 51 and 100 on seeds 1 and 2).
TEST(HqpSolver, DualStartReachesThePrimalStartsOptimumFromTheRightActiveSet) {
  HqpOptions primal, always;
  primal.dualStart = false;
  always.dualStartRows = 0;  // these small levels meet fewer rows than the default's 8
  std::mt19937_64 rng(2028);
  int dualStarts = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 7;
    HqpProblem p = randomHierarchy(rng, n, 2 + trial % 3, trial % 3 == 0, trial % 2 == 0);
    for (size_t k = 1; k < p.levels.size(); ++k) {  // levels of equality tasks alone
      if ((trial + k) % 3 == 0) continue;
      HqpLevel& lv = p.levels[k];
      lv.C.resize(0, n);
      lv.l.resize(0);
      lv.u.resize(0);
      lv.wC.resize(0);
    }
    HqpSolver dual = makeSolver(p, always), ref = makeSolver(p, primal);
    const HqpResult& rd = dual.solve(p);
    for (int k = 0; k < rd.numLevels; ++k) dualStarts += rd.levels[k].dualIterations > 0;
    expectSameOptimum(p, rd, ref.solve(p), "random trial " + std::to_string(trial));
  }
  EXPECT_GT(dualStarts, 50);
  for (int seed = 1; seed <= 20; ++seed) {
    TalosLikeGenerator gen(seed, TalosLikeGenerator::Regime::kSaturated);
    HqpProblem p;
    gen.sample(p);
    HqpSolver dual = makeSolver(p), ref = makeSolver(p, primal);
    const HqpResult& rd = dual.solve(p);
    const LevelReport& momentum = rd.levels[2];
    EXPECT_GT(momentum.dualIterations, 20) << "seed " << seed;
    EXPECT_LE(momentum.iterations - momentum.dualIterations, 2) << "seed " << seed;
    expectSameOptimum(p, rd, ref.solve(p), "talos seed " + std::to_string(seed));
  }
}

// The crash start (HqpOptions::crashStart) reaches the optimum the start at x = 0 reaches, on
// random hierarchies (some of which it takes) and on cold TALOS-sized ones. In the balancing
// regime it is taken, and the contacts level, which from x = 0 starts at the robot in free fall,
// needs a few iterations instead of dozens; in the saturated regime x = 0 meets the rows better
// and it is not taken.
TEST(HqpSolver, CrashStartReachesTheSameOptimumWithFewerIterations) {
  HqpOptions fromZero;
  fromZero.crashStart = false;
  std::mt19937_64 rng(2029);
  int crashes = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 7;
    const HqpProblem p = randomHierarchy(rng, n, 2 + trial % 3, trial % 3 == 0, trial % 2 == 0);
    HqpSolver crash = makeSolver(p), zero = makeSolver(p, fromZero);
    const HqpResult& rc = crash.solve(p);
    crashes += rc.start == StartPoint::kCrash;
    expectSameOptimum(p, rc, zero.solve(p), "random trial " + std::to_string(trial));
  }
  EXPECT_GT(crashes, 20);
  for (Regime regime : kRegimes) {
    SCOPED_TRACE(regimeName(regime));
    long contactsCrash = 0, contactsZero = 0;
    for (int seed = 1; seed <= 10; ++seed) {
      TalosLikeGenerator gen(seed, regime);
      HqpProblem p;
      gen.sample(p);
      HqpSolver crash = makeSolver(p), zero = makeSolver(p, fromZero);
      const HqpResult& rc = crash.solve(p);
      const HqpResult& rz = zero.solve(p);
      EXPECT_EQ(rc.start, regime == Regime::kBalancing ? StartPoint::kCrash : StartPoint::kZero)
          << "seed " << seed;
      EXPECT_EQ(rz.start, StartPoint::kZero);
      contactsCrash += rc.levels[1].iterations;
      contactsZero += rz.levels[1].iterations;
      expectSameOptimum(p, rc, rz, "seed " + std::to_string(seed));
    }
    if (regime == Regime::kBalancing) {
      EXPECT_LT(contactsCrash * 10, contactsZero);
    } else {
      EXPECT_EQ(contactsCrash, contactsZero);
    }
  }
}

// The dual start is left to levels likely to meet many rows (HqpOptions::dualStartRows): cold
// balancing-regime solves, whose momentum and posture levels meet 0–4 rows, do not use it and
// reach the optimum of the solves made to use it; the saturated regime's momentum level (11–16
// seeded rows, ≈ 31 at its optimum) still does (DualStartReachesThePrimalStartsOptimum...).
TEST(HqpSolver, DualStartIsLeftToLevelsThatMeetManyRows) {
  HqpOptions always;
  always.dualStartRows = 0;
  int forced = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    TalosLikeGenerator gen(seed, Regime::kBalancing);
    HqpProblem p;
    gen.sample(p);
    HqpSolver gated = makeSolver(p), dual = makeSolver(p, always);
    const HqpResult& rg = gated.solve(p);
    const HqpResult& rd = dual.solve(p);
    for (int k = 0; k < rg.numLevels; ++k) {
      EXPECT_EQ(rg.levels[k].dualIterations, 0) << "seed " << seed << " level " << k;
      forced += rd.levels[k].dualIterations > 0;
    }
    expectSameOptimum(p, rg, rd, "seed " + std::to_string(seed));
  }
  EXPECT_GT(forced, 5);
}

// The crash start's point is the weighted least-squares point of every level's equality rows
// with the documented ridge (here from Eigen's LDLᵀ of the stacked, weight-scaled rows' normal
// equations, ridge 1e-10 of their largest diagonal entry), on the balancing regime (dense and
// sparse rows) and on random hierarchies with weights where it is taken; and the ridge moves it
// from the plain least-squares point (complete orthogonal decomposition) by little.
TEST(HqpSolver, CrashStartBeginsAtTheTasksWeightedLeastSquaresPoint) {
  auto leastSquares = [](const HqpProblem& p) {
    int m = 0;
    for (const HqpLevel& L : p.levels) m += static_cast<int>(L.A.rows());
    Eigen::MatrixXd A(m, p.n);
    Eigen::VectorXd b(m);
    int row = 0;
    for (const HqpLevel& L : p.levels) {
      for (Eigen::Index i = 0; i < L.A.rows(); ++i, ++row) {
        const double sw = std::sqrt(L.wA.size() ? L.wA[i] : 1.0);
        A.row(row) = sw * L.A.row(i);
        b[row] = sw * L.b[i];
      }
    }
    Eigen::MatrixXd H = A.transpose() * A;
    H.diagonal().array() += 1e-10 * H.diagonal().maxCoeff();
    const Eigen::VectorXd g = A.transpose() * b;
    const Eigen::VectorXd ridged = H.ldlt().solve(g);
    const Eigen::VectorXd plain = A.completeOrthogonalDecomposition().solve(b);
    return std::make_tuple(ridged, plain, H, g);
  };
  int checked = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    TalosLikeGenerator gen(seed, Regime::kBalancing);
    HqpProblem p;
    gen.sample(p);
    HqpSolver s = makeSolver(p);
    ASSERT_EQ(s.solve(p).start, StartPoint::kCrash) << "seed " << seed;
    const auto [x0, plain, H, g] = leastSquares(p);
    EXPECT_LE((s.startPoint() - x0).norm(), 1e-9 * x0.norm()) << "seed " << seed;
    EXPECT_LE((x0 - plain).norm(), 1e-5 * plain.norm()) << "seed " << seed;
    ++checked;
  }
  std::mt19937_64 rng(2030);
  for (int trial = 0; trial < 300; ++trial) {
    const HqpProblem p = randomHierarchy(rng, 2 + trial % 7, 2 + trial % 3, false, true);
    HqpSolver s = makeSolver(p);
    if (s.solve(p).start != StartPoint::kCrash) continue;
    // Some of these normal equations have condition numbers near 1e10 (duplicated and
    // rank-deficient rows): compare by backward error, ‖(AᵀWA + εI) x − AᵀWb‖.
    const auto [x0, plain, H, g] = leastSquares(p);
    const Eigen::VectorXd& xs = s.startPoint();
    EXPECT_LE((H * xs - g).norm(), 1e-12 * (H.norm() * xs.norm() + g.norm())) << trial;
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

// A warm solve with the levels' own guesses after a crash-started one starts at the stored point
// (kCrashReused) and computes it afresh after a solve that needed more than two iterations a
// level: here a new sample of the same shape, whose first warm solve starts far from its own
// least-squares point.
TEST(HqpSolver, ACrashStartedSolverReusesItsPointUntilASolveNeedsManyIterations) {
  int recomputed = 0;
  for (int seed = 1; seed <= 5; ++seed) {
    TalosLikeGenerator gen(seed, Regime::kBalancing);
    HqpProblem p;
    gen.sample(p);
    HqpSolver s = makeSolver(p);
    ASSERT_EQ(s.solve(p).start, StartPoint::kCrash);
    gen.drift(p);
    ASSERT_EQ(s.solve(p).start, StartPoint::kCrashReused);
    const Eigen::VectorXd kept = s.startPoint();
    gen.sample(p);  // far away
    const HqpResult& far = s.solve(p);
    ASSERT_EQ(far.status, SolveStatus::kOptimal);
    EXPECT_EQ(far.start, StartPoint::kCrashReused);
    EXPECT_EQ((s.startPoint() - kept).norm(), 0.0);
    const bool stale = far.iterations > 2 * far.numLevels;
    const HqpResult& next = s.solve(p);
    EXPECT_EQ(next.start, stale ? StartPoint::kCrash : StartPoint::kCrashReused) << seed;
    recomputed += stale;
  }
  EXPECT_GT(recomputed, 0);
}

// A dual start that stops at its own limit (half of maxIterations) leaves the primal iterations
// their whole limit: with maxIterations = 110, the momentum level's dual solve (75–103
// iterations on these seeds) stops at 55, and the primal start (70–99 iterations) still reaches
// the optimum the primal start alone reaches. Counting the dual iterations against the same
// limit made these solves end at kMaxIterations (helper review, session 10).
TEST(HqpSolver, ADualStartCutShortLeavesThePrimalIterationsTheirLimit) {
  for (int seed : {2, 3, 4}) {
    TalosLikeGenerator gen(seed, TalosLikeGenerator::Regime::kSaturated);
    HqpProblem p;
    gen.sample(p);
    HqpOptions limited, primalOnly;
    limited.maxIterations = primalOnly.maxIterations = 110;
    primalOnly.dualStart = false;
    HqpSolver a = makeSolver(p, limited), b = makeSolver(p, primalOnly);
    const HqpResult& ra = a.solve(p);
    EXPECT_EQ(ra.levels[2].dualIterations, 55) << "seed " << seed;
    expectSameOptimum(p, ra, b.solve(p), "seed " + std::to_string(seed));
    EXPECT_EQ(ra.status, SolveStatus::kOptimal) << "seed " << seed;
  }
}

}  // namespace
}  // namespace mocca::qp::test
