#include "mocca/contact/wrench_cone.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

namespace mocca::contact {
namespace {

using Wrench = Eigen::Matrix<double, 6, 1>;

// The wrench at the sole centre of forces f_i applied at the four corners (+-X, +-Y, 0).
Wrench wrenchOfCorners(const Eigen::Vector2d& half, const Eigen::Matrix<double, 3, 4>& f) {
  Wrench w = Wrench::Zero();
  int i = 0;
  for (double sx : {1.0, -1.0}) {
    for (double sy : {1.0, -1.0}) {
      const Eigen::Vector3d p(sx * half.x(), sy * half.y(), 0.0);
      w.head<3>() += f.col(i);
      w.tail<3>() += p.cross(f.col(i));
      ++i;
    }
  }
  return w;
}

TEST(SurfaceWrenchCone, HasCaronsSixteenRowsForFourFacets) {
  const auto A = surfaceWrenchCone({0.1, 0.06}, 0.8, 4);
  EXPECT_EQ(A.rows(), 16);
  EXPECT_EQ(surfaceWrenchConeRows(4), 16);
  EXPECT_EQ(surfaceWrenchCone({0.1, 0.06}, 0.8, 8).rows(), 20);
}

// Inner approximation: every sum of corner forces inside the inscribed square pyramids
// (|f_x|, |f_y| <= mu/sqrt(2) f_z) is admissible.
TEST(SurfaceWrenchCone, ContainsEveryWrenchOfAdmissibleCornerForces) {
  const Eigen::Vector2d half(0.11, 0.06);
  const double mu = 0.7;
  const double mu_in = mu / std::numbers::sqrt2;
  const auto A = surfaceWrenchCone(half, mu, 4);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  double worst = -1e9;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Matrix<double, 3, 4> f;
    for (int i = 0; i < 4; ++i) {
      const double fz = 100.0 * pos(rng);
      // Extreme points are the most demanding: push half the samples to the pyramid edges.
      const double ax = trial % 2 ? (u(rng) > 0 ? 1.0 : -1.0) : u(rng);
      const double ay = trial % 2 ? (u(rng) > 0 ? 1.0 : -1.0) : u(rng);
      f.col(i) << ax * mu_in * fz, ay * mu_in * fz, fz;
    }
    worst = std::max(worst, (A * wrenchOfCorners(half, f)).maxCoeff());
  }
  EXPECT_LE(worst, 1e-9);
}

// Tightness: the rows are attained by corner forces (normal torque, CoP, friction), so the set is
// not smaller than it must be.
TEST(SurfaceWrenchCone, BoundsAreAttained) {
  const Eigen::Vector2d half(0.1, 0.06);
  const double mu = 0.8, mu_in = mu / std::numbers::sqrt2;
  const auto A = surfaceWrenchCone(half, mu, 4);
  // Largest normal torque: every corner pushes tangentially around the centre.
  Eigen::Matrix<double, 3, 4> f;
  int i = 0;
  for (double sx : {1.0, -1.0}) {
    for (double sy : {1.0, -1.0}) {
      f.col(i++) << -sy * mu_in * 10.0, sx * mu_in * 10.0, 10.0;
    }
  }
  const Wrench w = wrenchOfCorners(half, f);
  EXPECT_NEAR(w(5), mu_in * (half.x() + half.y()) * 40.0, 1e-12);
  EXPECT_NEAR((A * w).maxCoeff(), 0.0, 1e-12);
  Wrench more = w;
  more(5) *= 1.01;
  EXPECT_GT((A * more).maxCoeff(), 1e-6);
  // CoP on the rectangle's edge is admissible, beyond it is not.
  Wrench edge = Wrench::Zero();
  edge(2) = 100.0;
  edge(4) = -half.x() * 100.0;  // p_x = -tau_y / f_z = X
  EXPECT_LE((A * edge).maxCoeff(), 1e-12);
  edge(4) *= 1.01;
  EXPECT_GT((A * edge).maxCoeff(), 1e-6);
  // Friction at the inscribed pyramid's face is admissible, beyond it is not.
  Wrench slide = Wrench::Zero();
  slide << mu_in * 100.0, 0.0, 100.0, 0.0, 0.0, 0.0;
  EXPECT_LE((A * slide).maxCoeff(), 1e-12);
  slide(0) *= 1.01;
  EXPECT_GT((A * slide).maxCoeff(), 1e-6);
  // No pull.
  Wrench pull = Wrench::Zero();
  pull(2) = -1.0;
  EXPECT_GT((A * pull).maxCoeff(), 0.0);
}

TEST(PointFrictionCone, IsInscribedInTheCoulombCone) {
  const double mu = 0.6;
  for (int facets : {3, 4, 8, 16}) {
    const auto A = pointFrictionCone(mu, facets);
    ASSERT_EQ(A.rows(), facets);
    for (int k = 0; k < 360; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 360.0;
      // On the Coulomb cone's boundary: admissible only at the pyramid's edges (a vertex
      // direction); strictly inside at 99% of the pyramid's face distance.
      const Eigen::Vector3d boundary(mu * std::cos(a), mu * std::sin(a), 1.0);
      EXPECT_GE((A * boundary).maxCoeff(), -1e-12) << facets << " facets, angle " << a;
      const double inner = std::cos(std::numbers::pi / facets) * 0.99;
      const Eigen::Vector3d inside(inner * mu * std::cos(a), inner * mu * std::sin(a), 1.0);
      EXPECT_LT((A * inside).maxCoeff(), 0.0) << facets << " facets, angle " << a;
    }
    EXPECT_GT((A * Eigen::Vector3d(0.0, 0.0, -1.0)).maxCoeff(), 0.0);
  }
}

TEST(ContactWrenchCone, DispatchesOnTheSurfaceType) {
  ContactSurface s;
  s.half_extents = {0.1, 0.05};
  s.friction = 0.9;
  EXPECT_EQ(contactWrenchCone(s, 6), Eigen::MatrixXd(surfaceWrenchCone(s.half_extents, 0.9, 6)));
  s.type = ContactType::kPoint;
  EXPECT_EQ(contactWrenchCone(s, 6), Eigen::MatrixXd(pointFrictionCone(0.9, 6)));
}

TEST(CenterOfPressure, FollowsTheSignConvention) {
  Wrench w = Wrench::Zero();
  w << 0.0, 0.0, 200.0, 4.0, -10.0, 0.0;
  const Eigen::Vector2d p = centerOfPressure(w);
  EXPECT_DOUBLE_EQ(p.x(), 10.0 / 200.0);  // p_x = -tau_y / f_z
  EXPECT_DOUBLE_EQ(p.y(), 4.0 / 200.0);   // p_y = tau_x / f_z
  // The CoP is where a pure force gives the same torque: tau = p x f.
  const Eigen::Vector3d tau =
      Eigen::Vector3d(p.x(), p.y(), 0.0).cross(Eigen::Vector3d(0, 0, 200.0));
  EXPECT_NEAR(tau.x(), 4.0, 1e-12);
  EXPECT_NEAR(tau.y(), -10.0, 1e-12);
  EXPECT_EQ(centerOfPressure(Wrench::Zero()), Eigen::Vector2d::Zero());
}

TEST(CopMargin, IsTheDistanceToTheNearestSoleEdge) {
  const Eigen::Vector2d half(0.10, 0.06);
  Wrench w = Wrench::Zero();
  w << 0.0, 0.0, 200.0, 4.0, -10.0, 0.0;       // CoP (0.05, 0.02)
  EXPECT_DOUBLE_EQ(copMargin(w, half), 0.04);  // min(0.10 − 0.05, 0.06 − 0.02)
  w(3) = -10.0;                                // CoP (0.05, −0.05): the side edge is nearer
  EXPECT_DOUBLE_EQ(copMargin(w, half), 0.06 - 0.05);
  w(4) = 30.0;  // CoP (−0.15, −0.05): outside the sole, behind its heel
  EXPECT_DOUBLE_EQ(copMargin(w, half), 0.10 - 0.15);
}

}  // namespace
}  // namespace mocca::contact
