#pragma once
// Random hierarchies for benchmarks and tests (seeded, reproducible on one machine).
//
// TalosLikeGenerator builds the inverse-dynamics hierarchy of a TALOS-sized humanoid in single
// support: x = [v̇ (38, rad/s² and m/s²); λ (12: two 6-D contact wrenches, N and N·m)], n = 50.
//   level 1  Newton–Euler (6 rows):         M_u v̇ − J_uᵀ λ = −h_u
//   level 2  stance contact (6 rows):       J_L v̇ = −J̇_L v   (kBalancing: and λ_R = 0, 12 rows)
//            + 86 inequality rows:          contact wrench cones of both feet (11 rows each; the
//                                           swing foot's normal force is bounded to 0;
//                                           kBalancing: its rows are zero), joint
//                                           torques M_a v̇ + h_a − J_aᵀ λ ∈ [−τmax, τmax] (32),
//                                           joint accelerations ∈ [−a_max, a_max] (32)
//   level 3  momentum (6) + swing foot (6): A_G v̇ = ḣ_des − Ȧ_G v,  J_R v̇ = a_des
//   level 4  posture (32 rows):             v̇_j = Kp (q_ref − q) − Kd v
//   level 5  force regularisation (12):     λ = λ_ref
// drift() moves every quantity by a small random walk, as the 1 kHz loop sees from one tick to
// the next. Two regimes:
//   kBalancing (default): the physics of a robot balancing on its left foot. The feet are rigid
//     bodies below the base (J's base block is the rigid transport to the foot point), the CoM
//     is over the stance sole, A_G is the base rows of M moved to the CoM (A_G = T_c M_u, Orin
//     and Goswami) and Ȧ_G v the same move of the base rows' velocity terms, so the momentum
//     rate A_G v̇ + Ȧ_G v is the contact wrench about the CoM minus gravity whenever the
//     Newton–Euler rows hold; the stance leg's bias carries the robot's weight (h_a =
//     J_aᵀ λ_static + τ_static). Momentum, swing and posture targets are those of a balancing
//     controller. As in the controller's own ticks (`mocca sim` on TALOS: 0 active rows in
//     balance, up to 12 under pushes and on one foot), few limit rows are active and every
//     level has freedom left.
//   kSaturated: session 1's generator, kept as a stress case. A_G, the foot lever arms and the
//     biases are independent random matrices, so the momentum and swing targets cannot be met
//     within the limits: ≈ 32 of the 86 rows are active at the momentum level's optimum, which
//     takes all the freedom (posture and force regularisation are skipped on every solve).

#include <cstdint>
#include <random>

#include "mocca/qp/hqp_problem.hpp"

namespace mocca::qp {

class TalosLikeGenerator {
 public:
  static constexpr int kNv = 38;
  static constexpr int kJoints = 32;
  static constexpr int kN = kNv + 12;

  enum class Regime { kBalancing, kSaturated };

  explicit TalosLikeGenerator(std::uint64_t seed, Regime regime = Regime::kBalancing);

  /// Draws a new random robot state (a "cold" problem) and writes the hierarchy into `problem`
  /// (resized on first use, same shape afterwards).
  void sample(HqpProblem& problem);
  /// Moves the current state by one tick of slow drift (relative size `rate` per tick) and
  /// rewrites `problem` in place (no reallocation when its shape is already right).
  void drift(HqpProblem& problem, double rate = 1e-3);

  /// Rows of each level: equality rows and inequality rows.
  static void shape(int& levels, int& eqRows, int& ineqRows);

  Regime regime() const { return regime_; }
  static constexpr double mass() { return 94.0; }  ///< kg
  /// kBalancing: the CoM and the left (stance) and right sole centres, in the base frame, m.
  const Eigen::Vector3d& com() const { return com_; }
  const Eigen::Vector3d& footPosition(int foot) const { return foot == 0 ? pL_ : pR_; }
  /// The momentum rows' drift term Ȧ_G v (level 3's b is ḣ_des − Ȧ_G v).
  Eigen::Matrix<double, 6, 1> momentumDrift() const;
  /// ḣ_des, the momentum rate level 3 asks for.
  const Eigen::VectorXd& momentumRateTarget() const { return hdes_; }
  /// kBalancing: the body's spatial inertia about the base origin, [m I, −m[c]×; m[c]×,
  /// I_c − m[c]×[c]×] ([linear; angular]). M's base block is this plus the random couplings'
  /// positive semi-definite share (G Gᵀ, ≈ 2 kg on the diagonal) at sample(); drift() then
  /// perturbs M as a whole.
  Eigen::Matrix<double, 6, 6> baseInertia() const;

 private:
  void write(HqpProblem& problem) const;
  void sampleBalancing();
  /// J̇_L v, ḣ_des, a_des, the posture targets (× postureScale) and the joint limits.
  void sampleTargetsAndLimits(double postureScale);
  void perturb(Eigen::Vector3d& v, double scale);
  /// J's base block ← the rigid transport of the base's twist to the point p (base frame).
  static void setTransport(Eigen::MatrixXd& J, const Eigen::Vector3d& p);
  /// kBalancing: T_c, which moves a base-frame momentum or wrench [linear; angular] to the CoM.
  Eigen::Matrix<double, 6, 6> toCom() const;
  double gauss() { return normal_(rng_); }
  void perturb(Eigen::MatrixXd& m, double scale);
  void perturb(Eigen::VectorXd& v, double scale);

  Regime regime_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  // State: mass matrix, bias, Jacobians, targets.
  Eigen::MatrixXd M_, Jl_, Jr_, Ag_;
  Eigen::VectorXd h_, jdvL_, hdes_, ades_, postureRef_, lambdaRef_, tauMax_, accMax_;
  // kBalancing: geometry, the base rows' velocity terms and the joints' static torques.
  Eigen::Vector3d com_ = Eigen::Vector3d::Zero(), pL_ = Eigen::Vector3d::Zero(),
                  pR_ = Eigen::Vector3d::Zero(), Ic_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd hcor_, tauStatic_;
  double mu_ = 0.7, halfX_ = 0.10, halfY_ = 0.06, fzMax_ = 2500.0;
};

/// A random hierarchy full of degeneracy, for tests and `mocca qp fuzz`: `levels` levels on n
/// variables; every level but the last has 2 … 2n + 1 inequality rows, half of them drawn and
/// the rest sums or differences of those (duplicates, opposite rows with disjoint ranges:
/// unsatisfiable, least violation); 20 % of the rows one-sided, 20 % off-centre; every level
/// has equality rows (the first 0 or 1, the others 1 … n), the last a multiple of the first
/// half the time (redundant). `sparseRows`: 30 % of the drawn inequality rows are unit rows and
/// 40 % of the equality rows have one or two non-zeros (the solver's sparse paths).
HqpProblem degenerateHierarchy(std::mt19937_64& rng, int n, int levels, bool sparseRows = false);

}  // namespace mocca::qp
