// The time-varying LQR's gains along a plan (mocca/scenario/feedback_comparison.hpp,
// GainSchedule): K_W(t) and the law's CoM → κ̇ map, as a CSV and a PNG (issue 20 item 8).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/common/error.hpp"
#include "mocca/common/skew.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/io/csv.hpp"
#include "mocca/io/plot.hpp"
#include "mocca/robot/description.hpp"
#include "mocca/scenario/feedback_comparison.hpp"
#include "mocca/scenario/scenario.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

namespace {

const std::array<const char*, 6> kRows = {"fx", "fy", "fz", "tx", "ty", "tz"};
const std::array<const char*, 9> kCols = {"rx", "ry", "rz", "lx", "ly", "lz", "kx", "ky", "kz"};
const std::array<const char*, 3> kAxes = {"x", "y", "z"};

std::string kwColumn(int i, int j) { return std::string("kw_") + kRows[i] + "_" + kCols[j]; }
std::string rateColumn(int a, int b) {
  return std::string("kdot_") + kAxes[a] + "_r" + kAxes[b] + "_nm_per_m";
}

}  // namespace

GainSchedule lqrGainSchedule(const centroidal::MomentumTrajectory& trajectory,
                             const feedback::LqrCost& cost, std::vector<std::string> effectors,
                             double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("lqrGainSchedule: dt must be > 0");
  const feedback::TimeVaryingLqr lqr(trajectory, cost);
  GainSchedule s;
  s.mass = trajectory.mass();
  s.effectors = std::move(effectors);
  s.switch_times = lqr.switchTimes();
  const auto& phases = trajectory.phases();
  const int n_eff = static_cast<int>(s.effectors.size());
  for (const auto& ph : phases) {
    if (ph.effector >= n_eff)
      throw std::invalid_argument("lqrGainSchedule: too few effector names");
  }
  const double g = trajectory.gravity().norm();
  const int n = static_cast<int>(std::floor(trajectory.duration() / dt + 1e-9)) + 1;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    feedback::MomentumReference ref;
    ref.state = trajectory.state(t);
    Eigen::VectorXd load = Eigen::VectorXd::Zero(n_eff);
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < phases.size(); ++j) {
      const auto& ph = phases[j];
      if (t < ph.t_start || t > ph.t_end) continue;
      const feedback::Vector6 w = trajectory.wrench(static_cast<int>(j), t);
      ref.wrench_C[ph.effector] = w;
      load(ph.effector) = w(2) / (s.mass * g);
      F += ph.surface.R_WC * w.head<3>();
    }
    const feedback::LawGains lg = lqr.gains(t, ref);
    // K_W = m M̃ Y: the per-contact feedback m diag(w_inv) G*_iᵀ Y δx summed through G*_i.
    Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
    int active = 0;
    for (const auto& c : lg.contacts) {
      if (!c.active) continue;
      ++active;
      const Eigen::Matrix<double, 6, 6> G = feedback::wrenchMap(c.p_WC, c.R_WC, ref.state.r);
      M += G * c.w_inv.asDiagonal() * G.transpose();
    }
    const Eigen::Matrix<double, 6, 9> K_W = s.mass * M * lg.Y;
    s.t.push_back(t);
    s.load.push_back(load);
    s.K_W.push_back(K_W);
    s.com_to_kappa_rate.push_back(skew(F) - K_W.block<3, 3>(3, 0));
    s.active_contacts.push_back(active);
  }
  return s;
}

PlannedScenario planScenario(const fs::path& scenario_file) {
  const ScenarioSpec spec = loadScenario(scenario_file);
  if (!spec.plan_file) throw InputError(scenario_file.string(), "plan", "missing (no plan)");
  const robot::RobotModel model(robot::loadRobotDescription(spec.robot_file));
  const centroidal::RobotPlan rp =
      centroidal::planForRobot(contact::loadContactPlan(*spec.plan_file), model);
  const centroidal::PlanResult r = centroidal::planMomentum(rp.plan, rp.params);
  if (!r.success) {
    throw InputError(scenario_file.string(), "plan",
                     "the planner failed on " + spec.plan_file->string() + ": " +
                         centroidal::toString(r.status));
  }
  PlannedScenario p;
  for (const auto& e : rp.plan.effectors) p.effectors.push_back(e.name);
  p.trajectory = r.trajectory;
  p.plan_file = *spec.plan_file;
  return p;
}

std::vector<std::string> gainScheduleColumns(const std::vector<std::string>& effectors) {
  std::vector<std::string> c = {"t_s", "active_contacts"};
  for (const auto& e : effectors) c.push_back("load_" + e);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 9; ++j) c.push_back(kwColumn(i, j));
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) c.push_back(rateColumn(a, b));
  }
  // The plotted feedback torque per CoM error, −K_W[T, r] (x, y).
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      c.push_back(std::string("fb_t") + kAxes[a] + "_r" + kAxes[b] + "_nm_per_m");
    }
  }
  return c;
}

void writeGainSchedule(const GainSchedule& s, const fs::path& csv, const fs::path& png,
                       const std::string& title) {
  {
    io::CsvWriter w(csv, gainScheduleColumns(s.effectors));
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      w.add(s.t[k]);
      w.add(static_cast<double>(s.active_contacts[k]));
      for (int e = 0; e < s.load[k].size(); ++e) w.add(s.load[k](e));
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 9; ++j) w.add(s.K_W[k](i, j));
      }
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) w.add(s.com_to_kappa_rate[k](a, b));
      }
      for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) w.add(-s.K_W[k](3 + a, b));
      }
      w.endRow();
    }
    w.close();
  }
  if (png.empty()) return;
  io::MultiPlotSpec mp;
  mp.title = title;
  mp.panel_height_px = 280;
  mp.decimate = false;  // ≈ 1,600 rows
  io::PlotPanel fb{
      "LQR feedback torque about the CoM per CoM error, -(G K)[T, r]",
      {"fb_ty_rx_nm_per_m", "fb_tx_ry_nm_per_m", "fb_tx_rx_nm_per_m", "fb_ty_ry_nm_per_m"},
      "[N·m/m]",
      {"T_y <- r_x", "T_x <- r_y", "T_x <- r_x", "T_y <- r_y"}};
  io::PlotPanel net{
      "desired angular-momentum rate per CoM error, [F*]x - (G K)[T, r]",
      {"kdot_y_rx_nm_per_m", "kdot_x_ry_nm_per_m", "kdot_x_rx_nm_per_m", "kdot_y_ry_nm_per_m"},
      "[N·m/m]",
      {"kdot_y <- r_x", "kdot_x <- r_y", "kdot_x <- r_x", "kdot_y <- r_y"}};
  io::PlotPanel loads{"contact phases: planned load f*_z / (m g)", {}, "[-]", {}};
  for (const auto& e : s.effectors) {
    loads.y_columns.push_back("load_" + e);
    loads.legend.push_back(e);
  }
  mp.panels = {fb, net, loads};
  io::plotCsvPanels(csv, png, mp);
}

}  // namespace mocca::scenario
