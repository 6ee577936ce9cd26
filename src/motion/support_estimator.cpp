#include "mocca/motion/support_estimator.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace mocca::motion {

namespace {
constexpr double kPi = 3.14159265358979323846;

// exp([w]×) for a rotation vector w [rad].
Eigen::Matrix3d rotationOf(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}
}  // namespace

SupportEstimator::SupportEstimator(ContactSlots slots, double dt, SupportEstimatorParams params)
    : slots_(std::move(slots)), dt_(dt), params_(params) {
  if (!(dt > 0.0)) throw std::invalid_argument("SupportEstimator: dt must be positive");
  if (!(params.accel_cutoff_hz > 0.0)) {
    throw std::invalid_argument("SupportEstimator: accel_cutoff_hz must be positive");
  }
  // A first-order low-pass of time constant τ = 1/(2π f_c), discretised exactly for a held input.
  alpha_ = 1.0 - std::exp(-2.0 * kPi * params.accel_cutoff_hz * dt);
  slot_.resize(slots_.size());
}

bool SupportEstimator::inContact(const robot::SensorSnapshot& sensors, const References& refs,
                                 int s) const {
  if (s < static_cast<int>(refs.contacts.size()) && !refs.contacts[s].active) return false;
  const int foot = slots_.foot[s];
  if (foot < 0 || foot >= static_cast<int>(sensors.feet.size())) return false;
  const auto& fs = sensors.feet[foot];
  return fs.contacts > 0 && fs.wrench_S[2] >= params_.min_normal_force_n;
}

void SupportEstimator::update(const robot::SensorSnapshot& sensors, const robot::RobotData& data,
                              const References& refs, std::span<SupportMotion> support) {
  const int n = slots_.size();
  if (!started_) {
    for (int s = 0; s < n; ++s) {
      Slot& sl = slot_[s];
      sl.p0 = data.position(slots_.frame[s]);
      sl.p = sl.p0;
      sl.R.setIdentity();
    }
    started_ = true;
  }
  for (int s = 0; s < n; ++s) {
    Slot& sl = slot_[s];
    if (!inContact(sensors, refs, s)) {
      // No witness: hold the pose, no motion known; the filter restarts on the next contact.
      sl.had_twist = false;
      sl.lp1.setZero();
      sl.lp2.setZero();
      sl.out.V.setZero();
      sl.out.A.setZero();
    } else {
      const Vector6& V = data.twist(slots_.frame[s]);  // [v_S; ω] at the sole's origin p_S
      const Eigen::Vector3d& p_S = data.position(slots_.frame[s]);
      const Eigen::Vector3d w = V.tail<3>();
      if (sl.had_twist) {
        // The state at this tick was reached with this tick's velocity (MuJoCo's semi-implicit
        // Euler: q_k = q_{k−1} + h v_k): integrate with it.
        sl.R = rotationOf(w * dt_) * sl.R;
        sl.p += dt_ * (V.head<3>() + w.cross(sl.p - p_S));
        const Vector6 a = (V - sl.V_prev) / dt_;
        sl.lp1 += alpha_ * (a - sl.lp1);
        sl.lp2 += alpha_ * (sl.lp1 - sl.lp2);
      }
      sl.V_prev = V;
      sl.had_twist = true;
      // The surface point under the sole: the sole's twist (no slip).
      sl.out.V = V;
      sl.out.A = sl.lp2;
    }
    sl.out.X.linear() = sl.R;
    sl.out.X.translation() = sl.p - sl.R * sl.p0;
    if (s < static_cast<int>(support.size())) support[s] = sl.out;
  }
}

}  // namespace mocca::motion
