#include "mocca/feedback/momentum_feedback.hpp"

#include <algorithm>

namespace mocca::feedback {

namespace {

// ḣ = [m g; 0] + Σ_i G(r, p_i) u_i over the active slots' out->preferred.
void sumRate(double mass, const Eigen::Vector3d& gravity_W, const Eigen::Vector3d& r_meas,
             std::span<const ContactMeasurement> contacts, const FeedbackOutput& w, Vector6* rate) {
  rate->head<3>() = mass * gravity_W;
  rate->tail<3>().setZero();
  const int n = std::min(static_cast<int>(contacts.size()), kMaxContacts);
  for (int i = 0; i < n; ++i) {
    const ContactMeasurement& c = contacts[i];
    if (!c.active) continue;
    const Eigen::Vector3d f_W = c.surface.R_WC * w.preferred[i].head<3>();
    const Eigen::Vector3d tau_W = c.surface.R_WC * w.preferred[i].tail<3>();
    rate->head<3>() += f_W;
    rate->tail<3>() += tau_W + (c.surface.p_WC - r_meas).cross(f_W);
  }
}

}  // namespace

double evaluateLaw(double mass, const Eigen::Vector3d& gravity_W, const MomentumState& x,
                   const MomentumReference& ref, std::span<const ContactMeasurement> contacts,
                   const LawGains& gains, FeedbackOutput* out, const CopBound& bound) {
  Vector9 dx;
  dx << x.r - ref.state.r, x.l - ref.state.l, x.kappa - ref.state.kappa;
  // A non-finite error (a bad measurement) gets no feedback: the output stays finite.
  const Vector6 y = dx.allFinite() ? Vector6(gains.Y * dx) : Vector6::Zero();  // [0 I] P̃ S_x δx
  for (int i = 0; i < kMaxContacts; ++i) {
    out->preferred[i].setZero();
    out->has_preferred[i] = false;
  }
  FeedbackOutput ff;  // the plan's part (α = 0), only for the bound
  const Eigen::Vector3d r_meas = x.r.allFinite() ? x.r : ref.state.r;
  const int n = std::min(static_cast<int>(contacts.size()), kMaxContacts);
  for (int i = 0; i < n; ++i) {
    const ContactMeasurement& c = contacts[i];
    if (!c.active) continue;
    Vector6 u = ref.wrench_C[i];
    ff.preferred[i] = u;
    const LawGains::Contact& g = gains.contacts[i];
    if (g.active) {
      // δũ_i = diag(w_inv) G*_iᵀ y, G*_iᵀ y = [Rᵀ (y_F − d × y_T); Rᵀ y_T], d = p_i − r*.
      const Eigen::Vector3d d = g.p_WC - ref.state.r;
      Vector6 gty;
      gty.head<3>() = g.R_WC.transpose() * (y.head<3>() - d.cross(y.tail<3>()));
      gty.tail<3>() = g.R_WC.transpose() * y.tail<3>();
      u -= mass * g.w_inv.cwiseProduct(gty);
    }
    if (c.surface.type == contact::ContactType::kPoint) {
      u.tail<3>().setZero();
      ff.preferred[i].tail<3>().setZero();
    }
    out->preferred[i] = u;
    out->has_preferred[i] = true;
  }
  sumRate(mass, gravity_W, r_meas, contacts, *out, &out->momentum_rate);
  if (!bound.enabled) return 1.0;
  Vector6 rate_ff;
  sumRate(mass, gravity_W, r_meas, contacts, ff, &rate_ff);
  // The shrink yields to the capture point as in MomentumPd (captureMargin()).
  const Eigen::Vector3d l_meas = x.l.allFinite() ? x.l : ref.state.l;
  const double margin = captureMargin(mass, gravity_W, r_meas, l_meas, contacts, bound);
  const double alpha = copFeedbackScale(
      mass, gravity_W, r_meas, contacts, margin, rate_ff.head<3>(), out->momentum_rate.head<3>(),
      bound.torque_limits ? std::span<const SoleTorqueLimit>(bound.soles)
                          : std::span<const SoleTorqueLimit>());
  if (alpha == 1.0) return 1.0;
  for (int i = 0; i < n; ++i) {
    if (!out->has_preferred[i]) continue;
    out->preferred[i] = ff.preferred[i] + alpha * (out->preferred[i] - ff.preferred[i]);
  }
  sumRate(mass, gravity_W, r_meas, contacts, *out, &out->momentum_rate);
  return alpha;
}

}  // namespace mocca::feedback
