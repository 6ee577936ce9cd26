#include "collision_prefilter.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

namespace mocca::sim::detail {

namespace {

// Models with a prefilter, looked up by the callback (MuJoCo's callback is process-wide and
// only passes the model): a fixed table, registered under a mutex, read without one.
constexpr int kSlots = 64;
struct Slot {
  std::atomic<const mjModel*> model{nullptr};
  std::atomic<const CollisionPrefilter*> filter{nullptr};
};
Slot g_slots[kSlots];
std::atomic<int> g_used{0};  // slots [0, g_used) may be occupied
std::mutex g_mutex;

int contactFilter(const mjModel* m, mjData* d, int g1, int g2) {
  if (CollisionPrefilter::builtinRejects(m, g1, g2)) return 1;
  const int used = g_used.load(std::memory_order_acquire);
  for (int s = 0; s < used; ++s) {
    if (g_slots[s].model.load(std::memory_order_acquire) != m) continue;
    const CollisionPrefilter* f = g_slots[s].filter.load(std::memory_order_acquire);
    return f != nullptr && f->separated(m, d, g1, g2) ? 1 : 0;
  }
  return 0;
}

}  // namespace

bool CollisionPrefilter::builtinRejects(const mjModel* m, int g1, int g2) {
  // contype/conaffinity compatibility, then the same weld body, then the parent filter (not
  // against the world), as MuJoCo 2.2's mj_contactFilter.
  if (!(m->geom_contype[g1] & m->geom_conaffinity[g2]) &&
      !(m->geom_contype[g2] & m->geom_conaffinity[g1]))
    return true;
  const int w1 = m->body_weldid[m->geom_bodyid[g1]];
  const int w2 = m->body_weldid[m->geom_bodyid[g2]];
  if (w1 == w2) return true;
  const bool filterParent = !(m->opt.disableflags & mjDSBL_FILTERPARENT) && w1 != 0 && w2 != 0;
  const int p1 = m->body_weldid[m->body_parentid[w1]];
  const int p2 = m->body_weldid[m->body_parentid[w2]];
  return filterParent && (w1 == p2 || w2 == p1);
}

CollisionPrefilter::CollisionPrefilter(const mjModel* m) : boxes_(m->ngeom) {
  for (int g = 0; g < m->ngeom; ++g) {
    Box& b = boxes_[g];
    b.known = true;
    std::fill(b.center, b.center + 3, 0.0);
    const double* s = m->geom_size + 3 * g;
    switch (m->geom_type[g]) {
      case mjGEOM_MESH: {
        // The collision hull's vertices are mesh vertices, stored in the geom frame.
        const int id = m->geom_dataid[g];
        const int first = m->mesh_vertadr[id], count = m->mesh_vertnum[id];
        double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (int v = first; v < first + count; ++v) {
          for (int k = 0; k < 3; ++k) {
            const double x = m->mesh_vert[3 * v + k];
            lo[k] = std::min(lo[k], x);
            hi[k] = std::max(hi[k], x);
          }
        }
        b.known = count > 0;
        for (int k = 0; k < 3; ++k) {
          b.center[k] = 0.5 * (lo[k] + hi[k]);
          b.half[k] = 0.5 * (hi[k] - lo[k]);
        }
        break;
      }
      case mjGEOM_BOX:
      case mjGEOM_ELLIPSOID:
        std::copy(s, s + 3, b.half);
        break;
      case mjGEOM_SPHERE:
        std::fill(b.half, b.half + 3, s[0]);
        break;
      case mjGEOM_CAPSULE:
        b.half[0] = b.half[1] = s[0];
        b.half[2] = s[1] + s[0];
        break;
      case mjGEOM_CYLINDER:
        b.half[0] = b.half[1] = s[0];
        b.half[2] = s[1];
        break;
      default:  // planes and height fields: never discarded
        b.known = false;
        break;
    }
  }
  std::lock_guard<std::mutex> lock(g_mutex);
  if (mjcb_contactfilter != nullptr && mjcb_contactfilter != contactFilter) return;
  for (int s = 0; s < kSlots; ++s) {
    if (g_slots[s].model.load(std::memory_order_relaxed) != nullptr) continue;
    g_slots[s].filter.store(this, std::memory_order_release);
    g_slots[s].model.store(m, std::memory_order_release);
    if (s >= g_used.load(std::memory_order_relaxed)) g_used.store(s + 1, std::memory_order_release);
    slot_ = s;
    mjcb_contactfilter = contactFilter;
    return;
  }
}

CollisionPrefilter::~CollisionPrefilter() {
  if (slot_ < 0) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  g_slots[slot_].model.store(nullptr, std::memory_order_release);
  g_slots[slot_].filter.store(nullptr, std::memory_order_release);
}

bool CollisionPrefilter::separated(const mjModel* m, const mjData* d, int g1, int g2) const {
  const Box& a = boxes_[g1];
  const Box& b = boxes_[g2];
  if (!a.known || !b.known) return false;
  // The pair's margin as MuJoCo assigns it (mj_assignMargin), plus the slack.
  const double margin = (m->opt.enableflags & mjENBL_OVERRIDE)
                            ? m->opt.o_margin
                            : std::max(m->geom_margin[g1], m->geom_margin[g2]);
  const double gap = margin + kSlack;
  const double* pa = d->geom_xpos + 3 * g1;
  const double* pb = d->geom_xpos + 3 * g2;
  // Bounding spheres first (cheaper, and most pairs end here).
  const double dx = pb[0] - pa[0], dy = pb[1] - pa[1], dz = pb[2] - pa[2];
  const double reach = m->geom_rbound[g1] + m->geom_rbound[g2] + gap;
  if (m->geom_rbound[g1] > 0.0 && m->geom_rbound[g2] > 0.0 &&
      dx * dx + dy * dy + dz * dz > reach * reach)
    return true;
  // Oriented boxes: separating-axis test over the 3 + 3 face normals and the 9 edge crosses,
  // in a's frame. xmat is row-major: column k of R is the geom's axis k in world coordinates.
  const double* Ra = d->geom_xmat + 9 * g1;
  const double* Rb = d->geom_xmat + 9 * g2;
  double t[3];  // centre of b minus centre of a, in a's frame
  {
    double w[3] = {dx, dy, dz};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) w[i] += Rb[3 * i + k] * b.center[k] - Ra[3 * i + k] * a.center[k];
    for (int i = 0; i < 3; ++i) t[i] = Ra[i] * w[0] + Ra[3 + i] * w[1] + Ra[6 + i] * w[2];
  }
  double R[3][3], absR[3][3];  // b's axes in a's frame
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      R[i][j] = Ra[i] * Rb[j] + Ra[3 + i] * Rb[3 + j] + Ra[6 + i] * Rb[6 + j];
      absR[i][j] = std::abs(R[i][j]) + 1e-9;  // near-parallel edges: the cross axes vanish
    }
  }
  const double* ha = a.half;
  const double* hb = b.half;
  for (int i = 0; i < 3; ++i) {
    const double rb = hb[0] * absR[i][0] + hb[1] * absR[i][1] + hb[2] * absR[i][2];
    if (std::abs(t[i]) > ha[i] + rb + gap) return true;
  }
  for (int j = 0; j < 3; ++j) {
    const double ra = ha[0] * absR[0][j] + ha[1] * absR[1][j] + ha[2] * absR[2][j];
    const double s = t[0] * R[0][j] + t[1] * R[1][j] + t[2] * R[2][j];
    if (std::abs(s) > ra + hb[j] + gap) return true;
  }
  // Axis aᵢ × bⱼ has length ≤ 1: a projected gap above `gap` is a distance above it too.
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * absR[i2][j] + ha[i2] * absR[i1][j];
      const double rb = hb[j1] * absR[i][j2] + hb[j2] * absR[i][j1];
      const double s = t[i2] * R[i1][j] - t[i1] * R[i2][j];
      if (std::abs(s) > ra + rb + gap) return true;
    }
  }
  return false;
}

}  // namespace mocca::sim::detail
