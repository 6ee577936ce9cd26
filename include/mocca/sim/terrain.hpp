#pragma once
// Terrain from a contact plan: one stepping stone (a box, StoneSpec) under every planned surface
// contact that is not on the flat ground, so that the simulated world has the surfaces the plan
// steps on.

#include <vector>

#include "mocca/contact/contact_plan.hpp"
#include "mocca/sim/world.hpp"

namespace mocca::sim {

struct TerrainOptions {
  double ground_height = 0.0;  ///< the flat ground's height [m] (WorldSpec::ground_height)
  /// How much wider than the sole a stone's top face is on every side [m] (≥ 0).
  double margin = 0.03;
  /// The highest point of a stone's bottom face lies this far below the ground [m] (> 0).
  double depth_below_ground = 0.05;
  /// Height above each contact's sole area (sole + margin) that no other stone may enter [m] (> 0).
  double clearance = 0.05;
};

/// A contact is on the ground: its origin within 0.1 mm of the ground height and its normal
/// within 1 mrad of the world's up axis. Such contacts need no stone.
bool onGround(const contact::ContactSurface& surface, double ground_height);

/// The stones for `plan`: for every surface contact not on the ground (onGround), a box whose top
/// face is the contact surface: centred on the contact frame's origin, rotated by its orientation
/// R_WC (as rpy, R = Rz·Ry·Rx), the sole's half-extents plus `margin` wide, deep enough that its
/// bottom face lies `depth_below_ground` below the ground everywhere, and with the contact's
/// friction (StoneSpec::friction; the world makes it the one that acts, see docs/scenario.md).
/// Stones come in the plan's order (effectors, then their contacts). Point contacts get none.
///
/// Contacts that coincide (origins within 1 mm, orientations within 1e-3 in the Frobenius norm of
/// R_a − R_b: the same stone stepped on again) share one stone, as large as the largest sole
/// needs. Stones may overlap each other below their top faces (harmless: the feet touch only the
/// tops); a stone that enters the space `clearance` above another contact's sole area (sole +
/// margin, ground contacts included) is an error.
/// @throws InputError (the plan's file, "effectors[i].contacts[j]", the value) for a contact below
///         the ground, one whose normal is within about 84° of horizontal (cos > 0.1 needed),
///         coinciding contacts with different friction, or a stone in another contact's space
///         (naming both contacts); bad options.
std::vector<StoneSpec> stonesFromPlan(const contact::ContactPlan& plan,
                                      const TerrainOptions& options = {});

/// Roll, pitch, yaw of a rotation, R = Rz(yaw)·Ry(pitch)·Rx(roll) (|pitch| < π/2; the inverse of
/// rotationFromRpy there).
Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R);

}  // namespace mocca::sim
