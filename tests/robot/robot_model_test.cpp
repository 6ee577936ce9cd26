// RobotModel and RobotData against finite differences, MuJoCo's own quantities and its forward
// dynamics, on every robot under test, from reproducible random states.
//
// Tolerances. Central differences with step ε = 1e-6 have truncation error O(ε²·|f'''|) ≈ 1e-12
// and round-off O(1e-16·|f|/ε) ≈ 1e-10·|f|; quantities here are O(1–100), so a test bound of
// 1e-6 relative to the largest entry of the compared quantity leaves two orders of margin while
// still catching any missing term (a wrong term is O(1) relative). Identities that MuJoCo
// evaluates with the same arithmetic (momentum, dynamics) are checked to 1e-9 relative.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>
#include <memory>

#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"
#include "support/robots.hpp"

namespace {

using mocca::robot::RobotData;
using mocca::robot::RobotModel;

constexpr double kEps = 1e-6;
constexpr int kStates = 5;

double relErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(1.0, std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()));
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

class RobotModelTest : public ::testing::TestWithParam<std::string> {
 protected:
  // TALOS's meshes take ~0.4 s to load: each robot is loaded once for the whole suite.
  void SetUp() override {
    static std::map<std::string, std::unique_ptr<RobotModel>> cache;
    auto& slot = cache[GetParam()];
    if (!slot)
      slot = std::make_unique<RobotModel>(RobotModel::fromYaml(mocca::test::robotYaml(GetParam())));
    model_ = slot.get();
  }
  const RobotModel* model_ = nullptr;
};

TEST_P(RobotModelTest, FrameJacobiansMatchFiniteDifferences) {
  RobotData data(*model_), plus(*model_), minus(*model_);
  std::mt19937 rng(1);
  const int nv = model_->nv();
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd q, v;
    mocca::test::randomState(*model_, rng, &q, &v);
    data.update(q, v);
    for (std::size_t f = 0; f < model_->frames().size(); ++f) {
      Eigen::MatrixXd J_fd(6, nv);
      for (int i = 0; i < nv; ++i) {
        const Eigen::VectorXd e = Eigen::VectorXd::Unit(nv, i);
        plus.update(model_->integrate(q, e, kEps), v);
        minus.update(model_->integrate(q, e, -kEps), v);
        J_fd.col(i).head<3>() = (plus.position(f) - minus.position(f)) / (2 * kEps);
        // World-aligned angular velocity: R(+ε) = exp([ω]ε) R(0).
        J_fd.col(i).tail<3>() =
            rotationLog(plus.rotation(f) * minus.rotation(f).transpose()) / (2 * kEps);
      }
      EXPECT_LT(relErr(data.jacobian(f), J_fd), 1e-6)
          << GetParam() << " frame " << model_->frames()[f].name << " state " << s;
    }
  }
}

TEST_P(RobotModelTest, FrameDriftMatchesFiniteDifferenceOfJv) {
  RobotData data(*model_), plus(*model_), minus(*model_);
  std::mt19937 rng(2);
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd q, v;
    mocca::test::randomState(*model_, rng, &q, &v);
    data.update(q, v);
    // Along the motion q(t) = q ⊕ v t with v held constant, d/dt (J v) = J̇ v.
    plus.update(model_->integrate(q, v, kEps), v);
    minus.update(model_->integrate(q, v, -kEps), v);
    for (std::size_t f = 0; f < model_->frames().size(); ++f) {
      const Eigen::VectorXd fd = (plus.jacobian(f) * v - minus.jacobian(f) * v) / (2 * kEps);
      EXPECT_LT(relErr(data.drift(f), fd), 1e-6)
          << GetParam() << " frame " << model_->frames()[f].name << " state " << s << "\nanalytic "
          << data.drift(f).transpose() << "\nfd       " << fd.transpose();
    }
  }
}

TEST_P(RobotModelTest, DriftAgreesWithMujocoObjectAccelerationAtSites) {
  // An independent evaluation for frames that are MuJoCo sites: MuJoCo's own body accelerations
  // (mj_rnePostConstraint with qacc = 0, which carry a −g offset) through mj_objectAcceleration.
  RobotData data(*model_);
  std::mt19937 rng(3);
  const mjModel* m = model_->mj();
  mjData* d = mj_makeData(m);
  int checked = 0;
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd q, v;
    mocca::test::randomState(*model_, rng, &q, &v);
    data.update(q, v);
    mju_copy(d->qpos, q.data(), m->nq);
    mju_copy(d->qvel, v.data(), m->nv);
    mj_fwdPosition(m, d);
    mj_fwdVelocity(m, d);
    mju_zero(d->qacc, m->nv);
    mj_rnePostConstraint(m, d);
    for (std::size_t i = 0; i < model_->description().feet.size(); ++i) {
      const auto& foot = model_->description().feet[i];
      if (foot.frame.kind != mocca::robot::FrameRef::Kind::kSite || !foot.offset.isZero()) continue;
      const int site = mj_name2id(m, mjOBJ_SITE, foot.frame.name.c_str());
      mjtNum acc[6];
      mj_objectAcceleration(m, d, mjOBJ_SITE, site, acc, 0);
      Eigen::Matrix<double, 6, 1> expected;
      expected << Eigen::Map<Eigen::Vector3d>(acc + 3) + model_->gravity(),
          Eigen::Map<Eigen::Vector3d>(acc);
      EXPECT_LT(relErr(data.drift(model_->feet()[i]), expected), 1e-9) << foot.name;
      ++checked;
    }
  }
  mj_deleteData(d);
  if (checked == 0) GTEST_SKIP() << "no foot of " << GetParam() << " is a plain site";
}

TEST_P(RobotModelTest, CentroidalMomentumMatchesMujocoSubtreeMomentum) {
  RobotData data(*model_);
  std::mt19937 rng(4);
  const mjModel* m = model_->mj();
  mjData* d = mj_makeData(m);
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd q, v;
    mocca::test::randomState(*model_, rng, &q, &v);
    data.update(q, v);
    mju_copy(d->qpos, q.data(), m->nq);
    mju_copy(d->qvel, v.data(), m->nv);
    mj_forward(m, d);
    mj_subtreeVel(m, d);
    Eigen::Matrix<double, 6, 1> expected;
    expected << model_->totalMass() * Eigen::Map<Eigen::Vector3d>(d->subtree_linvel),
        Eigen::Map<Eigen::Vector3d>(d->subtree_angmom);
    EXPECT_LT(relErr(data.centroidalMomentum(), expected), 1e-9) << GetParam() << " state " << s;
    EXPECT_LT(relErr(data.com(), Eigen::Map<Eigen::Vector3d>(d->subtree_com)), 1e-12);
  }
  mj_deleteData(d);
}

TEST_P(RobotModelTest, ComJacobianAndCentroidalDriftMatchFiniteDifferences) {
  RobotData data(*model_), plus(*model_), minus(*model_);
  std::mt19937 rng(5);
  const int nv = model_->nv();
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd q, v;
    mocca::test::randomState(*model_, rng, &q, &v);
    data.update(q, v);
    Eigen::MatrixXd J_fd(3, nv);
    for (int i = 0; i < nv; ++i) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(nv, i);
      plus.update(model_->integrate(q, e, kEps), v);
      minus.update(model_->integrate(q, e, -kEps), v);
      J_fd.col(i) = (plus.com() - minus.com()) / (2 * kEps);
    }
    EXPECT_LT(relErr(data.comJacobian(), J_fd), 1e-6) << GetParam() << " state " << s;

    plus.update(model_->integrate(q, v, kEps), v);
    minus.update(model_->integrate(q, v, -kEps), v);
    const Eigen::VectorXd fd =
        (plus.centroidalMomentumMatrix() * v - minus.centroidalMomentumMatrix() * v) / (2 * kEps);
    EXPECT_LT(relErr(data.centroidalDrift(), fd), 1e-6)
        << GetParam() << " state " << s << "\nanalytic " << data.centroidalDrift().transpose()
        << "\nfd       " << fd.transpose();
  }
}

TEST_P(RobotModelTest, EquationsOfMotionMatchMujocoForwardDynamics) {
  // M v̇ + h = Sᵀτ + J_Fᵀ w + qfrc_constraint, with random motor torques τ and a random wrench w
  // applied through xfrc_applied at a foot body; MuJoCo's forward dynamics gives v̇. Constraint
  // forces (joint limits, the full model's equality constraints) are included as MuJoCo reports.
  RobotData data(*model_);
  std::mt19937 rng(6);
  std::normal_distribution<double> n(0.0, 1.0);
  const mjModel* m = model_->mj();
  mjData* d = mj_makeData(m);
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd q, v;
    mocca::test::randomState(*model_, rng, &q, &v);
    data.update(q, v);
    mju_copy(d->qpos, q.data(), m->nq);
    mju_copy(d->qvel, v.data(), m->nv);
    Eigen::VectorXd tau(model_->na());
    for (int i = 0; i < model_->na(); ++i) {
      tau[i] = 0.3 * model_->torqueLimits()[i] * std::clamp(n(rng), -1.0, 1.0);
      d->ctrl[model_->actuatorIds()[i]] = tau[i] / model_->actuatorGears()[i];
    }
    const int foot = model_->feet()[0];
    const int body = model_->frames()[foot].body;
    Eigen::Matrix<double, 6, 1> w;  // [f; τ] at the body's CoM (xfrc_applied's convention)
    for (int k = 0; k < 6; ++k) w[k] = 50.0 * n(rng);
    mju_zero(d->xfrc_applied, 6 * m->nbody);
    mju_copy(d->xfrc_applied + 6 * body, w.data(), 6);
    mj_forward(m, d);
    // The same wrench at the foot frame's origin p: torque + (c − p) × f.
    const Eigen::Vector3d c = Eigen::Map<Eigen::Vector3d>(d->xipos + 3 * body);
    Eigen::Matrix<double, 6, 1> w_F;
    w_F << w.head<3>(), w.tail<3>() + (c - data.position(foot)).cross(w.head<3>());
    const Eigen::VectorXd vdot = Eigen::Map<Eigen::VectorXd>(d->qacc, m->nv);
    const Eigen::VectorXd lhs = data.massMatrix() * vdot + data.nonlinearEffects();
    const Eigen::VectorXd rhs = model_->selection().transpose() * tau +
                                data.jacobian(foot).transpose() * w_F +
                                Eigen::Map<Eigen::VectorXd>(d->qfrc_constraint, m->nv);
    EXPECT_LT(relErr(lhs, rhs), 1e-9) << GetParam() << " state " << s;
  }
  mj_deleteData(d);
}

TEST_P(RobotModelTest, MassMatrixIsSymmetricPositiveDefinite) {
  RobotData data(*model_);
  std::mt19937 rng(7);
  Eigen::VectorXd q, v;
  mocca::test::randomState(*model_, rng, &q, &v);
  data.update(q, v);
  const Eigen::MatrixXd& M = data.massMatrix();
  EXPECT_LT(relErr(M, M.transpose()), 1e-14);
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  EXPECT_EQ(llt.info(), Eigen::Success);
  // The top-left 3×3 block is the total mass times identity (free joint, world-frame linear v).
  EXPECT_LT(relErr(M.topLeftCorner<3, 3>(), model_->totalMass() * Eigen::Matrix3d::Identity()),
            1e-12);
}

TEST_P(RobotModelTest, IntegrateAndDifferenceAreInverse) {
  std::mt19937 rng(8);
  Eigen::VectorXd q, v;
  mocca::test::randomState(*model_, rng, &q, &v);
  const Eigen::VectorXd q1 = model_->integrate(q, v, 0.01);
  EXPECT_LT(relErr(model_->difference(q, q1, 0.01), v), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Robots, RobotModelTest,
                         ::testing::ValuesIn(mocca::test::robotsUnderTest()),
                         [](const auto& info) { return info.param; });

}  // namespace
