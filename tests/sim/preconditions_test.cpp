// World::reset and World::step check the sizes of q, v and τ in every build type (they wrote past
// MuJoCo's buffers or read past τ's end in Release before).

#include <gtest/gtest.h>

#include <stdexcept>

#include "mocca/sim/world.hpp"
#include "support/robots.hpp"
#include "support/throws.hpp"

namespace {

using mocca::robot::RobotModel;
using mocca::sim::World;
using mocca::sim::WorldSpec;

TEST(WorldPreconditions, WrongSizesThrowNamingTheArgument) {
  const RobotModel model = RobotModel::fromYaml(mocca::test::robotYaml("humanoid"));
  World world(model, WorldSpec{});
  const Eigen::VectorXd& q = model.nominalConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  EXPECT_THROW_WITH(world.step(Eigen::VectorXd::Zero(model.na() - 1)), std::invalid_argument,
                    "World::step", "tau (na)", ("expected " + std::to_string(model.na())).c_str());
  EXPECT_THROW_WITH(world.step(Eigen::VectorXd::Zero(model.na() + 1)), std::invalid_argument,
                    "World::step", "tau (na)");
  EXPECT_THROW_WITH(world.reset(q.head(3), v), std::invalid_argument, "World::reset", "q (nq)");
  EXPECT_THROW_WITH(world.reset(q, v.head(3)), std::invalid_argument, "World::reset", "v (nv)");
  // A rejected step leaves the world where it was.
  EXPECT_EQ(world.time(), 0.0);
  EXPECT_NO_THROW(world.step(Eigen::VectorXd::Zero(model.na())));
  EXPECT_GT(world.time(), 0.0);
}

}  // namespace
