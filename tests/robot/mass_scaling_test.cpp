// robot::scaleMasses: the total mass a RobotModel reports, the CoM (a closed form from the bodies'
// own masses and CoMs), the mass matrix (linear in the masses), and bad input.

#include "mocca/robot/mass_scaling.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "mocca/common/error.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"
#include "support/robots.hpp"

namespace mocca::robot {
namespace {

std::shared_ptr<mjModel> copyOf(const RobotModel& m) {
  return std::shared_ptr<mjModel>(mj_copyModel(nullptr, m.mj()), mj_deleteModel);
}

TEST(MassScaling, UniformScaleScalesMassAndMassMatrixButNotTheCom) {
  for (const auto& name : test::robotsUnderTest()) {
    SCOPED_TRACE(name);
    const RobotModel truth = RobotModel::fromYaml(test::robotYaml(name));
    auto m = copyOf(truth);
    scaleMasses(m.get(), 0.95, {}, "f.yaml", "perturbations");
    const RobotModel scaled(truth.description(), m);
    EXPECT_NEAR(scaled.totalMass(), 0.95 * truth.totalMass(), 1e-9 * truth.totalMass());
    RobotData a(truth), b(scaled);
    const Eigen::VectorXd& q = truth.nominalConfiguration();
    const Eigen::VectorXd v = Eigen::VectorXd::Zero(truth.nv());
    a.update(q, v);
    b.update(q, v);
    EXPECT_LT((a.com() - b.com()).norm(), 1e-12);
    // Armature (rotor inertia) does not scale with the links: compare without it.
    Eigen::MatrixXd Ma = a.massMatrix(), Mb = b.massMatrix();
    for (int i = 0; i < truth.nv(); ++i) {
      Ma(i, i) -= truth.mj()->dof_armature[i];
      Mb(i, i) -= truth.mj()->dof_armature[i];
    }
    EXPECT_LT((Mb - 0.95 * Ma).norm(), 1e-9 * Ma.norm());
  }
}

TEST(MassScaling, OneBodyMovesTheComByItsShare) {
  const RobotModel truth = RobotModel::fromYaml(test::robotYaml("humanoid"));
  auto m = copyOf(truth);
  scaleMasses(m.get(), 1.0, {{"torso", 1.05}}, "f.yaml", "perturbations.bodies");
  const RobotModel scaled(truth.description(), m);
  const int torso = mj_name2id(truth.mj(), mjOBJ_BODY, "torso");
  const double m_torso = truth.mj()->body_mass[torso];
  ASSERT_GT(m_torso, 1.0);
  EXPECT_NEAR(scaled.totalMass(), truth.totalMass() + 0.05 * m_torso, 1e-9);
  RobotData a(truth), b(scaled);
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(truth.nv());
  a.update(truth.nominalConfiguration(), v);
  b.update(truth.nominalConfiguration(), v);
  // r' = (M r + 0.05 m_t c_t) / (M + 0.05 m_t), c_t the torso's CoM (MuJoCo's xipos).
  const Eigen::Vector3d c_t = Eigen::Map<const Eigen::Vector3d>(a.mj()->xipos + 3 * torso);
  const Eigen::Vector3d expected =
      (truth.totalMass() * a.com() + 0.05 * m_torso * c_t) / (truth.totalMass() + 0.05 * m_torso);
  EXPECT_LT((b.com() - expected).norm(), 1e-12);
  EXPECT_GT((b.com() - a.com()).norm(), 1e-5);  // it did move
}

TEST(MassScaling, BadFactorsAndUnknownBodiesAreInputErrors) {
  const RobotModel truth = RobotModel::fromYaml(test::robotYaml("humanoid"));
  auto m = copyOf(truth);
  try {
    scaleMasses(m.get(), 1.0, {{"tosro", 1.05}}, "f.yaml", "perturbations.bodies");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "f.yaml");
    EXPECT_EQ(e.field(), "perturbations.bodies.tosro");
    EXPECT_NE(e.message().find("torso"), std::string::npos) << e.message();  // the names listed
  }
  EXPECT_THROW(scaleMasses(m.get(), 0.0, {}, "f.yaml", "s"), InputError);
  EXPECT_THROW(scaleMasses(m.get(), 1.0, {{"torso", -1.0}}, "f.yaml", "s"), InputError);
  // Nothing was scaled by the failed calls.
  EXPECT_EQ(m->body_mass[1], truth.mj()->body_mass[1]);
}

}  // namespace
}  // namespace mocca::robot
