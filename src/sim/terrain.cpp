#include "mocca/sim/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "mocca/common/error.hpp"

namespace mocca::sim {

namespace {

constexpr double kGroundHeightTolerance = 1e-4;  // [m]
constexpr double kGroundNormalTolerance = 1e-3;  // [rad]
constexpr double kSamePosition = 1e-3;           // [m]
constexpr double kSameRotation = 1e-3;           // ‖R_a − R_b‖_F
constexpr double kMinNormalZ = 0.1;              // cos of the steepest stone (≈ 84°)

// An oriented box: centre, axes (R's columns), half-extents.
struct Box {
  Eigen::Vector3d c;
  Eigen::Matrix3d R;
  Eigen::Vector3d h;
};

// Separating-axis test: the boxes' interiors intersect (touching faces do not count).
bool intersect(const Box& a, const Box& b) {
  const Eigen::Vector3d d = b.c - a.c;
  auto separatedAlong = [&](const Eigen::Vector3d& axis) {
    const double n = axis.norm();
    if (n < 1e-9) return false;  // parallel edges: the face axes decide
    const Eigen::Vector3d l = axis / n;
    const double ra = (a.R.transpose() * l).cwiseAbs().dot(a.h);
    const double rb = (b.R.transpose() * l).cwiseAbs().dot(b.h);
    return std::abs(l.dot(d)) >= ra + rb - 1e-9;
  };
  for (int i = 0; i < 3; ++i) {
    if (separatedAlong(a.R.col(i)) || separatedAlong(b.R.col(i))) return false;
    for (int j = 0; j < 3; ++j) {
      if (separatedAlong(a.R.col(i).cross(b.R.col(j)))) return false;
    }
  }
  return true;
}

struct Source {
  int effector, contact;
};

// A surface that needs a stone (or, for the ground, only a clear space above it).
struct Site {
  contact::ContactSurface surface;
  Eigen::Vector2d half_extents;  // the largest sole on it [m]
  std::vector<Source> sources;
};

std::string fieldOf(const Source& s) {
  return "effectors[" + std::to_string(s.effector) + "].contacts[" + std::to_string(s.contact) +
         "]";
}

std::string str(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

// The space `clearance` above the site's sole area (sole + margin).
Box keepOut(const Site& s, const TerrainOptions& o) {
  Box b;
  b.R = s.surface.R_WC;
  b.h = Eigen::Vector3d(s.half_extents.x() + o.margin, s.half_extents.y() + o.margin,
                        0.5 * o.clearance);
  b.c = s.surface.p_WC + b.R.col(2) * b.h.z();
  return b;
}

void checkOptions(const contact::ContactPlan& plan, const TerrainOptions& o) {
  const std::string file = plan.file.string();
  if (!(o.margin >= 0.0))
    throw InputError(file, "terrain.margin", "must be >= 0, got " + str(o.margin));
  if (!(o.depth_below_ground > 0.0)) {
    throw InputError(file, "terrain.depth_below_ground",
                     "must be > 0, got " + str(o.depth_below_ground));
  }
  if (!(o.clearance > 0.0)) {
    throw InputError(file, "terrain.clearance", "must be > 0, got " + str(o.clearance));
  }
  if (!std::isfinite(o.ground_height)) {
    throw InputError(file, "terrain.ground_height", "must be finite, got " + str(o.ground_height));
  }
}

// Sorts the plan's surface contacts into ground sites and (merged) stone sites.
void collectSites(const contact::ContactPlan& plan, const TerrainOptions& o,
                  std::vector<Site>* ground, std::vector<Site>* stones) {
  const std::string file = plan.file.string();
  for (std::size_t i = 0; i < plan.effectors.size(); ++i) {
    const auto& e = plan.effectors[i];
    for (std::size_t j = 0; j < e.contacts.size(); ++j) {
      const auto& surface = e.contacts[j].surface;
      if (surface.type != contact::ContactType::kSurface) continue;
      const Source src{static_cast<int>(i), static_cast<int>(j)};
      if (onGround(surface, o.ground_height)) {
        ground->push_back({surface, surface.half_extents, {src}});
        continue;
      }
      if (surface.p_WC.z() < o.ground_height - kGroundHeightTolerance) {
        throw InputError(file, fieldOf(src),
                         "(" + e.name + ") lies below the ground (z " + str(surface.p_WC.z()) +
                             " m < " + str(o.ground_height) + " m): no stone can carry it");
      }
      if (!(surface.R_WC(2, 2) > kMinNormalZ)) {
        throw InputError(file, fieldOf(src),
                         "(" + e.name + ") has its normal's z " + str(surface.R_WC(2, 2)) +
                             ": too steep for a stone (needs > " + str(kMinNormalZ) + ")");
      }
      auto same = std::find_if(stones->begin(), stones->end(), [&](const Site& s) {
        return (s.surface.p_WC - surface.p_WC).norm() <= kSamePosition &&
               (s.surface.R_WC - surface.R_WC).norm() <= kSameRotation;
      });
      if (same == stones->end()) {
        stones->push_back({surface, surface.half_extents, {src}});
        continue;
      }
      if (std::abs(same->surface.friction - surface.friction) > 1e-12) {
        throw InputError(file, fieldOf(src),
                         "(" + e.name + ") is on the stone of " + fieldOf(same->sources[0]) +
                             " but with friction " + str(surface.friction) + " instead of " +
                             str(same->surface.friction));
      }
      same->half_extents = same->half_extents.cwiseMax(surface.half_extents);
      same->sources.push_back(src);
    }
  }
}

}  // namespace

bool onGround(const contact::ContactSurface& surface, double ground_height) {
  return std::abs(surface.p_WC.z() - ground_height) <= kGroundHeightTolerance &&
         surface.R_WC(2, 2) >= std::cos(kGroundNormalTolerance);
}

Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R) {
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                         std::atan2(R(1, 0), R(0, 0)));
}

std::vector<StoneSpec> stonesFromPlan(const contact::ContactPlan& plan,
                                      const TerrainOptions& options) {
  checkOptions(plan, options);
  std::vector<Site> ground, sites;
  collectSites(plan, options, &ground, &sites);

  std::vector<StoneSpec> stones;
  std::vector<Box> boxes;
  for (const Site& s : sites) {
    const Eigen::Matrix3d& R = s.surface.R_WC;
    StoneSpec stone;
    stone.top_center = s.surface.p_WC;
    stone.rpy = rpyFromRotation(R);
    const double hx = s.half_extents.x() + options.margin, hy = s.half_extents.y() + options.margin;
    // The bottom face's corners are p + R (±hx, ±hy, −2 hz): the highest at
    // p_z + |R20| hx + |R21| hy − 2 hz R22, which is to be ground − depth_below_ground.
    const double hz = (s.surface.p_WC.z() - options.ground_height + options.depth_below_ground +
                       std::abs(R(2, 0)) * hx + std::abs(R(2, 1)) * hy) /
                      (2.0 * R(2, 2));
    stone.half_extents = Eigen::Vector3d(hx, hy, hz);
    stone.friction = s.surface.friction;
    stones.push_back(stone);
    boxes.push_back({s.surface.p_WC - R.col(2) * hz, R, stone.half_extents});
  }

  // No stone may enter the space above another site's sole area.
  const std::string file = plan.file.string();
  auto check = [&](std::size_t stone, const Site& site, bool is_ground) {
    if (!intersect(boxes[stone], keepOut(site, options))) return;
    const Source& a = sites[stone].sources[0];
    const Source& b = site.sources[0];
    throw InputError(file, fieldOf(a),
                     "(" + plan.effectors[a.effector].name + "): its stone enters the " +
                         str(options.clearance) + " m above the sole area (sole + " +
                         str(options.margin) + " m) of " + fieldOf(b) + " (" +
                         plan.effectors[b.effector].name + (is_ground ? ", on the ground" : "") +
                         "): the two stones would overlap");
  };
  for (std::size_t i = 0; i < stones.size(); ++i) {
    for (std::size_t k = 0; k < sites.size(); ++k) {
      if (k != i) check(i, sites[k], false);
    }
    for (const Site& g : ground) check(i, g, true);
  }
  return stones;
}

}  // namespace mocca::sim
