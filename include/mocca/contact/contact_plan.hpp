#pragma once
// The contact plan: which end-effector touches which surface, and when. Read from YAML (schema and
// a complete example: docs/contact-plan.md). Times are in seconds from the start of the horizon
// [0, duration]; positions in metres in the world frame W (z up, gravity along -z).

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mocca/contact/contact_surface.hpp"

namespace mocca::contact {

/// One contact of an end-effector: active on the closed interval [t_start, t_end].
struct Contact {
  double t_start = 0.0;  ///< [s]
  double t_end = 0.0;    ///< [s]
  ContactSurface surface;
};

/// An end-effector (a foot with a sole, or a point such as a hand) and its contacts, in time order.
struct EndEffector {
  std::string name;
  ContactType type = ContactType::kSurface;
  std::vector<Contact> contacts;
};

/// A whole contact plan.
struct ContactPlan {
  std::filesystem::path file;  ///< the YAML it was read from ("" if built in code)
  double duration = 0.0;       ///< horizon length T [s]
  std::vector<EndEffector> effectors;
  /// The robot description the plan is for (absolute, resolved against the plan's folder), if
  /// named.
  std::optional<std::filesystem::path> robot;
  /// Documented overrides of the robot description's numbers (absent: taken from the robot).
  std::optional<double> mass;                  ///< total mass [kg]
  std::optional<double> max_contact_distance;  ///< largest CoM-to-contact distance [m]
  std::optional<double> nominal_com_height;    ///< CoM height above the support [m]
  /// Optional initial CoM position [m] (absent: the planner's reference at t = 0). The initial
  /// momentum is zero.
  std::optional<Eigen::Vector3d> initial_com;
  /// The `planner:` section, left to the planner to read and validate (null if absent). Held
  /// through a pointer, shared and read-only: YAML::Node's assignment can throw (and rebinds the
  /// node it is assigned to, which copies of the plan share), so a plan's moves could throw.
  std::shared_ptr<const YAML::Node> planner;

  /// Number of contacts over all effectors.
  int numContacts() const;
};

/// Reads and validates a contact plan.
/// @throws mocca::InputError naming the file, the field (e.g. "effectors[1].contacts[2].end_s") and
///         the value on malformed YAML, unknown or missing keys, or an invalid plan (validate()).
ContactPlan loadContactPlan(const std::filesystem::path& yaml_file);

/// Same, from YAML text; `name` is used as the file name in error messages and relative paths are
/// resolved against `base_dir`.
ContactPlan parseContactPlan(const std::string& yaml_text, const std::string& name,
                             const std::filesystem::path& base_dir = {});

/// Checks a plan built in code: positive duration; per effector a unique name; per contact
/// 0 <= t_start < t_end <= duration, contacts in time order and not overlapping, positive sole
/// half-extents for surfaces, friction > 0, a proper rotation.
/// @throws mocca::InputError naming the effector, the contact index and the value.
void validate(const ContactPlan& plan);

/// Rotation from roll-pitch-yaw [rad]: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw);

}  // namespace mocca::contact
