#pragma once
// LQR momentum feedback (paper Sec. II-A, Eq. 3) on the linearised Eq. 1
// (mocca/feedback/linearisation.hpp), in the scaled state z = S_x x = (r, l/m, κ/m) with the
// input the total contact wrench per unit mass W̃ = W/m about the planned CoM (6-D for every
// contact set):
//   ż = Ã z + [0; I₆] W̃,  Ã = [0 I 0; 0 0 0; [F*/m]× 0 0],
//   cost ∫ zᵀ Q z + Σ_i ũ_iᵀ R̃_i ũ_i dt with ũ_i = u_i/m the per-contact wrenches (sole axes).
// Minimising Σ ũᵢᵀR̃ᵢũᵢ subject to Σ G*_i ũ_i = W̃ gives the weighted pseudo-inverse
// ũ_i = R̃_i⁻¹ G*_iᵀ M̃⁻¹ W̃ with M̃ = Σ G*_i R̃_i⁻¹ G*_iᵀ, so the Riccati equation needs only
// S̃ = [0; I] M̃ [0 I] (no inverse: a rank-deficient contact set is fine) and the per-contact
// gains are K̃_i = R̃_i⁻¹ G*_iᵀ [0 I] P̃. Unilateral contacts: R̃_i is divided by
// max(min_load, f*_z,i/(m|g|)), so that a contact being made or broken gets almost no feedback.
// Sign of the CoM → angular-momentum coupling (derived from Ã): ∂κ̇/∂r = [F*]× with F* ≈ m|g| ẑ
// in stance, so a forward CoM error δr_x > 0 drives κ̇_y = +m|g| δr_x; the push-back force
// δF_x < 0 at the soles, below the CoM, adds a moment of the same sign. The law therefore asks
// for κ̇_y > 0 when δr_x > 0 and κ̇_x < 0 when δr_y > 0 (the hip strategy: the body pitches
// towards the error to push the CoM back); the optimal total torque about r* is small and does
// not cancel it (docs/controller.md "Momentum feedback").

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "mocca/centroidal/momentum_trajectory.hpp"
#include "mocca/feedback/linearisation.hpp"
#include "mocca/feedback/momentum_feedback.hpp"
#include "mocca/feedback/riccati.hpp"

namespace mocca::feedback {

/// The LQR's cost, per unit mass (so that one set of numbers suits any robot).
struct LqrCost {
  Eigen::Vector3d q_com{400.0, 400.0, 400.0};        ///< on r, W axes [1/m²]
  Eigen::Vector3d q_com_velocity{10.0, 10.0, 10.0};  ///< on l/m [s²/m²]
  Eigen::Vector3d q_angular{100.0, 100.0, 100.0};    ///< on κ/m [s²/m⁴]
  Eigen::Vector2d r_force{1.0, 1.0};  ///< on f/m, sole axes: tangential (x, y), normal (z) [s⁴/m²]
  Eigen::Vector2d r_torque{1.0, 1.0};  ///< on τ/m: tangential (x, y), normal (z) [s⁴/m⁴]
  double min_load = 0.02;              ///< floor of the load fraction f_z/(m|g|) [-]
  /// On the total moment T/m about the planned CoM (≈ κ̇/m), world axes [s⁴/m⁴]; ≥ 0. It prices
  /// the angular-momentum rate that the contacts' moment demands of the body: in a layout whose
  /// κ̇ rows are traded against the posture, κ̇ is not free (docs/controller.md "The price of
  /// κ̇"). 0: κ̇ costs nothing beyond the sole wrenches that make it.
  Eigen::Vector3d r_angular_rate{0.0, 0.0, 0.0};
  Matrix9 Q() const;
  /// diag(R̃_i) for a contact (torque entries +∞ for points: they take no torque).
  Vector6 inputWeights(contact::ContactType type) const;
};

/// With the cost on T̃ = T/m, E = diag(0, r_angular_rate): the total-wrench input W̃ costs
/// W̃ᵀ(M̃⁻¹ + E)W̃, so S̃ = [0; I] N [0 I] with N = M̃ (I + E M̃)⁻¹ (no inverse of M̃), and the
/// per-contact gains gain the factor (I + E M̃)⁻¹ (`mix`): ũ_i = −R̃_i⁻¹ G*_iᵀ (I + E M̃)⁻¹ [0 I] P̃ z.
/// @return (I + E M̃)⁻¹ (the identity when E = 0). Allocates nothing.
Eigen::Matrix<double, 6, 6> angularRateMix(const Eigen::Matrix<double, 6, 6>& M,
                                           const LqrCost& cost);

/// The scaled model at an operating point: Ã, S̃ and the per-contact law data.
struct ScaledModel {
  Matrix9 A = Matrix9::Zero();
  Matrix9 S = Matrix9::Zero();
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();  ///< Σ G̃*R̃⁻¹G̃*ᵀ
  Eigen::Matrix<double, 6, 6> mix = Eigen::Matrix<double, 6, 6>::Identity();  ///< (I + E M̃)⁻¹
  std::array<LawGains::Contact, kMaxContacts> contacts{};
  bool flight = true;  ///< no contact: the input does nothing (K = 0)
};
/// @pre contact slots < kMaxContacts
ScaledModel scaledModel(const OperatingPoint& op, const LqrCost& cost);

/// The law's gains for P̃ and a scaled model (Y = (I + E M̃)⁻¹ [0 I] P̃ S_x).
LawGains lawGains(double mass, const Matrix9& P, const ScaledModel& model);

/// The physical total-wrench gain K_W (6 × 9): W − W* = −K_W (x − x*), W about r* [N, N·m].
Eigen::Matrix<double, 6, 9> totalWrenchGain(double mass, const Matrix9& P, const ScaledModel& m);

/// Stationary LQR of one operating point (CARE by the sign function). A rank-deficient M̃ (one or
/// two point contacts) is regularised by 1e-8 tr(M̃)/6 · I for the solve only.
CareResult solveStationary(const ScaledModel& model, const LqrCost& cost);

/// Time-varying LQR along a plan: the differential Riccati equation integrated backwards by RK4,
/// restarted exactly at every knot where the active contact set changes (steps ≤ max_step inside
/// a phase, never across a switch), from the final contact set's stationary solution. Flight
/// phases: K = 0 and P̃ propagated by the free dynamics. P̃ is stored at the RK4 nodes and
/// interpolated linearly; evaluate() allocates nothing. Slot i is the plan's effector i.
struct TimeVaryingOptions {
  double max_step = 0.01;  ///< largest RK4 step inside a phase [s]
  /// true: terminal P̃ = the final set's stationary solution; false: P̃(T) = 0 (finite horizon).
  bool stationary_terminal = true;
};

class TimeVaryingLqr : public MomentumFeedback {
 public:
  /// @param cop_bound the CoP bound on the whole feedback term (evaluateLaw; docs/controller.md
  ///        "The CoP bound for the LQR"); off by default
  TimeVaryingLqr(const centroidal::MomentumTrajectory& trajectory, const LqrCost& cost,
                 const TimeVaryingOptions& options = {}, const CopBound& cop_bound = {});

  void evaluate(double t, const MomentumState& x, const MomentumReference& ref,
                std::span<const ContactMeasurement> contacts, FeedbackOutput* out) const override;

  /// P̃(t) (right-continuous at switches; clamped to [0, duration]).
  Matrix9 riccati(double t) const;
  /// The gains at t for the law; loads from `ref` (as evaluate() does).
  LawGains gains(double t, const MomentumReference& ref) const;
  /// The final contact set's stationary solution (converged = false in flight).
  const CareResult& terminal() const { return terminal_; }
  int numNodes() const { return static_cast<int>(P_.size()); }
  int numSegments() const { return static_cast<int>(segments_.size()); }
  /// The switch times (segment starts) [s].
  std::vector<double> switchTimes() const;

 private:
  struct Segment {
    double t0 = 0.0, t1 = 0.0, h = 0.0;
    int first = 0, steps = 0;  ///< nodes first … first + steps in P_
    bool flight = true;
    std::array<int, kMaxContacts> phase{};  ///< active phase per slot, −1 if none
  };
  int segmentAt(double t) const;

  LqrCost cost_;
  CopBound bound_;
  double mass_;
  Eigen::Vector3d gravity_;
  bool angular_rate_cost_ = false;  ///< r_angular_rate > 0: the gains need (I + E M̃)⁻¹ at t
  int slots_ = 0;
  std::vector<Segment> segments_;
  std::vector<Matrix9> P_;
  std::vector<contact::ContactSurface> surfaces_;  ///< per plan phase
  std::array<Vector6, kMaxContacts> r_inv_{};      ///< 1 / diag(R̃) per slot (type of its phases)
  CareResult terminal_;
};

/// Stationary LQR for fixed contacts: one CARE per non-empty subset of the declared contacts
/// (static equilibrium at the given CoM; for a subset that cannot hold it — a sole's CoP outside
/// its rectangle or f_z ≤ 0, e.g. one foot of a robot standing on two — at the CoM moved normal to
/// gravity over the mean of the subset's contact points), and for subsets of two or more, per
/// contact unloading at each sample of `unload_samples` (its load fraction; the others share the
/// rest). evaluate() selects by the measured active set and the shares of the reference's planned
/// normal forces f*_z,i / Σ f*_z (nearest in log; the equilibrium's entry when none is planned).
/// Sets whose CARE fails (not stabilisable) get K = 0. Slot i is contacts[i]. With cop_bound
/// enabled the feedback term is scaled by the CoP bound (evaluateLaw).
class StationaryLqr : public MomentumFeedback {
 public:
  StationaryLqr(double mass, const Eigen::Vector3d& com_W,
                std::span<const contact::ContactSurface> contacts, const LqrCost& cost,
                const std::vector<double>& unload_samples = {0.25, 0.1, 0.05, 0.02},
                const Eigen::Vector3d& gravity_W = centroidal::kGravity_W,
                const CopBound& cop_bound = {});

  void evaluate(double t, const MomentumState& x, const MomentumReference& ref,
                std::span<const ContactMeasurement> contacts, FeedbackOutput* out) const override;

  struct Entry {
    std::uint32_t mask = 0;  ///< slots of the set
    int unloading = -1;      ///< the slot at a sampled load, −1: the equilibrium's loads
    std::array<double, kMaxContacts> log_load{};
    ScaledModel model;
    CareResult care;
    Matrix9 P = Matrix9::Zero();  ///< care.P when converged
  };
  const std::vector<Entry>& table() const { return table_; }
  /// The entry used for an active set and load fractions (load[0] < 0: the equilibrium's entry;
  /// nullptr: none converged).
  const Entry* select(std::uint32_t mask, const std::array<double, kMaxContacts>& load) const;

 private:
  double mass_;
  Eigen::Vector3d gravity_;
  LqrCost cost_;
  CopBound bound_;
  int slots_ = 0;
  std::vector<Entry> table_;
};

}  // namespace mocca::feedback
