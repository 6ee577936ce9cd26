#pragma once
// The PD-vs-LQR momentum-feedback comparison (issue 20, items 7 and 8): push sweeps and
// half-bound pushes under three laws — the PD with the shipped gains (controllers/default.yaml),
// the PD with matched bandwidth (horizontal-CoM poles at standing equal to the LQR's) and the
// stationary LQR (the cost of controllers/default-lqr.yaml) — on each robot, in double support
// and on one foot, for two layouts of the momentum rows (the shipped one, κ̇ at level 4 with the
// posture, and the paper's, all six rows at level 3). Runs are independent and go to a pool of
// worker processes (fork). Outputs (docs/outputs.md "compare-feedback"): controllers/*.yaml (the
// descriptions used), one directory per run group, summary.json, summary.md, *.csv and *.png.

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <array>
#include <complex>
#include <filesystem>
#include <string>
#include <vector>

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

struct FeedbackComparisonOptions {
  std::filesystem::path out_dir;
  /// 4 directions × 4 bisections on the humanoid only (unless `robots` is given).
  bool quick = false;
  std::vector<std::string> robots;   ///< "humanoid", "talos"; empty: both (quick: humanoid)
  std::vector<std::string> layouts;  ///< "default", "level3"; empty: both
  int directions = 0;                ///< 0: 8 (quick 4)
  int bisections = 0;                ///< 0: 7 (quick 4)
  int workers = 2;                   ///< worker processes
  bool gains_only = false;           ///< write the controllers and matched_pd.json only (no runs)
  bool summary_only = false;         ///< no runs: summarise the runs already in out_dir
  bool progress = true;
};

/// Runs the comparison and writes its outputs into out_dir; returns summary.json's document.
/// @throws InputError for an unknown robot or layout name
nlohmann::json compareFeedback(const FeedbackComparisonOptions& options);

}  // namespace mocca::scenario
