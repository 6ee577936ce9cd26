// The load-weighted force regularisation (ForceRegularisationTask::load_weighting): its rows,
// the closed form of the distribution it gives (a moment beyond the preferred wrenches shared in
// proportion to the soles' planned loads: equal CoP shifts), checked against an independent
// equality-constrained least squares (KKT) on the controller's own solution, and its keys.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/common/skew.hpp"
#include "mocca/wbc/controller.hpp"
#include "support/robots.hpp"
#include "support/temp.hpp"
#include "support/throws.hpp"

namespace {

namespace fs = std::filesystem;
using mocca::test::humanoid;
using mocca::wbc::Vector6;
using mocca::wbc::WholeBodyController;

// controllers/default.yaml with the regularisation's load weighting set to `on`.
mocca::wbc::ControllerDescription withLoadWeighting(bool on) {
  auto d = mocca::wbc::loadControllerDescription(
      mocca::sourceDir() / "controllers" / "default.yaml", humanoid());
  int n = 0;
  for (auto& level : d.levels)
    for (auto& t : level.tasks)
      if (t.type == "force_regularisation") {
        t.load_weighting = on;
        ++n;
      }
  EXPECT_EQ(n, 1);
  return d;
}

double weight() { return humanoid().totalMass() * 9.81; }

// Both soles active, preferred wrenches at their centres with loads f0, f1 (the sole frames of
// the nominal stance are level).
mocca::wbc::References preferredLoads(const WholeBodyController& ctrl, double f0, double f1) {
  auto refs = ctrl.makeReferences();
  const double loads[2] = {f0, f1};
  for (int c = 0; c < 2; ++c) {
    refs.contacts[c].has_preferred = true;
    refs.contacts[c].preferred.setZero();
    refs.contacts[c].preferred[2] = loads[c];
  }
  return refs;
}

TEST(ForceRegularisation, LoadWeightingScalesTangentialAndTorqueRowsByTheRootOfShareOverLoad) {
  const auto& model = humanoid();
  WholeBodyController ctrl(model, withLoadWeighting(true));
  const Eigen::VectorXd& q = model.nominalConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  const double s = weight() / 2;  // the share of two active contacts
  // Contact 0 at 1.6 s, contact 1 at 0.01 s (below the 0.05 s floor), with a preferred torque.
  auto refs = preferredLoads(ctrl, 1.6 * s, 0.01 * s);
  refs.contacts[1].preferred[3] = 0.2;
  ctrl.update(q, v, refs);
  ASSERT_TRUE(ctrl.report().ok) << ctrl.report().reason;
  const auto& L = ctrl.problem().levels.back();
  ASSERT_EQ(L.A.rows(), 12);
  const int nv = model.nv();
  const double scale[2] = {std::sqrt(1.0 / 1.6), std::sqrt(1.0 / 0.05)};
  for (int c = 0; c < 2; ++c) {
    for (int i = 0; i < 6; ++i) {
      const double expect = i == 2 ? 1.0 : scale[c];
      EXPECT_NEAR(L.A(6 * c + i, nv + 6 * c + i), expect, 1e-12) << c << " " << i;
      EXPECT_NEAR(L.b[6 * c + i], expect * refs.contacts[c].preferred[i], 1e-12) << c << " " << i;
    }
    // Only the diagonal: no row couples two entries of λ, nor λ and v̇.
    EXPECT_EQ((L.A.row(6 * c).array() != 0.0).count(), 1);
  }
  // No preferred wrench: the even split is the load, scale 1 (the unweighted rows).
  refs.contacts[0].has_preferred = refs.contacts[1].has_preferred = false;
  ctrl.update(q, v, refs);
  ASSERT_TRUE(ctrl.report().ok) << ctrl.report().reason;
  for (int r = 0; r < 12; ++r) EXPECT_EQ(ctrl.problem().levels.back().A(r, nv + r), 1.0);
  // One contact inactive: the other is the only one, its share m g; the inactive rows stay 1.
  refs = preferredLoads(ctrl, 0.5 * weight(), 0.0);
  refs.contacts[1].active = false;
  refs.contacts[1].has_preferred = false;
  ctrl.update(q, v, refs);
  ASSERT_TRUE(ctrl.report().ok) << ctrl.report().reason;
  const auto& L1 = ctrl.problem().levels.back();
  EXPECT_NEAR(L1.A(3, nv + 3), std::sqrt(2.0), 1e-12);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(L1.A(6 + i, nv + 6 + i), 1.0);
}

// The regularisation is the last level: within the wrenches that keep the total wrench about the
// CoM (what the levels above fix) it minimises Σ_c ‖D_c (λ_c − λ*_c)‖². Solved here as a KKT
// system from the controller's own total wrench, it must give the controller's λ; and with level
// soles of one orientation the torque rows give Δτ_c = (f_c / s) μ_τ, so Δτ_0 / f_0 = Δτ_1 / f_1
// (the CoPs move alike), where the unweighted rows give Δτ_0 = Δτ_1.
struct Split {
  Vector6 d0, d1;  // λ_c − λ*_c
  double kkt_error = 0.0;
};

// A hierarchy whose only trade-off is the regularisation's: dynamics; contacts and cones; the
// whole momentum rate; the force regularisation. The momentum level then fixes the total wrench
// to ḣ_des exactly, whatever the preferred set's own moment.
mocca::wbc::ControllerDescription momentumThenRegularisation(bool load_weighting) {
  const std::string text = std::string("name: t\ncontacts: [left_foot, right_foot]\nlevels:\n") +
                           "  - {name: dynamics, tasks: [{type: newton_euler}]}\n" +
                           "  - {name: contacts, tasks: [{type: contact}, {type: wrench_cone}]}\n" +
                           "  - {name: momentum, tasks: [{type: momentum}]}\n" +
                           "  - {name: reg, tasks: [{type: force_regularisation, load_weighting: " +
                           (load_weighting ? "true" : "false") + "}]}\n";
  return mocca::wbc::loadControllerDescription(
      mocca::test::writeYaml(load_weighting ? "weighted" : "plain", text), humanoid());
}

Split solveAndCheck(bool load_weighting, double f0, double f1) {
  const auto& model = humanoid();
  WholeBodyController ctrl(model, momentumThenRegularisation(load_weighting));
  const Eigen::VectorXd& q = model.nominalConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  auto refs = preferredLoads(ctrl, f0, f1);
  ctrl.update(q, v, refs);  // for the model data at (q, v)
  const auto& d = ctrl.data();
  // The map of λ to the total wrench about the CoM (the momentum task's columns).
  Eigen::Matrix<double, 6, 12> X = Eigen::Matrix<double, 6, 12>::Zero();
  for (int c = 0; c < 2; ++c) {
    const int f = ctrl.contacts()[c].frame;
    const Eigen::Matrix3d& R = d.rotation(f);
    X.block<3, 3>(0, 6 * c) = R;
    X.block<3, 3>(3, 6 * c) = mocca::skew(d.position(f) - d.com()) * R;
    X.block<3, 3>(3, 6 * c + 3) = R;
  }
  Eigen::Matrix<double, 12, 1> pref = Eigen::Matrix<double, 12, 1>::Zero();
  const double loads[2] = {f0, f1};
  for (int c = 0; c < 2; ++c) pref[6 * c + 2] = loads[c];
  // The rate the preferred wrenches give, plus a moment beyond it, κ̇ += (3, −2, 0.5) N·m (small
  // enough for every CoP to stay inside its sole: no cone row active).
  refs.momentum_rate = X * pref;
  refs.momentum_rate.head<3>() += humanoid().totalMass() * humanoid().gravity();
  refs.momentum_rate.tail<3>() += Eigen::Vector3d(3.0, -2.0, 0.5);
  ctrl.update(q, v, refs);
  EXPECT_TRUE(ctrl.report().ok) << ctrl.report().reason;
  const Eigen::VectorXd lambda = ctrl.solution().tail(12);
  const Eigen::Matrix<double, 6, 1> W = X * lambda;
  // Weights D_c² (the task's row scales squared).
  const double s = weight() / 2;
  Eigen::Matrix<double, 12, 1> w2 = Eigen::Matrix<double, 12, 1>::Ones();
  for (int c = 0; c < 2; ++c) {
    if (!load_weighting) continue;
    for (int i : {0, 1, 3, 4, 5}) w2[6 * c + i] = s / std::max(loads[c], 0.05 * s);
  }
  // KKT: [diag(w2) Xᵀ; X 0] [λ; μ] = [diag(w2) λ*; W].
  Eigen::Matrix<double, 18, 18> K = Eigen::Matrix<double, 18, 18>::Zero();
  K.topLeftCorner<12, 12>() = w2.asDiagonal();
  K.topRightCorner<12, 6>() = X.transpose();
  K.bottomLeftCorner<6, 12>() = X;
  Eigen::Matrix<double, 18, 1> rhs;
  rhs << w2.cwiseProduct(pref), W;
  const Eigen::Matrix<double, 18, 1> sol = K.fullPivLu().solve(rhs);
  Split out;
  out.kkt_error = (sol.head<12>() - lambda).cwiseAbs().maxCoeff();
  out.d0 = lambda.head<6>() - pref.head<6>();
  out.d1 = lambda.tail<6>() - pref.tail<6>();
  // The soles are level and alike in orientation (so that the closed form applies).
  const Eigen::Matrix3d R01 =
      d.rotation(ctrl.contacts()[0].frame).transpose() * d.rotation(ctrl.contacts()[1].frame);
  EXPECT_LT((R01 - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  return out;
}

TEST(ForceRegularisation, ControllerDistributionIsTheWeightedLeastSquaresOfAnIndependentKkt) {
  const double mg = weight();
  for (bool on : {false, true}) {
    const Split sp = solveAndCheck(on, 0.85 * mg, 0.15 * mg);
    // The controller's λ is the independent solution (to its solver's tolerance, in N and N·m).
    EXPECT_LT(sp.kkt_error, 1e-6 * mg) << on;
    const double f0 = 0.85 * mg, f1 = 0.15 * mg;
    for (int i : {3, 4}) {
      // The moment beyond the preferred wrenches is shared (it is not all on one sole).
      ASSERT_GT(std::abs(sp.d0[i]) + std::abs(sp.d1[i]), 0.1) << on << " " << i;
      if (on) {
        // Closed form: equal CoP shifts, Δτ_c ∝ f_c.
        EXPECT_NEAR(sp.d0[i] / f0, sp.d1[i] / f1, 1e-6 * std::abs(sp.d0[i] / f0)) << i;
        EXPECT_NEAR(sp.d0[i] / sp.d1[i], f0 / f1, 1e-5 * f0 / f1) << i;
      } else {
        // Unweighted: N·m alike, the light sole takes the same torque as the loaded one.
        EXPECT_NEAR(sp.d0[i], sp.d1[i], 1e-6 * std::abs(sp.d0[i])) << i;
      }
    }
  }
}

TEST(ForceRegularisation, LightSoleCopMovesLessWithLoadWeighting) {
  const double mg = weight();
  const double f1 = 0.1 * mg;
  const Split off = solveAndCheck(false, 0.9 * mg, f1);
  const Split on = solveAndCheck(true, 0.9 * mg, f1);
  // The light sole's CoP deviation |Δτ| / f_z: by the closed form 1/n_active of the moment
  // unweighted, f_1/Σf weighted: 5 times smaller here (0.1 against 0.5).
  for (int i : {3, 4}) {
    const double d_off = std::abs(off.d1[i]) / f1, d_on = std::abs(on.d1[i]) / f1;
    EXPECT_LT(d_on, 0.3 * d_off) << i;
  }
}

// The description is rejected with an InputError naming the file and containing `fragment`.
void expectBad(const std::string& name, const std::string& text, const std::string& fragment) {
  const fs::path p = mocca::test::writeYaml(name, text);
  EXPECT_THROW_WITH(mocca::wbc::loadControllerDescription(p, humanoid()), mocca::InputError,
                    p.string().c_str(), fragment.c_str());
}

TEST(ForceRegularisation, DescriptionKeys) {
  const std::string head =
      "name: t\ncontacts: [left_foot, right_foot]\nlevels:\n  - name: a\n    tasks:\n";
  expectBad("lw_other", head + "      - type: posture\n        load_weighting: true\n",
            "load_weighting is a force_regularisation key");
  expectBad("lw_bool", head + "      - type: force_regularisation\n        load_weighting: 3\n",
            "levels[0].tasks[0].load_weighting");
  expectBad("ml_other", head + "      - type: posture\n        min_load_fraction: 0.1\n",
            "min_load_fraction is a force_regularisation key");
  expectBad("ml_zero", head + "      - type: force_regularisation\n        min_load_fraction: 0\n",
            "levels[0].tasks[0].min_load_fraction");
  expectBad("ml_big", head + "      - type: force_regularisation\n        min_load_fraction: 1.5\n",
            "in (0, 1]");
  const fs::path p = mocca::test::writeYaml(
      "ok", head + "      - type: force_regularisation\n        load_weighting: true\n" +
                "        min_load_fraction: 0.2\n");
  const auto d = mocca::wbc::loadControllerDescription(p, humanoid());
  EXPECT_TRUE(d.levels[0].tasks[0].load_weighting);
  EXPECT_EQ(d.levels[0].tasks[0].min_load_fraction, 0.2);
  // The shipped defaults weight by load; without the key the rows are unweighted.
  for (const char* name : {"default", "default-lqr"}) {
    const auto shipped = mocca::wbc::loadControllerDescription(
        mocca::sourceDir() / "controllers" / (std::string(name) + ".yaml"), humanoid());
    EXPECT_TRUE(shipped.levels.back().tasks.back().load_weighting) << name;
  }
  const fs::path plain =
      mocca::test::writeYaml("plain", head + "      - type: force_regularisation\n");
  EXPECT_FALSE(
      mocca::wbc::loadControllerDescription(plain, humanoid()).levels[0].tasks[0].load_weighting);
}

}  // namespace
