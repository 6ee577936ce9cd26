#include "mocca/sim/world.hpp"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "collision_prefilter.hpp"
#include "mocca/common/check.hpp"
#include "mocca/common/error.hpp"
#include "mocca/common/smoothstep.hpp"

namespace mocca::sim {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(12);
  s << v.x() << " " << v.y() << " " << v.z();
  return s.str();
}

std::string quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  std::ostringstream s;
  s.precision(12);
  s << q.w() << " " << q.x() << " " << q.y() << " " << q.z();
  return s.str();
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Mirrors the robot's model folder into `dir`: with `strip_keyframes`, XML files are copied
// without their <keyframe> blocks (a keyframe sized for the robot alone is invalid once the world
// adds joints); every other entry is a symbolic link. MuJoCo 2.2.2 resolves nested includes and
// meshdir from the main file's folder, so the world file placed in `dir` sees the robot's files
// where they expect to be.
void mirrorModelFolder(const fs::path& src, const fs::path& dir, bool strip_keyframes) {
  static const std::regex keyframes(R"(<keyframe\b[\s\S]*?</keyframe>|<keyframe\s*/>)");
  for (const auto& entry : fs::directory_iterator(src)) {
    const fs::path target = dir / entry.path().filename();
    if (strip_keyframes && entry.is_regular_file() && entry.path().extension() == ".xml") {
      std::ofstream(target) << std::regex_replace(readFile(entry.path()), keyframes, "");
    } else {
      fs::create_symlink(fs::absolute(entry.path()), target);
    }
  }
}

}  // namespace

Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d MotionProfile::evaluate(double t) const {
  const double tau = t - start_s;
  if (tau <= 0.0 || amplitude == 0.0) return Eigen::Vector3d::Zero();
  const double w = 2.0 * kPi * frequency_hz;
  // s(τ) = cubicSmoothstep(τ / ramp); derivatives by the chain rule.
  double s = 1.0, ds = 0.0, dds = 0.0;
  if (ramp_s > 0.0 && tau < ramp_s) {
    const Scalar3 r = cubicSmoothstep(tau / ramp_s);
    s = r.x;
    ds = r.dx / ramp_s;
    dds = r.ddx / (ramp_s * ramp_s);
  }
  const double sn = std::sin(w * tau), cs = std::cos(w * tau);
  return amplitude * Eigen::Vector3d(s * sn, ds * sn + s * w * cs,
                                     dds * sn + 2.0 * ds * w * cs - s * w * w * sn);
}

double PushSpec::magnitude(double t) const {
  const double tau = t - start_s;
  if (tau < 0.0 || tau >= duration_s) return 0.0;
  if (shape == Shape::kRectangular) return peak_n;
  return peak_n * std::sin(kPi * tau / duration_s);
}

double PushSpec::impulse() const {
  return shape == Shape::kRectangular ? peak_n * duration_s : peak_n * duration_s * 2.0 / kPi;
}

Eigen::Vector2d FootContact::cop() const {
  const double fz = wrench[2];
  if (!(fz > 0.0)) return Eigen::Vector2d::Constant(std::nan(""));
  return Eigen::Vector2d(-wrench[4] / fz, wrench[3] / fz);
}

namespace {

void checkSpec(const WorldSpec& spec) {
  if (!(spec.control_dt > 0.0) || !(spec.physics_dt > 0.0) || spec.physics_dt > spec.control_dt) {
    throw InputError("", "world.physics_dt",
                     "needs 0 < physics_dt <= control_dt, got " + std::to_string(spec.physics_dt) +
                         " and " + std::to_string(spec.control_dt));
  }
  const int substeps = static_cast<int>(std::lround(spec.control_dt / spec.physics_dt));
  if (std::abs(substeps * spec.physics_dt - spec.control_dt) > 1e-12) {
    throw InputError("", "world.physics_dt", "must divide control_dt");
  }
  for (std::size_t i = 0; i < spec.stones.size(); ++i) {
    if (!(spec.stones[i].half_extents.minCoeff() > 0.0)) {
      throw InputError("", "world.stones[" + std::to_string(i) + "].half_extents",
                       "must be positive");
    }
    if (spec.stones[i].friction && !(*spec.stones[i].friction > 0.0)) {
      throw InputError("", "world.stones[" + std::to_string(i) + "].friction",
                       "must be positive, got " + std::to_string(*spec.stones[i].friction));
    }
  }
}

// The time constant of the platform board's contacts [s] (MuJoCo's solref, damping ratio 1): 3
// physics steps at the shipped 1 ms, above MuJoCo's floor of 2 steps (which it enforces; TALOS's
// own geoms ask for 1 ms, i.e. that floor).
constexpr double kPlatformContactTimeConstS = 0.003;

// A stiff PD drive of the platform (natural frequency 40 Hz for the board plus the robot's mass
// or inertia), with the reference velocity fed forward: F = kp (x_ref − x) + kv (ẋ_ref − ẋ).
void platformGains(const PlatformSpec& p, double robot_mass, double* kp, double* kv) {
  const double wn = 2.0 * kPi * 40.0;
  const bool rolling = p.kind == PlatformSpec::Kind::kRolling;
  const double load = rolling ? p.mass + robot_mass
                              : robot_mass * 1.0 + p.mass * (p.half_extents.squaredNorm()) / 3.0;
  *kp = wn * wn * load;
  *kv = 2.0 * wn * load;
}

// Removes a folder when it goes out of scope.
struct TempFolder {
  fs::path dir;
  ~TempFolder() {
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }
};

}  // namespace

const char* integratorName(WorldSpec::Integrator integrator) {
  switch (integrator) {
    case WorldSpec::Integrator::kModel:
      return "model";
    case WorldSpec::Integrator::kEuler:
      return "euler";
    case WorldSpec::Integrator::kImplicit:
      return "implicit";
    case WorldSpec::Integrator::kRk4:
      return "rk4";
  }
  return "?";
}

const char* mujocoIntegratorName(int mj_integrator) {
  switch (mj_integrator) {
    case mjINT_EULER:
      return "euler";
    case mjINT_RK4:
      return "rk4";
    case mjINT_IMPLICIT:
      return "implicit";
    default:
      return "?";
  }
}

std::shared_ptr<mjModel> World::compileModel(const robot::RobotDescription& robot,
                                             const WorldSpec& spec, double robot_mass) {
  checkSpec(spec);
  // The world file, in a private folder mirroring the robot's.
  char tmpl[] = "/tmp/mocca-world-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("cannot create a temporary folder");
  const TempFolder dir{tmpl};
  const fs::path robot_file = robot.simulation_model_file;
  // A platform adds a joint and an actuator: the robot's keyframes would not fit the world.
  mirrorModelFolder(robot_file.parent_path(), dir.dir,
                    /*strip_keyframes=*/spec.platform.has_value());
  const fs::path world_file = dir.dir / "mocca_world.xml";

  std::ostringstream x;
  x.precision(12);
  x << "<mujoco model=\"mocca_world\">\n"
    << "  <include file=\"" << robot_file.filename().string() << "\"/>\n"
    << "  <option timestep=\"" << spec.physics_dt << "\"/>\n"
    << "  <visual>\n    <global offwidth=\"1280\" offheight=\"720\"/>\n"
    << "    <headlight ambient=\"0.4 0.4 0.4\" diffuse=\"0.6 0.6 0.6\"/>\n  </visual>\n"
    << "  <asset>\n"
    << "    <texture name=\"mocca_grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.25 0.3 0.35\" "
       "rgb2=\"0.15 0.2 0.25\" width=\"512\" height=\"512\" mark=\"edge\" markrgb=\"0.6 0.6 "
       "0.6\"/>\n"
    << "    <material name=\"mocca_ground\" texture=\"mocca_grid\" texrepeat=\"8 8\" "
       "texuniform=\"true\"/>\n"
    << "  </asset>\n  <worldbody>\n"
    << "    <light name=\"mocca_sun\" directional=\"true\" pos=\"0 0 6\" dir=\"0.2 0.3 -1\" "
       "castshadow=\"false\"/>\n";
  auto contactWith = [](double friction) {
    std::ostringstream c;
    c.precision(12);
    c << "contype=\"1\" conaffinity=\"255\" condim=\"3\" friction=\"" << friction
      << " 0.005 0.0001\"";
    return c.str();
  };
  const std::string contact =
      contactWith(spec.friction) + (spec.friction_priority ? " priority=\"1\"" : "");
  if (spec.ground) {
    x << "    <geom name=\"mocca_ground\" type=\"plane\" size=\"0 0 0.1\" pos=\"0 0 "
      << spec.ground_height << "\" material=\"mocca_ground\" " << contact << "/>\n";
  }
  for (std::size_t i = 0; i < spec.stones.size(); ++i) {
    const auto& s = spec.stones[i];
    const Eigen::Matrix3d R = rotationFromRpy(s.rpy);
    const Eigen::Vector3d centre = s.top_center - R * Eigen::Vector3d(0, 0, s.half_extents.z());
    x << "    <geom name=\"mocca_stone_" << i << "\" type=\"box\" size=\"" << vec(s.half_extents)
      << "\" pos=\"" << vec(centre) << "\" quat=\"" << quat(R)
      << "\" rgba=\"0.55 0.5 0.45 1\" "
      // A stone's own friction must be the one that acts: MuJoCo combines two geoms' friction by
      // the maximum (the soles' may be higher) unless one has the higher priority.
      << (s.friction ? contactWith(*s.friction) + " priority=\"1\"" : contact) << "/>\n";
  }
  if (spec.platform) {
    const auto& p = *spec.platform;
    const Eigen::Vector3d axis = p.axis.normalized();
    const Eigen::Vector3d centre = p.top_center - Eigen::Vector3d(0, 0, p.half_extents.z());
    const bool rolling = p.kind == PlatformSpec::Kind::kRolling;
    x << "    <body name=\"mocca_platform\" pos=\"" << vec(centre) << "\">\n"
      << "      <joint name=\"mocca_platform_joint\" type=\"" << (rolling ? "slide" : "hinge")
      << "\" axis=\"" << vec(axis) << "\" pos=\"0 0 " << p.half_extents.z()
      << "\" damping=\"0\"/>\n"
      << "      <geom name=\"mocca_platform_board\" type=\"box\" size=\"" << vec(p.half_extents)
      << "\" mass=\"" << p.mass << "\" rgba=\"0.7 0.55 0.3 1\" "
      << contact
      // The board's own contact, whatever the robot's geoms say (priority: MuJoCo then takes
      // this geom's solref and friction for its contacts): a stiff rigid board (docs/scenario.md
      // "The platforms"). MuJoCo's default 0.02 s lets a loaded sole creep on it in
      // proportion to its tangential force and to that time constant.
      << " priority=\"1\" solref=\"" << kPlatformContactTimeConstS << " 1\"/>\n"
      << "    </body>\n";
    double kp = 0.0, kv = 0.0;
    platformGains(p, robot_mass, &kp, &kv);
    x << "  </worldbody>\n  <actuator>\n"
      << "    <general name=\"mocca_platform_drive\" joint=\"mocca_platform_joint\" "
         "gaintype=\"fixed\" biastype=\"affine\" gainprm=\""
      << kp << "\" biasprm=\"0 " << -kp << " " << -kv << "\"/>\n"
      << "  </actuator>\n";
  } else {
    x << "  </worldbody>\n";
  }
  x << "</mujoco>\n";
  std::ofstream(world_file) << x.str();

  try {
    return robot::loadMjModel(world_file);
  } catch (const InputError& e) {
    throw std::runtime_error(std::string("the generated world does not load: ") + e.what());
  }
}

World::World(const robot::RobotModel& robot, const WorldSpec& spec)
    : World(robot, spec, compileModel(robot.description(), spec, robot.totalMass())) {}

World::World(const robot::RobotModel& robot, const WorldSpec& spec,
             std::shared_ptr<mjModel> compiled)
    : robot_(&robot), spec_(spec), model_(std::move(compiled)), data_(nullptr, mj_deleteData) {
  checkSpec(spec);
  if (model_ == nullptr) throw std::runtime_error("World: no world model given");
  substeps_ = static_cast<int>(std::lround(spec.control_dt / spec.physics_dt));
  if (spec.platform) platformGains(*spec.platform, robot.totalMass(), &platform_kp_, &platform_kv_);
  switch (spec.integrator) {
    case WorldSpec::Integrator::kModel:
      break;
    case WorldSpec::Integrator::kEuler:
      model_->opt.integrator = mjINT_EULER;
      break;
    case WorldSpec::Integrator::kImplicit:
      model_->opt.integrator = mjINT_IMPLICIT;
      break;
    case WorldSpec::Integrator::kRk4:
      model_->opt.integrator = mjINT_RK4;
      break;
  }
  data_.reset(mj_makeData(model_.get()));
  const mjModel* m = model_.get();
  const mjModel* r = robot.mj();
  // The include comes first: robot bodies, joints and actuators keep their ids. Check it.
  robot_nbody_ = r->nbody;
  for (int b = 1; b < r->nbody; ++b) {
    const char* a = mj_id2name(m, mjOBJ_BODY, b);
    const char* c = mj_id2name(r, mjOBJ_BODY, b);
    if ((a == nullptr) != (c == nullptr) || (a != nullptr && std::string(a) != c)) {
      throw std::runtime_error("world body order differs from the robot's (body " +
                               std::to_string(b) + ")");
    }
  }
  if (m->nq < r->nq || m->nv < r->nv || m->nu < r->nu) {
    throw std::runtime_error("the world model lost robot joints or actuators");
  }
  for (std::size_t i = 0; i < spec.pushes.size(); ++i) {
    // "base" names the robot's floating base whatever its body is called.
    const std::string& name = spec.pushes[i].body == "base" && mj_name2id(m, mjOBJ_BODY, "base") < 0
                                  ? robot.description().base_body
                                  : spec.pushes[i].body;
    const int b = mj_name2id(m, mjOBJ_BODY, name.c_str());
    if (b <= 0 || b >= robot_nbody_) {
      std::string names;
      const auto bodies = robot.bodyNames();  // body 0 is MuJoCo's world, not a robot body
      for (std::size_t k = 1; k < bodies.size(); ++k)
        names += (names.empty() ? "" : ", ") + bodies[k];
      throw InputError(
          "", "world.pushes[" + std::to_string(i) + "].body",
          "'" + spec.pushes[i].body + "' is not a robot body (they are: " + names + ")");
    }
    push_bodies_.push_back(b);
  }
  if (spec.platform) {
    platform_joint_ = mj_name2id(m, mjOBJ_JOINT, "mocca_platform_joint");
    platform_actuator_ = mj_name2id(m, mjOBJ_ACTUATOR, "mocca_platform_drive");
    // MuJoCo's Euler integrates joint damping implicitly but an actuator's velocity term
    // explicitly: the drive's damping is stiff (kv h / I ≈ 7 for the tilting board alone; the
    // hinge diverged within 25 ms), so with Euler it becomes the joint's damping, the same force
    // −kv ẋ, integrated implicitly as the implicit integrator does with the actuator term.
    if (model_->opt.integrator == mjINT_EULER) {
      model_->dof_damping[model_->jnt_dofadr[platform_joint_]] =
          -model_->actuator_biasprm[mjNBIAS * platform_actuator_ + 2];
      model_->actuator_biasprm[mjNBIAS * platform_actuator_ + 2] = 0.0;
    }
  }
  if (!spec.self_collision) disableSelfCollision();
  if (spec.collision_prefilter) prefilter_ = std::make_unique<detail::CollisionPrefilter>(m);
  feet_.resize(robot.feet().size());
  foot_of_body_.assign(m->nbody, -1);
  for (std::size_t i = 0; i < robot.feet().size(); ++i) {
    foot_of_body_[robot.frames()[robot.feet()[i]].body] = static_cast<int>(i);
  }
  sensors_.resize(robot);
  base_dof_ = robot.baseDof();
  base_qpos_ = m->jnt_qposadr[m->dof_jntid[base_dof_]];
  reset(robot.nominalConfiguration(), Eigen::VectorXd::Zero(r->nv));
}

World::~World() = default;

bool World::collisionPrefilterActive() const { return prefilter_ && prefilter_->registered(); }

void World::disableSelfCollision() {
  // MuJoCo tests geoms a and b when (contype_a & conaffinity_b) || (contype_b & conaffinity_a).
  // A robot geom that collides with some environment geom (the world body's, the platform's)
  // gets contype 0 and conaffinity kRobotBit, and every environment geom that collides with
  // anything gets kRobotBit in its contype: robot pairs fail the test, each robot geom meets the
  // environment, and environment pairs keep their own bits. Exact when the environment geoms
  // share one filter (mocca's ground, stones and platform all have contype 1, conaffinity 255).
  constexpr int kRobotBit = 1 << 30;
  mjModel* m = model_.get();
  auto isRobot = [&](int g) {
    const int b = m->geom_bodyid[g];
    return b > 0 && b < robot_nbody_;
  };
  auto collides = [&](int a, int b) {
    return (m->geom_contype[a] & m->geom_conaffinity[b]) != 0 ||
           (m->geom_contype[b] & m->geom_conaffinity[a]) != 0;
  };
  std::vector<char> meets_environment(m->ngeom, 0);
  for (int g = 0; g < m->ngeom; ++g) {
    if (!isRobot(g)) continue;
    for (int e = 0; e < m->ngeom && !meets_environment[g]; ++e) {
      if (!isRobot(e) && collides(g, e)) meets_environment[g] = 1;
    }
  }
  for (int g = 0; g < m->ngeom; ++g) {
    if (isRobot(g)) {
      m->geom_contype[g] = 0;
      m->geom_conaffinity[g] = meets_environment[g] ? kRobotBit : 0;
    } else if (m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0) {
      m->geom_contype[g] |= kRobotBit;
    }
  }
}

void World::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  checkSize("World::reset", "q (nq)", q.size(), robot_->nq());
  checkSize("World::reset", "v (nv)", v.size(), robot_->nv());
  mj_resetData(m, d);
  mju_copy(d->qpos, q.data(), robot_->nq());
  mju_copy(d->qvel, v.data(), robot_->nv());
  if (platform_joint_ >= 0) {
    const Eigen::Vector3d x = spec_.platform->profile.evaluate(0.0);
    d->qpos[m->jnt_qposadr[platform_joint_]] = x[0];
    d->qvel[m->jnt_dofadr[platform_joint_]] = x[1];
  }
  applied_impulse_ = 0.0;
  push_force_.setZero();
  drivePlatform(0.0);
  mj_forward(m, d);
  sense();
}

void World::applyPushes(double t, bool kinematics_current) {
  mjData* d = data_.get();
  mju_zero(d->xfrc_applied, 6 * model_->nbody);
  push_force_.setZero();
  bool active = false;
  for (const auto& p : spec_.pushes) active = active || p.magnitude(t) != 0.0;
  if (!active) return;
  // The lever arm must be that of the state about to be simulated: refresh the kinematics unless
  // they are of this state already.
  if (!kinematics_current) mj_kinematics(model_.get(), d);
  for (std::size_t i = 0; i < spec_.pushes.size(); ++i) {
    const auto& p = spec_.pushes[i];
    const double mag = p.magnitude(t);
    if (mag == 0.0) continue;
    const int b = push_bodies_[i];
    const Eigen::Vector3d F = mag * p.direction.normalized();
    // xfrc_applied acts at the body's CoM: a force at another point adds (p − xipos) × F.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * b);
    const Eigen::Vector3d p_W = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * b) + R * p.point_B;
    const Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b);
    Eigen::Map<Eigen::Vector3d>(d->xfrc_applied + 6 * b) += F;
    Eigen::Map<Eigen::Vector3d>(d->xfrc_applied + 6 * b + 3) += (p_W - c).cross(F);
    push_force_ += F;
  }
}

void World::drivePlatform(double t) {
  if (platform_actuator_ < 0) return;
  const Eigen::Vector3d x = spec_.platform->profile.evaluate(t);
  data_->ctrl[platform_actuator_] = x[0] + platform_kv_ / platform_kp_ * x[1];
}

void World::step(const Eigen::VectorXd& tau) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const auto& ids = robot_->actuatorIds();
  const auto& gears = robot_->actuatorGears();
  checkSize("World::step", "tau (na)", tau.size(), robot_->na());
  for (int i = 0; i < robot_->na(); ++i) d->ctrl[ids[i]] = tau[i] / gears[i];
  for (int k = 0; k < substeps_; ++k) {
    // The first substep starts from a state whose position and velocity stages have run
    // (reset()'s mj_forward, or the end of the previous step()); later ones from an mj_step,
    // which leaves the kinematics before its integration.
    applyPushes(d->time, k == 0);
    drivePlatform(d->time + m->opt.timestep);
    applied_impulse_ += push_force_.norm() * m->opt.timestep;
    // Those stages (collision detection included) are of this very state: the first substep
    // only needs the acceleration stage with the new controls and the integration (mj_step2;
    // it has no RK4, so that integrator takes the full step).
    if (k == 0 && m->opt.integrator != mjINT_RK4) {
      mj_step2(m, d);
    } else {
      mj_step(m, d);
    }
  }
  // The measured contact wrenches are the forces of the constraint solve that drove this step:
  // the forces that acted. They are read before the new state's position stage replaces the
  // contacts (the kinematics are still those of the step's start, as the contacts are). Then the
  // position and velocity stages of the new state, which the next period's mj_step2 continues
  // from; no second constraint solve (an mj_forward here solved the constraints again at the new
  // state under the old controls, only for sensing: 20-40 % of the physics, bench/RESULTS.md).
  // pushForce() stays the push of that step, as the wrenches are its contact forces.
  senseContacts();
  mj_fwdPosition(m, d);
  mj_fwdVelocity(m, d);
  senseState();
}

void World::setPushPeak(std::size_t i, double peak_n) {
  if (i >= spec_.pushes.size()) {
    throw InputError("", "pushes",
                     "no push " + std::to_string(i) + " (the world has " +
                         std::to_string(spec_.pushes.size()) + ")");
  }
  if (!(std::isfinite(peak_n) && peak_n >= 0.0)) {
    throw InputError("", "pushes[" + std::to_string(i) + "].peak_n",
                     "must be finite and >= 0, got " + std::to_string(peak_n));
  }
  spec_.pushes[i].peak_n = peak_n;
}

double World::platformPosition() const {
  if (platform_joint_ < 0) return 0.0;
  return data_->qpos[model_->jnt_qposadr[platform_joint_]];
}

void World::surfaceMotion(const Eigen::Vector3d& p_W, Eigen::Isometry3d* X,
                          Eigen::Matrix<double, 6, 1>* V, Eigen::Matrix<double, 6, 1>* A) const {
  X->setIdentity();
  V->setZero();
  A->setZero();
  if (platform_joint_ < 0) return;
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const double x = d->qpos[m->jnt_qposadr[platform_joint_]];
  const double xd = d->qvel[m->jnt_dofadr[platform_joint_]];
  // The measured joint acceleration rings with the stiff drive: take the profile's.
  const double xdd = spec_.platform->profile.evaluate(d->time)[2];
  const auto& p = *spec_.platform;
  const Eigen::Vector3d axis = p.axis.normalized();
  if (p.kind == PlatformSpec::Kind::kRolling) {
    X->translation() = axis * x;
    V->head<3>() = axis * xd;
    A->head<3>() = axis * xdd;
    return;
  }
  const Eigen::Vector3d hinge = p.top_center;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(x, axis).toRotationMatrix();
  X->linear() = R;
  X->translation() = hinge - R * hinge;
  const Eigen::Vector3d w = axis * xd, alpha = axis * xdd, r = p_W - hinge;
  V->head<3>() = w.cross(r);
  V->tail<3>() = w;
  A->head<3>() = alpha.cross(r) + w.cross(w.cross(r));
  A->tail<3>() = alpha;
}

void World::sense() {
  senseContacts();
  senseState();
}

void World::senseFootPoses() {
  const mjData* d = data_.get();
  for (std::size_t i = 0; i < feet_.size(); ++i) {
    const auto& def = robot_->frames()[robot_->feet()[i]];
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WB(d->xmat +
                                                                              9 * def.body);
    feet_[i].p_WS = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * def.body) + R_WB * def.p_BF;
    feet_[i].R_WS = R_WB * def.R_BF;
  }
}

void World::senseState() {
  const mjData* d = data_.get();
  sensors_.time = d->time;
  sensors_.q = Eigen::Map<const Eigen::VectorXd>(d->qpos, robot_->nq());
  sensors_.v = Eigen::Map<const Eigen::VectorXd>(d->qvel, robot_->nv());
  sensors_.imu.quat_WB = sensors_.q.segment<4>(base_qpos_ + 3);
  sensors_.imu.w_B = sensors_.v.segment<3>(base_dof_ + 3);
  senseFootPoses();
}

void World::senseContacts() {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  // The soles where the contacts are (the kinematics of the contacts' state).
  senseFootPoses();
  other_contacts_ = 0;
  self_contacts_ = 0;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    const bool robot1 = b1 > 0 && b1<robot_nbody_, robot2 = b2> 0 && b2 < robot_nbody_;
    if (!robot1 && !robot2) continue;
    const bool foot = (robot1 && !robot2 && foot_of_body_[b1] >= 0) ||
                      (robot2 && !robot1 && foot_of_body_[b2] >= 0);
    if (robot1 && robot2) ++self_contacts_;
    if (!foot && !(robot1 && robot2)) ++other_contacts_;
  }
  for (std::size_t i = 0; i < feet_.size(); ++i) {
    const int body = robot_->frames()[robot_->feet()[i]].body;
    feet_[i].contacts =
        contactWrench(m, d, body, robot_nbody_, feet_[i].p_WS, feet_[i].R_WS, &feet_[i].wrench);
    sensors_.feet[i].wrench_S = feet_[i].wrench;
    sensors_.feet[i].contacts = feet_[i].contacts;
  }
  // The accelerometer, from the same constraint solve as the wrenches: a free joint's qvel[0:3] is
  // its body origin's velocity in the world, so qacc[0:3] is that origin's acceleration a_WB.
  // Expressed in the base frame of these kinematics (the step's start), as the wrenches are.
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WB(d->xmat +
                                                                            9 * robot_->baseBody());
  const Eigen::Map<const Eigen::Vector3d> a_WB(d->qacc + base_dof_);
  const Eigen::Map<const Eigen::Vector3d> g_W(m->opt.gravity);
  sensors_.imu.specific_force_B.noalias() = R_WB.transpose() * (a_WB - g_W);
}

int contactWrench(const mjModel* m, const mjData* d, int body, int robot_nbody,
                  const Eigen::Vector3d& p_WS, const Eigen::Matrix3d& R_WS,
                  Eigen::Matrix<double, 6, 1>* wrench) {
  wrench->setZero();
  int count = 0;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    const bool env1 = b1 == 0 || b1 >= robot_nbody, env2 = b2 == 0 || b2 >= robot_nbody;
    double sign = 0.0;
    if (b1 == body && env2) {
      sign = -1.0;  // the contact force acts on geom2: the foot (geom1) feels its opposite
    } else if (b2 == body && env1) {
      sign = 1.0;
    } else {
      continue;
    }
    mjtNum f_C[6];
    mj_contactForce(m, d, c, f_C);
    // Contact frame: the rows of con.frame are the normal (from geom1 to geom2), two tangents.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_CW(con.frame);
    const Eigen::Vector3d f = sign * R_CW.transpose() * Eigen::Map<const Eigen::Vector3d>(f_C);
    const Eigen::Vector3d t = sign * R_CW.transpose() * Eigen::Map<const Eigen::Vector3d>(f_C + 3);
    const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(con.pos);
    wrench->head<3>() += R_WS.transpose() * f;
    wrench->tail<3>() += R_WS.transpose() * (t + (p - p_WS).cross(f));
    ++count;
  }
  return count;
}

}  // namespace mocca::sim
