// The capture-point geometry: the convex-hull test on known polygons, and the bound on one sole
// against its closed form.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mocca/common/paths.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/capture_point.hpp"

namespace {

using mocca::scenario::insideConvexHull;

TEST(CapturePoint, InsideConvexHullOfPointsInAnyOrder) {
  // A 2 × 1 rectangle's corners, listed out of hull order, with an interior point among them.
  const std::vector<Eigen::Vector2d> pts = {{1, 0.5}, {-1, -0.5}, {0.2, 0.1}, {-1, 0.5}, {1, -0.5}};
  EXPECT_TRUE(insideConvexHull(pts, {0, 0}));
  EXPECT_TRUE(insideConvexHull(pts, {0.99, 0.49}));
  EXPECT_TRUE(insideConvexHull(pts, {1, 0.5}));  // a corner: the boundary is inside
  EXPECT_FALSE(insideConvexHull(pts, {1.01, 0}));
  EXPECT_FALSE(insideConvexHull(pts, {0, -0.51}));
  // A triangle: the point beyond its hypotenuse, inside its bounding box, is outside.
  const std::vector<Eigen::Vector2d> tri = {{0, 0}, {1, 0}, {0, 1}};
  EXPECT_TRUE(insideConvexHull(tri, {0.4, 0.4}));
  EXPECT_FALSE(insideConvexHull(tri, {0.6, 0.6}));
}

TEST(CapturePoint, SoleCornersAreTheSolesRectangle) {
  const auto model =
      mocca::robot::RobotModel::fromYaml(mocca::sourceDir() / "robots/humanoid.yaml");
  const int left = model.frameIndex("left_foot");
  ASSERT_GE(left, 0);
  mocca::robot::RobotData data(model);
  data.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()));
  const auto corners = mocca::scenario::soleCorners(model, data, {left});
  ASSERT_EQ(corners.size(), 4u);
  const auto& he = model.frames()[left].half_extents;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& c : corners) {
    const Eigen::Vector2d d = c - data.position(left).head<2>();
    // The sole is axis-aligned in the nominal posture.
    EXPECT_NEAR(std::abs(d.x()), he.x(), 1e-6);
    EXPECT_NEAR(std::abs(d.y()), he.y(), 1e-6);
    sum += d;
  }
  EXPECT_LT(sum.norm(), 1e-9);
}

TEST(CapturePoint, BoundOfOneSoleIsItsEdgeFromTheCapturePoint) {
  using mocca::scenario::capturePointBound;
  constexpr double pi = std::numbers::pi;
  const auto model =
      mocca::robot::RobotModel::fromYaml(mocca::sourceDir() / "robots/humanoid.yaml");
  const int left = model.frameIndex("left_foot");
  ASSERT_GE(left, 0);
  mocca::robot::RobotData data(model);
  const Eigen::VectorXd& q = model.nominalConfiguration();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  data.update(q, v);
  ASSERT_LT((data.rotation(left) - Eigen::Matrix3d::Identity()).norm(), 1e-6);  // axis-aligned
  const double m = model.totalMass();
  // The nominal CoM is between the feet: inside both soles' hull, outside the left sole alone.
  const double both_left = capturePointBound(model, data, pi / 2);
  EXPECT_GT(both_left, 0.0);
  EXPECT_EQ(capturePointBound(model, data, pi / 2, {left}), 0.0);
  // A base velocity that puts the capture point r + ṙ/ω over the left sole's centre: the bound
  // along ±x and ±y is m ω times the sole's half extent, sideways less than the two soles'.
  const double omega = std::sqrt(-model.gravity().z() / (data.com().z() - data.position(left).z()));
  v.head<2>() = omega * (data.position(left) - data.com()).head<2>();
  data.update(q, v);
  ASSERT_LT((data.comVelocity().head<2>() - v.head<2>()).norm(), 1e-9);  // a pure translation
  const auto& he = model.frames()[left].half_extents;
  EXPECT_NEAR(capturePointBound(model, data, 0.0, {left}), m * omega * he.x(), 1e-6);
  EXPECT_NEAR(capturePointBound(model, data, pi, {left}), m * omega * he.x(), 1e-6);
  EXPECT_NEAR(capturePointBound(model, data, pi / 2, {left}), m * omega * he.y(), 1e-6);
  EXPECT_NEAR(capturePointBound(model, data, -pi / 2, {left}), m * omega * he.y(), 1e-6);
  EXPECT_LT(m * omega * he.y(), both_left);
  // 0.1 m/s more forward moves the capture point by 0.1 / ω: the bound is m (ω h_x ∓ 0.1).
  v[0] += 0.1;
  data.update(q, v);
  EXPECT_NEAR(capturePointBound(model, data, 0.0, {left}), m * (omega * he.x() - 0.1), 1e-6);
  EXPECT_NEAR(capturePointBound(model, data, pi, {left}), m * (omega * he.x() + 0.1), 1e-6);
}

}  // namespace
