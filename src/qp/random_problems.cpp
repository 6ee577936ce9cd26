#include "mocca/qp/random_problems.hpp"

#include <cmath>
#include <limits>

namespace mocca::qp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMass = 94.0;  // kg
constexpr double kG = 9.81;     // m/s²
}  // namespace

TalosLikeGenerator::TalosLikeGenerator(std::uint64_t seed) : rng_(seed) {}

void TalosLikeGenerator::shape(int& levels, int& eqRows, int& ineqRows) {
  levels = 5;
  eqRows = 6 + 6 + 12 + kJoints + 12;
  ineqRows = 86;
}

void TalosLikeGenerator::perturb(Eigen::MatrixXd& m, double scale) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      m(i, j) += scale * (std::abs(m(i, j)) + 0.01) * gauss();
}

void TalosLikeGenerator::perturb(Eigen::VectorXd& v, double scale) {
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] += scale * (std::abs(v[i]) + 0.01) * gauss();
}

void TalosLikeGenerator::sample(HqpProblem& problem) {
  const int nv = kNv;
  // Mass matrix: SPD, base block ~ total mass, joints ~ 0.01..2 kg·m².
  Eigen::MatrixXd G(nv, 12);
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < nv; ++i) G(i, j) = 0.4 * gauss();
  M_ = G * G.transpose();
  for (int i = 0; i < 3; ++i) M_(i, i) += kMass;
  for (int i = 3; i < 6; ++i) M_(i, i) += 8.0;
  for (int i = 6; i < nv; ++i) M_(i, i) += 0.05 + 0.5 * std::abs(gauss());
  // Bias: gravity on the base's vertical row, gravity torques and Coriolis on the joints.
  h_.resize(nv);
  for (int i = 0; i < nv; ++i) h_[i] = (i < 6 ? 5.0 : 15.0) * gauss();
  h_[2] += kMass * kG;
  // Foot Jacobians: identity-like on the base (rigid transport), random lever arms on the legs.
  auto footJacobian = [&](int legStart) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, nv);
    J.leftCols(6).setIdentity();
    for (int i = 0; i < 3; ++i) J(i, 3 + (i + 1) % 3) = 0.9 * gauss();
    for (int j = legStart; j < legStart + 6; ++j)
      for (int i = 0; i < 6; ++i) J(i, j) = (i < 3 ? 0.4 : 1.0) * gauss();
    return J;
  };
  Jl_ = footJacobian(6);
  Jr_ = footJacobian(12);
  // Centroidal momentum matrix: mass on the base, small joint contributions.
  Ag_ = Eigen::MatrixXd::Zero(6, nv);
  Ag_.block(0, 0, 3, 3) = kMass * Eigen::Matrix3d::Identity();
  Ag_.block(3, 3, 3, 3) = 12.0 * Eigen::Matrix3d::Identity();
  for (int j = 6; j < nv; ++j)
    for (int i = 0; i < 6; ++i) Ag_(i, j) = 1.5 * gauss();
  jdvL_.resize(6);
  ades_.resize(6);
  hdes_.resize(6);
  for (int i = 0; i < 6; ++i) {
    jdvL_[i] = 0.2 * gauss();
    ades_[i] = 2.0 * gauss();
    hdes_[i] = (i < 3 ? 30.0 : 5.0) * gauss();
  }
  postureRef_.resize(kJoints);
  for (int i = 0; i < kJoints; ++i) postureRef_[i] = 8.0 * gauss();
  lambdaRef_ = Eigen::VectorXd::Zero(12);
  lambdaRef_[2] = kMass * kG;
  tauMax_.resize(kJoints);
  accMax_.resize(kJoints);
  for (int i = 0; i < kJoints; ++i) {
    tauMax_[i] = 40.0 + 80.0 * std::abs(gauss());
    accMax_[i] = 15.0 + 10.0 * std::abs(gauss());
  }
  write(problem);
}

void TalosLikeGenerator::drift(HqpProblem& problem, double rate) {
  perturb(M_, rate);
  M_ = 0.5 * (M_ + M_.transpose()).eval();
  perturb(h_, rate);
  perturb(Jl_, rate);
  perturb(Jr_, rate);
  perturb(Ag_, rate);
  perturb(jdvL_, 10 * rate);
  perturb(ades_, 10 * rate);
  perturb(hdes_, 10 * rate);
  perturb(postureRef_, 10 * rate);
  write(problem);
}

void TalosLikeGenerator::write(HqpProblem& p) const {
  const int nv = kNv, n = kN, nj = kJoints;
  p.n = n;
  p.levels.resize(5);
  const char* names[5] = {"newton_euler", "contact", "momentum_swing", "posture", "force_reg"};
  for (int k = 0; k < 5; ++k) p.levels[k].name = names[k];
  // J_cᵀ λ: columns nv..nv+5 left-foot wrench, nv+6..nv+11 right-foot wrench.
  // Level 1: Newton–Euler on the unactuated rows.
  HqpLevel& l1 = p.levels[0];
  l1.A.resize(6, n);
  l1.b.resize(6);
  l1.A.leftCols(nv) = M_.topRows(6);
  l1.A.middleCols(nv, 6) = -Jl_.leftCols(6).transpose();
  l1.A.middleCols(nv + 6, 6) = -Jr_.leftCols(6).transpose();
  l1.b = -h_.head(6);
  l1.C.resize(0, n);
  l1.l.resize(0);
  l1.u.resize(0);
  // Level 2: stance contact and the inequalities.
  HqpLevel& l2 = p.levels[1];
  l2.A.setZero(6, n);
  l2.A.leftCols(nv) = Jl_;
  l2.b = -jdvL_;
  l2.C.setZero(86, n);
  l2.l.resize(86);
  l2.u.resize(86);
  int row = 0;
  for (int foot = 0; foot < 2; ++foot) {
    const int c = nv + 6 * foot;  // fx fy fz τx τy τz
    const double fmax = foot == 0 ? fzMax_ : 0.0;
    auto add = [&](std::initializer_list<std::pair<int, double>> terms, double lo, double hi) {
      for (auto [col, v] : terms) l2.C(row, c + col) = v;
      l2.l[row] = lo;
      l2.u[row] = hi;
      ++row;
    };
    add({{2, 1.0}}, 0.0, fmax);
    add({{0, 1.0}, {2, -mu_}}, -kInf, 0.0);
    add({{0, -1.0}, {2, -mu_}}, -kInf, 0.0);
    add({{1, 1.0}, {2, -mu_}}, -kInf, 0.0);
    add({{1, -1.0}, {2, -mu_}}, -kInf, 0.0);
    add({{3, 1.0}, {2, -halfY_}}, -kInf, 0.0);
    add({{3, -1.0}, {2, -halfY_}}, -kInf, 0.0);
    add({{4, 1.0}, {2, -halfX_}}, -kInf, 0.0);
    add({{4, -1.0}, {2, -halfX_}}, -kInf, 0.0);
    add({{5, 1.0}, {2, -mu_ * (halfX_ + halfY_)}}, -kInf, 0.0);
    add({{5, -1.0}, {2, -mu_ * (halfX_ + halfY_)}}, -kInf, 0.0);
  }
  // Torques τ = M_a v̇ + h_a − J_aᵀ λ.
  for (int j = 0; j < nj; ++j) {
    l2.C.row(row).head(nv) = M_.row(6 + j);
    l2.C.row(row).segment(nv, 6) = -Jl_.col(6 + j).transpose();
    l2.C.row(row).segment(nv + 6, 6) = -Jr_.col(6 + j).transpose();
    l2.l[row] = -tauMax_[j] - h_[6 + j];
    l2.u[row] = tauMax_[j] - h_[6 + j];
    ++row;
  }
  for (int j = 0; j < nj; ++j) {
    l2.C(row, 6 + j) = 1.0;
    l2.l[row] = -accMax_[j];
    l2.u[row] = accMax_[j];
    ++row;
  }
  // Level 3: momentum rate and swing foot.
  HqpLevel& l3 = p.levels[2];
  l3.A.setZero(12, n);
  l3.A.topLeftCorner(6, nv) = Ag_;
  l3.A.bottomLeftCorner(6, nv) = Jr_;
  l3.b.resize(12);
  l3.b.head(6) = hdes_;
  l3.b.tail(6) = ades_;
  l3.C.resize(0, n);
  l3.l.resize(0);
  l3.u.resize(0);
  // Level 4: posture.
  HqpLevel& l4 = p.levels[3];
  l4.A.setZero(nj, n);
  l4.A.block(0, 6, nj, nj).setIdentity();
  l4.b = postureRef_;
  l4.C.resize(0, n);
  l4.l.resize(0);
  l4.u.resize(0);
  // Level 5: force regularisation.
  HqpLevel& l5 = p.levels[4];
  l5.A.setZero(12, n);
  l5.A.rightCols(12).setIdentity();
  l5.b = lambdaRef_;
  l5.C.resize(0, n);
  l5.l.resize(0);
  l5.u.resize(0);
  for (HqpLevel& L : p.levels) {
    L.wA.resize(0);
    L.wC.resize(0);
  }
}

}  // namespace mocca::qp
