#pragma once
// The robot description: a YAML file that names a robot's model file (MJCF or URDF), its base,
// its feet (a frame and a sole rectangle), optional point contacts (hands), its nominal posture and
// optional limit overrides. Schema: docs/robot-description.md. No robot-specific code anywhere
// else.

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mocca::robot {

/// Where a frame lives in the model: a site, or a body's frame.
struct FrameRef {
  enum class Kind { kSite, kBody };
  Kind kind = Kind::kSite;
  std::string name;  ///< MuJoCo name of the site or body
};

/// A foot with a flat rectangular sole. The sole frame is at the centre of the sole's bottom face,
/// z along the outward normal of the supporting surface (into the robot), x forward.
struct FootDescription {
  std::string name;  ///< e.g. "left_foot"
  FrameRef frame;    ///< the model frame the sole frame is attached to
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< sole-frame origin in that frame [m]
  Eigen::Vector2d half_extents =
      Eigen::Vector2d::Zero();  ///< sole half-length (x), half-width (y) [m]
  double friction = 0.8;        ///< Coulomb friction coefficient used by controllers [-]
};

/// A point contact (a hand, a knee): a frame that can push with a force but no torque.
struct PointContactDescription {
  std::string name;
  FrameRef frame;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< contact point in that frame [m]
  double friction = 0.8;
};

struct RobotDescription {
  std::string name;
  std::filesystem::path file;        ///< the YAML file this was read from (absolute)
  std::filesystem::path model_file;  ///< the MJCF/URDF file (absolute)
  /// The file the simulated world includes (absolute); defaults to model_file. Differs when the
  /// model file is a scene with its own floor and lights (TALOS's scene_*.xml).
  std::filesystem::path simulation_model_file;
  std::string base_body;  ///< the floating base body
  std::vector<FootDescription> feet;
  std::vector<PointContactDescription> point_contacts;
  /// Nominal posture: a keyframe of the model (may be empty), then per-joint overrides [rad or m].
  std::string nominal_keyframe;
  std::map<std::string, double> nominal_joints;
  /// Per-joint overrides of the model's limits (absent: taken from the model).
  std::map<std::string, double> torque_limits;             ///< |tau| <= value [N·m]
  std::map<std::string, Eigen::Vector2d> position_limits;  ///< [lower, upper] [rad or m]
  std::map<std::string, double> velocity_limits;           ///< |v| <= value [rad/s or m/s]
  /// For planners: the largest distance from the CoM to an active contact point the whole-body
  /// controller can realise [m], and the nominal CoM height above the support [m].
  double max_contact_distance = 1.0;
  double nominal_com_height = 0.9;
};

/// Reads and validates a robot description. Relative paths are resolved against the YAML's folder.
/// @throws mocca::InputError naming file, field and value on any malformed, unknown or missing key.
RobotDescription loadRobotDescription(const std::filesystem::path& yaml_file);

}  // namespace mocca::robot
