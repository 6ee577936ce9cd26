// The perturbations of a scenario (docs/scenario.md "Perturbations"): reading the block, the
// simulated stones, the simulated robot's initial state, the capture-point-sized pushes.
#include "mocca/scenario/perturbations.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "mocca/common/error.hpp"
#include "mocca/scenario/capture_point.hpp"
#include "mocca/sim/terrain.hpp"

namespace mocca::scenario {

namespace {

std::string str(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream o;
  o << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']';
  return o.str();
}

Eigen::Vector3d finiteVector(const YamlNode& n) {
  const Eigen::Vector3d v = n.asVector(3);
  if (!v.allFinite()) n.fail("must be finite, got " + vec(v));
  return v;
}

double finite(const YamlNode& n) {
  const double v = n.asDouble();
  if (!std::isfinite(v)) n.fail("must be finite, got " + n.asString());
  return v;
}

StonePerturbation readStone(const YamlNode& s, const std::string& field) {
  s.allowOnly({"stone", "contact", "height_m", "tilt_rad", "tilt_axis"});
  StonePerturbation p;
  p.field = field;
  const auto stone = s.optional("stone");
  const auto contact = s.optional("contact");
  if (stone.has_value() == contact.has_value()) {
    s.fail(
        "give exactly one of 'stone' (an index into the world's stones) and 'contact' "
        "({effector, index}: a planned contact)");
  }
  if (stone) {
    p.stone = stone->asInt();
    if (p.stone < 0) stone->fail("a stone index must be >= 0, got " + stone->asString());
  } else {
    contact->allowOnly({"effector", "index"});
    p.effector = contact->required("effector").asString();
    const auto index = contact->required("index");
    p.contact = index.asInt();
    if (p.contact < 0) index.fail("a contact index must be >= 0, got " + index.asString());
  }
  if (const auto h = s.optional("height_m")) p.height_m = finite(*h);
  if (const auto t = s.optional("tilt_rad")) {
    p.tilt_rad = finite(*t);
    if (std::abs(p.tilt_rad) > 0.5) t->fail("|tilt| must be <= 0.5 rad, got " + t->asString());
  }
  if (const auto a = s.optional("tilt_axis")) {
    Eigen::Vector3d axis = finiteVector(*a);
    axis.z() = 0.0;
    if (!(axis.norm() > 1e-9))
      a->fail("must have a horizontal component, got " + vec(a->asVector(3)));
    if (std::abs(a->asVector(3).z()) > 1e-12)
      a->fail("must be horizontal (z = 0), got " + vec(a->asVector(3)));
    p.tilt_axis = axis.normalized();
  }
  if (p.height_m == 0.0 && p.tilt_rad == 0.0) s.fail("needs a non-zero height_m or tilt_rad");
  return p;
}

CapturePush readPush(const YamlNode& n) {
  n.allowOnly(
      {"body", "point_m", "direction", "shape", "start_s", "duration_s", "capture_bound_fraction"});
  CapturePush p;
  p.body = n.required("body").asString();
  if (const auto pt = n.optional("point_m")) p.point_B = finiteVector(*pt);
  const auto dir = n.required("direction");
  Eigen::Vector3d d = finiteVector(dir);
  if (!(d.head<2>().norm() > 1e-9)) dir.fail("must have a horizontal component, got " + vec(d));
  p.direction = d.normalized();
  if (const auto s = n.optional("shape")) {
    const std::string shape = s->asString();
    if (shape == "rectangular") {
      p.shape = sim::PushSpec::Shape::kRectangular;
    } else if (shape == "half_sine") {
      p.shape = sim::PushSpec::Shape::kHalfSine;
    } else {
      s->fail("must be 'rectangular' or 'half_sine', got '" + shape + "'");
    }
  }
  p.start_s = n.required("start_s").asNonNegative();
  p.duration_s = n.required("duration_s").asPositive();
  const auto f = n.required("capture_bound_fraction");
  p.capture_bound_fraction = f.asPositive();
  if (p.capture_bound_fraction > 2.0) f.fail("must be in (0, 2], got " + f.asString());
  return p;
}

// The stone under planned contact (effector, index) of the aligned plan: its index in `stones`,
// or −1 if the contact is on the ground; *surface the contact's surface.
int stoneUnderContact(const Perturbations& p, const StonePerturbation& s,
                      const std::vector<sim::StoneSpec>& stones, const contact::ContactPlan* plan,
                      double ground_height, contact::ContactSurface* surface) {
  if (plan == nullptr) {
    throw InputError(p.file, s.field + ".contact", "a contact target needs a scenario with a plan");
  }
  const contact::EndEffector* e = nullptr;
  std::string names;
  for (const auto& eff : plan->effectors) {
    if (eff.name == s.effector) e = &eff;
    names += (names.empty() ? "" : ", ") + eff.name;
  }
  if (e == nullptr) {
    throw InputError(
        p.file, s.field + ".contact.effector",
        "'" + s.effector + "' is not an effector of the plan (its effectors: " + names + ")");
  }
  if (s.contact >= static_cast<int>(e->contacts.size())) {
    throw InputError(p.file, s.field + ".contact.index",
                     std::to_string(s.contact) + " but effector '" + s.effector + "' has " +
                         std::to_string(e->contacts.size()) + " contacts");
  }
  *surface = e->contacts[s.contact].surface;
  if (surface->type != contact::ContactType::kSurface) {
    throw InputError(p.file, s.field + ".contact", "a point contact has no stone");
  }
  for (std::size_t i = 0; i < stones.size(); ++i) {
    const Eigen::Matrix3d R = sim::rotationFromRpy(stones[i].rpy);
    if ((stones[i].top_center - surface->p_WC).norm() <= 1e-3 &&
        (R - surface->R_WC).norm() <= 1e-3) {
      return static_cast<int>(i);
    }
  }
  if (sim::onGround(*surface, ground_height)) return -1;
  throw InputError(p.file, s.field + ".contact",
                   "no stone of the world carries contact " + std::to_string(s.contact) + " of '" +
                       s.effector + "' (at " + vec(surface->p_WC) + ")");
}

// A stone for a contact on the ground, as sim::stonesFromPlan makes one (sole + 3 cm on every
// side, 5 cm below the ground).
sim::StoneSpec groundStone(const contact::ContactSurface& c, double ground_height) {
  sim::StoneSpec s;
  s.top_center = c.p_WC;
  s.rpy = sim::rpyFromRotation(c.R_WC);
  s.half_extents = Eigen::Vector3d(c.half_extents.x() + 0.03, c.half_extents.y() + 0.03,
                                   0.5 * (c.p_WC.z() - ground_height + 0.05));
  s.friction = c.friction;
  return s;
}

}  // namespace

Perturbations readPerturbations(const YamlNode& node) {
  node.allowOnly({"controller_mass_scale", "controller_body_mass_scale", "stones", "initial",
                  "pushes", "ground_friction", "sole_wrench_noise"});
  Perturbations p;
  p.file = node.file();
  if (const auto s = node.optional("controller_mass_scale")) {
    p.controller_mass_scale = s->asPositive();
  }
  if (const auto b = node.optional("controller_body_mass_scale")) {
    if (!b->isMap()) b->fail("must be a map of body names to mass factors");
    for (const std::string& body : b->keys()) {
      p.controller_body_mass_scale.push_back({body, b->required(body).asPositive()});
    }
  }
  if (const auto stones = node.optional("stones")) {
    const auto elements = stones->elements();
    for (std::size_t i = 0; i < elements.size(); ++i) {
      p.stones.push_back(
          readStone(elements[i], node.path() + ".stones[" + std::to_string(i) + "]"));
    }
  }
  if (const auto i = node.optional("initial")) {
    i->allowOnly({"com_offset_m", "base_pitch_rad"});
    if (const auto c = i->optional("com_offset_m")) {
      p.initial.com_offset_m = finiteVector(*c);
      if (p.initial.com_offset_m->norm() > 0.1)
        c->fail("must be at most 0.1 m, got " + vec(*p.initial.com_offset_m));
    }
    if (const auto b = i->optional("base_pitch_rad")) {
      p.initial.base_pitch_rad = finite(*b);
      if (std::abs(p.initial.base_pitch_rad) > 0.5)
        b->fail("|pitch| must be <= 0.5 rad, got " + b->asString());
    }
  }
  if (const auto pushes = node.optional("pushes")) {
    for (const auto& e : pushes->elements()) p.pushes.push_back(readPush(e));
  }
  if (const auto f = node.optional("ground_friction")) p.ground_friction = f->asPositive();
  if (const auto n = node.optional("sole_wrench_noise")) {
    n->allowOnly({"force_n", "torque_nm", "seed"});
    if (const auto f = n->optional("force_n")) p.sole_wrench_noise.force_n = f->asNonNegative();
    if (const auto t = n->optional("torque_nm")) p.sole_wrench_noise.torque_nm = t->asNonNegative();
    if (const auto s = n->optional("seed")) {
      const double v = finite(*s);
      if (v < 0 || v != std::floor(v) || v > 9.007199254740992e15)
        s->fail("must be a non-negative integer below 2^53, got " + s->asString());
      p.sole_wrench_noise.seed = static_cast<std::uint64_t>(v);
    }
  }
  return p;
}

std::vector<sim::StoneSpec> perturbStones(const Perturbations& p,
                                          const std::vector<sim::StoneSpec>& nominal,
                                          const contact::ContactPlan* aligned_plan,
                                          double ground_height,
                                          std::vector<SurfaceMotion>* motions) {
  std::vector<sim::StoneSpec> stones = nominal;
  if (motions != nullptr) motions->clear();
  std::vector<int> done;
  for (const StonePerturbation& s : p.stones) {
    int i = s.stone;
    if (s.stone >= 0) {
      if (s.stone >= static_cast<int>(nominal.size())) {
        throw InputError(p.file, s.field + ".stone",
                         std::to_string(s.stone) + " but the world has " +
                             std::to_string(nominal.size()) + " stones (indices from 0)");
      }
    } else {
      contact::ContactSurface surface;
      i = stoneUnderContact(p, s, nominal, aligned_plan, ground_height, &surface);
      if (i < 0) {
        if (s.height_m < 0.0) {
          throw InputError(
              p.file, s.field + ".height_m",
              "contact " + std::to_string(s.contact) + " of '" + s.effector +
                  "' is on the flat ground: it can only be raised or tilted (height_m >= 0), "
                  "got " +
                  str(s.height_m));
        }
        stones.push_back(groundStone(surface, ground_height));
        i = static_cast<int>(stones.size()) - 1;
      }
    }
    if (std::find(done.begin(), done.end(), i) != done.end()) {
      throw InputError(p.file, s.field,
                       "stone " + std::to_string(i) + " is perturbed twice (once per stone)");
    }
    done.push_back(i);
    sim::StoneSpec& st = stones[i];
    Eigen::Matrix3d R = sim::rotationFromRpy(st.rpy);
    SurfaceMotion motion;
    motion.center = st.top_center;
    motion.R = R;
    motion.half_extents = st.half_extents.head<2>();
    if (s.tilt_rad != 0.0) {
      Eigen::Vector3d axis;
      if (s.tilt_axis) {
        axis = *s.tilt_axis;
      } else {
        axis = Eigen::Vector3d::UnitZ().cross(R.col(2));
        if (!(axis.norm() > 1e-6)) {
          throw InputError(p.file, s.field + ".tilt_axis",
                           "stone " + std::to_string(i) + " is level: a tilt needs an axis");
        }
        axis.normalize();
      }
      const Eigen::Matrix3d dR = Eigen::AngleAxisd(s.tilt_rad, axis).toRotationMatrix();
      R = dR * R;
      st.rpy = sim::rpyFromRotation(R);
      // About the top centre: x ↦ c + dR (x − c).
      motion.X.linear() = dR;
      motion.X.translation() = st.top_center - dR * st.top_center;
    }
    st.top_center.z() += s.height_m;
    motion.X.pretranslate(Eigen::Vector3d(0.0, 0.0, s.height_m));
    if (motions != nullptr) motions->push_back(motion);
    // Deep enough that the bottom face's highest corner stays 5 cm below the ground.
    const double hz =
        (st.top_center.z() - ground_height + 0.05 + std::abs(R(2, 0)) * st.half_extents.x() +
         std::abs(R(2, 1)) * st.half_extents.y()) /
        (2.0 * R(2, 2));
    st.half_extents.z() = std::max(st.half_extents.z(), hz);
  }
  return stones;
}

bool SurfaceMotion::carries(const contact::ContactSurface& c) const {
  const Eigen::Vector3d local = R.transpose() * (c.p_WC - center);
  return std::abs(local.z()) <= 1e-3 && std::abs(local.x()) <= half_extents.x() + 1e-9 &&
         std::abs(local.y()) <= half_extents.y() + 1e-9 &&
         c.R_WC.col(2).dot(R.col(2)) >= std::cos(1e-3);
}

namespace {

// The base free joint's first qpos index.
int baseQpos(const robot::RobotModel& model) {
  const mjModel* m = model.mj();
  return m->jnt_qposadr[m->dof_jntid[model.baseDof()]];
}

// Gauss–Newton on the actuated joints: every sole at its target pose. Returns the final error.
double solveSoles(const robot::RobotModel& model, robot::RobotData* d,
                  const std::vector<Eigen::Vector3d>& p_target,
                  const std::vector<Eigen::Matrix3d>& R_target, Eigen::VectorXd* q) {
  const auto& feet = model.feet();
  const int nf = static_cast<int>(feet.size());
  const int na = model.na();
  Eigen::MatrixXd J(6 * nf, na);
  Eigen::VectorXd e(6 * nf);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
  double err = INFINITY;
  for (int it = 0; it < 100; ++it) {
    d->update(*q, zero);
    for (int f = 0; f < nf; ++f) {
      e.segment<3>(6 * f) = p_target[f] - d->position(feet[f]);
      const Eigen::AngleAxisd aa(R_target[f] * d->rotation(feet[f]).transpose());
      e.segment<3>(6 * f + 3) = aa.angle() * aa.axis();
      for (int a = 0; a < na; ++a)
        J.block<6, 1>(6 * f, a) = d->jacobian(feet[f]).col(model.actuatedDofs()[a]);
    }
    err = e.norm();
    if (err < 1e-10) break;
    const Eigen::VectorXd dq = J.completeOrthogonalDecomposition().solve(e);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
    for (int a = 0; a < na; ++a) v[model.actuatedDofs()[a]] = dq[a];
    *q = model.integrate(*q, v, 1.0);
  }
  return err;
}

}  // namespace

Eigen::VectorXd perturbedInitialConfiguration(const robot::RobotModel& model,
                                              const Eigen::VectorXd& q0,
                                              const InitialPerturbation& initial,
                                              const std::string& file) {
  const std::string field = "perturbations.initial";
  robot::RobotData d(model);
  d.update(q0, Eigen::VectorXd::Zero(model.nv()));
  std::vector<Eigen::Vector3d> p_target;
  std::vector<Eigen::Matrix3d> R_target;
  for (int f : model.feet()) {
    p_target.push_back(d.position(f));
    R_target.push_back(d.rotation(f));
  }
  const Eigen::Vector3d com0 = d.com();
  const int b = baseQpos(model);
  const Eigen::Vector3d p_base0 = q0.segment<3>(b);
  const Eigen::Quaterniond quat0(q0[b + 3], q0[b + 4], q0[b + 5], q0[b + 6]);
  const Eigen::Matrix3d R0 = quat0.toRotationMatrix();
  // The pitch axis: the base's yaw frame's y.
  const double yaw = std::atan2(R0(1, 0), R0(0, 0));
  const Eigen::Vector3d axis(-std::sin(yaw), std::cos(yaw), 0.0);
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(initial.base_pitch_rad, axis) * quat0);
  Eigen::VectorXd q = q0;
  q[b + 3] = quat.w();
  q[b + 4] = quat.x();
  q[b + 5] = quat.y();
  q[b + 6] = quat.z();
  Eigen::Vector3d shift = initial.com_offset_m.value_or(Eigen::Vector3d::Zero());
  double sole_err = INFINITY, com_err = 0.0;
  for (int outer = 0; outer < 50; ++outer) {
    q.segment<3>(b) = p_base0 + shift;
    sole_err = solveSoles(model, &d, p_target, R_target, &q);
    if (!initial.com_offset_m) break;
    const Eigen::Vector3d r = com0 + *initial.com_offset_m - d.com();
    com_err = r.norm();
    if (com_err < 1e-7) break;
    shift += r;
  }
  if (!(sole_err < 1e-9) || !(com_err < 1e-7)) {
    throw InputError(file, field,
                     "no posture found with the soles in place (sole error " + str(sole_err) +
                         ", CoM error " + str(com_err) + " m)");
  }
  for (int a = 0; a < model.na(); ++a) {
    const double x = q[model.actuatedQposIndices()[a]];
    if (x < model.positionLower()[a] || x > model.positionUpper()[a]) {
      throw InputError(file, field,
                       "puts joint " + model.actuatedJointNames()[a] + " at " + str(x) +
                           ", outside its limits [" + str(model.positionLower()[a]) + ", " +
                           str(model.positionUpper()[a]) + "]");
    }
  }
  return q;
}

double capturePushImpulse(const robot::RobotModel& model, const robot::RobotData& data,
                          const CapturePush& p, const std::vector<int>& loaded, double* bound) {
  const double angle = std::atan2(p.direction.y(), p.direction.x());
  *bound = capturePointBound(model, data, angle, loaded);
  return p.capture_bound_fraction * *bound;
}

double peakForImpulse(sim::PushSpec::Shape shape, double duration_s, double impulse_ns) {
  sim::PushSpec unit;  // the pulse of 1 N peak
  unit.shape = shape;
  unit.duration_s = duration_s;
  unit.peak_n = 1.0;
  return impulse_ns / unit.impulse();
}

}  // namespace mocca::scenario
