#include "mocca/centroidal/momentum_trajectory.hpp"

#include <algorithm>
#include <string>

#include "mocca/common/check.hpp"

#include "mocca/contact/wrench_cone.hpp"
#include "segment.hpp"

namespace mocca::centroidal {

namespace {
detail::KnotTerms terms(const Eigen::Matrix<double, 9, 1>& v) {
  return {v.segment<3>(0), v.segment<3>(3), v.segment<3>(6)};
}
detail::UnitState unitState(const Eigen::Matrix<double, 9, 1>& v) {
  return {v.segment<3>(0), v.segment<3>(3), v.segment<3>(6)};
}
}  // namespace

bool carriesLoadAt(const ContactPhase& ph, const std::vector<double>& knots, int k) {
  constexpr double kTimeEps = 1e-7;  // [s]
  const double t = knots[k];
  const int N = static_cast<int>(knots.size()) - 1;
  const bool inside = t > ph.t_start + kTimeEps && t < ph.t_end - kTimeEps;
  const bool at_start = k == 0 && ph.t_start <= kTimeEps;
  const bool at_end = k == N && ph.t_end >= knots.back() - kTimeEps;
  return inside || at_start || at_end;
}

bool MomentumTrajectory::knotCarriesLoad(int k) const {
  for (const ContactPhase& ph : phases_) {
    if (carriesLoadAt(ph, knots_, k)) return true;
  }
  return false;
}

MomentumTrajectory::MomentumTrajectory(double mass, const Eigen::Vector3d& gravity_W,
                                       std::vector<double> knots_s,
                                       std::vector<ContactPhase> phases,
                                       std::vector<Eigen::MatrixXd> wrenches_C,
                                       const MomentumState& x0)
    : mass_(mass),
      gravity_(gravity_W),
      knots_(std::move(knots_s)),
      phases_(std::move(phases)),
      wrenches_(std::move(wrenches_C)) {
  constexpr const char* kWhere = "MomentumTrajectory";
  if (!(mass_ > 0.0))
    throwInvalidArgument(kWhere, "mass must be > 0, got " + std::to_string(mass_));
  if (knots_.size() < 2) {
    throwInvalidArgument(kWhere, "needs at least 2 knots, got " + std::to_string(knots_.size()));
  }
  checkSize(kWhere, "wrenches_C (one per phase)", static_cast<long>(wrenches_.size()),
            static_cast<long>(phases_.size()));
  const int n = static_cast<int>(knots_.size());
  knot_terms_.assign(n, Eigen::Matrix<double, 9, 1>::Zero());
  for (std::size_t j = 0; j < phases_.size(); ++j) {
    checkSize(kWhere, "a phase's wrench matrix rows", wrenches_[j].rows(), 6);
    checkSize(kWhere, "a phase's wrench matrix columns (one per knot)", wrenches_[j].cols(), n);
    const auto& s = phases_[j].surface;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d f = s.R_WC * wrenches_[j].col(k).head<3>() / mass_;
      const Eigen::Vector3d tau = s.R_WC * wrenches_[j].col(k).tail<3>() / mass_;
      knot_terms_[k].segment<3>(0) += f;
      knot_terms_[k].segment<3>(3) += tau;
      knot_terms_[k].segment<3>(6) += s.p_WC.cross(f);
    }
  }
  knot_states_.resize(n);
  knot_states_[0] << x0.r, x0.l / mass_, x0.kappa / mass_;
  for (int k = 0; k + 1 < n; ++k) {
    const double h = knots_[k + 1] - knots_[k];
    const detail::UnitState x =
        detail::integrateSegment(unitState(knot_states_[k]), terms(knot_terms_[k]),
                                 terms(knot_terms_[k + 1]), gravity_, h, h);
    knot_states_[k + 1] << x.r, x.v, x.k;
  }
}

int MomentumTrajectory::segment(double t) const {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  const int k = static_cast<int>(it - knots_.begin()) - 1;
  return std::clamp(k, 0, static_cast<int>(knots_.size()) - 2);
}

MomentumState MomentumTrajectory::state(double t) const {
  t = std::clamp(t, 0.0, duration());
  const int k = segment(t);
  const double h = knots_[k + 1] - knots_[k];
  const detail::UnitState x =
      detail::integrateSegment(unitState(knot_states_[k]), terms(knot_terms_[k]),
                               terms(knot_terms_[k + 1]), gravity_, h, t - knots_[k]);
  return {x.r, mass_ * x.v, mass_ * x.k};
}

Eigen::Matrix<double, 6, 1> MomentumTrajectory::wrench(int phase, double t) const {
  const ContactPhase& p = phases_[phase];
  t = std::clamp(t, 0.0, duration());
  if (t < p.t_start || t > p.t_end) return Eigen::Matrix<double, 6, 1>::Zero();
  const int k = segment(t);
  const double a = (t - knots_[k]) / (knots_[k + 1] - knots_[k]);
  return (1.0 - a) * wrenches_[phase].col(k) + a * wrenches_[phase].col(k + 1);
}

WorldWrench MomentumTrajectory::worldWrench(int phase, double t) const {
  const auto& s = phases_[phase].surface;
  const Eigen::Matrix<double, 6, 1> w = wrench(phase, t);
  return {s.p_WC, s.R_WC * w.head<3>(), s.R_WC * w.tail<3>()};
}

Eigen::Vector2d MomentumTrajectory::cop(int phase, double t) const {
  return contact::centerOfPressure(wrench(phase, t));
}

MomentumRate MomentumTrajectory::rate(double t) const { return rate(t, state(t)); }

MomentumRate MomentumTrajectory::rate(double t, const MomentumState& x) const {
  // Eq. 1 wrench by wrench (no buffer of wrenches: called at 1 kHz by the plan follower).
  MomentumRate d = momentumRate(mass_, x, {}, gravity_);
  for (std::size_t j = 0; j < phases_.size(); ++j)
    addWrench(x, worldWrench(static_cast<int>(j), t), &d);
  return d;
}

int MomentumTrajectory::activePhase(int effector, double t) const {
  for (std::size_t j = 0; j < phases_.size(); ++j) {
    if (phases_[j].effector == effector && t >= phases_[j].t_start && t <= phases_[j].t_end) {
      return static_cast<int>(j);
    }
  }
  return -1;
}

}  // namespace mocca::centroidal
