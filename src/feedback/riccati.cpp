#include "mocca/feedback/riccati.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "mocca/common/check.hpp"

namespace mocca::feedback {

Eigen::MatrixXd riccatiResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& S,
                                const Eigen::MatrixXd& Q, const Eigen::MatrixXd& P) {
  return A.transpose() * P + P * A - P * S * P + Q;
}

namespace {

// One Newton step on the CARE: with A_c = A − S P, solve A_cᵀ X + X A_c = −Res(P) (Kronecker
// form, n² unknowns: small n only) and return P + X.
Eigen::MatrixXd newtonStep(const Eigen::MatrixXd& A, const Eigen::MatrixXd& S,
                           const Eigen::MatrixXd& Q, const Eigen::MatrixXd& P) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd Ac = A - S * P;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  // vec(Acᵀ X + X Ac) = (I ⊗ Acᵀ + Acᵀ ⊗ I) vec(X)
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      L.block(j * n, i * n, n, n) += Ac(i, j) * I;  // Acᵀ ⊗ I
    }
    L.block(j * n, j * n, n, n) += Ac.transpose();  // I ⊗ Acᵀ
  }
  const Eigen::MatrixXd R = riccatiResidual(A, S, Q, P);
  const Eigen::VectorXd x =
      L.partialPivLu().solve(-Eigen::Map<const Eigen::VectorXd>(R.data(), n * n));
  Eigen::MatrixXd X = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  Eigen::MatrixXd Pn = P + 0.5 * (X + X.transpose());
  return Pn;
}

double relativeResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& S,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& P) {
  return riccatiResidual(A, S, Q, P).norm() / (Q.norm() + P.norm());
}

}  // namespace

CareResult solveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& S, const Eigen::MatrixXd& Q,
                     double tol, int max_iterations) {
  const Eigen::Index n = A.rows();
  checkSize("feedback::solveCare", "A's columns (A is n x n)", A.cols(), n);
  checkSize("feedback::solveCare", "S's rows (n)", S.rows(), n);
  checkSize("feedback::solveCare", "S's columns (n)", S.cols(), n);
  checkSize("feedback::solveCare", "Q's rows (n)", Q.rows(), n);
  checkSize("feedback::solveCare", "Q's columns (n)", Q.cols(), n);
  CareResult out;
  Eigen::MatrixXd Z(2 * n, 2 * n);
  Z << A, -S, -Q, -A.transpose();
  const double dim = static_cast<double>(2 * n);
  bool done = false;
  for (int k = 0; k < max_iterations && !done; ++k) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Z);
    const Eigen::MatrixXd& U = lu.matrixLU();
    double log_det = 0.0;
    for (Eigen::Index i = 0; i < 2 * n; ++i) log_det += std::log(std::abs(U(i, i)));
    if (!std::isfinite(log_det)) return out;  // singular: eigenvalue at 0
    const double c = std::exp(log_det / dim);
    const Eigen::MatrixXd Zn = 0.5 * (Z / c + c * lu.inverse());
    const double change = (Zn - Z).lpNorm<1>() / Zn.lpNorm<1>();
    Z = Zn;
    out.iterations = k + 1;
    done = change <= tol;
    if (!Z.allFinite()) return out;
  }
  if (!done) return out;
  // (sign(H) + I) [I; P] = 0  ⇒  [W12; W22 + I] P = −[W11 + I; W21].
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + I;
  rhs << -(Z.topLeftCorner(n, n) + I), -Z.bottomLeftCorner(n, n);
  Eigen::MatrixXd P = lhs.colPivHouseholderQr().solve(rhs);
  P = 0.5 * (P + P.transpose());
  if (!P.allFinite()) return out;
  double res = relativeResidual(A, S, Q, P);
  for (int k = 0; k < 2 && res > 1e-14 && n <= 12; ++k) {
    const Eigen::MatrixXd Pn = newtonStep(A, S, Q, P);
    const double rn = relativeResidual(A, S, Q, Pn);
    if (!(rn < res)) break;
    P = Pn;
    res = rn;
  }
  out.P = P;
  out.residual = res;
  // The solution must satisfy the equation and stabilise: A − S P Hurwitz.
  const double spectral_abscissa =
      Eigen::EigenSolver<Eigen::MatrixXd>(A - S * P, false).eigenvalues().real().maxCoeff();
  out.converged = std::isfinite(res) && res < 1e-6 && spectral_abscissa < 0.0;
  return out;
}

}  // namespace mocca::feedback
