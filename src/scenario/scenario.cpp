#include "mocca/scenario/scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <numbers>

#include "mocca/common/error.hpp"
#include "mocca/common/yaml.hpp"
#include "mocca/feedback/momentum_feedback.hpp"
#include "mocca/io/csv.hpp"
#include "mocca/io/json.hpp"
#include "mocca/io/plot.hpp"
#include "mocca/io/video.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/joint_pd.hpp"
#include "mocca/wbc/controller.hpp"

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
      s.allowOnly({"top_center_m", "half_extents_m", "rpy_rad"});
      sim::StoneSpec stone;
      stone.top_center = s.required("top_center_m").asVector(3);
      stone.half_extents = positiveVector(s.required("half_extents_m"));
      if (const auto r = s.optional("rpy_rad")) stone.rpy = r->asVector(3);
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

}  // namespace

ScenarioSpec loadScenario(const fs::path& file) {
  const auto root = YamlNode::loadFile(file);
  root.allowOnly({"name", "robot", "duration_s", "world", "controller", "video",
                  "fall_height_fraction", "single_leg"});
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
  spec.duration_s = root.required("duration_s").asPositive();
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
  return spec;
}

namespace {

double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
double smoothRate(double x) { return (x <= 0.0 || x >= 1.0) ? 0.0 : 6.0 * x * (1.0 - x); }
double smoothAcc(double x) { return (x <= 0.0 || x >= 1.0) ? 0.0 : 6.0 - 12.0 * x; }

// The bench JSON of DESIGN.md for a series of timings [µs]: one sort, nan when empty.
nlohmann::json timingSummary(std::vector<double> us) {
  const double nan = std::nan("");
  std::sort(us.begin(), us.end());
  auto at = [&](double p) {
    return us.empty() ? nan : us[std::min(us.size() - 1, static_cast<std::size_t>(p * us.size()))];
  };
  return {{"median_us", us.empty() ? nan : us[us.size() / 2]},
          {"p99_us", at(0.99)},
          {"max_us", at(1.0)},
          {"n", us.size()}};
}

// The wall time of a run by part: lap(p) adds the time since the previous lap to part p.
struct WallSplit {
  enum Part { kSetup, kPhysics, kModel, kController, kLogging, kPlots, kParts };
  explicit WallSplit(std::chrono::steady_clock::time_point start) : last(start) {}
  /// @return the lap's duration [s]
  double lap(Part p) {
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    s[p] += dt;
    last = now;
    return dt;
  }
  nlohmann::json toJson() const {
    return {{"setup_s", s[kSetup]},        {"physics_s", s[kPhysics]},
            {"model_update_s", s[kModel]}, {"controller_s", s[kController]},
            {"logging_s", s[kLogging]},    {"plots_s", s[kPlots]}};
  }
  std::chrono::steady_clock::time_point last;
  double s[kParts] = {};
};

// The whole-body controller, its momentum feedback and the references a scenario gives it.
struct WbcRunner {
  WbcRunner(const robot::RobotModel& model, const ScenarioSpec& spec, const robot::RobotData& d0)
      : model(model),
        spec(spec),
        desc(wbc::loadControllerDescription(spec.wbc_description, model)),
        controller(model, desc, spec.world.control_dt),
        pd(model.totalMass(), desc.kp_com, desc.kd_com, desc.kd_kappa),
        refs(controller.makeReferences()) {
    com0 = d0.com();
    refs.R_base = d0.rotation(model.baseFrame());
    feet_mid0.setZero();
    // The world lists the model's feet in their own order, not the controller's.
    const auto& feet = model.feet();
    for (const auto& c : controller.contacts()) {
      int w = -1;
      for (std::size_t i = 0; i < feet.size(); ++i)
        if (feet[i] == c.frame) w = static_cast<int>(i);
      if (w < 0) {
        throw InputError(spec.file.string(), "controller.contacts",
                         "a contact's frame is not a foot of the robot");
      }
      world_foot.push_back(w);
    }
    for (const auto& c : controller.contacts()) {
      feet_mid0 += d0.position(c.frame) / static_cast<double>(controller.contacts().size());
    }
    if (spec.single_leg) {
      support = controller.contactIndex(spec.single_leg->support);
      if (support < 0) {
        throw InputError(spec.file.string(), "single_leg.support",
                         "'" + spec.single_leg->support + "' is not a contact of controller '" +
                             desc.name + "'");
      }
      swing = support == 0 ? 1 : 0;
      const int f = controller.contacts()[support].frame;
      com_target = d0.position(f);
      com_target.z() = com0.z();
      swing_p0 = d0.position(controller.contacts()[swing].frame);
      swing_R0 = d0.rotation(controller.contacts()[swing].frame);
    }
  }

  // While both feet carry weight during the shift: the preferred wrenches split the weight by
  // where the CoM reference lies between the two soles (then the regularisation shifts weight
  // from foot to foot instead of driving each centre of pressure to its sole's edge), the swing
  // foot's share capped by its normal-force bound.
  void preferDistribution(double t, const sim::World& world, double swing_max) {
    Eigen::Vector3d r, rd, rdd;
    comReference(t, &r, &rd, &rdd);
    const Eigen::Vector3d ps = world.foot(world_foot[support]).p_WS;
    const Eigen::Vector3d pw = world.foot(world_foot[swing]).p_WS;
    const Eigen::Vector2d d = (ps - pw).head<2>();
    const double share = d.squaredNorm() > 0.0
                             ? std::clamp((r - pw).head<2>().dot(d) / d.squaredNorm(), 0.0, 1.0)
                             : 0.5;
    const double weight = model.totalMass() * -model.gravity().z();
    const double fw = std::min((1.0 - share) * weight, swing_max);
    const double fs = weight - fw;
    // The horizontal force that accelerates the CoM reference, split in the same proportion
    // (an even split would leave the unloading foot near its friction limit as it lightens).
    const Eigen::Vector2d fh = model.totalMass() * rdd.head<2>();
    for (int c : {support, swing}) {
      auto& cr = refs.contacts[c];
      const double fz = c == support ? fs : fw;
      const Eigen::Vector2d ft = fz / weight * fh;
      cr.has_preferred = true;
      cr.preferred.setZero();
      cr.preferred.head<3>() =
          world.foot(world_foot[c]).R_WS.transpose() * Eigen::Vector3d(ft.x(), ft.y(), fz);
    }
  }

  // CoM reference r, ṙ, r̈ at time t.
  void comReference(double t, Eigen::Vector3d* r, Eigen::Vector3d* rd, Eigen::Vector3d* rdd) const {
    *r = com0;
    rd->setZero();
    rdd->setZero();
    if (!spec.single_leg) return;
    const auto& leg = *spec.single_leg;
    const double x = (t - leg.shift_start_s) / leg.shift_duration_s;
    const Eigen::Vector3d delta = com_target - com0;
    *r = com0 + smooth(x) * delta;
    *rd = smoothRate(x) / leg.shift_duration_s * delta;
    *rdd = smoothAcc(x) / (leg.shift_duration_s * leg.shift_duration_s) * delta;
  }

  void scheduleContacts(double t, const sim::World& world) {
    for (std::size_t c = 0; c < refs.contacts.size(); ++c) {
      auto& cr = refs.contacts[c];
      world.surfaceMotion(world.foot(world_foot[c]).p_WS, &cr.X_surface, &cr.V_surface,
                          &cr.A_surface);
    }
    if (!spec.single_leg) return;
    const auto& leg = *spec.single_leg;
    auto& cr = refs.contacts[swing];
    const double unload_start = leg.shift_start_s + leg.shift_duration_s;
    // A short hold with the bound at zero before the contact is released, so the measured force
    // has vanished when the swing begins.
    const double lift_start = leg.liftOffTime();
    if (t < unload_start) {
      cr.active = true;
      cr.max_normal_force = 1e9;
      preferDistribution(t, world, 1e9);
      return;
    }
    if (t < lift_start) {
      // Unload: the normal-force bound ramps to zero from the force the foot carries now.
      if (unload_from < 0.0) unload_from = std::max(0.0, world.foot(world_foot[swing]).wrench[2]);
      cr.active = true;
      cr.max_normal_force =
          unload_from * std::max(0.0, 1.0 - (t - unload_start) / leg.unload_duration_s);
      preferDistribution(t, world, cr.max_normal_force);
      return;
    }
    for (auto& c : refs.contacts) c.has_preferred = false;
    if (cr.active) {
      // Lift-off: swing from where the sole is now, so the swing task pulls it nowhere sideways
      // while it still touches.
      swing_p0 = world.foot(world_foot[swing]).p_WS;
      swing_R0 = world.foot(world_foot[swing]).R_WS;
    }
    cr.active = false;
    cr.has_swing = true;
    cr.R_swing = swing_R0;
    const double xl = (t - lift_start) / leg.lift_duration_s;
    Eigen::Vector3d p = swing_p0, v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    p.z() += leg.lift_height_m * smooth(xl);
    v.z() = leg.lift_height_m * smoothRate(xl) / leg.lift_duration_s;
    a.z() = leg.lift_height_m * smoothAcc(xl) / (leg.lift_duration_s * leg.lift_duration_s);
    const double ts = t - lift_start - leg.lift_duration_s;
    if (ts > 0.0) {
      // x = A sin²(π f τ): starts and turns with zero velocity.
      const double w = std::numbers::pi * leg.swing_frequency_hz;
      const double A = leg.swing_amplitude_m;
      p.x() += A * std::sin(w * ts) * std::sin(w * ts);
      v.x() = A * w * std::sin(2 * w * ts);
      a.x() = 2 * A * w * w * std::cos(2 * w * ts);
    }
    cr.p_swing = p;
    cr.V_swing.head<3>() = v;
    cr.A_swing.head<3>() = a;
    swing_error = (world.foot(world_foot[swing]).p_WS - p).norm();
  }

  const Eigen::VectorXd& operator()(double t, const sim::World& world, const robot::RobotData& d) {
    scheduleContacts(t, world);
    centroidal::MomentumState x;
    x.r = d.com();
    x.l = d.centroidalMomentum().head<3>();
    x.kappa = d.centroidalMomentum().tail<3>();
    feedback::MomentumReference ref;
    Eigen::Vector3d rd, rdd;
    comReference(t, &ref.state.r, &rd, &rdd);
    ref.state.l = model.totalMass() * rd;
    ref.rate.head<3>() = model.totalMass() * rdd;
    // On a moving platform the CoM reference rides along with the support (the feet's
    // midpoint as the surface carries it; for a tilting board about the feet this is ~0).
    const int nc = static_cast<int>(refs.contacts.size());
    Eigen::Vector3d shift = Eigen::Vector3d::Zero(), v_s = Eigen::Vector3d::Zero(),
                    a_s = Eigen::Vector3d::Zero();
    for (int c = 0; c < nc; ++c) {
      const auto& cr = refs.contacts[c];
      shift += (cr.X_surface * feet_mid0 - feet_mid0) / nc;
      v_s += cr.V_surface.head<3>() / nc;
      a_s += cr.A_surface.head<3>() / nc;
    }
    ref.state.r += shift;
    ref.state.l += model.totalMass() * v_s;
    ref.rate.head<3>() += model.totalMass() * a_s;
    pd.evaluate(t, x, ref, {}, &feedback_out);
    refs.momentum_rate = feedback_out.momentum_rate;
    com_ref = ref.state.r;
    // `d` is at the world's sensed state already: the controller reuses it.
    return controller.update(d, refs);
  }

  const robot::RobotModel& model;
  const ScenarioSpec& spec;
  wbc::ControllerDescription desc;
  wbc::WholeBodyController controller;
  feedback::MomentumPd pd;
  feedback::FeedbackOutput feedback_out;
  wbc::References refs;
  Eigen::Vector3d com0, com_target, com_ref, swing_p0, feet_mid0;
  Eigen::Matrix3d swing_R0;
  int support = -1, swing = -1;
  std::vector<int> world_foot;  // per controller contact: its index in the world's feet
  double swing_error = 0.0;
  double unload_from = -1.0;  ///< the swing foot's normal force when unloading began [N]
};

}  // namespace

nlohmann::json runScenario(const ScenarioSpec& spec, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  // The robot's model is compiled once: a world without a platform adds only geoms and lights to
  // the robot, so the controller's model is a copy of the world's (the same bodies, joints and
  // actuators as a compile of the robot alone; the meshes are not processed twice). A platform
  // adds a joint: then the robot is compiled alone first (the drive's gains need its mass).
  std::unique_ptr<robot::RobotModel> model_ptr;
  std::unique_ptr<sim::World> world_ptr;
  // The world checks names against the model; its errors belong to this scenario file.
  try {
    if (spec.world.platform) {
      model_ptr = std::make_unique<robot::RobotModel>(robot::loadRobotDescription(spec.robot_file));
      world_ptr = std::make_unique<sim::World>(*model_ptr, spec.world);
    } else {
      const robot::RobotDescription desc = robot::loadRobotDescription(spec.robot_file);
      std::shared_ptr<mjModel> world_mj;
      try {
        world_mj = sim::World::compileModel(desc, spec.world, 0.0);
      } catch (const std::runtime_error&) {
        // A robot model that does not compile is the robot description's input error: let the
        // robot's own compile report it (file, field, MuJoCo's message), else rethrow.
        const robot::RobotModel robot_alone(desc);
        throw;
      }
      model_ptr = std::make_unique<robot::RobotModel>(
          desc, std::shared_ptr<mjModel>(mj_copyModel(nullptr, world_mj.get()), mj_deleteModel));
      world_ptr = std::make_unique<sim::World>(*model_ptr, spec.world, std::move(world_mj));
    }
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(spec.file.string(), e.field(), e.message());
  }
  const robot::RobotModel& model = *model_ptr;
  sim::World& world = *world_ptr;
  robot::RobotData data(model);
  data.update(world.q(), world.v());

  std::unique_ptr<JointPdController> joint_pd;
  std::unique_ptr<WbcRunner> wbc;
  if (spec.controller_type == "wbc") {
    wbc = std::make_unique<WbcRunner>(model, spec, data);
  } else {
    joint_pd = std::make_unique<JointPdController>(model, spec.controller, spec.file.string());
  }

  fs::create_directories(options.out_dir);
  const fs::path metrics_path = options.out_dir / "metrics.json";
  std::error_code ec;
  fs::remove(metrics_path, ec);  // a directory without metrics.json is an incomplete run
  for (const char* stale :
       {"video.mp4", "log.csv", "com_momentum.png", "contacts.png", "torques.png", "base.png"}) {
    fs::remove(options.out_dir / stale, ec);  // nothing of an earlier run passes as this one's
  }

  // Log columns.
  const auto& feet = model.feet();
  std::vector<std::string> cols = {"t_s"};
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("com_") + a + "_m");
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("com_ref_") + a + "_m");
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("l_") + a + "_ns");
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("kappa_") + a + "_nms");
  cols.push_back("base_z_m");
  cols.push_back("base_tilt_rad");
  for (int f : feet) {
    const std::string n = model.frames()[f].name;
    for (const char* a : {"fx", "fy", "fz"}) cols.push_back(n + "_" + a + "_n");
    for (const char* a : {"tx", "ty", "tz"}) cols.push_back(n + "_" + a + "_nm");
    cols.push_back(n + "_cop_x_m");
    cols.push_back(n + "_cop_y_m");
  }
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("push_") + a + "_n");
  for (const auto& j : model.actuatedJointNames()) cols.push_back("tau_" + j + "_nm");
  for (const auto& j : model.actuatedJointNames()) cols.push_back("q_" + j + "_rad");
  cols.push_back("other_contacts");
  cols.push_back("solve_time_us");
  cols.push_back("controller_ok");
  cols.push_back("hard_slack");
  cols.push_back("swing_error_m");
  cols.push_back("platform");
  const fs::path csv_path = options.out_dir / "log.csv";
  io::CsvWriter log(csv_path, cols);

  std::unique_ptr<io::VideoRecorder> video;
  std::string video_status = "off";
  if (options.video) {
    io::VideoOptions vo;
    vo.path = options.out_dir / "video.mp4";
    vo.width = spec.video.width;
    vo.height = spec.video.height;
    vo.fps = spec.video.fps;
    vo.track_body = model.description().base_body;
    vo.distance_m = spec.video.distance_m;
    vo.azimuth_rad = spec.video.azimuth_rad;
    vo.elevation_rad = spec.video.elevation_rad;
    video = std::make_unique<io::VideoRecorder>(world.mj(), vo);
    video_status = "written";
  }

  const Eigen::Vector3d com0 = data.com();
  const double base_z0 = world.q()[2];
  std::vector<Eigen::Vector3d> foot0;
  std::vector<Eigen::Matrix3d> footR0;
  for (std::size_t i = 0; i < feet.size(); ++i) {
    foot0.push_back(world.foot(i).p_WS);
    footR0.push_back(world.foot(i).R_WS);
  }

  double max_com_dev = 0.0, max_com_err = 0.0, max_tilt = 0.0, min_base_z = base_z0;
  double max_slip = 0.0, max_foot_rot = 0.0, max_torque_ratio = 0.0, recovery_time = 0.0;
  double max_hard_slack = 0.0, max_swing_err = 0.0, max_momentum_norm = 0.0;
  int cop_violations = 0, friction_violations = 0, fallbacks = 0;
  double max_cop_excess = 0.0, max_friction_ratio = 0.0;
  std::vector<double> solve_times, tick_times;
  // Per tick, for the per-push report: |h_G|, the swing foot's error, the largest rotation of a
  // sole in contact.
  std::vector<double> times, momentum_norms, swing_errors, foot_rotations;
  double last_push_end = 0.0;
  for (const auto& p : spec.world.pushes) {
    last_push_end = std::max(last_push_end, p.start_s + p.duration_s);
  }
  bool fell = false;
  double fall_time = std::nan("");  // "nan" in metrics.json when it did not fall
  int max_other = 0, max_self = 0;
  // Single leg: ticks, once the swing foot has lifted, with its sole touching anything.
  int swing_contact_ticks = 0;
  const int swing_foot = wbc && spec.single_leg ? wbc->world_foot[wbc->swing] : -1;
  const int steps = static_cast<int>(std::lround(spec.duration_s / spec.world.control_dt));
  const int progress_every = static_cast<int>(std::lround(1.0 / spec.world.control_dt));
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.na());
  times.reserve(steps + 1);
  momentum_norms.reserve(steps + 1);
  swing_errors.reserve(steps + 1);
  foot_rotations.reserve(steps + 1);
  if (wbc) {
    solve_times.reserve(steps + 1);
    tick_times.reserve(steps + 1);
  }
  WallSplit split(wall_start);
  split.lap(WallSplit::kSetup);
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) world.step(tau);
    split.lap(WallSplit::kPhysics);
    data.update(world.q(), world.v());
    split.lap(WallSplit::kModel);
    const double t = world.time();
    const Eigen::Vector3d com = data.com();
    const double dev = (com - com0).norm();
    max_com_dev = std::max(max_com_dev, dev);
    if (t > last_push_end && last_push_end > 0.0 && dev > 0.005) recovery_time = t - last_push_end;
    const Eigen::Vector4d qb = world.q().segment<4>(3);
    const Eigen::Matrix3d R = Eigen::Quaterniond(qb[0], qb[1], qb[2], qb[3]).toRotationMatrix();
    const double tilt = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
    max_tilt = std::max(max_tilt, tilt);
    min_base_z = std::min(min_base_z, world.q()[2]);
    max_momentum_norm = std::max(max_momentum_norm, data.centroidalMomentum().norm());
    times.push_back(t);
    momentum_norms.push_back(data.centroidalMomentum().norm());
    swing_errors.push_back(wbc && wbc->spec.single_leg && !wbc->refs.contacts[wbc->swing].active
                               ? wbc->swing_error
                               : std::nan(""));
    // Measured contact quality of the feet that carry load.
    double foot_rot = 0.0;
    for (std::size_t i = 0; i < feet.size(); ++i) {
      const auto& fc = world.foot(i);
      const auto& frame = model.frames()[feet[i]];
      // CoP and friction ratio are judged on feet that carry at least 0.5 % of the weight:
      // below that they divide by MuJoCo's contact-softness residue (a sole released by the
      // controller still rests with ~1 N while it lifts off).
      const bool loaded = fc.wrench[2] > 0.005 * model.totalMass() * -model.gravity().z();
      if (!wbc || !wbc->spec.single_leg || static_cast<int>(i) != wbc->swing ||
          wbc->refs.contacts[i].active) {
        // Slip and rotation relative to the supporting surface (it moves on a platform).
        Eigen::Isometry3d X;
        Eigen::Matrix<double, 6, 1> V, A;
        world.surfaceMotion(foot0[i], &X, &V, &A);
        // Tangential only, in the sole's frame on the surface: sinking into MuJoCo's soft
        // contact is not slip.
        const Eigen::Vector3d slip =
            (X.linear() * footR0[i]).transpose() * (fc.p_WS - X * foot0[i]);
        max_slip = std::max(max_slip, slip.head<2>().norm());
        foot_rot = std::max(
            foot_rot, wbc::rotationLog(fc.R_WS * (X.linear() * footR0[i]).transpose()).norm());
      }
      if (!loaded) continue;
      const Eigen::Vector2d cop = fc.cop();
      const double excess = std::max(std::abs(cop.x()) - frame.half_extents.x(),
                                     std::abs(cop.y()) - frame.half_extents.y());
      max_cop_excess = std::max(max_cop_excess, excess);
      if (excess > 1e-3) ++cop_violations;
      const double ratio = fc.wrench.head<2>().norm() / fc.wrench[2];
      max_friction_ratio = std::max(max_friction_ratio, ratio);
      if (ratio > frame.friction) ++friction_violations;
    }
    max_foot_rot = std::max(max_foot_rot, foot_rot);
    foot_rotations.push_back(foot_rot);
    max_other = std::max(max_other, world.otherContacts());
    max_self = std::max(max_self, world.selfContacts());
    if (swing_foot >= 0 && t >= spec.single_leg->liftedTime() &&
        world.foot(swing_foot).contacts > 0) {
      ++swing_contact_ticks;
    }
    if (!fell &&
        (world.q()[2] < spec.fall_height_fraction * base_z0 || world.otherContacts() > 0)) {
      fell = true;
      fall_time = t;
    }

    if (options.on_tick) options.on_tick(t, data);

    Eigen::Vector3d com_ref = com0;
    double solve_us = 0.0, hard_slack = 0.0, ok = 1.0;
    if (wbc) {
      split.lap(WallSplit::kLogging);
      tau = (*wbc)(t, world, data);
      tick_times.push_back(1e6 * split.lap(WallSplit::kController));
      const auto& rep = wbc->controller.report();
      solve_us = rep.solve_us;
      solve_times.push_back(solve_us);
      hard_slack = rep.hard_slack;
      max_hard_slack = std::max(max_hard_slack, hard_slack);
      ok = rep.ok ? 1.0 : 0.0;
      if (!rep.ok) ++fallbacks;
      com_ref = wbc->com_ref;
      max_com_err = std::max(max_com_err, (com - com_ref).norm());
      if (wbc->spec.single_leg && !wbc->refs.contacts[wbc->swing].active) {
        max_swing_err = std::max(max_swing_err, wbc->swing_error);
      }
    } else {
      tau = (*joint_pd)(world.q(), world.v());
    }
    for (int i = 0; i < model.na(); ++i) {
      max_torque_ratio = std::max(max_torque_ratio, std::abs(tau[i]) / model.torqueLimits()[i]);
    }

    log.add(t);
    log.add(com);
    log.add(com_ref);
    log.add(data.centroidalMomentum());
    log.add(world.q()[2]);
    log.add(tilt);
    for (std::size_t i = 0; i < feet.size(); ++i) {
      log.add(world.foot(i).wrench);
      log.add(world.foot(i).cop());
    }
    log.add(world.pushForce());
    log.add(tau);
    for (int i = 0; i < model.na(); ++i) log.add(world.q()[model.actuatedQposIndices()[i]]);
    log.add(static_cast<double>(world.otherContacts()));
    log.add(solve_us);
    log.add(ok);
    log.add(hard_slack);
    log.add(wbc ? wbc->swing_error : 0.0);
    log.add(world.platformPosition());
    log.endRow();
    if (video) video->addFrameIfDue(world.mjData_());
    if (options.progress && k > 0 && k % progress_every == 0) {
      std::fprintf(stderr, "sim %s: t = %.1f / %.1f s\n", spec.name.c_str(), t, spec.duration_s);
    }
    split.lap(WallSplit::kLogging);
  }
  log.close();
  if (video) video->close();
  split.lap(WallSplit::kLogging);

  // Plots: four independent gnuplot runs, drawn concurrently.
  const fs::path dir = options.out_dir;
  if (options.plots) {
    std::vector<std::future<void>> plots;
    auto draw = [&](const fs::path& png, io::MultiPlotSpec plot) {
      plots.push_back(std::async(std::launch::async, [&csv_path, png, plot = std::move(plot)] {
        io::plotCsvPanels(csv_path, png, plot);
      }));
    };
    draw(dir / "com_momentum.png",
         {.title = spec.name + ": centre of mass and centroidal momentum",
          .panels = {{.title = "CoM, horizontal (measured and reference)",
                      .y_columns = {"com_x_m", "com_y_m", "com_ref_x_m", "com_ref_y_m"}},
                     {.title = "CoM height", .y_columns = {"com_z_m", "com_ref_z_m"}},
                     {.title = "linear momentum", .y_columns = {"l_x_ns", "l_y_ns", "l_z_ns"}},
                     {.title = "angular momentum about the CoM",
                      .y_columns = {"kappa_x_nms", "kappa_y_nms", "kappa_z_nms"},
                      .y_label = "[N·m·s]"}}});
    std::vector<io::PlotPanel> wrench_panels;
    for (int f : feet) {
      const std::string n = model.frames()[f].name;
      wrench_panels.push_back({.title = n + " force (sole frame)",
                               .y_columns = {n + "_fx_n", n + "_fy_n", n + "_fz_n"}});
      wrench_panels.push_back({.title = n + " centre of pressure (sole frame)",
                               .y_columns = {n + "_cop_x_m", n + "_cop_y_m"}});
    }
    wrench_panels.push_back({.title = "push", .y_columns = {"push_x_n", "push_y_n", "push_z_n"}});
    draw(dir / "contacts.png",
         {.title = spec.name + ": measured contact wrenches", .panels = wrench_panels});
    std::vector<std::string> leg_taus;
    for (const auto& j : model.actuatedJointNames()) {
      if (std::regex_search(j, std::regex("leg|hip|knee|ankle"))) {
        leg_taus.push_back("tau_" + j + "_nm");
      }
    }
    if (leg_taus.empty()) {
      for (const auto& j : model.actuatedJointNames()) leg_taus.push_back("tau_" + j + "_nm");
    }
    plots.push_back(std::async(std::launch::async, [&csv_path, &dir, &spec, leg_taus] {
      io::plotCsv(csv_path, dir / "torques.png",
                  {.title = spec.name + ": leg joint torques (commanded)", .y_columns = leg_taus});
    }));
    std::vector<io::PlotPanel> base_panels = {
        {.title = "base height", .y_columns = {"base_z_m"}},
        {.title = "base tilt", .y_columns = {"base_tilt_rad"}}};
    if (wbc) {
      base_panels.push_back({.title = "controller solve time", .y_columns = {"solve_time_us"}});
    }
    if (spec.world.platform) {
      base_panels.push_back({.title = "platform position", .y_columns = {"platform"}});
    }
    if (spec.single_leg) {
      base_panels.push_back({.title = "swing-foot tracking error", .y_columns = {"swing_error_m"}});
    }
    draw(dir / "base.png", {.title = spec.name + ": base and controller", .panels = base_panels});
    for (auto& p : plots) p.wait();
    for (auto& p : plots) p.get();  // rethrows a failure
  }

  split.lap(WallSplit::kPlots);
  double impulse = 0.0;
  for (const auto& p : spec.world.pushes) impulse += p.impulse();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  nlohmann::json m;
  m["success"] = !fell;
  m["status"] = fell ? "fell" : "ok";
  m["scenario"] = spec.name;
  m["robot"] = model.description().name;
  m["controller"] = wbc ? "wbc:" + wbc->desc.name : "joint_pd";
  m["duration_s"] = spec.duration_s;
  m["fall_time_s"] = fall_time;
  m["push_impulse_ns"] = impulse;
  m["applied_impulse_ns"] = world.appliedImpulse();
  m["max_com_deviation_m"] = max_com_dev;
  m["final_com_deviation_m"] = (data.com() - com0).norm();
  m["recovery_time_s"] = recovery_time;
  m["max_base_tilt_rad"] = max_tilt;
  m["min_base_height_m"] = min_base_z;
  m["max_foot_slip_m"] = max_slip;
  m["max_foot_rotation_rad"] = max_foot_rot;
  m["max_torque_ratio"] = max_torque_ratio;
  m["max_other_contacts"] = max_other;
  m["max_self_contacts"] = max_self;
  m["max_momentum_norm"] = max_momentum_norm;
  m["measured_cop_violations"] = cop_violations;
  m["max_cop_excess_m"] = max_cop_excess;
  m["measured_friction_violations"] = friction_violations;
  m["max_friction_ratio"] = max_friction_ratio;
  if (wbc) {
    m["max_com_error_m"] = max_com_err;
    m["fallback_ticks"] = fallbacks;
    m["max_hard_slack"] = max_hard_slack;
    m["solve_time"] = timingSummary(solve_times);
    m["controller_tick"] = timingSummary(tick_times);
    if (spec.single_leg) {
      m["max_swing_error_m"] = max_swing_err;
      m["swing_foot_contact_ticks"] = swing_contact_ticks;
    }
    std::vector<nlohmann::json> levels;
    const auto* res = wbc->controller.report().result;
    for (std::size_t k = 0; res != nullptr && k < wbc->desc.levels.size(); ++k) {
      levels.push_back({{"name", wbc->desc.levels[k].name},
                        {"freedom", res->levels[k].freedom},
                        {"rank", res->levels[k].rank},
                        {"residual_norm", res->levels[k].residualNorm},
                        {"slack_norm", res->levels[k].slackNorm},
                        {"active_constraints", res->levels[k].activeConstraints},
                        {"skipped", res->levels[k].skipped}});
    }
    m["levels_at_end"] = levels;
  }
  // Per push: the momentum's peak and settling time (after the pulse, until |h_G| stays below
  // 10 % of that peak up to the next push; nan if it never does), and the swing foot's tracking
  // error in the 0.5 s before and the 1 s after.
  for (const auto& p : spec.world.pushes) {
    const double end = p.start_s + p.duration_s;
    double next = spec.duration_s + 1.0;  // the window ends at the next push
    for (const auto& o : spec.world.pushes) {
      if (o.start_s > p.start_s) next = std::min(next, o.start_s);
    }
    double peak = 0.0, before = 0.0, after = 0.0, rotation = 0.0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (times[i] >= p.start_s && times[i] < next)
        rotation = std::max(rotation, foot_rotations[i]);
      if (times[i] >= p.start_s && times[i] < end + 1.5) peak = std::max(peak, momentum_norms[i]);
      if (!std::isnan(swing_errors[i])) {
        if (times[i] >= p.start_s - 0.5 && times[i] < p.start_s)
          before = std::max(before, swing_errors[i]);
        if (times[i] >= p.start_s && times[i] < end + 1.0) after = std::max(after, swing_errors[i]);
      }
    }
    double settled = std::nan("");
    for (std::size_t i = times.size(); i-- > 0;) {
      if (times[i] >= next) continue;
      if (times[i] < end) break;
      if (momentum_norms[i] > 0.1 * peak) {
        settled = i + 1 < times.size() ? times[i + 1] - end : std::nan("");
        break;
      }
    }
    nlohmann::json pj = {{"body", p.body},
                         {"direction", {p.direction.x(), p.direction.y(), p.direction.z()}},
                         {"start_s", p.start_s},
                         {"impulse_ns", p.impulse()},
                         {"peak_momentum_norm", peak},
                         {"settling_time_s", settled},
                         {"max_foot_rotation_rad", rotation}};
    if (spec.single_leg) {
      pj["swing_error_before_m"] = before;
      pj["swing_error_after_m"] = after;
    }
    m["pushes"].push_back(pj);
  }
  m["physics_integrator"] = sim::mujocoIntegratorName(world.mj()->opt.integrator);
  m["video"] = video_status;
  m["wall_time_s"] = wall;
  m["real_time_factor"] = spec.duration_s / wall;
  m["wall_time_split"] = split.toJson();
  io::writeJsonFile(metrics_path, io::encodeNonFinite(m));
  return m;
}

double capturePointBound(const robot::RobotModel& model, const robot::RobotData& data,
                         double angle_rad, const std::vector<int>& support_feet) {
  const std::vector<int>& soles = support_feet.empty() ? model.feet() : support_feet;
  // Support polygon: the convex hull of the sole corners (projected on the ground).
  std::vector<Eigen::Vector2d> pts;
  double z_soles = 0.0;
  for (int f : soles) {
    const auto& he = model.frames()[f].half_extents;
    for (int sx : {-1, 1}) {
      for (int sy : {-1, 1}) {
        const Eigen::Vector3d c =
            data.position(f) + data.rotation(f) * Eigen::Vector3d(sx * he.x(), sy * he.y(), 0);
        pts.push_back(c.head<2>());
      }
    }
    z_soles += data.position(f).z() / static_cast<double>(soles.size());
  }
  const double z = data.com().z() - z_soles;
  const double omega = std::sqrt(-model.gravity().z() / z);
  // The instantaneous capture point before the push.
  const Eigen::Vector2d r = data.com().head<2>() + data.comVelocity().head<2>() / omega;
  const Eigen::Vector2d d(std::cos(angle_rad), std::sin(angle_rad));
  // The largest s with r + s d inside the hull, by bisection on "inside" (point-in-convex-hull by
  // the half-planes of every pair of points that has all others on one side: the hull's edges,
  // counter-clockwise).
  auto inside = [&](const Eigen::Vector2d& p) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      for (std::size_t j = 0; j < pts.size(); ++j) {
        if (i == j) continue;
        const Eigen::Vector2d e = pts[j] - pts[i];
        bool edge = true;
        for (const auto& q : pts) {
          const double cr = e.x() * (q - pts[i]).y() - e.y() * (q - pts[i]).x();
          if (cr < -1e-12) {
            edge = false;
            break;
          }
        }
        if (edge && e.x() * (p - pts[i]).y() - e.y() * (p - pts[i]).x() < 0) return false;
      }
    }
    return true;
  };
  double lo = 0.0, hi = 2.0;
  if (!inside(r)) return 0.0;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    (inside(r + mid * d) ? lo : hi) = mid;
  }
  return model.totalMass() * omega * lo;
}

nlohmann::json pushSweep(const ScenarioSpec& spec, const SweepOptions& options) {
  if (spec.world.pushes.empty()) {
    throw InputError(spec.file.string(), "world.pushes", "a push sweep needs a push to vary");
  }
  const robot::RobotModel model = robot::RobotModel::fromYaml(spec.robot_file);
  const sim::PushSpec base_push = spec.world.pushes.front();
  const double push_end = base_push.start_s + base_push.duration_s;
  const double duration = options.duration_s > 0.0 ? options.duration_s : spec.duration_s;
  if (!(duration > push_end)) {
    throw InputError("", "--duration",
                     "a trial of " + std::to_string(duration) + " s ends before the push (" +
                         std::to_string(push_end) + " s)");
  }
  // The soles that support the robot when the push hits.
  std::vector<int> support;
  std::string stance;
  if (spec.single_leg) {
    stance = spec.single_leg->support;
    support = {model.frameIndex(stance)};
    if (support[0] < 0 || model.frames()[support[0]].role != robot::Frame::Role::kFoot) {
      throw InputError(
          spec.file.string(), "single_leg.support",
          "'" + stance + "' is not a foot of robot '" + model.description().name + "'");
    }
    if (base_push.start_s < spec.single_leg->liftedTime()) {
      throw InputError(spec.file.string(), "world.pushes[0].start_s",
                       "a single-support sweep pushes on one foot: the push must start once the "
                       "swing foot has lifted (t >= " +
                           std::to_string(spec.single_leg->liftedTime()) + " s), got " +
                           std::to_string(base_push.start_s));
    }
  } else {
    support = model.feet();
  }
  fs::create_directories(options.out_dir);
  std::error_code ec;
  fs::remove(options.out_dir / "metrics.json", ec);
  const fs::path trial_dir = options.out_dir / "trial";
  int trials = 0;
  // "Survived": no fall (base height, non-sole contacts), the soles in contact kept flat from the
  // push on, and on one foot the swing foot touching nothing once lifted.
  auto survived = [&](const nlohmann::json& r) {
    return r["success"].get<bool>() &&
           io::toDouble(r["pushes"][0]["max_foot_rotation_rad"]) < options.max_foot_rotation_rad &&
           (!spec.single_leg || r["swing_foot_contact_ticks"].get<int>() == 0);
  };

  // The unpushed run (the push with zero force): it must survive, and its state at the push's
  // start gives the bound.
  robot::RobotData data(model);
  bool have_state = false;
  ScenarioSpec unpushed = spec;
  unpushed.duration_s = duration;
  unpushed.world.pushes = {base_push};
  unpushed.world.pushes[0].peak_n = 0.0;
  const auto r0 = runScenario(unpushed, {.out_dir = trial_dir,
                                         .video = false,
                                         .progress = false,
                                         .plots = false,
                                         .on_tick = [&](double t, const robot::RobotData& d) {
                                           if (have_state || t < base_push.start_s - 1e-9) return;
                                           data.update(d.q(), d.v());
                                           have_state = true;
                                         }});
  ++trials;
  const bool unpushed_ok = survived(r0) && have_state;
  if (options.progress) {
    std::fprintf(stderr, "sweep %s: unpushed run %s\n", spec.name.c_str(),
                 unpushed_ok ? "survived" : "failed");
  }

  std::vector<std::string> cols = {"t_s", "direction_rad"};
  for (const auto& b : options.bodies) {
    cols.push_back(b + "_survived_ns");
    cols.push_back(b + "_bound_ns");
  }
  // The CSV's first column is t_s by convention; here it is the trial index.
  io::CsvWriter csv(options.out_dir / "sweep.csv", cols);
  nlohmann::json m;
  m["directions"] = nlohmann::json::array();
  double worst_ratio = 1e9;
  for (int i = 0; i < options.directions; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / options.directions;
    csv.add(static_cast<double>(i));
    csv.add(angle);
    for (const auto& body : options.bodies) {
      const double bound = have_state ? capturePointBound(model, data, angle, support) : 0.0;
      double lo = 0.0, hi = 2.0 * bound;
      auto survives = [&](double impulse) {
        ScenarioSpec trial = spec;
        trial.duration_s = duration;
        sim::PushSpec p = base_push;
        p.body = body;
        p.direction = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
        p.peak_n = 1.0;
        p.peak_n = impulse / p.impulse();  // the scenario's pulse shape and duration
        trial.world.pushes = {p};
        const auto r = runScenario(
            trial, {.out_dir = trial_dir, .video = false, .progress = false, .plots = false});
        ++trials;
        const bool ok = survived(r);
        if (options.progress) {
          std::fprintf(stderr, "sweep %s: %s %.0f°: %.2f N·s %s\n", spec.name.c_str(), body.c_str(),
                       angle * 180 / std::numbers::pi, impulse, ok ? "survived" : "failed");
        }
        return ok;
      };
      for (int k = 0; unpushed_ok && k < options.bisections; ++k) {
        const double mid = 0.5 * (lo + hi);
        (survives(mid) ? lo : hi) = mid;
      }
      if (!unpushed_ok) hi = 0.0;
      const double ratio = bound > 0.0 ? lo / bound : 0.0;
      csv.add(lo);
      csv.add(bound);
      worst_ratio = std::min(worst_ratio, ratio);
      m["directions"].push_back({{"body", body},
                                 {"direction_rad", angle},
                                 {"survived_ns", lo},
                                 {"failed_ns", hi},
                                 {"capture_point_bound_ns", bound},
                                 {"ratio", ratio}});
    }
    csv.endRow();
  }
  csv.close();
  fs::remove_all(trial_dir, ec);
  std::vector<std::string> ys;
  for (const auto& b : options.bodies) {
    ys.push_back(b + "_survived_ns");
    ys.push_back(b + "_bound_ns");
  }
  io::plotCsv(options.out_dir / "sweep.csv", options.out_dir / "sweep.png",
              {.title = spec.name + ": largest impulse survived vs capture-point bound",
               .x_column = "direction_rad",
               .x_label = "push direction [rad]",
               .y_columns = ys});
  const bool ok = unpushed_ok && worst_ratio >= 0.5;
  m["success"] = ok;
  m["status"] = !unpushed_ok ? "fails without a push"
                : ok         ? "ok"
                             : "below half the capture-point bound";
  m["scenario"] = spec.name;
  m["robot"] = model.description().name;
  m["support"] = spec.single_leg ? "single" : "double";
  std::vector<std::string> soles;
  for (int f : support) soles.push_back(model.frames()[f].name);
  m["support_soles"] = soles;
  m["push_start_s"] = base_push.start_s;
  m["push_duration_s"] = base_push.duration_s;
  m["push_shape"] =
      base_push.shape == sim::PushSpec::Shape::kRectangular ? "rectangular" : "half_sine";
  m["trial_duration_s"] = duration;
  m["bisections"] = options.bisections;
  m["unpushed_survived"] = unpushed_ok;
  m["min_ratio_to_bound"] = worst_ratio;
  m["trials"] = trials;
  io::writeJsonFile(options.out_dir / "metrics.json", io::encodeNonFinite(m));
  return m;
}

}  // namespace mocca::scenario
