#include "mocca/robot/robot_data.hpp"

#include "mocca/common/check.hpp"

namespace mocca::robot {

namespace {

using Vec3Map = Eigen::Map<const Eigen::Vector3d>;
using Mat3RowMap = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;

}  // namespace

RobotData::RobotData(const RobotModel& model)
    : model_(&model), data_(mj_makeData(model.mj()), mj_deleteData) {
  const mjModel* m = model.mj();
  const int nv = m->nv;
  q_ = model.nominalConfiguration();
  v_.setZero(nv);
  M_.setZero(nv, nv);
  h_.setZero(nv);
  frames_.resize(model.frames().size());
  for (auto& f : frames_) {
    f.J.setZero(6, nv);
    f.twist.setZero();
    f.drift.setZero();
  }
  jacp_.setZero(3, nv);
  jacr_.setZero(3, nv);
  J_com_.setZero(3, nv);
  A_G_.setZero(6, nv);
  sub_mass_.setZero(m->nbody);
  sub_first_.setZero(3, m->nbody);
  sub_inertia_.assign(m->nbody, Eigen::Matrix3d::Zero());
  cacc_.setZero(6, m->nbody);
  update(q_, v_);
}

void RobotData::update(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const mjModel* m = model_->mj();
  mjData* d = data_.get();
  checkSize("RobotData::update", "q (nq)", q.size(), m->nq);
  checkSize("RobotData::update", "v (nv)", v.size(), m->nv);
  q_ = q;
  v_ = v;
  mju_copy(d->qpos, q.data(), m->nq);
  mju_copy(d->qvel, v.data(), m->nv);
  mju_zero(d->qacc, m->nv);

  // Position stage without collision detection or constraints: the controller's model is the
  // robot alone, and M comes from the composite-rigid-body algorithm.
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  // Velocity stage: cvel and cdof_dot, qfrc_passive, qfrc_bias = C(q, v) v + g(q). Tendon
  // velocities feed tendon damping; actuator transmission is not needed here.
  if (m->ntendon > 0) {
    mj_tendon(m, d);
    mj_transmission(m, d);
    mj_fwdVelocity(m, d);
  } else {
    mj_comVel(m, d);
    mj_passive(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
  }
  // Body spatial accelerations at qacc = 0 (the drift), com-based like cvel: each body adds
  // cdof_dot · v of its own DoF to its parent's.
  for (int b = 1; b < m->nbody; ++b) {
    auto acc = cacc_.col(b);
    acc = cacc_.col(m->body_parentid[b]);
    for (int j = m->body_dofadr[b]; j < m->body_dofadr[b] + m->body_dofnum[b]; ++j) {
      acc += Eigen::Map<const Eigen::Matrix<double, 6, 1>>(d->cdof_dot + 6 * j) * d->qvel[j];
    }
  }

  // M is symmetric: the row-major dense copy MuJoCo writes is also its column-major self.
  mj_fullM(m, M_.data(), d->qM);
  h_ = Eigen::Map<const Eigen::VectorXd>(d->qfrc_bias, m->nv) -
       Eigen::Map<const Eigen::VectorXd>(d->qfrc_passive, m->nv);

  computeFrames();
  computeCentroidal();
}

void RobotData::computeFrames() {
  const mjModel* m = model_->mj();
  const mjData* d = data_.get();
  const auto& defs = model_->frames();
  for (std::size_t i = 0; i < defs.size(); ++i) {
    const Frame& def = defs[i];
    FrameData& f = frames_[i];
    const int b = def.body;
    const Mat3RowMap R_WB(d->xmat + 9 * b);
    f.p_WF = Vec3Map(d->xpos + 3 * b) + R_WB * def.p_BF;
    f.R_WF = R_WB * def.R_BF;
    mj_jac(m, d, jacp_.data(), jacr_.data(), f.p_WF.data(), b);
    f.J.topRows<3>() = jacp_;
    f.J.bottomRows<3>() = jacr_;
    f.twist.noalias() = f.J * v_;

    // Spatial velocity and (qacc = 0) acceleration of body b at the tree's com-based origin O.
    const Eigen::Vector3d O = Vec3Map(d->subtree_com + 3 * m->body_rootid[b]);
    const Vec3Map w(d->cvel + 6 * b), v_O(d->cvel + 6 * b + 3);
    const Vec3Map alpha(cacc_.col(b).data()), a_O(cacc_.col(b).data() + 3);
    const Eigen::Vector3d r = f.p_WF - O;
    const Eigen::Vector3d v_F = v_O + w.cross(r);
    // Classical acceleration = spatial acceleration at the point + ω × v.
    f.drift.head<3>() = a_O + alpha.cross(r) + w.cross(v_F);
    f.drift.tail<3>() = alpha;
  }
}

void RobotData::computeCentroidal() {
  const mjModel* m = model_->mj();
  const mjData* d = data_.get();
  const double mass = model_->totalMass();
  com_ = Vec3Map(d->subtree_com);

  // Composite quantities of each subtree about the CoM G: mass, first moment Σ m_k d_k and
  // rotational inertia Σ (I_k + m_k [d_k]ₓᵀ[d_k]ₓ), with d_k = c_k − G (bodies are stored
  // parents first, so one backward pass accumulates them).
  A_G_dot_v_.setZero();
  for (int b = m->nbody - 1; b >= 1; --b) {
    const double m_b = m->body_mass[b];
    const Eigen::Vector3d c_b = Vec3Map(d->xipos + 3 * b);
    const Eigen::Vector3d d_b = c_b - com_;
    const Mat3RowMap R(d->ximat + 9 * b);
    const Eigen::Matrix3d I_b = R * Vec3Map(m->body_inertia + 3 * b).asDiagonal() * R.transpose();
    sub_mass_[b] = m_b;
    sub_first_.col(b) = m_b * d_b;
    sub_inertia_[b] =
        I_b + m_b * (d_b.squaredNorm() * Eigen::Matrix3d::Identity() - d_b * d_b.transpose());

    // Rate of centroidal momentum at qacc = 0: Σ m a_c and Σ I α + ω × I ω + m d × a_c.
    const Eigen::Vector3d O = Vec3Map(d->subtree_com + 3 * m->body_rootid[b]);
    const Vec3Map w(d->cvel + 6 * b), v_O(d->cvel + 6 * b + 3);
    const Vec3Map alpha(cacc_.col(b).data()), a_O(cacc_.col(b).data() + 3);
    const Eigen::Vector3d r = c_b - O;
    const Eigen::Vector3d v_c = v_O + w.cross(r);
    const Eigen::Vector3d a_c = a_O + alpha.cross(r) + w.cross(v_c);
    A_G_dot_v_.head<3>() += m_b * a_c;
    A_G_dot_v_.tail<3>() += I_b * alpha + w.cross(I_b * w) + m_b * d_b.cross(a_c);
  }
  for (int b = m->nbody - 1; b >= 1; --b) {
    const int parent = m->body_parentid[b];
    if (parent > 0) {
      sub_mass_[parent] += sub_mass_[b];
      sub_first_.col(parent) += sub_first_.col(b);
      sub_inertia_[parent] += sub_inertia_[b];
    }
  }

  // Column j of A_G: the momentum of the subtree moved by DoF j at unit speed. The DoF's motion
  // (cdof) is [ω; u] at O; the point of the subtree coinciding with G moves at w = u + ω × (G − O),
  // a body point at G + d moves at w + ω × d.
  for (int j = 0; j < m->nv; ++j) {
    const int b = m->dof_bodyid[j];
    const Eigen::Vector3d O = Vec3Map(d->subtree_com + 3 * m->body_rootid[b]);
    const Vec3Map omega(d->cdof + 6 * j), u(d->cdof + 6 * j + 3);
    const Eigen::Vector3d w = u + omega.cross(com_ - O);
    const Eigen::Vector3d F = sub_first_.col(b);
    A_G_.col(j).head<3>() = sub_mass_[b] * w + omega.cross(F);
    A_G_.col(j).tail<3>() = sub_inertia_[b] * omega + F.cross(w);
  }
  J_com_ = A_G_.topRows<3>() / mass;
  h_G_.noalias() = A_G_ * v_;
}

}  // namespace mocca::robot
