// MomentumTask's posture return and swing damping (issue 21 item 5): the angular rows' target and
// columns against the centroidal momentum computed independently by RobotData at other velocities
// (the CMM's columns as finite differences of κ in v), and the description keys.

#include <gtest/gtest.h>

#include "support/temp.hpp"

#include <random>

#include "mocca/common/error.hpp"
#include "mocca/wbc/controller.hpp"
#include "support/robots.hpp"

namespace {

using mocca::robot::RobotData;
using mocca::test::humanoid;

struct Fixture {
  const mocca::robot::RobotModel& model = humanoid();
  RobotData data{model};
  std::vector<mocca::wbc::ContactState> contacts = std::vector<mocca::wbc::ContactState>(2);
  mocca::wbc::References refs;
  mocca::wbc::Context ctx;
  Eigen::VectorXd q, v;

  Fixture() {
    q = model.nominalConfiguration();
    v = Eigen::VectorXd::Zero(model.nv());
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 0.2);
    for (int a = 0; a < model.na(); ++a) q[model.actuatedQposIndices()[a]] += 0.5 * n(rng);
    for (int i = 0; i < model.nv(); ++i) v[i] = n(rng);
    data.update(q, v);
    contacts[0].frame = model.feet()[0];  // left_foot: stance
    contacts[1].frame = model.feet()[1];  // right_foot: swinging
    refs.contacts.resize(2);
    refs.contacts[0].active = true;
    refs.contacts[1].active = false;
    refs.contacts[1].has_swing = true;
    refs.q_posture = Eigen::VectorXd::Zero(model.na());
    for (int a = 0; a < model.na(); ++a)
      refs.q_posture[a] = model.nominalConfiguration()[model.actuatedQposIndices()[a]];
    refs.momentum_rate << 1.0, -2.0, 3.0, 0.4, -0.5, 0.6;
    ctx.model = &model;
    ctx.data = &data;
    ctx.refs = &refs;
    ctx.contacts = &contacts;
    ctx.nv = model.nv();
    ctx.nlambda = 12;
  }

  void rows(const mocca::wbc::MomentumTask& task, Eigen::MatrixXd* A, Eigen::VectorXd* b) {
    A->setZero(6, model.nv() + 12);
    b->setZero(6);
    task.equalities(ctx, A->block(0, 0, 6, A->cols()), b->segment(0, 6));
  }

  // κ [N·m·s] at (q, w), computed by RobotData (its own update, not the task's A_G).
  Eigen::Vector3d kappa(const Eigen::VectorXd& w) {
    RobotData d(model);
    d.update(q, w);
    return d.centroidalMomentum().tail<3>();
  }

  bool isLeg(int a, const std::string& side) const {
    const std::string& n = model.actuatedJointNames()[a];
    return n.rfind(side, 0) == 0 &&
           (n.find("hip") != std::string::npos || n.find("knee") != std::string::npos ||
            n.find("ankle") != std::string::npos);
  }
};

// posture_return: the angular target gains k_r κ(Δq on the free joints) − d_r κ(v on the free
// joints): the angular momentum that moving the free joints back to their posture would have.
// The legs (stance and swing) do not count; the linear rows and every column are unchanged.
TEST(MomentumReturn, PostureReturnTargetsTheMomentumOfTheFreeJointsReturning) {
  Fixture f;
  const auto& model = f.model;
  mocca::wbc::MomentumTask plain, ret;
  ret.posture_return = 25.0;
  ret.posture_return_damping = 6.0;
  Eigen::MatrixXd A0, A1;
  Eigen::VectorXd b0, b1;
  f.rows(plain, &A0, &b0);
  f.rows(ret, &A1, &b1);
  EXPECT_EQ((A1 - A0).norm(), 0.0);
  EXPECT_EQ((b1.head<3>() - b0.head<3>()).norm(), 0.0);
  Eigen::VectorXd w_err = Eigen::VectorXd::Zero(model.nv()), w_v = w_err;
  int free = 0;
  for (int a = 0; a < model.na(); ++a) {
    const bool leg = f.isLeg(a, "left_") || f.isLeg(a, "right_");
    EXPECT_EQ(mocca::wbc::onConstrainedChain(f.ctx, a), leg) << model.actuatedJointNames()[a];
    if (leg) continue;
    ++free;
    const int i = model.actuatedDofs()[a];
    w_err[i] = f.refs.q_posture[a] - f.q[model.actuatedQposIndices()[a]];
    w_v[i] = f.v[i];
  }
  ASSERT_EQ(free, model.na() - 12);
  const Eigen::Vector3d expected = 25.0 * f.kappa(w_err) - 6.0 * f.kappa(w_v);
  ASSERT_GT(expected.norm(), 1e-3);  // the check is not vacuous
  EXPECT_LT((b1.tail<3>() - b0.tail<3>() - expected).norm(), 1e-9 * (1.0 + expected.norm()));
  // A leg's posture error changes nothing.
  for (int a = 0; a < model.na(); ++a)
    if (f.isLeg(a, "right_") || f.isLeg(a, "left_")) f.refs.q_posture[a] += 0.3;
  Eigen::VectorXd b2;
  f.rows(ret, &A1, &b2);
  EXPECT_EQ((b2 - b1).norm(), 0.0);
}

// swing_damping: the angular rows' swing-leg columns are −∂κ/∂v_i (finite differences of κ,
// computed by RobotData), the other v̇ columns stay zero, and the target gains K_s κ(v on the
// swing leg's joints). No swing reference: nothing changes.
TEST(MomentumReturn, SwingDampingLeavesTheSwingLegsMomentumOut) {
  Fixture f;
  const auto& model = f.model;
  mocca::wbc::MomentumTask plain, swing;
  swing.swing_damping = 4.0;
  Eigen::MatrixXd A0, A1;
  Eigen::VectorXd b0, b1;
  f.rows(plain, &A0, &b0);
  f.rows(swing, &A1, &b1);
  EXPECT_EQ((A1.topRows<3>() - A0.topRows<3>()).norm(), 0.0);
  EXPECT_EQ((A1.rightCols(12) - A0.rightCols(12)).norm(), 0.0);
  const double eps = 1e-6;
  const Eigen::Vector3d k0 = f.kappa(f.v);
  Eigen::VectorXd w_swing = Eigen::VectorXd::Zero(model.nv());
  int swinging = 0;
  for (int a = 0; a < model.na(); ++a) {
    const int i = model.actuatedDofs()[a];
    const bool on = f.isLeg(a, "right_");
    EXPECT_EQ(mocca::wbc::onSwingChain(f.ctx, a), on) << model.actuatedJointNames()[a];
    if (!on) {
      EXPECT_EQ((A1.block<3, 1>(3, i).norm()), 0.0) << model.actuatedJointNames()[a];
      continue;
    }
    ++swinging;
    w_swing[i] = f.v[i];
    Eigen::VectorXd vp = f.v;
    vp[i] += eps;
    const Eigen::Vector3d dk = (f.kappa(vp) - k0) / eps;  // κ is linear in v: exact up to rounding
    ASSERT_GT(dk.norm(), 1e-4);
    EXPECT_LT((A1.block<3, 1>(3, i) + dk).norm(), 1e-6 * (1.0 + dk.norm()))
        << model.actuatedJointNames()[a];
  }
  EXPECT_EQ(swinging, 6);
  const Eigen::Vector3d expected = 4.0 * f.kappa(w_swing);
  EXPECT_LT((b1.tail<3>() - b0.tail<3>() - expected).norm(), 1e-9 * (1.0 + expected.norm()));
  // Without a swing reference the right leg is not swinging: the rows are the plain ones.
  f.refs.contacts[1].has_swing = false;
  f.rows(plain, &A0, &b0);
  f.rows(swing, &A1, &b1);
  EXPECT_EQ((A1 - A0).norm(), 0.0);
  EXPECT_EQ((b1 - b0).norm(), 0.0);
}

// The keys belong to the momentum task and take non-negative numbers; a file that sets them
// builds a task that has them.
TEST(MomentumReturn, DescriptionKeys) {
  const auto& model = humanoid();
  const std::string head =
      "name: t\ncontacts: [left_foot, right_foot]\nlevels:\n  - name: a\n"
      "    tasks:\n";
  auto load = [&](const std::string& name, const std::string& text) {
    return mocca::wbc::loadControllerDescription(mocca::test::writeYaml(name, head + text), model);
  };
  const auto d = load("good",
                      "      - type: momentum\n        posture_return: 25\n"
                      "        posture_return_damping: 6\n        swing_damping: 4\n");
  EXPECT_EQ(d.levels[0].tasks[0].posture_return, 25.0);
  EXPECT_EQ(d.levels[0].tasks[0].posture_return_damping, 6.0);
  EXPECT_EQ(d.levels[0].tasks[0].swing_damping, 4.0);
  for (const std::string key : {"posture_return", "posture_return_damping", "swing_damping"}) {
    try {
      load("wrong_task_" + key, "      - type: posture\n        " + key + ": 1\n");
      ADD_FAILURE() << key << " accepted on a posture task";
    } catch (const mocca::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("a momentum task key"), std::string::npos) << e.what();
    }
    try {
      load("negative_" + key, "      - type: momentum\n        " + key + ": -1\n");
      ADD_FAILURE() << key << " accepted negative";
    } catch (const mocca::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
