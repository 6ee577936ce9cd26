// Size checks of the robot module's public entries, in every build type (Release included).

#include <gtest/gtest.h>

#include <stdexcept>

#include "mocca/robot/robot_data.hpp"
#include "support/robots.hpp"
#include "support/throws.hpp"

namespace {

using mocca::robot::RobotData;
using mocca::robot::RobotModel;

TEST(RobotPreconditions, WrongSizesThrowNamingTheArgument) {
  const RobotModel model = RobotModel::fromYaml(mocca::test::robotYaml("humanoid"));
  RobotData data(model);
  const Eigen::VectorXd& q = model.nominalConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  const Eigen::VectorXd short_q = q.head(model.nq() - 1);
  const Eigen::VectorXd long_v = Eigen::VectorXd::Zero(model.nv() + 2);
  EXPECT_THROW_WITH(data.update(short_q, v), std::invalid_argument, "RobotData::update", "q (nq)",
                    ("has " + std::to_string(model.nq() - 1)).c_str());
  EXPECT_THROW_WITH(data.update(q, long_v), std::invalid_argument, "v (nv)",
                    ("expected " + std::to_string(model.nv())).c_str());
  EXPECT_THROW_WITH(model.integrate(q, long_v, 0.001), std::invalid_argument,
                    "RobotModel::integrate", "v (nv)");
  EXPECT_THROW_WITH(model.difference(short_q, q, 0.001), std::invalid_argument,
                    "RobotModel::difference", "q0 (nq)");
  EXPECT_NO_THROW(data.update(q, v));
}

}  // namespace
