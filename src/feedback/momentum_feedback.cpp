#include "mocca/feedback/momentum_feedback.hpp"

#include <algorithm>

namespace mocca::feedback {

void evaluateLaw(double mass, const Eigen::Vector3d& gravity_W, const MomentumState& x,
                 const MomentumReference& ref, std::span<const ContactMeasurement> contacts,
                 const LawGains& gains, FeedbackOutput* out) {
  Vector9 dx;
  dx << x.r - ref.state.r, x.l - ref.state.l, x.kappa - ref.state.kappa;
  // A non-finite error (a bad measurement) gets no feedback: the output stays finite.
  const Vector6 y = dx.allFinite() ? Vector6(gains.Y * dx) : Vector6::Zero();  // [0 I] P̃ S_x δx
  out->momentum_rate.head<3>() = mass * gravity_W;
  out->momentum_rate.tail<3>().setZero();
  for (int i = 0; i < kMaxContacts; ++i) {
    out->preferred[i].setZero();
    out->has_preferred[i] = false;
  }
  const Eigen::Vector3d r_meas = x.r.allFinite() ? x.r : ref.state.r;
  const int n = std::min(static_cast<int>(contacts.size()), kMaxContacts);
  for (int i = 0; i < n; ++i) {
    const ContactMeasurement& c = contacts[i];
    if (!c.active) continue;
    Vector6 u = ref.wrench_C[i];
    const LawGains::Contact& g = gains.contacts[i];
    if (g.active) {
      // δũ_i = diag(w_inv) G*_iᵀ y, G*_iᵀ y = [Rᵀ (y_F − d × y_T); Rᵀ y_T], d = p_i − r*.
      const Eigen::Vector3d d = g.p_WC - ref.state.r;
      Vector6 gty;
      gty.head<3>() = g.R_WC.transpose() * (y.head<3>() - d.cross(y.tail<3>()));
      gty.tail<3>() = g.R_WC.transpose() * y.tail<3>();
      u -= mass * g.w_inv.cwiseProduct(gty);
    }
    if (c.surface.type == contact::ContactType::kPoint) u.tail<3>().setZero();
    out->preferred[i] = u;
    out->has_preferred[i] = true;
    const Eigen::Vector3d f_W = c.surface.R_WC * u.head<3>();
    const Eigen::Vector3d tau_W = c.surface.R_WC * u.tail<3>();
    out->momentum_rate.head<3>() += f_W;
    out->momentum_rate.tail<3>() += tau_W + (c.surface.p_WC - r_meas).cross(f_W);
  }
}

}  // namespace mocca::feedback
