#include "mocca/feedback/lqr.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mocca/common/skew.hpp"

namespace mocca::feedback {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// M̃ += G diag(w) Gᵀ for a sole-frame wrench at (p, R) about c.
void addContact(const Eigen::Vector3d& p, const Eigen::Matrix3d& R, const Eigen::Vector3d& c,
                const Vector6& w, Eigen::Matrix<double, 6, 6>* M) {
  const Eigen::Matrix<double, 6, 6> G = wrenchMap(p, R, c);
  *M += G * w.asDiagonal() * G.transpose();
}

double loadFraction(const Vector6& wrench_C, double mass, double g, double min_load) {
  if (!(g > 0.0)) return 1.0;  // no gravity: no load to weight by
  const double load = wrench_C(2) / (mass * g);
  return std::isfinite(load) ? std::max(min_load, load) : 1.0;
}

// Every wrench of the equilibrium admissible: f_z > 0, and a sole's CoP inside its rectangle.
bool admissible(const OperatingPoint& op) {
  for (const LinearContact& c : op.contacts) {
    const Vector6& w = c.wrench_C;
    if (!(w(2) > 0.0)) return false;
    if (c.surface.type == contact::ContactType::kPoint) continue;
    const double tol = 1e-9 + 1e-12 * w(2);
    if (std::abs(w(4)) > c.surface.half_extents.x() * w(2) + tol) return false;  // p_x = −τ_y/f_z
    if (std::abs(w(3)) > c.surface.half_extents.y() * w(2) + tol) return false;  // p_y = τ_x/f_z
  }
  return true;
}

// The static equilibrium a contact set's gains are designed about: at com_W when the set can
// hold that CoM (admissible()), else with the CoM moved, along the plane normal to gravity, over
// the mean of the set's contact points: the one-foot sets of a robot standing on two feet, whose
// equilibrium at the two-foot CoM would put the CoP outside the sole and couple f_z to κ̇ through
// a lever the robot never has (the CoM is over the stance sole when that set is active).
OperatingPoint balancedEquilibrium(double mass, const Eigen::Vector3d& com_W,
                                   const std::vector<LinearContact>& set,
                                   const Eigen::Vector3d& gravity_W) {
  OperatingPoint eq = staticEquilibrium(mass, com_W, set, gravity_W);
  if (set.empty() || admissible(eq) || !(gravity_W.norm() > 0.0)) return eq;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const LinearContact& lc : set) c += lc.surface.p_WC / static_cast<double>(set.size());
  const Eigen::Vector3d down = gravity_W.normalized();
  return staticEquilibrium(mass, c + down * down.dot(com_W - c), set, gravity_W);
}

}  // namespace

Matrix9 LqrCost::Q() const {
  Vector9 q;
  q << q_com, q_com_velocity, q_angular;
  return q.asDiagonal();
}

Vector6 LqrCost::inputWeights(contact::ContactType type) const {
  Vector6 w;
  w << r_force(0), r_force(0), r_force(1), r_torque(0), r_torque(0), r_torque(1);
  if (type == contact::ContactType::kPoint) w.tail<3>().setConstant(kInf);
  return w;
}

Eigen::Matrix<double, 6, 6> angularRateMix(const Eigen::Matrix<double, 6, 6>& M,
                                           const LqrCost& cost) {
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  if (!(cost.r_angular_rate.maxCoeff() > 0.0)) return Mat6::Identity();
  Mat6 IEM = Mat6::Identity();
  IEM.bottomRows<3>() += cost.r_angular_rate.asDiagonal() * M.bottomRows<3>();
  // I + E M is similar to I + E^½ M E^½ ≻ 0: invertible for any M ⪰ 0.
  return IEM.partialPivLu().inverse();
}

ScaledModel scaledModel(const OperatingPoint& op, const LqrCost& cost) {
  ScaledModel s;
  const double m = op.mass, g = op.gravity_W.norm();
  s.A.block<3, 3>(0, 3).setIdentity();
  s.A.block<3, 3>(6, 0) = skew(op.totalForce() / m);
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  for (const LinearContact& c : op.contacts) {
    if (c.slot < 0 || c.slot >= kMaxContacts) throw std::out_of_range("contact slot out of range");
    LawGains::Contact& lc = s.contacts[c.slot];
    lc.active = true;
    lc.p_WC = c.surface.p_WC;
    lc.R_WC = c.surface.R_WC;
    lc.w_inv = loadFraction(c.wrench_C, m, g, cost.min_load) *
               cost.inputWeights(c.surface.type).cwiseInverse();
    addContact(lc.p_WC, lc.R_WC, op.state.r, lc.w_inv, &M);
    s.flight = false;
  }
  s.M = M;
  s.mix = angularRateMix(M, cost);
  const Eigen::Matrix<double, 6, 6> N = M * s.mix;
  s.S.bottomRightCorner<6, 6>() = 0.5 * (N + N.transpose());
  return s;
}

LawGains lawGains(double mass, const Matrix9& P, const ScaledModel& model) {
  LawGains g;
  g.Y = P.bottomRows<6>();
  g.Y.rightCols<6>() /= mass;  // S_x = diag(I, I/m, I/m)
  g.Y = (model.mix * g.Y).eval();
  g.contacts = model.contacts;
  if (model.flight) g.Y.setZero();
  return g;
}

Eigen::Matrix<double, 6, 9> totalWrenchGain(double mass, const Matrix9& P, const ScaledModel& m) {
  const LawGains g = lawGains(mass, P, m);
  return mass * m.M * g.Y;  // W̃ = −M̃ (I + E M̃)⁻¹ y = −N y
}

CareResult solveStationary(const ScaledModel& model, const LqrCost& cost) {
  if (model.flight) return {};
  Matrix9 S = model.S;
  const Eigen::Matrix<double, 6, 6> M = model.M;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(M, Eigen::EigenvaluesOnly);
  const double top = es.eigenvalues().maxCoeff();
  if (es.eigenvalues().minCoeff() < 1e-9 * top) {
    S.bottomRightCorner<6, 6>() +=
        1e-8 * (M.trace() / 6.0) * Eigen::Matrix<double, 6, 6>::Identity();
  }
  return solveCare(model.A, S, cost.Q());
}

// ---------------------------------------------------------------------------------------------
// Time-varying LQR

namespace {

struct RhsModel {
  Matrix9 A = Matrix9::Zero();
  Matrix9 S = Matrix9::Zero();
};

}  // namespace

TimeVaryingLqr::TimeVaryingLqr(const centroidal::MomentumTrajectory& trajectory,
                               const LqrCost& cost, const TimeVaryingOptions& options,
                               const CopBound& cop_bound)
    : cost_(cost),
      bound_(cop_bound),
      mass_(trajectory.mass()),
      gravity_(trajectory.gravity()),
      angular_rate_cost_(cost.r_angular_rate.maxCoeff() > 0.0) {
  const auto& phases = trajectory.phases();
  const double T = trajectory.duration();
  for (const auto& ph : phases) {
    slots_ = std::max(slots_, ph.effector + 1);
    surfaces_.push_back(ph.surface);
  }
  if (slots_ > kMaxContacts) throw std::length_error("more effectors than feedback::kMaxContacts");
  for (const auto& ph : phases)
    r_inv_[ph.effector] = cost.inputWeights(ph.surface.type).cwiseInverse();
  // The switch times: every knot where the active contact set changes.
  std::vector<double> sw{0.0, T};
  for (const auto& ph : phases) {
    if (ph.t_start > 0.0 && ph.t_start < T) sw.push_back(ph.t_start);
    if (ph.t_end > 0.0 && ph.t_end < T) sw.push_back(ph.t_end);
  }
  std::sort(sw.begin(), sw.end());
  sw.erase(std::unique(sw.begin(), sw.end(), [](double a, double b) { return b - a < 1e-9; }),
           sw.end());
  const double eps = 1e-9;
  int first = 0;
  for (std::size_t k = 0; k + 1 < sw.size(); ++k) {
    Segment s;
    s.t0 = sw[k];
    s.t1 = sw[k + 1];
    s.steps = std::max(1, static_cast<int>(std::ceil((s.t1 - s.t0) / options.max_step - 1e-9)));
    s.h = (s.t1 - s.t0) / s.steps;
    s.first = first;
    first += s.steps + 1;
    s.phase.fill(-1);
    for (std::size_t j = 0; j < phases.size(); ++j) {
      if (phases[j].t_start <= s.t0 + eps && phases[j].t_end >= s.t1 - eps) {
        s.phase[phases[j].effector] = static_cast<int>(j);
        s.flight = false;
      }
    }
    segments_.push_back(s);
  }
  P_.assign(first, Matrix9::Zero());

  const Matrix9 Q = cost.Q();
  const double g = gravity_.norm();
  auto modelAt = [&](const Segment& s, double t) {
    RhsModel rm;
    rm.A.block<3, 3>(0, 3).setIdentity();
    if (s.flight) return rm;  // free dynamics: F* = 0, S = 0
    const Eigen::Vector3d r = trajectory.state(t).r;
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
    for (int slot = 0; slot < slots_; ++slot) {
      const int j = s.phase[slot];
      if (j < 0) continue;
      const Vector6 w = trajectory.wrench(j, std::clamp(t, phases[j].t_start, phases[j].t_end));
      const auto& surf = phases[j].surface;
      F += surf.R_WC * w.head<3>();
      addContact(surf.p_WC, surf.R_WC, r, loadFraction(w, mass_, g, cost.min_load) * r_inv_[slot],
                 &M);
    }
    rm.A.block<3, 3>(6, 0) = skew(F / mass_);
    const Eigen::Matrix<double, 6, 6> N = M * angularRateMix(M, cost);
    rm.S.bottomRightCorner<6, 6>() = 0.5 * (N + N.transpose());
    return rm;
  };
  auto rhs = [&](const RhsModel& m, const Matrix9& P) -> Matrix9 {
    return m.A.transpose() * P + P * m.A - P * m.S * P + Q;
  };

  // Terminal cost: the final contact set's stationary solution.
  terminal_ = solveStationary(scaledModel(operatingPoint(trajectory, T), cost), cost);
  Matrix9 P =
      terminal_.converged && options.stationary_terminal ? Matrix9(terminal_.P) : Matrix9::Zero();
  for (int k = static_cast<int>(segments_.size()) - 1; k >= 0; --k) {
    const Segment& s = segments_[k];
    P_[s.first + s.steps] = P;
    RhsModel m_t = modelAt(s, s.t1);
    for (int i = s.steps; i > 0; --i) {
      const double t = s.t0 + i * s.h, h = s.h;
      const RhsModel m_mid = modelAt(s, t - 0.5 * h);
      const RhsModel m_end = modelAt(s, i == 1 ? s.t0 : t - h);
      const Matrix9 g1 = rhs(m_t, P);
      const Matrix9 g2 = rhs(m_mid, P + 0.5 * h * g1);
      const Matrix9 g3 = rhs(m_mid, P + 0.5 * h * g2);
      const Matrix9 g4 = rhs(m_end, P + h * g3);
      P += (h / 6.0) * (g1 + 2.0 * g2 + 2.0 * g3 + g4);
      P = 0.5 * (P + P.transpose()).eval();
      P_[s.first + i - 1] = P;
      m_t = m_end;
    }
  }
}

int TimeVaryingLqr::segmentAt(double t) const {
  const auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                                   [](double v, const Segment& s) { return v < s.t0; });
  const int k = static_cast<int>(it - segments_.begin()) - 1;
  return std::clamp(k, 0, static_cast<int>(segments_.size()) - 1);
}

Matrix9 TimeVaryingLqr::riccati(double t) const {
  const Segment& s = segments_[segmentAt(t)];
  const double x = std::clamp((t - s.t0) / s.h, 0.0, static_cast<double>(s.steps));
  const int i = std::min(static_cast<int>(x), s.steps - 1);
  const double a = x - i;
  return (1.0 - a) * P_[s.first + i] + a * P_[s.first + i + 1];
}

LawGains TimeVaryingLqr::gains(double t, const MomentumReference& ref) const {
  const Segment& s = segments_[segmentAt(t)];
  LawGains g;
  if (s.flight) return g;  // uncontrollable: K = 0
  const Matrix9 P = riccati(t);
  g.Y = P.bottomRows<6>();
  g.Y.rightCols<6>() /= mass_;
  const double grav = gravity_.norm();
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  for (int slot = 0; slot < slots_; ++slot) {
    if (s.phase[slot] < 0) continue;
    LawGains::Contact& c = g.contacts[slot];
    c.active = true;
    c.p_WC = surfaces_[s.phase[slot]].p_WC;
    c.R_WC = surfaces_[s.phase[slot]].R_WC;
    c.w_inv = loadFraction(ref.wrench_C[slot], mass_, grav, cost_.min_load) * r_inv_[slot];
    if (angular_rate_cost_) addContact(c.p_WC, c.R_WC, ref.state.r, c.w_inv, &M);
  }
  if (angular_rate_cost_) g.Y = (angularRateMix(M, cost_) * g.Y).eval();
  return g;
}

void TimeVaryingLqr::evaluate(double t, const MomentumState& x, const MomentumReference& ref,
                              std::span<const ContactMeasurement> contacts,
                              FeedbackOutput* out) const {
  const LawGains g = gains(t, ref);
  evaluateLaw(mass_, gravity_, x, ref, contacts, g, out, bound_);
}

std::vector<double> TimeVaryingLqr::switchTimes() const {
  std::vector<double> t;
  for (const Segment& s : segments_) t.push_back(s.t0);
  return t;
}

// ---------------------------------------------------------------------------------------------
// Stationary LQR

StationaryLqr::StationaryLqr(double mass, const Eigen::Vector3d& com_W,
                             std::span<const contact::ContactSurface> contacts, const LqrCost& cost,
                             const std::vector<double>& unload_samples,
                             const Eigen::Vector3d& gravity_W, const CopBound& cop_bound)
    : mass_(mass),
      gravity_(gravity_W),
      cost_(cost),
      bound_(cop_bound),
      slots_(static_cast<int>(contacts.size())) {
  const int n = slots_;
  if (n > kMaxContacts) throw std::length_error("more contacts than feedback::kMaxContacts");
  const double g = gravity_W.norm();
  auto add = [&](std::uint32_t mask, int unloading, const OperatingPoint& op) {
    Entry e;
    e.mask = mask;
    e.unloading = unloading;
    e.model = scaledModel(op, cost);
    for (const LinearContact& c : op.contacts) {
      e.log_load[c.slot] = std::log(loadFraction(c.wrench_C, mass, g, cost.min_load));
    }
    e.care = solveStationary(e.model, cost);
    if (e.care.converged) e.P = e.care.P;
    table_.push_back(std::move(e));
  };
  for (std::uint32_t mask = 1; mask < (1u << n); ++mask) {
    std::vector<LinearContact> set;
    for (int i = 0; i < n; ++i) {
      if (mask & (1u << i)) set.push_back({i, contacts[i], Vector6::Zero()});
    }
    const OperatingPoint eq = balancedEquilibrium(mass, com_W, set, gravity_W);
    add(mask, -1, eq);
    if (set.size() < 2) continue;
    for (std::size_t k = 0; k < set.size(); ++k) {
      const double load = eq.contacts[k].wrench_C(2) / (mass * g);
      for (double alpha : unload_samples) {
        if (!(alpha < load) || load >= 1.0) continue;
        OperatingPoint op = eq;
        for (std::size_t j = 0; j < set.size(); ++j) {
          op.contacts[j].wrench_C *= j == k ? alpha / load : (1.0 - alpha) / (1.0 - load);
        }
        add(mask, set[k].slot, op);
      }
    }
  }
}

const StationaryLqr::Entry* StationaryLqr::select(
    std::uint32_t mask, const std::array<double, kMaxContacts>& load) const {
  std::array<double, kMaxContacts> log_load{};
  for (int i = 0; i < kMaxContacts; ++i) {
    if (mask & (1u << i)) log_load[i] = std::log(std::max(cost_.min_load, load[i]));
  }
  const bool balanced = load[0] < 0.0;  // no load shares given
  const Entry* best = nullptr;
  double best_d = kInf;
  for (const Entry& e : table_) {
    if (e.mask != mask || !e.care.converged) continue;
    if (balanced) {
      if (e.unloading < 0) return &e;
      continue;
    }
    double d = 0.0;
    for (int i = 0; i < kMaxContacts; ++i) {
      if (mask & (1u << i)) d += std::abs(e.log_load[i] - log_load[i]);
    }
    if (d < best_d) {
      best_d = d;
      best = &e;
    }
  }
  return best;
}

void StationaryLqr::evaluate(double t, const MomentumState& x, const MomentumReference& ref,
                             std::span<const ContactMeasurement> contacts,
                             FeedbackOutput* out) const {
  (void)t;
  std::uint32_t mask = 0;
  std::array<double, kMaxContacts> load{};
  double total = 0.0;
  const int n = std::min(static_cast<int>(contacts.size()), slots_);
  for (int i = 0; i < n; ++i) {
    if (!contacts[i].active) continue;
    mask |= 1u << i;
    load[i] = std::max(0.0, ref.wrench_C[i](2));
    total += load[i];
  }
  // Shares of the planned normal force; none planned (or not finite): the equilibrium's entry.
  const bool shares = total > 1e-9 * mass_ * gravity_.norm() && std::isfinite(total);
  for (int i = 0; i < n; ++i) load[i] = shares ? load[i] / total : -1.0;
  const Entry* e = mask != 0 ? select(mask, load) : nullptr;
  const LawGains gains = e != nullptr ? lawGains(mass_, e->P, e->model) : LawGains{};
  evaluateLaw(mass_, gravity_, x, ref, contacts, gains, out, bound_);
}

}  // namespace mocca::feedback
