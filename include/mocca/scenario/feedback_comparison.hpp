#pragma once
// The PD-vs-LQR momentum-feedback comparison (issue 20, items 7 and 8): push sweeps and
// half-bound pushes under three laws — the PD with the shipped gains (controllers/default.yaml),
// the PD with matched bandwidth (horizontal-CoM poles at standing equal to the LQR's) and the
// stationary LQR (the cost of controllers/default-lqr.yaml) — on each robot, in double support
// and on one foot, for two layouts of the momentum rows (the shipped one, κ̇ at level 4 with the
// posture, and the paper's, all six rows at level 3). Runs are independent and go to a pool of
// worker processes (fork). Outputs (docs/outputs.md "compare-feedback"): controllers/*.yaml (the
// descriptions used), one directory per run group, summary.json, summary.md, *.csv and *.png, and
// (also with gains_only) K(t) of the time-varying LQR over each robot's stepping-stones plan.

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <array>
#include <complex>
#include <filesystem>
#include <string>
#include <vector>

#include "mocca/centroidal/momentum_trajectory.hpp"
#include "mocca/feedback/lqr.hpp"
#include "mocca/robot/robot_model.hpp"

namespace mocca::scenario {

/// The PD gains whose closed loop has, at standing, the poles of the stationary LQR's closed loop
/// of the linearised Eq. 1 (scaled state (r, l/m, κ/m)). The loop decouples into three 3-state
/// subsystems, (r_x, l_x, κ_y), (r_y, l_y, κ_x) and (r_z, l_z, κ_z) (the model is symmetric in
/// the feet); in each, the CoM's two poles are the complex pair if there is one, else the two
/// real poles whose eigenvectors carry the most CoM (least |κ|/|r|): the PD's CoM loop r̈ = −kp r −
/// kd ṙ has s² + kd s + kp = (s − λ₁)(s − λ₂), so kp = λ₁λ₂ and kd = −(λ₁ + λ₂); the third pole λ₃
/// is the angular momentum's, κ̇ = −Kκ κ, Kκ = −λ₃.
struct MatchedPd {
  Eigen::Vector3d kp_com = Eigen::Vector3d::Zero();    ///< [1/s²]
  Eigen::Vector3d kd_com = Eigen::Vector3d::Zero();    ///< [1/s]
  Eigen::Vector3d kd_kappa = Eigen::Vector3d::Zero();  ///< [1/s]
  std::vector<std::complex<double>> lqr_poles;         ///< all nine, of the 9 × 9 loop [1/s]
  /// Per axis (x, y, z): the CoM pair and the κ pole of its subsystem [1/s].
  std::array<std::array<std::complex<double>, 3>, 3> axis_poles{};
  /// The largest entry of the closed loop outside the three subsystems (0: exactly decoupled).
  double max_coupling = 0.0;
  /// K_W (6 × 9), the total-wrench gain about the CoM: W − W* = −K_W (x − x*) [N, N·m per m,
  /// N·s, N·m·s].
  Eigen::Matrix<double, 6, 9> K_W = Eigen::Matrix<double, 6, 9>::Zero();
};

/// The matched PD for a robot standing in its nominal posture on its feet (double support), with
/// the LQR cost `cost`. @throws std::runtime_error if the stationary LQR does not converge.
MatchedPd matchedPd(const robot::RobotModel& model, const feedback::LqrCost& cost);

/// Writes the controller description of one law ("pd", "pd_matched", "lqr") and layout
/// ("default": controllers/default.yaml's levels; "level3": all six momentum rows at level 3, the
/// angular-only momentum task beside the posture dropped) into dir; returns its path. pd_matched
/// takes the horizontal kp_com, kd_com of `matched` (the vertical gains and Kκ stay the shipped
/// PD's); lqr takes controllers/default-lqr.yaml's momentum_feedback.
std::filesystem::path writeComparisonController(const std::filesystem::path& dir,
                                                const std::string& robot, const std::string& law,
                                                const std::string& layout,
                                                const MatchedPd& matched);

/// The time-varying LQR's gains along a plan (issue 20 item 8), sampled every `dt`: per sample
/// the total-wrench gain K_W(t) = G*(t) K(t) (6 × 9: [F; T about r*] − W* = −K_W (x − x*),
/// G* the map of the stacked contact wrenches to the total wrench about the planned CoM, K the
/// per-contact LQR gains), the planned load fractions, and the law's CoM → κ̇ map
/// ∂κ̇_des/∂r = [F*]× − K_W[T, r] (3 × 3 [N·m/m]): the gravity moment of the planned forces F*
/// about the displaced measured CoM (the A term, Eq. 1c) plus the LQR's feedback torque.
struct GainSchedule {
  double mass = 0.0;                   ///< [kg]
  std::vector<std::string> effectors;  ///< the plan's effectors (slot order)
  std::vector<double> switch_times;    ///< the LQR's segment starts [s]
  std::vector<double> t;               ///< sample times [s]
  std::vector<Eigen::VectorXd> load;   ///< per sample: f*_z,i / (m|g|), 0 when not in contact
  std::vector<Eigen::Matrix<double, 6, 9>> K_W;    ///< per sample (units: docs/outputs.md)
  std::vector<Eigen::Matrix3d> com_to_kappa_rate;  ///< per sample, ∂κ̇_des/∂r [N·m/m]
  std::vector<int> active_contacts;                ///< per sample, contacts with gains
};

/// The gains of feedback::TimeVaryingLqr(trajectory, cost) at t = 0, dt, 2 dt, … ≤ duration
/// (right-continuous at switches). `effectors`: a name per plan effector (for the CSV columns).
GainSchedule lqrGainSchedule(const centroidal::MomentumTrajectory& trajectory,
                             const feedback::LqrCost& cost, std::vector<std::string> effectors,
                             double dt = 0.01);

/// A scenario's plan planned on its robot, and its momentum trajectory.
struct PlannedScenario {
  std::vector<std::string> effectors;  ///< the plan's effectors, in its order (slot i)
  centroidal::MomentumTrajectory trajectory;
  std::filesystem::path plan_file;
};
/// Plans a scenario's `plan:` on its robot as the scenario's run does (centroidal::planForRobot,
/// then centroidal::planMomentum), here from the nominal posture at rest rather than the measured
/// initial state, the effectors in the plan's order.
/// @throws InputError for a scenario without `plan:` or a plan the planner cannot solve (naming
///         the scenario file)
PlannedScenario planScenario(const std::filesystem::path& scenario_file);

/// The CSV column names of writeGainSchedule for these effectors: t_s, active_contacts,
/// load_<effector>…, kw_<row>_<col> (rows fx fy fz tx ty tz, cols rx ry rz lx ly lz kx ky kz),
/// kdot_<a>_r<b>_nm_per_m (∂κ̇_des,a/∂r_b, a, b ∈ x y z), fb_t<a>_r<b>_nm_per_m (−K_W[T_a, r_b],
/// a, b ∈ x y: the plotted feedback torque).
std::vector<std::string> gainScheduleColumns(const std::vector<std::string>& effectors);

/// Writes the schedule as a CSV (gainScheduleColumns) and, if png is not empty, a PNG of the
/// CoM → κ̇ entries: −K_W[T, r] and ∂κ̇_des/∂r (x, y rows and columns), and the load fractions
/// (the contact phases). @throws std::runtime_error if gnuplot fails
void writeGainSchedule(const GainSchedule& s, const std::filesystem::path& csv,
                       const std::filesystem::path& png, const std::string& title);

/// One pushed body's two push sweeps for feedbackAcceptance: the law's and the base's
/// mergePushSweep metrics ({"directions": [{direction_rad, capture_point_bound_ns, survived_ns}]}),
/// null where the sweep has no result.
struct SweepPair {
  std::string body;  ///< e.g. "pelvis", "torso" (for the miss list)
  nlohmann::json law, base;
};

/// Issue 20's acceptance of a feedback law against a base law, the one rule of compare-feedback's
/// summary and `mocca report`:
/// - **survival**: in every pushed body and every direction of the base's sweep, the law survives
///   at least the base's impulse minus one bisection step (2 × bound / 2^bisections). A missing
///   result (the law's sweep, its direction or its survived_ns absent or NaN) is a miss; a
///   missing base sweep fails the rule (`sweeps_missing`).
/// - **at half the bound** (`*_half`: the half-bound jobs' result.json, {"directions":
///   [{peak_com_deviation_m, recovery_time_s}]}, null if missing): the law's peak CoM deviation
///   and recovery time (NaN: never recovered, compared as +∞) are both ≤ the base's in ≥ ⌈3/4⌉
///   of the directions (6 of 8, 3 of 4); a direction missing on either side is not compared, and
///   every direction must be compared.
/// Returns {survive_misses, survive_miss_list [{body, direction_rad, survived_ns,
/// base_survived_ns, step_ns}], sweeps_missing, survive_ok, directions, directions_better,
/// directions_peak_le, directions_recovery_le, directions_compared, directions_needed,
/// half_bound_ok, ok}; `directions` is the first base sweep's count (0: ok is false).
nlohmann::json feedbackAcceptance(const std::vector<SweepPair>& sweeps,
                                  const nlohmann::json& law_half, const nlohmann::json& base_half,
                                  int bisections);

struct FeedbackComparisonOptions {
  std::filesystem::path out_dir;
  /// 4 directions × 4 bisections on the humanoid only (unless `robots` is given).
  bool quick = false;
  std::vector<std::string> robots;   ///< "humanoid", "talos"; empty: both (quick: humanoid)
  std::vector<std::string> layouts;  ///< "default", "level3"; empty: both
  /// "double", "single": the supports run and summarised; empty: both
  std::vector<std::string> supports;
  /// "pd", "pd_matched", "lqr": the laws whose runs are made; empty: all three. The others are
  /// still summarised from what out_dir holds (missing: "–"), so a partial comparison can be
  /// completed later into the same out_dir. The half-bound pushes need the pd pelvis sweep.
  std::vector<std::string> laws;
  int directions = 0;  ///< 0: 8 (quick 4)
  int bisections = 0;  ///< 0: 7 (quick 4)
  int workers = 2;     ///< worker processes
  /// write the controllers, matched_pd.json and the K(t) schedules (gains-ROBOT-stepping-stones.*)
  /// only (no runs)
  bool gains_only = false;
  bool summary_only = false;  ///< no runs: summarise the runs already in out_dir
  /// skip the runs whose results out_dir already holds (a sweep's metrics.json, a half-bound
  /// result.json): an interrupted comparison continues where it stopped
  bool resume = false;
  bool progress = true;
};

/// Runs the comparison and writes its outputs into out_dir; returns summary.json's document.
/// @throws InputError for an unknown robot, layout, support or law name
nlohmann::json compareFeedback(const FeedbackComparisonOptions& options);

}  // namespace mocca::scenario
