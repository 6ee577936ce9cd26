// The wrench-cone builders check their arguments in every build type.

#include <gtest/gtest.h>

#include <stdexcept>

#include "mocca/contact/wrench_cone.hpp"
#include "support/throws.hpp"

namespace {

using mocca::contact::pointFrictionCone;
using mocca::contact::surfaceWrenchCone;

TEST(WrenchConePreconditions, BadArgumentsThrowNamingTheValue) {
  const Eigen::Vector2d half(0.1, 0.05);
  EXPECT_THROW_WITH(surfaceWrenchCone(half, -0.5, 4), std::invalid_argument, "surfaceWrenchCone",
                    "friction", "-0.5");
  EXPECT_THROW_WITH(surfaceWrenchCone(half, 0.7, 2), std::invalid_argument, "facets", "got 2");
  EXPECT_THROW_WITH(surfaceWrenchCone(Eigen::Vector2d(0.1, 0.0), 0.7, 4), std::invalid_argument,
                    "half_extents");
  Eigen::MatrixXd wrong(15, 6);
  EXPECT_THROW_WITH(surfaceWrenchCone(half, 0.7, 4, wrong), std::invalid_argument, "A's rows",
                    "has 15", "expected 16");
  Eigen::MatrixXd narrow(16, 5);
  EXPECT_THROW_WITH(surfaceWrenchCone(half, 0.7, 4, narrow), std::invalid_argument, "A's columns");
  EXPECT_THROW_WITH(pointFrictionCone(0.0, 4), std::invalid_argument, "pointFrictionCone");
  Eigen::MatrixXd right(16, 6);
  EXPECT_NO_THROW(surfaceWrenchCone(half, 0.7, 4, right));
}

}  // namespace
