// Running a scenario: the world and controller set-up, the control loop, and the run directory's
// outputs (log.csv through LogSchema, plots, video, metrics.json through RunMetrics).
//
// One index space for feet: the robot model's feet() order (the world's, the log's, the
// metrics'). The whole-body controller's contacts (the motion generator's slots) have their own
// order; motion::ContactSlots maps them.
//
// A whole-body-controlled tick (docs/motion.md "Motion generators"): the sensor snapshot and the
// controller's model data at its state → the motion generator (Standing, or SingleLeg for a
// single_leg scenario) → the momentum feedback law (applyFeedback) → the controller.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "mocca/common/error.hpp"
#include "mocca/feedback/lqr.hpp"
#include "mocca/io/json.hpp"
#include "mocca/motion/single_leg.hpp"
#include "mocca/motion/standing.hpp"
#include "mocca/motion/support_estimator.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/joint_pd.hpp"
#include "mocca/scenario/log_schema.hpp"
#include "mocca/scenario/metrics.hpp"
#include "mocca/scenario/scenario.hpp"
#include "mocca/video/video.hpp"
#include "mocca/wbc/controller.hpp"
#include "perturbation_run.hpp"
#include "plan_run.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

namespace {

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
  std::unique_ptr<robot::RobotModel> model;  ///< the simulated robot's (true) model
  std::unique_ptr<sim::World> world;
  /// The controller's model when the scenario perturbs its masses (else the controller's is
  /// `model`).
  std::unique_ptr<robot::RobotModel> controller_model;
};

// The robot's model is compiled once: a world without a platform adds only geoms and lights to
// the robot, so the controller's model is a copy of the world's (the same bodies, joints and
// actuators as a compile of the robot alone; the meshes are not processed twice). A platform
// adds a joint: then the robot is compiled alone first (the drive's gains need its mass).
ModelAndWorld buildWorld(const ScenarioSpec& spec) {
  ModelAndWorld mw;
  // The world checks names against the model; its errors belong to this scenario file.
  try {
    // The simulated world: the scenario's, perturbed (stones, capture pushes).
    const sim::WorldSpec world_spec = spec.perturbations.any() ? simulatedWorld(spec) : spec.world;
    if (spec.world.platform) {
      mw.model = std::make_unique<robot::RobotModel>(robot::loadRobotDescription(spec.robot_file));
      mw.world = std::make_unique<sim::World>(*mw.model, world_spec);
    } else {
      const robot::RobotDescription desc = robot::loadRobotDescription(spec.robot_file);
      std::shared_ptr<mjModel> world_mj;
      try {
        world_mj = sim::World::compileModel(desc, world_spec, 0.0);
      } catch (const std::runtime_error&) {
        // A robot model that does not compile is the robot description's input error: let the
        // robot's own compile report it (file, field, MuJoCo's message), else rethrow.
        const robot::RobotModel robot_alone(desc);
        throw;
      }
      mw.model = std::make_unique<robot::RobotModel>(
          desc, std::shared_ptr<mjModel>(mj_copyModel(nullptr, world_mj.get()), mj_deleteModel));
      mw.world = std::make_unique<sim::World>(*mw.model, world_spec, std::move(world_mj));
    }
    mw.controller_model = controllerModel(spec, *mw.model);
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

std::unique_ptr<video::VideoRecorder> openVideo(const ScenarioSpec& spec, const RunOptions& options,
                                                const robot::RobotModel& model,
                                                const sim::World& world) {
  if (!options.video) return nullptr;
  video::VideoOptions vo;
  vo.path = options.out_dir / "video.mp4";
  vo.width = spec.video.width;
  vo.height = spec.video.height;
  vo.fps = spec.video.fps;
  vo.track_body = model.description().base_body;
  vo.distance_m = spec.video.distance_m;
  vo.azimuth_rad = spec.video.azimuth_rad;
  vo.elevation_rad = spec.video.elevation_rad;
  return std::make_unique<video::VideoRecorder>(world.mj(), vo);
}

// The whole-body control stack of a "wbc" scenario: the controller, the momentum feedback law of
// its description, the motion generator, and the buffers of one tick (sized here, reused).
struct WbcStack {
  wbc::ControllerDescription desc;
  std::unique_ptr<wbc::WholeBodyController> controller;
  motion::ContactSlots slots;
  std::unique_ptr<feedback::MomentumFeedback> law;
  std::unique_ptr<motion::MotionGenerator> generator;
  const motion::SingleLeg* single_leg = nullptr;  ///< the generator, for a single_leg scenario
  motion::MotionOutput out;
  feedback::FeedbackOutput feedback;
  std::vector<motion::SupportMotion> support;  ///< per slot
  /// On a platform: the support's motion estimated from the soles' twists (no-slip); without
  /// one the support is known static (identity and zeros).
  std::unique_ptr<motion::SupportEstimator> support_estimator;
  /// A scenario with a plan: its planner output, feedback law and metrics (the generator is
  /// its PlanFollower, the law its law).
  std::unique_ptr<detail::PlanStack> plan;
  PlanTick plan_tick;  ///< the plan metrics' tick buffer

  /// The swing foot's feet() index (single leg), else −1.
  int swingFoot() const { return single_leg ? slots.foot[single_leg->swingSlot()] : -1; }
  /// The controller's contact for robot foot `foot` (feet() index) is released in the current
  /// references (those of the last tick).
  bool footReleased(int foot) const {
    const int s = slots.slot_of_foot[foot];
    return s >= 0 && !out.refs.contacts[s].active;
  }
};

motion::SingleLegParams singleLegParams(const SingleLegSpec& leg) {
  motion::SingleLegParams p;
  p.shift_start_s = leg.shift_start_s;
  p.shift_duration_s = leg.shift_duration_s;
  p.unload_duration_s = leg.unload_duration_s;
  p.lift_height_m = leg.lift_height_m;
  p.lift_duration_s = leg.lift_duration_s;
  p.swing_amplitude_m = leg.swing_amplitude_m;
  p.swing_frequency_hz = leg.swing_frequency_hz;
  return p;
}

// The description's feedback law: the momentum PD with its gains, or the stationary LQR about the
// initial CoM and soles (every non-empty subset of the slots; evaluate() picks by the measured
// contact set and the planned load shares).
std::unique_ptr<feedback::MomentumFeedback> makeFeedbackLaw(const robot::RobotModel& model,
                                                            const WbcStack& w,
                                                            const robot::RobotData& d0) {
  if (w.desc.feedback_type == wbc::MomentumFeedbackType::kPd) {
    return std::make_unique<feedback::MomentumPd>(model.totalMass(), w.desc.kp_com, w.desc.kd_com,
                                                  w.desc.kd_kappa, w.desc.cop_bound,
                                                  model.gravity());
  }
  std::vector<contact::ContactSurface> soles;
  for (int s = 0; s < w.slots.size(); ++s) {
    const robot::Frame& f = model.frames()[w.slots.frame[s]];
    contact::ContactSurface c;
    c.p_WC = d0.position(w.slots.frame[s]);
    c.R_WC = d0.rotation(w.slots.frame[s]);
    c.half_extents = f.half_extents;
    c.friction = f.friction;
    c.type = f.half_extents.minCoeff() > 0.0 ? contact::ContactType::kSurface
                                             : contact::ContactType::kPoint;
    soles.push_back(c);
  }
  return std::make_unique<feedback::StationaryLqr>(model.totalMass(), d0.com(), soles, w.desc.lqr,
                                                   std::vector<double>{0.25, 0.1, 0.05, 0.02},
                                                   model.gravity(), w.desc.cop_bound);
}

// @param d0 the model data at the initial state. @throws InputError (the scenario's file) for a
//        controller contact that is not a robot foot or a single-leg support that is not a
//        controller contact.
std::unique_ptr<WbcStack> makeWbcStack(const robot::RobotModel& model, const ScenarioSpec& spec,
                                       const robot::RobotData& d0) {
  auto w = std::make_unique<WbcStack>();
  w->desc = wbc::loadControllerDescription(spec.wbc_description, model);
  w->controller = std::make_unique<wbc::WholeBodyController>(model, w->desc, spec.world.control_dt);
  std::vector<int> frames;
  for (const auto& c : w->controller->contacts()) frames.push_back(c.frame);
  try {
    w->slots = motion::ContactSlots::of(model, frames);
  } catch (const InputError& e) {
    throw InputError(spec.file.string(), "controller.contacts", e.message());
  }
  if (spec.plan_file) {
    w->plan = std::make_unique<detail::PlanStack>();
    w->generator = detail::makePlanStack(model, w->slots, spec, w->desc, d0, w->plan.get());
  } else if (spec.single_leg) {
    const int support = w->controller->contactIndex(spec.single_leg->support);
    if (support < 0) {
      throw InputError(spec.file.string(), "single_leg.support",
                       "'" + spec.single_leg->support + "' is not a contact of controller '" +
                           w->desc.name + "'");
    }
    if (w->slots.size() != 2) {
      throw InputError(spec.file.string(), "single_leg",
                       "needs a controller with two contacts, '" + w->desc.name + "' has " +
                           std::to_string(w->slots.size()));
    }
    auto leg = std::make_unique<motion::SingleLeg>(model, w->slots,
                                                   singleLegParams(*spec.single_leg), support, d0);
    w->single_leg = leg.get();
    w->generator = std::move(leg);
  } else {
    w->generator = std::make_unique<motion::Standing>(model, w->slots, d0);
  }
  w->law = w->plan ? std::move(w->plan->law) : makeFeedbackLaw(model, *w, d0);
  w->out = w->generator->makeOutput();
  w->support.resize(w->slots.size());
  if (spec.world.platform) {
    w->support_estimator =
        std::make_unique<motion::SupportEstimator>(w->slots, spec.world.control_dt);
  }
  return w;
}

// One whole-body-controlled tick at the world's sensed state (`data` already updated there):
// the torques (na) [N·m]. The controller reads the sensor snapshot only: on a platform the
// support's motion is estimated from the soles' twists (motion::SupportEstimator), never read
// from the platform's joint.
const Eigen::VectorXd& wbcTick(const robot::SensorSnapshot& sensors, const robot::RobotData& data,
                               WbcStack* w) {
  if (w->support_estimator) w->support_estimator->update(sensors, data, w->out.refs, w->support);
  motion::Replanner* replanner = w->plan ? w->plan->replanner.get() : nullptr;
  if (replanner) replanner->beforeUpdate(sensors.time, w->plan->follower, &w->law);
  w->generator->update(sensors, data, w->support, &w->out);
  if (replanner) {
    replanner->afterUpdate(sensors.time, motion::measuredState(data), *w->plan->follower);
  }
  // A plan's feedback law runs on its trajectory's clock (the plan's, held while a late
  // touchdown is awaited, minus the start of a re-planned trajectory).
  const double t_law = w->plan ? w->plan->follower->trajectoryTime() : sensors.time;
  motion::applyFeedback(*w->law, t_law, data, &w->feedback, &w->out);
  // `data` is at the world's sensed state already: the controller reuses it.
  return w->controller->update(data, w->out.refs);
}

MetricsSetup metricsSetup(const ScenarioSpec& spec, const robot::RobotModel& model,
                          const sim::World& world, const robot::RobotData& data,
                          const WbcStack* runner, int steps) {
  MetricsSetup s;
  s.weight_n = model.totalMass() * -model.gravity().z();
  s.duration_s = spec.duration_s;
  s.fall_height_fraction = spec.fall_height_fraction;
  s.com0_m = data.com();
  s.base_z0_m = world.q()[2];
  for (std::size_t i = 0; i < model.feet().size(); ++i) {
    const auto& frame = model.frames()[model.feet()[i]];
    s.feet.push_back({.name = frame.name,
                      .half_extents_m = frame.half_extents,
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
  setupCriteria(spec, model, &s);
  return s;
}

// The sensed part of tick record r (everything but the command and the controller's report).
// The feet's `released` flags are the runner's before this tick's update: those of the command
// that acted over the last step.
void senseTick(const sim::World& world, const robot::RobotData& data,
               const robot::RobotModel& model, const MetricsSetup& setup, const WbcStack* runner,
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
  for (int i = 0; i < model.na(); ++i) {
    r->q_actuated_rad[i] = world.q()[model.actuatedQposIndices()[i]];
    r->v_actuated_rad_s[i] = world.v()[model.actuatedDofs()[i]];
  }
  r->platform_position = world.platformPosition();
}

// Realised minus desired momentum rate after the controller's update: the rate of its solved
// contact wrenches λ (x = [v̇; λ], sole frames) about the measured CoM plus gravity, minus the
// desired rate it was given. Zero after a fallback (no solution acted).
Eigen::Matrix<double, 6, 1> momentumRateError(const robot::RobotModel& model,
                                              const WbcStack& runner) {
  Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Zero();
  const wbc::WholeBodyController& c = *runner.controller;
  const Eigen::VectorXd& x = c.solution();
  const auto& contacts = c.contacts();
  const Eigen::Index nv = x.size() - 6 * static_cast<Eigen::Index>(contacts.size());
  if (!c.report().ok || !x.allFinite() || nv < 0) return e;
  const robot::RobotData& d = c.data();
  e.head<3>() = model.totalMass() * model.gravity();
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const auto lambda = x.segment<6>(nv + 6 * static_cast<Eigen::Index>(i));
    const Eigen::Matrix3d& R = d.rotation(contacts[i].frame);
    const Eigen::Vector3d f = R * lambda.head<3>();
    e.head<3>() += f;
    e.tail<3>() += R * lambda.tail<3>() + (d.position(contacts[i].frame) - d.com()).cross(f);
  }
  return e - runner.out.refs.momentum_rate;
}

// The controller's part of tick record r, after its update.
void reportTick(const robot::RobotModel& model, const WbcStack& runner, double tick_us,
                TickRecord* r) {
  r->momentum_rate_error = momentumRateError(model, runner);
  const auto& rep = runner.controller->report();
  r->solve_us = rep.solve_us;
  r->tick_us = tick_us;
  r->controller_ok = rep.ok;
  r->fallback_reason = rep.fallback;
  r->torque_ratio_unclamped = rep.max_torque_ratio;
  r->torque_rows_at_limit = rep.torque_rows_at_limit;
  r->hard_slack = rep.hard_slack;
  r->com_ref_m = runner.out.momentum.state.r;
  r->swing_error_m = runner.out.swing_error_m;
  r->swing_tracked = runner.out.swing_tracked;
}

nlohmann::json levelsAtEnd(const WbcStack& runner) {
  std::vector<nlohmann::json> levels;
  const auto& desc = runner.desc;
  const auto* res = runner.controller->report().result;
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

// A run in progress: the world and its controller, the log, the video and the metrics. The
// constructor sets up (in this order: the world, the controller, the cleared run directory, the
// The sole wrenches the controller reads with Gaussian noise (perturbations.sole_wrench_noise):
// a copy of the snapshot (no allocation after the first tick: the sizes stay), the noise drawn by
// Box–Muller from a 64-bit Mersenne Twister (the same numbers on every platform).
class SoleWrenchNoiser {
 public:
  explicit SoleWrenchNoiser(const SoleWrenchNoise& n) : noise_(n), rng_(n.seed) {}
  const robot::SensorSnapshot& apply(const robot::SensorSnapshot& truth) {
    noisy_ = truth;
    for (auto& foot : noisy_.feet) {
      for (int k = 0; k < 6; ++k) {
        foot.wrench_S[k] += (k < 3 ? noise_.force_n : noise_.torque_nm) * gauss();
      }
    }
    return noisy_;
  }

 private:
  double uniform() { return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)
  double gauss() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform())), a = 2.0 * std::numbers::pi * uniform();
    spare_ = r * std::sin(a);
    have_spare_ = true;
    return r * std::cos(a);
  }
  SoleWrenchNoise noise_;
  std::mt19937_64 rng_;
  robot::SensorSnapshot noisy_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

// log, the video); tick(k) runs control tick k; finish() writes the plots and metrics.json.
class ScenarioRun {
 public:
  ScenarioRun(const ScenarioSpec& spec, const RunOptions& options,
              std::chrono::steady_clock::time_point wall_start)
      : spec_(detail::withPlanTerrain(spec)),
        options_(options),
        wall_start_(wall_start),
        mw_(buildWorld(spec_)),
        model_(*mw_.model),
        world_(*mw_.world),
        data_(model_),
        cmodel_(mw_.controller_model ? *mw_.controller_model : model_),
        cdata_own_(mw_.controller_model ? std::make_unique<robot::RobotData>(cmodel_) : nullptr),
        cdata_(cdata_own_ ? cdata_own_.get() : &data_),
        perturb_(spec_, spec_.world.pushes.size()),
        split_(wall_start) {
    updateData();
    if (spec_.controller_type == "wbc") {
      wbc_ = makeWbcStack(cmodel_, spec_, *cdata_);
      if (spec_.perturbations.sole_wrench_noise.any()) {
        noiser_ = std::make_unique<SoleWrenchNoiser>(spec_.perturbations.sole_wrench_noise);
      }
    } else {
      joint_pd_ = std::make_unique<JointPdController>(model_, spec.controller, spec.file.string());
    }
    // A perturbed initial state: after the plan and the references were made from the nominal.
    perturb_.applyInitialState(model_, &world_);
    updateData();
    clearRunDirectory(options.out_dir);
    std::vector<std::string> foot_names;
    for (int f : model_.feet()) foot_names.push_back(model_.frames()[f].name);
    std::vector<std::string> leg_joints;
    const std::vector<int> leg = legOfActuatedJoints(model_);
    for (int a = 0; a < model_.na(); ++a)
      if (leg[a] >= 0) leg_joints.push_back(model_.actuatedJointNames()[a]);
    schema_ = std::make_unique<LogSchema>(foot_names, model_.actuatedJointNames(), leg_joints);
    log_ = std::make_unique<io::CsvWriter>(csvPath(), schema_->columns());
    video_ = openVideo(spec, options, model_, world_);
    steps_ = static_cast<int>(std::lround(spec.duration_s / spec.world.control_dt));
    progress_every_ = static_cast<int>(std::lround(1.0 / spec.world.control_dt));
    metrics_ =
        std::make_unique<RunMetrics>(metricsSetup(spec, model_, world_, data_, wbc_.get(), steps_));
    rec_ = TickRecord::sized(static_cast<int>(model_.feet().size()), model_.na());
    rec_.com_ref_m = metrics_->setup().com0_m;  // the joint PD's "reference"
    tau_ = Eigen::VectorXd::Zero(model_.na());
    split_.lap(WallSplit::kSetup);
  }

  int steps() const { return steps_; }

  // Control tick k (k > 0: after a step with the last torques): sense, call back, control,
  // observe, log. false: the motion layer failed (a stumble, a missed step): the run ends.
  bool tick(int k) {
    if (k > 0) world_.step(tau_);
    split_.lap(WallSplit::kPhysics);
    updateData();
    split_.lap(WallSplit::kModel);
    senseTick(world_, data_, model_, metrics_->setup(), wbc_.get(), &rec_);
    if (options_.on_tick) options_.on_tick(rec_.t_s, data_);
    if (wbc_) {
      split_.lap(WallSplit::kLogging);
      tau_ = wbcTick(noiser_ ? noiser_->apply(world_.sensors()) : world_.sensors(), *cdata_,
                     wbc_.get());
      reportTick(cmodel_, *wbc_, 1e6 * split_.lap(WallSplit::kController), &rec_);
      if (wbc_->plan) {
        detail::observePlanTick(*wbc_->plan->follower, wbc_->out, model_, data_, world_.sensors(),
                                wbc_->controller->report().ok, rec_.other_contacts,
                                &wbc_->plan_tick, wbc_->plan->metrics.get());
      }
    } else {
      tau_ = (*joint_pd_)(world_.q(), world_.v());
    }
    rec_.tau_nm = tau_;
    metrics_->observe(rec_);
    schema_->writeRow(*log_, rec_);
    if (video_) video_->addFrameIfDue(world_.mjData_());
    perturb_.beforeStep(rec_.t_s, spec_.world.control_dt, model_, data_, &world_);
    if (options_.progress && k > 0 && k % progress_every_ == 0) {
      std::fprintf(stderr, "sim %s: t = %.1f / %.1f s\n", spec_.name.c_str(), rec_.t_s,
                   spec_.duration_s);
    }
    split_.lap(WallSplit::kLogging);
    return !(wbc_ && wbc_->out.failure != nullptr);
  }

  // Closes the log and the video, draws the plots and writes metrics.json (last).
  RunResult finish() {
    log_->close();
    if (video_) video_->close();
    split_.lap(WallSplit::kLogging);
    if (options_.plots) {
      schema_->drawPlots(csvPath(), options_.out_dir, spec_.name,
                         {.controller = wbc_ != nullptr,
                          .platform = spec_.world.platform.has_value(),
                          .single_leg = spec_.single_leg.has_value()});
    }
    split_.lap(WallSplit::kPlots);
    RunResult result{.metrics = metrics_->figures(), .json = {}};
    result.json = metricsJson(result.metrics, info());
    if (wbc_ && wbc_->plan) {
      const auto& p = *wbc_->plan;
      // Placement against the simulated surfaces (a perturbed stone's contacts moved with it).
      result.json["plan"] =
          p.metrics->toJson(perturb_.onSimulatedSurfaces(*p.follower), p.slot_names);
      result.json["plan"]["planner"] = p.summary();
      result.json["plan"]["replan"] = p.replanSummary();
      result.json["plan"]["retimed_swings"] = p.follower->retimedSwings();
      result.json["plan"]["swings_short_of_clearance"] = p.follower->clearanceShortfalls();
      // The plan's criteria join the run's verdict (docs/outputs.md "plan").
      if (!result.json["plan"]["passed"].get<bool>()) {
        std::string failed;
        for (const auto& [name, c] : result.json["plan"]["criteria"].items()) {
          if (c["verdict"] == "fail") failed += (failed.empty() ? "" : ", ") + name;
        }
        const std::string before = result.json["success"].get<bool>()
                                       ? std::string()
                                       : result.json["status"].get<std::string>() + "; ";
        result.json["success"] = false;
        result.json["status"] = before + "plan criteria failed: " + failed;
      }
    }
    if (spec_.perturbations.any()) result.json["perturbations"] = perturb_.report(model_, cmodel_);
    io::writeJsonFile(options_.out_dir / "metrics.json", io::encodeNonFinite(result.json));
    return result;
  }

 private:
  fs::path csvPath() const { return options_.out_dir / "log.csv"; }

  // The model data at the world's state: the true model's, and the controller's if it differs.
  void updateData() {
    data_.update(world_.q(), world_.v());
    if (cdata_ != &data_) cdata_->update(world_.q(), world_.v());
  }

  RunInfo info() const {
    RunInfo info;
    info.scenario = spec_.name;
    info.robot = model_.description().name;
    info.controller = wbc_ ? "wbc:" + wbc_->desc.name : "joint_pd";
    info.duration_s = spec_.duration_s;
    for (const auto& p : spec_.world.pushes) info.push_impulse_ns += p.impulse();
    info.applied_impulse_ns = world_.appliedImpulse();
    if (wbc_) info.levels_at_end = levelsAtEnd(*wbc_);
    info.physics_integrator = sim::mujocoIntegratorName(world_.mj()->opt.integrator);
    info.video = video_ ? "written" : "off";
    info.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    info.wall_time_split = split_.toJson();
    return info;
  }

  const ScenarioSpec spec_;  ///< the scenario, with the stones of its plan
  const RunOptions& options_;
  std::chrono::steady_clock::time_point wall_start_;
  ModelAndWorld mw_;
  const robot::RobotModel& model_;
  sim::World& world_;
  robot::RobotData data_;            ///< the true model's, for the metrics
  const robot::RobotModel& cmodel_;  ///< the controller's model (model_ unless perturbed)
  std::unique_ptr<robot::RobotData> cdata_own_;
  robot::RobotData* cdata_;  ///< the controller's model data (&data_ unless perturbed)
  detail::PerturbationRun perturb_;
  std::unique_ptr<JointPdController> joint_pd_;
  std::unique_ptr<WbcStack> wbc_;
  std::unique_ptr<SoleWrenchNoiser> noiser_;  ///< null without sole wrench noise
  std::unique_ptr<LogSchema> schema_;
  std::unique_ptr<io::CsvWriter> log_;
  std::unique_ptr<video::VideoRecorder> video_;
  int steps_ = 0, progress_every_ = 1;
  std::unique_ptr<RunMetrics> metrics_;
  TickRecord rec_;
  Eigen::VectorXd tau_;
  WallSplit split_;
};

}  // namespace

RunResult run(const ScenarioSpec& spec, const RunOptions& options) {
  ScenarioRun r(spec, options, std::chrono::steady_clock::now());
  for (int k = 0; k <= r.steps(); ++k) {
    if (!r.tick(k)) break;
  }
  return r.finish();
}

nlohmann::json runScenario(const ScenarioSpec& spec, const RunOptions& options) {
  return run(spec, options).json;
}

}  // namespace mocca::scenario
