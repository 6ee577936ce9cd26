#pragma once
// The whole-body controller: a strict hierarchy of tasks on x = [v̇; λ], assembled from a YAML
// controller description (docs/controller.md) and solved with mocca::qp::HqpSolver every tick.
// τ is recovered from the actuated rows of the dynamics. update() allocates nothing.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mocca/feedback/lqr.hpp"
#include "mocca/qp/hqp_solver.hpp"
#include "mocca/wbc/tasks.hpp"

namespace mocca::wbc {

struct TaskSpec {
  std::string type;
  double weight = 1.0;
  double kp = -1.0, kd = -1.0;  ///< < 0: the task's default
  int facets = 4;
  double min_normal_fraction = 0.0;  ///< wrench_cone: WrenchConeTask::min_normal_fraction
  double max_deceleration = 20.0;
  bool skip_constrained_chains = false;  ///< posture: PostureTask::skip_constrained_chains
  double posture_return = 0.0;           ///< momentum: MomentumTask::posture_return [1/s²]
  double posture_return_damping = 0.0;   ///< momentum: MomentumTask::posture_return_damping [1/s]
  double swing_damping = 0.0;            ///< momentum: MomentumTask::swing_damping [1/s]
  bool load_weighting = false;  ///< force_regularisation: ForceRegularisationTask::load_weighting
  double min_load_fraction = 0.05;  ///< force_regularisation: its min_load_fraction (> 0)
  Eigen::Matrix<double, 6, 1> axis_weights = Eigen::Matrix<double, 6, 1>::Ones();
};

struct LevelSpec {
  std::string name;
  std::vector<TaskSpec> tasks;
};

/// Compensation of the joints' dry friction that the model declares (MJCF `frictionloss`,
/// mjModel::dof_frictionloss): after the solve each actuated joint's torque gets
/// τ_f = f_loss · clamp((v + lookahead_s · v̇) / velocity_scale, −1, 1), v the measured joint
/// velocity and v̇ the solution's joint acceleration: the friction the joint meets when it moves
/// the way the tasks ask (docs/controller.md "Joint friction"). Viscous damping and armature
/// need none: h and M carry them. A model without frictionloss gets τ_f = 0.
struct FrictionCompensation {
  bool enabled = true;          ///< `joint_friction.compensate`
  double lookahead_s = 0.05;    ///< `joint_friction.lookahead_s` [s]
  double velocity_scale = 0.1;  ///< `joint_friction.velocity_scale` [rad/s or m/s], > 0
};

/// Which momentum feedback law the description asks for (docs/controller.md "Momentum feedback").
enum class MomentumFeedbackType { kPd, kLqr };

struct ControllerDescription {
  std::filesystem::path file;
  std::string name;
  std::vector<std::string> contacts;  ///< feet of the robot description
  std::vector<LevelSpec> levels;
  /// Momentum PD gains (per axis): CoM stiffness [1/s²], damping [1/s], κ damping [1/s].
  Eigen::Vector3d kp_com{20.0, 20.0, 20.0}, kd_com{10.0, 10.0, 10.0}, kd_kappa{5.0, 5.0, 5.0};
  /// `momentum_feedback.type` (default pd) and the LQR's cost (`momentum_feedback.lqr`).
  MomentumFeedbackType feedback_type = MomentumFeedbackType::kPd;
  feedback::LqrCost lqr;
  /// `momentum_feedback.cop_bound`, `cop_bound_margin_m`: the PD's l̇_xy bounded by the CoP
  /// (feedback::boundRateByCop; docs/controller.md "The CoP bound"), the LQR's whole feedback
  /// term scaled by it (feedback::evaluateLaw; "The CoP bound for the LQR").
  feedback::CopBound cop_bound;
  FrictionCompensation joint_friction;
};

/// What the joints above a foot frame let its CoP reach (feedback::SoleTorqueLimit), from the
/// model at its nominal configuration: walking from the foot's body towards the base, the first
/// hinge whose axis is within 18° of the sole's y axis (the ankle pitch) bounds the CoP's x, the
/// first within 18° of its x axis (the ankle roll) its y: their torque limits (0 for a joint
/// without a motor) divided by the axis' alignment, and where they cross the sole plane. Limits
/// stay +∞ for an axis without such a joint or a frame index out of range.
feedback::SoleTorqueLimit soleTorqueLimit(const robot::RobotModel& model, int frame);

/// Reads and validates a description against the robot. @throws InputError (file, field, value)
/// for unknown tasks or contacts, empty levels, negative gains or weights, an unknown feedback
/// type, non-positive LQR weights or wrongly sized ones, a negative friction look-ahead or a
/// non-positive velocity scale.
ControllerDescription loadControllerDescription(const std::filesystem::path& file,
                                                const robot::RobotModel& model);

/// Why a tick returned fallback torques (kNone: it did not).
enum class FallbackReason {
  kNone,
  kBadState,        ///< non-finite state
  kWrongSize,       ///< q, v or the references of the wrong size (a caller's programming error)
  kOtherModel,      ///< model data of another model
  kSolverFailed,    ///< the HQP did not reach an optimum, or x is not finite
  kHardViolated,    ///< the hard level (cones, torque limits) needs slack
  kInactiveWrench,  ///< a released contact carries a wrench
};
/// A static string for `r` ("" for kNone): "bad state", "bad state: q (nq), v (nv), the posture
/// reference (na) or the contact references (one per declared contact) of the wrong size",
/// "bad state: data of another model",
/// "solver failed", "hard constraints violated", "an inactive contact carries a wrench".
std::string_view toString(FallbackReason r);

struct ControllerReport {
  bool ok = true;  ///< false: fallback torques were returned
  FallbackReason fallback = FallbackReason::kNone;
  /// toString(fallback): a view of a static string (assigning it allocates nothing).
  std::string_view reason;
  /// The torques of the solution before clamping to the limits (the fallback torques on a
  /// fallback tick): max_i |τ_i| / τ_i,max, and the number of joints with |τ_i| ≥ 0.99 τ_i,max
  /// (their torque-limit rows are active).
  double max_torque_ratio = 0.0;
  int torque_rows_at_limit = 0;
  /// max_i |τ_f,i|: the largest joint-friction compensation in those torques [N·m]
  /// (FrictionCompensation; 0 on a fallback tick).
  double max_friction_torque = 0.0;
  double time_us = 0.0;  ///< whole update() [µs]
  double solve_us = 0.0;
  qp::SolveStatus status = qp::SolveStatus::kOptimal;
  int hard_level = -1;      ///< the level with the wrench cones and limits
  double hard_slack = 0.0;  ///< its slack norm
  const qp::HqpResult* result = nullptr;
};

class WholeBodyController {
 public:
  WholeBodyController(const robot::RobotModel& model, const ControllerDescription& description,
                      double dt = 0.001);
  ~WholeBodyController();

  /// A references object sized for this controller (contacts, posture), to fill and pass back.
  References makeReferences() const;
  int contactIndex(const std::string& name) const;
  const std::vector<ContactState>& contacts() const { return contacts_; }

  /// Joint torques (na, actuator order) [N·m] for the measured state. Never NaN, never beyond
  /// the torque limits: on a bad state, a failed solve or violated hard constraints it returns
  /// the last good torques clamped (zero before any) and report().ok = false. Sizes are checked
  /// in every build type, without throwing: q (nq), v (nv), refs.q_posture (na) and
  /// refs.contacts (one per declared contact) of another size give FallbackReason::kWrongSize.
  const Eigen::VectorXd& update(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                const References& refs);
  /// The same for the measured state of `data`: a RobotData of this controller's model (the same
  /// RobotModel object) that the caller has already updated at (q, v), so that the model is
  /// updated once per tick. It is read, not copied: it must stay unchanged until the next
  /// update(). Data of another model is a bad state (fallback torques, report().ok = false).
  const Eigen::VectorXd& update(const robot::RobotData& data, const References& refs);
  const ControllerReport& report() const { return report_; }
  /// The model data of the last update(): the controller's own, or the caller's.
  const robot::RobotData& data() const { return *ctx_.data; }
  const Eigen::VectorXd& solution() const { return x_; }
  const ControllerDescription& description() const { return desc_; }
  /// Level names and task types, for logs.
  const qp::HqpProblem& problem() const { return problem_; }

 private:
  void fallback(FallbackReason reason);
  /// Tasks, solve and τ for the state of `data` (already updated).
  void compute(const robot::RobotData& data, const References& refs);
  /// Whether refs has a posture reference of na entries and one contact reference per contact.
  bool sizesMatch(const References& refs) const;
  /// Largest |λ| entry of the inactive contacts in the solution (0 when all are active).
  double inactiveWrench(const References& refs) const;

  const robot::RobotModel& model_;
  ControllerDescription desc_;
  robot::RobotData data_;
  std::vector<ContactState> contacts_;
  std::vector<std::vector<std::unique_ptr<Task>>> levels_;
  Eigen::MatrixXd J_lambda_;
  Context ctx_;
  qp::HqpProblem problem_;
  std::unique_ptr<qp::HqpSolver> solver_;
  Eigen::VectorXd x_, tau_, tau_good_;
  /// Dry friction of each actuated joint (the model's dof_frictionloss; zeros when disabled).
  Eigen::VectorXd friction_loss_;
  ControllerReport report_;
  int hard_level_ = -1;
};

}  // namespace mocca::wbc
