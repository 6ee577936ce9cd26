// The smoothsteps of mocca/common/smoothstep.hpp: end values, flat ends (C¹ cubic, C² quintic),
// and derivatives against central finite differences.

#include <gtest/gtest.h>

#include "mocca/common/smoothstep.hpp"

namespace {

TEST(CubicSmoothstep, RampsFromZeroToOneWithFlatEndsAndMatchingDerivatives) {
  EXPECT_EQ(mocca::cubicSmoothstep(-0.5).x, 0.0);
  EXPECT_EQ(mocca::cubicSmoothstep(1.5).x, 1.0);
  EXPECT_DOUBLE_EQ(mocca::cubicSmoothstep(0.5).x, 0.5);
  EXPECT_EQ(mocca::cubicSmoothstep(0.0).dx, 0.0);
  EXPECT_NEAR(mocca::cubicSmoothstep(1.0).dx, 0.0, 1e-15);
  const double h = 1e-6;
  for (double u : {0.1, 0.3, 0.7, 0.9}) {
    const auto r = mocca::cubicSmoothstep(u);
    EXPECT_NEAR(r.dx, (mocca::cubicSmoothstep(u + h).x - mocca::cubicSmoothstep(u - h).x) / (2 * h),
                1e-8);
    EXPECT_NEAR(r.ddx,
                (mocca::cubicSmoothstep(u + h).dx - mocca::cubicSmoothstep(u - h).dx) / (2 * h),
                1e-6);
  }
}

TEST(SmoothRamp, IsTheQuinticOverTimeWithFlatEndsAndMatchingDerivatives) {
  const double ta = 1.0, tb = 3.0, h = 1e-6;
  EXPECT_EQ(mocca::smoothRamp(0.5, ta, tb).x, 0.0);
  EXPECT_EQ(mocca::smoothRamp(3.5, ta, tb).x, 1.0);
  EXPECT_DOUBLE_EQ(mocca::smoothRamp(2.0, ta, tb).x, 0.5);
  EXPECT_EQ(mocca::smoothRamp(2.0, 2.0, 2.0).x, 1.0);  // a step at t_a
  for (double t : {1.2, 1.9, 2.6, 2.95}) {
    const auto r = mocca::smoothRamp(t, ta, tb);
    EXPECT_NEAR(r.dx,
                (mocca::smoothRamp(t + h, ta, tb).x - mocca::smoothRamp(t - h, ta, tb).x) / (2 * h),
                1e-8);
    EXPECT_NEAR(
        r.ddx,
        (mocca::smoothRamp(t + h, ta, tb).dx - mocca::smoothRamp(t - h, ta, tb).dx) / (2 * h),
        1e-6);
  }
  // C²: slope and curvature vanish at both ends.
  EXPECT_NEAR(mocca::smoothRamp(ta + 1e-9, ta, tb).dx, 0.0, 1e-12);
  EXPECT_NEAR(mocca::smoothRamp(tb - 1e-9, ta, tb).ddx, 0.0, 1e-6);
}

}  // namespace
