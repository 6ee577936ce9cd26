#include "mocca/feedback/linearisation.hpp"

#include <Eigen/Dense>
#include <algorithm>

#include "mocca/common/skew.hpp"

namespace mocca::feedback {

Eigen::Vector3d OperatingPoint::totalForce() const {
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  for (const LinearContact& c : contacts) F += c.surface.R_WC * c.wrench_C.head<3>();
  return F;
}

Eigen::Matrix<double, 6, 6> wrenchMap(const Eigen::Vector3d& p_WC, const Eigen::Matrix3d& R_WC,
                                      const Eigen::Vector3d& c_W) {
  Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Zero();
  G.topLeftCorner<3, 3>() = R_WC;
  G.bottomLeftCorner<3, 3>() = skew(p_WC - c_W) * R_WC;
  G.bottomRightCorner<3, 3>() = R_WC;
  return G;
}

OperatingPoint operatingPoint(const centroidal::MomentumTrajectory& trajectory, double t) {
  OperatingPoint op;
  op.mass = trajectory.mass();
  op.gravity_W = trajectory.gravity();
  op.state = trajectory.state(t);
  const double T = trajectory.duration();
  const auto& phases = trajectory.phases();
  // Slot order: by effector, then phase (an effector has one phase active at a time).
  for (std::size_t j = 0; j < phases.size(); ++j) {
    const auto& ph = phases[j];
    const bool active = t >= ph.t_start && (t < ph.t_end || (ph.t_end >= T && t >= ph.t_end));
    if (!active) continue;
    LinearContact c;
    c.slot = ph.effector;
    c.surface = ph.surface;
    c.wrench_C = trajectory.wrench(static_cast<int>(j), t);
    if (c.dim() == 3) c.wrench_C.tail<3>().setZero();
    op.contacts.push_back(c);
  }
  std::stable_sort(op.contacts.begin(), op.contacts.end(),
                   [](const LinearContact& a, const LinearContact& b) { return a.slot < b.slot; });
  return op;
}

OperatingPoint staticEquilibrium(double mass, const Eigen::Vector3d& com_W,
                                 const std::vector<LinearContact>& contacts,
                                 const Eigen::Vector3d& gravity_W) {
  OperatingPoint op;
  op.mass = mass;
  op.gravity_W = gravity_W;
  op.state.r = com_W;
  op.contacts = contacts;
  const Linearisation lin = linearise(op);
  if (lin.G.cols() > 0) {
    Eigen::Matrix<double, 6, 1> need;
    need << -mass * gravity_W, Eigen::Vector3d::Zero();
    // Least-norm u with G u = need (the least-squares one if the set cannot balance).
    const Eigen::VectorXd u = lin.G.completeOrthogonalDecomposition().solve(need);
    int k = 0;
    for (LinearContact& c : op.contacts) {
      c.wrench_C.setZero();
      c.wrench_C.head(c.dim()) = u.segment(k, c.dim());
      k += c.dim();
    }
  }
  return op;
}

Linearisation linearise(const OperatingPoint& op) {
  Linearisation lin;
  const double m = op.mass;
  lin.A.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() / m;
  lin.A.block<3, 3>(6, 0) = skew(op.totalForce());
  int nu = 0;
  for (const LinearContact& c : op.contacts) nu += c.dim();
  lin.G.setZero(6, nu);
  int k = 0;
  for (const LinearContact& c : op.contacts) {
    const Eigen::Matrix<double, 6, 6> Gi = wrenchMap(c.surface.p_WC, c.surface.R_WC, op.state.r);
    lin.G.middleCols(k, c.dim()) = Gi.leftCols(c.dim());
    k += c.dim();
  }
  lin.B.setZero(9, nu);
  lin.B.bottomRows(6) = lin.G;
  return lin;
}

}  // namespace mocca::feedback
