#pragma once
// The momentum planner's front end: contact plan + robot numbers -> MomentumTrajectory, with the
// solver's status and the checks a user needs to trust the result (Eq. 1 residual, cone and reach
// violations sampled at 1 kHz, the constraints with the largest residual when it failed).

#include <optional>
#include <string>
#include <vector>

#include "mocca/centroidal/momentum_trajectory.hpp"
#include "mocca/centroidal/problem.hpp"
#include "mocca/centroidal/solver.hpp"
#include "mocca/contact/contact_plan.hpp"

namespace mocca::centroidal {

enum class SolverKind { kInteriorPoint, kIpopt };

struct PlanOptions {
  SolverKind solver = SolverKind::kInteriorPoint;
  SolverOptions solver_options;
  /// Warm start (re-planning): a previous plan, sampled at t + warm_start_offset.
  const MomentumTrajectory* warm_start = nullptr;
  double warm_start_offset = 0.0;  ///< [s]
};

/// Checks of a trajectory against its plan, on a uniform grid.
struct TrajectoryCheck {
  double max_friction_violation = 0.0;       ///< friction rows, max(A w, 0) [N]
  double max_cop_violation = 0.0;            ///< CoP distance outside its rectangle [m]
  double max_normal_torque_violation = 0.0;  ///< normal-torque rows [N·m]
  double max_reach_violation = 0.0;          ///< |p - r| - d beyond the bound [m]
  double max_inactive_wrench = 0.0;          ///< largest |w| of an inactive contact [N or N·m]
  /// Feet with leg limits (PlannerParameters::legs), hip point h = r + R_yaw(t) o_hip with
  /// R_yaw(t) = supportYaw(phases, t): max(f_min L - |p - h|, 0) and max(|p - h| - f_max L, 0) [m].
  double max_hip_distance_below = 0.0;
  double max_hip_distance_above = 0.0;
  /// Largest |z''| [m/s^2] and its excess over max_vertical_acceleration, over the samples outside
  /// the exempt segments (those touching a knot without load: flight and the ramps into and out
  /// of it).
  double max_vertical_acceleration = 0.0;
  double max_vertical_acceleration_violation = 0.0;
  int samples = 0;
};

struct PlanResult {
  bool success = false;
  SolveStatus status = SolveStatus::kNumericalError;
  std::string solver;             ///< "interior_point" or "ipopt"
  MomentumTrajectory trajectory;  ///< valid only when success
  int iterations = 0;
  double solve_time_ms = 0.0;   ///< the solver alone [ms]
  double setup_time_ms = 0.0;   ///< building the problem [ms]
  double cost = 0.0;            ///< (problem units, see PlannerWeights)
  double reference_cost = 0.0;  ///< tracking part of the cost of the naive start
  int num_knots = 0, num_variables = 0, num_equalities = 0, num_inequalities = 0;
  /// Largest residual of the exact segment integral of Eq. 1 at the solver's knots (the returned
  /// trajectory is that integral, so it satisfies Eq. 1 exactly).
  double max_com_residual = 0.0;                      ///< [m]
  double max_linear_momentum_residual = 0.0;          ///< [N·s]
  double max_angular_momentum_residual = 0.0;         ///< [N·m·s]
  TrajectoryCheck check;                              ///< at 1 kHz
  std::vector<ConstraintResidual> worst_constraints;  ///< largest first (filled when not solved)
};

/// Reads the plan's `planner:` section into parameters (robot numbers given separately).
/// Keys: knot_dt_s, friction_facets, friction_fraction, final_at_rest, reference_smoothing_s, and
/// `weights:` with com, linear_momentum, angular_momentum, force, torque, force_rate, torque_rate.
/// @throws mocca::InputError naming the plan file, the key and the value
PlannerParameters plannerParameters(const contact::ContactPlan& plan, double mass,
                                    double max_contact_distance, double nominal_com_height);

/// Samples the constraints of `trajectory` every dt [s] (the friction rows against the planner's
/// cones, friction_fraction · μ).
TrajectoryCheck checkTrajectory(const MomentumTrajectory& trajectory, const PlannerParameters& p,
                                double dt = 1e-3);

/// The remainder of `plan` from t_cut [s] on, re-timed to start at 0 (re-planning): contacts that
/// end at or before t_cut are dropped, those in progress start at 0 (so, as for any contact active
/// at t = 0, their wrench may be nonzero at t = 0), later ones are shifted by -t_cut; the duration
/// becomes T - t_cut. initial_com is cleared (give the state at t_cut through
/// PlannerParameters::initial). Effectors are kept, even without contacts left.
/// @throws mocca::InputError if t_cut is not in [0, T)
contact::ContactPlan cutPlan(const contact::ContactPlan& plan, double t_cut);

/// Builds and solves the problem.
PlanResult planMomentum(const contact::ContactPlan& plan, const PlannerParameters& params,
                        const PlanOptions& options = {});

}  // namespace mocca::centroidal
