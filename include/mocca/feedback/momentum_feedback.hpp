#pragma once
// Momentum feedback laws (paper Eq. 3): map the measured centroidal state, its reference and the
// active contacts to a desired momentum rate ḣ_des = [l̇; κ̇] and a preferred wrench per contact
// (sole frame [f; τ] at the sole centre, what the whole-body controller's force regularisation
// reads: wbc::ContactReference::preferred). The PD law is the paper's baseline; the LQRs
// (mocca/feedback/lqr.hpp) implement the same interface. Everything here is fixed-capacity:
// evaluate() allocates nothing, throws nothing (the 1 kHz path, DESIGN.md).

#include <Eigen/Core>
#include <array>
#include <limits>
#include <span>

#include "mocca/centroidal/momentum_dynamics.hpp"
#include "mocca/contact/contact_surface.hpp"

namespace mocca::feedback {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector9 = Eigen::Matrix<double, 9, 1>;
using centroidal::MomentumState;

/// The largest number of contact slots a feedback call handles (feet and hands).
inline constexpr int kMaxContacts = 8;

/// What a feedback law tracks at one time: the planned state x* = (r*, l*, κ*), its rate
/// ḣ* = [l̇*; κ̇*] [N, N·m] and the planned wrench u*_i of each contact slot (sole frame, at the
/// sole centre, [f (N); τ (N·m)], τ zero for point contacts, zero for slots without a planned
/// contact). Not centroidal::CentroidalReference, which is the planner's naive kinematic reference.
struct MomentumReference {
  MomentumState state;
  Vector6 rate = Vector6::Zero();
  std::array<Vector6, kMaxContacts> wrench_C{};  ///< u*_i per slot (value-initialised: zero)
};

/// One contact slot as measured: active or not, and where its contact frame C is (sole centre or
/// contact point, z the surface normal into the robot), its sole half-extents and type.
struct ContactMeasurement {
  bool active = false;
  contact::ContactSurface surface;
};

/// The output of one evaluation, sized at compile time.
struct FeedbackOutput {
  Vector6 momentum_rate = Vector6::Zero();  ///< ḣ_des = [l̇; κ̇] about the measured CoM [N, N·m]
  std::array<Vector6, kMaxContacts> preferred{};   ///< per slot, sole frame [f (N); τ (N·m)]
  std::array<bool, kMaxContacts> has_preferred{};  ///< false: the law prefers no wrench there
};

class MomentumFeedback {
 public:
  virtual ~MomentumFeedback() = default;
  /// Evaluates the law at time t [s] for the measured state x.
  /// @param contacts the contact slots, at most kMaxContacts (slot i ↔ ref.wrench_C[i] ↔
  ///        out->preferred[i]); inactive slots are ignored
  /// @param out written in full (slots beyond contacts.size() get has_preferred = false)
  virtual void evaluate(double t, const MomentumState& x, const MomentumReference& ref,
                        std::span<const ContactMeasurement> contacts,
                        FeedbackOutput* out) const = 0;
};

/// The CoP bound on a law's desired linear-momentum rate (docs/controller.md "The CoP bound").
/// The horizontal l̇ a law asks for implies, with f = l̇ − m g the total contact force and the
/// moment about the CoM left to κ̇ = 0, a ZMP on the plane z = z_s of the active soles:
/// p = r_xy − (r_z − z_s) f_xy / f_z. boundRateByCop() scales the horizontal feedback part of the
/// rate (l̇_xy − l̇*_xy, its direction kept) so that p stays inside the active soles' support
/// polygon shrunk by margin_m: a capture-point-style saturation at the support's edge.
/// With min_margin_m in (0, margin_m) the shrink yields to the capture point (captureMargin()).
/// What the joints above a sole let its CoP reach (docs/controller.md "The torque-limited CoP
/// bound"), in the sole's contact frame C: a joint with axis along C's y (the ankle pitch) carries
/// the moment f_z (p_x − a_x) of the normal force about its axis, so |p_x − a_x| ≤ τ_x / f_z with
/// τ_x its torque limit and a_x where its axis crosses the sole plane; likewise C's x (the ankle
/// roll) for p_y. The horizontal force's moment about the axes (its height above the sole) is
/// neglected.
struct SoleTorqueLimit {
  /// x(): the limit [N·m] bounding the CoP's x (the joint along C's y), y(): the CoP's y (the
  /// joint along C's x); +∞: none.
  Eigen::Vector2d torque_nm{std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::infinity()};
  Eigen::Vector2d axis_C = Eigen::Vector2d::Zero();  ///< (a_x, a_y) in C [m]
};

struct CopBound {
  bool enabled = false;    ///< `momentum_feedback.cop_bound` (off: the rate is not touched)
  double margin_m = 0.02;  ///< `momentum_feedback.cop_bound_margin_m`: the polygon's shrink [m]
  /// `momentum_feedback.cop_bound_min_margin_m`: the least shrink [m] when the capture point
  /// claims the room (0: the shrink is margin_m always).
  double min_margin_m = 0.0;
  /// `momentum_feedback.cop_bound_torque_limits`: the support polygon becomes the ZMPs the soles'
  /// joint torque limits allow at the rate's normal force (torqueLimitedPolygon()); `soles` per
  /// slot (wbc::soleTorqueLimit() fills them from the model).
  bool torque_limits = false;
  std::array<SoleTorqueLimit, kMaxContacts> soles{};
};

/// The support polygon the CoP bound uses [m] (counter-clockwise vertices in W's x, y; at most
/// kMaxPolygon): without torque limits (`limits` empty, none binding at f_z_total, or fewer than
/// two active slots: on one sole the hip strategy may take the CMP beyond the CoP) the convex
/// hull of the active soles' corners, half-extents h less margin_m (at least h / 2), and the
/// active point contacts. With them, the ZMPs p = Σ_i w_i c_i + Σ_i R_i δ_i that a load split
/// w (w_i ≥ 0, Σ w_i = 1, sole i carrying w_i f_z_total) allows, where per sole axis k
/// δ_ik ∈ [max(−w_i h_ik, w_i a_ik − t_ik), min(w_i h_ik, w_i a_ik + t_ik)],
/// t_ik = τ_ik / f_z_total: one sole alone (w_i = 1), and every pair of active slots mixed at the
/// load splits where an interval's end changes slope (exact for two soles: the bounds are
/// piecewise linear in w, so the set is the hull of those boxes; with more contacts an inner
/// approximation). No allocation. @return the vertex count (0: no active slot or < 3 vertices)
inline constexpr int kMaxPolygon = 512;
int supportPolygonOf(std::span<const ContactMeasurement> contacts, double margin_m,
                     std::span<const SoleTorqueLimit> limits, double f_z_total,
                     std::array<Eigen::Vector2d, kMaxPolygon + 1>* hull, double* z_s);

/// The shrink [m] the PD's CoP bound uses: margin_m, unless the instantaneous capture point
/// ξ = r_xy + l_xy / (m ω), ω = √(g / (r_z − z_s)), lies less than margin_m + min_margin_m inside
/// the unshrunk support polygon (depth d, the distance to its nearest edge line, negative
/// outside): then d − min_margin_m, and never less than min_margin_m. The LIP can stop ξ only
/// with the ZMP at or beyond it, so a shrink that leaves ξ outside the bounded region makes the
/// fall certain; this one keeps min_margin_m of room beyond ξ (ξ then moves back inside at
/// ≥ ω min_margin_m) and min_margin_m from the sole's edge. margin_m (bit for bit) when
/// min_margin_m ∉ (0, margin_m), with no active slot, fewer than 3 hull vertices, the CoM not
/// above the soles, gravity not along −z, or a non-finite input. No allocation, no exception.
/// @param l_W the measured linear momentum [N·s]
double captureMargin(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_W,
                     const Eigen::Vector3d& l_W, std::span<const ContactMeasurement> contacts,
                     const CopBound& bound);

/// Bounds rate->head<2>() (l̇_xy [N]) in place; ref_rate is the plan's ḣ* (its l̇*_xy is kept).
/// The support polygon: the convex hull, projected on the horizontal plane, of each active slot's
/// sole corners (half-extents less margin_m, at least half of each; a point contact's point);
/// z_s the mean height of the active slots. Unchanged, bit for bit, when the implied ZMP is
/// already inside, when f_z ≤ 0, the CoM not above the soles, fewer than 3 hull vertices, or a
/// non-finite input. If the plan's own ZMP p* (the rate at the reference) lies outside, the
/// whole l̇_xy is scaled from the CoM's ground point instead (and nothing if that is outside too).
/// Gravity is taken along −z of W. No allocation, no exception.
/// @return the scale applied to the bounded part, in [0, 1] (1: unchanged)
double boundRateByCop(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_W,
                      std::span<const ContactMeasurement> contacts, double margin_m,
                      const Vector6& ref_rate, Vector6* rate,
                      std::span<const SoleTorqueLimit> limits = {});

/// boundRateByCop() with the shrink captureMargin() (what MomentumPd calls).
double boundRateByCop(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_W,
                      const Eigen::Vector3d& l_W, std::span<const ContactMeasurement> contacts,
                      const CopBound& bound, const Vector6& ref_rate, Vector6* rate);

/// The CoP bound for a law whose rate is the plan's part plus a feedback part,
/// l̇(α) = l̇_ff + α (l̇ − l̇_ff) (the LQR: ḣ_des = [m g; 0] + G (u* − α K δx), docs/controller.md
/// "The CoP bound for the LQR"). As α goes from 0 to 1 the implied ZMP (κ̇ = 0, as in
/// boundRateByCop) moves along the segment from p(l̇_ff) to p(l̇): the largest α whose ZMP is in
/// the support polygon (shrunk by margin_m; built as in boundRateByCop) is the segment's exit,
/// s = rayExit, mapped back through α = s f_ff,z / (s f_ff,z + (1 − s) f_z) (closed form).
/// @param ldot_ff the law's l̇ without its feedback term (α = 0) [N]
/// @param ldot the law's l̇ with it (α = 1) [N]
/// @return α in [0, 1]; exactly 1 when p(l̇) is inside, when either f_z ≤ 0, the CoM is not above
///         the soles, fewer than 3 hull vertices, p(l̇_ff) is outside (nothing to scale towards),
///         or an input is not finite. No allocation, no exception.
double copFeedbackScale(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_W,
                        std::span<const ContactMeasurement> contacts, double margin_m,
                        const Eigen::Vector3d& ldot_ff, const Eigen::Vector3d& ldot,
                        std::span<const SoleTorqueLimit> limits = {});

/// The ZMP [m] (x, y in W) that a linear-momentum rate l̇ [N] implies about the CoM r_W on the
/// plane z = z_s (κ̇ = 0): r_xy − (r_z − z_s)(l̇_xy − m g_xy)/(l̇_z − m g_z).
Eigen::Vector2d impliedZmp(double mass, const Eigen::Vector3d& gravity_W,
                           const Eigen::Vector3d& r_W, double z_s, const Eigen::Vector3d& ldot);

/// Diagonal PD: l̇ = l̇* + m Kp (r* − r) + Kd (l* − l), κ̇ = κ̇* + Kκ (κ* − κ). Kp [1/s²] and
/// Kd [1/s] per axis act on the CoM (so the gains are mass-independent). It prefers no wrench.
/// With a CopBound enabled, l̇_xy is then bounded by boundRateByCop() with the shrink
/// captureMargin() (gravity_W [m/s²]).
class MomentumPd : public MomentumFeedback {
 public:
  MomentumPd(double mass, const Eigen::Vector3d& kp_com, const Eigen::Vector3d& kd_com,
             const Eigen::Vector3d& kd_kappa, const CopBound& cop_bound = {},
             const Eigen::Vector3d& gravity_W = Eigen::Vector3d(0.0, 0.0, -9.81))
      : mass_(mass),
        kp_(kp_com),
        kd_(kd_com),
        kk_(kd_kappa),
        bound_(cop_bound),
        gravity_(gravity_W) {}
  void evaluate(double t, const MomentumState& x, const MomentumReference& ref,
                std::span<const ContactMeasurement> contacts, FeedbackOutput* out) const override {
    (void)t;
    Vector6 rate = ref.rate;
    rate.head<3>() +=
        mass_ * kp_.cwiseProduct(ref.state.r - x.r) + kd_.cwiseProduct(ref.state.l - x.l);
    rate.tail<3>() += kk_.cwiseProduct(ref.state.kappa - x.kappa);
    if (bound_.enabled) {
      boundRateByCop(mass_, gravity_, x.r, x.l, contacts, bound_, ref.rate, &rate);
    }
    out->momentum_rate = rate;
    out->has_preferred.fill(false);
  }

 private:
  double mass_;
  Eigen::Vector3d kp_, kd_, kk_;
  CopBound bound_;
  Eigen::Vector3d gravity_;
};

/// The gains of an LQR at one time, as the law needs them (no allocation).
/// δũ_i = diag(w_inv_i) G*_iᵀ y with y = Y δx: the per-unit-mass wrench correction of contact i
/// (sole frame); G*_i = [R_i 0; [p_i − r*]× R_i  R_i] the map of its wrench to the total wrench
/// about the planned CoM r*; Y = [0 I₆] P̃ S_x (6 × 9) with P̃ the Riccati solution in the scaled
/// state z = S_x x = (r, l/m, κ/m).
struct LawGains {
  struct Contact {
    bool active = false;  ///< the gains have this slot (else it gets no feedback term)
    Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();      ///< pose the gains were computed at [m]
    Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();  ///< its orientation
    Vector6 w_inv = Vector6::Zero();  ///< load_i / diag(R̃_i) (torque entries zero for points)
  };
  Eigen::Matrix<double, 6, 9> Y = Eigen::Matrix<double, 6, 9>::Zero();
  std::array<Contact, kMaxContacts> contacts{};
};

/// Eq. 3 evaluated (a pure function): per active measured slot i the preferred wrench
/// u_i = u*_i − m δũ_i (δũ_i = 0 for slots the gains lack), and
/// ḣ_des = [m g; 0] + Σ_i G(r_meas, p_meas,i) u_i, G the map of a sole-frame wrench at the
/// *measured* contact pose to the momentum rate about the *measured* CoM x.r. A non-finite state
/// gets no feedback term (and moments about r* if x.r is not finite): the output stays finite.
/// With `bound` enabled the whole feedback term is scaled, u_i = u*_i − α m δũ_i for every slot
/// with α = copFeedbackScale() about x.r, the polygon shrunk by captureMargin() (as MomentumPd),
/// and ḣ_des re-summed from these u_i: rate and preferred wrenches stay one wrench set.
/// In bound (α = 1) the output is bit for bit the unbounded one.
/// @return α (1 without a bound)
double evaluateLaw(double mass, const Eigen::Vector3d& gravity_W, const MomentumState& x,
                   const MomentumReference& ref, std::span<const ContactMeasurement> contacts,
                   const LawGains& gains, FeedbackOutput* out, const CopBound& bound = {});

}  // namespace mocca::feedback
