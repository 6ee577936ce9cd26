// Issue 20's acceptance rule (feedbackAcceptance, mocca/scenario/feedback_comparison.hpp), the one
// compare-feedback's summary and `mocca report` share: on results that pass, fail, sit at the
// rule's edge, or are missing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "mocca/scenario/feedback_comparison.hpp"

namespace mocca::scenario {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json sweep(const std::vector<double>& survived, double bound) {
  json d = json::array();
  for (double s : survived) {
    d.push_back({{"survived_ns", std::isnan(s) ? json("nan") : json(s)},
                 {"capture_point_bound_ns", bound}});
  }
  return {{"directions", d}, {"success", true}};
}

json half(const std::vector<double>& peak, const std::vector<double>& recovery) {
  json d = json::array();
  for (std::size_t i = 0; i < peak.size(); ++i) {
    d.push_back({{"peak_com_deviation_m", peak[i]},
                 {"recovery_time_s", std::isnan(recovery[i]) ? json() : json(recovery[i])}});
  }
  return {{"directions", d}};
}

json accept(const json& law, const json& base, const json& law_half, const json& base_half,
            int bisections) {
  return feedbackAcceptance({{"pelvis", law, base}}, law_half, base_half, bisections);
}

const json kGood = half({0.01, 0.01, 0.01, 0.01}, {0.5, 0.5, 0.5, 0.5});
const json kWorse = half({0.02, 0.02, 0.02, 0.02}, {0.6, 0.6, 0.6, 0.6});

TEST(FeedbackAcceptance, SurvivalAllowsOneBisectionStep) {
  // bound 10, 4 bisections: step 2 × 10 / 16 = 1.25 N·s.
  const json pd = sweep({10, 10, 10, 10}, 10.0);
  auto a = accept(sweep({8.75, 10, 10, 10}, 10.0), pd, kGood, kWorse, 4);
  EXPECT_EQ(a["survive_misses"], 0);
  EXPECT_TRUE(a["survive_ok"].get<bool>());
  EXPECT_TRUE(a["ok"].get<bool>());
  a = accept(sweep({8.7, 10, 10, 10}, 10.0), pd, kGood, kWorse, 4);
  EXPECT_EQ(a["survive_misses"], 1);
  ASSERT_EQ(a["survive_miss_list"].size(), 1u);
  EXPECT_EQ(a["survive_miss_list"][0]["body"], "pelvis");
  EXPECT_DOUBLE_EQ(a["survive_miss_list"][0]["step_ns"].get<double>(), 1.25);
  EXPECT_FALSE(a["ok"].get<bool>());
}

TEST(FeedbackAcceptance, AMissingResultIsAMiss) {
  const json pd = sweep({10, 10, 10, 10}, 10.0);
  // A direction whose survived impulse is NaN ("nan" in the file).
  auto a = accept(sweep({kNaN, 10, 10, 10}, 10.0), pd, kGood, kWorse, 4);
  EXPECT_EQ(a["survive_misses"], 1);
  EXPECT_FALSE(a["ok"].get<bool>());
  // Fewer directions than the base's: the absent ones are misses.
  a = accept(sweep({10, 10}, 10.0), pd, kGood, kWorse, 4);
  EXPECT_EQ(a["survive_misses"], 2);
  // No sweep at all for the law: every direction is a miss.
  a = accept(json(), pd, kGood, kWorse, 4);
  EXPECT_EQ(a["survive_misses"], 4);
  EXPECT_FALSE(a["ok"].get<bool>());
  // No base sweep: nothing to compare with, the rule fails.
  a = accept(pd, json(), kGood, kWorse, 4);
  EXPECT_EQ(a["sweeps_missing"], 1);
  EXPECT_EQ(a["directions"], 0);
  EXPECT_FALSE(a["ok"].get<bool>());
}

TEST(FeedbackAcceptance, EveryBodyCounts) {
  const json pd = sweep({10, 10, 10, 10}, 10.0);
  const auto a = feedbackAcceptance(
      {{"pelvis", pd, pd}, {"torso", sweep({10, 10, 5, 10}, 10.0), pd}}, kGood, kWorse, 4);
  EXPECT_EQ(a["survive_misses"], 1);
  EXPECT_EQ(a["survive_miss_list"][0]["body"], "torso");
  // direction 2 of 4: π rad (no direction_rad in the file: evenly spaced)
  EXPECT_NEAR(a["survive_miss_list"][0]["direction_rad"].get<double>(), std::numbers::pi, 1e-12);
  EXPECT_FALSE(a["ok"].get<bool>());
}

TEST(FeedbackAcceptance, HalfBoundNeedsThreeQuartersOfTheDirections) {
  const json s = sweep({10, 10, 10, 10}, 10.0);
  // Better (peak and recovery) in 3 of 4: needed 3.
  auto a = accept(s, s, half({0.01, 0.01, 0.01, 0.03}, {0.5, 0.5, 0.5, 0.5}), kWorse, 4);
  EXPECT_EQ(a["directions_better"], 3);
  EXPECT_EQ(a["directions_peak_le"], 3);
  EXPECT_EQ(a["directions_recovery_le"], 4);
  EXPECT_EQ(a["directions_needed"], 3);
  EXPECT_TRUE(a["ok"].get<bool>());
  // 2 of 4: not enough; a lower peak with a later recovery does not count.
  a = accept(s, s, half({0.01, 0.01, 0.01, 0.03}, {0.5, 0.5, 0.7, 0.5}), kWorse, 4);
  EXPECT_EQ(a["directions_better"], 2);
  EXPECT_TRUE(a["survive_ok"].get<bool>());
  EXPECT_FALSE(a["half_bound_ok"].get<bool>());
  EXPECT_FALSE(a["ok"].get<bool>());
  // Never recovering (null) is worse than any recovery time, and equal to the base's never.
  a = accept(s, s, half({0.01, 0.01, 0.01, 0.01}, {kNaN, kNaN, 0.5, 0.5}), kWorse, 4);
  EXPECT_EQ(a["directions_better"], 2);
  a = accept(s, s, half({0.01, 0.01, 0.01, 0.01}, {kNaN, kNaN, 0.5, 0.5}),
             half({0.02, 0.02, 0.02, 0.02}, {kNaN, kNaN, 0.6, 0.6}), 4);
  EXPECT_EQ(a["directions_better"], 4);
  // 8 directions need 6.
  const json s8 = sweep(std::vector<double>(8, 10.0), 10.0);
  a = accept(s8, s8, half(std::vector<double>(8, 0.01), std::vector<double>(8, 0.5)),
             half(std::vector<double>(8, 0.02), std::vector<double>(8, 0.6)), 7);
  EXPECT_EQ(a["directions_needed"], 6);
  EXPECT_TRUE(a["ok"].get<bool>());
}

TEST(FeedbackAcceptance, MissingHalfBoundResultsFailTheHalfBoundPart) {
  const json s = sweep({10, 10, 10, 10}, 10.0);
  auto a = accept(s, s, json(), kWorse, 4);
  EXPECT_EQ(a["directions_compared"], 0);
  EXPECT_FALSE(a["ok"].get<bool>());
  // One direction missing on the law's side: 3 compared of 4, not every direction.
  a = accept(s, s, half({0.01, 0.01, 0.01}, {0.5, 0.5, 0.5}), kWorse, 4);
  EXPECT_EQ(a["directions_compared"], 3);
  EXPECT_EQ(a["directions_better"], 3);
  EXPECT_FALSE(a["half_bound_ok"].get<bool>());
}

}  // namespace
}  // namespace mocca::scenario
