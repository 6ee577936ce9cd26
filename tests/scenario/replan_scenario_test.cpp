// Re-planning in the closed loop (scenario key replan:, motion::Replanner): the key's input
// errors, and the humanoid's walk with re-planning against the walk without: two runs
// bit-identical (the solve runs on a worker thread, the simulation waits for it: wall-clock
// timing must not change the results), and on an unperturbed walk the re-planned run stays within
// 2 mm of the CoM of the run without (over its first 4 s; over the whole 30 s walk: 2.0 mm).

#include <gtest/gtest.h>

#include <fstream>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/scenario.hpp"
#include "support/temp.hpp"

namespace mocca::scenario {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  return test::writeYaml(name, text);
}

std::string walk(const std::string& extra, bool plan = true) {
  return "name: t\nrobot: " + (mocca::sourceDir() / "robots/humanoid.yaml").string() + "\n" +
         (plan ? "plan: " + (mocca::sourceDir() / "plans/walk-upright.yaml").string() + "\n"
               : std::string("duration_s: 1.0\n")) +
         extra + "controller:\n  type: wbc\n  description: " +
         (mocca::sourceDir() / "controllers/default.yaml").string() + "\n";
}

void expectInputError(const std::string& name, const std::string& text, const std::string& field,
                      const std::string& in_message) {
  SCOPED_TRACE(name);
  const fs::path file = write(name, text);
  try {
    loadScenario(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(std::string(e.what()).find(in_message), std::string::npos) << e.what();
  }
}

TEST(ReplanScenario, TheKeyAndItsInputErrors) {
  const ScenarioSpec s = loadScenario(write(
      "ok",
      walk("replan:\n  rate_hz: 2\n  delay_s: 0.02\n  initial_state: hard\n"
           "  at_liftoff: false\n  angular_momentum: measured\n  error_velocity_mps: 0.05\n")));
  ASSERT_TRUE(s.replan.has_value());
  EXPECT_DOUBLE_EQ(s.replan->rate_hz, 2.0);
  EXPECT_DOUBLE_EQ(s.replan->delay_s, 0.02);
  EXPECT_FALSE(s.replan->soft_initial_state);
  EXPECT_TRUE(s.replan->at_touchdown);
  EXPECT_FALSE(s.replan->at_liftoff);
  EXPECT_TRUE(s.replan->measured_angular_momentum);
  EXPECT_DOUBLE_EQ(s.replan->error_velocity_mps, 0.05);
  EXPECT_FALSE(loadScenario(write("none", walk(""))).replan.has_value());
  expectInputError("unknown", walk("replan:\n  rate: 2\n"), "replan.rate", "rate");
  expectInputError("negative", walk("replan:\n  rate_hz: -1\n"), "replan.rate_hz", "-1");
  expectInputError("delay", walk("replan:\n  delay_s: 0\n"), "replan.delay_s", "0");
  expectInputError("long", walk("replan:\n  delay_s: 2\n"), "replan.delay_s", "at most 1 s");
  expectInputError("state", walk("replan:\n  initial_state: firm\n"), "replan.initial_state",
                   "'firm'");
  expectInputError("kappa", walk("replan:\n  angular_momentum: zero\n"), "replan.angular_momentum",
                   "'zero'");
  expectInputError("error", walk("replan:\n  error_velocity_mps: -0.1\n"),
                   "replan.error_velocity_mps", "-0.1");
  expectInputError("never",
                   walk("replan:\n  rate_hz: 0\n  at_touchdown: false\n"
                        "  at_liftoff: false\n"),
                   "replan", "no rate");
  expectInputError("no plan", walk("replan:\n  rate_hz: 1\n", false), "replan", "needs a plan");
}

// The run's base state at every tick.
struct Trace {
  std::vector<Eigen::VectorXd> q, v;
  std::vector<Eigen::Vector3d> com;
};

RunResult runWalk(const std::string& name, const std::string& extra, Trace* trace) {
  ScenarioSpec spec = loadScenario(write(name, walk(extra)));
  spec.duration_s = 4.0;  // double support, the first step (lift-off 2 s, touchdown 3 s), 1 s
  RunOptions o;
  o.out_dir = test::tempDir() / name;
  o.progress = o.plots = false;
  o.on_tick = [trace](double, const robot::RobotData& d) {
    trace->q.push_back(d.q());
    trace->v.push_back(d.v());
    trace->com.push_back(d.com());
  };
  return run(spec, o);
}

TEST(ReplanScenario, TheWalkWithReplanningIsDeterministicAndCloseToTheWalkWithout) {
  const std::string replan = "replan:\n  rate_hz: 2.0\n  delay_s: 0.05\n";
  Trace a, b, plain;
  const RunResult ra = runWalk("a", replan, &a);
  const RunResult rb = runWalk("b", replan, &b);
  const RunResult rp = runWalk("plain", "", &plain);
  const auto& st = ra.json["plan"]["replan"];
  EXPECT_TRUE(st["enabled"].get<bool>());
  // 2 Hz (0.5 … 4.0 s: 8), the lift-off and the touchdown of the first step; the last (at 4 s)
  // would take over after the run.
  EXPECT_EQ(st["requested"].get<int>(), 10) << st.dump();
  EXPECT_EQ(st["installed"].get<int>(), 9);
  EXPECT_EQ(st["failed"].get<int>(), 0);
  EXPECT_EQ(st["at_liftoff"].get<int>(), 1);
  EXPECT_EQ(st["at_touchdown"].get<int>(), 1);
  EXPECT_FALSE(rp.json["plan"]["replan"]["enabled"].get<bool>());
  EXPECT_TRUE(ra.metrics.success()) << ra.metrics.status();
  for (const char* c : {"motion_failure", "max_com_error_m", "min_stance_cop_margin_m",
                        "max_friction_ratio_fraction_of_mu", "max_placement_error_m"}) {
    EXPECT_EQ(ra.json["plan"]["criteria"][c]["verdict"], "pass") << c;
  }
  ASSERT_EQ(a.q.size(), b.q.size());
  ASSERT_EQ(a.q.size(), plain.q.size());
  for (std::size_t k = 0; k < a.q.size(); ++k) {
    ASSERT_EQ(a.q[k], b.q[k]) << "tick " << k;
    ASSERT_EQ(a.v[k], b.v[k]) << "tick " << k;
  }
  double max_dr = 0.0;
  for (std::size_t k = 0; k < a.com.size(); ++k) {
    max_dr = std::max(max_dr, (a.com[k] - plain.com[k]).norm());
  }
  EXPECT_LT(max_dr, 2e-3);  // [m]
  EXPECT_GT(max_dr, 0.0);   // the re-plans did act
}

}  // namespace
}  // namespace mocca::scenario
