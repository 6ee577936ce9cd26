#pragma once
// A run's metrics, typed: RunMetrics observes every control tick through a plain-data TickRecord
// (no MuJoCo, no controller: a test can feed it synthetic ticks) and gives the figures
// (RunFigures) that metrics.json reports and the push sweep judges. Keys and meanings:
// docs/outputs.md.

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mocca/scenario/criteria.hpp"
#include "mocca/wbc/controller.hpp"

namespace mocca::scenario {

/// One foot at one tick (robot model feet() order).
struct FootTick {
  /// The wrench the environment applies to the foot, at the sole centre, in the sole frame
  /// ([f; τ], [N, N·m]).
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
  int contacts = 0;  ///< MuJoCo contacts of the foot
  Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WS = Eigen::Matrix3d::Identity();
  /// The supporting surface's motion since t = 0 at the foot's initial sole position (identity
  /// off a platform): slip and rotation are measured relative to it.
  Eigen::Isometry3d X_surface = Eigen::Isometry3d::Identity();
  /// The command that acted over the last step (the previous tick's) had released this foot's
  /// contact (a swing foot): its slip and rotation are not judged.
  bool released = false;
  /// Centre of pressure in the sole frame (x, y) [m]: (−τ_y, τ_x) / f_z; NaN if f_z ≤ 0.
  Eigen::Vector2d cop() const;
};

/// Everything the metrics and the log see at one control tick: the sensed state, the commanded
/// torques and the controller's report. Sized once (TickRecord::sized), filled in place.
struct TickRecord {
  double t_s = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();      ///< measured CoM (world) [m]
  Eigen::Vector3d com_ref_m = Eigen::Vector3d::Zero();  ///< the controller's CoM reference [m]
  /// Centroidal momentum [l; κ] about the CoM [N·s, N·m·s].
  Eigen::Matrix<double, 6, 1> momentum = Eigen::Matrix<double, 6, 1>::Zero();
  double base_z_m = 0.0;       ///< floating base height [m]
  double base_tilt_rad = 0.0;  ///< angle between the base's z axis and the world's [rad]
  std::vector<FootTick> feet;  ///< robot model feet() order
  int other_contacts = 0;      ///< contacts of non-foot robot bodies (a fall)
  int self_contacts = 0;       ///< robot-robot contacts
  Eigen::Vector3d push_force_n = Eigen::Vector3d::Zero();  ///< external push (world) [N]
  Eigen::VectorXd tau_nm;            ///< commanded torques, actuator order [N·m]
  Eigen::VectorXd q_actuated_rad;    ///< actuated joint positions, actuator order [rad]
  Eigen::VectorXd v_actuated_rad_s;  ///< actuated joint velocities, actuator order [rad/s]
  double platform_position = 0.0;    ///< platform joint [m or rad]; 0 without one
  // The controller's report (the whole-body controller; the defaults for the joint PD).
  double solve_us = 0.0;
  double tick_us = 0.0;       ///< the controller's whole tick, wall clock [µs]
  bool controller_ok = true;  ///< false: fallback torques
  wbc::FallbackReason fallback_reason = wbc::FallbackReason::kNone;
  double hard_slack = 0.0;
  /// The controller's torques before clamping: max_i |τ_i| / τ_i,max, and the joints with a
  /// torque-limit row active (|τ_i| ≥ 0.99 τ_i,max). Without a controller report: from tau_nm.
  double torque_ratio_unclamped = 0.0;
  int torque_rows_at_limit = 0;
  /// The swing foot's position error after this tick's controller update (0 before any) [m].
  double swing_error_m = 0.0;
  /// After this tick's controller update the swing contact is released (the foot is tracked).
  bool swing_tracked = false;
  /// Realised minus desired momentum rate [l̇; κ̇] [N, N·m]: the rate the controller's solved
  /// contact wrenches give about the measured CoM (Σ G_i λ_i + [m g; 0]) minus the rate the
  /// feedback law asked for (all six rows, whatever the momentum task's axis weights).
  Eigen::Matrix<double, 6, 1> momentum_rate_error = Eigen::Matrix<double, 6, 1>::Zero();

  /// A record for `feet` feet and `na` actuated joints.
  static TickRecord sized(int feet, int na);
};

/// One foot's limits and initial pose, as the metrics judge it.
struct FootSetup {
  std::string name;                                          ///< the foot frame's name
  Eigen::Vector2d half_extents_m = Eigen::Vector2d::Zero();  ///< sole half-extents [m]
  double friction = 1.0;                                     ///< friction coefficient [-]
  Eigen::Vector3d p0_WS = Eigen::Vector3d::Zero();           ///< sole pose at t = 0
  Eigen::Matrix3d R0_WS = Eigen::Matrix3d::Identity();
};

/// A push as the per-push report names and windows it.
struct PushWindow {
  std::string body;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  double start_s = 0.0;
  double duration_s = 0.0;
  double impulse_ns = 0.0;
};

/// What the metrics need to know about the run before its first tick.
struct MetricsSetup {
  double weight_n = 0.0;    ///< m g [N]
  double mass_kg = 0.0;     ///< m [kg] (the rest criterion's |l|/m, |κ|/m)
  double duration_s = 0.0;  ///< scenario duration [s] (the last push's window ends 1 s after)
  double fall_height_fraction = 0.75;
  Eigen::Vector3d com0_m = Eigen::Vector3d::Zero();  ///< CoM at t = 0 [m]
  double base_z0_m = 0.0;                            ///< base height at t = 0 [m]
  std::vector<FootSetup> feet;                       ///< robot model feet() order
  Eigen::VectorXd torque_limits_nm;                  ///< actuator order
  std::vector<PushWindow> pushes;
  /// The run has a controller report (whole-body controller): CoM error, fallbacks, slack and
  /// timings are reported.
  bool controller_report = false;
  bool single_leg = false;
  int swing_foot = -1;  ///< single leg: the swing foot (feet() index), else −1
  /// Single leg: contacts of the swing foot count from this time on (it has lifted) [s].
  double swing_lifted_s = 0.0;
  int expected_ticks = 0;  ///< for reserving the per-tick series
  /// The run's criteria (empty: success is "did not fall").
  std::vector<Criterion> criteria;
  std::vector<std::string> joint_names;  ///< actuator order
  /// The posture reference (actuator order) [rad]; empty: no posture figure.
  Eigen::VectorXd q_posture_rad;
  /// ≥ 0: the posture reference is instead the posture measured at the first tick at or after
  /// this time [s] (single leg: the stance leg holds the CoM over its sole, away from the
  /// nominal posture; the criterion asks that the robot return to its posture before the push).
  double posture_reference_at_s = -1.0;
  /// Per actuated joint: judged by the posture criterion / by the rest criterion's joint speed.
  std::vector<bool> posture_judged, rest_judged;
  /// At rest: |l|/m [m/s], |κ|/m [m²/s] and every judged joint speed [rad/s] below these.
  double rest_linear_m_s = 0.005, rest_angular_m2_s = 0.005, rest_joint_rad_s = 0.05;
  /// A sole planned in contact that loses every contact point for longer than this chatters [s].
  double max_contact_gap_s = 0.002;
  /// A sole is loaded (its CoP margin is judged) while it carries at least this share of the
  /// weight.
  double loaded_fraction = 0.1;
  /// The CoP margin is judged from this time on [s]: the first ticks' wrenches are MuJoCo's
  /// answer to the initial placement (at t = 0 before any torque acted; TALOS's soles start on
  /// their outer edge for 3 ms), not the controller's balance.
  double cop_margin_from_s = 0.01;
};

/// The bench JSON of DESIGN.md for a series of timings [µs].
struct TimingSummary {
  double median_us = std::numeric_limits<double>::quiet_NaN();
  double p99_us = std::numeric_limits<double>::quiet_NaN();
  double max_us = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
  /// Of `us` (sorted here; percentiles by mocca::percentileOfSorted); NaN figures when empty.
  static TimingSummary of(std::vector<double> us);
};

/// One push's report.
struct PushFigures {
  PushWindow push;
  /// max |l| [N·s] and max |κ| [N·m·s] from the push's start to 1.5 s after its end.
  double peak_linear_momentum_ns = 0.0;
  double peak_angular_momentum_nms = 0.0;
  /// From the push's end until |l| and |κ| stay below 10 % of their peaks up to the next push;
  /// NaN if they never do [s].
  double settling_time_s = std::numeric_limits<double>::quiet_NaN();
  /// The largest rotation of a sole held in contact, from the push's start to the next push [rad].
  double max_foot_rotation_rad = 0.0;
  /// Single leg: the swing foot's largest tracking error in the 0.5 s before the push and from
  /// its start to 1 s after its end [m] (the error as of the tick before, as the runner always
  /// measured it).
  double swing_error_before_m = 0.0;
  double swing_error_after_m = 0.0;
};

/// One foot's figures (metrics.json "feet", robot model feet() order).
struct FootFigures {
  std::string name;
  /// The smallest distance of the measured CoP to the sole's nearest edge while the sole is
  /// planned in contact and loaded (setup loaded_fraction of the weight), from setup
  /// cop_margin_from_s on; NaN if never [m].
  /// Negative: outside the sole (not possible for a rigid box sole).
  double min_cop_margin_m = std::numeric_limits<double>::quiet_NaN();
  double max_rotation_rad = 0.0;     ///< relative to the surface, while planned in contact
  double max_slip_m = 0.0;           ///< tangential, relative to the surface, planned in contact
  int planned_contacts = 0;          ///< contact phases planned (a phase begins when not released)
  int touchdowns = 0, liftoffs = 0;  ///< contact-point changes 0 ↔ > 0 while planned in contact
  /// Longest time without contact points while planned in contact, once touched in the phase [s].
  double max_contact_gap_s = 0.0;
  int long_gaps = 0;  ///< gaps longer than setup max_contact_gap_s
};

/// A run's figures (metrics.json's keys in brackets where they differ).
struct RunFigures {
  bool fell = false;
  double fall_time_s = std::numeric_limits<double>::quiet_NaN();  ///< NaN: did not fall
  double max_com_deviation_m = 0.0;                               ///< max |r − r(0)|
  double final_com_deviation_m = 0.0;                             ///< |r − r(0)| at the last tick
  /// After the last push: the last time |r − r_ref| exceeded 5 mm, from the push's end [s].
  double recovery_time_s = 0.0;
  double max_base_tilt_rad = 0.0;
  double min_base_height_m = 0.0;
  double max_foot_slip_m = 0.0;        ///< tangential, relative to the surface, feet held down
  double max_foot_rotation_rad = 0.0;  ///< of the soles held down, relative to the surface
  /// max |τ_i| / τ_i,max before clamping (the controller's solution; the joint PD's command).
  double max_torque_ratio = 0.0;
  int torque_saturation_ticks = 0;  ///< ticks with a torque-limit row at ≥ 0.99 of its limit
  int max_other_contacts = 0;
  int max_self_contacts = 0;
  double max_linear_momentum_ns = 0.0;    ///< max |l| [N·s]
  double max_angular_momentum_nms = 0.0;  ///< max |κ| [N·m·s]
  /// [cop_margin_m] min over the feet of FootFigures::min_cop_margin_m (NaN: none loaded) [m].
  double min_cop_margin_m = std::numeric_limits<double>::quiet_NaN();
  /// Σ over the feet of touchdowns and lift-offs beyond one each per planned contact, plus the
  /// gaps longer than setup max_contact_gap_s.
  int chatter_events = 0;
  /// After the last push's end: when the robot came to rest and stayed so to the end (setup
  /// rest_*), from the push's end; NaN if not at rest at the end (or no push) [s].
  double rest_time_s = std::numeric_limits<double>::quiet_NaN();
  /// At the last tick: max |q_i − q_posture,i| over the judged joints, and that joint [rad].
  double posture_error_rad = 0.0;
  std::string posture_worst_joint;
  /// Single leg: max over the pushes of swing_error_after_m − swing_error_before_m [m].
  double swing_error_increase_m = 0.0;
  std::vector<FootFigures> feet;
  // Measured friction of the feet that carry ≥ 0.5 % of the weight.
  int friction_violations = 0;  ///< [measured_friction_violations]
  double max_friction_ratio = 0.0;
  // With a controller report.
  bool controller_report = false;
  double max_com_error_m = 0.0;  ///< [com_drift_m] max |r − r_ref| (r_ref = r(0) without report)
  int fallback_ticks = 0;
  /// The first fallback's reason ("" without one).
  std::string_view first_fallback_reason;
  double max_hard_slack = 0.0;
  /// RMS over the run and max of |l̇ − l̇_des| [N] and |κ̇ − κ̇_des| [N·m] (momentum_rate_error).
  double rms_linear_rate_error_n = 0.0, max_linear_rate_error_n = 0.0;
  double rms_angular_rate_error_nm = 0.0, max_angular_rate_error_nm = 0.0;
  TimingSummary solve_time, controller_tick;
  // Single leg (with a controller report).
  bool single_leg = false;
  double max_swing_error_m = 0.0;
  int swing_foot_contact_ticks = 0;  ///< ticks with the swing foot touching once lifted
  std::vector<PushFigures> pushes;
  /// The verdicts of the run's criteria (RunMetrics::figures() evaluates them).
  std::vector<CriterionResult> criteria;

  /// The run's verdict: no fall and every criterion passed.
  bool success() const;
  /// "ok", or "failed: " and each failed criterion with its value and threshold (a fall with
  /// its time, fallbacks with the first reason), e.g. "failed: fell at 1.23 s; rest_time_s = nan
  /// (needs <= 3)".
  std::string status() const;
};

/// What metrics.json says besides the figures.
struct RunInfo {
  std::string scenario, robot, controller;
  double duration_s = 0.0;
  double push_impulse_ns = 0.0;                 ///< the pushes' nominal impulses [N·s]
  double applied_impulse_ns = 0.0;              ///< as the world applied them [N·s]
  std::optional<nlohmann::json> levels_at_end;  ///< the controller's levels at the last tick
  std::string physics_integrator;
  std::string video;  ///< "off" or "written"
  double wall_time_s = 0.0;
  nlohmann::json wall_time_split = nlohmann::json::object();
};

/// Observes a run tick by tick; figures() and toJson() at any time (normally after the last).
class RunMetrics {
 public:
  explicit RunMetrics(MetricsSetup setup);
  /// One tick: its record must have setup().feet.size() feet and torque_limits' size of torques.
  void observe(const TickRecord& tick);
  /// The figures over the ticks observed so far (the per-push ones are computed here).
  RunFigures figures() const;
  /// metrics.json's document (non-finite values as numbers; encode them to write).
  nlohmann::json toJson(const RunInfo& info) const;
  const MetricsSetup& setup() const { return setup_; }

 private:
  PushFigures pushFigures(const PushWindow& p) const;
  double observeFoot(std::size_t i, const FootTick& fc, double t, double dt);

  MetricsSetup setup_;
  RunFigures f_;
  double last_push_end_ = 0.0;
  // The previous tick's swing tracking (the per-push swing errors use it).
  bool prev_swing_tracked_ = false;
  double prev_swing_error_ = 0.0;
  std::vector<double> solve_times_, tick_times_;
  double sum_sq_linear_rate_error_ = 0.0, sum_sq_angular_rate_error_ = 0.0;
  // Per tick, for the per-push report: |h_G|, the swing error (NaN when untracked), the largest
  // rotation of a sole held in contact.
  std::vector<double> times_, linear_norms_, angular_norms_, swing_errors_, foot_rotations_;
  // Per foot: the previous tick's contact and plan, the current gap's start.
  struct FootTrack {
    bool touching = false, planned = false, touched = false;
    double gap_start = -1.0;
  };
  std::vector<FootTrack> tracks_;
  double rest_since_ = -1.0;  ///< start of the current at-rest streak (< 0: not at rest)
  double prev_t_ = 0.0;
  bool first_tick_ = true;
  Eigen::VectorXd last_q_, q_posture_;
};

/// metrics.json's document for `figures` and `info` (non-finite values as numbers).
nlohmann::json metricsJson(const RunFigures& figures, const RunInfo& info);

}  // namespace mocca::scenario
