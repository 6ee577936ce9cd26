#pragma once
// Perturbations of a scenario (its `perturbations:` block, docs/scenario.md "Perturbations"): the
// ways the simulated world differs from what the controller and the plan assume, for the
// robustness cases of plan execution (scenarios/robustness/).
//
// - the controller's model masses scaled (all bodies, and single bodies): the world keeps the
//   robot's true model, only the controller's RobotModel (and the planner's mass) changes;
// - stones of the simulated terrain moved up or down and tilted: the plan, the swing obstacles and
//   the motion layer keep the nominal stones;
// - the simulated robot's initial state: its CoM moved and its base pitched with the soles where
//   they were (the legs re-solved), while the plan and the references are made from the nominal
//   state;
// - pushes sized at their start as a fraction of the capture-point bound of the soles then loaded.

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mocca/common/yaml.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/robot/mass_scaling.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"
#include "mocca/sim/world.hpp"

namespace mocca::scenario {

/// One simulated stone that differs from the plan's: the stone `stone` of the world, or the stone
/// under the planned contact `contact` of effector `effector` (a contact on the flat ground gets
/// a new stone there, which can only be raised). Its top face is rotated by `tilt_rad` about
/// `tilt_axis` through its centre, then raised by `height_m`; the box is deepened so that its
/// bottom stays below the ground.
struct StonePerturbation {
  int stone = -1;         ///< index into the world's stones (the plan's or `world.stones`), or −1
  std::string effector;   ///< or: the plan's effector ...
  int contact = -1;       ///< ... and the index of its contact in the plan file
  double height_m = 0.0;  ///< along world z [m]
  double tilt_rad = 0.0;  ///< [rad]
  /// World axis (horizontal, unit) of the tilt; unset: the stone's own tilt axis (z × n, so
  /// that a positive tilt steepens it; a level stone needs one).
  std::optional<Eigen::Vector3d> tilt_axis;
  std::string field;  ///< "perturbations.stones[i]", for errors
};

/// The simulated robot's initial state: the nominal posture with the base pitched by
/// `base_pitch_rad` about its yaw frame's y axis (nose down for > 0) and translated so that the CoM
/// lies `com_offset_m` from the nominal posture's CoM (unset: the base origin stays), each sole at
/// its nominal pose (the legs re-solved), at rest.
struct InitialPerturbation {
  std::optional<Eigen::Vector3d> com_offset_m;  ///< world [m]
  double base_pitch_rad = 0.0;
  bool any() const { return com_offset_m.has_value() || base_pitch_rad != 0.0; }
};

/// A push on a robot body whose impulse is `capture_bound_fraction` of the capture-point bound
/// (capturePointBound) along its horizontal direction, of the soles loaded (f_z > 3 % of m g) at
/// the control tick before it starts, on the true state; the peak force follows from the shape.
struct CapturePush {
  std::string body;  ///< a robot body, or "base"
  Eigen::Vector3d point_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction{1.0, 0.0, 0.0};  ///< world, unit, not vertical
  sim::PushSpec::Shape shape = sim::PushSpec::Shape::kHalfSine;
  double start_s = 0.0, duration_s = 0.1;
  double capture_bound_fraction = 0.3;
};

/// Gaussian noise (zero mean, these standard deviations per component, drawn every control tick
/// from a generator seeded with `seed`) on the sole wrenches the whole-body controller's side reads
/// (the motion layer, the support estimator); the metrics read the true wrenches.
struct SoleWrenchNoise {
  double force_n = 0.0;    ///< [N]
  double torque_nm = 0.0;  ///< [N·m]
  std::uint64_t seed = 1;
  bool any() const { return force_n > 0.0 || torque_nm > 0.0; }
};

struct Perturbations {
  double controller_mass_scale = 1.0;  ///< every body of the controller's model
  std::vector<robot::BodyMassScale> controller_body_mass_scale;  ///< and single bodies
  std::vector<StonePerturbation> stones;
  InitialPerturbation initial;
  std::vector<CapturePush> pushes;
  /// The simulated ground's (and its stones') friction coefficient, acting alone (not combined
  /// with the soles' by MuJoCo's maximum); unset: the world's `friction`, combined as usual.
  std::optional<double> ground_friction;
  SoleWrenchNoise sole_wrench_noise;
  std::string file;  ///< the scenario file, for errors

  bool controllerModelPerturbed() const {
    return controller_mass_scale != 1.0 || !controller_body_mass_scale.empty();
  }
  bool any() const {
    return controllerModelPerturbed() || !stones.empty() || initial.any() || !pushes.empty() ||
           ground_friction.has_value() || sole_wrench_noise.any();
  }
};

/// Reads a `perturbations:` block. @throws InputError naming the file, the field and the value
/// (unknown keys, non-positive mass factors, a stone given both or neither ways, a vertical
/// push direction, a fraction outside (0, 2]).
Perturbations readPerturbations(const YamlNode& node);

/// Where a perturbation moved a stone's top face: X maps the nominal face onto the simulated one.
struct SurfaceMotion {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        ///< the nominal top face's centre [m]
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();         ///< its orientation (z: the normal)
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();  ///< [m]
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();     ///< nominal → simulated (world)
  /// `c` lies on the nominal face: its origin within 1 mm of the face's plane and inside it, its
  /// normal within 1 mrad of the face's.
  bool carries(const contact::ContactSurface& c) const;
};

/// The simulated stones: `stones` with the perturbations applied (a contact on the ground adds a
/// stone). `aligned_plan`: the scenario's plan moved onto the robot (needed by contact targets).
/// @throws InputError (the scenario's file and the perturbation's field) for a stone index out of
///         range, an unknown effector or contact, a contact with no stone under it, a ground
///         contact lowered, a level stone tilted without an axis, a horizontal tilt axis missing
std::vector<sim::StoneSpec> perturbStones(const Perturbations& p,
                                          const std::vector<sim::StoneSpec>& stones,
                                          const contact::ContactPlan* aligned_plan,
                                          double ground_height,
                                          std::vector<SurfaceMotion>* motions = nullptr);

/// The simulated robot's initial configuration for `initial` from `q0` (a configuration at rest
/// with the soles on their supports): see InitialPerturbation. Solved by Gauss–Newton on the
/// actuated joints (soles to 1e-9), the base translation by fixed-point iteration (CoM to 1e-7 m).
/// @throws InputError (file, "perturbations.initial") if it does not converge or leaves a joint
///         outside its position limits
Eigen::VectorXd perturbedInitialConfiguration(const robot::RobotModel& model,
                                              const Eigen::VectorXd& q0,
                                              const InitialPerturbation& initial,
                                              const std::string& file);

/// The impulse of push `p` at the state `data` (true model), the loaded soles `loaded` (feet()
/// frame indices): capture_bound_fraction × capturePointBound [N·s]; and `*bound` the bound.
double capturePushImpulse(const robot::RobotModel& model, const robot::RobotData& data,
                          const CapturePush& p, const std::vector<int>& loaded, double* bound);

struct ScenarioSpec;

/// The world a run of `spec` simulates: the scenario's world, with the stones of its plan when it
/// has none of its own (as the run makes them), its stones perturbed and the capture pushes
/// appended after its own pushes (peak 0 until sized at their start).
/// @throws InputError (the scenario's file, the perturbation's field)
sim::WorldSpec simulatedWorld(const ScenarioSpec& spec);

/// The controller's model of a run of `spec`: `truth` with its masses scaled (robot::scaleMasses
/// on a copy of its MuJoCo model), or nullptr when the scenario does not perturb it.
/// @throws InputError (the scenario's file) for an unknown body
std::unique_ptr<robot::RobotModel> controllerModel(const ScenarioSpec& spec,
                                                   const robot::RobotModel& truth);

/// The peak force of a pulse of `shape` and `duration_s` whose impulse is `impulse_ns` [N].
double peakForImpulse(sim::PushSpec::Shape shape, double duration_s, double impulse_ns);

}  // namespace mocca::scenario
