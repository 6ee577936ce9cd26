#include "mocca/scenario/scenario.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "mocca/common/error.hpp"
#include "mocca/common/yaml.hpp"
#include "mocca/io/csv.hpp"
#include "mocca/io/json.hpp"
#include "mocca/io/plot.hpp"
#include "mocca/io/video.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/joint_pd.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

namespace {

double positive(const YamlNode& n) {
  const double v = n.asDouble();
  if (!(v > 0.0) || !std::isfinite(v))
    n.fail("must be positive and finite, got " + std::to_string(v));
  return v;
}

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
  w.allowOnly({"ground", "ground_height_m", "friction", "physics_dt_s", "control_dt_s", "stones",
               "platform", "pushes"});
  sim::WorldSpec spec;
  if (const auto g = w.optional("ground")) spec.ground = g->asBool();
  if (const auto g = w.optional("ground_height_m")) spec.ground_height = g->asDouble();
  if (const auto f = w.optional("friction")) spec.friction = positive(*f);
  if (const auto d = w.optional("physics_dt_s")) spec.physics_dt = positive(*d);
  if (const auto d = w.optional("control_dt_s")) spec.control_dt = positive(*d);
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
    if (const auto m = p->optional("mass_kg")) platform.mass = positive(*m);
    platform.profile.amplitude = p->required("amplitude").asDouble();
    if (const auto f = p->optional("frequency_hz")) platform.profile.frequency_hz = positive(*f);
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
      push.peak_n = positive(p.required("peak_n"));
      push.start_s = p.required("start_s").asDouble();
      push.duration_s = positive(p.required("duration_s"));
      spec.pushes.push_back(push);
    }
  }
  return spec;
}

}  // namespace

ScenarioSpec loadScenario(const fs::path& file) {
  const auto root = YamlNode::loadFile(file);
  root.allowOnly(
      {"name", "robot", "duration_s", "world", "controller", "video", "fall_height_fraction"});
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
  spec.duration_s = positive(root.required("duration_s"));
  if (const auto w = root.optional("world")) spec.world = readWorld(*w);
  const auto c = root.required("controller");
  c.allowOnly({"type", "static_feedforward", "gains"});
  const auto type = c.required("type");
  if (type.asString() != "joint_pd") {
    type.fail("unknown controller type '" + type.asString() + "' (available: joint_pd)");
  }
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
  if (const auto v = root.optional("video")) {
    v->allowOnly({"fps", "width", "height", "distance_m", "azimuth_rad", "elevation_rad"});
    if (const auto x = v->optional("fps")) spec.video.fps = positive(*x);
    if (const auto x = v->optional("width")) spec.video.width = x->asInt();
    if (const auto x = v->optional("height")) spec.video.height = x->asInt();
    if (const auto x = v->optional("distance_m")) spec.video.distance_m = positive(*x);
    if (const auto x = v->optional("azimuth_rad")) spec.video.azimuth_rad = x->asDouble();
    if (const auto x = v->optional("elevation_rad")) spec.video.elevation_rad = x->asDouble();
    if (spec.video.width <= 0 || spec.video.height <= 0 || spec.video.width % 2 != 0 ||
        spec.video.height % 2 != 0) {
      v->fail("width and height must be positive and even");
    }
  }
  if (const auto f = root.optional("fall_height_fraction"))
    spec.fall_height_fraction = positive(*f);
  return spec;
}

nlohmann::json runScenario(const ScenarioSpec& spec, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const robot::RobotModel model = robot::RobotModel::fromYaml(spec.robot_file);
  JointPdController controller(model, spec.controller, spec.file.string());
  // The world checks names against the model; its errors belong to this scenario file.
  std::unique_ptr<sim::World> world_ptr;
  try {
    world_ptr = std::make_unique<sim::World>(model, spec.world);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(spec.file.string(), e.field(), e.message());
  }
  sim::World& world = *world_ptr;
  robot::RobotData data(model);

  fs::create_directories(options.out_dir);
  const fs::path metrics_path = options.out_dir / "metrics.json";
  std::error_code ec;
  fs::remove(metrics_path, ec);  // a directory without metrics.json is an incomplete run

  // Log columns.
  const auto& feet = model.feet();
  std::vector<std::string> cols = {"t_s"};
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("com_") + a + "_m");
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
  cols.push_back("other_contacts");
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

  data.update(world.q(), world.v());
  const Eigen::Vector3d com0 = data.com();
  const double base_z0 = world.q()[2];
  std::vector<Eigen::Vector3d> foot0;
  for (std::size_t i = 0; i < feet.size(); ++i) foot0.push_back(world.foot(i).p_WS);

  double max_com_dev = 0.0, max_tilt = 0.0, min_base_z = base_z0, max_slip = 0.0;
  double max_torque_ratio = 0.0, recovery_time = 0.0;
  double last_push_end = 0.0;
  for (const auto& p : spec.world.pushes)
    last_push_end = std::max(last_push_end, p.start_s + p.duration_s);
  bool fell = false;
  double fall_time = std::nan("");  // "nan" in metrics.json when it did not fall
  int max_other = 0;
  const int steps = static_cast<int>(std::lround(spec.duration_s / spec.world.control_dt));
  const int progress_every = static_cast<int>(std::lround(1.0 / spec.world.control_dt));
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.na());
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) world.step(tau);
    data.update(world.q(), world.v());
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
    for (std::size_t i = 0; i < feet.size(); ++i) {
      max_slip = std::max(max_slip, (world.foot(i).p_WS - foot0[i]).head<2>().norm());
    }
    max_other = std::max(max_other, world.otherContacts());
    if (!fell &&
        (world.q()[2] < spec.fall_height_fraction * base_z0 || world.otherContacts() > 0)) {
      fell = true;
      fall_time = t;
    }

    tau = controller(world.q(), world.v());
    for (int i = 0; i < model.na(); ++i) {
      max_torque_ratio = std::max(max_torque_ratio, std::abs(tau[i]) / model.torqueLimits()[i]);
    }

    log.add(t);
    log.add(com);
    log.add(data.centroidalMomentum());
    log.add(world.q()[2]);
    log.add(tilt);
    for (std::size_t i = 0; i < feet.size(); ++i) {
      log.add(world.foot(i).wrench);
      log.add(world.foot(i).cop());
    }
    log.add(world.pushForce());
    log.add(tau);
    log.add(static_cast<double>(world.otherContacts()));
    log.endRow();
    if (video) video->addFrameIfDue(world.mjData_());
    if (options.progress && k > 0 && k % progress_every == 0) {
      std::fprintf(stderr, "sim %s: t = %.1f / %.1f s\n", spec.name.c_str(), t, spec.duration_s);
    }
  }
  log.close();
  if (video) video->close();

  // Plots.
  const fs::path dir = options.out_dir;
  io::plotCsvPanels(
      csv_path, dir / "com_momentum.png",
      {.title = spec.name + ": centre of mass and centroidal momentum",
       .panels = {{.title = "CoM, horizontal", .y_columns = {"com_x_m", "com_y_m"}},
                  {.title = "CoM height", .y_columns = {"com_z_m"}},
                  {.title = "linear momentum", .y_columns = {"l_x_ns", "l_y_ns", "l_z_ns"}},
                  {.title = "angular momentum about the CoM",
                   .y_columns = {"kappa_x_nms", "kappa_y_nms", "kappa_z_nms"},
                   .y_label = "[N·m·s]"}}});
  std::vector<io::PlotPanel> wrench_panels;
  for (int f : feet) {
    const std::string n = model.frames()[f].name;
    wrench_panels.push_back(
        {.title = n + " force (sole frame)", .y_columns = {n + "_fx_n", n + "_fy_n", n + "_fz_n"}});
    wrench_panels.push_back({.title = n + " centre of pressure (sole frame)",
                             .y_columns = {n + "_cop_x_m", n + "_cop_y_m"}});
  }
  wrench_panels.push_back({.title = "push", .y_columns = {"push_x_n", "push_y_n", "push_z_n"}});
  io::plotCsvPanels(csv_path, dir / "contacts.png",
                    {.title = spec.name + ": measured contact wrenches", .panels = wrench_panels});
  std::vector<std::string> leg_taus;
  for (const auto& j : model.actuatedJointNames()) {
    if (std::regex_search(j, std::regex("leg|hip|knee|ankle")))
      leg_taus.push_back("tau_" + j + "_nm");
  }
  if (leg_taus.empty()) {
    for (const auto& j : model.actuatedJointNames()) leg_taus.push_back("tau_" + j + "_nm");
  }
  io::plotCsv(csv_path, dir / "torques.png",
              {.title = spec.name + ": leg joint torques", .y_columns = leg_taus});
  io::plotCsvPanels(csv_path, dir / "base.png",
                    {.title = spec.name + ": base",
                     .panels = {{.title = "base height", .y_columns = {"base_z_m"}},
                                {.title = "base tilt", .y_columns = {"base_tilt_rad"}}}});

  double impulse = 0.0;
  for (const auto& p : spec.world.pushes) impulse += p.impulse();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  nlohmann::json m;
  m["success"] = !fell;
  m["status"] = fell ? "fell" : "ok";
  m["scenario"] = spec.name;
  m["robot"] = model.description().name;
  m["controller"] = "joint_pd";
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
  m["max_torque_ratio"] = max_torque_ratio;
  m["max_other_contacts"] = max_other;
  m["video"] = video_status;
  m["wall_time_s"] = wall;
  io::writeJsonFile(metrics_path, io::encodeNonFinite(m));
  return m;
}

}  // namespace mocca::scenario
