#pragma once
// Independent oracles for the qp tests: Ipopt (interior point, MUMPS) on a dense convex QP, and
// an Ipopt cascade for hierarchies that imposes each higher level's optimality as explicit linear
// constraints (an SVD row basis of the higher equality tasks; inequalities relaxed by slacks).

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

#include "mocca/qp/hqp_problem.hpp"
#include "mocca/qp/qp_solver.hpp"
#include "mocca/testing/reference_cascade.hpp"

namespace mocca::qp::test {

using DenseQp = mocca::qp::QpProblem;  // xl / xu empty means unbounded

struct OracleResult {
  bool ok = false;
  Eigen::VectorXd x;
  double objective = 0.0;
};

class QpTnlp : public Ipopt::TNLP {
 public:
  explicit QpTnlp(const DenseQp& qp) : qp_(qp) {}
  OracleResult result;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<int>(qp_.g.size());
    m = static_cast<int>(qp_.A.rows() + qp_.C.rows());
    nnz_jac = m * n;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  static double clip(double v) { return std::max(-1e20, std::min(1e20, v)); }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (int i = 0; i < n; ++i) {
      xl[i] = qp_.xl.size() ? clip(qp_.xl[i]) : -1e20;
      xu[i] = qp_.xu.size() ? clip(qp_.xu[i]) : 1e20;
    }
    const int mE = static_cast<int>(qp_.A.rows());
    for (int i = 0; i < mE; ++i) gl[i] = gu[i] = qp_.b[i];
    for (int i = mE; i < m; ++i) {
      gl[i] = clip(qp_.l[i - mE]);
      gu[i] = clip(qp_.u[i - mE]);
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    for (int i = 0; i < n; ++i) {
      const double lo = qp_.xl.size() ? qp_.xl[i] : -1e20;
      const double hi = qp_.xu.size() ? qp_.xu[i] : 1e20;
      const bool fl = lo > -1e19, fh = hi < 1e19;
      x[i] = fl && fh ? 0.5 * (lo + hi) : fl ? lo + 1.0 : fh ? hi - 1.0 : 0.0;
    }
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    Eigen::Map<const Eigen::VectorXd> X(x, n);
    f = 0.5 * X.dot(qp_.H * X) + qp_.g.dot(X);
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* gf) override {
    Eigen::Map<const Eigen::VectorXd> X(x, n);
    Eigen::Map<Eigen::VectorXd>(gf, n) = qp_.H * X + qp_.g;
    return true;
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* gv) override {
    Eigen::Map<const Eigen::VectorXd> X(x, n);
    const int mE = static_cast<int>(qp_.A.rows());
    if (mE) Eigen::Map<Eigen::VectorXd>(gv, mE) = qp_.A * X;
    if (m > mE) Eigen::Map<Eigen::VectorXd>(gv + mE, m - mE) = qp_.C * X;
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    const int mE = static_cast<int>(qp_.A.rows());
    int k = 0;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j, ++k) {
        if (values)
          values[k] = i < mE ? qp_.A(i, j) : qp_.C(i - mE, j);
        else {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
    return true;
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number obj, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    int k = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j, ++k) {
        if (values)
          values[k] = obj * qp_.H(i, j);
        else {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result.ok = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    result.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    result.objective = obj;
  }

 private:
  const DenseQp& qp_;
};

/// Solves a dense convex QP with Ipopt (bound_relax_factor 0, tol 1e-12, print_level 0).
inline OracleResult ipoptSolve(const DenseQp& qp) {
  Ipopt::SmartPtr<QpTnlp> nlp = new QpTnlp(qp);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-12);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetNumericValue("acceptable_tol", 1e-10);
  app->Options()->SetIntegerValue("max_iter", 3000);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  if (app->Initialize() != Ipopt::Solve_Succeeded) return {};
  app->OptimizeTNLP(nlp);
  return nlp->result;
}

/// The level objective is the library's definition (docs/qp.md), one function for both oracles;
/// the Ipopt cascade below encodes it independently in its QP (slack weights wC / ‖C‖²).
using mocca::qp::levelObjective;

/// The oracle cascade: per-level optimal objectives (and the last x). Level k is the QP over
/// (x, w) minimising the level objective, with Q x = Q x_{k−1} for an orthonormal (SVD) basis Q
/// of the higher equality rows and higher inequality rows relaxed by their optimal slacks.
struct CascadeOracle {
  bool ok = true;
  std::vector<double> objectives;
  Eigen::VectorXd x;
};

inline CascadeOracle ipoptCascade(const HqpProblem& p) {
  const int n = p.n;
  CascadeOracle out;
  Eigen::MatrixXd eqRows(0, n);
  Eigen::MatrixXd hardC(0, n);
  Eigen::VectorXd hardL(0), hardU(0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (const HqpLevel& L : p.levels) {
    const int mA = static_cast<int>(L.A.rows()), mC = static_cast<int>(L.C.rows());
    const int nz = n + mC;
    DenseQp qp;
    qp.H = Eigen::MatrixXd::Zero(nz, nz);
    qp.g = Eigen::VectorXd::Zero(nz);
    Eigen::VectorXd wA = L.wA.size() ? L.wA : Eigen::VectorXd::Ones(mA);
    Eigen::VectorXd wC = L.wC.size() ? L.wC : Eigen::VectorXd::Ones(mC);
    if (mA) {
      qp.H.topLeftCorner(n, n) = L.A.transpose() * wA.asDiagonal() * L.A;
      qp.g.head(n) = -L.A.transpose() * wA.asDiagonal() * L.b;
    }
    for (int i = 0; i < mC; ++i) {
      const double cn = L.C.row(i).norm();
      qp.H(n + i, n + i) = wC[i] / (cn > 0.0 ? cn * cn : 1.0);
    }
    // Higher equality tasks keep their values: an orthonormal basis of their row space.
    Eigen::MatrixXd Q(0, nz);
    if (eqRows.rows() > 0) {
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(eqRows, Eigen::ComputeFullV);
      const double s0 = svd.singularValues().size() ? svd.singularValues()[0] : 0.0;
      int rank = 0;
      for (int i = 0; i < svd.singularValues().size(); ++i)
        if (svd.singularValues()[i] > 1e-10 * s0) ++rank;
      Q = Eigen::MatrixXd::Zero(rank, nz);
      Q.leftCols(n) = svd.matrixV().leftCols(rank).transpose();
    }
    qp.A = Q;
    qp.b = Q.leftCols(n) * x;
    qp.C = Eigen::MatrixXd::Zero(hardC.rows() + mC, nz);
    qp.l.resize(hardC.rows() + mC);
    qp.u.resize(hardC.rows() + mC);
    qp.C.topLeftCorner(hardC.rows(), n) = hardC;
    qp.l.head(hardC.rows()) = hardL;
    qp.u.head(hardC.rows()) = hardU;
    if (mC) {
      qp.C.bottomLeftCorner(mC, n) = L.C;
      qp.C.bottomRightCorner(mC, mC) = -Eigen::MatrixXd::Identity(mC, mC);
      qp.l.tail(mC) = L.l;
      qp.u.tail(mC) = L.u;
    }
    OracleResult r = ipoptSolve(qp);
    if (!r.ok || r.x.size() != nz) {  // no point to carry down
      out.ok = false;
      return out;
    }
    x = r.x.head(n);
    out.objectives.push_back(levelObjective(L, x));
    // Carry this level down.
    Eigen::MatrixXd e2(eqRows.rows() + mA, n);
    e2 << eqRows, L.A;
    eqRows = e2;
    Eigen::MatrixXd c2(hardC.rows() + mC, n);
    c2 << hardC, L.C;
    Eigen::VectorXd l2(hardL.size() + mC), u2(hardU.size() + mC);
    Eigen::VectorXd w = r.x.tail(mC);
    l2 << hardL, L.l + w;
    u2 << hardU, L.u + w;
    // A zero row is a constant: its violation is what it is, and Ipopt's slack for it (≈ 1e-9,
    // not 0) would make the relaxed interval exclude that constant below.
    for (int i = 0; i < mC; ++i) {
      if (L.C.row(i).squaredNorm() == 0.0) {
        l2[hardL.size() + i] = -std::numeric_limits<double>::infinity();
        u2[hardU.size() + i] = std::numeric_limits<double>::infinity();
      }
    }
    hardC = c2;
    hardL = l2;
    hardU = u2;
  }
  out.x = x;
  return out;
}

}  // namespace mocca::qp::test
