// The shipped scenarios that the LQR (controllers/default-lqr.yaml) failed before κ̇ had a price
// in its cost (feedback::LqrCost::r_angular_rate, docs/controller.md "The price of κ̇"):
// - single-leg, whole: with κ̇ free the LQR answered the sideways shocks on one foot with a
//   lateral sole force whose moment it counted on as κ̇ (l̇_y +216 N, κ̇_x +183 N·m at 10.03 s);
//   the body delivered ~30 N·m less for 0.2 s, the stance CoP sat on the sole's edge and the foot
//   rolled by 0.059 rad (criterion < 0.05), the swing error grew by 5.5 mm (≤ 5 mm);
// - stepping-stones-talos, first 0.1 s: the soles' landing at the start (κ_x −0.7 N·m·s in 2 ms)
//   got κ̇_x +27 N·m and l̇_y +27 N, 20 N·m of the κ̇ not delivered, and both CoPs stayed on the
//   soles' edges until 11 ms (stance CoP margin −0.14 mm at t = 11 ms, criterion ≥ 5 mm from
//   10 ms on; PD: 18 mm).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mocca/common/paths.hpp"
#include "mocca/scenario/scenario.hpp"
#include "support/temp.hpp"

namespace {

namespace fs = std::filesystem;

mocca::scenario::ScenarioSpec withLqr(const std::string& scenario) {
  auto spec = mocca::scenario::loadScenario(mocca::sourceDir() / "scenarios" / scenario);
  spec.wbc_description = mocca::sourceDir() / "controllers/default-lqr.yaml";
  return spec;
}

nlohmann::json runQuietly(const mocca::scenario::ScenarioSpec& spec, const fs::path& out) {
  return mocca::scenario::runScenario(
      spec, {.out_dir = out, .video = false, .progress = false, .plots = false});
}

double criterion(const nlohmann::json& m, const std::string& name) {
  for (const auto& c : m["criteria"]) {
    if (c["name"] == name) return c["value"].get<double>();
  }
  ADD_FAILURE() << "no criterion " << name;
  return 0.0;
}

TEST(LqrScenario, ShippedSingleLegPassesWithTheLqr) {
  const auto m = runQuietly(withLqr("single-leg.yaml"), mocca::test::tempDir() / "lqr_single_leg");
  EXPECT_TRUE(m["success"].get<bool>()) << m["status"];
  EXPECT_LT(criterion(m, "foot_rotation_rad"), 0.05);
  EXPECT_LE(criterion(m, "swing_error_increase_m"), 0.005);
}

TEST(LqrScenario, SteppingStonesTalosStartSettleKeepsTheCopOffTheSoleEdges) {
  if (!mocca::sharedDir()) GTEST_SKIP() << "TALOS needs ../shared";
  auto spec = withLqr("stepping-stones-talos.yaml");
  spec.duration_s = 0.1;
  const auto m = runQuietly(spec, mocca::test::tempDir() / "lqr_stones_talos_start");
  const auto& cop = m["plan"]["criteria"]["min_stance_cop_margin_m"];
  EXPECT_GE(cop["value"].get<double>(), 0.005) << m["plan"]["min_stance_cop_margin_t_s"];
  EXPECT_EQ(cop["verdict"], "pass");
  EXPECT_EQ(m["fallback_ticks"].get<int>(), 0);
}

}  // namespace
