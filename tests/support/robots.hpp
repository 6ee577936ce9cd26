#pragma once
// Shared test helpers: the robots every model test runs on, and reproducible random states.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "mocca/common/paths.hpp"
#include "mocca/robot/robot_model.hpp"

namespace mocca::test {

/// The robot descriptions under test: the shipped humanoid always; TALOS (reduced and full)
/// when ../shared is present.
inline std::vector<std::string> robotsUnderTest() {
  std::vector<std::string> out = {"humanoid"};
  if (mocca::sharedDir()) {
    out.push_back("talos");
    out.push_back("talos_full");
  }
  return out;
}

inline std::filesystem::path robotYaml(const std::string& name) {
  return mocca::sourceDir() / "robots" / (name + ".yaml");
}

/// The shipped humanoid's model, loaded once per test binary.
inline const mocca::robot::RobotModel& humanoid() {
  static const mocca::robot::RobotModel model =
      mocca::robot::RobotModel::fromYaml(robotYaml("humanoid"));
  return model;
}

/// A random state near the nominal posture: base anywhere within 1 m, any orientation, joints
/// perturbed by up to ±0.4 rad inside their limits; velocities ~ N(0, 1) (base linear N(0, 0.5)).
inline void randomState(const mocca::robot::RobotModel& model, std::mt19937& rng,
                        Eigen::VectorXd* q, Eigen::VectorXd* v) {
  const mjModel* m = model.mj();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  *q = model.nominalConfiguration();
  for (int j = 0; j < m->njnt; ++j) {
    const int a = m->jnt_qposadr[j];
    if (m->jnt_type[j] == mjJNT_FREE) {
      for (int k = 0; k < 3; ++k) (*q)[a + k] += u(rng);
      Eigen::Vector4d quat(n(rng), n(rng), n(rng), n(rng));
      quat.normalize();
      for (int k = 0; k < 4; ++k) (*q)[a + 3 + k] = quat[k];
    } else {
      double x = (*q)[a] + 0.4 * u(rng);
      if (m->jnt_limited[j]) {
        x = std::clamp(x, m->jnt_range[2 * j] + 1e-3, m->jnt_range[2 * j + 1] - 1e-3);
      }
      (*q)[a] = x;
    }
  }
  v->resize(m->nv);
  for (int i = 0; i < m->nv; ++i) (*v)[i] = n(rng);
  v->head<3>() *= 0.5;
}

}  // namespace mocca::test
