#include "mocca/centroidal/reference.hpp"

#include <algorithm>
#include <cmath>

namespace mocca::centroidal {

namespace {
// Contacts count as active on their closed interval, widened by rounding: a sample on a contact
// boundary is then active whether the plan was cut and re-timed (cutPlan) or not.
constexpr double kTimeEps = 1e-9;  // [s]

std::vector<Eigen::Vector3d> movingAverage(const std::vector<Eigen::Vector3d>& x, int half) {
  if (half <= 0) return x;
  const int n = static_cast<int>(x.size());
  std::vector<Eigen::Vector3d> y(n, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    for (int j = -half; j <= half; ++j) acc += x[std::clamp(i + j, 0, n - 1)];
    y[i] = acc / (2 * half + 1);
  }
  return y;
}
}  // namespace

CentroidalReference::CentroidalReference(const contact::ContactPlan& plan, double mass,
                                         double nominal_com_height, double smoothing_s)
    : mass_(mass) {
  const int n = std::max(2, static_cast<int>(std::ceil(plan.duration / dt_ - 1e-9)) + 1);
  dt_ = plan.duration / (n - 1);
  std::vector<Eigen::Vector3d> raw(n, Eigen::Vector3d::Zero());
  std::vector<bool> supported(n, false);
  for (int i = 0; i < n; ++i) {
    const double t = i * dt_;
    Eigen::Vector3d surf = Eigen::Vector3d::Zero(), pts = Eigen::Vector3d::Zero();
    int ns = 0, np = 0;
    for (const auto& e : plan.effectors) {
      for (const auto& c : e.contacts) {
        if (t < c.t_start - kTimeEps || t > c.t_end + kTimeEps) continue;
        if (c.surface.type == contact::ContactType::kSurface) {
          surf += c.surface.p_WC;
          ++ns;
        } else {
          pts += c.surface.p_WC;
          ++np;
        }
      }
    }
    if (ns > 0 || np > 0) {
      raw[i] = ns > 0 ? Eigen::Vector3d(surf / ns) : Eigen::Vector3d(pts / np);
      raw[i].z() += nominal_com_height;
      supported[i] = true;
    }
  }
  // Phases without support: linear interpolation between the neighbouring supported samples.
  int last = -1;
  for (int i = 0; i < n; ++i) {
    if (!supported[i]) continue;
    if (last < 0) {
      for (int j = 0; j < i; ++j) raw[j] = raw[i];
    } else {
      for (int j = last + 1; j < i; ++j) {
        const double a = static_cast<double>(j - last) / (i - last);
        raw[j] = (1.0 - a) * raw[last] + a * raw[i];
      }
    }
    last = i;
  }
  if (last < 0) {
    for (auto& x : raw) x = Eigen::Vector3d(0.0, 0.0, nominal_com_height);
  } else {
    for (int j = last + 1; j < n; ++j) raw[j] = raw[last];
  }
  // A given initial CoM: the reference starts there and reaches the support-based one linearly
  // at the first contact event (a contact starting or ending after t = 0), so that a robot whose
  // posture's CoM is not at the nominal height moves there over the first phase, not at once.
  if (plan.initial_com) {
    double t_first = plan.duration;
    for (const auto& e : plan.effectors) {
      for (const auto& c : e.contacts) {
        if (c.t_start > kTimeEps) t_first = std::min(t_first, c.t_start);
        if (c.t_end > kTimeEps) t_first = std::min(t_first, c.t_end);
      }
    }
    for (int i = 0; i < n && i * dt_ < t_first; ++i) {
      const double a = i * dt_ / t_first;
      raw[i] = (1.0 - a) * *plan.initial_com + a * raw[i];
    }
  }
  const int half = static_cast<int>(std::round(0.5 * smoothing_s / dt_));
  r_ = movingAverage(movingAverage(raw, half), half);
  v_.assign(n, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - 1), b = std::min(n - 1, i + 1);
    v_[i] = (r_[b] - r_[a]) / ((b - a) * dt_);
  }
}

CentroidalReference CentroidalReference::shifted(double t_offset) const {
  CentroidalReference out = *this;
  out.t0_ += t_offset;
  return out;
}

Eigen::Vector3d CentroidalReference::sample(const std::vector<Eigen::Vector3d>& s, double t) const {
  const double u = std::clamp((t + t0_) / dt_, 0.0, static_cast<double>(s.size() - 1));
  const int i = std::min(static_cast<int>(u), static_cast<int>(s.size()) - 2);
  const double a = u - i;
  return (1.0 - a) * s[i] + a * s[i + 1];
}

Eigen::Vector3d CentroidalReference::com(double t) const { return sample(r_, t); }
Eigen::Vector3d CentroidalReference::comVelocity(double t) const { return sample(v_, t); }
Eigen::Vector3d CentroidalReference::linearMomentum(double t) const {
  return mass_ * comVelocity(t);
}

}  // namespace mocca::centroidal
