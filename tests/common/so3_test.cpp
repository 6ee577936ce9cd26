// SO(3)'s log and exp (mocca/common/so3.hpp): inverse of each other, angle in [0, π], and log of a
// rotation by a known angle about a known axis.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mocca/common/so3.hpp"

namespace {

TEST(So3, LogInvertsExpWithTheAngleInZeroPi) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d axis(n(rng), n(rng), n(rng));
    axis.normalize();
    const double angle = std::numbers::pi * (i + 0.5) / 200.0;  // (0, π)
    const Eigen::Vector3d phi = angle * axis;
    const Eigen::Vector3d back = mocca::logSO3(mocca::expSO3(phi));
    EXPECT_LT((back - phi).norm(), 1e-9) << angle;
    // A rotation by 2π − θ about −axis is the same rotation: log gives θ about axis.
    const Eigen::Vector3d other =
        mocca::logSO3(Eigen::AngleAxisd(2 * std::numbers::pi - angle, -axis).toRotationMatrix());
    EXPECT_LT((other - phi).norm(), 1e-9) << angle;
  }
  EXPECT_LT(mocca::logSO3(Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_TRUE(mocca::expSO3(Eigen::Vector3d::Zero()).isIdentity());
}

}  // namespace
