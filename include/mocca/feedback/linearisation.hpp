#pragma once
// Linearisation of Eq. 1 (m ṙ = l, l̇ = m g + Σ f_i, κ̇ = Σ τ_i + Σ (p_i − r) × f_i) about a
// planned point (x*, u*): x = (r, l, κ) ∈ R⁹, u = the active contact wrenches stacked in slot
// order, each in its sole frame at the sole centre (6 per surface [f; τ], 3 per point [f]).
//   A = ∂ẋ/∂x = [0 I/m 0; 0 0 0; [F*]× 0 0],   F* = Σ_i R_i f*_i (world),
//   B_i = ∂ẋ/∂u_i = [0 0; R_i 0; [p_i − r*]× R_i  R_i]  (point contacts: the force columns).
// ∂κ̇/∂r = [F*]× because ∂((p − r) × f)/∂r = [f]×. The LQR's input is the total wrench
// W = Σ G*_i u_i about the *planned* CoM r* (6-D whatever the contact set): then
// ẋ ≈ A x + [0; I₆] W, the A term survives (κ̇ = T + (r* − r) × F), and per-contact wrenches
// are recovered by the cost's weighted pseudo-inverse (docs/controller.md "Momentum feedback").

#include <Eigen/Core>
#include <vector>

#include "mocca/centroidal/momentum_trajectory.hpp"
#include "mocca/feedback/momentum_feedback.hpp"

namespace mocca::feedback {

using Matrix9 = Eigen::Matrix<double, 9, 9>;

/// One contact of a linearisation.
struct LinearContact {
  int slot = 0;  ///< the caller's slot (the plan's effector index for a trajectory)
  contact::ContactSurface surface;
  Vector6 wrench_C = Vector6::Zero();  ///< u*_i, sole frame [f; τ] (τ = 0 for points)
  int dim() const { return surface.type == contact::ContactType::kPoint ? 3 : 6; }
};

/// The contact set and planned point at one time (what A and B are built from).
struct OperatingPoint {
  double mass = 1.0;  ///< [kg]
  Eigen::Vector3d gravity_W = centroidal::kGravity_W;
  MomentumState state;                  ///< x*
  std::vector<LinearContact> contacts;  ///< active contacts, slot order
  /// F* = Σ R_i f*_i [N].
  Eigen::Vector3d totalForce() const;
};

struct Linearisation {
  Matrix9 A = Matrix9::Zero();
  Eigen::MatrixXd B;  ///< 9 × Σ dim_i (per-contact wrench input)
  Eigen::MatrixXd G;  ///< 6 × Σ dim_i: the total wrench [F; T about r*] of u (B = [0; G])
};

/// The contacts active in `trajectory` at t (right-continuous at switches) and its state there.
OperatingPoint operatingPoint(const centroidal::MomentumTrajectory& trajectory, double t);

/// A static equilibrium of a contact set: x* = (r*, 0, 0) and u* the wrenches that cancel gravity
/// about r* with least Σ_i |u_i|² (any admissible split would do for A, which needs only F* =
/// −m g). @param com_W the CoM r* [m]
OperatingPoint staticEquilibrium(double mass, const Eigen::Vector3d& com_W,
                                 const std::vector<LinearContact>& contacts,
                                 const Eigen::Vector3d& gravity_W = centroidal::kGravity_W);

/// A and B of Eq. 1 at the operating point (analytic).
Linearisation linearise(const OperatingPoint& op);

/// G*_i: the 6 × 6 map of a sole-frame wrench at (p_WC, R_WC) to the wrench [F; T] about c_W.
Eigen::Matrix<double, 6, 6> wrenchMap(const Eigen::Vector3d& p_WC, const Eigen::Matrix3d& R_WC,
                                      const Eigen::Vector3d& c_W);

}  // namespace mocca::feedback
