// The Goldfarb–Idnani dual solver (src/qp/dual_qp.hpp) that finds cold levels' active sets:
// closed forms, KKT conditions checked directly (sufficient for the unique optimum of a strictly
// convex QP) and Ipopt on random problems with degenerate rows, infeasibility, bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>

#include "../../src/qp/dual_qp.hpp"
#include "ipopt_oracle.hpp"
#include "random_qp.hpp"

namespace mocca::qp::test {
namespace {

using detail::DualQp;

struct Rows {
  Eigen::MatrixXd N;  // n × m, normals as columns
  Eigen::VectorXd c, lo, hi, tol;
};

// The box lo ≤ z ≤ hi as n rows (identity normals), tolerance 1e-12.
Rows box(int n, double lo, double hi) {
  Rows r;
  r.N = Eigen::MatrixXd::Identity(n, n);
  r.c = Eigen::VectorXd::Zero(n);
  r.lo = Eigen::VectorXd::Constant(n, lo);
  r.hi = Eigen::VectorXd::Constant(n, hi);
  r.tol = Eigen::VectorXd::Constant(n, 1e-12);
  return r;
}

SolveStatus solveDual(DualQp& s, const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Rows& r,
                      int maxIterations = 1000) {
  const int n = static_cast<int>(g.size()), m = static_cast<int>(r.N.cols());
  return s.solve(n, m, H.data(), static_cast<int>(H.rows()), g.data(), r.N.data(),
                 static_cast<int>(r.N.rows()), r.c.data(), r.lo.data(), r.hi.data(), r.tol.data(),
                 maxIterations);
}

// The KKT conditions at the solver's solution, relative to the problem's scale: stationarity
// H z + g = Σ u_i σ_i N_row(i) (σ = −side), u ≥ 0, every row inside its interval, the active
// rows at the bound of their side.
struct KktResidual {
  double stationarity = 0, primal = 0, dual = 0, active = 0;
};

KktResidual kktOf(const DualQp& s, const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                  const Rows& r) {
  const int n = static_cast<int>(g.size()), m = static_cast<int>(r.N.cols());
  const Eigen::VectorXd z = s.z().head(n);
  Eigen::VectorXd res = H * z + g;
  double uMax = 0.0;
  KktResidual k;
  for (int i = 0; i < s.numActive(); ++i) {
    const int j = s.activeRow(i);
    res += s.multiplier(i) * s.activeSide(i) * r.N.col(j);
    uMax = std::max(uMax, std::abs(s.multiplier(i)));
    k.dual = std::max(k.dual, -s.multiplier(i));
    const double v = r.c[j] + r.N.col(j).dot(z);
    const double bnd = s.activeSide(i) > 0 ? r.hi[j] : r.lo[j];
    k.active = std::max(k.active, std::abs(v - bnd) / std::max(1.0, std::abs(bnd)));
  }
  const double scale =
      std::max({1.0, H.cwiseAbs().maxCoeff() * z.cwiseAbs().maxCoeff(), g.cwiseAbs().maxCoeff(),
                uMax * (m > 0 ? r.N.cwiseAbs().maxCoeff() : 0.0)});
  k.stationarity = res.cwiseAbs().maxCoeff() / scale;
  k.dual /= std::max(1.0, uMax);
  for (int j = 0; j < m; ++j) {
    const double v = r.c[j] + r.N.col(j).dot(z);
    k.primal = std::max({k.primal, (r.lo[j] - v) / std::max(1.0, std::abs(r.lo[j])),
                         (v - r.hi[j]) / std::max(1.0, std::abs(r.hi[j]))});
  }
  return k;
}

TEST(DualQp, BoxOnADiagonalHessianIsTheClampedMinimum) {
  // Separable: z_i = clamp(−g_i / h_i, lo_i, hi_i), multiplier |h_i z_i + g_i| at an active bound.
  const int n = 6;
  Eigen::MatrixXd H = Eigen::VectorXd::LinSpaced(n, 1.0, 6.0).asDiagonal();
  Eigen::VectorXd g(n);
  g << 3, -8, 1, 20, -0.5, -30;
  const Rows r = box(n, -1.0, 2.0);
  DualQp s(n, n);
  ASSERT_EQ(solveDual(s, H, g, r), SolveStatus::kOptimal);
  Eigen::VectorXd expected(n);
  for (int i = 0; i < n; ++i) expected[i] = std::clamp(-g[i] / H(i, i), -1.0, 2.0);
  EXPECT_LE((s.z().head(n) - expected).cwiseAbs().maxCoeff(), 1e-14);
  // Rows 0 (−3 → −1), 1 (4 → 2), 3 (−5 → −1), 5 (5 → 2) are held; 2 and 4 are interior.
  ASSERT_EQ(s.numActive(), 4);
  for (int i = 0; i < s.numActive(); ++i) {
    const int j = s.activeRow(i);
    EXPECT_EQ(s.activeSide(i), expected[j] > 0 ? 1 : -1) << j;
    EXPECT_NEAR(s.multiplier(i), std::abs(H(j, j) * expected[j] + g[j]), 1e-13) << j;
  }
  // One addition per held row, no drop: the most violated row first never has to leave here.
  EXPECT_EQ(s.iterations(), 4);
}

TEST(DualQp, RandomProblemsAgainstIpoptAndTheirKktConditions) {
  // Feasible by construction, some rows tight at the known feasible point, equalities as l = u,
  // duplicated rows (degenerate active sets), sizes up to the cascade's (38 variables, 86 rows).
  std::mt19937_64 rng(20261213);
  int checked = 0, withDrops = 0;
  for (int trial = 0; trial < 300; ++trial) {
    RandomQpSpec spec;
    spec.n = 2 + trial % 37;
    spec.mE = 0;
    spec.mI = static_cast<int>(uniform(rng, 1, 2.3 * spec.n + 1));
    spec.rankH = spec.n;
    QpProblem p = randomQp(rng, spec);
    // A strictly convex Hessian of varied conditioning, H = G Gᵀ + δ I.
    p.H += std::pow(10.0, uniform(rng, -4.0, 0.0)) * Eigen::MatrixXd::Identity(spec.n, spec.n);
    if (trial % 4 == 0 && spec.mI >= 2) {  // a duplicated row
      p.C.row(spec.mI - 1) = p.C.row(0);
      p.l[spec.mI - 1] = p.l[0];
      p.u[spec.mI - 1] = p.u[0];
    }
    // Row values c + Nᵀz with an offset c (the cascade's values at the level's start): the
    // bounds move with it, so the problem and its solution are those of c = 0.
    Rows r;
    r.N = p.C.transpose();
    r.c = 5.0 * randomMatrix(rng, spec.mI, 1);
    r.lo = p.l + r.c;
    r.hi = p.u + r.c;
    r.tol = Eigen::VectorXd::Constant(spec.mI, 1e-10);
    DualQp s(spec.n, spec.mI);
    ASSERT_EQ(solveDual(s, p.H, p.g, r), SolveStatus::kOptimal) << trial;
    const KktResidual k = kktOf(s, p.H, p.g, r);
    EXPECT_LE(k.stationarity, 1e-9) << trial;
    EXPECT_LE(k.primal, 1e-9) << trial;
    EXPECT_LE(k.dual, 1e-12) << trial;
    EXPECT_LE(k.active, 1e-9) << trial;
    if (s.iterations() > s.numActive()) ++withDrops;
    if (trial % 3 == 0) {
      const OracleResult o = ipoptSolve(p);
      ASSERT_TRUE(o.ok) << trial;
      const Eigen::VectorXd z = s.z().head(spec.n);
      const double f = 0.5 * z.dot(p.H * z) + p.g.dot(z);
      EXPECT_LE(std::abs(f - o.objective), 1e-8 * std::max(1.0, std::abs(o.objective))) << trial;
      // Unique minimiser; Ipopt's own accuracy (tol 1e-12 on a scaled problem) bounds the match.
      EXPECT_LE((z - o.x).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, o.x.cwiseAbs().maxCoeff()))
          << trial;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 100);
  // The problems exercise the drop path (a row taken and released again).
  EXPECT_GT(withDrops, 10);
}

// The cascade's kind of problem: a least-squares objective of rank 12 in 38 variables made
// strictly convex by ε = 1e-8 of its largest diagonal entry (condition numbers up to about 4e9),
// 86 rows that z = 0 meets, tolerances relative to the rows' size. The KKT conditions hold to
// what that conditioning allows.
TEST(DualQp, IllConditionedLeastSquaresProblemsOfTheCascadesShape) {
  std::mt19937_64 rng(20261214);
  const int n = 38, m = 86, mB = 12;
  int optimal = 0, passedOrDropped = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::MatrixXd B = randomMatrix(rng, mB, n);
    Eigen::MatrixXd H = B.transpose() * B;
    H.diagonal().array() += 1e-8 * H.diagonal().maxCoeff();
    const Eigen::VectorXd d = 3.0 * randomMatrix(rng, mB, 1);
    const Eigen::VectorXd g = -(B.transpose() * d);
    Rows r;
    r.N = randomMatrix(rng, n, m);
    r.c = Eigen::VectorXd::Zero(m);
    r.lo.resize(m);
    r.hi.resize(m);
    r.tol.resize(m);
    for (int j = 0; j < m; ++j) {
      r.lo[j] = uniform(rng, 0.0, 1.0) < 0.2 ? -kInf : -uniform(rng, 0.0, 1.0);
      r.hi[j] = uniform(rng, 0.0, 1.0) < 0.2 ? kInf : uniform(rng, 0.0, 1.0);
      r.tol[j] = 1e-9 * std::max(1.0, r.N.col(j).norm());
    }
    DualQp s(n, m);
    ASSERT_EQ(solveDual(s, H, g, r), SolveStatus::kOptimal) << trial;
    ++optimal;
    passedOrDropped += s.iterations() > s.numActive();
    const KktResidual k = kktOf(s, H, g, r);
    EXPECT_LE(k.stationarity, 1e-7) << trial;
    EXPECT_LE(k.primal, 1e-8) << trial;
    EXPECT_LE(k.dual, 1e-12) << trial;
    EXPECT_LE(k.active, 1e-8) << trial;
  }
  EXPECT_EQ(optimal, 100);
  EXPECT_GT(passedOrDropped, 50);
}

TEST(DualQp, NonFiniteEntriesAndEmptyIntervalsAreBadInput) {
  const int n = 3;
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd g = Eigen::VectorXd::Ones(n);
  const Rows good = box(n, -1.0, 1.0);
  DualQp s(n, n);
  ASSERT_EQ(solveDual(s, H, g, good), SolveStatus::kOptimal);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd gBad = g;
  gBad[1] = nan;
  EXPECT_EQ(solveDual(s, H, gBad, good), SolveStatus::kBadInput) << "NaN in g";
  auto expectBad = [&](auto edit, const char* what) {
    Rows r = good;
    edit(r);
    EXPECT_EQ(solveDual(s, H, g, r), SolveStatus::kBadInput) << what;
  };
  expectBad([&](Rows& r) { r.N(2, 1) = nan; }, "NaN in N");
  expectBad([&](Rows& r) { r.N(0, 0) = kInf; }, "inf in N");
  expectBad([&](Rows& r) { r.c[2] = nan; }, "NaN in c");
  expectBad([&](Rows& r) { r.lo[1] = nan; }, "NaN lower bound");
  expectBad([&](Rows& r) { r.hi[0] = nan; }, "NaN upper bound");
  expectBad([&](Rows& r) { r.tol[0] = nan; }, "NaN tolerance");
  expectBad([&](Rows& r) { r.tol[0] = -1.0; }, "negative tolerance");
  expectBad([&](Rows& r) { r.lo[2] = 2.0; }, "lo > hi");
  expectBad([&](Rows& r) { r.lo[2] = kInf, r.hi[2] = kInf; }, "lo = +inf");
  expectBad([&](Rows& r) { r.lo[2] = -kInf, r.hi[2] = -kInf; }, "hi = -inf");
}

TEST(DualQp, ContradictoryRowsAreInfeasible) {
  // z₀ ≥ 1 and 2 z₀ ≤ 0 (parallel normals): the second cannot be met once the first holds.
  const int n = 2;
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  Rows r;
  r.N.resize(n, 2);
  r.N.col(0) << 1.0, 0.0;
  r.N.col(1) << 2.0, 0.0;
  r.c = Eigen::VectorXd::Zero(2);
  r.lo = Eigen::Vector2d(1.0, -kInf);
  r.hi = Eigen::Vector2d(kInf, 0.0);
  r.tol = Eigen::VectorXd::Constant(2, 1e-12);
  DualQp s(n, 2);
  EXPECT_EQ(solveDual(s, H, g, r), SolveStatus::kInfeasible);
  // A constant row (zero normal) outside its interval.
  r.N.setZero();
  r.c << 0.5, 0.0;
  r.lo << 1.0, -kInf;
  EXPECT_EQ(solveDual(s, H, g, r), SolveStatus::kInfeasible);
}

TEST(DualQp, ANonPositiveDefiniteHessianOrOversizeInputIsBadInput) {
  const int n = 3;
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n);
  H(2, 2) = 0.0;  // semi-definite
  Eigen::VectorXd g = Eigen::VectorXd::Ones(n);
  Rows r;
  r.N = Eigen::MatrixXd::Identity(n, 1);
  r.c = Eigen::VectorXd::Zero(1);
  r.lo = Eigen::VectorXd::Constant(1, -1.0);
  r.hi = Eigen::VectorXd::Constant(1, 1.0);
  r.tol = Eigen::VectorXd::Constant(1, 1e-12);
  DualQp s(n, 1);
  EXPECT_EQ(solveDual(s, H, g, r), SolveStatus::kBadInput);
  H(2, 2) = -1.0;  // indefinite
  EXPECT_EQ(solveDual(s, H, g, r), SolveStatus::kBadInput);
  H(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solveDual(s, H, g, r), SolveStatus::kBadInput);
  DualQp small(2, 1);
  H(2, 2) = 1.0;
  EXPECT_EQ(solveDual(small, H, g, r), SolveStatus::kBadInput);  // n above the capacity
}

TEST(DualQp, TheIterationLimitIsReported) {
  const int n = 6;
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Constant(n, -10.0);
  const Rows r = box(n, -1.0, 1.0);
  DualQp s(n, n);
  EXPECT_EQ(solveDual(s, H, g, r, 3), SolveStatus::kMaxIterations);
  EXPECT_EQ(s.iterations(), 3);
  EXPECT_EQ(solveDual(s, H, g, r, 6), SolveStatus::kOptimal);
}

}  // namespace
}  // namespace mocca::qp::test
