// Typed run metrics on synthetic ticks (no simulation): every figure against the value the ticks
// were built to give, the JSON keys that depend on the run's kind, the sweep's survival test, and
// the log schema's columns against the values written under them.

#include <gtest/gtest.h>

#include "support/temp.hpp"

#include <cmath>
#include <numbers>

#include "mocca/io/csv.hpp"
#include "mocca/scenario/log_schema.hpp"
#include "mocca/scenario/metrics.hpp"
#include "mocca/scenario/scenario.hpp"

namespace {

using mocca::scenario::MetricsSetup;
using mocca::scenario::RunFigures;
using mocca::scenario::RunMetrics;
using mocca::scenario::TickRecord;

constexpr double kDt = 0.01;
constexpr double kWeight = 500.0;
constexpr double kBaseZ = 1.0;

// Two feet (0: y = +0.1, 1: y = −0.1), half-extents 0.1 × 0.05, friction 0.8, two joints with
// torque limits 100 and 50; one push from 1.0 to 1.1 s; 3 s.
MetricsSetup setup(bool controller = true, bool single_leg = false) {
  MetricsSetup s;
  s.weight_n = kWeight;
  s.duration_s = 3.0;
  s.fall_height_fraction = 0.75;
  s.com0_m = Eigen::Vector3d(0.0, 0.0, 0.9);
  s.base_z0_m = kBaseZ;
  for (double y : {0.1, -0.1}) {
    s.feet.push_back({.name = y > 0 ? "left" : "right",
                      .half_extents_m = Eigen::Vector2d(0.1, 0.05),
                      .friction = 0.8,
                      .p0_WS = Eigen::Vector3d(0.0, y, 0.0),
                      .R0_WS = Eigen::Matrix3d::Identity()});
  }
  s.torque_limits_nm = Eigen::Vector2d(100.0, 50.0);
  s.pushes.push_back({.body = "base",
                      .direction = Eigen::Vector3d::UnitX(),
                      .start_s = 1.0,
                      .duration_s = 0.1,
                      .impulse_ns = 10.0});
  s.controller_report = controller;
  s.single_leg = single_leg;
  if (single_leg) {
    s.swing_foot = 1;
    s.swing_lifted_s = 0.5;
  }
  s.expected_ticks = 301;
  return s;
}

// A quiet tick at time t: the CoM at rest at com0, both feet at their initial poses carrying half
// the weight each with the CoP at the sole centre, zero momentum and torques.
TickRecord quiet(const MetricsSetup& s, double t) {
  TickRecord r = TickRecord::sized(2, 2);
  r.t_s = t;
  r.com_m = s.com0_m;
  r.com_ref_m = s.com0_m;
  r.base_z_m = kBaseZ;
  for (int i = 0; i < 2; ++i) {
    r.feet[i].p_WS = s.feet[i].p0_WS;
    r.feet[i].R_WS = s.feet[i].R0_WS;
    r.feet[i].wrench[2] = kWeight / 2;
    r.feet[i].contacts = 4;
  }
  return r;
}

// Feeds 3 s of ticks, `edit` changing each before it is observed.
template <class F>
RunFigures feed(RunMetrics& m, F edit) {
  for (int k = 0; k <= 300; ++k) {
    TickRecord r = quiet(m.setup(), k * kDt);
    edit(k, r);
    m.observe(r);
  }
  return m.figures();
}

Eigen::Matrix3d rotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }

TEST(RunMetrics, QuietRunHasNothingToReport) {
  RunMetrics m(setup());
  const RunFigures f = feed(m, [](int, TickRecord&) {});
  EXPECT_TRUE(f.success());
  EXPECT_EQ(f.status(), "ok");
  EXPECT_TRUE(std::isnan(f.fall_time_s));
  EXPECT_EQ(f.max_com_deviation_m, 0.0);
  EXPECT_EQ(f.max_foot_slip_m, 0.0);
  EXPECT_EQ(f.max_foot_rotation_rad, 0.0);
  EXPECT_EQ(f.max_friction_ratio, 0.0);
  EXPECT_EQ(f.min_cop_margin_m, 0.05);  // the CoP at the centre of a 0.1 × 0.05 sole
  EXPECT_EQ(f.chatter_events, 0);
  EXPECT_EQ(f.fallback_ticks, 0);
  EXPECT_EQ(f.min_base_height_m, kBaseZ);
  EXPECT_EQ(f.solve_time.n, 301u);
  ASSERT_EQ(f.pushes.size(), 1u);
  EXPECT_EQ(f.pushes[0].peak_linear_momentum_ns, 0.0);
  EXPECT_EQ(f.pushes[0].peak_angular_momentum_nms, 0.0);
  // No tick above 10 % of a zero peak: no settling time.
  EXPECT_TRUE(std::isnan(f.pushes[0].settling_time_s));
}

TEST(RunMetrics, ComDeviationAndRecoveryTime) {
  // The CoM swings out along y up to 3 cm after the push, is back within 5 mm from 1.6 s, and
  // ends 2 mm off.
  RunMetrics m(setup());
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    const double t = r.t_s;
    double dy = 0.0;
    if (k >= 100 && k <= 160) dy = 0.03 * std::sin(std::numbers::pi * (t - 1.0) / 0.6);
    if (k > 160) dy = 0.002;
    r.com_m.y() += dy;
  });
  EXPECT_NEAR(f.max_com_deviation_m, 0.03, 1e-15);
  EXPECT_NEAR(f.final_com_deviation_m, 0.002, 1e-15);
  // The last tick above 5 mm: sin(π (t − 1) / 0.6) > 1/6 up to t = 1.6 − 0.6 asin(1/6) / π.
  const double t_last =
      std::floor((1.6 - 0.6 * std::asin(1.0 / 6.0) / std::numbers::pi) / kDt) * kDt;
  EXPECT_NEAR(f.recovery_time_s, t_last - 1.1, 1e-9);
  // The controller followed a reference at com0: the error is the deviation.
  EXPECT_NEAR(f.max_com_error_m, 0.03, 1e-15);
}

TEST(RunMetrics, SlipIsTangentialRelativeToTheSurfaceAndOnlyForFeetHeldDown) {
  RunMetrics m(setup());
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    // Foot 0 slides 2 mm forward and sinks 5 mm from 1 s on (sinking is not slip).
    if (k >= 100) r.feet[0].p_WS += Eigen::Vector3d(0.002, 0.0, -0.005);
    // Foot 1 rides a platform that has carried it 0.3 m sideways, with 1 mm of slip on top.
    r.feet[1].X_surface = Eigen::Translation3d(0.0, 0.3, 0.0) * Eigen::Isometry3d::Identity();
    r.feet[1].p_WS += Eigen::Vector3d(0.0, 0.3 + 0.001, 0.0);
    // From 2 s on foot 1 is released and lifted 20 cm forward: not slip.
    if (k >= 200) {
      r.feet[1].released = true;
      r.feet[1].p_WS.x() += 0.2;
    }
  });
  EXPECT_NEAR(f.max_foot_slip_m, 0.002, 1e-12);
}

TEST(RunMetrics, SlipInTheSoleFrameOnATiltedSole) {
  // A sole pitched 30° at rest slides 1 cm along its own x: slip 1 cm, not its horizontal part.
  MetricsSetup s = setup();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(std::numbers::pi / 6, Eigen::Vector3d::UnitY()).matrix();
  s.feet[0].R0_WS = R;
  RunMetrics m(s);
  const RunFigures f = feed(m, [&](int k, TickRecord& r) {
    r.feet[0].R_WS = R;
    if (k >= 50) r.feet[0].p_WS += R * Eigen::Vector3d(0.01, 0.0, 0.0);
  });
  EXPECT_NEAR(f.max_foot_slip_m, 0.01, 1e-12);
  EXPECT_NEAR(f.max_foot_rotation_rad, 0.0, 1e-12);
}

TEST(RunMetrics, FootRotationOverallAndPerPushWindow) {
  // Foot 0 rolls 0.04 rad before the push (0.2–0.3 s), foot 1 0.02 rad after it (1.5–1.6 s);
  // a released foot's 0.5 rad tilt at 2.5 s does not count.
  RunMetrics m(setup());
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    if (k >= 20 && k < 30) r.feet[0].R_WS = rotX(0.04);
    if (k >= 150 && k < 160) r.feet[1].R_WS = rotX(-0.02);
    if (k >= 250) {
      r.feet[1].released = true;
      r.feet[1].R_WS = rotX(0.5);
    }
  });
  EXPECT_NEAR(f.max_foot_rotation_rad, 0.04, 1e-12);
  ASSERT_EQ(f.pushes.size(), 1u);
  EXPECT_NEAR(f.pushes[0].max_foot_rotation_rad, 0.02, 1e-12);
}

TEST(RunMetrics, RotationRelativeToATiltingSurface) {
  // The board (and the sole on it) tilted by 0.1 rad: no rotation relative to the surface.
  RunMetrics m(setup());
  const RunFigures f = feed(m, [](int, TickRecord& r) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = rotX(0.1);
    r.feet[0].X_surface = X;
    r.feet[0].p_WS = X * r.feet[0].p_WS;
    r.feet[0].R_WS = rotX(0.1);
  });
  EXPECT_NEAR(f.max_foot_rotation_rad, 0.0, 1e-12);
  EXPECT_NEAR(f.max_foot_slip_m, 0.0, 1e-12);
}

TEST(RunMetrics, FrictionRatioAndCopOnLoadedFeetOnly) {
  RunMetrics m(setup());
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    // Foot 0: |f_t| / f_z = 0.5 (fx 150, fy 200 on 500 N) for 10 ticks, 0.9 (a violation of
    // μ = 0.8) for 3.
    if (k >= 10 && k < 20) {
      r.feet[0].wrench.head<3>() = Eigen::Vector3d(150.0, 200.0, 500.0);
    }
    if (k >= 30 && k < 33) r.feet[0].wrench.head<3>() = Eigen::Vector3d(0.0, 450.0, 500.0);
    // Foot 1: the CoP 2 cm beyond the sole's front edge (x = 0.12 > 0.1) for 4 ticks:
    // p_x = −τ_y / f_z.
    if (k >= 40 && k < 44) r.feet[1].wrench[4] = -0.12 * r.feet[1].wrench[2];
    // At t = 0 (before cop_margin_from_s, 10 ms) foot 0's CoP 3 cm out: the initial placement,
    // not judged.
    if (k == 0) r.feet[0].wrench[4] = -0.13 * r.feet[0].wrench[2];
    // Foot 1 unloaded (1 N < 0.5 % of 500 N) with a huge ratio and CoP: not judged (nor its
    // CoP margin: below 10 % of the weight).
    if (k >= 50 && k < 60) {
      r.feet[1].wrench.head<3>() = Eigen::Vector3d(1.0, 0.0, 1.0);
      r.feet[1].wrench[4] = -1.0;
    }
  });
  EXPECT_NEAR(f.max_friction_ratio, 0.9, 1e-12);
  EXPECT_EQ(f.friction_violations, 3);
  // The CoP margin: 2 cm outside the sole is a margin of −2 cm (foot 1); foot 0's CoP stays at
  // the centre, 5 cm from the side edges.
  EXPECT_NEAR(f.min_cop_margin_m, -0.02, 1e-12);
  EXPECT_NEAR(f.feet[1].min_cop_margin_m, -0.02, 1e-12);
  EXPECT_NEAR(f.feet[0].min_cop_margin_m, 0.05, 1e-12);
}

TEST(RunMetrics, PerPushPeakAndSettlingTime) {
  // |h_G| rises to 20 over the push and decays as 20 e^{−(t − 1.1)/0.1} after it: below 10 % of
  // the peak from t = 1.1 + 0.1 ln 10 on.
  RunMetrics m(setup());
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    const double t = k * kDt;
    if (k >= 100 && k <= 110) r.momentum[0] = 20.0 * (t - 1.0) / 0.1;
    if (k > 110) r.momentum[0] = 20.0 * std::exp(-(t - 1.1) / 0.1);
  });
  ASSERT_EQ(f.pushes.size(), 1u);
  const auto& p = f.pushes[0];
  EXPECT_NEAR(p.peak_linear_momentum_ns, 20.0, 1e-9);
  EXPECT_NEAR(f.max_linear_momentum_ns, 20.0, 1e-9);
  EXPECT_EQ(p.peak_angular_momentum_nms, 0.0);  // linear and angular in their own units
  // The first tick below 2: t ≥ 1.1 + 0.1 ln 10 = 1.3303 → 1.34 s.
  EXPECT_NEAR(p.settling_time_s, 1.34 - 1.1, 1e-9);
  EXPECT_EQ(p.push.body, "base");
  EXPECT_EQ(p.push.impulse_ns, 10.0);
}

TEST(RunMetrics, SettlingTimeIsNanWhenTheMomentumNeverSettles) {
  RunMetrics m(setup());
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    if (k >= 100) r.momentum[3] = 5.0;  // κ_x stays at the peak
  });
  EXPECT_NEAR(f.pushes[0].peak_angular_momentum_nms, 5.0, 1e-12);
  EXPECT_NEAR(f.max_angular_momentum_nms, 5.0, 1e-12);
  EXPECT_EQ(f.max_linear_momentum_ns, 0.0);
  EXPECT_TRUE(std::isnan(f.pushes[0].settling_time_s));
}

TEST(RunMetrics, ControllerFallbacksSlackTorquesAndTimings) {
  RunMetrics m(setup());
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    if (k == 7 || k == 8 || k == 200) r.controller_ok = false;
    if (k == 9) r.hard_slack = 0.25;
    r.tau_nm = Eigen::Vector2d(k == 50 ? -80.0 : 10.0, k == 60 ? 45.0 : 5.0);
    // The controller's ratio before clamping (τ itself stays inside the limits).
    r.torque_ratio_unclamped = k == 60 ? 1.3 : 0.2;
    r.torque_rows_at_limit = (k == 60 || k == 61) ? 1 : 0;
    r.solve_us = k;  // 0 … 300 µs
    r.tick_us = 2.0 * k;
  });
  EXPECT_EQ(f.fallback_ticks, 3);
  EXPECT_EQ(f.max_hard_slack, 0.25);
  EXPECT_NEAR(f.max_torque_ratio, 1.3, 1e-15);  // the report's, before clamping
  EXPECT_EQ(f.torque_saturation_ticks, 2);
  EXPECT_EQ(f.solve_time.n, 301u);
  EXPECT_EQ(f.solve_time.median_us, 150.0);
  EXPECT_EQ(f.solve_time.p99_us, 297.0);  // the entry at ⌊0.99 · 301⌋
  EXPECT_EQ(f.solve_time.max_us, 300.0);
  EXPECT_EQ(f.controller_tick.max_us, 600.0);
}

TEST(RunMetrics, FallByHeightOrByAnotherContact) {
  {
    RunMetrics m(setup());
    const RunFigures f = feed(m, [](int k, TickRecord& r) {
      if (k >= 150) r.base_z_m = 0.7;  // below 0.75 × 1.0
    });
    EXPECT_FALSE(f.success());
    EXPECT_EQ(f.status(), "failed: fell at 1.500 s");
    EXPECT_NEAR(f.fall_time_s, 1.5, 1e-12);
    EXPECT_EQ(f.min_base_height_m, 0.7);
  }
  {
    RunMetrics m(setup());
    const RunFigures f = feed(m, [](int k, TickRecord& r) {
      if (k == 42 || k == 100) r.other_contacts = k == 42 ? 1 : 3;
      if (k == 20) r.self_contacts = 2;
    });
    EXPECT_FALSE(f.success());
    EXPECT_NEAR(f.fall_time_s, 0.42, 1e-12);  // the first one
    EXPECT_EQ(f.max_other_contacts, 3);
    EXPECT_EQ(f.max_self_contacts, 2);
  }
}

TEST(RunMetrics, SingleLegSwingErrorsAndSwingFootContacts) {
  // The swing foot (1) is tracked from 0.3 s on with an error of 1 cm, 3 cm at 0.8 s (in the
  // 0.5 s before the push) and 4 cm at 1.5 s (after it); it touches at 0.4 s (before the lift
  // time, not counted) and for 5 ticks from 2 s.
  RunMetrics m(setup(true, true));
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    if (k >= 30) {
      r.swing_tracked = true;
      r.swing_error_m = k == 80 ? 0.03 : k == 150 ? 0.04 : 0.01;
      r.feet[1].released = true;
      r.feet[1].contacts = 0;
      r.feet[1].wrench.setZero();
    }
    if (k == 40 || (k >= 200 && k < 205)) r.feet[1].contacts = 1;
    if (k == 290) r.swing_error_m = 0.5;  // a tick outside the push's windows
  });
  EXPECT_EQ(f.swing_foot_contact_ticks, 5);
  EXPECT_NEAR(f.max_swing_error_m, 0.5, 1e-15);
  ASSERT_EQ(f.pushes.size(), 1u);
  // The per-push errors are those of the tick before each tick in the window (as the runner has
  // always measured them): the 3 cm at 0.80 s shows at 0.81 s, inside [0.5, 1.0).
  EXPECT_NEAR(f.pushes[0].swing_error_before_m, 0.03, 1e-15);
  EXPECT_NEAR(f.pushes[0].swing_error_after_m, 0.04, 1e-15);
}

TEST(RunMetrics, PerPushSwingErrorLagsOneTick) {
  // A 5 cm error at the last tick before the push (0.99 s) shows in the "after" window (1.00 s).
  RunMetrics m(setup(true, true));
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    r.swing_tracked = true;
    r.swing_error_m = k == 99 ? 0.05 : 0.01;
  });
  EXPECT_NEAR(f.pushes[0].swing_error_before_m, 0.01, 1e-15);
  EXPECT_NEAR(f.pushes[0].swing_error_after_m, 0.05, 1e-15);
}

TEST(RunMetrics, JsonKeysFollowTheRunsKind) {
  mocca::scenario::RunInfo info;
  info.scenario = "s";
  info.controller = "joint_pd";
  info.duration_s = 3.0;
  info.wall_time_s = 1.5;
  {
    RunMetrics m(setup(false, false));
    feed(m, [](int, TickRecord&) {});
    const auto j = m.toJson(info);
    EXPECT_FALSE(j.contains("fallback_ticks"));
    EXPECT_FALSE(j.contains("solve_time"));
    EXPECT_FALSE(j.contains("max_swing_error_m"));
    EXPECT_FALSE(j["pushes"][0].contains("swing_error_before_m"));
    EXPECT_EQ(j["real_time_factor"].get<double>(), 2.0);
    EXPECT_EQ(j["status"], "ok");
  }
  {
    RunMetrics m(setup(true, true));
    const RunFigures f = feed(m, [](int k, TickRecord& r) {
      if (k == 5) r.controller_ok = false;
      r.feet[0].wrench[0] = 100.0;
    });
    const auto j = m.toJson(info);
    EXPECT_EQ(j["fallback_ticks"].get<int>(), 1);
    EXPECT_EQ(j["solve_time"]["n"].get<int>(), 301);
    EXPECT_TRUE(j.contains("max_swing_error_m"));
    // Foot 1 touches throughout: the ticks from the lift time (0.5 s) on count.
    EXPECT_EQ(j["swing_foot_contact_ticks"].get<int>(), 251);
    EXPECT_TRUE(j["pushes"][0].contains("swing_error_after_m"));
    EXPECT_EQ(j["levels_at_end"], nlohmann::json::array());
    EXPECT_EQ(j["max_friction_ratio"].get<double>(), f.max_friction_ratio);
    EXPECT_NEAR(j["max_friction_ratio"].get<double>(), 100.0 / 250.0, 1e-15);
  }
}

TEST(RunMetrics, JointPdTorqueRatioFromTheCommand) {
  RunMetrics m(setup(false));
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    r.tau_nm = Eigen::Vector2d(k == 50 ? -80.0 : 10.0, k == 60 ? 49.6 : 5.0);
  });
  EXPECT_NEAR(f.max_torque_ratio, 49.6 / 50.0, 1e-15);  // 0.992 beats 80 / 100
  EXPECT_EQ(f.torque_saturation_ticks, 1);              // ≥ 0.99 of the limit
}

using mocca::scenario::Comparison;

TEST(RunMetrics, SuccessIsTheConjunctionOfTheCriteriaAndStatusNamesTheFailures) {
  MetricsSetup s = setup();
  s.criteria = {{"fell", Comparison::kLessEqual, 0.0},
                {"fallback_ticks", Comparison::kLessEqual, 0.0},
                {"foot_rotation_rad", Comparison::kLess, 0.05}};
  {
    RunMetrics m(s);
    const RunFigures f = feed(m, [](int, TickRecord&) {});
    EXPECT_TRUE(f.success());
    EXPECT_EQ(f.status(), "ok");
    ASSERT_EQ(f.criteria.size(), 3u);
    for (const auto& c : f.criteria) EXPECT_TRUE(c.pass) << c.criterion.name;
  }
  {
    RunMetrics m(s);
    const RunFigures f = feed(m, [](int k, TickRecord& r) {
      if (k == 7 || k == 8) {
        r.controller_ok = false;
        r.fallback_reason = k == 7 ? mocca::wbc::FallbackReason::kSolverFailed
                                   : mocca::wbc::FallbackReason::kHardViolated;
      }
    });
    EXPECT_FALSE(f.success());  // did not fall, but fell back
    EXPECT_EQ(f.status(), "failed: fallback_ticks = 2 (needs <= 0), first: solver failed");
    EXPECT_FALSE(f.criteria[1].pass);
    EXPECT_EQ(f.criteria[1].value, 2.0);
    mocca::scenario::RunInfo info;
    const auto j = mocca::scenario::metricsJson(f, info);
    EXPECT_EQ(j["criteria"][1]["name"], "fallback_ticks");
    EXPECT_EQ(j["criteria"][1]["comparison"], "<=");
    EXPECT_EQ(j["criteria"][1]["pass"], false);
    EXPECT_EQ(j["criteria"][2]["pass"], true);
    EXPECT_EQ(j["first_fallback_reason"], "solver failed");
    EXPECT_EQ(j["success"], false);
  }
  {
    // A sole rotated 0.05 rad fails "< 0.05" (strict).
    RunMetrics m(s);
    const RunFigures f = feed(m, [](int k, TickRecord& r) {
      if (k == 150) r.feet[0].R_WS = rotX(0.05);
    });
    EXPECT_FALSE(f.success());
    EXPECT_NE(f.status().find("foot_rotation_rad = 0.05 (needs < 0.05)"), std::string::npos)
        << f.status();
  }
}

TEST(RunMetrics, NanFailsEveryComparison) {
  for (const auto c : {Comparison::kLess, Comparison::kLessEqual, Comparison::kGreaterEqual})
    EXPECT_FALSE(mocca::scenario::passes(c, std::nan(""), 1.0));
}

TEST(RunMetrics, RestTimeAfterThePushInItsOwnUnits) {
  // m = 50 kg. At rest: |l|/m < 5 mm/s, |κ|/m < 0.005 m²/s, judged joint speeds < 0.05 rad/s.
  auto rest = [](auto edit) {
    MetricsSetup s = setup();
    s.mass_kg = 50.0;
    s.rest_judged = {true, false};  // joint 1 (say, a swing leg's) is not judged
    RunMetrics m(s);
    return feed(m, edit).rest_time_s;
  };
  // |l|/m = 6 mm/s until 2.0 s: at rest from 2.0 s, 0.9 s after the pulse's end (1.1 s).
  EXPECT_NEAR(rest([](int k, TickRecord& r) { r.momentum[0] = k < 200 ? 0.3 : 0.2; }), 0.9, 1e-9);
  // |κ|/m = 0.006 m²/s until 2.5 s.
  EXPECT_NEAR(rest([](int k, TickRecord& r) { r.momentum[5] = k < 250 ? 0.3 : 0.0; }), 1.4, 1e-9);
  // Joint 0 at 0.06 rad/s until 1.5 s; joint 1 (not judged) moves throughout.
  EXPECT_NEAR(rest([](int k, TickRecord& r) {
                r.v_actuated_rad_s = Eigen::Vector2d(k < 150 ? 0.06 : 0.0, 1.0);
              }),
              0.4, 1e-9);
  // Still moving at the end: NaN (fails rest_time_s <= 3).
  EXPECT_TRUE(std::isnan(rest([](int k, TickRecord& r) { r.momentum[0] = k < 300 ? 0.0 : 1.0; })));
  // At rest throughout: 0.
  EXPECT_EQ(rest([](int, TickRecord&) {}), 0.0);
}

TEST(RunMetrics, ChatterGapsAndTransitionsPerPlannedContact) {
  MetricsSetup s = setup();
  s.max_contact_gap_s = 0.025;  // 2.5 ticks of 10 ms
  RunMetrics m(s);
  const RunFigures f = feed(m, [](int k, TickRecord& r) {
    // Foot 0: a 2-tick gap (one lift-off and one touchdown: allowed once) and a 5-tick gap
    // (50 ms > 25 ms: a long gap, and one lift-off and one touchdown too many).
    if ((k >= 50 && k < 52) || (k >= 150 && k < 155)) r.feet[0].contacts = 0;
    // Foot 1 released from 2.5 s on: its contacts come and go unjudged.
    if (k >= 250) {
      r.feet[1].released = true;
      r.feet[1].contacts = k % 2;
    }
  });
  EXPECT_EQ(f.feet[0].planned_contacts, 1);
  EXPECT_EQ(f.feet[0].liftoffs, 2);
  EXPECT_EQ(f.feet[0].touchdowns, 2);
  EXPECT_EQ(f.feet[0].long_gaps, 1);
  EXPECT_NEAR(f.feet[0].max_contact_gap_s, 0.05, 1e-9);
  EXPECT_EQ(f.feet[1].liftoffs + f.feet[1].touchdowns, 0);
  EXPECT_EQ(f.chatter_events, 3);
}

TEST(RunMetrics, PostureErrorAtTheEndOverTheJudgedJoints) {
  MetricsSetup s = setup();
  s.joint_names = {"j0", "j1"};
  s.q_posture_rad = Eigen::Vector2d(0.1, -0.2);
  s.posture_judged = {true, false};
  {
    RunMetrics m(s);
    const RunFigures f = feed(m, [](int k, TickRecord& r) {
      // Joint 0 far off mid-run but back 0.03 rad off at the end; joint 1 (unjudged) 0.5 off.
      r.q_actuated_rad = Eigen::Vector2d(k == 100 ? 1.0 : 0.13, 0.3);
    });
    EXPECT_NEAR(f.posture_error_rad, 0.03, 1e-12);
    EXPECT_EQ(f.posture_worst_joint, "j0");
  }
  {
    // The reference measured at 1.0 s instead (single leg: the posture before the push).
    s.posture_reference_at_s = 1.0;
    RunMetrics m(s);
    const RunFigures f = feed(m, [](int k, TickRecord& r) {
      r.q_actuated_rad = Eigen::Vector2d(k < 100 ? 0.0 : k == 100 ? 0.4 : 0.42, 0.0);
    });
    EXPECT_NEAR(f.posture_error_rad, 0.02, 1e-12);
  }
}

TEST(RunMetrics, SweepTrialSurvivalIsTheRunsCriteria) {
  using mocca::scenario::sweepTrialSurvived;
  MetricsSetup s = setup();
  s.criteria = {{"fell", Comparison::kLessEqual, 0.0},
                {"foot_rotation_rad", Comparison::kLess, 0.05},
                {"swing_foot_contact_ticks", Comparison::kLessEqual, 0.0}};
  auto trial = [&](auto edit) {
    RunMetrics m(s);
    return sweepTrialSurvived(feed(m, edit));
  };
  EXPECT_TRUE(trial([](int, TickRecord&) {}));
  EXPECT_FALSE(trial([](int k, TickRecord& r) {
    if (k == 150) r.feet[0].R_WS = rotX(0.06);
  }));
  EXPECT_FALSE(trial([](int k, TickRecord& r) {
    if (k >= 150) r.base_z_m = 0.5;
  }));
  RunFigures no_push;  // a trial without a push says nothing
  EXPECT_FALSE(sweepTrialSurvived(no_push));
}

TEST(LogSchema, EveryColumnHoldsItsValue) {
  // Each field of a record gets a distinct value; reading the file back by column name must
  // find each under its own name.
  const mocca::scenario::LogSchema schema({"lf", "rf"}, {"hip", "knee", "ankle"});
  TickRecord r = TickRecord::sized(2, 3);
  r.t_s = 0.5;
  r.com_m = {1, 2, 3};
  r.com_ref_m = {4, 5, 6};
  r.momentum << 7, 8, 9, 10, 11, 12;
  r.base_z_m = 13;
  r.base_tilt_rad = 14;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 6; ++j) r.feet[i].wrench[j] = 100 * (i + 1) + j;
    r.feet[i].wrench[2] = 10.0 * (i + 1);
  }
  r.push_force_n = {15, 16, 17};
  r.tau_nm = Eigen::Vector3d(18, 19, 20);
  r.q_actuated_rad = Eigen::Vector3d(21, 22, 23);
  r.other_contacts = 24;
  r.solve_us = 25;
  r.controller_ok = false;
  r.hard_slack = 26;
  r.swing_error_m = 27;
  r.platform_position = 28;
  const auto path = mocca::test::tempDir() / "log.csv";
  {
    mocca::io::CsvWriter log(path, schema.columns());
    schema.writeRow(log, r);
    log.close();
  }
  const auto table = mocca::io::readCsv(path);
  ASSERT_EQ(table.names, schema.columns());
  ASSERT_EQ(table.numRows(), 1u);
  auto at = [&](const char* c) { return table.column(c)[0]; };
  EXPECT_EQ(at("t_s"), 0.5);
  EXPECT_EQ(at("com_y_m"), 2);
  EXPECT_EQ(at("com_ref_z_m"), 6);
  EXPECT_EQ(at("l_x_ns"), 7);
  EXPECT_EQ(at("kappa_z_nms"), 12);
  EXPECT_EQ(at("base_z_m"), 13);
  EXPECT_EQ(at("base_tilt_rad"), 14);
  EXPECT_EQ(at("lf_fx_n"), 100);
  EXPECT_EQ(at("lf_fz_n"), 10);
  EXPECT_EQ(at("rf_tz_nm"), 205);
  // CoP (−τ_y, τ_x) / f_z.
  EXPECT_NEAR(at("rf_cop_x_m"), -204.0 / 20.0, 1e-9);
  EXPECT_NEAR(at("rf_cop_y_m"), 203.0 / 20.0, 1e-9);
  EXPECT_EQ(at("push_y_n"), 16);
  EXPECT_EQ(at("tau_knee_nm"), 19);
  EXPECT_EQ(at("q_ankle_rad"), 23);
  EXPECT_EQ(at("other_contacts"), 24);
  EXPECT_EQ(at("solve_time_us"), 25);
  EXPECT_EQ(at("controller_ok"), 0);
  EXPECT_EQ(at("hard_slack"), 26);
  EXPECT_EQ(at("swing_error_m"), 27);
  EXPECT_EQ(at("platform"), 28);
}

}  // namespace
