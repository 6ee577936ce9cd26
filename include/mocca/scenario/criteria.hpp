#pragma once
// Pass/fail criteria: each scenario kind declares the criteria its experiment promises, with
// defaults a scenario file may tighten (never loosen); a run's success is their conjunction.
// Definitions and defaults: docs/scenario.md "Criteria". The measured values are RunFigures'
// (metrics.hpp): criterionValue() maps a criterion's name to its figure.

#include <string>
#include <string_view>
#include <vector>

namespace mocca::robot {
class RobotModel;
}

namespace mocca::scenario {

struct ScenarioSpec;
struct MetricsSetup;
struct RunFigures;

/// What a scenario is an experiment of. Deduced from the file (scenarioKind()): single_leg →
/// kSingleLeg, a platform → kPlatform, pushes → kPush, else kBalance. kWalk is the place for the
/// walk / stepping-stones kind: its defaults are in defaultCriteria() once it has a spec.
enum class ScenarioKind { kBalance, kPush, kPlatform, kSingleLeg, kWalk };
/// "balance", "push", "platform", "single_leg", "walk".
std::string_view toString(ScenarioKind kind);

/// How a criterion's measured value compares with its threshold to pass. A NaN value fails.
enum class Comparison { kLess, kLessEqual, kGreaterEqual };
/// "<", "<=", ">=".
std::string_view toString(Comparison c);

struct Criterion {
  std::string name;  ///< the figure it judges (criterionValue()); metrics.json's name
  Comparison comparison = Comparison::kLess;
  double threshold = 0.0;  ///< in the figure's unit (its name's suffix)
};

/// A criterion's verdict on a run.
struct CriterionResult {
  Criterion criterion;
  double value = 0.0;
  bool pass = false;
};

/// `value` passes `c` at `threshold` (NaN never passes).
bool passes(Comparison c, double value, double threshold);
/// `tighter` is at least as strict as `than` under comparison c.
bool atLeastAsStrict(Comparison c, double tighter, double than);

/// The kind a loaded scenario is an experiment of.
ScenarioKind scenarioKind(const ScenarioSpec& spec);
/// The criteria a kind declares, with their defaults.
std::vector<Criterion> defaultCriteria(ScenarioKind kind);
/// The figure a criterion judges (NaN for an unknown name).
double criterionValue(const RunFigures& f, const std::string& name);
/// Every criterion's verdict on `f`.
std::vector<CriterionResult> evaluate(const std::vector<Criterion>& criteria, const RunFigures& f);

/// Per actuated joint (actuator order): the feet() index of the foot whose kinematic chain from
/// the floating base holds the joint (a leg joint), else −1.
std::vector<int> legOfActuatedJoints(const robot::RobotModel& model);

/// Fills the criteria-related part of `s` for a run of `spec` on `model`: the criteria, the
/// mass, foot and joint names, the posture reference (the nominal posture the controller holds)
/// and which joints the posture and rest criteria judge (the swing leg `s->swing_foot` is
/// excluded from both; on a platform every leg joint is excluded from the posture criterion).
void setupCriteria(const ScenarioSpec& spec, const robot::RobotModel& model, MetricsSetup* s);

}  // namespace mocca::scenario
