// The CoP bound on a momentum law's linear-momentum rate (momentum_feedback.hpp, boundRateByCop).
// Fixed-size throughout: the 1 kHz path allocates nothing.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "mocca/feedback/momentum_feedback.hpp"

namespace mocca::feedback {
namespace {

constexpr int kMaxPoints = 4 * kMaxContacts;
using Points = std::array<Eigen::Vector2d, kMaxPoints + 1>;

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain: the counter-clockwise hull of pts[0, n) into hull (collinear points
// dropped); returns its vertex count. Sorts pts in place.
int convexHull(Points& pts, int n, Points* hull) {
  std::sort(pts.begin(), pts.begin() + n, [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (n < 3) return 0;
  int k = 0;
  for (int i = 0; i < n; ++i) {  // lower hull
    while (k >= 2 && cross((*hull)[k - 2], (*hull)[k - 1], pts[i]) <= 0.0) --k;
    (*hull)[k++] = pts[i];
  }
  for (int i = n - 2, lo = k + 1; i >= 0; --i) {  // upper hull
    while (k >= lo && cross((*hull)[k - 2], (*hull)[k - 1], pts[i]) <= 0.0) --k;
    (*hull)[k++] = pts[i];
  }
  return k - 1;  // the last point repeats the first
}

bool inside(const Points& hull, int m, const Eigen::Vector2d& p) {
  for (int i = 0; i < m; ++i) {
    if (cross(hull[i], hull[(i + 1) % m], p) < -1e-12) return false;
  }
  return true;
}

// The largest s ≥ 0 with p0 + s d in the hull (p0 inside), at most 1.
double rayExit(const Points& hull, int m, const Eigen::Vector2d& p0, const Eigen::Vector2d& d) {
  double s = 1.0;
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % m] - hull[i];
    const Eigen::Vector2d n(e.y(), -e.x());  // outward for a counter-clockwise hull
    const double nd = n.dot(d);
    if (nd <= 0.0) continue;
    s = std::min(s, std::max(0.0, n.dot(hull[i] - p0) / nd));
  }
  return s;
}

// The signed distance [m] of p to the nearest edge line of the counter-clockwise hull (m ≥ 3
// vertices): positive inside, negative outside.
double depth(const Points& hull, int m, const Eigen::Vector2d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % m] - hull[i];
    const double len = e.norm();
    if (!(len > 0.0)) continue;
    const Eigen::Vector2d n(e.y() / len, -e.x() / len);  // outward unit normal
    d = std::min(d, n.dot(hull[i] - p));
  }
  return d;
}

// The active soles' support polygon shrunk by margin_m (hull, m vertices) and their mean height
// z_s. false: no active slot (hull and z_s untouched).
bool supportPolygon(std::span<const ContactMeasurement> contacts, double margin_m, Points* hull,
                    int* m, double* z_s) {
  Points pts;
  int n = 0, active = 0;
  double z = 0.0;
  const int nc = std::min(static_cast<int>(contacts.size()), kMaxContacts);
  for (int i = 0; i < nc; ++i) {
    const contact::ContactSurface& c = contacts[i].surface;
    if (!contacts[i].active || !c.p_WC.allFinite() || !c.R_WC.allFinite()) continue;
    ++active;
    z += c.p_WC.z();
    if (c.type == contact::ContactType::kPoint) {
      pts[n++] = c.p_WC.head<2>();
      continue;
    }
    const Eigen::Array2d half =
        (c.half_extents.array() - std::max(0.0, margin_m)).max(0.5 * c.half_extents.array());
    for (int sx = -1; sx <= 1; sx += 2) {
      for (int sy = -1; sy <= 1; sy += 2) {
        const Eigen::Vector3d corner(sx * half.x(), sy * half.y(), 0.0);
        pts[n++] = (c.p_WC + c.R_WC * corner).head<2>();
      }
    }
  }
  if (active == 0) return false;
  *z_s = z / active;
  *m = convexHull(pts, n, hull);
  return true;
}

}  // namespace

Eigen::Vector2d impliedZmp(double mass, const Eigen::Vector3d& gravity_W,
                           const Eigen::Vector3d& r_W, double z_s, const Eigen::Vector3d& ldot) {
  const Eigen::Vector3d f = ldot - mass * gravity_W;
  return r_W.head<2>() - (r_W.z() - z_s) * f.head<2>() / f.z();
}

double boundRateByCop(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_W,
                      std::span<const ContactMeasurement> contacts, double margin_m,
                      const Vector6& ref_rate, Vector6* rate) {
  if (!rate->allFinite() || !ref_rate.allFinite() || !r_W.allFinite()) return 1.0;
  Points hull;
  int m = 0;
  double z_s = 0.0;
  if (!supportPolygon(contacts, margin_m, &hull, &m, &z_s)) return 1.0;
  const Eigen::Vector3d ldot = rate->head<3>();
  const double f_z = ldot.z() - mass * gravity_W.z();
  if (m < 3 || !(r_W.z() - z_s > 0.0) || !(f_z > 0.0)) return 1.0;
  const Eigen::Vector2d p1 = impliedZmp(mass, gravity_W, r_W, z_s, ldot);
  if (inside(hull, m, p1)) return 1.0;
  // The anchor the bounded part is measured from: the plan's l̇*_xy if its ZMP is inside, else 0.
  Eigen::Vector2d anchor = ref_rate.head<2>();
  Eigen::Vector2d p0 = impliedZmp(mass, gravity_W, r_W, z_s, {anchor.x(), anchor.y(), ldot.z()});
  if (!inside(hull, m, p0)) {
    anchor.setZero();
    p0 = impliedZmp(mass, gravity_W, r_W, z_s, {0.0, 0.0, ldot.z()});
    if (!inside(hull, m, p0)) return 1.0;
  }
  const double s = rayExit(hull, m, p0, p1 - p0);
  rate->head<2>() = anchor + s * (rate->head<2>() - anchor);
  return s;
}

double captureMargin(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_W,
                     const Eigen::Vector3d& l_W, std::span<const ContactMeasurement> contacts,
                     const CopBound& bound) {
  const double margin = bound.margin_m, least = bound.min_margin_m;
  if (!(least > 0.0) || !(least < margin)) return margin;
  if (!r_W.allFinite() || !l_W.allFinite() || !(mass > 0.0) || !(gravity_W.z() < 0.0)) {
    return margin;
  }
  Points hull;
  int m = 0;
  double z_s = 0.0;
  if (!supportPolygon(contacts, 0.0, &hull, &m, &z_s) || m < 3) return margin;
  const double h = r_W.z() - z_s;
  if (!(h > 0.0)) return margin;
  const double omega = std::sqrt(-gravity_W.z() / h);
  const Eigen::Vector2d xi = r_W.head<2>() + l_W.head<2>() / (mass * omega);
  return std::clamp(depth(hull, m, xi) - least, least, margin);
}

double boundRateByCop(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_W,
                      const Eigen::Vector3d& l_W, std::span<const ContactMeasurement> contacts,
                      const CopBound& bound, const Vector6& ref_rate, Vector6* rate) {
  const double margin = captureMargin(mass, gravity_W, r_W, l_W, contacts, bound);
  return boundRateByCop(mass, gravity_W, r_W, contacts, margin, ref_rate, rate);
}

double copFeedbackScale(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_W,
                        std::span<const ContactMeasurement> contacts, double margin_m,
                        const Eigen::Vector3d& ldot_ff, const Eigen::Vector3d& ldot) {
  if (!ldot.allFinite() || !ldot_ff.allFinite() || !r_W.allFinite()) return 1.0;
  Points hull;
  int m = 0;
  double z_s = 0.0;
  if (!supportPolygon(contacts, margin_m, &hull, &m, &z_s)) return 1.0;
  const double f1 = ldot.z() - mass * gravity_W.z(), f0 = ldot_ff.z() - mass * gravity_W.z();
  if (m < 3 || !(r_W.z() - z_s > 0.0) || !(f1 > 0.0) || !(f0 > 0.0)) return 1.0;
  const Eigen::Vector2d p1 = impliedZmp(mass, gravity_W, r_W, z_s, ldot);
  if (inside(hull, m, p1)) return 1.0;
  const Eigen::Vector2d p0 = impliedZmp(mass, gravity_W, r_W, z_s, ldot_ff);
  if (!inside(hull, m, p0)) return 1.0;
  // l̇(α) = l̇_ff + α (l̇ − l̇_ff) puts the ZMP at p0 + s (p1 − p0) with
  // s = α f1 / ((1 − α) f0 + α f1) (f0, f1 > 0: a segment); inverted at the polygon's exit s.
  const double s = rayExit(hull, m, p0, p1 - p0);
  const double den = s * f0 + (1.0 - s) * f1;
  return den > 0.0 ? std::clamp(s * f0 / den, 0.0, 1.0) : 0.0;
}

}  // namespace mocca::feedback
