// Dense QP solver: closed forms, an exhaustive active-set oracle on small strictly convex
// problems, Ipopt on rank-deficient and redundant ones, infeasible/unbounded detection, bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "ipopt_oracle.hpp"
#include "kkt.hpp"
#include "mocca/qp/qp_solver.hpp"
#include "random_qp.hpp"

namespace mocca::qp::test {
namespace {

// Relative tolerance of the KKT residuals and of objective comparisons: the 1e-8.
constexpr double kTol = 1e-8;

void expectKkt(const QpProblem& p, const QpResult& r, const char* what) {
  const Kkt k = kkt(p, r);
  EXPECT_LE(k.stationarity, kTol) << what;
  EXPECT_LE(k.primal, kTol) << what;
  EXPECT_LE(k.dual, kTol) << what;
  EXPECT_LE(k.complementarity, kTol) << what;
}

TEST(QpSolver, UnconstrainedClosedForm) {
  QpProblem p;
  p.H = Eigen::Matrix3d{{4, 1, 0}, {1, 3, 1}, {0, 1, 2}};
  p.g = Eigen::Vector3d(1, -2, 3);
  p.A.resize(0, 3);
  p.C.resize(0, 3);
  QpSolver s(3, 0, 0);
  const QpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  const Eigen::Vector3d expected = -p.H.ldlt().solve(p.g);
  // Machine precision on a well-conditioned 3×3 system.
  EXPECT_LE((r.x - expected).norm(), 1e-12);
  EXPECT_NEAR(r.objective, objective(p, expected), 1e-12);
}

TEST(QpSolver, EqualityConstrainedClosedForm) {
  // min ½‖x‖² s.t. a·x = 1: x = a / ‖a‖², y = 1/‖a‖².
  QpProblem p;
  p.H = Eigen::Matrix3d::Identity();
  p.g = Eigen::Vector3d::Zero();
  p.A = Eigen::RowVector3d(1, 2, 2);
  p.b = Eigen::VectorXd::Constant(1, 1.0);
  p.C.resize(0, 3);
  QpSolver s(3, 1, 0);
  const QpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_LE((r.x - Eigen::Vector3d(1, 2, 2) / 9.0).norm(), 1e-14);
  EXPECT_NEAR(r.y[0], 1.0 / 9.0, 1e-14);
}

TEST(QpSolver, BoxConstrainedDiagonalClosedForm) {
  // Separable: x_i = clamp(−g_i / h_i, xl_i, xu_i); multipliers h x + g at active bounds.
  const int n = 6;
  QpProblem p;
  Eigen::VectorXd h(n), g(n);
  h << 1, 2, 3, 4, 5, 6;
  g << -5, 3, 0.5, -0.2, 10, -12;
  p.H = h.asDiagonal();
  p.g = g;
  p.A.resize(0, n);
  p.C.resize(0, n);
  p.xl = Eigen::VectorXd::Constant(n, -1.0);
  p.xu = Eigen::VectorXd::Constant(n, 1.0);
  QpSolver s(n, 0, 0);
  const QpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  for (int i = 0; i < n; ++i) {
    const double xi = std::clamp(-g[i] / h[i], -1.0, 1.0);
    EXPECT_NEAR(r.x[i], xi, 1e-14) << i;
    EXPECT_NEAR(r.lambdaX[i], h[i] * xi + g[i], 1e-13) << i;
    EXPECT_EQ(r.activeX[i], xi == 1.0 ? 1 : xi == -1.0 ? -1 : 0) << i;
  }
}

TEST(QpSolver, RankDeficientHessianMinimalNorm) {
  // H = e1 e1ᵀ, g = −e1: every x with x1 = 1 is optimal; the least-norm one is e1.
  QpProblem p;
  p.H = Eigen::Matrix3d::Zero();
  p.H(0, 0) = 1.0;
  p.g = Eigen::Vector3d(-1, 0, 0);
  p.A.resize(0, 3);
  p.C = Eigen::RowVector3d(0, 1, 1);
  p.l = Eigen::VectorXd::Constant(1, 2.0);
  p.u = Eigen::VectorXd::Constant(1, kInf);
  QpSolver s(3, 0, 1);
  const QpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_EQ(r.rankH, 1);
  // Least norm on x2 + x3 ≥ 2: x2 = x3 = 1.
  EXPECT_LE((r.x - Eigen::Vector3d(1, 1, 1)).norm(), 1e-13);
  EXPECT_NEAR(r.objective, -0.5, 1e-14);
}

// Exhaustive enumeration: for each choice of active bounds, the equality-constrained minimiser
// (unique: H positive definite); the best primal-feasible one is the optimum.
double enumerate(const QpProblem& p, Eigen::VectorXd& best) {
  const int n = static_cast<int>(p.g.size());
  const int mE = static_cast<int>(p.A.rows()), mI = static_cast<int>(p.C.rows());
  Eigen::MatrixXd R(mI + n, n);
  Eigen::VectorXd lo(mI + n), hi(mI + n);
  R << p.C, Eigen::MatrixXd::Identity(n, n);
  lo << p.l, (p.xl.size() ? p.xl : Eigen::VectorXd::Constant(n, -kInf));
  hi << p.u, (p.xu.size() ? p.xu : Eigen::VectorXd::Constant(n, kInf));
  std::vector<int> rows;
  for (int i = 0; i < R.rows(); ++i)
    if (std::isfinite(lo[i]) || std::isfinite(hi[i])) rows.push_back(i);
  const int m = static_cast<int>(rows.size());
  long combos = 1;
  for (int i = 0; i < m; ++i) combos *= 3;
  double bestF = kInf;
  std::vector<int> choice(m);
  for (long c = 0; c < combos; ++c) {
    long v = c;
    int na = 0;
    bool skip = false;
    for (int i = 0; i < m; ++i) {
      choice[i] = static_cast<int>(v % 3);
      v /= 3;
      if (choice[i] == 1 && !std::isfinite(lo[rows[i]])) skip = true;
      if (choice[i] == 2 && (!std::isfinite(hi[rows[i]]) || lo[rows[i]] == hi[rows[i]]))
        skip = true;
      na += choice[i] != 0;
    }
    if (skip || na > n) continue;
    Eigen::MatrixXd E(mE + na, n);
    Eigen::VectorXd e(mE + na);
    E.topRows(mE) = p.A;
    e.head(mE) = p.b;
    int k = mE;
    for (int i = 0; i < m; ++i)
      if (choice[i]) {
        E.row(k) = R.row(rows[i]);
        e[k++] = choice[i] == 1 ? lo[rows[i]] : hi[rows[i]];
      }
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
    K.topLeftCorner(n, n) = p.H;
    K.topRightCorner(n, k) = E.transpose();
    K.bottomLeftCorner(k, n) = E;
    Eigen::VectorXd rhs(n + k);
    rhs << -p.g, e;
    const Eigen::VectorXd sol = K.completeOrthogonalDecomposition().solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    if (k > 0 && (E * x - e).cwiseAbs().maxCoeff() > 1e-9) continue;  // inconsistent active set
    const Eigen::VectorXd rx = R * x;
    bool feasible = true;
    for (int i = 0; i < R.rows() && feasible; ++i)
      feasible = rx[i] >= lo[i] - 1e-9 && rx[i] <= hi[i] + 1e-9;
    if (!feasible) continue;
    const double f = objective(p, x);
    if (f < bestF) {
      bestF = f;
      best = x;
    }
  }
  return bestF;
}

TEST(QpSolver, RandomStrictlyConvexAgainstEnumeration) {
  std::mt19937_64 rng(20261212);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    RandomQpSpec spec;
    spec.n = 2 + trial % 5;
    spec.mE = static_cast<int>(uniform(rng, 0, std::min(spec.n - 1, 3) + 0.999));
    spec.bounds = trial % 3 == 0;
    // At most 6 bounded rows in all (3⁶ active sets to enumerate).
    const int maxRows = std::max(0, spec.bounds ? 6 - spec.n : 6);
    spec.mI = static_cast<int>(uniform(rng, 0, maxRows + 0.999));
    spec.rankH = spec.n;
    spec.redundantEq = trial % 4 == 1;
    const QpProblem p = randomQp(rng, spec);
    QpSolver s(spec.n, spec.mE, spec.mI);
    const QpResult& r = s.solve(p);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << "trial " << trial;
    Eigen::VectorXd xe;
    const double fe = enumerate(p, xe);
    ASSERT_TRUE(std::isfinite(fe))
        << "trial " << trial << "\nH\n"
        << p.H << "\ng " << p.g.transpose() << "\nA\n"
        << p.A << "\nb " << p.b.transpose() << "\nC\n"
        << p.C << "\nl " << p.l.transpose() << "\nu " << p.u.transpose() << "\nxl "
        << p.xl.transpose() << "\nxu " << p.xu.transpose() << "\nx " << r.x.transpose();
    const double scale = std::max(1.0, std::abs(fe));
    EXPECT_LE(std::abs(r.objective - fe), kTol * scale) << "trial " << trial;
    // H positive definite: the minimiser is unique, compare x too (conditioning of random
    // 2..6-dimensional problems keeps it within 1e-6 relative).
    EXPECT_LE((r.x - xe).norm(), 1e-6 * std::max(1.0, xe.norm())) << "trial " << trial;
    expectKkt(p, r, "enumeration");
    ++checked;
  }
  EXPECT_EQ(checked, 2000);
}

TEST(QpSolver, RandomRankDeficientAgainstIpopt) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 120; ++trial) {
    RandomQpSpec spec;
    spec.n = 4 + trial % 9;
    spec.mE = static_cast<int>(uniform(rng, 0, 3.999));
    spec.mI = static_cast<int>(uniform(rng, 0, 2.0 * spec.n));
    spec.rankH = static_cast<int>(uniform(rng, 0, spec.n + 0.999));
    spec.bounds = true;
    spec.redundantEq = trial % 2 == 0;
    const QpProblem p = randomQp(rng, spec);
    QpSolver s(spec.n, spec.mE, spec.mI);
    const QpResult& r = s.solve(p);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << "trial " << trial;
    expectKkt(p, r, "ipopt");
    // Ipopt needs independent equality rows (its KKT matrix is singular otherwise): give it the
    // same feasible set without the redundant row, which is consistent by construction.
    QpProblem po = p;
    if (spec.redundantEq && spec.mE >= 2) {
      po.A = p.A.topRows(spec.mE - 1);
      po.b = p.b.head(spec.mE - 1);
    }
    const OracleResult o = ipoptSolve(po);
    ASSERT_TRUE(o.ok) << "trial " << trial;
    // Ipopt converges to tol 1e-12 on the scaled KKT conditions: objectives agree to 1e-8.
    EXPECT_LE(std::abs(r.objective - o.objective), kTol * std::max(1.0, std::abs(o.objective)))
        << "trial " << trial << " rankH " << spec.rankH << " mocca " << r.objective << " ipopt "
        << o.objective << " viol " << r.violation;
  }
}

TEST(QpSolver, DetectsInfeasible) {
  // x1 + x2 = 3 and x ≤ 1: no common point.
  QpProblem p;
  p.H = Eigen::Matrix2d::Identity();
  p.g = Eigen::Vector2d::Zero();
  p.A = Eigen::RowVector2d(1, 1);
  p.b = Eigen::VectorXd::Constant(1, 3.0);
  p.C.resize(0, 2);
  p.xl = Eigen::Vector2d(-kInf, -kInf);
  p.xu = Eigen::Vector2d(1, 1);
  QpSolver s(2, 1, 0);
  const QpResult& r = s.solve(p);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_TRUE(r.x.allFinite());
  // Least-squares violation: x = (4/3, 4/3) splits the gap 1/3 + 1/3 + 1/3.
  EXPECT_LE((r.x - Eigen::Vector2d(4.0 / 3, 4.0 / 3)).norm(), 1e-12);
}

TEST(QpSolver, DetectsUnbounded) {
  QpProblem p;
  p.H = Eigen::Matrix2d::Zero();
  p.H(0, 0) = 1.0;
  p.g = Eigen::Vector2d(0, -1);  // decreases along +x2, nothing stops it
  p.A.resize(0, 2);
  p.C = Eigen::RowVector2d(1, -1);
  p.l = Eigen::VectorXd::Constant(1, -kInf);
  p.u = Eigen::VectorXd::Constant(1, 5.0);
  QpSolver s(2, 0, 1);
  EXPECT_EQ(s.solve(p).status, SolveStatus::kUnbounded);
  // A bound that stops the ray makes it optimal.
  p.xu = Eigen::Vector2d(kInf, 2.0);
  p.xl = Eigen::Vector2d(-kInf, -kInf);
  const QpResult& r = s.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.x[1], 2.0, 1e-14);
  EXPECT_NEAR(r.x[0], 0.0, 1e-14);
  expectKkt(p, r, "stopped ray");
}

TEST(QpSolver, BadInputGivesStatusNotNan) {
  auto good = [] {
    QpProblem p;
    p.H = Eigen::Matrix2d::Identity();
    p.g = Eigen::Vector2d(1, 1);
    p.A = Eigen::RowVector2d(1, 0);
    p.b = Eigen::VectorXd::Constant(1, 0.5);
    p.C = Eigen::RowVector2d(0, 1);
    p.l = Eigen::VectorXd::Constant(1, -1.0);
    p.u = Eigen::VectorXd::Constant(1, 1.0);
    return p;
  };
  QpSolver s(2, 1, 1);
  ASSERT_EQ(s.solve(good()).status, SolveStatus::kOptimal);
  std::vector<QpProblem> bad;
  bad.push_back(good()), bad.back().H(0, 1) = NAN;
  bad.push_back(good()), bad.back().g[0] = INFINITY;
  bad.push_back(good()), bad.back().A(0, 0) = NAN;
  bad.push_back(good()), bad.back().b[0] = NAN;
  bad.push_back(good()), bad.back().C(0, 1) = -INFINITY;
  bad.push_back(good()), bad.back().l[0] = NAN;
  bad.push_back(good()), bad.back().l[0] = 2.0;  // l > u
  bad.push_back(good()), bad.back().l[0] = INFINITY;
  bad.push_back(good()), bad.back().g.resize(3);
  bad.push_back(good()), bad.back().A.resize(1, 3);
  bad.push_back(good()), bad.back().b.resize(2);
  bad.push_back(good()), bad.back().u.resize(0);
  bad.push_back(good()), bad.back().H(0, 1) = 0.5;   // not symmetric
  bad.push_back(good()), bad.back().H(0, 0) = -1.0;  // not positive semi-definite
  bad.push_back(good()), bad.back().xl = Eigen::Vector2d(1, 0),
                         bad.back().xu = Eigen::Vector2d(0, 1);
  bad.push_back(good()), bad.back().xl = Eigen::Vector3d(0, 0, 0);
  bad.push_back(good()), bad.back().A = Eigen::Matrix2d::Identity(),
                         bad.back().b = Eigen::Vector2d(0, 0);  // too many rows
  for (size_t i = 0; i < bad.size(); ++i) {
    const QpResult& r = s.solve(bad[i]);
    EXPECT_EQ(r.status, SolveStatus::kBadInput) << "case " << i;
    EXPECT_TRUE(r.x.allFinite()) << "case " << i;
    EXPECT_STRNE(r.message, "") << "case " << i;
  }
  EXPECT_EQ(s.solve(good()).status, SolveStatus::kOptimal);  // recovers
}

TEST(QpSolver, WarmStartGivesSameSolutionInFewerIterations) {
  std::mt19937_64 rng(99);
  RandomQpSpec spec{12, 3, 20, 12, true, false};
  QpProblem p = randomQp(rng, spec);
  QpSolver cold(12, 3, 20), warm(12, 3, 20);
  warm.solve(p);
  int coldIt = 0, warmIt = 0;
  for (int t = 0; t < 50; ++t) {
    p.g += 0.01 * randomMatrix(rng, 12, 1);
    cold.resetWarmStart();
    const QpResult rc = cold.solve(p);
    const QpResult& rw = warm.solve(p);
    ASSERT_EQ(rc.status, SolveStatus::kOptimal);
    ASSERT_EQ(rw.status, SolveStatus::kOptimal);
    // Strictly convex: one minimiser, both must find it (to the conditioning of the problem).
    EXPECT_LE((rc.x - rw.x).norm(), 1e-9 * std::max(1.0, rc.x.norm()));
    coldIt += rc.iterations;
    warmIt += rw.iterations;
  }
  EXPECT_LT(warmIt, coldIt);
}

}  // namespace
}  // namespace mocca::qp::test
