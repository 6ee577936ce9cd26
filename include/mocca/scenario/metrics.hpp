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
  Eigen::VectorXd tau_nm;          ///< commanded torques, actuator order [N·m]
  Eigen::VectorXd q_actuated_rad;  ///< actuated joint positions, actuator order [rad]
  double platform_position = 0.0;  ///< platform joint [m or rad]; 0 without one
  // The controller's report (the whole-body controller; the defaults for the joint PD).
  double solve_us = 0.0;
  double tick_us = 0.0;       ///< the controller's whole tick, wall clock [µs]
  bool controller_ok = true;  ///< false: fallback torques
  double hard_slack = 0.0;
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
};

/// The bench JSON of DESIGN.md for a series of timings [µs].
struct TimingSummary {
  double median_us = std::numeric_limits<double>::quiet_NaN();
  double p99_us = std::numeric_limits<double>::quiet_NaN();
  double max_us = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
  /// Of `us` (sorted here); NaN figures when empty.
  static TimingSummary of(std::vector<double> us);
};

/// One push's report.
struct PushFigures {
  PushWindow push;
  double peak_momentum_norm = 0.0;  ///< max |h_G| from the push's start to 1.5 s after its end
  /// From the push's end until |h_G| stays below 10 % of the peak up to the next push; NaN if it
  /// never does [s].
  double settling_time_s = std::numeric_limits<double>::quiet_NaN();
  /// The largest rotation of a sole held in contact, from the push's start to the next push [rad].
  double max_foot_rotation_rad = 0.0;
  /// Single leg: the swing foot's largest tracking error in the 0.5 s before the push and from
  /// its start to 1 s after its end [m] (the error as of the tick before, as the runner always
  /// measured it).
  double swing_error_before_m = 0.0;
  double swing_error_after_m = 0.0;
};

/// A run's figures (metrics.json's keys in brackets where they differ).
struct RunFigures {
  bool fell = false;
  double fall_time_s = std::numeric_limits<double>::quiet_NaN();  ///< NaN: did not fall
  double max_com_deviation_m = 0.0;                               ///< max |r − r(0)|
  double final_com_deviation_m = 0.0;                             ///< |r − r(0)| at the last tick
  /// After the last push: the last time |r − r(0)| exceeded 5 mm, from the push's end [s].
  double recovery_time_s = 0.0;
  double max_base_tilt_rad = 0.0;
  double min_base_height_m = 0.0;
  double max_foot_slip_m = 0.0;        ///< tangential, relative to the surface, feet held down
  double max_foot_rotation_rad = 0.0;  ///< of the soles held down, relative to the surface
  double max_torque_ratio = 0.0;       ///< max |τ_i| / τ_i,max
  int max_other_contacts = 0;
  int max_self_contacts = 0;
  double max_momentum_norm = 0.0;  ///< max |h_G|
  // Measured contact quality of the feet that carry ≥ 0.5 % of the weight.
  int cop_violations = 0;  ///< [measured_cop_violations] ticks × feet with the CoP > 1 mm out
  double max_cop_excess_m = 0.0;
  int friction_violations = 0;  ///< [measured_friction_violations]
  double max_friction_ratio = 0.0;
  // With a controller report.
  bool controller_report = false;
  double max_com_error_m = 0.0;  ///< max |r − r_ref|
  int fallback_ticks = 0;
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

  /// The run's verdict: today no fall. (The place where pass/fail criteria join: success is
  /// their conjunction.)
  bool success() const { return !fell; }
  /// "ok" or why not ("fell").
  std::string status() const { return fell ? "fell" : "ok"; }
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
  std::vector<double> times_, momentum_norms_, swing_errors_, foot_rotations_;
};

/// metrics.json's document for `figures` and `info` (non-finite values as numbers).
nlohmann::json metricsJson(const RunFigures& figures, const RunInfo& info);

}  // namespace mocca::scenario
