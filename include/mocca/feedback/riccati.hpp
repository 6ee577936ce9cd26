#pragma once
// Riccati equations of the LQR, for any size n:
//   continuous algebraic (CARE):  AᵀP + PA − P S P + Q = 0,  S = B R⁻¹ Bᵀ ⪰ 0, Q ⪰ 0,
//   differential (backwards):    −Ṗ = AᵀP + PA − P S P + Q.
// The CARE is solved by the matrix-sign-function iteration on the Hamiltonian
// H = [A −S; −Q −Aᵀ] with determinant scaling (Byers 1987; Gardiner & Laub 1986): sign(H) has the
// stable invariant subspace [I; P] as the null space of sign(H) + I, from which P follows by a
// least-squares solve; one or two Newton (Kleinman) steps then polish P to rounding.

#include <Eigen/Core>

namespace mocca::feedback {

struct CareResult {
  Eigen::MatrixXd P;       ///< the stabilising solution (symmetric), valid when converged
  bool converged = false;  ///< false: H has eigenvalues on (or too near) the imaginary axis
  int iterations = 0;      ///< sign iterations
  double residual = 0.0;   ///< ‖AᵀP + PA − PSP + Q‖_F / (‖Q‖_F + ‖P‖_F)
};

/// @param tol relative change of the sign iterate at which the iteration stops
/// @throws std::invalid_argument unless A, S and Q are all n x n
CareResult solveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& S, const Eigen::MatrixXd& Q,
                     double tol = 1e-12, int max_iterations = 100);

/// AᵀP + PA − P S P + Q (the CARE's residual; −Ṗ of the differential equation).
Eigen::MatrixXd riccatiResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& S,
                                const Eigen::MatrixXd& Q, const Eigen::MatrixXd& P);

}  // namespace mocca::feedback
