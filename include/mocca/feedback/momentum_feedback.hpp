#pragma once
// Momentum feedback laws: map the centroidal state error to a desired momentum rate ḣ_G (and,
// optionally, preferred contact wrenches). The PD law is the paper's baseline; the time-varying
// LQR of the next issue implements the same interface.

#include <Eigen/Core>

namespace mocca::feedback {

using Vector6 = Eigen::Matrix<double, 6, 1>;

/// Centroidal state: CoM r [m], linear momentum l [N·s], angular momentum about the CoM κ [N·m·s].
struct CentroidalState {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  Eigen::Vector3d l = Eigen::Vector3d::Zero();
  Eigen::Vector3d kappa = Eigen::Vector3d::Zero();
};

/// A reference: the state and the feed-forward momentum rate [N, N·m].
struct CentroidalReference {
  CentroidalState state;
  Vector6 rate = Vector6::Zero();
};

class MomentumFeedback {
 public:
  virtual ~MomentumFeedback() = default;
  /// Desired ḣ_G = [l̇; κ̇] at time t [s] for the measured state.
  virtual Vector6 desiredRate(double t, const CentroidalState& x,
                              const CentroidalReference& ref) const = 0;
};

/// Diagonal PD: l̇ = l̇_ref + m Kp (r_ref − r) + Kd (l_ref − l)/1, κ̇ = κ̇_ref + Kκ (κ_ref − κ).
/// Kp [1/s²] and Kd [1/s] per axis act on the CoM (so the gains are mass-independent).
class MomentumPd : public MomentumFeedback {
 public:
  MomentumPd(double mass, const Eigen::Vector3d& kp_com, const Eigen::Vector3d& kd_com,
             const Eigen::Vector3d& kd_kappa)
      : mass_(mass), kp_(kp_com), kd_(kd_com), kk_(kd_kappa) {}
  Vector6 desiredRate(double t, const CentroidalState& x,
                      const CentroidalReference& ref) const override {
    (void)t;
    Vector6 out = ref.rate;
    out.head<3>() +=
        mass_ * kp_.cwiseProduct(ref.state.r - x.r) + kd_.cwiseProduct(ref.state.l - x.l);
    out.tail<3>() += kk_.cwiseProduct(ref.state.kappa - x.kappa);
    return out;
  }

 private:
  double mass_;
  Eigen::Vector3d kp_, kd_, kk_;
};

}  // namespace mocca::feedback
