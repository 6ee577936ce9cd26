#include "mocca/testing/random_problems.hpp"

#include "mocca/common/gravity.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace mocca::qp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMass = TalosLikeGenerator::mass();
constexpr double kG = kStandardGravity;  // m/s²

// [v]×: skew(v) w = v × w.
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}
}  // namespace

TalosLikeGenerator::TalosLikeGenerator(std::uint64_t seed, Regime regime)
    : regime_(regime), rng_(seed) {}

void TalosLikeGenerator::shape(int& levels, int& eqRows, int& ineqRows) {
  levels = 5;
  eqRows = 6 + 12 + 12 + kJoints + 12;  // the balancing regime's contact level has 12 rows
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

void TalosLikeGenerator::perturb(Eigen::Vector3d& v, double scale) {
  for (int i = 0; i < 3; ++i) v[i] += scale * (std::abs(v[i]) + 0.01) * gauss();
}

void TalosLikeGenerator::setTransport(Eigen::MatrixXd& J, const Eigen::Vector3d& p) {
  J.leftCols(6).setIdentity();
  J.block<3, 3>(0, 3) = -skew(p);  // v_p = v_b + ω × p
}

Eigen::Matrix<double, 6, 6> TalosLikeGenerator::toCom() const {
  Eigen::Matrix<double, 6, 6> T = Eigen::Matrix<double, 6, 6>::Identity();
  T.bottomLeftCorner<3, 3>() = -skew(com_);  // k_G = k_B − c × l
  return T;
}

Eigen::Matrix<double, 6, 6> TalosLikeGenerator::baseInertia() const {
  const Eigen::Matrix3d C = skew(com_);
  Eigen::Matrix<double, 6, 6> I;
  I.topLeftCorner<3, 3>() = kMass * Eigen::Matrix3d::Identity();
  I.topRightCorner<3, 3>() = -kMass * C;
  I.bottomLeftCorner<3, 3>() = kMass * C;
  I.bottomRightCorner<3, 3>() = Eigen::Matrix3d(Ic_.asDiagonal()) - kMass * C * C;
  return I;
}

Eigen::Matrix<double, 6, 1> TalosLikeGenerator::momentumDrift() const {
  if (regime_ == Regime::kSaturated) return Eigen::Matrix<double, 6, 1>::Zero();
  return toCom() * hcor_;
}

void TalosLikeGenerator::sample(HqpProblem& problem) {
  if (regime_ == Regime::kBalancing) {
    sampleBalancing();
    write(problem);
    return;
  }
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
  lambdaRef_ = Eigen::VectorXd::Zero(12);
  lambdaRef_[2] = kMass * kG;
  sampleTargetsAndLimits(8.0);
  write(problem);
}

void TalosLikeGenerator::sampleBalancing() {
  const int nv = kNv;
  // Geometry in the base (pelvis) frame: the left sole under the hip, the right (swing) sole a
  // little lifted, the CoM over the left sole within a centimetre or two.
  pL_ = Eigen::Vector3d(0.01 * gauss(), 0.085 + 0.01 * gauss(), -0.95 + 0.02 * gauss());
  pR_ = Eigen::Vector3d(0.1 * gauss(), -0.085 + 0.02 * gauss(), -0.88 + 0.03 * gauss());
  com_ = Eigen::Vector3d(pL_.x() + 0.01 * gauss(), pL_.y() + 0.01 * gauss(), 0.05 + 0.02 * gauss());
  // Mass matrix: the body's spatial inertia about the base origin on the base block (the mass
  // at the CoM, a rotational inertia of ≈ diag(10, 9, 3) kg·m² about it), random couplings.
  Eigen::MatrixXd G(nv, 12);
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < nv; ++i) G(i, j) = 0.4 * gauss();
  M_ = G * G.transpose();
  Ic_ = Eigen::Vector3d(10.0 + std::abs(gauss()), 9.0 + std::abs(gauss()), 3.0 + std::abs(gauss()));
  M_.topLeftCorner<6, 6>() += baseInertia();
  for (int i = 6; i < nv; ++i) M_(i, i) += 0.05 + 0.5 * std::abs(gauss());
  // The base rows' velocity terms (small: the robot moves slowly); gravity is added in write().
  hcor_.resize(6);
  for (int i = 0; i < 6; ++i) hcor_[i] = gauss();
  // Static joint torques: what the motors hold in this posture besides the weight on the leg.
  tauStatic_.resize(kJoints);
  for (int i = 0; i < kJoints; ++i) tauStatic_[i] = 15.0 * gauss();
  h_ = Eigen::VectorXd::Zero(nv);  // all of h is written in write()
  // Foot Jacobians: the rigid transport from the base to the sole centre, random on the leg.
  auto footJacobian = [&](int legStart, const Eigen::Vector3d& p) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, nv);
    setTransport(J, p);
    for (int j = legStart; j < legStart + 6; ++j)
      for (int i = 0; i < 6; ++i) J(i, j) = (i < 3 ? 0.4 : 1.0) * gauss();
    return J;
  };
  Jl_ = footJacobian(6, pL_);
  Jr_ = footJacobian(12, pR_);
  // Posture accelerations Kp (q_ref − q) − Kd v of a few rad/s², near a balanced posture.
  sampleTargetsAndLimits(2.0);
  Ag_.resize(0, nv);                       // A_G is T_c M_u, written in write()
  lambdaRef_ = Eigen::VectorXd::Zero(12);  // the static stance wrench, written in write()
}

void TalosLikeGenerator::sampleTargetsAndLimits(double postureScale) {
  jdvL_.resize(6);
  ades_.resize(6);
  hdes_.resize(6);
  for (int i = 0; i < 6; ++i) {
    jdvL_[i] = 0.2 * gauss();
    ades_[i] = 2.0 * gauss();
    hdes_[i] = (i < 3 ? 30.0 : 5.0) * gauss();
  }
  postureRef_.resize(kJoints);
  for (int i = 0; i < kJoints; ++i) postureRef_[i] = postureScale * gauss();
  tauMax_.resize(kJoints);
  accMax_.resize(kJoints);
  for (int i = 0; i < kJoints; ++i) {
    tauMax_[i] = 40.0 + 80.0 * std::abs(gauss());
    accMax_[i] = 15.0 + 10.0 * std::abs(gauss());
  }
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
  if (regime_ == Regime::kBalancing) {
    perturb(com_, rate);
    perturb(pL_, rate);
    perturb(pR_, rate);
    perturb(hcor_, 10 * rate);
    perturb(tauStatic_, rate);
    setTransport(Jl_, pL_);  // the base block stays the rigid transport to the moved sole
    setTransport(Jr_, pR_);
  }
  write(problem);
}

void TalosLikeGenerator::write(HqpProblem& p) const {
  const int nv = kNv, n = kN, nj = kJoints;
  // kBalancing: gravity at the CoM on the base rows; on the joints the static torques plus the
  // stance leg carrying the weight, h_a = J_L,aᵀ λ_static + τ_static, with λ_static the wrench
  // at the left sole that holds the robot still (f = m g ẑ, no moment about the CoM).
  Eigen::VectorXd h = h_;
  Eigen::VectorXd lambdaRef = lambdaRef_;
  if (regime_ == Regime::kBalancing) {
    const Eigen::Vector3d weight(0.0, 0.0, kMass * kG);
    Eigen::Matrix<double, 6, 1> lambdaStatic;
    lambdaStatic << weight, (com_ - pL_).cross(weight);
    h.head<3>() = weight + hcor_.head<3>();
    h.segment<3>(3) = com_.cross(weight) + hcor_.tail<3>();
    h.tail(nj) = Jl_.rightCols(nj).transpose() * lambdaStatic + tauStatic_;
    lambdaRef.head<6>() = lambdaStatic;
  }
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
  l1.b = -h.head(6);
  l1.C.resize(0, n);
  l1.l.resize(0);
  l1.u.resize(0);
  // Level 2: stance contact and the inequalities.
  // kBalancing, as the controller does for an inactive contact: the swing foot's wrench is zero
  // by 6 equality rows here, and its cone rows are left zero (they would only hold λ_R = 0
  // again through 11 rows active at the cone's vertex, in every working set below).
  HqpLevel& l2 = p.levels[1];
  const bool swingWrenchFixed = regime_ == Regime::kBalancing;
  l2.A.setZero(swingWrenchFixed ? 12 : 6, n);
  l2.A.topLeftCorner(6, nv) = Jl_;
  l2.b.setZero(l2.A.rows());
  l2.b.head(6) = -jdvL_;
  if (swingWrenchFixed) l2.A.block(6, nv + 6, 6, 6).setIdentity();
  l2.C.setZero(86, n);
  l2.l.resize(86);
  l2.u.resize(86);
  int row = 0;
  for (int foot = 0; foot < 2; ++foot) {
    const int c = nv + 6 * foot;  // fx fy fz τx τy τz
    const double fmax = foot == 0 ? fzMax_ : 0.0;
    auto add = [&](std::initializer_list<std::pair<int, double>> terms, double lo, double hi) {
      if (foot == 0 || !swingWrenchFixed)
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
    l2.l[row] = -tauMax_[j] - h[6 + j];
    l2.u[row] = tauMax_[j] - h[6 + j];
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
  if (regime_ == Regime::kBalancing) {
    l3.A.topLeftCorner(6, nv) = toCom() * M_.topRows(6);  // A_G = T_c M_u
  } else {
    l3.A.topLeftCorner(6, nv) = Ag_;
  }
  l3.A.bottomLeftCorner(6, nv) = Jr_;
  l3.b.resize(12);
  l3.b.head(6) = hdes_ - momentumDrift();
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
  l5.b = lambdaRef;
  l5.C.resize(0, n);
  l5.l.resize(0);
  l5.u.resize(0);
  for (HqpLevel& L : p.levels) {
    L.wA.resize(0);
    L.wC.resize(0);
  }
}

HqpProblem degenerateHierarchy(std::mt19937_64& rng, int n, int levels, bool sparseRows) {
  std::normal_distribution<double> g(0.0, 1.0);
  auto uniform = [&rng](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  HqpProblem p;
  p.n = n;
  for (int k = 0; k < levels; ++k) {
    HqpLevel lv;
    const int mi = k < levels - 1 ? 2 + static_cast<int>(uniform(0, 2 * n)) : 0;
    const int base = std::max(1, mi / 2);
    lv.C.resize(mi, n);
    for (int i = 0; i < mi; ++i) {
      if (i < base) {
        if (sparseRows && uniform(0, 1) < 0.3) {
          lv.C.row(i).setZero();
          lv.C(i, static_cast<int>(uniform(0, n))) = 1.0 + uniform(0, 1);
        } else {
          for (int j = 0; j < n; ++j) lv.C(i, j) = g(rng);
        }
        continue;
      }
      const int a = static_cast<int>(uniform(0, base)), c = static_cast<int>(uniform(0, base));
      lv.C.row(i) = lv.C.row(a) + (uniform(0, 1) < 0.5 ? 1.0 : -1.0) * lv.C.row(c);
      if (lv.C.row(i).norm() < 1e-6) lv.C.row(i) = -lv.C.row(a);  // opposite rows
    }
    lv.l.resize(mi);
    lv.u.resize(mi);
    for (int i = 0; i < mi; ++i) {
      const double c = uniform(0, 1) < 0.2 ? 2 * g(rng) : 0.0;
      lv.l[i] = uniform(0, 1) < 0.2 ? -kInf : c - uniform(0.2, 1.2);
      lv.u[i] = c + uniform(0.2, 1.2);
    }
    const int me = k == 0 ? static_cast<int>(uniform(0, 2)) : 1 + static_cast<int>(uniform(0, n));
    lv.A.resize(me, n);
    for (int i = 0; i < me; ++i) {
      if (sparseRows && uniform(0, 1) < 0.4) {
        lv.A.row(i).setZero();
        lv.A(i, static_cast<int>(uniform(0, n))) = g(rng);
        if (uniform(0, 1) < 0.5) lv.A(i, static_cast<int>(uniform(0, n))) += g(rng);
      } else {
        for (int j = 0; j < n; ++j) lv.A(i, j) = g(rng);
      }
    }
    if (me >= 2 && uniform(0, 1) < 0.5) lv.A.row(me - 1) = 2.0 * lv.A.row(0);  // redundant
    lv.b.resize(me);
    for (int i = 0; i < me; ++i) lv.b[i] = 3 * g(rng);
    p.levels.push_back(lv);
  }
  return p;
}

}  // namespace mocca::qp
