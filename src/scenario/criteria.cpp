// Scenario kinds, their criteria and defaults, and the joint sets the criteria judge
// (docs/scenario.md "Criteria").
#include "mocca/scenario/criteria.hpp"

#include <cmath>
#include <limits>

#include "mocca/robot/robot_model.hpp"
#include "mocca/scenario/metrics.hpp"
#include "mocca/scenario/scenario.hpp"

namespace mocca::scenario {

std::string_view toString(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kBalance:
      return "balance";
    case ScenarioKind::kPush:
      return "push";
    case ScenarioKind::kPlatform:
      return "platform";
    case ScenarioKind::kSingleLeg:
      return "single_leg";
    case ScenarioKind::kWalk:
      return "walk";
  }
  return "unknown";
}

std::string_view toString(Comparison c) {
  switch (c) {
    case Comparison::kLess:
      return "<";
    case Comparison::kLessEqual:
      return "<=";
    case Comparison::kGreaterEqual:
      return ">=";
  }
  return "?";
}

bool passes(Comparison c, double value, double threshold) {
  switch (c) {
    case Comparison::kLess:
      return value < threshold;
    case Comparison::kLessEqual:
      return value <= threshold;
    case Comparison::kGreaterEqual:
      return value >= threshold;
  }
  return false;
}

bool atLeastAsStrict(Comparison c, double tighter, double than) {
  return c == Comparison::kGreaterEqual ? tighter >= than : tighter <= than;
}

ScenarioKind scenarioKind(const ScenarioSpec& spec) {
  if (spec.plan_file) return ScenarioKind::kWalk;  // a plan to follow (walk, stepping stones)
  if (spec.single_leg) return ScenarioKind::kSingleLeg;
  if (spec.world.platform) return ScenarioKind::kPlatform;
  if (!spec.world.pushes.empty()) return ScenarioKind::kPush;
  return ScenarioKind::kBalance;
}

std::vector<Criterion> defaultCriteria(ScenarioKind kind) {
  using C = Comparison;
  const Criterion fell{"fell", C::kLessEqual, 0.0};
  const Criterion fallback{"fallback_ticks", C::kLessEqual, 0.0};
  const Criterion rotation{"foot_rotation_rad", C::kLess, 0.05};
  const Criterion posture{"posture_error_rad", C::kLess, 0.05};
  const Criterion chatter{"chatter_events", C::kLessEqual, 0.0};
  const Criterion slip{"foot_slip_m", C::kLess, 0.0005};
  switch (kind) {
    case ScenarioKind::kBalance:
      return {fell,
              fallback,
              {"com_drift_m", C::kLess, 0.001},
              slip,
              {"cop_margin_m", C::kGreaterEqual, 0.015}};
    case ScenarioKind::kPush:
      return {fell, fallback, rotation, {"rest_time_s", C::kLessEqual, 3.0}, posture, chatter};
    case ScenarioKind::kPlatform:
      return {fell, fallback, slip, rotation, posture, chatter};
    case ScenarioKind::kSingleLeg:
      return {fell,
              fallback,
              rotation,
              posture,
              chatter,
              {"swing_error_increase_m", C::kLessEqual, 0.005},
              {"swing_foot_contact_ticks", C::kLessEqual, 0.0}};
    case ScenarioKind::kWalk:
      // The walk / stepping-stones kind: add its criteria (e.g. footstep placement error,
      // touchdowns per planned step) here when its scenario spec lands.
      return {fell, fallback, chatter};
  }
  return {fell};
}

double criterionValue(const RunFigures& f, const std::string& name) {
  if (name == "fell") return f.fell ? 1.0 : 0.0;
  if (name == "fallback_ticks") return f.fallback_ticks;
  if (name == "com_drift_m") return f.max_com_error_m;
  if (name == "foot_slip_m") return f.max_foot_slip_m;
  if (name == "cop_margin_m") return f.min_cop_margin_m;
  if (name == "foot_rotation_rad") return f.max_foot_rotation_rad;
  if (name == "rest_time_s") return f.rest_time_s;
  if (name == "posture_error_rad") return f.posture_error_rad;
  if (name == "chatter_events") return f.chatter_events;
  if (name == "swing_error_increase_m") return f.swing_error_increase_m;
  if (name == "swing_foot_contact_ticks") return f.swing_foot_contact_ticks;
  return std::numeric_limits<double>::quiet_NaN();
}

std::vector<CriterionResult> evaluate(const std::vector<Criterion>& criteria, const RunFigures& f) {
  std::vector<CriterionResult> out;
  for (const auto& c : criteria) {
    const double v = criterionValue(f, c.name);
    out.push_back({.criterion = c, .value = v, .pass = passes(c.comparison, v, c.threshold)});
  }
  return out;
}

std::vector<int> legOfActuatedJoints(const robot::RobotModel& model) {
  const mjModel* m = model.mj();
  std::vector<int> leg(model.na(), -1);
  for (std::size_t f = 0; f < model.feet().size(); ++f) {
    // The bodies from the foot up to (not including) the floating base.
    std::vector<bool> on_chain(m->nbody, false);
    for (int b = model.frames()[model.feet()[f]].body; b > 0 && b != model.baseBody();
         b = m->body_parentid[b])
      on_chain[b] = true;
    for (int a = 0; a < model.na(); ++a) {
      const int body = m->jnt_bodyid[m->dof_jntid[model.actuatedDofs()[a]]];
      if (on_chain[body] && leg[a] < 0) leg[a] = static_cast<int>(f);
    }
  }
  return leg;
}

void setupCriteria(const ScenarioSpec& spec, const robot::RobotModel& model, MetricsSetup* s) {
  s->criteria = spec.criteria;
  s->mass_kg = model.totalMass();
  s->joint_names = model.actuatedJointNames();
  for (std::size_t i = 0; i < s->feet.size() && i < model.feet().size(); ++i)
    s->feet[i].name = model.frames()[model.feet()[i]].name;
  s->q_posture_rad.resize(model.na());
  for (int a = 0; a < model.na(); ++a)
    s->q_posture_rad[a] = model.nominalConfiguration()[model.actuatedQposIndices()[a]];
  if (spec.single_leg) {
    s->posture_reference_at_s =
        spec.world.pushes.empty() ? spec.single_leg->liftedTime() : spec.world.pushes[0].start_s;
  }
  const std::vector<int> leg = legOfActuatedJoints(model);
  const bool platform = spec.world.platform.has_value();
  s->posture_judged.assign(model.na(), true);
  s->rest_judged.assign(model.na(), true);
  for (int a = 0; a < model.na(); ++a) {
    const bool swing = s->swing_foot >= 0 && leg[a] == s->swing_foot;
    if (swing || (platform && leg[a] >= 0)) s->posture_judged[a] = false;
    if (swing) s->rest_judged[a] = false;
  }
}

}  // namespace mocca::scenario
