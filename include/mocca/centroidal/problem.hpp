#pragma once
// The centroidal optimal-control problem (the paper's Eq. 2) over a contact plan, transcribed as a
// sparse nonlinear program that both solvers (the structured interior-point solver and Ipopt) see
// identically.
//
// Time grid: knots t_0 = 0 < ... < t_N = T containing every contact's start and end time, each
// interval between them split into segments of at most `knot_dt`. Every contact wrench is linear
// in time on each segment and continuous; it is exactly zero outside its contact's [t_start,
// t_end] and at t_start and t_end themselves (so loading and unloading are ramps), except at
// t = 0 and t = T, where a contact already or still active may carry load.
//
// Variables, per unit mass m (so one problem scales to any robot): at each knot the state
// x_k = (r [m], v = l/m [m/s], k = kappa/m [m^2/s]), and for each contact with a wrench at that
// knot u = w/m with w = [f (N); tau (N·m)] (surface) or f (point) in the contact frame.
// Equalities: x_0 fixed; x_{k+1} = Phi(x_k, u_k, u_{k+1}), the exact integral of Eq. 1 over the
// segment (so Eq. 1 holds for every t, not only at knots); optionally v_N = 0, k_N = 0 (at rest).
// Inequalities: the contact wrench cone rows A u <= 0 at every knot (which, with linear wrenches,
// holds at every t); at every knot where a contact is active, for a foot with leg limits the hip
// bounds |p_WC - h_k|^2 <= (f_max L)^2 and (h_k - p_WC)_z >= f_min L with the hip point
// h_k = r_k + R_yaw,k o_hip (R_yaw,k: supportYaw() at t_k), for any other contact the reach bound
// |p_WC - r_k|^2 <= d^2 (knots only); the vertical CoM acceleration |F_z + g_z| <= a_max at every
// knot that carries load (wrenches are linear, so it holds on every segment between two such
// knots; segments touching a knot without load, i.e. flight or a ramp into or out of it, are
// exempt). Cost (1/2 z'Qz + q'z + c0): trapezoidal integral of the tracking errors of
// r, v, k to the reference, of the wrench magnitudes and of the wrench rates.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mocca/centroidal/momentum_trajectory.hpp"
#include "mocca/centroidal/reference.hpp"
#include "mocca/contact/contact_plan.hpp"

namespace mocca::centroidal {

/// Cost weights, in the problem's per-unit-mass units; each term is integrated over time.
struct PlannerWeights {
  double com = 1000.0;              ///< on |r - r_ref|^2 [1/(m^2 s)]
  double linear_momentum = 10.0;    ///< on |l/m - l_ref/m|^2 [s/m^2]
  double angular_momentum = 100.0;  ///< on |kappa/m|^2 [s^3/m^4]
  double force = 1e-3;              ///< on |f/m|^2 [s^3/m^2]
  double torque = 1e-1;             ///< on |tau/m|^2 [s^3/m^4]
  double force_rate = 1e-5;         ///< on |d(f/m)/dt|^2 [s^5/m^2]
  double torque_rate = 1e-3;        ///< on |d(tau/m)/dt|^2 [s^5/m^4]
};

/// A foot's leg, for the hip-distance bounds (from the robot model: robot::legGeometry()).
struct LegLimits {
  std::string effector;  ///< name of the plan's effector (a foot)
  /// Hip point minus CoM in the yaw frame (W rotated by R_yaw about z) [m].
  Eigen::Vector3d hip_offset = Eigen::Vector3d::Zero();
  double length = 0.0;  ///< leg length at full extension L [m]
};

/// The initial state of the problem (re-planning).
struct InitialStateOptions {
  /// The state at t = 0 (r, l, kappa) [m, N·s, N·m·s]; absent: the plan's initial_com_m (or the
  /// reference's CoM at t = 0) with zero momentum.
  std::optional<MomentumState> state;
  /// false: x_0 = that state exactly (9 equality rows). true: x_0 is free and the cost gains
  /// w_r |r_0 - r^|^2 + w_v |l_0/m - l^/m|^2 + w_k |kappa_0/m - kappa^/m|^2, so that a pushed
  /// state the plan cannot start from exactly still gives a feasible problem.
  bool soft = false;
  double com_weight = 1e4;               ///< w_r [1/m^2]
  double linear_momentum_weight = 1e3;   ///< w_v [s^2/m^2]
  double angular_momentum_weight = 1e3;  ///< w_k [s^2/m^4]
  /// Re-planning: wrenches of contacts in progress at t = 0 (a plan cut while they carry load),
  /// which the plan's t = 0 wrenches should start from: the cost gains
  /// w_f |(f_0 − f^)/m|^2 + w_t |(tau_0 − tau^)/m|^2 per entry (contact frame, as the plan's).
  struct Wrench {
    int effector = 0;  ///< index into the plan's effectors
    int contact = 0;   ///< index into its contacts (one active at t = 0)
    Eigen::Matrix<double, 6, 1> wrench_C = Eigen::Matrix<double, 6, 1>::Zero();  ///< [N, N·m]
  };
  std::vector<Wrench> wrenches;
  double force_weight = 1.0;    ///< w_f [s^2/m^2] (per unit time, as the cost's other terms)
  double torque_weight = 10.0;  ///< w_t [s^2/m^4]
};

struct PlannerParameters {
  double mass = 0.0;                  ///< robot's total mass [kg]
  double max_contact_distance = 1.0;  ///< largest CoM-to-contact distance [m]
  double nominal_com_height = 0.85;   ///< CoM height above the support [m]
  double knot_dt = 0.1;               ///< largest segment length [s]
  int friction_facets = 4;            ///< faces of the friction pyramids
  /// The pyramids are inscribed in the cone of friction_fraction · μ (each contact's μ), in
  /// (0, 1]: < 1 plans within the friction a controller keeps to (the plan follower's cone is
  /// 0.8 μ), the surfaces keep their μ.
  double friction_fraction = 1.0;
  bool final_at_rest = true;             ///< require l(T) = 0 and kappa(T) = 0
  double reference_smoothing = 0.6;      ///< reference moving-average window [s]
  Eigen::Vector3d gravity = kGravity_W;  ///< [m/s^2]
  PlannerWeights weights;
  /// Feet with hip-distance bounds (by effector name); the other contacts keep the CoM reach
  /// bound max_contact_distance.
  std::vector<LegLimits> legs;
  double min_leg_fraction = 0.6;   ///< f_min: (h - p)_z >= f_min L (implies |p - h| >= f_min L)
  double max_leg_fraction = 0.95;  ///< f_max: |p - h| <= f_max L
  /// Bound on the vertical CoM acceleration |z''| [m/s^2] (0: none).
  double max_vertical_acceleration = 0.5 * kStandardGravity;
  InitialStateOptions initial;
  /// Re-planning: track this reference from reference_offset [s] on (the full plan's, for a plan
  /// cut at reference_offset: CentroidalReference::shifted) instead of one built from the plan.
  std::shared_ptr<const CentroidalReference> reference;
  double reference_offset = 0.0;  ///< [s]
};

/// The yaw R_yaw of the hip points at t [rad]: the heading of the mean x axis (projected on the
/// horizontal plane) of the surface contacts active at t (closed intervals); 0 if none.
double supportYaw(const std::vector<ContactPhase>& phases, double t);

/// A dense block of a sparse matrix: rows x cols values (column-major) at `offset` of a value
/// array, placed at (row, col).
struct SparseBlock {
  int row = 0, col = 0, rows = 0, cols = 0, offset = 0;
};

/// One constraint's residual, for reports.
struct ConstraintResidual {
  std::string description;  ///< e.g. "friction/CoP cone row 5 of left_foot[2] at t = 1.300 s"
  double value = 0.0;       ///< violation in SI units (see unit)
  std::string unit;         ///< "m", "N·s", "N·m·s", "N", "N·m"
};

class CentroidalProblem {
 public:
  /// @throws mocca::InputError (naming the plan file) for non-positive mass, distances or knot_dt
  CentroidalProblem(const contact::ContactPlan& plan, const PlannerParameters& params);

  int numVariables() const { return n_; }
  int numEqualities() const { return me_; }
  int numInequalities() const { return mi_; }
  int numKnots() const { return static_cast<int>(knots_.size()); }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<ContactPhase>& phases() const { return phases_; }
  const PlannerParameters& parameters() const { return params_; }
  const CentroidalReference& reference() const { return reference_; }
  const MomentumState& initialState() const { return x_init_; }
  /// First variable of knot k (its state; its wrenches follow, up to knotColumn(k + 1)).
  int knotColumn(int k) const { return k < numKnots() ? x_col_[k] : n_; }
  /// First equality row of segment k (9 rows: r, v, k); the rows before segment 0 fix x_0 (9 of
  /// them, none with InitialStateOptions::soft).
  int segmentRow(int k) const { return seg_row0_ + 9 * k; }

  /// Naive start: the reference states, and gravity shared evenly by the contacts as normal force.
  Eigen::VectorXd initialGuess() const;
  /// Warm start from a previous plan: states (knots k >= 1) and wrenches sampled at
  /// t + time_offset [s]; a contact takes the wrench of the previous plan's contact of the same
  /// effector active at that time (so a plan cut at t_k with time_offset = t_k matches); contacts
  /// without one start as initialGuess().
  Eigen::VectorXd initialGuess(const MomentumTrajectory& previous, double time_offset = 0.0) const;
  /// The trajectory of the wrenches in z, integrated exactly from the initial state.
  MomentumTrajectory trajectory(const Eigen::VectorXd& z) const;

  // Cost 1/2 z'Qz + q'z + c0.
  double cost(const Eigen::VectorXd& z) const;
  void costGradient(const Eigen::VectorXd& z, Eigen::VectorXd& grad) const;
  const Eigen::SparseMatrix<double>& costHessian() const { return Q_; }  ///< both triangles

  // Equalities c(z) = 0, Jacobian in dense blocks (fixed structure, values depend on z).
  void equalities(const Eigen::VectorXd& z, Eigen::VectorXd& c) const;
  const std::vector<SparseBlock>& equalityJacobianBlocks() const { return eq_blocks_; }
  int equalityJacobianSize() const { return eq_nnz_; }
  void equalityJacobian(const Eigen::VectorXd& z, std::vector<double>& values) const;

  // Inequalities g(z) <= 0; each row lies in exactly one block, on contiguous columns.
  void inequalities(const Eigen::VectorXd& z, Eigen::VectorXd& g) const;
  const std::vector<SparseBlock>& inequalityJacobianBlocks() const { return in_blocks_; }
  int inequalityJacobianSize() const { return in_nnz_; }
  void inequalityJacobian(const Eigen::VectorXd& z, std::vector<double>& values) const;

  /// Lower-triangle pattern (row >= col) of the Hessian of y'c(z) + lambda'g(z); duplicates
  /// allowed.
  const std::vector<std::pair<int, int>>& constraintHessianPattern() const { return hess_pattern_; }
  /// First pattern entry of the reach terms (entries before it belong to the dynamics).
  int reachHessianBegin() const { return reach_hess_offset_; }
  /// Its values. With include_equalities = false only the (convex) reach terms are returned.
  void constraintHessian(const Eigen::VectorXd& y, const Eigen::VectorXd& lambda,
                         bool include_equalities, std::vector<double>& values) const;

  /// Names of constraint rows (for reports).
  std::string describeEquality(int row) const;
  std::string describeInequality(int row) const;
  /// The constraints violated at z, in SI units, largest first (at most `count`).
  std::vector<ConstraintResidual> worstConstraints(const Eigen::VectorXd& z, int count) const;

 private:
  struct UBlock {
    int phase, knot, col, dim;
  };
  struct Reach {  // |r_k - center|^2 <= radius^2
    int phase, knot;
    Eigen::Vector3d center;
    double radius;
    bool hip;
  };
  struct HipLow {  // bound - r_k,z <= 0
    int phase, knot;
    double bound;
  };
  struct Accel {  // +-(F_z + g_z) - a_max <= 0 on the knot's wrench columns [col, col + cols)
    int knot, col, cols;
  };
  void buildGrid(const contact::ContactPlan& plan);
  void buildLayout();
  void buildBounds();
  void buildCost();
  Eigen::Matrix<double, 9, 1> knotTerms(const Eigen::VectorXd& z, int k) const;

  PlannerParameters params_;
  std::string file_;
  CentroidalReference reference_;
  MomentumState x_init_;
  std::vector<double> knots_;
  std::vector<ContactPhase> phases_;
  std::vector<Eigen::MatrixXd> cones_;  // per phase: rows x dim
  std::vector<int> x_col_;              // per knot
  std::vector<UBlock> ublocks_;
  std::vector<std::vector<int>> knot_blocks_;   // per knot: indices into ublocks_
  std::vector<std::vector<int>> phase_blocks_;  // per phase, per knot: index into ublocks_ or -1
  std::vector<Reach> reach_;
  std::vector<HipLow> hip_low_;
  std::vector<Accel> accel_;
  int n_ = 0, me_ = 0, mi_ = 0;
  int seg_row0_ = 9, final_row0_ = 0, reach_row0_ = 0, low_row0_ = 0, accel_row0_ = 0;
  std::vector<int> cone_row_;  // per ublock: first inequality row
  std::vector<SparseBlock> eq_blocks_, in_blocks_;
  std::vector<int> seg_block0_;  // per segment: first index into eq_blocks_
  int eq_nnz_ = 0, in_nnz_ = 0;
  std::vector<std::pair<int, int>> hess_pattern_;
  std::vector<std::vector<int>> seg_hess_vars_;  // per segment: local variables of its curvature
  std::vector<int> seg_hess_offset_;
  int reach_hess_offset_ = 0;
  Eigen::SparseMatrix<double> Q_;
  Eigen::VectorXd q_;
  double c0_ = 0.0;
};

}  // namespace mocca::centroidal
