#pragma once
// The no-stepping capture-point geometry: the support polygon of a set of soles and the bound on
// an impulse that keeps the instantaneous capture point inside it.

#include <Eigen/Core>
#include <vector>

#include "mocca/robot/robot_data.hpp"

namespace mocca::scenario {

/// The corners of the soles `soles` (robot frames), projected on the ground plane (world x, y)
/// [m]: four per sole, the support polygon being their convex hull.
std::vector<Eigen::Vector2d> soleCorners(const robot::RobotModel& model,
                                         const robot::RobotData& data,
                                         const std::vector<int>& soles);

/// Whether p lies in the convex hull of `pts` (boundary included): on the inner side of every
/// hull edge (the pairs of points with all others on their left, counter-clockwise).
bool insideConvexHull(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& p);

/// The no-stepping capture-point bound on an impulse along the horizontal direction `angle_rad`:
/// the largest J for which the instantaneous capture point r + ṙ / ω + J / (m ω),
/// ω = sqrt(g / z), z the CoM's height above the support soles, stays inside the support polygon
/// (the convex hull of the corners of the soles `support_feet`, robot frames; empty: every foot
/// of the model) [N·s]. 0 if the capture point is outside already.
double capturePointBound(const robot::RobotModel& model, const robot::RobotData& data,
                         double angle_rad, const std::vector<int>& support_feet = {});

}  // namespace mocca::scenario
