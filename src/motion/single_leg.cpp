#include "mocca/motion/single_leg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "generator_common.hpp"
#include "mocca/motion/standing.hpp"
#include "mocca/robot/leg_geometry.hpp"

namespace mocca::motion {

namespace {

double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
double smoothRate(double x) { return (x <= 0.0 || x >= 1.0) ? 0.0 : 6.0 * x * (1.0 - x); }
double smoothAcc(double x) { return (x <= 0.0 || x >= 1.0) ? 0.0 : 6.0 - 12.0 * x; }

bool inSubtree(const mjModel* m, int body, int root) {
  for (; body > 0; body = m->body_parentid[body]) {
    if (body == root) return true;
  }
  return body == root;
}

}  // namespace

// The static load of the support leg in single support once the CoM is over `target`, estimated
// from d0 (docs/motion.md, "The lean"): every body not in the support leg translates rigidly by Δ
// (the pelvis upright, the posture kept), the support leg's bodies and joint anchors by Δ scaled
// with their height between the sole and the hip (the leg tilts about the sole), Δ such that the
// CoM reaches the target. A hinge joint of the support leg then carries the moment about its
// axis of the weight of every body on the base side of it. The worst joint by |τ| / limit, and
// the lean: the rotation of the base side, the swing leg excepted (its foot stays where the swing
// task holds it), about that joint's axis that brings its |τ| to kLeanTorqueFraction of the
// limit (linearised; none when the worst ratio is below that fraction).
StanceLoad SingleLeg::estimateStanceLoad(const robot::RobotData& d0) const {
  StanceLoad out;
  const mjModel* m = model_.mj();
  const mjData* d = d0.mj();
  const auto legs = robot::legGeometry(model_, d0);
  const robot::LegGeometry* stance = nullptr;
  const robot::LegGeometry* swing = nullptr;
  for (const auto& leg : legs) {
    if (leg.frame == slots_.frame[support_]) stance = &leg;
    if (leg.frame == slots_.frame[swing_]) swing = &leg;
  }
  if (stance == nullptr || stance->joints.empty()) return out;
  const int hip_body = m->jnt_bodyid[stance->joints.front()];
  const int swing_root =
      swing != nullptr && !swing->joints.empty() ? m->jnt_bodyid[swing->joints.front()] : -1;
  const Eigen::Vector3d& p_sole = d0.position(slots_.frame[support_]);
  const double z_hip = d->xanchor[3 * stance->joints.front() + 2];
  auto scale = [&](double z) {
    return z_hip - p_sole.z() > 1e-6 ? std::clamp((z - p_sole.z()) / (z_hip - p_sole.z()), 0.0, 1.0)
                                     : 1.0;
  };
  // Δ: m (target − com0) = Δ · (Σ_upper m_b + Σ_leg m_b s_b), horizontal.
  double moving = 0.0;
  for (int b = 1; b < m->nbody; ++b) {
    const double s = inSubtree(m, b, hip_body) ? scale(d->xipos[3 * b + 2]) : 1.0;
    moving += m->body_mass[b] * s;
  }
  Eigen::Vector3d delta = model_.totalMass() / std::max(moving, 1e-9) * (com_target_ - com0_);
  delta.z() = 0.0;
  auto moved = [&](const double* x, double s) {
    return Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(x) + s * delta);
  };
  const Eigen::Vector3d g = model_.gravity();
  for (int j : stance->joints) {
    if (m->jnt_type[j] != mjJNT_HINGE) continue;
    const int dof = m->jnt_dofadr[j];
    const auto& dofs = model_.actuatedDofs();
    const auto it = std::find(dofs.begin(), dofs.end(), dof);
    if (it == dofs.end()) continue;
    const double limit = model_.torqueLimits()[it - dofs.begin()];
    if (!(limit > 0.0) || !std::isfinite(limit)) continue;
    const int jb = m->jnt_bodyid[j];
    const Eigen::Vector3d a = Eigen::Map<const Eigen::Vector3d>(d->xaxis + 3 * j);
    const Eigen::Vector3d p = moved(d->xanchor + 3 * j, scale(d->xanchor[3 * j + 2]));
    double tau = 0.0, dtau = 0.0;
    for (int b = 1; b < m->nbody; ++b) {
      if (inSubtree(m, b, jb)) continue;  // the sole's side of the joint
      const double s = inSubtree(m, b, hip_body) ? scale(d->xipos[3 * b + 2]) : 1.0;
      const Eigen::Vector3d r = moved(d->xipos + 3 * b, s) - p;
      const Eigen::Vector3d w = m->body_mass[b] * g;
      tau += a.dot(r.cross(w));
      if (swing_root < 0 || !inSubtree(m, b, swing_root)) dtau += a.dot(a.cross(r).cross(w));
    }
    const double ratio = std::abs(tau) / limit;
    if (ratio > out.ratio) {
      out.ratio = ratio;
      out.joint = j;
      out.axis_W = a;
      out.lean_rad = 0.0;
      if (ratio > SingleLegParams::kLeanTorqueFraction && std::abs(dtau) > 1e-9) {
        const double target = std::copysign(SingleLegParams::kLeanTorqueFraction * limit, tau);
        out.lean_rad = std::clamp((target - tau) / dtau, -SingleLegParams::kMaxLean,
                                  SingleLegParams::kMaxLean);
      }
    }
  }
  return out;
}

SingleLeg::SingleLeg(const robot::RobotModel& model, ContactSlots slots,
                     const SingleLegParams& params, int support_slot, const robot::RobotData& d0)
    : model_(model), slots_(std::move(slots)), params_(params) {
  if (slots_.size() != 2) throw std::invalid_argument("SingleLeg: needs exactly two slots");
  if (support_slot < 0 || support_slot > 1) {
    throw std::invalid_argument("SingleLeg: the support slot must be 0 or 1");
  }
  support_ = support_slot;
  swing_ = support_ == 0 ? 1 : 0;
  com0_ = d0.com();
  R_base0_ = d0.rotation(model.baseFrame());
  q_posture_ = nominalPosture(model);
  feet_mid0_.setZero();
  for (int s = 0; s < slots_.size(); ++s) {
    feet_mid0_ += d0.position(slots_.frame[s]) / static_cast<double>(slots_.size());
  }
  com_target_ = d0.position(slots_.frame[support_]);
  com_target_.z() = com0_.z();
  swing_p0_ = d0.position(slots_.frame[swing_]);
  swing_R0_ = d0.rotation(slots_.frame[swing_]);
  liftoff_.weight = model.totalMass() * -model.gravity().z();
  stance_load_ = estimateStanceLoad(d0);
}

MotionOutput SingleLeg::makeOutput() const {
  return makeMotionOutput(model_, slots_.size(), R_base0_);
}

void SingleLeg::comReference(double t, Eigen::Vector3d* r, Eigen::Vector3d* rd,
                             Eigen::Vector3d* rdd) const {
  const double x = (t - params_.shift_start_s) / params_.shift_duration_s;
  const Eigen::Vector3d delta = com_target_ - com0_;
  *r = com0_ + smooth(x) * delta;
  *rd = smoothRate(x) / params_.shift_duration_s * delta;
  *rdd = smoothAcc(x) / (params_.shift_duration_s * params_.shift_duration_s) * delta;
}

void SingleLeg::baseReference(double t, Eigen::Matrix3d* R, Eigen::Vector3d* w) const {
  // The lean comes in with the shift (the same smoothstep), about the worst joint's axis.
  const double x = (t - params_.shift_start_s) / params_.shift_duration_s;
  const double phi = stance_load_.lean_rad;
  *R = Eigen::AngleAxisd(phi * smooth(x), stance_load_.axis_W).toRotationMatrix() * R_base0_;
  *w = phi * smoothRate(x) / params_.shift_duration_s * stance_load_.axis_W;
}

// While both feet carry weight during the shift: the preferred wrenches split the weight by
// where the CoM reference lies between the two soles (then the regularisation shifts weight
// from foot to foot instead of driving each centre of pressure to its sole's edge), the swing
// foot's share capped by its normal-force bound. @return the swing foot's preferred f_z [N].
double SingleLeg::preferDistribution(double t, const robot::RobotData& data, double swing_max,
                                     References* refs) const {
  Eigen::Vector3d r, rd, rdd;
  comReference(t, &r, &rd, &rdd);
  const Eigen::Vector3d& ps = data.position(slots_.frame[support_]);
  const Eigen::Vector3d& pw = data.position(slots_.frame[swing_]);
  const Eigen::Vector2d d = (ps - pw).head<2>();
  const double share = d.squaredNorm() > 0.0
                           ? std::clamp((r - pw).head<2>().dot(d) / d.squaredNorm(), 0.0, 1.0)
                           : 0.5;
  const double weight = model_.totalMass() * -model_.gravity().z();
  const double fw = std::min((1.0 - share) * weight, swing_max);
  const double fs = weight - fw;
  // The horizontal force that accelerates the CoM reference, split in the same proportion
  // (an even split would leave the unloading foot near its friction limit as it lightens).
  const Eigen::Vector2d fh = model_.totalMass() * rdd.head<2>();
  for (int c : {support_, swing_}) {
    auto& cr = refs->contacts[c];
    const double fz = c == support_ ? fs : fw;
    const Eigen::Vector2d ft = fz / weight * fh;
    cr.has_preferred = true;
    cr.preferred.setZero();
    cr.preferred.head<3>() =
        data.rotation(slots_.frame[c]).transpose() * Eigen::Vector3d(ft.x(), ft.y(), fz);
  }
  return fw;
}

// The swing contact until its release: active, with the shift's weight split, then the
// unloading ramp and the zero-bound hold. @return true once the contact is released: at the
// detected lift-off (the sole measures f_z < liftoff_fraction · m g for liftoff_ticks ticks while
// the schedule, bound and preferred share, also asks for less than that), or at the latest at
// liftOffTime().
bool SingleLeg::holdSwingContact(double t, const robot::SensorSnapshot& sensors,
                                 const robot::RobotData& data, References* refs) {
  auto& cr = refs->contacts[swing_];
  const double unload_start = params_.shift_start_s + params_.shift_duration_s;
  if (t >= params_.liftOffTime()) return true;
  const double fz = sensors.feet[slots_.foot[swing_]].wrench_S[2];
  double scheduled = 0.0;
  cr.active = true;
  if (t < unload_start) {
    cr.max_normal_force = 1e9;
    scheduled = preferDistribution(t, data, 1e9, refs);
  } else {
    // Unload: the normal-force bound ramps to zero from the force the foot carries now (a
    // short hold at zero follows, so the measured force has vanished when the swing begins).
    if (unload_from_ < 0.0) unload_from_ = std::max(0.0, std::isfinite(fz) ? fz : 0.0);
    cr.max_normal_force =
        unload_from_ * std::max(0.0, 1.0 - (t - unload_start) / params_.unload_duration_s);
    scheduled = preferDistribution(t, data, cr.max_normal_force, refs);  // capped by the bound
  }
  // Lift-off detection: a sole that has already unloaded is released at once, rather than held
  // in contact with no force (it would float on the contact's softness, touching and leaving).
  const double threshold = liftoff_.liftoff_fraction * liftoff_.weight;
  unloaded_ticks_ =
      (scheduled < threshold && std::isfinite(fz) && fz < threshold) ? unloaded_ticks_ + 1 : 0;
  return unloaded_ticks_ >= liftoff_.liftoff_ticks;
}

void SingleLeg::scheduleContacts(double t, const robot::SensorSnapshot& sensors,
                                 const robot::RobotData& data, MotionOutput* out) {
  References& refs = out->refs;
  auto& cr = refs.contacts[swing_];
  auto& cs = refs.contacts[support_];
  cs.active = true;
  cs.max_normal_force = 1e9;
  cs.has_swing = false;
  if (t_release_ < 0.0) {
    if (!holdSwingContact(t, sensors, data, &refs)) return;
    // Released: swing from where the sole is now, so the swing task pulls it nowhere sideways
    // while it may still touch; the lift and the swing are timed from here.
    t_release_ = t;
    swing_p0_ = data.position(slots_.frame[swing_]);
    swing_R0_ = data.rotation(slots_.frame[swing_]);
  }
  for (auto& c : refs.contacts) c.has_preferred = false;
  cr.active = false;
  cr.max_normal_force = 0.0;
  cr.has_swing = true;
  cr.R_swing = swing_R0_;
  const double xl = (t - t_release_) / params_.lift_duration_s;
  Eigen::Vector3d p = swing_p0_, v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
  p.z() += params_.lift_height_m * smooth(xl);
  v.z() = params_.lift_height_m * smoothRate(xl) / params_.lift_duration_s;
  a.z() =
      params_.lift_height_m * smoothAcc(xl) / (params_.lift_duration_s * params_.lift_duration_s);
  const double ts = t - t_release_ - params_.lift_duration_s;
  if (ts > 0.0) {
    // x = A sin²(π f τ): starts and turns with zero velocity.
    const double w = std::numbers::pi * params_.swing_frequency_hz;
    const double A = params_.swing_amplitude_m;
    p.x() += A * std::sin(w * ts) * std::sin(w * ts);
    v.x() = A * w * std::sin(2 * w * ts);
    a.x() = 2 * A * w * w * std::cos(2 * w * ts);
  }
  cr.p_swing = p;
  cr.V_swing.head<3>() = v;
  cr.A_swing.head<3>() = a;
  swing_error_ = (data.position(slots_.frame[swing_]) - p).norm();
}

void SingleLeg::update(const robot::SensorSnapshot& sensors, const robot::RobotData& data,
                       std::span<const SupportMotion> support, MotionOutput* out) {
  const double t = sensors.time;
  References& refs = out->refs;
  detail::copySupport(support, &refs);
  baseReference(t, &refs.R_base, &refs.w_base);
  refs.q_posture = q_posture_;
  scheduleContacts(t, sensors, data, out);
  const double m = model_.totalMass();
  auto& ref = out->momentum;
  Eigen::Vector3d rd, rdd;
  comReference(t, &ref.state.r, &rd, &rdd);
  ref.state.l = m * rd;
  ref.state.kappa.setZero();
  ref.rate.setZero();
  ref.rate.head<3>() = m * rdd;
  // On a moving platform the CoM reference rides along with the support (the feet's midpoint
  // as the surface carries it).
  Eigen::Vector3d shift, v_s, a_s;
  detail::carryAlong(refs, feet_mid0_, &shift, &v_s, &a_s);
  ref.state.r += shift;
  ref.state.l += m * v_s;
  ref.rate.head<3>() += m * a_s;
  detail::measureContacts(model_, slots_, data, out);
  // The planned wrenches: the preferred normal forces' shares while both feet carry weight,
  // the support alone once the swing foot is released.
  std::array<double, feedback::kMaxContacts> share{};
  if (refs.contacts[swing_].active) {
    const double fs = refs.contacts[support_].preferred[2];
    const double fw = refs.contacts[swing_].preferred[2];
    share[support_] = fs + fw > 0.0 ? fs / (fs + fw) : 1.0;
    share[swing_] = 1.0 - share[support_];
  } else {
    share[support_] = 1.0;
  }
  detail::plannedWrenches(m, model_.gravity(), std::span<const double>(share.data(), 2), out);
  out->swing_error_m = swing_error_;
  out->swing_tracked = !refs.contacts[swing_].active;
  out->failure = nullptr;
}

}  // namespace mocca::motion
