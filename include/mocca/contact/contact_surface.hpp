#pragma once
// A contact surface: where a contact frame C sits in the world W, the sole rectangle and the
// friction coefficient. C's origin is the centre of the sole's bottom face (or the contact point),
// its z axis the surface normal pointing out of the surface into the robot, its x axis the sole's
// length direction (DESIGN.md).

#include <Eigen/Core>

namespace mocca::contact {

enum class ContactType { kSurface, kPoint };

/// A contact surface: the pose of the contact frame C in the world (origin at the sole centre or
/// the contact point, z along the surface normal into the robot), the sole rectangle and friction.
struct ContactSurface {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();      ///< contact-frame origin in W [m]
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();  ///< contact-frame orientation in W
  ContactType type = ContactType::kSurface;
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();  ///< sole half-length, half-width [m]
  double friction = 0.7;                                   ///< Coulomb coefficient [-]
};

}  // namespace mocca::contact
