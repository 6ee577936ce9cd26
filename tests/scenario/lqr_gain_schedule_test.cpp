// K(t) of the time-varying LQR over the stepping-stones plan on the humanoid
// (scenario::lqrGainSchedule, writeGainSchedule): the table's K_W and CoM → κ̇ map against
// central differences of the law itself, the sign of the CoM → angular-momentum coupling in
// double support, and the CSV's columns and rows.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "mocca/common/paths.hpp"
#include "mocca/feedback/lqr.hpp"
#include "mocca/io/csv.hpp"
#include "mocca/scenario/feedback_comparison.hpp"
#include "mocca/wbc/controller.hpp"
#include "support/robots.hpp"

namespace {

namespace fs = std::filesystem;
using mocca::scenario::GainSchedule;
using mocca::scenario::PlannedScenario;

mocca::feedback::LqrCost shippedCost() {
  return mocca::wbc::loadControllerDescription(mocca::sourceDir() / "controllers/default-lqr.yaml",
                                               mocca::test::humanoid())
      .lqr;
}

const PlannedScenario& stones() {
  static const PlannedScenario p =
      mocca::scenario::planScenario(mocca::sourceDir() / "scenarios/stepping-stones.yaml");
  return p;
}

const GainSchedule& schedule() {
  static const GainSchedule s =
      mocca::scenario::lqrGainSchedule(stones().trajectory, shippedCost(), stones().effectors);
  return s;
}

// The sample index of time t (10 ms grid).
std::size_t at(double t) { return static_cast<std::size_t>(std::lround(t / 0.01)); }

// The law at x = x* + dx with the contacts measured where they were planned.
mocca::feedback::FeedbackOutput lawAt(const mocca::feedback::TimeVaryingLqr& lqr, double t,
                                      const mocca::feedback::Vector9& dx) {
  const auto& traj = stones().trajectory;
  mocca::feedback::MomentumReference ref;
  ref.state = traj.state(t);
  std::array<mocca::feedback::ContactMeasurement, mocca::feedback::kMaxContacts> meas{};
  const auto& phases = traj.phases();
  for (std::size_t j = 0; j < phases.size(); ++j) {
    if (t < phases[j].t_start || t > phases[j].t_end) continue;
    ref.wrench_C[phases[j].effector] = traj.wrench(static_cast<int>(j), t);
    meas[phases[j].effector] = {true, phases[j].surface};
  }
  mocca::centroidal::MomentumState x = ref.state;
  x.r += dx.head<3>();
  x.l += dx.segment<3>(3);
  x.kappa += dx.tail<3>();
  mocca::feedback::FeedbackOutput out;
  lqr.evaluate(t, x, ref, meas, &out);
  return out;
}

// The total wrench about r* of the law's preferred wrenches.
mocca::feedback::Vector6 totalWrench(const mocca::feedback::FeedbackOutput& out, double t) {
  const auto& traj = stones().trajectory;
  const Eigen::Vector3d r = traj.state(t).r;
  mocca::feedback::Vector6 W = mocca::feedback::Vector6::Zero();
  for (const auto& ph : traj.phases()) {
    if (t < ph.t_start || t > ph.t_end) continue;
    W += mocca::feedback::wrenchMap(ph.surface.p_WC, ph.surface.R_WC, r) *
         out.preferred[ph.effector];
  }
  return W;
}

// K_W and ∂κ̇_des/∂r in the table are the law's own: central differences of evaluate() (the
// total wrench of its preferred wrenches about r*, and its desired rate about the measured CoM),
// in double support, on one foot and in a ramp.
TEST(LqrGainSchedule, MatchesTheLawByCentralDifferences) {
  const GainSchedule& s = schedule();
  const mocca::feedback::TimeVaryingLqr lqr(stones().trajectory, shippedCost());
  const std::array<double, 9> step = {1e-4, 1e-4, 1e-4, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2};
  int single = 0, both = 0;
  for (double t : {1.0, 3.5, 4.0, 5.0, 8.3, 12.0}) {
    const std::size_t k = at(t);
    ASSERT_LT(k, s.t.size());
    (s.active_contacts[k] == 2 ? both : single) += 1;
    Eigen::Matrix<double, 6, 9> K_fd;
    Eigen::Matrix3d N_fd;
    for (int j = 0; j < 9; ++j) {
      mocca::feedback::Vector9 e = mocca::feedback::Vector9::Zero();
      e(j) = step[j];
      const auto plus = lawAt(lqr, s.t[k], e), minus = lawAt(lqr, s.t[k], -e);
      K_fd.col(j) = -(totalWrench(plus, s.t[k]) - totalWrench(minus, s.t[k])) / (2.0 * step[j]);
      if (j < 3) {
        N_fd.col(j) =
            (plus.momentum_rate.tail<3>() - minus.momentum_rate.tail<3>()) / (2.0 * step[j]);
      }
    }
    EXPECT_LT((K_fd - s.K_W[k]).norm(), 1e-6 * s.K_W[k].norm() + 1e-6) << "t = " << t;
    EXPECT_LT((N_fd - s.com_to_kappa_rate[k]).norm(), 1e-4 * s.com_to_kappa_rate[k].norm())
        << "t = " << t;
  }
  EXPECT_GT(single, 0);
  EXPECT_GT(both, 0);
}

// The sign (docs/controller.md "Coupling sign"): ∂κ̇/∂r = [F*]× with F* ≈ m|g| ẑ, so a forward
// CoM error δr_x > 0 gives gravity a moment +m|g| δr_x about the displaced CoM (κ̇_y > 0: the body
// would pitch forward), and a CoM to the left (δr_y > 0) gives κ̇_x < 0. The LQR pushes the CoM
// back with a force at the soles, h below the CoM, whose moment about the CoM has the same sign:
// the law asks for κ̇_y > 0 (more than m|g| per metre) on δr_x > 0 and κ̇_x < 0 on δr_y > 0.
TEST(LqrGainSchedule, CoMToAngularMomentumSignInDoubleSupport) {
  const GainSchedule& s = schedule();
  const double mg = s.mass * 9.81;
  int checked = 0;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    // The first double support, both feet carrying at least 30 %.
    if (s.t[k] > 3.0 || s.active_contacts[k] != 2 || s.load[k].minCoeff() < 0.3) continue;
    ++checked;
    const Eigen::Matrix3d& N = s.com_to_kappa_rate[k];
    EXPECT_GT(-s.K_W[k](4, 0), 0.0) << "t = " << s.t[k];  // the feedback torque T_y ← r_x
    EXPECT_LT(-s.K_W[k](3, 1), 0.0) << "t = " << s.t[k];  // T_x ← r_y
    EXPECT_GT(N(1, 0), mg) << "t = " << s.t[k];
    EXPECT_LT(N(0, 1), -mg) << "t = " << s.t[k];
  }
  EXPECT_GT(checked, 100);
}

// The CSV: the named columns, one row per 10 ms of the plan, the values of the schedule.
TEST(LqrGainSchedule, CsvHasTheColumnsAndRows) {
  const GainSchedule& s = schedule();
  const fs::path dir =
      fs::temp_directory_path() / ("mocca_gain_schedule_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  mocca::scenario::writeGainSchedule(s, dir / "gains.csv", {}, "");
  const mocca::io::CsvTable csv = mocca::io::readCsv(dir / "gains.csv");
  const auto names = mocca::scenario::gainScheduleColumns(s.effectors);
  EXPECT_EQ(csv.names, names);
  EXPECT_EQ(csv.names.size(), 2u + s.effectors.size() + 54u + 9u + 4u);
  const double T = stones().trajectory.duration();
  EXPECT_EQ(csv.numRows(), static_cast<std::size_t>(std::floor(T / 0.01 + 1e-9)) + 1);
  EXPECT_NEAR(csv.column("t_s").back(), T, 0.01);
  const std::size_t k = at(1.0);
  EXPECT_NEAR(csv.column("kw_ty_rx")[k], s.K_W[k](4, 0), 1e-8 * std::abs(s.K_W[k](4, 0)));
  EXPECT_NEAR(csv.column("kdot_y_rx_nm_per_m")[k], s.com_to_kappa_rate[k](1, 0),
              1e-8 * std::abs(s.com_to_kappa_rate[k](1, 0)));
  EXPECT_NEAR(csv.column("fb_ty_rx_nm_per_m")[k], -s.K_W[k](4, 0), 1e-8 * std::abs(s.K_W[k](4, 0)));
  EXPECT_NEAR(csv.column("load_left_foot")[k] + csv.column("load_right_foot")[k], 1.0, 0.05);
  fs::remove_all(dir);
}

}  // namespace
