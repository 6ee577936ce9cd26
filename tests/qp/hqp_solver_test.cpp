// Hierarchical solver: lexicographic optimality against an Ipopt cascade, warm = cold, and the
// special cases of issue 3 (conflicts, rank deficiency, redundancy, unsatisfiable high-priority
// inequalities, inactive constraints a lower level pulls on, degenerate active sets, bad
// scaling, empty levels, levels without freedom, bad input).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "ipopt_oracle.hpp"
#include "mocca/qpfile/hqp_file.hpp"
#include "mocca/qp/hqp_solver.hpp"
#include "mocca/testing/random_problems.hpp"
#include "random_qp.hpp"

namespace mocca::qp::test {
namespace {

HqpSolver makeSolver(const HqpProblem& p, HqpOptions o = {}) {
  int mE = 0, mI = 0;
  for (const HqpLevel& L : p.levels) {
    mE += static_cast<int>(L.A.rows());
    mI += static_cast<int>(L.C.rows());
  }
  return HqpSolver(p.n, static_cast<int>(p.levels.size()), mE, mI, o);
}

HqpLevel level(Eigen::MatrixXd A, Eigen::VectorXd b, Eigen::MatrixXd C, Eigen::VectorXd l,
               Eigen::VectorXd u) {
  HqpLevel L;
  L.A = std::move(A);
  L.b = std::move(b);
  L.C = std::move(C);
  L.l = std::move(l);
  L.u = std::move(u);
  return L;
}

Eigen::MatrixXd none(int n) { return Eigen::MatrixXd(0, n); }
Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<int>(v.size()));
  int i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

// lexicographicError (reference_cascade.hpp): the largest per-level objective difference,
// relative to max(1, |oracle|).

// A random hierarchy: conflicting equality tasks, sometimes rank-deficient or with duplicated
// rows, inequalities feasible at a random point, optionally an unsatisfiable pair at level 1.
HqpProblem randomHierarchy(std::mt19937_64& rng, int n, int levels, bool infeasibleTop,
                           bool weights) {
  HqpProblem p;
  p.n = n;
  const Eigen::VectorXd x0 = randomMatrix(rng, n, 1);
  for (int k = 0; k < levels; ++k) {
    HqpLevel L;
    const int mA = static_cast<int>(uniform(rng, 0, n / 2 + 1.999));
    const int mC = static_cast<int>(uniform(rng, 0, n + 0.999));
    if (mA > 1 && uniform(rng, 0, 1) < 0.3)
      L.A = randomMatrix(rng, mA, 1) * randomMatrix(rng, 1, n);  // rank 1
    else
      L.A = randomMatrix(rng, mA, n);
    if (mA > 1 && uniform(rng, 0, 1) < 0.3) L.A.row(mA - 1) = L.A.row(0);  // redundant row
    L.b = 3.0 * randomMatrix(rng, mA, 1);
    L.C = randomMatrix(rng, mC, n);
    L.l.resize(mC);
    L.u.resize(mC);
    for (int i = 0; i < mC; ++i) {
      const double c = L.C.row(i).dot(x0);
      L.l[i] = uniform(rng, 0, 1) < 0.25 ? -kInf : c - uniform(rng, 0.0, 1.0);
      L.u[i] = uniform(rng, 0, 1) < 0.25 ? kInf : c + uniform(rng, 0.0, 1.0);
    }
    if (k == 0 && infeasibleTop && n >= 2) {
      // c·x ≥ 1 and c·x ≤ −1 cannot both hold: the least violation is c·x = 0.
      const Eigen::RowVectorXd c = randomMatrix(rng, 1, n);
      Eigen::MatrixXd C2(L.C.rows() + 2, n);
      C2 << L.C, c, c;
      Eigen::VectorXd l2(mC + 2), u2(mC + 2);
      l2 << L.l, 1.0, -kInf;
      u2 << L.u, kInf, -1.0;
      L.C = C2;
      L.l = l2;
      L.u = u2;
    }
    if (weights) {
      L.wA = (randomMatrix(rng, mA, 1).array().abs() + 0.1).matrix();
      L.wC = (randomMatrix(rng, static_cast<int>(L.C.rows()), 1).array().abs() + 0.1).matrix();
    }
    p.levels.push_back(L);
  }
  return p;
}

// Per-level objectives of the Ipopt cascade and mocca's agree to 1e-7 relative: Ipopt stops at
// tol 1e-12 on its scaled KKT conditions, and each level inherits the previous levels' interior-
// point error through the slack-relaxed bounds (observed agreement is ~1e-10).
constexpr double kLexTol = 1e-7;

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

using Regime = TalosLikeGenerator::Regime;
constexpr Regime kRegimes[] = {Regime::kSaturated, Regime::kBalancing};
std::string regimeName(Regime r) { return r == Regime::kSaturated ? "saturated" : "balancing"; }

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
        const Eigen::Vector3d c = gen.com();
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
  p.levels.push_back(level(none(2), Eigen::VectorXd(0), C, vec({-kInf, -kInf, -kInf}),
                           vec({1.0, 1.0, 2.5})));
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
  p.levels.push_back(level(none(2), Eigen::VectorXd(0), none(2), Eigen::VectorXd(0),
                           Eigen::VectorXd(0)));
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
    EXPECT_NEAR((r.x - vec({1.0, 2.0})).norm(), 0.0, 1e-14) << "call " << t << ": " << r.x.transpose();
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
        for (int i = 0; i < lv.A.rows(); ++i) lv.b[i] = p0.levels[k].b[i] * std::cos(speed * t + 3 * i);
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
  const HqpProblem p =
      readHqpFile(MOCCA_SOURCE_DIR "/tests/qp/data/release-reblock-cycle.json");
  HqpSolver solver = makeSolver(p);
  const HqpResult& r = solver.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  const ReferenceCascade ref = solveReferenceCascade(p);
  EXPECT_EQ(ref.status, SolveStatus::kOptimal);
  EXPECT_LE(lexicographicError(p, r.x, ref.objectives), 1e-9);
}

// Two solves of the same hierarchy reach the same optimum: the same status, per-level objectives
// to rounding (1e-9 relative) and, x being unique after the least-norm stage, the same x (1e-7
// of its size).
void expectSameOptimum(const HqpProblem& p, const HqpResult& a, const HqpResult& b,
                       const std::string& what) {
  ASSERT_EQ(a.status, b.status) << what;
  for (size_t k = 0; k < p.levels.size(); ++k) {
    const double fa = levelObjective(p.levels[k], a.x), fb = levelObjective(p.levels[k], b.x);
    EXPECT_LE(std::abs(fa - fb), 1e-9 * std::max(1.0, std::abs(fb))) << what << " level " << k;
  }
  EXPECT_LE((a.x - b.x).cwiseAbs().maxCoeff(), 1e-7 * std::max(1.0, b.x.cwiseAbs().maxCoeff()))
      << what;
}

// Givens updates of the working set's factors (HqpOptions::factorizationUpdates) against
// refactorising from scratch at every iteration: the same lexicographic optimum (per-level
// objectives to rounding), the same status, on random hierarchies (rank-deficient, redundant and
// unsatisfiable rows, weights) and on cold and warm TALOS-sized problems, where a cold level needs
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
      expectSameOptimum(p, sh.solve(p), so.solve(p), "random trial " + std::to_string(trial) + mode);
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

}  // namespace
}  // namespace mocca::qp::test

namespace mocca::qp::test {
namespace {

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

}  // namespace
}  // namespace mocca::qp::test

namespace mocca::qp::test {
namespace {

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
