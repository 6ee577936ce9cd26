#include "mocca/contact/wrench_cone.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "mocca/common/check.hpp"

namespace mocca::contact {

namespace {
// Rows [cos(theta_i), sin(theta_i), -mu cos(pi/n)] of the n-faced pyramid inscribed in the cone of
// half-angle atan(mu), face normals at theta_i = 2 pi i / n (n = 4: |f_x|, |f_y| <= mu/sqrt(2)
// f_z).
void frictionRows(double mu, int facets, Eigen::Ref<Eigen::MatrixXd> rows) {
  const double inner = mu * std::cos(std::numbers::pi / facets);
  for (int i = 0; i < facets; ++i) {
    const double theta = 2.0 * std::numbers::pi * i / facets;
    rows(i, 0) = std::abs(std::cos(theta)) < 1e-15 ? 0.0 : std::cos(theta);
    rows(i, 1) = std::abs(std::sin(theta)) < 1e-15 ? 0.0 : std::sin(theta);
    rows(i, 2) = -inner;
  }
}
// The parameters every cone needs, checked in every build type (cheap: a few comparisons).
void checkConeParameters(const char* where, double friction, int facets) {
  if (!(friction > 0.0)) {
    throwInvalidArgument(where, "friction must be > 0, got " + std::to_string(friction));
  }
  if (facets < 3) {
    throwInvalidArgument(where, "facets must be >= 3, got " + std::to_string(facets));
  }
}
}  // namespace

void surfaceWrenchCone(const Eigen::Vector2d& half_extents, double friction, int facets,
                       Eigen::Ref<Eigen::MatrixXd> A) {
  constexpr const char* kWhere = "contact::surfaceWrenchCone";
  checkConeParameters(kWhere, friction, facets);
  if (!(half_extents.x() > 0.0 && half_extents.y() > 0.0)) {
    throwInvalidArgument(kWhere, "half_extents must be > 0, got (" +
                                     std::to_string(half_extents.x()) + ", " +
                                     std::to_string(half_extents.y()) + ")");
  }
  checkSize(kWhere, "A's rows (facets + 12)", A.rows(), surfaceWrenchConeRows(facets));
  checkSize(kWhere, "A's columns", A.cols(), 6);
  const double X = half_extents.x();
  const double Y = half_extents.y();
  const double mu = friction / std::numbers::sqrt2;  // inscribed four-sided pyramid (Caron et al.)
  A.setZero();
  frictionRows(friction, facets, A.block(0, 0, facets, 3));
  int row = facets;
  // CoP: |tau_x| <= Y f_z, |tau_y| <= X f_z.
  for (const double s : {1.0, -1.0}) {
    A(row, 3) = s;
    A(row, 2) = -Y;
    ++row;
    A(row, 4) = s;
    A(row, 2) = -X;
    ++row;
  }
  // Normal torque (Caron et al. 2015, Eq. for tau_min and tau_max), for all sign pairs (s1, s2):
  //   tau_z >= -mu (X+Y) f_z + |Y f_x - mu tau_x| + |X f_y - mu tau_y|
  //   tau_z <=  mu (X+Y) f_z - |Y f_x + mu tau_x| - |X f_y + mu tau_y|
  for (const double s1 : {1.0, -1.0}) {
    for (const double s2 : {1.0, -1.0}) {
      // s1 (Y f_x - mu tau_x) + s2 (X f_y - mu tau_y) - mu (X+Y) f_z - tau_z <= 0
      A(row, 0) = s1 * Y;
      A(row, 1) = s2 * X;
      A(row, 2) = -mu * (X + Y);
      A(row, 3) = -s1 * mu;
      A(row, 4) = -s2 * mu;
      A(row, 5) = -1.0;
      ++row;
      // s1 (Y f_x + mu tau_x) + s2 (X f_y + mu tau_y) - mu (X+Y) f_z + tau_z <= 0
      A(row, 0) = s1 * Y;
      A(row, 1) = s2 * X;
      A(row, 2) = -mu * (X + Y);
      A(row, 3) = s1 * mu;
      A(row, 4) = s2 * mu;
      A(row, 5) = 1.0;
      ++row;
    }
  }
}

Eigen::Matrix<double, Eigen::Dynamic, 6> surfaceWrenchCone(const Eigen::Vector2d& half_extents,
                                                           double friction, int facets) {
  Eigen::MatrixXd A(surfaceWrenchConeRows(facets), 6);
  surfaceWrenchCone(half_extents, friction, facets, A);
  return A;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> pointFrictionCone(double friction, int facets) {
  checkConeParameters("contact::pointFrictionCone", friction, facets);
  Eigen::Matrix<double, Eigen::Dynamic, 3> A(facets, 3);
  Eigen::MatrixXd fr(facets, 3);
  frictionRows(friction, facets, fr);
  A = fr;
  return A;
}

Eigen::MatrixXd contactWrenchCone(const ContactSurface& surface, int facets) {
  if (surface.type == ContactType::kSurface) {
    return surfaceWrenchCone(surface.half_extents, surface.friction, facets);
  }
  return pointFrictionCone(surface.friction, facets);
}

Eigen::Vector2d centerOfPressure(const Eigen::Matrix<double, 6, 1>& w_C) {
  if (w_C(2) <= 1e-9) return Eigen::Vector2d::Zero();
  return {-w_C(4) / w_C(2), w_C(3) / w_C(2)};
}

double copMargin(const Eigen::Matrix<double, 6, 1>& w_C, const Eigen::Vector2d& half_extents) {
  const Eigen::Vector2d cop = centerOfPressure(w_C);
  return std::min(half_extents.x() - std::abs(cop.x()), half_extents.y() - std::abs(cop.y()));
}

}  // namespace mocca::contact
