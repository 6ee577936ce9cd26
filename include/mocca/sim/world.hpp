#pragma once
// The simulated world: a MuJoCo model generated from the robot plus terrain (flat ground,
// stepping stones), an optional moving platform (rolling: a board on a driven slide joint;
// tilting: a board on a driven hinge), and external force pulses. It steps at a fixed control
// rate with a physics step of that or finer, and senses ground truth: q, v and each foot's contact
// wrench in its sole frame, for the current state, plus a sensor snapshot (robot/sensors.hpp:
// joints, base IMU, sole force/torque sensors). The controller keeps its own robot model.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mocca/robot/robot_model.hpp"
#include "mocca/robot/sensors.hpp"

namespace mocca::sim {

namespace detail {
class CollisionPrefilter;
}

/// A box with its top face centred at `top_center` (world) before rotation about that point by
/// R = Rz(yaw)·Ry(pitch)·Rx(roll).
struct StoneSpec {
  Eigen::Vector3d top_center = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d half_extents{0.2, 0.2, 0.1};           ///< [m]
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();         ///< roll, pitch, yaw [rad]
  /// Its sliding friction coefficient [-]; unset: the world's (WorldSpec::friction).
  std::optional<double> friction;
};

/// A smooth periodic motion: x(t) = amplitude · s(t) · sin(2π f (t − start)), s ramping from 0 to
/// 1 over `ramp_s` (a C¹ smoothstep) so that velocity does not jump at the start.
struct MotionProfile {
  double amplitude = 0.0;     ///< [m] (rolling) or [rad] (tilting)
  double frequency_hz = 0.5;  ///< [Hz]
  double start_s = 0.0;       ///< [s]
  double ramp_s = 1.0;        ///< [s]
  /// Position, velocity and acceleration at time t [m or rad, /s, /s²].
  Eigen::Vector3d evaluate(double t) const;
};

struct PlatformSpec {
  enum class Kind { kRolling, kTilting };
  Kind kind = Kind::kRolling;
  Eigen::Vector3d top_center = Eigen::Vector3d::Zero();  ///< top face centre at rest [m]
  Eigen::Vector3d half_extents{0.6, 0.5, 0.03};          ///< [m]
  Eigen::Vector3d axis{1.0, 0.0, 0.0};  ///< slide direction or hinge axis (world, unit)
  double mass = 60.0;                   ///< [kg]
  MotionProfile profile;
};

/// A force pulse on a robot body, at a point given in that body's frame, along a world direction.
struct PushSpec {
  enum class Shape { kRectangular, kHalfSine };
  std::string body;
  Eigen::Vector3d point_B = Eigen::Vector3d::Zero();  ///< application point in the body frame [m]
  Eigen::Vector3d direction{1.0, 0.0, 0.0};           ///< world direction (normalised on use)
  Shape shape = Shape::kRectangular;
  double peak_n = 0.0;      ///< [N]
  double start_s = 1.0;     ///< [s]
  double duration_s = 0.1;  ///< [s]
  /// Force magnitude at time t [N].
  double magnitude(double t) const;
  /// ∫F dt of the continuous pulse [N·s].
  double impulse() const;
};

struct WorldSpec {
  bool ground = true;
  double ground_height = 0.0;  ///< [m]
  double friction = 1.0;       ///< terrain friction coefficient [-]
  /// The terrain's friction acts alone (MuJoCo geom priority) instead of MuJoCo's maximum with
  /// the soles' (scenario perturbations' `ground_friction`).
  bool friction_priority = false;
  std::vector<StoneSpec> stones;
  std::optional<PlatformSpec> platform;
  std::vector<PushSpec> pushes;
  double physics_dt = 0.001;  ///< [s], ≤ control_dt and dividing it
  double control_dt = 0.001;  ///< [s]
  /// MuJoCo's integrator (mjModel opt.integrator): the robot model's own (its <option
  /// integrator>), or this one instead.
  enum class Integrator { kModel, kEuler, kImplicit, kRk4 };
  Integrator integrator = Integrator::kModel;
  /// false: contacts between two robot bodies are not detected (robot-vs-environment contacts,
  /// which detect falls, all stay). Saves the robot's mesh-vs-mesh tests every physics step.
  bool self_collision = true;
  /// Discards, before MuJoCo's narrow phase, geom pairs whose oriented bounding boxes are
  /// clearly apart (more than the margin + 1 mm): the same contacts, so the same simulation, at
  /// about half TALOS's collision time. false: MuJoCo's own filtering only.
  bool collision_prefilter = true;
};

/// The name of an integrator setting as the scenario files write it ("model", "euler", ...).
const char* integratorName(WorldSpec::Integrator integrator);
/// The name of a MuJoCo integrator (mjtIntegrator: "euler", "rk4", "implicit").
const char* mujocoIntegratorName(int mj_integrator);

/// One foot's sensed contact: the total wrench the environment applies to the foot, at the sole
/// frame's origin, in the sole frame ([f; τ], [N, N·m]), and the number of MuJoCo contacts. After
/// step(), the wrench and the contacts are those of the physics step just taken (the forces that
/// acted, as a sole-mounted force/torque sensor reads them), and p_WS, R_WS the sole's pose in
/// the new state.
struct FootContact {
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
  int contacts = 0;
  Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WS = Eigen::Matrix3d::Identity();
  /// Centre of pressure in the sole frame (x, y) [m]; NaN if f_z ≤ 0.
  Eigen::Vector2d cop() const;
};

class World {
 public:
  /// Generates the world MJCF (in a fresh temporary folder that mirrors the robot's model folder,
  /// see DESIGN.md's include pitfall), loads it, and puts the robot in its nominal posture.
  /// @throws InputError for bad specs (unknown push body, non-positive sizes or steps).
  World(const robot::RobotModel& robot, const WorldSpec& spec);
  /// Uses `compiled`, the world model compileModel() made for this robot's description and this
  /// spec (the world keeps a reference; it sets the integrator the spec asks for in it).
  World(const robot::RobotModel& robot, const WorldSpec& spec, std::shared_ptr<mjModel> compiled);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Sets the robot's state (and the platform to its profile at t = 0) and time 0.
  /// @throws std::invalid_argument unless q has nq and v nv entries (the robot model's)
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  /// Applies joint torques τ (na, actuator order; clamped by MuJoCo to the motor ranges) for one
  /// control period, with pushes and platform motion, then senses the new state and the contact
  /// forces of the period's last physics step (one constraint solve per physics step).
  /// @throws std::invalid_argument unless tau has na entries (checked in every build type)
  void step(const Eigen::VectorXd& tau);

  double time() const { return data_->time; }
  /// Ground-truth robot configuration (nq) and velocity (nv) in the robot model's layout.
  const Eigen::VectorXd& q() const { return sensors_.q; }
  const Eigen::VectorXd& v() const { return sensors_.v; }
  /// What the robot senses, filled by reset() and every step() (no allocation): time, q and v
  /// (the base's entries ground truth), the base IMU and the soles' force/torque sensors (foot(i)'s
  /// wrench and contacts). Orientation and angular velocity are those of the current state; the
  /// accelerometer's specific force, like the sole wrenches, is of the constraint solve of the
  /// physics step just taken (after reset(): of the reset state): R_WBᵀ (a_WB − g) with a_WB the
  /// base origin's acceleration MuJoCo computed there (qacc[0:3] of the free joint) and R_WB the
  /// base's orientation at that step's start (where the sole wrenches are expressed too).
  const robot::SensorSnapshot& sensors() const { return sensors_; }
  /// Sensed contact of foot i (the robot model's feet() order), for the current state.
  const FootContact& foot(int i) const { return feet_[i]; }
  /// Contacts between the robot's non-foot bodies and anything (a fall or a stumble).
  int otherContacts() const { return other_contacts_; }
  /// Contacts between two robot bodies (self-collision; not a fall).
  int selfContacts() const { return self_contacts_; }
  /// The collision prefilter is on (spec.collision_prefilter, and no other contact-filter
  /// callback was installed in MuJoCo before).
  bool collisionPrefilterActive() const;
  /// The external force applied in the last physics step [N] (world) and the impulse so far [N·s].
  const Eigen::Vector3d& pushForce() const { return push_force_; }
  double appliedImpulse() const { return applied_impulse_; }
  /// Sets push i's peak force (spec.pushes order) [N], ≥ 0: for a push sized during the run (a
  /// fraction of the capture-point bound at its start). @throws InputError for a bad i or peak.
  void setPushPeak(std::size_t i, double peak_n);
  /// Platform joint position [m or rad] (0 without a platform).
  double platformPosition() const;
  /// Motion of the supporting surface at world point p_W: its displacement since the platform
  /// was at 0, and the twist and acceleration of the surface point at p_W, world-aligned
  /// [linear; angular] (position and velocity measured; acceleration from the profile, since the
  /// stiff drive makes the measured one ring). Identity and zeros without a platform. Ground
  /// truth, for the metrics and tests: the controller estimates it (motion::SupportEstimator).
  void surfaceMotion(const Eigen::Vector3d& p_W, Eigen::Isometry3d* X,
                     Eigen::Matrix<double, 6, 1>* V, Eigen::Matrix<double, 6, 1>* A) const;

  const mjModel* mj() const { return model_.get(); }
  const mjData* mjData_() const { return data_.get(); }
  const robot::RobotModel& robot() const { return *robot_; }

  /// Generates the world MJCF for a robot description (in a temporary folder that mirrors the
  /// robot's model folder, removed once compiled) and compiles it. `robot_mass` [kg] sets the
  /// platform drive's gains (unused without a platform). Without a platform the world adds only
  /// geoms and lights to the robot: the result is also a model of the robot alone, with its
  /// keyframes (a controller's RobotModel can be built from a copy of it instead of compiling
  /// the robot's model file again). @throws InputError for bad specs.
  static std::shared_ptr<mjModel> compileModel(const robot::RobotDescription& robot,
                                               const WorldSpec& spec, double robot_mass);

 private:
  /// Sets xfrc_applied for the pushes at time t. `kinematics_current`: the mjData's kinematics
  /// are of its qpos already (else they are recomputed when a push is active).
  void applyPushes(double t, bool kinematics_current);
  /// Filters out robot-vs-robot geom pairs (spec.self_collision false).
  void disableSelfCollision();
  void drivePlatform(double t);
  /// Reads the state and the contacts (after a full mj_forward).
  void sense();
  /// The contacts, their count per foot and the soles' wrenches, from d->contact and efc_force,
  /// at the kinematics those contacts were found at.
  void senseContacts();
  /// q, v and the sole poses of the current kinematics.
  void senseState();
  void senseFootPoses();

  const robot::RobotModel* robot_;
  WorldSpec spec_;
  std::shared_ptr<mjModel> model_;
  std::unique_ptr<mjData, void (*)(mjData*)> data_;
  int robot_nbody_ = 0;  ///< robot bodies are world bodies 1..robot_nbody_-1
  std::vector<int> push_bodies_;
  int platform_joint_ = -1, platform_actuator_ = -1;
  double platform_kp_ = 0.0, platform_kv_ = 0.0;
  robot::SensorSnapshot sensors_;     ///< q, v live here (q(), v())
  int base_qpos_ = 0, base_dof_ = 0;  ///< the base free joint's first qpos and dof
  std::vector<FootContact> feet_;
  std::vector<int> foot_of_body_;                          ///< world body id → foot index or -1
  std::unique_ptr<detail::CollisionPrefilter> prefilter_;  ///< spec.collision_prefilter
  int other_contacts_ = 0;
  int self_contacts_ = 0;
  Eigen::Vector3d push_force_ = Eigen::Vector3d::Zero();
  double applied_impulse_ = 0.0;
  int substeps_ = 1;
};

/// The total wrench the environment (world body 0 and bodies ≥ robot_nbody) applies to `body`
/// through MuJoCo's current contacts, at p_WS in the frame R_WS ([f; τ]), whichever geom MuJoCo
/// lists first. Returns the number of contacts.
int contactWrench(const mjModel* m, const mjData* d, int body, int robot_nbody,
                  const Eigen::Vector3d& p_WS, const Eigen::Matrix3d& R_WS,
                  Eigen::Matrix<double, 6, 1>* wrench);

/// R = Rz(yaw)·Ry(pitch)·Rx(roll).
Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy);

}  // namespace mocca::sim
