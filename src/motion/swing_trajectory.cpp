#include "mocca/motion/swing_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mocca/common/error.hpp"
#include "mocca/motion/ramp.hpp"

namespace mocca::motion {
namespace {

// The parts of the clearance window before the orientation ramp starts and after it ends.
constexpr double kOrientationStart = 0.1;
constexpr double kOrientationEnd = 0.8;
// The window opens (closes) when the sole is this much more than `clearance` above the lift-off
// (landing) surface.
constexpr double kWindowExtra = 0.005;
// Steepest surface accepted: its normal's z component at least cos(70°).
constexpr double kMinNormalZ = 0.342;

// The time in [a, b] where the monotone f crosses `level` (bisection).
template <class F>
double crossing(F f, double a, double b, double level) {
  const bool rising = f(b) > f(a);
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (a + b);
    if ((f(m) < level) == rising) {
      a = m;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

void check(bool ok, const char* field, double value, const char* what) {
  if (!ok) {
    throw InputError("", std::string("swing.") + field, std::to_string(value) + ": " + what);
  }
}

}  // namespace

ObstacleBox boxFromTop(const Eigen::Vector3d& p_top, const Eigen::Vector3d& half_extents,
                       const Eigen::Matrix3d& R_WB) {
  ObstacleBox b;
  b.half_extents = half_extents;
  b.X_WB.linear() = R_WB;
  b.X_WB.translation() = p_top - R_WB * Eigen::Vector3d(0, 0, half_extents.z());
  return b;
}

ObstacleBox groundBox(double height) {
  return boxFromTop(Eigen::Vector3d(0, 0, height), Eigen::Vector3d(100, 100, 1));
}

double signedDistance(const ObstacleBox& box, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d q = box.X_WB.linear().transpose() * (p_W - box.X_WB.translation());
  const Eigen::Vector3d d = q.cwiseAbs() - box.half_extents;
  const double outside = d.cwiseMax(0.0).norm();
  return outside > 0.0 ? outside : d.maxCoeff();
}

SwingTrajectory::SwingTrajectory(const SwingParams& p, std::vector<ObstacleBox> obstacles)
    : params_(p), obstacles_(std::move(obstacles)), sunk_(obstacles_.size(), 0.0) {
  check(p.sole_half_extents.minCoeff() > 0.0, "sole_half_extents", p.sole_half_extents.minCoeff(),
        "must be positive");
  check(p.clearance >= 0.0, "clearance", p.clearance, "must be >= 0");
  check(p.min_lift > p.clearance + kWindowExtra, "min_lift", p.min_lift,
        "must exceed clearance + 0.005 m");
  check(p.descent_speed > 0.0, "descent_speed", p.descent_speed, "must be positive");
  check(p.descent_length >= 0.0 && p.descent_length < p.clearance + kWindowExtra, "descent_length",
        p.descent_length, "must be in [0, clearance + 0.005 m)");
  check(p.brake_length > 0.0 && p.brake_length <= p.max_overshoot, "brake_length", p.brake_length,
        "must be in (0, max_overshoot]");
  check(p.orientation_lead >= 0.0, "orientation_lead", p.orientation_lead, "must be >= 0");
  check(p.min_duration > p.descent_length / p.descent_speed + 0.1, "min_duration", p.min_duration,
        "must exceed descent_length/descent_speed + 0.1 s");
  check(p.lift_fraction > 0.0 && p.lift_fraction <= 0.5, "lift_fraction", p.lift_fraction,
        "must be in (0, 0.5]");
  check(p.descent_fraction > 0.0 && p.descent_fraction <= 0.5, "descent_fraction",
        p.descent_fraction, "must be in (0, 0.5]");
  check(p.check_dt > 0.0, "check_dt", p.check_dt, "must be positive");
  check(p.max_apex > p.min_lift, "max_apex", p.max_apex, "must exceed min_lift");
  check(p.max_iterations >= 1, "max_iterations", p.max_iterations, "must be >= 1");
}

void SwingTrajectory::setObstacles(std::vector<ObstacleBox> obstacles) {
  obstacles_ = std::move(obstacles);
  sunk_.assign(obstacles_.size(), 0.0);
}

// A box whose top face the lift-off sole centre lies below (within its footprint), or whose top
// a corner of the lift-off sole lies below (a surface tilted against the plan: the sole turned
// onto it while landing), by more than kSunkTolerance is lower than the obstacle says there: the
// foot stood on it. For this swing it is taken as lowered along its own z axis until its top
// passes through the deepest of the sole's centre and corners.
void SwingTrajectory::measureLiftOffSurface(const Eigen::Vector3d& p0, const Eigen::Matrix3d& R0) {
  constexpr double kSunkTolerance = 0.005;  // the soft contact's sinking is ≈ 1 mm [m]
  const double hx = params_.sole_half_extents.x(), hy = params_.sole_half_extents.y();
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const ObstacleBox& b = obstacles_[i];
    const Eigen::Matrix3d R_BW = b.X_WB.linear().transpose();
    const Eigen::Vector3d q = R_BW * (p0 - b.X_WB.translation());
    const Eigen::Vector3d& h = b.half_extents;
    const bool inside =
        std::abs(q.x()) <= h.x() && std::abs(q.y()) <= h.y() && std::abs(q.z()) <= h.z();
    double depth = h.z() - q.z();
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d corner =
          R_BW * R0 * Eigen::Vector3d((c & 1) ? hx : -hx, (c & 2) ? hy : -hy, 0.0);
      depth = std::max(depth, h.z() - (q.z() + corner.z()));
    }
    sunk_[i] = inside && depth > kSunkTolerance ? depth : 0.0;
  }
}

void SwingTrajectory::lift(double t, double& u, double& du, double& ddu) const {
  const Scalar3 r = smoothRamp(t, t0_, t_u_);
  u = H0_ * r.x;
  du = H0_ * r.dx;
  ddu = H0_ * r.ddx;
}

void SwingTrajectory::descend(double t, double& w, double& dw, double& ddw) const {
  const double vd = params_.descent_speed;
  if (t <= t_w_) {
    w = H1_;
    dw = ddw = 0.0;
  } else if (t < t_D_) {
    const double* c = descent_.c;
    const double x = t - t_w_;
    w = c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * (c[4] + x * c[5]))));
    dw = c[1] + x * (2 * c[2] + x * (3 * c[3] + x * (4 * c[4] + x * 5 * c[5])));
    ddw = 2 * c[2] + x * (6 * c[3] + x * (12 * c[4] + x * 20 * c[5]));
  } else if (t < t_b_) {
    w = params_.descent_length - vd * (t - t_D_);
    dw = -vd;
    ddw = 0.0;
  } else if (t < t_hold_) {
    // Velocity −v_d (1 − S), S the quintic smoothstep over [t_b, t_hold]: ∫S = T (2.5x⁴ − 3x⁵ +
    // x⁶).
    const double T = t_hold_ - t_b_;
    const double x = (t - t_b_) / T;
    const Scalar3 r = smoothRamp(t, t_b_, t_hold_);
    const double intS = T * x * x * x * x * (2.5 + x * (-3.0 + x));
    w = -(params_.max_overshoot - params_.brake_length) - vd * ((t - t_b_) - intS);
    dw = -vd * (1.0 - r.x);
    ddw = vd * r.dx;
  } else {
    w = -params_.max_overshoot;
    dw = ddw = 0.0;
  }
}

void SwingTrajectory::evaluate(double t, SwingSample& out) const {
  if (!std::isfinite(t)) t = t0_;  // never a NaN reference
  if (status_ == Status::kInvalid) {
    out.p_W = p0_;
    out.R_W = R0_;
    out.V_W.setZero();
    out.A_W.setZero();
    return;
  }
  double u, du, ddu, w, dw, ddw;
  lift(t, u, du, ddu);
  descend(t, w, dw, ddw);
  const Scalar3 sg = smoothRamp(t, t_c0_, t_c1_);
  const Eigen::Vector3d q0 = p0_ + n0_ * u;
  const Eigen::Vector3d q1 = p1_ + n1_ * w;
  const Eigen::Vector3d dq0 = n0_ * du, dq1 = n1_ * dw;
  const Eigen::Vector3d gap = q1 - q0;
  out.p_W = q0 + sg.x * gap;
  out.V_W.head<3>() = (1.0 - sg.x) * dq0 + sg.x * dq1 + sg.dx * gap;
  out.A_W.head<3>() =
      (1.0 - sg.x) * n0_ * ddu + sg.x * n1_ * ddw + 2.0 * sg.dx * (dq1 - dq0) + sg.ddx * gap;
  for (int i = 0; i < n_shifts_; ++i) {
    const Shift& sh = shifts_[i];
    const Scalar3 b = smoothRamp(t, sh.t0, sh.t1);
    out.p_W += b.x * sh.d;
    out.V_W.head<3>() += b.dx * sh.d;
    out.A_W.head<3>() += b.ddx * sh.d;
  }
  const Scalar3 s = smoothRamp(t, t_s0_, t_s1_);
  out.R_W = R0_ * expSO3(s.x * phi_);
  const Eigen::Vector3d axis_W = R0_ * phi_;
  out.V_W.tail<3>() = axis_W * s.dx;
  out.A_W.tail<3>() = axis_W * s.ddx;
}

double SwingTrajectory::depthBelowSurface(double t) const {
  if (status_ == Status::kInvalid) return 0.0;
  double w, dw, ddw;
  descend(t, w, dw, ddw);
  return t >= t_c1_ ? std::max(0.0, -w) : 0.0;
}

double SwingTrajectory::depthBelowSurface(const Eigen::Vector3d& p_W) const {
  return std::max(0.0, -n1_.dot(p_W - landingPosition()));
}

Eigen::Vector3d SwingTrajectory::landingPosition() const {
  Eigen::Vector3d p = p1_;
  for (int i = 0; i < n_shifts_; ++i) p += shifts_[i].d;
  return p;
}

bool SwingTrajectory::retarget(double t, const Eigen::Vector3d& p1) {
  if (status_ == Status::kInvalid || !std::isfinite(t) || !p1.allFinite()) return false;
  if (n_shifts_ >= kMaxRetargets || t_D_ - t < kMinRetargetTime) return false;
  shifts_[n_shifts_] = {t, t_D_, p1 - landingPosition()};
  ++n_shifts_;
  double deficit = 0.0;
  const double least = windowClearance(&deficit);
  const bool cleared = status_ != Status::kClearanceNotMet;
  if (cleared ? deficit > 0.0 : least < min_clearance_) {
    --n_shifts_;
    return false;
  }
  min_clearance_ = least;
  return true;
}

void SwingTrajectory::build() {
  const SwingParams& P = params_;
  H0_ = (z_top_ - p0_.z()) / n0_.z();
  H1_ = (z_top_ - p1_.z()) / n1_.z();
  const double level = P.clearance + kWindowExtra;
  const double t_free = t_D_ - t0_;
  t_u_ = t0_ + P.lift_fraction * t_free;
  t_w_ = t_D_ - P.descent_fraction * t_free;
  // Descent quintic on [t_w, t_D]: (H1, 0, 0) → (d_c, −v_d, 0).
  const double T = t_D_ - t_w_;
  const double x0 = H1_, x1 = P.descent_length, v1 = -P.descent_speed;
  descent_.T = T;
  descent_.c[0] = x0;
  descent_.c[1] = 0.0;
  descent_.c[2] = 0.0;
  descent_.c[3] = (20 * (x1 - x0) - 8 * v1 * T) / (2 * T * T * T);
  descent_.c[4] = (30 * (x0 - x1) + 14 * v1 * T) / (2 * T * T * T * T);
  descent_.c[5] = (12 * (x1 - x0) - 6 * v1 * T) / (2 * T * T * T * T * T);
  auto u_of = [this](double t) {
    double u, du, ddu;
    lift(t, u, du, ddu);
    return u;
  };
  auto w_of = [this](double t) {
    double w, dw, ddw;
    descend(t, w, dw, ddw);
    return w;
  };
  t_c0_ = crossing(u_of, t0_, t_u_, level);
  t_c1_ = crossing(w_of, t_w_, t_D_, level);
  const double window = t_c1_ - t_c0_;
  t_s0_ = t_c0_ + kOrientationStart * window;
  t_s1_ = std::min(t_c0_ + kOrientationEnd * window, t1_ - P.orientation_lead);
}

double SwingTrajectory::windowClearance(double* worst_deficit) const {
  const SwingParams& P = params_;
  const double hx = P.sole_half_extents.x(), hy = P.sole_half_extents.y();
  const double radius = std::hypot(hx, hy);
  double least = std::numeric_limits<double>::infinity();
  double deficit = 0.0;
  SwingSample s;
  const int n = static_cast<int>(std::ceil((t_c1_ - t_c0_) / P.check_dt));
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(t_c0_ + k * P.check_dt, t_c1_);
    evaluate(t, s);
    // Between samples a corner moves at most about (|v| + |ω| r)·dt/2 from the nearer sample.
    const double slack =
        0.5 * P.check_dt * (s.V_W.head<3>().norm() + s.V_W.tail<3>().norm() * radius);
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d corner =
          s.p_W + s.R_W * Eigen::Vector3d((c & 1) ? hx : -hx, (c & 2) ? hy : -hy, 0.0);
      for (std::size_t i = 0; i < obstacles_.size(); ++i) {
        const ObstacleBox& b = obstacles_[i];
        // A lowered box (measureLiftOffSurface): the corner seen that much higher above it.
        const double d = sunk_[i] > 0.0
                             ? signedDistance(b, corner + sunk_[i] * b.X_WB.linear().col(2))
                             : signedDistance(b, corner);
        least = std::min(least, d);
        deficit = std::max(deficit, P.clearance + slack - d);
      }
    }
  }
  *worst_deficit = deficit;
  return least;
}

SwingTrajectory::Status SwingTrajectory::plan(double t0, const Eigen::Vector3d& p0,
                                              const Eigen::Matrix3d& R0, double t1,
                                              const Eigen::Vector3d& p1,
                                              const Eigen::Matrix3d& R1) {
  const SwingParams& P = params_;
  p0_ = p0;
  R0_ = R0;
  t0_ = t0;
  n_shifts_ = 0;
  t_hold_ = std::numeric_limits<double>::infinity();
  status_ = Status::kInvalid;
  const bool finite = std::isfinite(t0) && std::isfinite(t1) && p0.allFinite() && R0.allFinite() &&
                      p1.allFinite() && R1.allFinite();
  if (!finite || !(t1 > t0)) return status_;
  n0_ = R0.col(2).normalized();
  n1_ = R1.col(2).normalized();
  measureLiftOffSurface(p0, R0);
  if (n0_.z() < kMinNormalZ || n1_.z() < kMinNormalZ) return status_;
  p1_ = p1;
  phi_ = logSO3(R0.transpose() * R1);
  Status status = Status::kOk;
  if (t1 - t0 < P.min_duration) {
    t1 = t0 + P.min_duration;
    status = Status::kRetimed;
  }
  t1_ = t1;
  t_D_ = t1 - P.descent_length / P.descent_speed;
  t_b_ = t1 + (P.max_overshoot - P.brake_length) / P.descent_speed;
  t_hold_ = t_b_ + 2.0 * P.brake_length / P.descent_speed;
  status_ = status;

  // Apex: at least min_lift above both surfaces (along their normals) and above both soles'
  // lowest corners after the largest tilt; then raised by the worst clearance deficit until the
  // window is clear.
  const double floor0 = p0.z() + n0_.z() * P.min_lift;
  const double floor1 = p1.z() + n1_.z() * P.min_lift;
  const double z_max = std::max(p0.z(), p1.z()) + P.max_apex;
  z_top_ = std::max(floor0, floor1);
  for (int it = 0; it < P.max_iterations; ++it) {
    build();
    double deficit = 0.0;
    min_clearance_ = windowClearance(&deficit);
    if (deficit <= 0.0) return status_;
    if (z_top_ >= z_max) break;
    z_top_ = std::min(z_max, z_top_ + std::max(1.2 * deficit, 0.005));
  }
  status_ = Status::kClearanceNotMet;
  return status_;
}

}  // namespace mocca::motion
