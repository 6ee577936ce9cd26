#pragma once
// A planned momentum trajectory, continuous in time: every contact wrench is piecewise linear in
// time on the knot grid (so each wrench constraint that holds at the knots holds at every t), and
// r, l, kappa are the exact integrals of Eq. 1 under those wrenches (piecewise polynomials of
// degree 3, 2 and 5), computed from the initial state. Eq. 1 therefore holds at every t up to
// rounding, whatever the solver's residual was.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mocca/centroidal/momentum_dynamics.hpp"
#include "mocca/contact/contact_plan.hpp"

namespace mocca::centroidal {

/// One contact of the plan (an "active phase" of an end-effector).
struct ContactPhase {
  int effector = 0;  ///< index into the plan's effectors
  int contact = 0;   ///< index into that effector's contacts
  std::string name;  ///< "<effector>[<contact>]"
  std::string effector_name;
  contact::ContactSurface surface;
  double t_start = 0.0;  ///< [s]
  double t_end = 0.0;    ///< [s]
  int dim() const { return surface.type == contact::ContactType::kSurface ? 6 : 3; }
};

/// Whether a phase has a wrench variable at knot k of `knots_s` (its wrench may be nonzero there):
/// strictly inside its interval, or at t = 0 if it starts there, or at T if it ends there. At its
/// other start and end knots the wrench is zero (loading and unloading ramps).
bool carriesLoadAt(const ContactPhase& phase, const std::vector<double>& knots_s, int k);

class MomentumTrajectory {
 public:
  MomentumTrajectory() = default;
  /// @param mass total mass [kg]
  /// @param knots_s knot times, increasing, knots_s[0] = 0 [s]
  /// @param phases the contacts
  /// @param wrenches_C per phase a 6 x knots matrix: the wrench [f (N); tau (N·m)] at the knots, in
  ///        the contact frame at its origin (torque rows zero for point contacts, whole columns
  ///        zero outside [t_start, t_end])
  /// @param x0 the state at t = 0
  /// @throws std::invalid_argument for mass <= 0, fewer than 2 knots, or wrenches_C not one
  ///         6 x knots matrix per phase (checked in every build type)
  MomentumTrajectory(double mass, const Eigen::Vector3d& gravity_W, std::vector<double> knots_s,
                     std::vector<ContactPhase> phases, std::vector<Eigen::MatrixXd> wrenches_C,
                     const MomentumState& x0);

  double mass() const { return mass_; }                        ///< [kg]
  double duration() const { return knots_.back(); }            ///< [s]
  const std::vector<double>& knots() const { return knots_; }  ///< [s]
  const std::vector<ContactPhase>& phases() const { return phases_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }  ///< [m/s^2]

  /// r, l, kappa at t (clamped to [0, duration]).
  MomentumState state(double t) const;
  /// Their rates at t, from Eq. 1 and the wrenches at t.
  MomentumRate rate(double t) const;
  /// The same, given x = state(t) (for a caller that needs both: state is evaluated once).
  MomentumRate rate(double t, const MomentumState& x) const;
  /// The wrench of a phase at t in its contact frame [f (N); tau (N·m)]: exactly zero outside
  /// [t_start, t_end].
  Eigen::Matrix<double, 6, 1> wrench(int phase, double t) const;
  /// The same in world axes, applied at the contact-frame origin.
  WorldWrench worldWrench(int phase, double t) const;
  /// CoP of a surface phase in its contact frame [m] (zero without normal force).
  Eigen::Vector2d cop(int phase, double t) const;
  /// The phase of an effector active at t, or -1.
  int activePhase(int effector, double t) const;
  /// Whether some contact may carry load at knot k (carriesLoadAt); a knot without is in flight
  /// or at the end of a ramp into or out of it.
  bool knotCarriesLoad(int k) const;
  /// The knot wrench values given at construction (6 x knots per phase).
  const std::vector<Eigen::MatrixXd>& knotWrenches() const { return wrenches_; }

 private:
  int segment(double t) const;

  double mass_ = 1.0;
  Eigen::Vector3d gravity_ = kGravity_W;
  std::vector<double> knots_{0.0};
  std::vector<ContactPhase> phases_;
  std::vector<Eigen::MatrixXd> wrenches_;
  // Per knot, per unit mass: state and aggregated contact terms (see src/centroidal/segment.hpp).
  std::vector<Eigen::Matrix<double, 9, 1>> knot_states_;
  std::vector<Eigen::Matrix<double, 9, 1>> knot_terms_;
};

}  // namespace mocca::centroidal
