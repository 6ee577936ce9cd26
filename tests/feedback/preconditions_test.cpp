// solveCare checks that A, S and Q are all n x n, in every build type.

#include <gtest/gtest.h>

#include <stdexcept>

#include "mocca/feedback/riccati.hpp"
#include "support/throws.hpp"

namespace {

TEST(RiccatiPreconditions, MismatchedSizesThrow) {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd I3 = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW_WITH(mocca::feedback::solveCare(I2, I3, I2), std::invalid_argument, "solveCare",
                    "S's rows", "has 3", "expected 2");
  EXPECT_THROW_WITH(mocca::feedback::solveCare(I2, I2, Eigen::MatrixXd::Identity(2, 3)),
                    std::invalid_argument, "Q's columns");
  EXPECT_THROW_WITH(mocca::feedback::solveCare(Eigen::MatrixXd::Identity(2, 3), I2, I2),
                    std::invalid_argument, "A's columns");
  EXPECT_TRUE(mocca::feedback::solveCare(-I2, I2, I2).converged);
}

}  // namespace
