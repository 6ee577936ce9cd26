// MomentumTrajectory's constructor checks its arguments in every build type (Release included).

#include <gtest/gtest.h>

#include <stdexcept>

#include "mocca/centroidal/momentum_trajectory.hpp"
#include "support/throws.hpp"

namespace {

using mocca::centroidal::ContactPhase;
using mocca::centroidal::kGravity_W;
using mocca::centroidal::MomentumState;
using mocca::centroidal::MomentumTrajectory;

TEST(MomentumTrajectoryPreconditions, BadArgumentsThrowNamingTheValue) {
  const std::vector<double> knots = {0.0, 0.5, 1.0};
  const std::vector<ContactPhase> one(1);
  const MomentumState x0;
  EXPECT_THROW_WITH(
      MomentumTrajectory(0.0, kGravity_W, knots, one, {Eigen::MatrixXd::Zero(6, 3)}, x0),
      std::invalid_argument, "MomentumTrajectory", "mass");
  EXPECT_THROW_WITH(MomentumTrajectory(50.0, kGravity_W, {0.0}, {}, {}, x0), std::invalid_argument,
                    "at least 2 knots", "got 1");
  EXPECT_THROW_WITH(MomentumTrajectory(50.0, kGravity_W, knots, one, {}, x0), std::invalid_argument,
                    "wrenches_C", "has 0", "expected 1");
  EXPECT_THROW_WITH(
      MomentumTrajectory(50.0, kGravity_W, knots, one, {Eigen::MatrixXd::Zero(6, 2)}, x0),
      std::invalid_argument, "columns (one per knot)", "has 2", "expected 3");
  EXPECT_THROW_WITH(
      MomentumTrajectory(50.0, kGravity_W, knots, one, {Eigen::MatrixXd::Zero(3, 3)}, x0),
      std::invalid_argument, "rows", "has 3", "expected 6");
  EXPECT_NO_THROW(
      MomentumTrajectory(50.0, kGravity_W, knots, one, {Eigen::MatrixXd::Zero(6, 3)}, x0));
}

}  // namespace
