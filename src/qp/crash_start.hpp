#pragma once
// The crash start of a cold solve (internal to mocca_qp; HqpOptions::crashStart, docs/qp.md
// "Crash start"): the weighted least-squares point of the equality tasks of every level stacked,
//
//   x₀ = argmin Σ_e w_e (a_e x − b_e)²,
//
// from the normal equations (sparse rows from their non-zeros, a ridge of 1e-10 of the largest
// diagonal entry, one Cholesky factorisation), taken when the inequality rows are violated less
// at x₀ than at x = 0 (Σⱼ dist(Cⱼx, [lⱼ, uⱼ]) / ‖Cⱼ‖, constant rows not counted). In an
// inverse-dynamics hierarchy x = 0 leads the first level's least-norm step to the robot in free
// fall; x₀ puts the weight on the stance foot where the force regularisation asks for it.
// Sized at construction; compute() does not allocate.

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace mocca::qp::detail {

class Cascade;

class CrashStart {
 public:
  /// n: the dimension of x.
  explicit CrashStart(int n);

  /// x₀ of the first mE equality rows staged in `rows` (their AeT, be, sqrtWe and sparsity
  /// records), judged on its first mI inequality rows (CiT, li, ui). True if it is taken: then
  /// point() is x₀. False when there is nothing to gain (no equality or inequality row, x = 0
  /// meets every inequality row), when the factorisation fails or x₀ is not finite, or when x₀
  /// violates the rows no less than 0. rowScratch: mI entries (C x₀ on return, when computed).
  bool compute(const Cascade& rows, int mE, int mI, double* rowScratch);
  /// x₀ of the last compute() that returned true (n entries).
  const Eigen::VectorXd& point() const { return point_; }

 private:
  int n_;
  Eigen::MatrixXd normalMatrix_;  // Σ w a aᵀ (lower triangle), plus the ridge
  Eigen::VectorXd point_;         // the right-hand side Σ w b a, then x₀
  Eigen::LLT<Eigen::MatrixXd> cholesky_;
};

}  // namespace mocca::qp::detail
