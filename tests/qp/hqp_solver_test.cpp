// Hierarchical solver: lexicographic optimality against an Ipopt cascade, the fuzzer's cases, and
// the special cases of issue 3 (conflicts, rank deficiency, redundancy, unsatisfiable high-priority
// inequalities, inactive constraints a lower level pulls on, degenerate active sets, bad
// scaling, empty levels, levels without freedom, bad input). Warm starts: hqp_warm_start_test.cpp;
// factor updates and the dual and crash starts: hqp_factorisation_test.cpp.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>

#include "hqp_test_util.hpp"
#include "mocca/qpfile/hqp_file.hpp"

namespace mocca::qp::test {
namespace {

TEST(HqpSolver, RandomHierarchiesAgainstIpoptCascade) {
  std::mt19937_64 rng(31);
  int oracleFailures = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const int n = 3 + trial % 8;
    const HqpProblem p = randomHierarchy(rng, n, 2 + trial % 3, trial % 4 == 0, trial % 3 == 0);
    HqpSolver s = makeSolver(p);
    const HqpResult& r = s.solve(p);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << "trial " << trial;
    const CascadeOracle o = ipoptCascade(p);
    if (!o.ok) {  // an oracle failure says nothing about mocca; at most a few are tolerated
      ++oracleFailures;
      continue;
    }
    EXPECT_LE(lexicographicError(p, r.x, o.objectives), kLexTol) << "trial " << trial;
    // Higher levels' inequalities hold to their least violation: never worse than the oracle's.
    if (trial % 4 == 0) {
      EXPECT_GT(r.levels[0].slackNorm, 0.5) << "unsatisfiable pair";
    }
  }
  EXPECT_LE(oracleFailures, 4);
}

TEST(HqpSolver, TalosLikeAgainstIpoptCascade) {
  // Trials 0–3: the saturated regime (session 1's seeds); 4–5: the balancing one.
  TalosLikeGenerator saturated(5, Regime::kSaturated), balancing(5, Regime::kBalancing);
  HqpProblem p;
  for (int trial = 0; trial < 6; ++trial) {
    (trial < 4 ? saturated : balancing).sample(p);
    HqpSolver s = makeSolver(p);
    const HqpResult& r = s.solve(p);
    ASSERT_EQ(r.status, SolveStatus::kOptimal);
    const CascadeOracle o = ipoptCascade(p);
    ASSERT_TRUE(o.ok);
    // Ipopt leaves the satisfiable level-2 rows of this 136-variable problem a slack of ~1e-6
    // (level objective ~1e-12 where mocca's is ~1e-27), which loosens every lower level a little:
    // the oracle itself is only good to a few 1e-7 here, so compare to 1e-6.
    EXPECT_LE(lexicographicError(p, r.x, o.objectives), 1e-6) << "trial " << trial;
  }
}

// The balancing regime is the physics of a robot on its left foot: wherever the Newton–Euler rows
// hold, the momentum rate A_G v̇ + Ȧ_G v equals the contact wrenches about the CoM minus gravity,
// computed here from the sole and CoM positions alone. Its targets are those of a balancing
// controller: the momentum and swing rows are met exactly and posture keeps most of its freedom
// (the saturated regime meets neither: its A_G is an independent random matrix).
TEST(TalosLikeGenerator, BalancingRegimeObeysMomentumBalance) {
  for (Regime regime : kRegimes) {
    SCOPED_TRACE(regimeName(regime));
    for (int seed = 1; seed <= 5; ++seed) {
      TalosLikeGenerator gen(seed, regime);
      HqpProblem p;
      gen.sample(p);
      if (regime == Regime::kBalancing) {
        // M's base block is the body's spatial inertia plus a positive semi-definite share of
        // the random couplings (a sign error in its m[c]× blocks makes the difference
        // indefinite).
        const Eigen::Matrix<double, 6, 6> share =
            p.levels[0].A.topLeftCorner(6, 6) - gen.baseInertia();
        const double least = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(
                                 0.5 * (share + share.transpose()))
                                 .eigenvalues()
                                 .minCoeff();
        EXPECT_GE(least, -1e-9) << "seed " << seed;
        // Its linear rows, independently of baseInertia(): l = m (v_b + ω × c), i.e.
        // [m I, −m[c]×], up to the couplings' share (≈ 4 here; a sign error adds ≈ 23).
        const double m = TalosLikeGenerator::mass();
        const Eigen::Vector3d& c = gen.com();
        Eigen::Matrix<double, 3, 6> linear = Eigen::Matrix<double, 3, 6>::Zero();
        linear.leftCols<3>() = m * Eigen::Matrix3d::Identity();
        linear.rightCols<3>() << 0, m * c.z(), -m * c.y(), -m * c.z(), 0, m * c.x(), m * c.y(),
            -m * c.x(), 0;
        EXPECT_LE((p.levels[0].A.topLeftCorner(3, 6) - linear).norm(), 10.0) << "seed " << seed;
      }
      for (int t = 0; t < 10; ++t) gen.drift(p);
      HqpSolver s = makeSolver(p);
      const HqpResult& r = s.solve(p);
      ASSERT_EQ(r.status, SolveStatus::kOptimal);
      const Eigen::VectorXd& x = r.x;
      const Eigen::Matrix<double, 6, 1> rate =
          p.levels[2].A.topRows(6) * x + gen.momentumDrift();  // λ has no column in A_G
      const double mg = TalosLikeGenerator::mass() * 9.81;
      Eigen::Vector3d force = -mg * Eigen::Vector3d::UnitZ(), moment = Eigen::Vector3d::Zero();
      for (int foot = 0; foot < 2; ++foot) {
        const Eigen::Matrix<double, 6, 1> w = x.segment<6>(TalosLikeGenerator::kNv + 6 * foot);
        force += w.head<3>();
        moment += (gen.footPosition(foot) - gen.com()).cross(w.head<3>()) + w.tail<3>();
      }
      const double err = (rate.head<3>() - force).norm() + (rate.tail<3>() - moment).norm();
      if (regime == Regime::kBalancing) {
        EXPECT_LE(err, 1e-9 * mg) << "seed " << seed;
        // The momentum rows are met, so the rate is the one asked for (b = ḣ_des − Ȧ_G v).
        EXPECT_LE((rate - gen.momentumRateTarget()).norm(), 1e-9 * mg) << "seed " << seed;
        // The force reference is the static stance wrench: the weight, no moment about the CoM.
        const Eigen::Matrix<double, 6, 1> ref = p.levels[4].b.head(6);
        EXPECT_LE((ref.head<3>() - mg * Eigen::Vector3d::UnitZ()).norm(), 1e-12 * mg);
        EXPECT_LE(((gen.footPosition(0) - gen.com()).cross(ref.head<3>()) + ref.tail<3>()).norm(),
                  1e-12 * mg)
            << "seed " << seed;
        EXPECT_LE(r.levels[2].residualNorm, 1e-9 * p.levels[2].b.norm()) << "seed " << seed;
        EXPECT_GE(r.levels[3].freedom, 20) << "seed " << seed;
      } else {
        EXPECT_GT(err, 1.0) << "seed " << seed;
      }
    }
  }
}

TEST(HqpSolver, LowerLevelsNeverDegradeHigherOnes) {
  // Solving only levels 1..k gives the same level-j objectives (j ≤ k) as the whole hierarchy.
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 200; ++trial) {
    const HqpProblem p = randomHierarchy(rng, 4 + trial % 6, 4, trial % 5 == 0, trial % 2 == 0);
    HqpSolver s = makeSolver(p);
    const Eigen::VectorXd x = s.solve(p).x;
    for (int k = 1; k < 4; ++k) {
      HqpProblem head = p;
      head.levels.resize(k);
      HqpSolver sh = makeSolver(head);
      const Eigen::VectorXd xh = sh.solve(head).x;
      for (int j = 0; j < k; ++j) {
        const double fh = levelObjective(p.levels[j], xh);
        const double f = levelObjective(p.levels[j], x);
        // Both are exact optima of the same lexicographic problem: equal to rounding (1e-9 rel).
        EXPECT_LE(std::abs(f - fh), 1e-9 * std::max(1.0, fh)) << trial << " " << k << " " << j;
      }
    }
  }
}

// Hierarchies `mocca qp fuzz --trials 5000` found wrong (tests/qp/data; trial and tick of the
// seed's run in session 13, before the fuzzer drew its options at random: the numbers no
// longer reproduce, the files do), against the Ipopt cascade, for the solver and for the
// reference cascade (whose dense QPs are the library's QpSolver):
// - ill-conditioned-step-a/b (seed 1, trial 3767, ticks 12 and 14): a level's least-squares
//   step of 8.5e4 leaves z far out; the multiplier test's rounding floor did not count B z's
//   terms, so rounding-size multipliers there were taken as strong and rows fixed that other
//   optima leave inactive (lexicographic error 4e8);
// - rounding-linear-term (seed 3, trial 340, tick 49): g⊥ = g − Rᵀd of a least-squares
//   objective, 3e-13·|g| of rounding, was taken as a linear term and the dense QP followed a
//   zero-curvature ray (unbounded);
// - soft-row-at-bound (seed 3, trial 3783, tick 74): a soft row on its bound (3e-10 inside)
//   stayed in the feasibility stage's objective, where it made nearly dependent equality rows
//   inconsistent by 1.8e-5 (infeasible);
// - lsq-rank (seed 4, trial 3183, tick 24): a least-squares matrix with a rounding-size pivot
//   above lsqRankTol = 1e-13 gave a step of 2e12 (infeasible by 479).
// To 1e-6: Ipopt's cascade carries its own ≈ 1e-7 (soft-row-at-bound: both cascades of the
// library agree to 1e-10 and are 1.03e-7 from it); the errors were 1e-5 … 4e8.
TEST(HqpSolver, HierarchiesTheFuzzerFoundAgainstIpopt) {
  for (const char* name : {"ill-conditioned-step-a", "ill-conditioned-step-b",
                           "rounding-linear-term", "soft-row-at-bound", "lsq-rank"}) {
    const HqpProblem p =
        readHqpFile(std::string(MOCCA_SOURCE_DIR "/tests/qp/data/") + name + ".json");
    const CascadeOracle o = ipoptCascade(p);
    ASSERT_TRUE(o.ok) << name;
    HqpSolver solver = makeSolver(p);
    const HqpResult& r = solver.solve(p);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << name;
    EXPECT_LE(lexicographicError(p, r.x, o.objectives), 1e-6) << name;
    const ReferenceCascade ref = solveReferenceCascade(p);
    EXPECT_EQ(ref.status, SolveStatus::kOptimal) << name;
    EXPECT_LE(lexicographicError(p, ref.x, o.objectives), 1e-6) << name;
    EXPECT_LE(lexicographicError(p, r.x, ref.objectives), 1e-9) << name;
  }
}

// A row released on a multiplier of rounding size that blocks the very next step where it stands
// was released again at every check: the reference cascade's dense QP on this hierarchy
// (`mocca qp fuzz --trials 5000 --seed 8` in session 13, trial 2667, tick 74; Ipopt fails on
// its last level)
// cycled to its iteration limit. Now it reaches the hierarchical solver's optimum.
TEST(HqpSolver, ARowReleasedAndReblockedAtOnceDoesNotCycle) {
  const HqpProblem p = readHqpFile(MOCCA_SOURCE_DIR "/tests/qp/data/release-reblock-cycle.json");
  HqpSolver solver = makeSolver(p);
  const HqpResult& r = solver.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  const ReferenceCascade ref = solveReferenceCascade(p);
  EXPECT_EQ(ref.status, SolveStatus::kOptimal);
  EXPECT_LE(lexicographicError(p, r.x, ref.objectives), 1e-9);
}

// Soft rows held at their bound as hard rows (HqpOptions::holdSoftRows) against putting them in
// the least-squares objective at once: the same lexicographic optimum, on random hierarchies
// (unsatisfiable rows included: held rows must move into the objective) and TALOS-sized ones
// (the contact level's soft rows), cold and warm, with and without factorisation updates.
TEST(HqpSolver, HeldSoftRowsMatchObjectiveRows) {
  for (const bool updates : {true, false}) {
    HqpOptions held, objective;
    held.factorizationUpdates = objective.factorizationUpdates = updates;
    objective.holdSoftRows = false;
    const std::string mode = updates ? " (updates)" : " (refactorising)";
    std::mt19937_64 rng(2028);
    int unsatisfiable = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const bool infeasibleTop = trial % 3 == 0;
      unsatisfiable += infeasibleTop;
      const HqpProblem p =
          randomHierarchy(rng, 2 + trial % 7, 1 + trial % 4, infeasibleTop, trial % 2 == 0);
      HqpSolver sh = makeSolver(p, held), so = makeSolver(p, objective);
      expectSameOptimum(p, sh.solve(p), so.solve(p),
                        "random trial " + std::to_string(trial) + mode);
    }
    EXPECT_GT(unsatisfiable, 50);
    TalosLikeGenerator gen(6, TalosLikeGenerator::Regime::kSaturated);
    HqpProblem p;
    gen.sample(p);
    HqpSolver sh = makeSolver(p, held), so = makeSolver(p, objective);
    for (int t = 0; t < 30; ++t) {
      if (t % 10 == 0) {
        gen.sample(p);
        sh.resetWarmStart();
        so.resetWarmStart();
      } else {
        gen.drift(p, 1e-2);
      }
      const HqpResult& rh = sh.solve(p);
      ASSERT_EQ(rh.status, SolveStatus::kOptimal);
      expectSameOptimum(p, rh, so.solve(p), "talos tick " + std::to_string(t) + mode);
    }
  }
}

TEST(HqpSolver, ConflictingTasksFollowPriority) {
  // Level 1: x1 + x2 = 2. Level 2: x1 = 3, x2 = 3 (conflicts). Level 3: x1 = 0 (no freedom left
  // in that direction once level 2 is optimal).
  HqpProblem p;
  p.n = 2;
  p.levels.push_back(level(Eigen::RowVector2d(1, 1), vec({2}), none(2), vec({}), vec({})));
  p.levels.push_back(level(Eigen::Matrix2d::Identity(), vec({3, 3}), none(2), vec({}), vec({})));
  p.levels.push_back(level(Eigen::RowVector2d(1, 0), vec({0}), none(2), vec({}), vec({})));
  HqpSolver s = makeSolver(p);
  const HqpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_LE((r.x - Eigen::Vector2d(1, 1)).norm(), 1e-14);
  EXPECT_EQ(r.levels[0].freedom, 2);
  EXPECT_EQ(r.levels[1].freedom, 1);
  EXPECT_EQ(r.levels[2].freedom, 0);
  EXPECT_TRUE(r.levels[2].skipped);
  EXPECT_NEAR(r.levels[1].residualNorm, std::sqrt(8.0), 1e-13);
}

TEST(HqpSolver, UnsatisfiableHighInequalityKeepsLeastViolation) {
  // Level 1: x1 ≥ 2 and x1 ≤ 1 → x1 = 1.5, violations 0.5 each. Level 2 wants x1 = 0.
  HqpProblem p;
  p.n = 2;
  p.levels.push_back(
      level(none(2), vec({}), Eigen::Matrix2d{{1, 0}, {1, 0}}, vec({2, -kInf}), vec({kInf, 1})));
  p.levels.push_back(level(Eigen::Matrix2d::Identity(), vec({0, 4}), none(2), vec({}), vec({})));
  HqpSolver s = makeSolver(p);
  const HqpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 1.5, 1e-14);
  EXPECT_NEAR(r.x[1], 4.0, 1e-14);
  EXPECT_NEAR(r.levels[0].slackNorm, std::sqrt(0.5), 1e-14);
}

TEST(HqpSolver, InactiveHigherInequalityHoldsAgainstLowerPull) {
  // Level 1: x1 ≤ 1 and x1 + x2 ≥ −1, inactive at the level-1 optimum (any point with them).
  // Level 2 wants x = (5, −9): both must hold, so x1 = 1 and x2 = −2.
  HqpProblem p;
  p.n = 2;
  p.levels.push_back(
      level(none(2), vec({}), Eigen::Matrix2d{{1, 0}, {1, 1}}, vec({-kInf, -1}), vec({1, kInf})));
  p.levels.push_back(level(Eigen::Matrix2d::Identity(), vec({5, -9}), none(2), vec({}), vec({})));
  HqpSolver s = makeSolver(p);
  const HqpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_LE((r.x - Eigen::Vector2d(1, -2)).norm(), 1e-14);
  EXPECT_EQ(r.levels[0].slackNorm, 0.0);
  EXPECT_EQ(r.active[0], 1);
  EXPECT_EQ(r.active[1], -1);
}

// A higher-level inequality that a level pushes against (multiplier > 0) holds at every optimum
// of that level: it is fixed with the level's equality rows, and the freedom below shows it.
TEST(HqpSolver, StronglyActiveRowsAreFixedForLowerLevels) {
  // Level 1: x1 ≤ 1, x2 − x1 ≤ 0. Level 2: x2 = 3 (pushes against both: x = (1, 1)).
  // Level 3: x1 = 5 must not move x1, and has no freedom left.
  HqpProblem p;
  p.n = 2;
  p.levels.push_back(
      level(none(2), vec({}), Eigen::Matrix2d{{1, 0}, {-1, 1}}, vec({-kInf, -kInf}), vec({1, 0})));
  p.levels.push_back(level(Eigen::RowVector2d(0, 1), vec({3}), none(2), vec({}), vec({})));
  p.levels.push_back(level(Eigen::RowVector2d(1, 0), vec({5}), none(2), vec({}), vec({})));
  HqpSolver s = makeSolver(p);
  const HqpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_LE((r.x - Eigen::Vector2d(1, 1)).norm(), 1e-14);
  EXPECT_EQ(r.levels[1].freedom, 2);
  EXPECT_EQ(r.levels[1].rank, 2);  // x2 = 3's row and the row it pushes against
  EXPECT_EQ(r.levels[2].freedom, 0);
  EXPECT_TRUE(r.levels[2].skipped);
  EXPECT_EQ(r.active[0], 1);  // reported at their side, with level 2's multipliers
  EXPECT_EQ(r.active[1], 1);
  EXPECT_LT(r.lambda[1], 0.0);
}

// A higher-level inequality that a level reaches but does not push against (multiplier 0) is not
// fixed: a lower level may move it back inside.
// As above with a third variable left free: level 2's direct least-norm step (x₂ = 3 from
// x = 0, its one independent row) crosses x₂ − x₁ ≤ 0, so the level iterates, and the two rows it
// pushes against are fixed with its own: the elimination must not reuse the QR of the
// equality row alone that the direct step had computed. Level 3 then moves x₃ only.
TEST(HqpSolver, ALevelWhoseDirectStepBlocksFixesTheRowsItPushesAgainst) {
  HqpProblem p;
  p.n = 3;
  Eigen::MatrixXd C1(2, 3), A2(1, 3), A3(2, 3);
  C1 << 1, 0, 0, -1, 1, 0;
  A2 << 0, 1, 0;
  A3 << 1, 0, 0, 0, 0, 1;
  p.levels.push_back(level(none(3), vec({}), C1, vec({-kInf, -kInf}), vec({1, 0})));
  p.levels.push_back(level(A2, vec({3}), none(3), vec({}), vec({})));
  p.levels.push_back(level(A3, vec({5, 7}), none(3), vec({}), vec({})));
  HqpSolver s = makeSolver(p);
  for (int t = 0; t < 2; ++t) {  // cold, then warm
    const HqpResult& r = s.solve(p);
    ASSERT_EQ(r.status, SolveStatus::kOptimal);
    EXPECT_LE((r.x - vec({1, 1, 7})).norm(), 1e-14) << r.x.transpose();
    EXPECT_EQ(r.levels[1].rank, 2);
    EXPECT_EQ(r.levels[2].freedom, 1);
  }
}

// A level of dependent, conflicting, weighted rows solved from the elimination's QR (its direct
// step, tried once the level has left freedom at a solve): x₁ = 1 with weight 1 and x₁ = 4 with
// weight 2 meet at their weighted mean x₁ = 3, not the plain one (2.5); x₂ = 2 is met; level 3
// gets x₃, which level 1's x₃ ≤ 10 lets it have.
TEST(HqpSolver, DependentWeightedRowsMeetAtTheirWeightedMean) {
  HqpProblem p;
  p.n = 3;
  Eigen::MatrixXd C1(1, 3), A2(3, 3), A3(1, 3);
  C1 << 0, 0, 1;
  A2 << 1, 0, 0, 1, 0, 0, 0, 1, 0;
  A3 << 0, 0, 1;
  p.levels.push_back(level(none(3), vec({}), C1, vec({-kInf}), vec({10})));
  p.levels.push_back(level(A2, vec({1, 4, 2}), none(3), vec({}), vec({})));
  p.levels.back().wA = vec({1, 2, 1});
  p.levels.push_back(level(A3, vec({5}), none(3), vec({}), vec({})));
  for (bool fromSolution : {false, true}) {
    HqpOptions o;
    o.warmStartFromSolution = fromSolution;
    HqpSolver s = makeSolver(p, o);
    for (int t = 0; t < 3; ++t) {
      const HqpResult& r = s.solve(p);
      ASSERT_EQ(r.status, SolveStatus::kOptimal);
      EXPECT_LE((r.x - vec({3, 2, 5})).norm(), 1e-14) << "call " << t << ": " << r.x.transpose();
      EXPECT_EQ(r.levels[1].rank, 2);
      EXPECT_EQ(r.levels[1].iterations, 1);
    }
  }
}

TEST(HqpSolver, WeaklyActiveRowsStayFreeForLowerLevels) {
  // Level 1: x1 ≤ 1. Level 2: x1 + x2 = 2.2: the least-norm step to (1.1, 1.1) is blocked at
  // x1 = 1, and the level is then met exactly at (1, 1.2): the row is active with multiplier 0.
  // Level 3: x1 = 0 gives (0, 2.2).
  HqpProblem p;
  p.n = 2;
  p.levels.push_back(level(none(2), vec({}), Eigen::RowVector2d(1, 0), vec({-kInf}), vec({1})));
  p.levels.push_back(level(Eigen::RowVector2d(1, 1), vec({2.2}), none(2), vec({}), vec({})));
  p.levels.push_back(level(Eigen::RowVector2d(1, 0), vec({0}), none(2), vec({}), vec({})));
  HqpSolver s = makeSolver(p);
  const HqpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_LE((r.x - Eigen::Vector2d(0, 2.2)).norm(), 1e-14);
  EXPECT_EQ(r.levels[1].rank, 1);
  EXPECT_EQ(r.levels[2].freedom, 1);
}

TEST(HqpSolver, DegenerateActiveSet) {
  // Many level-1 rows meet at the corner (1, 1): x1 ≤ 1, x2 ≤ 1, x1 + x2 ≤ 2 (twice),
  // 2x1 + x2 ≤ 3. Level 2 pulls towards (4, 4): the answer is the corner, whichever rows are kept.
  HqpProblem p;
  p.n = 2;
  Eigen::MatrixXd C{{1, 0}, {0, 1}, {1, 1}, {1, 1}, {2, 1}};
  p.levels.push_back(
      level(none(2), vec({}), C, Eigen::VectorXd::Constant(5, -kInf), vec({1, 1, 2, 2, 3})));
  p.levels.push_back(level(Eigen::Matrix2d::Identity(), vec({4, 4}), none(2), vec({}), vec({})));
  HqpSolver s = makeSolver(p);
  const HqpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_LE((r.x - Eigen::Vector2d(1, 1)).norm(), 1e-14);
  EXPECT_LE(r.levels[1].activeConstraints, 2);  // independent working set
}

TEST(HqpSolver, NearlyDependentBlockingRowDoesNotCycle) {
  // Level 1: x1 ≤ 0 and x1 + 1e-11·x2 ≤ 0, both at their bound at x = 0; the second is dependent
  // on the first to within rankTol. Level 2 pulls towards (1, 1). Once x1 ≤ 0 is in the working
  // set, the step (0, 1) touches the second row by 1e-11 only: it must not block (with a zero
  // step, forever — as a 1 kHz TALOS problem once did); the answer is (0, 1), the second row
  // violated by 1e-11, within primalTol.
  HqpProblem p;
  p.n = 2;
  p.levels.push_back(level(none(2), vec({}), Eigen::Matrix2d{{1, 0}, {1, 1e-11}},
                           vec({-kInf, -kInf}), vec({0, 0})));
  p.levels.push_back(level(Eigen::Matrix2d::Identity(), vec({1, 1}), none(2), vec({}), vec({})));
  for (const bool updates : {true, false}) {
    HqpOptions o;
    o.factorizationUpdates = updates;
    HqpSolver s = makeSolver(p, o);
    const HqpResult& r = s.solve(p);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << "updates " << updates;
    EXPECT_LE(r.iterations, 10) << "updates " << updates;
    EXPECT_LE((r.x - Eigen::Vector2d(0, 1)).norm(), 1e-9) << "updates " << updates;
  }
}

TEST(HqpSolver, EmptyLevelsAndNoFreedom) {
  HqpProblem p;
  p.n = 3;
  p.levels.push_back(level(none(3), vec({}), none(3), vec({}), vec({})));  // empty
  p.levels.push_back(level(Eigen::Matrix3d::Identity(), vec({1, 2, 3}), none(3), vec({}), vec({})));
  p.levels.push_back(level(Eigen::RowVector3d(1, 1, 1), vec({0}), Eigen::RowVector3d(1, 0, 0),
                           vec({5}), vec({kInf})));  // no freedom left: skipped, violated
  HqpSolver s = makeSolver(p);
  const HqpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_TRUE(r.levels[0].skipped);
  EXPECT_EQ(r.levels[1].rank, 3);
  EXPECT_TRUE(r.levels[2].skipped);
  EXPECT_EQ(r.levels[2].freedom, 0);
  EXPECT_LE((r.x - Eigen::Vector3d(1, 2, 3)).norm(), 1e-14);
  EXPECT_NEAR(r.levels[2].residualNorm, 6.0, 1e-13);
  EXPECT_NEAR(r.levels[2].slackNorm, 4.0, 1e-13);
}

TEST(HqpSolver, MinimalNormAfterLastLevel) {
  // One task x1 + x2 + x3 = 3: least-norm solution (1, 1, 1); with minimalNorm off, the answer
  // is still optimal for the task.
  HqpProblem p;
  p.n = 3;
  p.levels.push_back(level(Eigen::RowVector3d(1, 1, 1), vec({3}), none(3), vec({}), vec({})));
  HqpSolver s = makeSolver(p);
  EXPECT_LE((s.solve(p).x - Eigen::Vector3d(1, 1, 1)).norm(), 1e-14);
  EXPECT_EQ(s.result().minimalNorm.freedom, 2);
}

// Row scaling (docs/qp.md: inequality violations are distances in x): the same answer whatever
// the scale of each row, 1e-6 … 1e6 apart inside one level.
TEST(HqpSolver, BadlyScaledRowsGiveTheSameSolution) {
  // Scaling a row and its bounds/target by 10^±6 leaves the feasible sets and, for tasks that are
  // consistent with the levels above, the solution unchanged. Relative tolerance 1e-8 of ‖x‖.
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 6;
    HqpProblem p;
    p.n = n;
    const Eigen::VectorXd x0 = randomMatrix(rng, n, 1);
    // Level 1: feasible inequalities. Level 2: two consistent tasks. Level 3: inequalities.
    // Level 4: a full-rank task (its conflicts decide the rest; rows scaled together).
    Eigen::MatrixXd C1 = randomMatrix(rng, 4, n);
    Eigen::VectorXd c1 = C1 * x0;
    p.levels.push_back(level(none(n), vec({}), C1, c1.array() - 0.3, c1.array() + 0.2));
    Eigen::MatrixXd A2 = randomMatrix(rng, 2, n);
    p.levels.push_back(level(A2, A2 * x0, none(n), vec({}), vec({})));
    Eigen::MatrixXd C3 = randomMatrix(rng, 3, n);
    Eigen::VectorXd c3 = C3 * x0;
    p.levels.push_back(level(none(n), vec({}), C3, c3.array() - 0.1, c3.array() + 0.1));
    p.levels.push_back(level(Eigen::MatrixXd::Identity(n, n), 5.0 * randomMatrix(rng, n, 1),
                             none(n), vec({}), vec({})));
    HqpSolver s = makeSolver(p);
    const Eigen::VectorXd x = s.solve(p).x;
    HqpProblem q = p;
    for (int k = 0; k < 3; ++k) {
      HqpLevel& L = q.levels[k];
      for (int i = 0; i < L.A.rows(); ++i) {
        const double f = std::pow(10.0, uniform(rng, -6, 6));
        L.A.row(i) *= f;
        L.b[i] *= f;
      }
      for (int i = 0; i < L.C.rows(); ++i) {
        const double f = std::pow(10.0, uniform(rng, -6, 6));
        L.C.row(i) *= f;
        L.l[i] *= f;
        L.u[i] *= f;
      }
    }
    const double f4 = std::pow(10.0, uniform(rng, -6, 6));
    q.levels[3].A *= f4;
    q.levels[3].b *= f4;
    HqpSolver sq = makeSolver(q);
    const HqpResult& rq = sq.solve(q);
    ASSERT_EQ(rq.status, SolveStatus::kOptimal) << trial;
    EXPECT_LE((rq.x - x).norm(), 1e-8 * std::max(1.0, x.norm())) << "trial " << trial;
  }
}

TEST(HqpSolver, ZeroEqualityRowsChangeNothing) {
  // Rows of zeros in A (a task axis weighted 0, an inactive contact's rows) are constant
  // residuals: inserted anywhere in random hierarchies, with any target, and as a level of their
  // own, they leave x and every other level's objective as they were, warm and cold; the level
  // of zero rows alone is skipped, and their residual |b| is reported.
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 7;
    const HqpProblem p = randomHierarchy(rng, n, 3, trial % 4 == 0, trial % 3 == 0);
    HqpProblem q = p;
    for (HqpLevel& L : q.levels) {
      const int m = static_cast<int>(L.A.rows()), add = 1 + trial % 3;
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m + add, n);
      Eigen::VectorXd b(m + add), w(m + add);
      // Zero rows first, between and after the original ones.
      int row = 0, src = 0;
      for (int i = 0; i < m + add; ++i) {
        const bool zero = (i % 2 == 0 && row < add) || src >= m;
        if (zero) {
          b[i] = uniform(rng, -2.0, 2.0);
          w[i] = 1.0;
          ++row;
        } else {
          A.row(i) = L.A.row(src);
          b[i] = L.b[src];
          w[i] = L.wA.size() ? L.wA[src] : 1.0;
          ++src;
        }
      }
      L.A = A;
      L.b = b;
      if (L.wA.size()) L.wA = w;
    }
    HqpLevel zeros;
    zeros.A = Eigen::MatrixXd::Zero(3, n);
    zeros.b = vec({1.0, -2.0, 0.5});
    zeros.C = none(n);
    q.levels.insert(q.levels.begin() + 1, zeros);
    HqpSolver sp = makeSolver(p), sq = makeSolver(q);
    for (int pass = 0; pass < 2; ++pass) {  // cold, then warm
      const HqpResult rp = sp.solve(p);
      const HqpResult& rq = sq.solve(q);
      ASSERT_EQ(rq.status, rp.status) << trial;
      EXPECT_LE((rq.x - rp.x).norm(), 1e-9 * std::max(1.0, rp.x.norm())) << "trial " << trial;
      EXPECT_TRUE(rq.levels[1].skipped) << trial;
      EXPECT_NEAR(rq.levels[1].residualNorm, std::sqrt(1.0 + 4.0 + 0.25), 1e-12);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(rq.levels[k == 0 ? 0 : k + 1].slackNorm, rp.levels[k].slackNorm,
                    1e-9 * std::max(1.0, rp.levels[k].slackNorm))
            << trial;
    }
  }
}

TEST(HqpSolver, BadInputGivesStatusNotNan) {
  auto good = [] {
    HqpProblem p;
    p.n = 2;
    p.levels.push_back(
        level(Eigen::RowVector2d(1, 0), vec({1}), Eigen::RowVector2d(0, 1), vec({-1}), vec({1})));
    return p;
  };
  HqpSolver s(2, 2, 2, 2);
  ASSERT_EQ(s.solve(good()).status, SolveStatus::kOptimal);
  std::vector<HqpProblem> bad;
  bad.push_back(good()), bad.back().levels[0].A(0, 0) = NAN;
  bad.push_back(good()), bad.back().levels[0].b[0] = INFINITY;
  bad.push_back(good()), bad.back().levels[0].C(0, 1) = NAN;
  bad.push_back(good()), bad.back().levels[0].l[0] = NAN;
  bad.push_back(good()), bad.back().levels[0].l[0] = 3.0;  // l > u
  bad.push_back(good()), bad.back().levels[0].u[0] = -kInf;
  bad.push_back(good()), bad.back().levels[0].A.resize(1, 3);
  bad.push_back(good()), bad.back().levels[0].b.resize(2);
  bad.push_back(good()), bad.back().levels[0].u.resize(3);
  bad.push_back(good()), bad.back().levels[0].wA = vec({-1.0});
  bad.push_back(good()), bad.back().levels[0].wC = vec({NAN});
  bad.push_back(good()), bad.back().levels[0].wC = vec({1.0, 2.0});
  bad.push_back(good()), bad.back().n = 3;  // differs from the solver's n
  bad.push_back(good()), bad.back().levels.resize(3, bad.back().levels[0]);  // too many levels
  for (size_t i = 0; i < bad.size(); ++i) {
    const HqpResult& r = s.solve(bad[i]);
    EXPECT_EQ(r.status, SolveStatus::kBadInput) << "case " << i;
    EXPECT_TRUE(r.x.allFinite()) << "case " << i;
    EXPECT_FALSE(r.input.ok) << "case " << i;
    EXPECT_STRNE(r.input.what, "") << "case " << i;
  }
  EXPECT_EQ(s.solve(good()).status, SolveStatus::kOptimal);
}

TEST(HqpSolver, LevelsScaledBy1e6GiveTheSameSolution) {
  // Each level (rows, targets and bounds together) scaled by its own factor f in 1e-6 … 1e6: the
  // lexicographic optimum is unchanged; x agrees to 1e-8 of ‖x‖ (tolerances are relative). The
  // equality part of a level's objective scales by f², its inequality part (distances in x) not
  // at all, so the inequality weights are scaled by f² to keep the trade-off between the two.
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    const HqpProblem p = randomHierarchy(rng, 3 + trial % 7, 3, trial % 4 == 0, trial % 2 == 0);
    HqpProblem q = p;
    for (HqpLevel& L : q.levels) {
      const double f = std::pow(10.0, uniform(rng, -6, 6));
      L.A *= f;
      L.b *= f;
      L.C *= f;
      L.l *= f;
      L.u *= f;
      if (L.wC.size() == 0) L.wC = Eigen::VectorXd::Ones(L.C.rows());
      L.wC *= f * f;
    }
    HqpSolver s = makeSolver(p), sq = makeSolver(q);
    const Eigen::VectorXd x = s.solve(p).x;
    const HqpResult& rq = sq.solve(q);
    ASSERT_EQ(rq.status, SolveStatus::kOptimal) << trial;
    EXPECT_LE((rq.x - x).norm(), 1e-8 * std::max(1.0, x.norm())) << "trial " << trial;
  }
}

TEST(HqpSolver, IterationLimitGivesStatusAndFeasibleX) {
  // The TALOS hierarchy needs many iterations cold; with a limit of 2 per level the status says
  // so and x stays finite.
  TalosLikeGenerator gen(9, TalosLikeGenerator::Regime::kSaturated);
  HqpProblem p;
  gen.sample(p);
  HqpOptions o;
  o.maxIterations = 2;
  HqpSolver s = makeSolver(p, o);
  const HqpResult& r = s.solve(p);
  EXPECT_EQ(r.status, SolveStatus::kMaxIterations);
  EXPECT_TRUE(r.x.allFinite());
  HqpSolver full = makeSolver(p);
  const double level2 = levelObjective(p.levels[1], full.solve(p).x);
  // Level 1 (equalities only) is exact in one iteration; the limited run is no better than the
  // optimum at level 2 (it cannot beat a minimum).
  EXPECT_LE(r.levels[0].residualNorm, 1e-9 * (1.0 + p.levels[0].b.norm()));
  EXPECT_GE(levelObjective(p.levels[1], r.x), level2 - 1e-9);
}

TEST(HqpSolver, NoLevelsGivesMinimalNormZero) {
  HqpProblem p;
  p.n = 4;
  HqpSolver s(4, 1, 1, 1);
  const HqpResult& r = s.solve(p);
  EXPECT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_EQ(r.x, Eigen::VectorXd::Zero(4));
}

}  // namespace
}  // namespace mocca::qp::test
