#include "mocca/testing/reference_cascade.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mocca/qp/qp_solver.hpp"

namespace mocca::qp {

double levelObjective(const HqpLevel& L, const Eigen::VectorXd& x) {
  double f = 0.0;
  for (Eigen::Index i = 0; i < L.A.rows(); ++i) {
    const double r = L.A.row(i).dot(x) - L.b[i];
    f += 0.5 * (L.wA.size() ? L.wA[i] : 1.0) * r * r;
  }
  for (Eigen::Index i = 0; i < L.C.rows(); ++i) {
    const double c = L.C.row(i).dot(x);
    const double cn = L.C.row(i).norm();
    const double w = (c - std::clamp(c, L.l[i], L.u[i])) / (cn > 0.0 ? cn : 1.0);
    f += 0.5 * (L.wC.size() ? L.wC[i] : 1.0) * w * w;
  }
  return f;
}

double lexicographicError(const HqpProblem& p, const Eigen::VectorXd& x,
                          const std::vector<double>& ref) {
  double e = 0.0;
  for (size_t k = 0; k < p.levels.size() && k < ref.size(); ++k)
    e = std::max(
        e, std::abs(levelObjective(p.levels[k], x) - ref[k]) / std::max(1.0, std::abs(ref[k])));
  return e;
}

ReferenceCascade solveReferenceCascade(const HqpProblem& p, const HqpOptions& options) {
  const int n = p.n;
  ReferenceCascade out;
  Eigen::MatrixXd eqRows(0, n), hardC(0, n);
  Eigen::VectorXd hardL(0), hardU(0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (const HqpLevel& L : p.levels) {
    const int mA = static_cast<int>(L.A.rows()), mC = static_cast<int>(L.C.rows());
    const int nz = n + mC, mH = static_cast<int>(hardC.rows());
    QpProblem q;
    q.H = Eigen::MatrixXd::Zero(nz, nz);
    q.g = Eigen::VectorXd::Zero(nz);
    const Eigen::VectorXd wA = L.wA.size() ? L.wA : Eigen::VectorXd::Ones(mA);
    const Eigen::VectorXd wC = L.wC.size() ? L.wC : Eigen::VectorXd::Ones(mC);
    if (mA) {
      q.H.topLeftCorner(n, n) = L.A.transpose() * wA.asDiagonal() * L.A;
      q.g.head(n) = -(L.A.transpose() * wA.asDiagonal() * L.b);
    }
    for (int i = 0; i < mC; ++i) {
      const double cn = L.C.row(i).norm();
      q.H(n + i, n + i) = wC[i] / (cn > 0.0 ? cn * cn : 1.0);
    }
    q.A = Eigen::MatrixXd::Zero(eqRows.rows(), nz);
    q.A.leftCols(n) = eqRows;
    q.b = eqRows * x;
    q.C = Eigen::MatrixXd::Zero(mH + mC, nz);
    q.l.resize(mH + mC);
    q.u.resize(mH + mC);
    q.C.topLeftCorner(mH, n) = hardC;
    q.l.head(mH) = hardL;
    q.u.head(mH) = hardU;
    if (mC) {
      q.C.bottomLeftCorner(mC, n) = L.C;
      q.C.bottomRightCorner(mC, mC) = -Eigen::MatrixXd::Identity(mC, mC);
      q.l.tail(mC) = L.l;
      q.u.tail(mC) = L.u;
    }
    // Its dense QPs are large (the level's slacks, every higher row) and degenerate: a cold
    // one of 124 variables and 195 rows took 859 iterations, beyond the solver's default limit
    // of 500 a level. The reference is not for the 1 kHz loop: 5 (n + m) iterations a stage.
    HqpOptions o = options;
    o.maxIterations = std::max(options.maxIterations, 5 * (nz + mH + mC));
    QpSolver solver(nz, static_cast<int>(q.A.rows()), static_cast<int>(q.C.rows()), o);
    const QpResult& r = solver.solve(q);
    if (r.status != SolveStatus::kOptimal && out.status == SolveStatus::kOptimal)
      out.status = r.status;
    x = r.x.head(n);
    out.objectives.push_back(levelObjective(L, x));
    const Eigen::VectorXd w = r.x.tail(mC);
    Eigen::MatrixXd e2(eqRows.rows() + mA, n);
    e2 << eqRows, L.A;
    eqRows = e2;
    Eigen::MatrixXd c2(mH + mC, n);
    c2 << hardC, L.C;
    Eigen::VectorXd l2(mH + mC), u2(mH + mC);
    l2 << hardL, L.l + w;
    u2 << hardU, L.u + w;
    hardC = c2;
    hardL = l2;
    hardU = u2;
  }
  out.x = x;
  return out;
}

}  // namespace mocca::qp
