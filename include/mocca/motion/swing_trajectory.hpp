#pragma once
// The swing-foot trajectory: the sole frame's pose from the measured lift-off pose (p0, R0) at t0
// to the landing pose (p1, R1) of the target surface (the plan's next contact frame, z along the
// surface normal n1) with planned touchdown at t1, and on along −n1 past t1 (docs/motion.md).
//
// Position, C² in t:  p(t) = (1 − σ(t))·q0(t) + σ(t)·q1(t) with
//   q0(t) = p0 + n0·u(t)   a lift along the lift-off sole's normal n0 (u: 0 → H0, C² ramp),
//   q1(t) = p1 + n1·w(t)   a descent along the landing normal n1 (w: H1 → d_c by a quintic that
//                          ends at speed v_d, then w = d_c − v_d (t − t_D): constant speed through
//                          t1, on past t1 to a depth of max_overshoot − brake_length, then a C²
//                          brake to rest at depth max_overshoot, where it holds),
//   σ(t)                   a C² ramp 0 → 1 over the clearance window [t_c0, t_c1]: σ = 0 while the
//                          sole is less than clearance + 5 mm above the lift-off surface, σ = 1
//                          once it is less than that above the landing surface.
// H0, H1 bring q0 and q1 to the same apex height z_top; plan() raises z_top until every corner of
// the sole keeps `clearance` from every obstacle box over the whole window (checked by sampling).
// Orientation: R(t) = R0·exp(s(t)·log(R0ᵀR1)), s a C² ramp inside the window that ends at least
// `orientation_lead` before t1 (so the final descent is a pure translation along −n1).
// Evaluation is allocation-free; so is plan() (it samples into no buffer).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace mocca::motion {

using Vector6 = Eigen::Matrix<double, 6, 1>;

/// An obstacle: a box of centre pose X_WB and half-extents along its own axes [m]. The ground is a
/// (large) box too (groundBox()).
struct ObstacleBox {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Constant(0.1);  ///< [m]
};

/// A box given as sim::StoneSpec gives a stepping stone: its top face centred at p_top (world)
/// before the rotation R_WB about that point [m].
ObstacleBox boxFromTop(const Eigen::Vector3d& p_top, const Eigen::Vector3d& half_extents,
                       const Eigen::Matrix3d& R_WB = Eigen::Matrix3d::Identity());
/// Flat ground with its top at z = height [m] (a 200 m × 200 m × 2 m box).
ObstacleBox groundBox(double height = 0.0);
/// Signed Euclidean distance from the point p_W to the box [m]: negative inside.
double signedDistance(const ObstacleBox& box, const Eigen::Vector3d& p_W);

struct SwingParams {
  Eigen::Vector2d sole_half_extents{0.11, 0.06};  ///< sole half-length, half-width [m]
  double clearance = 0.03;        ///< least corner-to-box distance in the window [m]
  double min_lift = 0.05;         ///< apex at least this high above both surfaces (normal) [m]
  double descent_speed = 0.15;    ///< v_d: approach speed along −n1 [m/s], in [0.1, 0.2]
  double descent_length = 0.02;   ///< d_c: the last d_c before t1 are at constant speed [m]
  double max_overshoot = 0.03;    ///< depth below the landing surface where it holds [m]
  double brake_length = 0.01;     ///< the last part of max_overshoot, used to stop (C²) [m]
  double orientation_lead = 0.1;  ///< orientation reached at least this long before t1 [s]
  double min_duration = 0.4;      ///< t1 − t0 shorter than this: touchdown retimed [s]
  /// Fractions of the free time [t0, t1 − d_c/v_d] taken by the lift ramp u (from t0) and by the
  /// descent quintic w (up to the constant-speed part): shorter is a faster, harder lift/descent
  /// and a longer clearance window (so a gentler horizontal motion). Each in (0, 0.5].
  double lift_fraction = 0.4;
  double descent_fraction = 0.45;
  double check_dt = 0.002;  ///< sampling step of plan()'s clearance check [s]
  double max_apex = 0.5;    ///< z_top at most this far above the higher surface [m]
  int max_iterations = 30;  ///< apex raises tried by plan()
};

/// Pose, twist and acceleration of the sole frame (world-aligned, linear first).
struct SwingSample {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();      ///< [m]
  Eigen::Matrix3d R_W = Eigen::Matrix3d::Identity();  ///< sole orientation
  Vector6 V_W = Vector6::Zero();                      ///< [v; ω] [m/s; rad/s]
  Vector6 A_W = Vector6::Zero();                      ///< [a; α] [m/s²; rad/s²]
};

class SwingTrajectory {
 public:
  enum class Status {
    kOk,
    kRetimed,          ///< t1 − t0 < min_duration: touchdown moved to t0 + min_duration
    kClearanceNotMet,  ///< no apex up to max_apex gave the clearance (the highest one is kept)
    kInvalid,  ///< non-finite input, t1 ≤ t0 or a surface steeper than 70°: holds (p0, R0)
  };

  /// @throws mocca::InputError (field "swing.<name>") on a parameter out of range.
  explicit SwingTrajectory(const SwingParams& params = {}, std::vector<ObstacleBox> obstacles = {});

  /// Replaces the obstacles (allocates: call outside the 1 kHz loop).
  void setObstacles(std::vector<ObstacleBox> obstacles);
  const std::vector<ObstacleBox>& obstacles() const { return obstacles_; }
  const SwingParams& params() const { return params_; }

  /// Plans the swing from the lift-off pose (p0, R0) at t0 [s] to the landing pose (p1, R1) with
  /// planned touchdown t1 [s] (R1's z axis: the landing normal). An obstacle box whose top face
  /// the lift-off sole centre lies more than 5 mm below (within the box's footprint: the foot
  /// stood on a stone lower than the box says) is taken for this swing as lowered along its own
  /// z axis to the sole, so that the clearance is measured from the surface the foot left.
  /// Allocation-free, no exceptions; its cost is about (t1 − t0)/check_dt · 4 · obstacles point-box
  /// distances per apex tried.
  Status plan(double t0, const Eigen::Vector3d& p0, const Eigen::Matrix3d& R0, double t1,
              const Eigen::Vector3d& p1, const Eigen::Matrix3d& R1);

  /// Step adjustment (docs/motion.md "Step adjustment"): moves the landing pose of the swing in
  /// flight to p1 [m] (the orientation and the landing normal unchanged), from controller time t
  /// [s] on. The reference becomes p(t') + β(t')·(p1 − landingPosition()), β the quintic
  /// smoothstep over [t, descentStartTime()]: position, velocity and acceleration are continuous
  /// at t (β, β', β'' vanish there), and from the descent's start on the swing is the planned one
  /// shifted onto p1 (the constant-speed descent along the normal unchanged). The clearance is
  /// checked again over the window with the shift. Allocation-free, no exceptions.
  /// @return false (nothing changed) if the swing is kInvalid, t is not finite, less than
  ///         min_retarget_s remains before the descent's start, kMaxRetargets shifts are in
  ///         use, or the shifted swing would clear the obstacles by less than before (by less than
  ///         `clearance` when it cleared them)
  bool retarget(double t, const Eigen::Vector3d& p1);
  /// Least time between a retarget() and the descent's start [s].
  static constexpr double kMinRetargetTime = 0.1;
  static constexpr int kMaxRetargets = 8;
  /// The landing position: the planned p1 plus every retarget()'s shift [m].
  Eigen::Vector3d landingPosition() const;
  /// Number of retarget()s since plan().
  int retargets() const { return n_shifts_; }

  /// The references at t [s] (clamped before t0; holding after holdTime(); a non-finite t reads
  /// as t0). Allocation-free.
  void evaluate(double t, SwingSample& out) const;
  SwingSample evaluate(double t) const {
    SwingSample s;
    evaluate(t, s);
    return s;
  }

  /// Depth of the reference sole centre below the landing surface at t [m] (0 above it):
  /// v_d·(t − t1) past t1, at most max_overshoot.
  double depthBelowSurface(double t) const;
  /// Depth of a (measured) sole centre below the landing surface [m] (0 above it).
  double depthBelowSurface(const Eigen::Vector3d& p_W) const;
  /// true once the reference has reached max_overshoot and holds: without a detected touchdown
  /// by then the step is missed (the caller fails the run).
  bool missed(double t) const { return status_ != Status::kInvalid && t >= t_hold_; }

  Status status() const { return status_; }
  double startTime() const { return t0_; }                 ///< t0 [s]
  double touchdownTime() const { return t1_; }             ///< planned touchdown (retimed) [s]
  double holdTime() const { return t_hold_; }              ///< reference at rest from here [s]
  double orientationReachedTime() const { return t_s1_; }  ///< R = R1 from here [s]
  double descentStartTime() const { return t_D_; }  ///< constant speed along −n1 from here [s]
  double clearanceWindowStart() const { return t_c0_; }  ///< [s]
  double clearanceWindowEnd() const { return t_c1_; }    ///< [s]
  double apexHeight() const { return z_top_; }           ///< z_top (world z) [m]
  /// Least corner-to-box distance over plan()'s samples of the clearance window [m].
  double minClearance() const { return min_clearance_; }
  const Eigen::Vector3d& landingNormal() const { return n1_; }

 private:
  struct Quintic {
    double c[6] = {0, 0, 0, 0, 0, 0};
    double T = 1.0;
  };
  /// A retarget(): the shift d [m] blended in over [t0, t1] [s].
  struct Shift {
    double t0 = 0.0, t1 = 1.0;
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
  };
  void build();
  void measureLiftOffSurface(const Eigen::Vector3d& p0, const Eigen::Matrix3d& R0);
  double windowClearance(double* worst_deficit) const;
  void lift(double t, double& u, double& du, double& ddu) const;
  void descend(double t, double& w, double& dw, double& ddw) const;

  SwingParams params_;
  std::vector<ObstacleBox> obstacles_;
  /// Per obstacle: how far it is taken as lowered for the current swing [m] (0: as given): a
  /// box the lift-off sole stood below the top of (the stone lower than planned).
  std::vector<double> sunk_;
  Status status_ = Status::kInvalid;
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero(), p1_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R0_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d n0_ = Eigen::Vector3d::UnitZ(), n1_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d phi_ = Eigen::Vector3d::Zero();  ///< log(R0ᵀR1)
  double t0_ = 0, t1_ = 0, t_u_ = 0, t_w_ = 0, t_D_ = 0, t_b_ = 0, t_hold_ = 0;
  double t_c0_ = 0, t_c1_ = 0, t_s0_ = 0, t_s1_ = 0;
  double z_top_ = 0, H0_ = 0, H1_ = 0, min_clearance_ = 0;
  Quintic descent_;
  Shift shifts_[kMaxRetargets];
  int n_shifts_ = 0;
};

}  // namespace mocca::motion
