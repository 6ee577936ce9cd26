#pragma once
// Random but realistic hierarchies for benchmarks and tests (seeded, reproducible on one machine).
//
// TalosLikeGenerator builds the inverse-dynamics hierarchy of a TALOS-sized humanoid in single
// support: x = [v̇ (38, rad/s² and m/s²); λ (12: two 6-D contact wrenches, N and N·m)], n = 50.
//   level 1  Newton–Euler (6 rows):         M_u v̇ − J_uᵀ λ = −h_u
//   level 2  stance contact (6 rows):       J_L v̇ = −J̇_L v
//            + 86 inequality rows:          contact wrench cones of both feet (11 rows each; the
//                                           swing foot's normal force is bounded to 0), joint
//                                           torques M_a v̇ + h_a − J_aᵀ λ ∈ [−τmax, τmax] (32),
//                                           joint accelerations ∈ [−a_max, a_max] (32)
//   level 3  momentum (6) + swing foot (6): A_G v̇ = ḣ_des − Ȧ_G v,  J_R v̇ = a_des
//   level 4  posture (32 rows):             v̇_j = Kp (q_ref − q) − Kd v
//   level 5  force regularisation (12):     λ = λ_ref
// The matrices are random with the magnitudes of the real robot (94 kg); drift() moves every
// quantity by a small random walk, as the 1 kHz loop sees from one tick to the next.

#include <cstdint>
#include <random>

#include "mocca/qp/hqp_problem.hpp"

namespace mocca::qp {

class TalosLikeGenerator {
 public:
  static constexpr int kNv = 38;
  static constexpr int kJoints = 32;
  static constexpr int kN = kNv + 12;

  explicit TalosLikeGenerator(std::uint64_t seed);

  /// Draws a new random robot state (a "cold" problem) and writes the hierarchy into `problem`
  /// (resized on first use, same shape afterwards).
  void sample(HqpProblem& problem);
  /// Moves the current state by one tick of slow drift (relative size `rate` per tick) and
  /// rewrites `problem` in place (no reallocation when its shape is already right).
  void drift(HqpProblem& problem, double rate = 1e-3);

  /// Rows of each level: equality rows and inequality rows.
  static void shape(int& levels, int& eqRows, int& ineqRows);

 private:
  void write(HqpProblem& problem) const;
  double gauss() { return normal_(rng_); }
  void perturb(Eigen::MatrixXd& m, double scale);
  void perturb(Eigen::VectorXd& v, double scale);

  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  // State: mass matrix, bias, Jacobians, targets.
  Eigen::MatrixXd M_, Jl_, Jr_, Ag_;
  Eigen::VectorXd h_, jdvL_, hdes_, ades_, postureRef_, lambdaRef_, tauMax_, accMax_;
  double mu_ = 0.7, halfX_ = 0.10, halfY_ = 0.06, fzMax_ = 2500.0;
};

}  // namespace mocca::qp
