#pragma once
// Seeded random problems for the qp tests: feasible by construction (a known point x0 meets every
// constraint, some of them exactly: degenerate), optionally with redundant equality rows and a
// rank-deficient Hessian (then bounded by box bounds on x so that the QP has a minimum).

#include <Eigen/Dense>
#include <limits>
#include <random>

#include "mocca/qp/hqp_problem.hpp"
#include "mocca/qp/qp_solver.hpp"

namespace mocca::qp::test {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct RandomQpSpec {
  int n = 5;
  int mE = 1;
  int mI = 3;
  int rankH = 5;             ///< rank of H (≤ n)
  bool bounds = false;       ///< box bounds on x (forced when rankH < n)
  bool redundantEq = false;  ///< last equality row is a combination of the others (consistent)
};

inline double uniform(std::mt19937_64& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

inline Eigen::MatrixXd randomMatrix(std::mt19937_64& rng, int rows, int cols) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = N(rng);
  return M;
}

inline QpProblem randomQp(std::mt19937_64& rng, const RandomQpSpec& s) {
  QpProblem p;
  const int n = s.n;
  const Eigen::VectorXd x0 = randomMatrix(rng, n, 1);
  const Eigen::MatrixXd G = randomMatrix(rng, n, s.rankH);
  p.H = G * G.transpose();
  p.H = 0.5 * (p.H + p.H.transpose()).eval();
  p.g = 3.0 * randomMatrix(rng, n, 1);
  p.A = randomMatrix(rng, s.mE, n);
  if (s.redundantEq && s.mE >= 2) p.A.row(s.mE - 1) = 0.7 * p.A.row(0) - 1.3 * p.A.row(s.mE - 2);
  p.b = p.A * x0;
  p.C = randomMatrix(rng, s.mI, n);
  p.l.resize(s.mI);
  p.u.resize(s.mI);
  for (int i = 0; i < s.mI; ++i) {
    const double c = p.C.row(i).dot(x0);
    const int kind = static_cast<int>(uniform(rng, 0.0, 5.0));
    const double a = uniform(rng, 0.0, 1.0) < 0.2 ? 0.0 : uniform(rng, 0.0, 1.5);
    const double b = uniform(rng, 0.0, 1.0) < 0.2 ? 0.0 : uniform(rng, 0.0, 1.5);
    p.l[i] = kind == 0 ? -kInf : c - a;
    p.u[i] = kind == 1 ? kInf : c + b;
    if (kind == 4 && uniform(rng, 0.0, 1.0) < 0.3) p.l[i] = p.u[i] = c;  // an equality as l = u
  }
  if (s.bounds || s.rankH < n) {
    p.xl.resize(n);
    p.xu.resize(n);
    for (int i = 0; i < n; ++i) {
      p.xl[i] = x0[i] - uniform(rng, 0.0, 2.0);
      p.xu[i] = x0[i] + uniform(rng, 0.0, 2.0);
    }
  }
  return p;
}

}  // namespace mocca::qp::test
