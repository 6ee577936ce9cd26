#pragma once
// An exact pre-test for MuJoCo's narrow phase (internal to mocca_sim).
//
// MuJoCo 2.2 sends every geom pair whose bounding spheres overlap to the narrow phase; for
// TALOS's meshes that is about 65 robot-vs-robot pairs per physics step standing still (long
// links have large spheres), most of them centimetres apart, each a convex-hull test. This
// filter, installed as MuJoCo's contact-filter callback, first applies MuJoCo's own rule
// (contype/conaffinity, same weld body, parent filter) and then discards a pair whose oriented
// bounding boxes (of the mesh vertices, or of the primitive) are separated by more than the
// pair's margin plus kSlack. A discarded pair is one the narrow phase would have found no
// contact in, so the simulation is the same, bit for bit (tests/sim: CollisionPrefilter*).

#include <mujoco/mujoco.h>

#include <vector>

namespace mocca::sim::detail {

class CollisionPrefilter {
 public:
  /// Extra separation [m] beyond the margin before a pair is discarded: keeps the decision clear
  /// of the narrow phase's own tolerances.
  static constexpr double kSlack = 1e-3;

  /// Computes the geoms' local boxes and registers the model with the callback. Not registered
  /// (registered() false, the filter does nothing) if another contact-filter callback is
  /// installed or too many models are registered.
  explicit CollisionPrefilter(const mjModel* m);
  ~CollisionPrefilter();
  CollisionPrefilter(const CollisionPrefilter&) = delete;
  CollisionPrefilter& operator=(const CollisionPrefilter&) = delete;

  bool registered() const { return slot_ >= 0; }

  /// True if the two geoms' boxes, placed by d's geom_xpos/geom_xmat, are more than the pair's
  /// margin plus kSlack apart (either box unknown, e.g. a plane: false).
  bool separated(const mjModel* m, const mjData* d, int g1, int g2) const;

  /// MuJoCo 2.2's built-in filter (mj_contactFilter): true if the pair is never tested.
  static bool builtinRejects(const mjModel* m, int g1, int g2);

 private:
  struct Box {
    double center[3];  ///< in the geom frame
    double half[3];
    bool known;
  };
  std::vector<Box> boxes_;
  int slot_ = -1;
};

}  // namespace mocca::sim::detail
