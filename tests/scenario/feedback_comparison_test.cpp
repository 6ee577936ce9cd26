// The PD-vs-LQR comparison's pieces: the matched PD (its CoM poles are the LQR's), the generated
// controller layouts, and the realised-minus-desired momentum rate that runs log.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/io/csv.hpp"
#include "mocca/io/json.hpp"
#include "mocca/robot/robot_model.hpp"
#include "mocca/scenario/feedback_comparison.hpp"
#include "mocca/scenario/metrics.hpp"
#include "mocca/scenario/scenario.hpp"
#include "mocca/wbc/controller.hpp"
#include "support/robots.hpp"

namespace {

namespace fs = std::filesystem;
using mocca::scenario::MatchedPd;

using mocca::test::humanoid;

mocca::feedback::LqrCost shippedCost() {
  return mocca::wbc::loadControllerDescription(mocca::sourceDir() / "controllers/default-lqr.yaml",
                                               humanoid())
      .lqr;
}

// The PD's CoM loop s² + kd s + kp has the LQR's CoM pair as roots, and the pair and the κ pole
// are poles of the full 9-state LQR loop (which decouples into the three subsystems).
TEST(MatchedPd, CoMPolesAreTheLqrs) {
  for (const auto& cost : {mocca::feedback::LqrCost{}, shippedCost()}) {
    const MatchedPd m = mocca::scenario::matchedPd(humanoid(), cost);
    EXPECT_LT(m.max_coupling, 1e-4);
    for (int a = 0; a < 3; ++a) {
      const auto& p = m.axis_poles[a];
      const std::complex<double> disc =
          std::sqrt(std::complex<double>(m.kd_com(a) * m.kd_com(a) - 4.0 * m.kp_com(a)));
      const std::complex<double> r1 = 0.5 * (-m.kd_com(a) + disc), r2 = 0.5 * (-m.kd_com(a) - disc);
      const double err = std::min(std::abs(r1 - p[0]) + std::abs(r2 - p[1]),
                                  std::abs(r1 - p[1]) + std::abs(r2 - p[0]));
      EXPECT_LT(err, 1e-6 * std::abs(p[0])) << "axis " << a;
      for (const auto& q : p) {
        EXPECT_LT(q.real(), -2.0);  // stable, Re ≤ −2 1/s
        double nearest = 1e9;
        for (const auto& l : m.lqr_poles) nearest = std::min(nearest, std::abs(l - q));
        EXPECT_LT(nearest, 1e-6 * std::abs(q)) << "axis " << a;
      }
    }
    // The model is symmetric in x and y up to the foot placement: similar horizontal gains.
    EXPECT_GT(m.kp_com(0), 0.0);
    EXPECT_GT(m.kd_com(0), 0.0);
    EXPECT_NEAR(m.kp_com(0), m.kp_com(1), 0.5 * m.kp_com(0));
  }
}

// The default LQR cost (q_com_velocity 10, forces as expensive as torques) gives an underdamped
// CoM pair, the matched PD then has kp = |λ|², kd = −2 Re λ.
TEST(MatchedPd, UnderdampedPairGivesModulusAndTwiceTheRealPart) {
  const MatchedPd m = mocca::scenario::matchedPd(humanoid(), mocca::feedback::LqrCost{});
  const auto& p = m.axis_poles[0];
  ASSERT_GT(std::abs(p[0].imag()), 1e-3);
  EXPECT_NEAR(m.kp_com(0), std::norm(p[0]), 1e-9 * std::norm(p[0]));
  EXPECT_NEAR(m.kd_com(0), -2.0 * p[0].real(), 1e-9);
  EXPECT_NEAR(m.kd_kappa(1), -p[2].real(), 1e-9);  // the x subsystem's κ is κ_y
}

YAML::Node momentumTask(const YAML::Node& doc, bool angular) {
  for (const auto& level : doc["levels"]) {
    for (const auto& t : level["tasks"]) {
      if (t["type"].as<std::string>() != "momentum") continue;
      const auto w = t["axis_weights"].as<std::vector<double>>();
      if ((angular ? w[3] : w[0]) > 0.0) return t;
    }
  }
  return YAML::Node();
}

fs::path tempDir(const std::string& name) {
  // Per process: other checkouts run this binary at the same time on the same machine.
  const fs::path d =
      fs::temp_directory_path() / ("mocca_cmp_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(ComparisonController, LayoutsAndLaws) {
  const fs::path dir = tempDir("ctrl");
  const MatchedPd m = mocca::scenario::matchedPd(humanoid(), shippedCost());
  const auto l3 = YAML::LoadFile(
      mocca::scenario::writeComparisonController(dir, "humanoid", "lqr", "level3", m).string());
  int momentum_tasks = 0;
  for (const auto& level : l3["levels"]) {
    for (const auto& t : level["tasks"])
      momentum_tasks += t["type"].as<std::string>() == "momentum";
  }
  EXPECT_EQ(momentum_tasks, 1);
  EXPECT_EQ(momentumTask(l3, true)["axis_weights"].as<std::vector<double>>(),
            std::vector<double>(6, 1.0));
  EXPECT_EQ(l3["momentum_feedback"]["type"].as<std::string>(), "lqr");
  const fs::path pdm =
      mocca::scenario::writeComparisonController(dir, "humanoid", "pd_matched", "default", m);
  const auto desc = mocca::wbc::loadControllerDescription(pdm, humanoid());
  EXPECT_DOUBLE_EQ(desc.kp_com(0), m.kp_com(0));
  EXPECT_DOUBLE_EQ(desc.kd_com(1), m.kd_com(1));
  EXPECT_DOUBLE_EQ(desc.kp_com(2), 40.0);  // the shipped vertical gain
  const auto dflt = YAML::LoadFile(pdm.string());
  // The shipped layout keeps controllers/default.yaml's κ̇ weights at level 4.
  const auto shipped = YAML::LoadFile((mocca::sourceDir() / "controllers/default.yaml").string());
  EXPECT_EQ(momentumTask(dflt, true)["axis_weights"].as<std::vector<double>>(),
            momentumTask(shipped, true)["axis_weights"].as<std::vector<double>>());
  // Every generated description loads.
  for (const char* law : {"pd", "pd_matched", "lqr"}) {
    for (const char* layout : {"default", "level3"}) {
      EXPECT_NO_THROW(mocca::wbc::loadControllerDescription(
          mocca::scenario::writeComparisonController(dir, "humanoid", law, layout, m), humanoid()));
    }
  }
}

// The realised rate (Σ G_i λ_i + [m g; 0]) meets the desired one exactly on the rows of the
// momentum task's level 3 (the linear rows by default; all six in the paper's layout), so the
// logged difference is zero there up to the solver's rounding; the κ̇ rows at level 4, weighted
// against the posture, are not met exactly. A wrong wrench map (frames, moment arms) would show
// as a large linear error.
TEST(MomentumRateError, ZeroOnTheRowsOfLevelThree) {
  const fs::path dir = tempDir("rate");
  const MatchedPd m = mocca::scenario::matchedPd(humanoid(), shippedCost());
  const double mg = humanoid().totalMass() * 9.81;
  double angular_default = 0.0;
  for (const char* layout : {"default", "level3"}) {
    auto spec = mocca::scenario::loadScenario(mocca::sourceDir() / "scenarios/push.yaml");
    spec.duration_s = 1.3;  // through the push at 1.0–1.1 s
    spec.wbc_description =
        mocca::scenario::writeComparisonController(dir, "humanoid", "lqr", layout, m);
    const auto r = mocca::scenario::run(
        spec, {.out_dir = dir / layout, .video = false, .progress = false, .plots = false});
    // 0.2 s after the pulse the push kind's rest criterion cannot hold yet: the run must not
    // fall, nor fall back.
    ASSERT_FALSE(r.metrics.fell);
    EXPECT_EQ(r.metrics.fallback_ticks, 0);
    EXPECT_LT(r.metrics.max_linear_rate_error_n, 1e-6 * mg) << layout;
    if (std::string(layout) == "level3") {
      EXPECT_LT(r.metrics.max_angular_rate_error_nm, 1e-6 * mg) << layout;
    } else {
      angular_default = r.metrics.max_angular_rate_error_nm;
    }
    EXPECT_TRUE(r.json.contains("rms_angular_rate_error_nm"));
    const auto log = mocca::io::readCsv(dir / layout / "log.csv");
    EXPECT_TRUE(log.indexOf("kdot_error_y_nm").has_value());
    EXPECT_TRUE(log.indexOf("ldot_error_x_n").has_value());
  }
  EXPECT_GT(angular_default, 1e-3 * mg);  // level 4 trades κ̇ against the posture
}

// The metric: RMS and max of the norms of the linear and angular parts, over the ticks.
TEST(MomentumRateError, MetricsRmsAndMax) {
  mocca::scenario::MetricsSetup s;
  s.weight_n = 700.0;
  s.duration_s = 0.002;
  s.controller_report = true;
  s.torque_limits_nm = Eigen::VectorXd::Ones(1);
  mocca::scenario::RunMetrics metrics(s);
  auto rec = mocca::scenario::TickRecord::sized(0, 1);
  rec.base_z_m = 1.0;
  const double lin[2] = {3.0, 4.0}, ang[2] = {0.0, 2.0};
  for (int k = 0; k < 2; ++k) {
    rec.t_s = 0.001 * k;
    rec.momentum_rate_error << lin[k], 0, 0, 0, ang[k], 0;
    metrics.observe(rec);
  }
  const auto f = metrics.figures();
  EXPECT_NEAR(f.rms_linear_rate_error_n, std::sqrt((9.0 + 16.0) / 2.0), 1e-12);
  EXPECT_DOUBLE_EQ(f.max_linear_rate_error_n, 4.0);
  EXPECT_NEAR(f.rms_angular_rate_error_nm, std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(f.max_angular_rate_error_nm, 2.0);
}

}  // namespace

namespace {

// The whole pipeline at its smallest (one direction, one bisection, the shipped layout, the
// humanoid): every job runs in the pool, and the summary has every case and law, the acceptance
// of the LQR against both PDs, and the files it names.
TEST(CompareFeedback, SmallestRunWritesEverySummaryPart) {
  const fs::path dir = tempDir("pipeline");
  mocca::scenario::FeedbackComparisonOptions o;
  o.out_dir = dir;
  o.robots = {"humanoid"};
  o.layouts = {"default"};
  o.directions = 1;
  o.bisections = 1;
  o.progress = false;
  const auto s = mocca::scenario::compareFeedback(o);
  EXPECT_EQ(s["failed_jobs"].get<int>(), 0);
  ASSERT_EQ(s["cases"].size(), 2u);  // double, single
  for (const auto& c : s["cases"]) {
    ASSERT_EQ(c["acceptance"].size(), 2u);
    for (const char* law : {"pd", "pd_matched", "lqr"}) {
      const auto& l = c["laws"][law];
      ASSERT_FALSE(l["sweep_pelvis"].is_null()) << law;
      ASSERT_FALSE(l["sweep_torso"].is_null()) << law;
      ASSERT_FALSE(l["half_bound"].is_null()) << law;
      EXPECT_TRUE(l["half_bound"]["directions"][0]["survived"].get<bool>()) << law;
      EXPECT_GT(mocca::io::toDouble(l["half_bound"]["directions"][0]["peak_com_deviation_m"]), 0.0);
    }
  }
  for (const char* f : {"summary.json", "summary.md", "matched_pd.json",
                        "humanoid-default-double-sweep.csv", "humanoid-default-single-half.csv"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  EXPECT_THROW(
      {
        auto bad = o;
        bad.robots = {"atlas"};
        mocca::scenario::compareFeedback(bad);
      },
      mocca::InputError);
}

// --supports and --laws take only the names the comparison knows (checked before any run).
TEST(CompareFeedback, UnknownSupportOrLawIsAnInputError) {
  mocca::scenario::FeedbackComparisonOptions o;
  o.out_dir = tempDir("names");
  o.robots = {"humanoid"};
  o.layouts = {"default"};
  o.progress = false;
  auto bad_support = o;
  bad_support.supports = {"double", "triple"};
  EXPECT_THROW(mocca::scenario::compareFeedback(bad_support), mocca::InputError);
  auto bad_law = o;
  bad_law.laws = {"lqr", "mpc"};
  EXPECT_THROW(mocca::scenario::compareFeedback(bad_law), mocca::InputError);
}

}  // namespace
