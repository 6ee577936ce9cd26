#pragma once
// Whole-body tasks and constraints: each produces rows on x = [v̇; λ] — equality rows A x = b
// and/or inequality rows l ≤ C x ≤ u — with a fixed row count, so the hierarchy's shape never
// changes (inactive parts write zero rows, which the solver drops).

#include <memory>
#include <string>

#include "mocca/wbc/context.hpp"

namespace mocca::wbc {

using RowBlock = Eigen::Block<Eigen::MatrixXd>;
using VecBlock = Eigen::VectorBlock<Eigen::VectorXd>;

class Task {
 public:
  virtual ~Task() = default;
  virtual const char* type() const = 0;
  virtual int equalityRows(const Context& ctx) const {
    (void)ctx;
    return 0;
  }
  virtual int inequalityRows(const Context& ctx) const {
    (void)ctx;
    return 0;
  }
  /// Writes equality rows (A, b have equalityRows() rows, n columns) — zero-initialised.
  virtual void equalities(const Context& ctx, RowBlock A, VecBlock b) const {
    (void)ctx;
    (void)A;
    (void)b;
  }
  /// Writes inequality rows (C, l, u) — zero-initialised, l = −inf, u = +inf on entry.
  virtual void inequalities(const Context& ctx, RowBlock C, VecBlock l, VecBlock u) const {
    (void)ctx;
    (void)C;
    (void)l;
    (void)u;
  }
  double weight = 1.0;
};

/// The unactuated rows of M v̇ + h = Sᵀτ + Jλ λ: M_u v̇ − Jλ_u λ = −h_u.
class NewtonEulerTask : public Task {
 public:
  const char* type() const override { return "newton_euler"; }
  int equalityRows(const Context& ctx) const override;
  void equalities(const Context& ctx, RowBlock A, VecBlock b) const override;
};

/// Active contacts: J_c v̇ + J̇_c v = A_S − Kd (V_c − V_S) − Kp e, e the sole's pose error from
/// its landing pose carried by the surface. Inactive contacts: λ_c = 0 (same six rows).
class ContactTask : public Task {
 public:
  const char* type() const override { return "contact"; }
  int equalityRows(const Context& ctx) const override;
  void equalities(const Context& ctx, RowBlock A, VecBlock b) const override;
  double kp = 100.0, kd = 20.0;
};

/// Contact wrench cones (Caron et al. 2015) on every contact, plus f_z ≤ max_normal_force.
class WrenchConeTask : public Task {
 public:
  explicit WrenchConeTask(int facets = 4) : facets(facets) {}
  const char* type() const override { return "wrench_cone"; }
  int inequalityRows(const Context& ctx) const override;
  void inequalities(const Context& ctx, RowBlock C, VecBlock l, VecBlock u) const override;
  int facets;
  /// `min_normal_fraction`: an active contact's normal force f_z ≥ this × m g / (active
  /// contacts), capped by the contact's max_normal_force (0: f_z ≥ 0 only).
  double min_normal_fraction = 0.0;
  /// A contact task at this level or above makes an inactive contact's λ_c = 0 an equality
  /// (the controller sets this): the inactive contact's cone rows are then zero rows. Otherwise
  /// its cone with f_z ≤ 0 is what keeps λ_c = 0.
  bool inactive_wrench_fixed = false;
};

/// |τ| ≤ τ_max with τ = M_a v̇ + h_a − Jλ_a λ.
class TorqueLimitTask : public Task {
 public:
  const char* type() const override { return "torque_limits"; }
  int inequalityRows(const Context& ctx) const override;
  void inequalities(const Context& ctx, RowBlock C, VecBlock l, VecBlock u) const override;
};

/// Joint position and velocity limits as viable acceleration bounds: the joint can always stop
/// before its position limit with deceleration max_deceleration, and stays under its velocity
/// limit.
class JointLimitTask : public Task {
 public:
  const char* type() const override { return "joint_limits"; }
  int inequalityRows(const Context& ctx) const override;
  void inequalities(const Context& ctx, RowBlock C, VecBlock l, VecBlock u) const override;
  double max_deceleration = 20.0;  ///< [rad/s²]
};

/// ḣ_G through the contact wrenches and gravity: Σ [R f; (p − r) × R f + R τ] = ḣ_des − [m g; 0].
/// posture_return k_r > 0 [1/s²] adds to the angular rows' target the angular momentum rate that
/// returns the free joints (those PostureTask::skip_constrained_chains keeps) to their posture:
/// κ̇_des + A_κ,free (k_r (q_ref − q)_free − d_r v_free), A_κ,free the columns of the centroidal
/// momentum matrix's angular rows for those joints [kg·m²/s], d_r = posture_return_damping [1/s].
/// With κ̇_des = −K_κ κ the angular rows then say κ̇ = −K_κ κ + A_κ (k_r Δq − d_r v): a hip strategy
/// may spend angular momentum, but at rest (κ = 0) the joints' posture error has no component that
/// the angular momentum sees, so the angular rows return the upper body instead of holding it
/// wherever the last push left it (docs/controller.md, "Angular momentum with a posture return").
class MomentumTask : public Task {
 public:
  const char* type() const override { return "momentum"; }
  int equalityRows(const Context& ctx) const override {
    (void)ctx;
    return 6;
  }
  void equalities(const Context& ctx, RowBlock A, VecBlock b) const override;
  Eigen::Matrix<double, 6, 1> axis_weights = Eigen::Matrix<double, 6, 1>::Ones();
  double posture_return = 0.0;          ///< k_r [1/s²]; 0: none
  double posture_return_damping = 0.0;  ///< d_r [1/s] (with k_r > 0)
  /// swing_damping K_s > 0 [1/s]: the angular rows leave out the angular momentum of the swing
  /// legs (the joints of the chains of inactive soles with a swing reference, as
  /// onConstrainedChain): κ̇ − A_κ,s v̇_s = κ̇_des + K_s A_κ,s v_s, so that with κ̇_des = −K_κ κ
  /// and K_s = K_κ the rows damp κ − A_κ,s v_s only. The swing leg's momentum is the motion
  /// layer's; without this the upper body cancels it, and the arms swing with the leg.
  double swing_damping = 0.0;
};

/// Whether actuated joint `a` (actuator order) lies on the chain from the base to a sole that is
/// active or has a swing reference, that chain having at most 6 actuated joints (the chains whose
/// joints the contact or swing task fixes: PostureTask::skip_constrained_chains).
bool onConstrainedChain(const Context& ctx, int a);
/// The same for the chains of inactive soles with a swing reference only.
bool onSwingChain(const Context& ctx, int a);

/// Inactive contacts with a swing reference: SE(3) PD + feed-forward on the sole frame.
class SwingFootTask : public Task {
 public:
  const char* type() const override { return "swing_foot"; }
  int equalityRows(const Context& ctx) const override;
  void equalities(const Context& ctx, RowBlock A, VecBlock b) const override;
  double kp = 400.0, kd = 40.0;
};

/// The base's angular acceleration: J_r v̇ + J̇_r v = Kp log(R_ref Rᵀ) + Kd (ω_ref − ω).
class BaseOrientationTask : public Task {
 public:
  const char* type() const override { return "base_orientation"; }
  int equalityRows(const Context& ctx) const override {
    (void)ctx;
    return 3;
  }
  void equalities(const Context& ctx, RowBlock A, VecBlock b) const override;
  double kp = 100.0, kd = 20.0;
};

/// Actuated joints: v̇_a = Kp (q_ref − q) − Kd v_a.
/// skip_constrained_chains: no row (a zero row) for a joint on the chain from the base to a sole
/// that is active or has a swing reference, if that chain has at most 6 actuated joints: the
/// contact or swing task and the base's motion fix those joints, and their posture errors (a
/// swinging leg is up to 1 rad from the standing posture) would otherwise be traded, through the
/// null space of the levels above, against the joints that are free (stepping stones: the torso
/// leant back to its joint limit in every swing; docs/controller.md "Posture of constrained legs").
class PostureTask : public Task {
 public:
  const char* type() const override { return "posture"; }
  int equalityRows(const Context& ctx) const override;
  void equalities(const Context& ctx, RowBlock A, VecBlock b) const override;
  double kp = 50.0, kd = 14.0;
  bool skip_constrained_chains = false;
};

/// λ towards a distribution: the reference's preferred wrench, else an even split of the
/// weight over the active contacts (f_z = m g / n_active, everything else 0).
///
/// load_weighting: the rows of an active contact's tangential force and torque (f_x, f_y, τ) are
/// scaled by √(s / f_c), s = m g / n_active the weight's share and f_c the contact's planned load
/// (the preferred f_z, else s), at least min_load_fraction · s; the f_z row keeps scale 1. The
/// level then minimises Σ_c Δf_z,c² + (s / f_c)(‖Δf_t,c‖² + ‖Δτ_c‖²): deviations from the
/// preferred wrench are weighed in CoP and friction-ratio terms (Δτ / f_z, Δf_t / f_z) rather than
/// in N·m alike. For a moment D that the levels above ask beyond the preferred wrenches of soles
/// with a common orientation, each sole takes Δτ_c = D f_c / Σ f (its CoP moves by D / Σ f, the
/// same for all), where unweighted rows give each sole D / n whatever its load
/// (docs/controller.md "Load-weighted force regularisation").
class ForceRegularisationTask : public Task {
 public:
  const char* type() const override { return "force_regularisation"; }
  int equalityRows(const Context& ctx) const override { return ctx.nlambda; }
  void equalities(const Context& ctx, RowBlock A, VecBlock b) const override;
  bool load_weighting = false;
  double min_load_fraction = 0.05;  ///< the least f_c, as a fraction of the share s (> 0)
};

}  // namespace mocca::wbc
