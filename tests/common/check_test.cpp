// mocca/common/check.hpp: size checks that hold in every build type, with a message naming the
// function, the argument and both sizes.

#include <gtest/gtest.h>

#include <stdexcept>

#include "mocca/common/check.hpp"
#include "support/throws.hpp"

namespace {

TEST(CheckSize, PassesEqualSizesAndNamesBothOtherwise) {
  EXPECT_NO_THROW(mocca::checkSize("f", "x (n)", 3, 3));
  EXPECT_THROW_WITH(mocca::checkSize("World::step", "tau (na)", 29, 30), std::invalid_argument,
                    "World::step: tau (na) has 29 entries, expected 30");
  EXPECT_THROW_WITH(mocca::throwInvalidArgument("g", "friction must be > 0, got -1"),
                    std::invalid_argument, "g: friction must be > 0, got -1");
}

}  // namespace
