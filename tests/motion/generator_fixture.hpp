#pragma once
// Shared by the generator tests: the humanoid's model and data at its nominal configuration (its
// kinematics only: no simulation) and a synthetic sensor snapshot at that state.

#include <Eigen/Core>
#include <vector>

#include "mocca/common/paths.hpp"
#include "mocca/motion/motion_generator.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"
#include "mocca/robot/sensors.hpp"
#include "support/robots.hpp"

namespace mocca::motion::fixture {

using mocca::test::humanoid;

/// The model data and a snapshot at the nominal configuration, at rest, each sole carrying
/// `fz` [N].
struct StandingState {
  robot::RobotData data;
  robot::SensorSnapshot sensors;
  explicit StandingState(double fz = 0.0) : data(humanoid()), sensors(humanoid()) {
    sensors.q = humanoid().nominalConfiguration();
    sensors.v.setZero();
    data.update(sensors.q, sensors.v);
    for (auto& f : sensors.feet) {
      f.wrench_S.setZero();
      f.wrench_S[2] = fz;
      f.contacts = 4;
    }
  }
};

/// The controller's contact frames (the model's feet) in the given order of feet() indices.
inline std::vector<int> footFrames(std::initializer_list<int> feet) {
  std::vector<int> frames;
  for (int f : feet) frames.push_back(humanoid().feet()[f]);
  return frames;
}

}  // namespace mocca::motion::fixture
