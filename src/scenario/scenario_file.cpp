// Reading and validating a scenario file (schema: docs/scenario.md).
#include "mocca/scenario/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <regex>

#include "mocca/common/error.hpp"
#include "mocca/common/yaml.hpp"
#include "mocca/contact/contact_plan.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

namespace {

Eigen::Vector3d unitVector(const YamlNode& n) {
  const Eigen::Vector3d v = n.asVector(3);
  if (!(v.norm() > 1e-9)) n.fail("must be a non-zero vector");
  return v.normalized();
}

Eigen::Vector3d positiveVector(const YamlNode& n) {
  const Eigen::Vector3d v = n.asVector(3);
  if (!(v.minCoeff() > 0.0)) n.fail("sizes must be positive");
  return v;
}

sim::WorldSpec readWorld(const YamlNode& w) {
  w.allowOnly({"ground", "ground_height_m", "friction", "physics_dt_s", "control_dt_s",
               "integrator", "self_collision", "collision_prefilter", "stones", "platform",
               "pushes"});
  sim::WorldSpec spec;
  if (const auto g = w.optional("ground")) spec.ground = g->asBool();
  if (const auto g = w.optional("ground_height_m")) spec.ground_height = g->asDouble();
  if (const auto f = w.optional("friction")) spec.friction = f->asPositive();
  if (const auto d = w.optional("physics_dt_s")) spec.physics_dt = d->asPositive();
  if (const auto d = w.optional("control_dt_s")) spec.control_dt = d->asPositive();
  if (const auto c = w.optional("self_collision")) spec.self_collision = c->asBool();
  if (const auto c = w.optional("collision_prefilter")) spec.collision_prefilter = c->asBool();
  if (const auto i = w.optional("integrator")) {
    const std::string name = i->asString();
    using Integrator = sim::WorldSpec::Integrator;
    bool known = false;
    for (const auto k :
         {Integrator::kModel, Integrator::kEuler, Integrator::kImplicit, Integrator::kRk4}) {
      if (name == sim::integratorName(k)) {
        spec.integrator = k;
        known = true;
      }
    }
    if (!known) {
      i->fail("must be 'model' (the robot model's own), 'euler', 'implicit' or 'rk4', got '" +
              name + "'");
    }
  }
  if (const auto stones = w.optional("stones")) {
    for (const auto& s : stones->elements()) {
      s.allowOnly({"top_center_m", "half_extents_m", "rpy_rad", "friction"});
      sim::StoneSpec stone;
      stone.top_center = s.required("top_center_m").asVector(3);
      stone.half_extents = positiveVector(s.required("half_extents_m"));
      if (const auto r = s.optional("rpy_rad")) stone.rpy = r->asVector(3);
      if (const auto f = s.optional("friction")) stone.friction = f->asPositive();
      spec.stones.push_back(stone);
    }
  }
  if (const auto p = w.optional("platform")) {
    p->allowOnly({"type", "top_center_m", "half_extents_m", "axis", "mass_kg", "amplitude",
                  "frequency_hz", "start_s", "ramp_s"});
    sim::PlatformSpec platform;
    const auto type = p->required("type");
    const std::string t = type.asString();
    if (t == "rolling") {
      platform.kind = sim::PlatformSpec::Kind::kRolling;
    } else if (t == "tilting") {
      platform.kind = sim::PlatformSpec::Kind::kTilting;
      platform.axis = Eigen::Vector3d::UnitY();
    } else {
      type.fail("must be 'rolling' or 'tilting', got '" + t + "'");
    }
    if (const auto c = p->optional("top_center_m")) platform.top_center = c->asVector(3);
    if (const auto h = p->optional("half_extents_m")) platform.half_extents = positiveVector(*h);
    if (const auto a = p->optional("axis")) platform.axis = unitVector(*a);
    if (const auto m = p->optional("mass_kg")) platform.mass = m->asPositive();
    platform.profile.amplitude = p->required("amplitude").asDouble();
    if (const auto f = p->optional("frequency_hz")) platform.profile.frequency_hz = f->asPositive();
    if (const auto s = p->optional("start_s")) platform.profile.start_s = s->asDouble();
    if (const auto r = p->optional("ramp_s")) platform.profile.ramp_s = r->asDouble();
    spec.platform = platform;
  }
  if (const auto pushes = w.optional("pushes")) {
    for (const auto& p : pushes->elements()) {
      p.allowOnly({"body", "point_m", "direction", "shape", "peak_n", "start_s", "duration_s"});
      sim::PushSpec push;
      push.body = p.required("body").asString();
      if (const auto pt = p.optional("point_m")) push.point_B = pt->asVector(3);
      push.direction = unitVector(p.required("direction"));
      if (const auto s = p.optional("shape")) {
        const std::string shape = s->asString();
        if (shape == "rectangular") {
          push.shape = sim::PushSpec::Shape::kRectangular;
        } else if (shape == "half_sine") {
          push.shape = sim::PushSpec::Shape::kHalfSine;
        } else {
          s->fail("must be 'rectangular' or 'half_sine', got '" + shape + "'");
        }
      }
      push.peak_n = p.required("peak_n").asPositive();
      push.start_s = p.required("start_s").asDouble();
      push.duration_s = p.required("duration_s").asPositive();
      spec.pushes.push_back(push);
    }
  }
  return spec;
}

// The kind's default criteria, tightened by the file's `criteria:` block (name: threshold).
// A looser threshold or a name the kind does not declare is an input error.
std::vector<Criterion> readCriteria(ScenarioKind kind, const std::optional<YamlNode>& block) {
  std::vector<Criterion> criteria = defaultCriteria(kind);
  if (!block) return criteria;
  if (!block->isMap()) block->fail("must be a map of criterion names to thresholds");
  for (const std::string& key : block->keys()) {
    const YamlNode n = block->required(key);
    Criterion* c = nullptr;
    std::string names;
    for (auto& d : criteria) {
      if (d.name == key) c = &d;
      names += (names.empty() ? "" : ", ") + d.name;
    }
    if (c == nullptr) {
      n.fail("'" + key + "' is not a criterion of a " + std::string(toString(kind)) +
             " scenario (its criteria: " + names + ")");
    }
    const double v = n.asDouble();
    if (!std::isfinite(v) || !atLeastAsStrict(c->comparison, v, c->threshold)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.6g", c->threshold);
      n.fail(n.asString() + " is looser than the " + std::string(toString(kind)) +
             " kind's default " + std::string(toString(c->comparison)) + " " + buf +
             " (a scenario may only tighten a criterion)");
    }
    c->threshold = v;
  }
  return criteria;
}

// `replan:` (docs/scenario.md): motion::ReplanParams.
motion::ReplanParams readReplan(const YamlNode& r) {
  r.allowOnly({"rate_hz", "delay_s", "at_touchdown", "at_liftoff", "initial_state",
               "angular_momentum", "error_velocity_mps", "min_remaining_s"});
  motion::ReplanParams p;
  if (const auto v = r.optional("rate_hz")) p.rate_hz = v->asNonNegative();
  if (const auto v = r.optional("delay_s")) {
    p.delay_s = v->asPositive();
    if (p.delay_s > 1.0) v->fail(std::to_string(p.delay_s) + " s: at most 1 s");
  }
  if (const auto v = r.optional("at_touchdown")) p.at_touchdown = v->asBool();
  if (const auto v = r.optional("at_liftoff")) p.at_liftoff = v->asBool();
  if (const auto v = r.optional("initial_state")) {
    const std::string s = v->asString();
    if (s != "soft" && s != "hard") v->fail("'" + s + "' is not soft or hard");
    p.soft_initial_state = s == "soft";
  }
  if (const auto v = r.optional("angular_momentum")) {
    const std::string s = v->asString();
    if (s != "plan" && s != "measured") v->fail("'" + s + "' is not plan or measured");
    p.measured_angular_momentum = s == "measured";
  }
  if (const auto v = r.optional("error_velocity_mps")) p.error_velocity_mps = v->asNonNegative();
  if (const auto v = r.optional("min_remaining_s")) p.min_remaining_s = v->asNonNegative();
  if (p.rate_hz == 0.0 && !p.at_touchdown && !p.at_liftoff && p.error_velocity_mps == 0.0) {
    r.fail(
        "re-plans at no rate, no event and no error: set rate_hz, at_touchdown, at_liftoff "
        "or error_velocity_mps");
  }
  return p;
}

}  // namespace

ScenarioSpec loadScenario(const fs::path& file) {
  const auto root = YamlNode::loadFile(file);
  root.allowOnly({"name", "robot", "duration_s", "world", "controller", "video",
                  "fall_height_fraction", "single_leg", "criteria", "plan", "perturbations",
                  "replan"});
  ScenarioSpec spec;
  spec.file = fs::absolute(file).lexically_normal();
  spec.name = root.required("name").asString();
  const auto robot = root.required("robot");
  spec.robot_file = robot.asString();
  if (spec.robot_file.is_relative()) spec.robot_file = spec.file.parent_path() / spec.robot_file;
  spec.robot_file = spec.robot_file.lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(spec.robot_file, ec)) {
    robot.fail("robot description not found: " + spec.robot_file.string());
  }
  if (const auto p = root.optional("plan")) {
    fs::path f = p->asString();
    if (f.is_relative()) f = spec.file.parent_path() / f;
    f = f.lexically_normal();
    if (!fs::is_regular_file(f, ec)) p->fail("contact plan not found: " + f.string());
    const contact::ContactPlan plan = contact::loadContactPlan(f);
    if (plan.robot && fs::weakly_canonical(*plan.robot) != fs::weakly_canonical(spec.robot_file)) {
      p->fail("the plan is for robot " + plan.robot->string() + ", the scenario's is " +
              spec.robot_file.string());
    }
    spec.plan_file = f;
    spec.duration_s = plan.duration;
  }
  if (const auto d = root.optional("duration_s")) {
    spec.duration_s = d->asPositive();
  } else if (!spec.plan_file) {
    (void)root.required("duration_s");
  }
  if (const auto w = root.optional("world")) spec.world = readWorld(*w);
  const auto c = root.required("controller");
  c.allowOnly({"type", "static_feedforward", "gains", "description"});
  const auto type = c.required("type");
  spec.controller_type = type.asString();
  if (spec.controller_type == "wbc") {
    const auto d = c.required("description");
    spec.wbc_description = d.asString();
    if (spec.wbc_description.is_relative()) {
      spec.wbc_description = spec.file.parent_path() / spec.wbc_description;
    }
    spec.wbc_description = spec.wbc_description.lexically_normal();
    if (!fs::is_regular_file(spec.wbc_description, ec)) {
      d.fail("controller description not found: " + spec.wbc_description.string());
    }
  } else if (spec.controller_type == "joint_pd") {
    if (const auto ff = c.optional("static_feedforward")) {
      spec.controller.static_feedforward = ff->asBool();
    }
    for (const auto& g : c.required("gains").elements()) {
      g.allowOnly({"joints", "kp", "kd"});
      GainRule rule;
      const auto pattern = g.required("joints");
      rule.pattern = pattern.asString();
      try {
        (void)std::regex(rule.pattern);
      } catch (const std::regex_error&) {
        pattern.fail("not a valid regular expression: '" + rule.pattern + "'");
      }
      rule.kp = g.required("kp").asDouble();
      rule.kd = g.required("kd").asDouble();
      if (rule.kp < 0 || rule.kd < 0) g.fail("gains must be non-negative");
      spec.controller.gains.push_back(rule);
    }
  } else {
    type.fail("unknown controller type '" + spec.controller_type + "' (available: joint_pd, wbc)");
  }
  if (const auto sl = root.optional("single_leg")) {
    sl->allowOnly({"support", "shift_start_s", "shift_duration_s", "unload_duration_s",
                   "lift_height_m", "lift_duration_s", "swing_amplitude_m", "swing_frequency_hz"});
    SingleLegSpec leg;
    leg.support = sl->required("support").asString();
    if (const auto x = sl->optional("shift_start_s")) leg.shift_start_s = x->asDouble();
    if (const auto x = sl->optional("shift_duration_s")) leg.shift_duration_s = x->asPositive();
    if (const auto x = sl->optional("unload_duration_s")) leg.unload_duration_s = x->asPositive();
    if (const auto x = sl->optional("lift_height_m")) leg.lift_height_m = x->asDouble();
    if (const auto x = sl->optional("lift_duration_s")) leg.lift_duration_s = x->asPositive();
    if (const auto x = sl->optional("swing_amplitude_m")) leg.swing_amplitude_m = x->asDouble();
    if (const auto x = sl->optional("swing_frequency_hz")) leg.swing_frequency_hz = x->asPositive();
    if (spec.controller_type != "wbc") sl->fail("single_leg needs controller type wbc");
    spec.single_leg = leg;
  }
  if (spec.plan_file && spec.controller_type != "wbc")
    root.required("plan").fail("a plan needs controller type wbc");
  if (spec.plan_file && spec.single_leg)
    root.required("plan").fail("plan and single_leg exclude each other");
  if (const auto r = root.optional("replan")) {
    if (!spec.plan_file) r->fail("re-planning needs a plan (the scenario's plan:)");
    spec.replan = readReplan(*r);
  }
  if (const auto v = root.optional("video")) {
    v->allowOnly({"fps", "width", "height", "distance_m", "azimuth_rad", "elevation_rad"});
    if (const auto x = v->optional("fps")) spec.video.fps = x->asPositive();
    if (const auto x = v->optional("width")) spec.video.width = x->asInt();
    if (const auto x = v->optional("height")) spec.video.height = x->asInt();
    if (const auto x = v->optional("distance_m")) spec.video.distance_m = x->asPositive();
    if (const auto x = v->optional("azimuth_rad")) spec.video.azimuth_rad = x->asDouble();
    if (const auto x = v->optional("elevation_rad")) spec.video.elevation_rad = x->asDouble();
    if (spec.video.width <= 0 || spec.video.height <= 0 || spec.video.width % 2 != 0 ||
        spec.video.height % 2 != 0) {
      v->fail("width and height must be positive and even");
    }
  }
  if (const auto f = root.optional("fall_height_fraction"))
    spec.fall_height_fraction = f->asPositive();
  if (const auto p = root.optional("perturbations")) {
    spec.perturbations = readPerturbations(*p);
    if (spec.perturbations.controllerModelPerturbed() && spec.controller_type != "wbc") {
      p->fail("controller mass perturbations need controller type wbc");
    }
  }
  spec.perturbations.file = spec.file.string();
  spec.kind = scenarioKind(spec);
  spec.criteria = readCriteria(spec.kind, root.optional("criteria"));
  return spec;
}

}  // namespace mocca::scenario
