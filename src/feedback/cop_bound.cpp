// The CoP bound on a momentum law's linear-momentum rate (momentum_feedback.hpp, boundRateByCop).
// Fixed-size throughout: the 1 kHz path allocates nothing.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "mocca/feedback/momentum_feedback.hpp"

namespace mocca::feedback {
namespace {

using Points = std::array<Eigen::Vector2d, kMaxPolygon + 1>;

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

// One active slot as the torque-limited polygon sees it: its centre, its axes (W's x, y) and,
// per axis k, the half-extent h_k (shrunk; 0 for a point), the axis offset a_k and t_k = τ_k / F.
struct Sole {
  Eigen::Vector2d c, g[2];
  double h[2], a[2], t[2];
};

// δ_k's interval at load fraction w: [max(−w h, w a − t), min(w h, w a + t)] (a point if empty).
void interval(const Sole& s, int k, double w, double* lo, double* hi) {
  *lo = std::max(-w * s.h[k], w * s.a[k] - s.t[k]);
  *hi = std::min(w * s.h[k], w * s.a[k] + s.t[k]);
  if (*lo > *hi) *lo = *hi = std::clamp(w * s.a[k], -w * s.h[k], w * s.h[k]);
}

// The load fractions in (0, 1) where one of s's interval ends changes slope: w (a + h) = t and
// w (h − a) = t. Appended to w[*n] (at most 4).
void breakpoints(const Sole& s, bool mirrored, double* w, int* n) {
  for (int k = 0; k < 2; ++k) {
    for (const double den : {s.a[k] + s.h[k], s.h[k] - s.a[k]}) {
      if (!(den > 0.0) || !std::isfinite(s.t[k])) continue;
      const double b = s.t[k] / den;
      if (b > 0.0 && b < 1.0) w[(*n)++] = mirrored ? 1.0 - b : b;
    }
  }
}

// The corners of sole i's box at load fraction wi and of sole j's at 1 − wi (sj null: i alone),
// appended to pts (at most 16); false when they would not fit.
bool boxCorners(const Sole& si, double wi, const Sole* sj, Points* pts, int* n) {
  const int count = sj == nullptr ? 4 : 16;
  if (*n + count > kMaxPolygon) return false;
  double lo[4], hi[4];
  interval(si, 0, wi, &lo[0], &hi[0]);
  interval(si, 1, wi, &lo[1], &hi[1]);
  Eigen::Vector2d centre = wi * si.c;
  if (sj != nullptr) {
    interval(*sj, 0, 1.0 - wi, &lo[2], &hi[2]);
    interval(*sj, 1, 1.0 - wi, &lo[3], &hi[3]);
    centre += (1.0 - wi) * sj->c;
  }
  for (int m = 0; m < count; ++m) {
    Eigen::Vector2d p =
        centre + ((m & 1) ? hi[0] : lo[0]) * si.g[0] + ((m & 2) ? hi[1] : lo[1]) * si.g[1];
    if (sj != nullptr) {
      p += ((m & 4) ? hi[2] : lo[2]) * sj->g[0] + ((m & 8) ? hi[3] : lo[3]) * sj->g[1];
    }
    (*pts)[(*n)++] = p;
  }
  return true;
}

// The torque-limited polygon's points (supportPolygonOf's doc) into pts; the count.
int torqueLimitedPoints(const std::array<Sole, kMaxContacts>& soles, int ns, Points* pts) {
  int n = 0;
  for (int i = 0; i < ns; ++i) boxCorners(soles[i], 1.0, nullptr, pts, &n);
  for (int i = 0; i < ns; ++i) {
    for (int j = i + 1; j < ns; ++j) {
      double w[8];
      int nw = 0;
      breakpoints(soles[i], false, w, &nw);
      breakpoints(soles[j], true, w, &nw);
      for (int b = 0; b < nw; ++b) {
        if (!boxCorners(soles[i], w[b], &soles[j], pts, &n)) return n;
      }
    }
  }
  return n;
}

// The active soles' support polygon (supportPolygonOf) into hull (m vertices) and their mean
// height z_s. false: no active slot (hull and z_s untouched).
bool supportPolygon(std::span<const ContactMeasurement> contacts, double margin_m,
                    std::span<const SoleTorqueLimit> limits, double f_z, Points* hull, int* m,
                    double* z_s) {
  Points pts;
  std::array<Sole, kMaxContacts> soles;
  int n = 0, active = 0;
  bool binds = false;
  double z = 0.0;
  const int nc = std::min(static_cast<int>(contacts.size()), kMaxContacts);
  for (int i = 0; i < nc; ++i) {
    const contact::ContactSurface& c = contacts[i].surface;
    if (!contacts[i].active || !c.p_WC.allFinite() || !c.R_WC.allFinite()) continue;
    Sole& s = soles[active++];
    z += c.p_WC.z();
    s.c = c.p_WC.head<2>();
    s.g[0] = c.R_WC.col(0).head<2>();
    s.g[1] = c.R_WC.col(1).head<2>();
    if (c.type == contact::ContactType::kPoint) {
      pts[n++] = c.p_WC.head<2>();
      s.h[0] = s.h[1] = s.a[0] = s.a[1] = s.t[0] = s.t[1] = 0.0;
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
    const bool limited = i < static_cast<int>(limits.size()) && f_z > 0.0;
    for (int k = 0; k < 2; ++k) {
      s.h[k] = half(k);
      s.a[k] = limited ? limits[i].axis_C(k) : 0.0;
      s.t[k] = limited ? limits[i].torque_nm(k) / f_z : std::numeric_limits<double>::infinity();
      if (!std::isfinite(s.a[k]) || std::isnan(s.t[k])) {
        s.a[k] = 0.0;
        s.t[k] = std::numeric_limits<double>::infinity();
      }
      binds = binds || s.a[k] + s.t[k] < s.h[k] || s.a[k] - s.t[k] > -s.h[k];
    }
  }
  if (active == 0) return false;
  *z_s = z / active;
  // No torque limit binds, or one slot alone: the corners' hull, bit for bit as without limits.
  // On one sole a ZMP beyond the ankles' reach is the hip strategy's (κ̇ ≠ 0 puts the CMP beyond
  // the CoP; the bound lets l̇ ask for it); on two it is met by unloading the far sole.
  if (binds && active >= 2) n = torqueLimitedPoints(soles, active, &pts);
  *m = convexHull(pts, n, hull);
  return true;
}

}  // namespace

int supportPolygonOf(std::span<const ContactMeasurement> contacts, double margin_m,
                     std::span<const SoleTorqueLimit> limits, double f_z_total,
                     std::array<Eigen::Vector2d, kMaxPolygon + 1>* hull, double* z_s) {
  int m = 0;
  if (!supportPolygon(contacts, margin_m, limits, f_z_total, hull, &m, z_s)) return 0;
  return m >= 3 ? m : 0;
}

Eigen::Vector2d impliedZmp(double mass, const Eigen::Vector3d& gravity_W,
                           const Eigen::Vector3d& r_W, double z_s, const Eigen::Vector3d& ldot) {
  const Eigen::Vector3d f = ldot - mass * gravity_W;
  return r_W.head<2>() - (r_W.z() - z_s) * f.head<2>() / f.z();
}

double boundRateByCop(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_W,
                      std::span<const ContactMeasurement> contacts, double margin_m,
                      const Vector6& ref_rate, Vector6* rate,
                      std::span<const SoleTorqueLimit> limits) {
  if (!rate->allFinite() || !ref_rate.allFinite() || !r_W.allFinite()) return 1.0;
  Points hull;
  int m = 0;
  double z_s = 0.0;
  const Eigen::Vector3d ldot = rate->head<3>();
  const double f_z = ldot.z() - mass * gravity_W.z();
  if (!supportPolygon(contacts, margin_m, limits, f_z, &hull, &m, &z_s)) return 1.0;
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
  // The torque limits at the weight's normal force (the rate's is not known yet).
  const std::span<const SoleTorqueLimit> limits =
      bound.torque_limits ? std::span<const SoleTorqueLimit>(bound.soles)
                          : std::span<const SoleTorqueLimit>();
  if (!supportPolygon(contacts, 0.0, limits, -mass * gravity_W.z(), &hull, &m, &z_s) || m < 3) {
    return margin;
  }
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
  return boundRateByCop(mass, gravity_W, r_W, contacts, margin, ref_rate, rate,
                        bound.torque_limits ? std::span<const SoleTorqueLimit>(bound.soles)
                                            : std::span<const SoleTorqueLimit>());
}

double copFeedbackScale(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_W,
                        std::span<const ContactMeasurement> contacts, double margin_m,
                        const Eigen::Vector3d& ldot_ff, const Eigen::Vector3d& ldot,
                        std::span<const SoleTorqueLimit> limits) {
  if (!ldot.allFinite() || !ldot_ff.allFinite() || !r_W.allFinite()) return 1.0;
  Points hull;
  int m = 0;
  double z_s = 0.0;
  const double f1 = ldot.z() - mass * gravity_W.z(), f0 = ldot_ff.z() - mass * gravity_W.z();
  // The torque limits at the larger normal force of the segment (the smaller polygon).
  if (!supportPolygon(contacts, margin_m, limits, std::max(f0, f1), &hull, &m, &z_s)) return 1.0;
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
