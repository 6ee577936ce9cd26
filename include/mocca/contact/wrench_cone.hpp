#pragma once
// Contact wrench cones as linear inequality rows, for reuse by the planner and the whole-body
// controller. Every cone here is homogeneous: a wrench w is admissible iff A w <= 0 (row-wise).
//
// Surface contact (a flat rectangular sole): the closed form of Caron, Pham and Nakamura,
// "Stability of surface contacts for humanoid robots: closed-form formulae of the contact wrench
// cone for rectangular support areas" (ICRA 2015), on the wrench w_C = [f; tau] (linear first,
// DESIGN.md) expressed at the sole frame C: origin at the centre of the sole's bottom face, z along
// the surface normal into the robot. Its rows say:
//   * friction on the net force: a pyramid with `facets` faces inscribed in the Coulomb cone
//     (inner approximation: every facet at distance mu*cos(pi/facets) from the axis);
//   * CoP inside the rectangle: |tau_x| <= Y f_z, |tau_y| <= X f_z (X, Y the half-extents),
//     i.e. p_x = -tau_y / f_z in [-X, X], p_y = tau_x / f_z in [-Y, Y];
//   * the bound on the normal torque tau_min <= tau_z <= tau_max of Caron et al., written with the
//     friction coefficient of the inscribed four-sided pyramid, mu_t = mu / sqrt(2).
// With facets = 4 the whole set is exactly the Minkowski sum of the inscribed square friction
// pyramids at the four sole corners: every admissible wrench is produced by Coulomb-admissible
// corner forces (an inner approximation of the true contact wrench cone).
//
// Point contact: a friction pyramid on the force alone (3 columns), inscribed in the Coulomb cone.

#include <Eigen/Core>

#include "mocca/contact/contact_surface.hpp"

namespace mocca::contact {

/// Rows of the contact wrench cone of a rectangular sole.
/// @param half_extents sole half-length X (along x) and half-width Y (along y) [m], both > 0
/// @param friction     Coulomb friction coefficient mu [-], > 0
/// @param facets       faces of the friction pyramid on the net force, >= 3 (default 4)
/// @return A (12 + facets) x 6 [rows: facets friction, 4 CoP, 8 normal torque]; w admissible iff
///         A w <= 0, with w = [f (N); tau (N·m)] at the sole frame, in the sole frame.
/// @throws std::invalid_argument for half-extents, friction or facets out of range (every build)
Eigen::Matrix<double, Eigen::Dynamic, 6> surfaceWrenchCone(const Eigen::Vector2d& half_extents,
                                                           double friction, int facets = 4);

/// The same rows written into A (surfaceWrenchConeRows(facets) x 6, e.g. a block of the
/// caller's preallocated matrix), without allocating: for the 1 kHz path (whose arguments were
/// validated when its controller was built, so that this never throws there).
/// @throws std::invalid_argument as above, or when A is not surfaceWrenchConeRows(facets) x 6
void surfaceWrenchCone(const Eigen::Vector2d& half_extents, double friction, int facets,
                       Eigen::Ref<Eigen::MatrixXd> A);

/// Rows of the inscribed friction pyramid of a point contact.
/// @param friction Coulomb friction coefficient mu [-], > 0
/// @param facets   faces of the pyramid, >= 3
/// @return A facets x 3; a force f (N, in the contact frame, z along the normal) is admissible
///         iff A f <= 0. The rows imply f_z >= 0.
/// @throws std::invalid_argument for friction <= 0 or facets < 3
Eigen::Matrix<double, Eigen::Dynamic, 3> pointFrictionCone(double friction, int facets = 4);

/// Number of rows surfaceWrenchCone returns for the given facet count.
constexpr int surfaceWrenchConeRows(int facets) { return facets + 12; }

/// The cone rows of a contact surface, by its type: surfaceWrenchCone (rows x 6) for a sole,
/// pointFrictionCone (facets x 3) for a point, both in the contact frame.
Eigen::MatrixXd contactWrenchCone(const ContactSurface& surface, int facets = 4);

/// Centre of pressure of a surface wrench in the sole frame [m]: p_x = -tau_y / f_z,
/// p_y = tau_x / f_z. Returns (0, 0) when f_z <= 1e-9 N (no pressure).
Eigen::Vector2d centerOfPressure(const Eigen::Matrix<double, 6, 1>& w_C);

/// Distance of that centre of pressure to the nearest edge of the sole rectangle of
/// `half_extents` [m]: min(X − |p_x|, Y − |p_y|), negative outside the sole.
double copMargin(const Eigen::Matrix<double, 6, 1>& w_C, const Eigen::Vector2d& half_extents);

}  // namespace mocca::contact
