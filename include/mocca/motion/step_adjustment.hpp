#pragma once
// Step adjustment for re-planning (motion::Replanner, docs/motion.md "Step adjustment"): after a
// push during a swing, the swinging foot's next contact is moved by the capture point's offset
// from the plan, Δξ = (l − l*)/m · √(h/g) (the linear inverted pendulum's capture point
// ξ = r + ṙ/ω, ω = √(g/h): a CoM velocity error Δv moves it by Δv/ω), horizontal, clamped
// so that the contact stays within the planner's hip-distance bound at its touchdown, clear of the
// other feet's concurrent contacts sideways, and on its surface (flat plans only: a plan whose
// contacts are all level at one height; on stepping stones no contact is moved). Header-level
// functions, allocation-free, no exceptions.

#include <Eigen/Core>

#include "mocca/contact/contact_plan.hpp"

namespace mocca::motion {

struct StepAdjustmentParams {
  /// Off by default: on the walk's push sweep it did not raise the weakest direction
  /// (docs/motion.md "Step adjustment"); the scenario runs are those without it.
  bool enabled = false;
  double max_shift_m = 0.30;   ///< longest move of a contact [m]
  double min_shift_m = 0.005;  ///< a shorter (clamped) move is not made [m]
  /// Least lateral gap between the moved sole's edge and a concurrent contact's of another
  /// effector, along that contact's y axis [m].
  double min_foot_gap_m = 0.03;
  /// Least time from the install to the swing's descent start (the re-target's blend) [s]; at
  /// least SwingTrajectory::kMinRetargetTime.
  double min_lead_s = 0.15;
  /// A plan is level (step adjustment allowed) when every contact's normal is within this of
  /// vertical [rad] and every contact's height within this of the first's [m].
  double level_tolerance_rad = 0.02;
  double level_tolerance_m = 0.005;
  /// The re-plan tracks a reference rebuilt on the plan with the moved contact (true) or the
  /// original plan's (false).
  bool rebuild_reference = true;
};

/// The capture point's shift for a momentum error l_error = l − l* [N·s]: l_error/m · √(h/g) with
/// its vertical component dropped [m]. mass [kg], com_height h [m], gravity g [m/s²] (> 0).
Eigen::Vector3d capturePointShift(const Eigen::Vector3d& l_error, double mass, double com_height,
                                  double gravity);

/// The largest s in [0, 1] with |p + s·shift − hip| ≤ max_distance for every s' in [0, s] (the
/// ball is convex: one root of a quadratic); 0 if p is outside already.
double hipShiftScale(const Eigen::Vector3d& p, const Eigen::Vector3d& shift,
                     const Eigen::Vector3d& hip, double max_distance);

/// The largest s in [0, 1] such that the lateral distance of p + s·shift from `other` (along its
/// y axis) stays ≥ min_distance on p's side; a p closer already may only move away (1, else 0).
double lateralShiftScale(const Eigen::Vector3d& p, const Eigen::Vector3d& shift,
                         const contact::ContactSurface& other, double min_distance);

/// Every surface contact of the plan level and at the first's height (StepAdjustmentParams).
bool levelPlan(const contact::ContactPlan& plan, const StepAdjustmentParams& params);

/// The moved position of contact `contact` of `effector`: p_WC + s·shift', shift' the shift
/// (horizontal) shortened to max_shift_m, s the least of hipShiftScale (the hip point `hip` at
/// its touchdown, max_hip_distance = f_max L) and lateralShiftScale against every other
/// effector's contact overlapping it in time (min distance: both half-widths + min_foot_gap_m).
/// @return false (no move) when the clamped move is shorter than min_shift_m
bool adjustStep(const contact::ContactPlan& plan, int effector, int contact,
                const Eigen::Vector3d& shift, const Eigen::Vector3d& hip, double max_hip_distance,
                const StepAdjustmentParams& params, Eigen::Vector3d* p_WC);

}  // namespace mocca::motion
