// Running a scenario: the world and controller set-up, the control loop, and the run directory's
// outputs (log.csv through LogSchema, plots, video, metrics.json through RunMetrics).
//
// One index space for feet: the robot model's feet() order (the world's, the log's, the
// metrics'). The whole-body controller's contacts have their own order; WbcRunner maps them.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "mocca/common/error.hpp"
#include "mocca/io/json.hpp"
#include "mocca/io/video.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/joint_pd.hpp"
#include "mocca/scenario/log_schema.hpp"
#include "mocca/scenario/metrics.hpp"
#include "mocca/scenario/scenario.hpp"
#include "wbc_runner.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

namespace {

using detail::WbcRunner;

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

struct ModelAndWorld {
  std::unique_ptr<robot::RobotModel> model;
  std::unique_ptr<sim::World> world;
};

// The robot's model is compiled once: a world without a platform adds only geoms and lights to
// the robot, so the controller's model is a copy of the world's (the same bodies, joints and
// actuators as a compile of the robot alone; the meshes are not processed twice). A platform
// adds a joint: then the robot is compiled alone first (the drive's gains need its mass).
ModelAndWorld buildWorld(const ScenarioSpec& spec) {
  ModelAndWorld mw;
  // The world checks names against the model; its errors belong to this scenario file.
  try {
    if (spec.world.platform) {
      mw.model = std::make_unique<robot::RobotModel>(robot::loadRobotDescription(spec.robot_file));
      mw.world = std::make_unique<sim::World>(*mw.model, spec.world);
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
      mw.model = std::make_unique<robot::RobotModel>(
          desc, std::shared_ptr<mjModel>(mj_copyModel(nullptr, world_mj.get()), mj_deleteModel));
      mw.world = std::make_unique<sim::World>(*mw.model, spec.world, std::move(world_mj));
    }
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(spec.file.string(), e.field(), e.message());
  }
  return mw;
}

// Removes metrics.json first (a directory without it is an incomplete run), then every output
// of an earlier run, so that nothing of it passes as this one's.
void clearRunDirectory(const fs::path& out) {
  fs::create_directories(out);
  std::error_code ec;
  fs::remove(out / "metrics.json", ec);
  fs::remove(out / "video.mp4", ec);
  fs::remove(out / "log.csv", ec);
  for (const auto& png : LogSchema::plotFiles()) fs::remove(out / png, ec);
}

std::unique_ptr<io::VideoRecorder> openVideo(const ScenarioSpec& spec, const RunOptions& options,
                                             const robot::RobotModel& model,
                                             const sim::World& world) {
  if (!options.video) return nullptr;
  io::VideoOptions vo;
  vo.path = options.out_dir / "video.mp4";
  vo.width = spec.video.width;
  vo.height = spec.video.height;
  vo.fps = spec.video.fps;
  vo.track_body = model.description().base_body;
  vo.distance_m = spec.video.distance_m;
  vo.azimuth_rad = spec.video.azimuth_rad;
  vo.elevation_rad = spec.video.elevation_rad;
  return std::make_unique<io::VideoRecorder>(world.mj(), vo);
}

MetricsSetup metricsSetup(const ScenarioSpec& spec, const robot::RobotModel& model,
                          const sim::World& world, const robot::RobotData& data,
                          const WbcRunner* runner, int steps) {
  MetricsSetup s;
  s.weight_n = model.totalMass() * -model.gravity().z();
  s.duration_s = spec.duration_s;
  s.fall_height_fraction = spec.fall_height_fraction;
  s.com0_m = data.com();
  s.base_z0_m = world.q()[2];
  for (std::size_t i = 0; i < model.feet().size(); ++i) {
    const auto& frame = model.frames()[model.feet()[i]];
    s.feet.push_back({.half_extents_m = frame.half_extents,
                      .friction = frame.friction,
                      .p0_WS = world.foot(i).p_WS,
                      .R0_WS = world.foot(i).R_WS});
  }
  s.torque_limits_nm = model.torqueLimits();
  for (const auto& p : spec.world.pushes) {
    s.pushes.push_back({.body = p.body,
                        .direction = p.direction,
                        .start_s = p.start_s,
                        .duration_s = p.duration_s,
                        .impulse_ns = p.impulse()});
  }
  s.controller_report = runner != nullptr;
  s.single_leg = spec.single_leg.has_value();
  if (runner && spec.single_leg) {
    s.swing_foot = runner->swingFoot();
    s.swing_lifted_s = spec.single_leg->liftedTime();
  }
  s.expected_ticks = steps + 1;
  return s;
}

// The sensed part of tick record r (everything but the command and the controller's report).
// The feet's `released` flags are the runner's before this tick's update: those of the command
// that acted over the last step.
void senseTick(const sim::World& world, const robot::RobotData& data,
               const robot::RobotModel& model, const MetricsSetup& setup, const WbcRunner* runner,
               TickRecord* r) {
  r->t_s = world.time();
  r->com_m = data.com();
  r->momentum = data.centroidalMomentum();
  r->base_z_m = world.q()[2];
  const Eigen::Vector4d qb = world.q().segment<4>(3);
  const Eigen::Matrix3d R = Eigen::Quaterniond(qb[0], qb[1], qb[2], qb[3]).toRotationMatrix();
  r->base_tilt_rad = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
  for (std::size_t i = 0; i < r->feet.size(); ++i) {
    const sim::FootContact& fc = world.foot(i);
    FootTick& ft = r->feet[i];
    ft.wrench = fc.wrench;
    ft.contacts = fc.contacts;
    ft.p_WS = fc.p_WS;
    ft.R_WS = fc.R_WS;
    Eigen::Matrix<double, 6, 1> V, A;
    world.surfaceMotion(setup.feet[i].p0_WS, &ft.X_surface, &V, &A);
    ft.released = runner != nullptr && runner->footReleased(static_cast<int>(i));
  }
  r->other_contacts = world.otherContacts();
  r->self_contacts = world.selfContacts();
  r->push_force_n = world.pushForce();
  for (int i = 0; i < model.na(); ++i)
    r->q_actuated_rad[i] = world.q()[model.actuatedQposIndices()[i]];
  r->platform_position = world.platformPosition();
}

// The controller's part of tick record r, after its update.
void reportTick(const WbcRunner& runner, double tick_us, TickRecord* r) {
  const auto& rep = runner.report();
  r->solve_us = rep.solve_us;
  r->tick_us = tick_us;
  r->controller_ok = rep.ok;
  r->hard_slack = rep.hard_slack;
  r->com_ref_m = runner.comReference();
  r->swing_error_m = runner.swingError();
  r->swing_tracked = runner.swingTracked();
}

nlohmann::json levelsAtEnd(const WbcRunner& runner) {
  std::vector<nlohmann::json> levels;
  const auto& desc = runner.description();
  const auto* res = runner.report().result;
  for (std::size_t k = 0; res != nullptr && k < desc.levels.size(); ++k) {
    levels.push_back({{"name", desc.levels[k].name},
                      {"freedom", res->levels[k].freedom},
                      {"rank", res->levels[k].rank},
                      {"residual_norm", res->levels[k].residualNorm},
                      {"slack_norm", res->levels[k].slackNorm},
                      {"active_constraints", res->levels[k].activeConstraints},
                      {"skipped", res->levels[k].skipped}});
  }
  return levels;
}

}  // namespace

RunResult run(const ScenarioSpec& spec, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const ModelAndWorld mw = buildWorld(spec);
  const robot::RobotModel& model = *mw.model;
  sim::World& world = *mw.world;
  robot::RobotData data(model);
  data.update(world.q(), world.v());

  std::unique_ptr<JointPdController> joint_pd;
  std::unique_ptr<WbcRunner> wbc;
  if (spec.controller_type == "wbc") {
    wbc = std::make_unique<WbcRunner>(model, spec, data);
  } else {
    joint_pd = std::make_unique<JointPdController>(model, spec.controller, spec.file.string());
  }

  clearRunDirectory(options.out_dir);
  std::vector<std::string> foot_names;
  for (int f : model.feet()) foot_names.push_back(model.frames()[f].name);
  const LogSchema schema(foot_names, model.actuatedJointNames());
  const fs::path csv_path = options.out_dir / "log.csv";
  io::CsvWriter log(csv_path, schema.columns());
  std::unique_ptr<io::VideoRecorder> video = openVideo(spec, options, model, world);

  const int steps = static_cast<int>(std::lround(spec.duration_s / spec.world.control_dt));
  const int progress_every = static_cast<int>(std::lround(1.0 / spec.world.control_dt));
  RunMetrics metrics(metricsSetup(spec, model, world, data, wbc.get(), steps));
  TickRecord rec = TickRecord::sized(static_cast<int>(model.feet().size()), model.na());
  rec.com_ref_m = metrics.setup().com0_m;  // the joint PD's "reference"
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.na());
  WallSplit split(wall_start);
  split.lap(WallSplit::kSetup);
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) world.step(tau);
    split.lap(WallSplit::kPhysics);
    data.update(world.q(), world.v());
    split.lap(WallSplit::kModel);
    senseTick(world, data, model, metrics.setup(), wbc.get(), &rec);
    if (options.on_tick) options.on_tick(rec.t_s, data);
    if (wbc) {
      split.lap(WallSplit::kLogging);
      tau = wbc->tick(rec.t_s, world, data);
      reportTick(*wbc, 1e6 * split.lap(WallSplit::kController), &rec);
    } else {
      tau = (*joint_pd)(world.q(), world.v());
    }
    rec.tau_nm = tau;
    metrics.observe(rec);
    schema.writeRow(log, rec);
    if (video) video->addFrameIfDue(world.mjData_());
    if (options.progress && k > 0 && k % progress_every == 0) {
      std::fprintf(stderr, "sim %s: t = %.1f / %.1f s\n", spec.name.c_str(), rec.t_s,
                   spec.duration_s);
    }
    split.lap(WallSplit::kLogging);
  }
  log.close();
  if (video) video->close();
  split.lap(WallSplit::kLogging);

  if (options.plots) {
    schema.drawPlots(csv_path, options.out_dir, spec.name,
                     {.controller = wbc != nullptr,
                      .platform = spec.world.platform.has_value(),
                      .single_leg = spec.single_leg.has_value()});
  }
  split.lap(WallSplit::kPlots);

  RunInfo info;
  info.scenario = spec.name;
  info.robot = model.description().name;
  info.controller = wbc ? "wbc:" + wbc->description().name : "joint_pd";
  info.duration_s = spec.duration_s;
  for (const auto& p : spec.world.pushes) info.push_impulse_ns += p.impulse();
  info.applied_impulse_ns = world.appliedImpulse();
  if (wbc) info.levels_at_end = levelsAtEnd(*wbc);
  info.physics_integrator = sim::mujocoIntegratorName(world.mj()->opt.integrator);
  info.video = video ? "written" : "off";
  info.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  info.wall_time_split = split.toJson();
  RunResult result{.metrics = metrics.figures(), .json = {}};
  result.json = metricsJson(result.metrics, info);
  io::writeJsonFile(options.out_dir / "metrics.json", io::encodeNonFinite(result.json));
  return result;
}

nlohmann::json runScenario(const ScenarioSpec& spec, const RunOptions& options) {
  return run(spec, options).json;
}

}  // namespace mocca::scenario
