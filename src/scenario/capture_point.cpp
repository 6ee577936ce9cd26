#include "mocca/scenario/capture_point.hpp"

#include <cmath>

namespace mocca::scenario {

std::vector<Eigen::Vector2d> soleCorners(const robot::RobotModel& model,
                                         const robot::RobotData& data,
                                         const std::vector<int>& soles) {
  std::vector<Eigen::Vector2d> pts;
  for (int f : soles) {
    const auto& he = model.frames()[f].half_extents;
    for (int sx : {-1, 1}) {
      for (int sy : {-1, 1}) {
        const Eigen::Vector3d c =
            data.position(f) + data.rotation(f) * Eigen::Vector3d(sx * he.x(), sy * he.y(), 0);
        pts.push_back(c.head<2>());
      }
    }
  }
  return pts;
}

bool insideConvexHull(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& p) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (i == j) continue;
      const Eigen::Vector2d e = pts[j] - pts[i];
      bool edge = true;
      for (const auto& q : pts) {
        const double cr = e.x() * (q - pts[i]).y() - e.y() * (q - pts[i]).x();
        if (cr < -1e-12) {
          edge = false;
          break;
        }
      }
      if (edge && e.x() * (p - pts[i]).y() - e.y() * (p - pts[i]).x() < 0) return false;
    }
  }
  return true;
}

double capturePointBound(const robot::RobotModel& model, const robot::RobotData& data,
                         double angle_rad, const std::vector<int>& support_feet) {
  const std::vector<int>& soles = support_feet.empty() ? model.feet() : support_feet;
  // Support polygon: the convex hull of the sole corners (projected on the ground).
  const std::vector<Eigen::Vector2d> pts = soleCorners(model, data, soles);
  double z_soles = 0.0;
  for (int f : soles) z_soles += data.position(f).z() / static_cast<double>(soles.size());
  const double z = data.com().z() - z_soles;
  const double omega = std::sqrt(-model.gravity().z() / z);
  // The instantaneous capture point before the push.
  const Eigen::Vector2d r = data.com().head<2>() + data.comVelocity().head<2>() / omega;
  const Eigen::Vector2d d(std::cos(angle_rad), std::sin(angle_rad));
  // The largest s with r + s d inside the hull, by bisection on "inside".
  double lo = 0.0, hi = 2.0;
  if (!insideConvexHull(pts, r)) return 0.0;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    (insideConvexHull(pts, r + mid * d) ? lo : hi) = mid;
  }
  return model.totalMass() * omega * lo;
}

}  // namespace mocca::scenario
