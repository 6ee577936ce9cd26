// Helpers shared by the hierarchical solver's tests (hqp_solver_test.cpp, hqp_warm_start_test.cpp,
// hqp_factorisation_test.cpp): building levels and solvers, random hierarchies, and the
// comparison of two optima.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>

#include "ipopt_oracle.hpp"
#include "mocca/qp/hqp_solver.hpp"
#include "mocca/testing/random_problems.hpp"
#include "random_qp.hpp"

namespace mocca::qp::test {

inline HqpSolver makeSolver(const HqpProblem& p, HqpOptions o = {}) {
  int mE = 0, mI = 0;
  for (const HqpLevel& L : p.levels) {
    mE += static_cast<int>(L.A.rows());
    mI += static_cast<int>(L.C.rows());
  }
  return HqpSolver(p.n, static_cast<int>(p.levels.size()), mE, mI, o);
}

inline HqpLevel level(Eigen::MatrixXd A, Eigen::VectorXd b, Eigen::MatrixXd C, Eigen::VectorXd l,
                      Eigen::VectorXd u) {
  HqpLevel L;
  L.A = std::move(A);
  L.b = std::move(b);
  L.C = std::move(C);
  L.l = std::move(l);
  L.u = std::move(u);
  return L;
}

inline Eigen::MatrixXd none(int n) { return Eigen::MatrixXd(0, n); }
inline Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<int>(v.size()));
  int i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

// lexicographicError (reference_cascade.hpp): the largest per-level objective difference,
// relative to max(1, |oracle|).

// A random hierarchy: conflicting equality tasks, sometimes rank-deficient or with duplicated
// rows, inequalities feasible at a random point, optionally an unsatisfiable pair at level 1.
inline HqpProblem randomHierarchy(std::mt19937_64& rng, int n, int levels, bool infeasibleTop,
                                  bool weights) {
  HqpProblem p;
  p.n = n;
  const Eigen::VectorXd x0 = randomMatrix(rng, n, 1);
  for (int k = 0; k < levels; ++k) {
    HqpLevel L;
    const int half_n = n / 2;  // ⌊n/2⌋ (integer): mA uniform in 0..⌊n/2⌋ + 1
    const int mA = static_cast<int>(uniform(rng, 0, static_cast<double>(half_n) + 1.999));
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

// Two solves of the same hierarchy reach the same optimum: the same status, per-level objectives
// to rounding (1e-9 relative) and, x being unique after the least-norm stage, the same x (1e-7
// of its size).
inline void expectSameOptimum(const HqpProblem& p, const HqpResult& a, const HqpResult& b,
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

using Regime = TalosLikeGenerator::Regime;
inline constexpr Regime kRegimes[] = {Regime::kSaturated, Regime::kBalancing};
inline std::string regimeName(Regime r) {
  return r == Regime::kSaturated ? "saturated" : "balancing";
}

}  // namespace mocca::qp::test
