#pragma once
// Scaling a robot model's masses: a model the controller believes in that differs from the
// simulated robot's (the robustness cases of docs/scenario.md "Perturbations").

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace mocca::robot {

/// One body's factor: its mass and rotational inertia are multiplied by `scale` (> 0).
struct BodyMassScale {
  std::string body;  ///< MuJoCo body name (that body alone, not its subtree)
  double scale = 1.0;
};

/// Scales, in place, every body's mass and rotational inertia (body_mass, body_inertia) of `m`
/// below the world body by `scale`, then each body of `bodies` by its own factor as well (its
/// density scaled: the centre of mass and the principal axes stay), and recomputes the derived
/// constants (mj_setConst: body_subtreemass, so that a RobotModel built on `m` reports the scaled
/// total mass, the inverse weights, the mean inertia).
/// @throws mocca::InputError(file, field + ".<body>", ...) for an unknown body or a non-positive
///         or non-finite factor (field for `scale` itself)
void scaleMasses(mjModel* m, double scale, const std::vector<BodyMassScale>& bodies,
                 const std::string& file, const std::string& field);

}  // namespace mocca::robot
