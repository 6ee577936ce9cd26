#pragma once
// What a robot measures, as one plain value: the sensor snapshot a simulator (sim::World) fills
// every control period and a controller reads. In the robot module, the bottom layer, so that the
// simulator and the controller side both use it without depending on each other.
//
// Ground truth until a state estimator exists: q and v hold the whole configuration and velocity,
// the floating base's pose and twist included, as the simulator knows them. A real robot measures
// only the joints, the IMU and the force/torque sensors; the base entries are then an estimator's.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "mocca/robot/robot_model.hpp"

namespace mocca::robot {

/// An inertial measurement unit on the floating base, at the base body's origin B, its axes B's.
struct ImuReading {
  /// Orientation of the base in the world, R_WB, as the quaternion (w, x, y, z) (MuJoCo's order,
  /// q[3:7] of a free joint).
  Eigen::Vector4d quat_WB = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  /// Angular velocity of the base, expressed in the base frame [rad/s] (a gyroscope; v[3:6] of a
  /// free joint).
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
  /// Proper linear acceleration (specific force) of B, expressed in the base frame [m/s²]: what an
  /// accelerometer reads, R_WBᵀ (a_WB − g). At rest it reads +|g| along the world's up axis
  /// ((0, 0, +9.81) with the base level); in free fall 0.
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();

  /// quat_WB as an Eigen quaternion.
  Eigen::Quaterniond orientation() const {
    return Eigen::Quaterniond(quat_WB[0], quat_WB[1], quat_WB[2], quat_WB[3]);
  }
};

/// A foot's sole-mounted force/torque sensor.
struct FootSensor {
  /// The total wrench the environment applies to the foot, at the sole frame's origin, in the sole
  /// frame: [f; τ] [N, N·m] (f_z > 0 when the ground pushes the foot up).
  Eigen::Matrix<double, 6, 1> wrench_S = Eigen::Matrix<double, 6, 1>::Zero();
  /// Number of contact points between the foot and the environment (0: the foot is in the air).
  int contacts = 0;
};

/// Everything the robot senses at one instant. Sized at construction for a robot model; filling
/// it (assigning same-sized vectors) does not allocate.
struct SensorSnapshot {
  SensorSnapshot() = default;
  /// Sized for `model`: q (nq), v (nv) zero, one FootSensor per foot (model.feet() order).
  explicit SensorSnapshot(const RobotModel& model) { resize(model); }
  void resize(const RobotModel& model) {
    q = Eigen::VectorXd::Zero(model.nq());
    v = Eigen::VectorXd::Zero(model.nv());
    feet.assign(model.feet().size(), FootSensor{});
  }

  double time = 0.0;  ///< [s]
  /// Configuration (nq) and velocity (nv) in the robot model's layout. The joints' entries are
  /// encoder readings; the base's (q[0:7], v[0:6]) are ground truth until an estimator exists.
  Eigen::VectorXd q, v;
  ImuReading imu;
  /// Per foot, in the robot model's feet() order.
  std::vector<FootSensor> feet;
};

}  // namespace mocca::robot
