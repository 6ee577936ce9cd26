#pragma once
// Shared inputs of the feedback tests: the shipped plans planned once per test program with the
// mocca humanoid's numbers (robots/humanoid.yaml: 73.6 kg, reach 1.0 m, CoM 0.80 m; the plan's
// own overrides win, as in apps/mocca/cmd_plan.cpp), and a static two-foot stance.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "mocca/centroidal/planner.hpp"
#include "mocca/contact/contact_plan.hpp"

namespace mocca::feedback::fixtures {

inline constexpr double kMass = 73.6;  // [kg]

inline const centroidal::MomentumTrajectory& plannedTrajectory(const std::string& name) {
  static std::map<std::string, centroidal::MomentumTrajectory> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  const auto plan = contact::loadContactPlan(std::filesystem::path(MOCCA_SOURCE_DIR) / "plans" /
                                             (name + ".yaml"));
  const auto params = centroidal::plannerParameters(plan, plan.mass.value_or(kMass),
                                                    plan.max_contact_distance.value_or(1.0),
                                                    plan.nominal_com_height.value_or(0.80));
  const centroidal::PlanResult r = centroidal::planMomentum(plan, params);
  EXPECT_TRUE(r.success) << name;
  return cache.emplace(name, r.trajectory).first->second;
}

inline const char* const kShippedPlans[] = {"stepping-stones", "walk", "hands", "jump",
                                            "stepping-stones-talos"};

/// Two flat feet 0.2 m apart, the CoM 0.8 m above their midpoint, a static plan of `duration`.
inline contact::ContactPlan staticPlan(double duration) {
  const std::string d = std::to_string(duration);
  return contact::parseContactPlan("duration_s: " + d +
                                       "\n"
                                       "effectors:\n"
                                       "  - name: left_foot\n"
                                       "    half_extents_m: [0.11, 0.06]\n"
                                       "    contacts: [{start_s: 0, end_s: " +
                                       d +
                                       ", position_m: [0, 0.1, 0]}]\n"
                                       "  - name: right_foot\n"
                                       "    half_extents_m: [0.11, 0.06]\n"
                                       "    contacts: [{start_s: 0, end_s: " +
                                       d + ", position_m: [0, -0.1, 0]}]\n",
                                   "static.yaml");
}

inline centroidal::MomentumTrajectory staticTrajectory(double duration) {
  const auto plan = staticPlan(duration);
  const auto params = centroidal::plannerParameters(plan, kMass, 1.0, 0.80);
  const centroidal::PlanResult r = centroidal::planMomentum(plan, params);
  EXPECT_TRUE(r.success);
  return r.trajectory;
}

}  // namespace mocca::feedback::fixtures
