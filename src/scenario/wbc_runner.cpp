#include "wbc_runner.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mocca/common/error.hpp"

namespace mocca::scenario::detail {

namespace {

double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
double smoothRate(double x) { return (x <= 0.0 || x >= 1.0) ? 0.0 : 6.0 * x * (1.0 - x); }
double smoothAcc(double x) { return (x <= 0.0 || x >= 1.0) ? 0.0 : 6.0 - 12.0 * x; }

}  // namespace

WbcRunner::WbcRunner(const robot::RobotModel& model, const ScenarioSpec& spec,
                     const robot::RobotData& d0)
    : model_(model),
      spec_(spec),
      desc_(wbc::loadControllerDescription(spec.wbc_description, model)),
      controller_(model, desc_, spec.world.control_dt),
      pd_(model.totalMass(), desc_.kp_com, desc_.kd_com, desc_.kd_kappa),
      refs_(controller_.makeReferences()) {
  com0_ = d0.com();
  refs_.R_base = d0.rotation(model.baseFrame());
  feet_mid0_.setZero();
  // The world lists the model's feet in their own order, not the controller's.
  const auto& feet = model.feet();
  contact_of_foot_.assign(feet.size(), -1);
  for (const auto& c : controller_.contacts()) {
    int w = -1;
    for (std::size_t i = 0; i < feet.size(); ++i)
      if (feet[i] == c.frame) w = static_cast<int>(i);
    if (w < 0) {
      throw InputError(spec.file.string(), "controller.contacts",
                       "a contact's frame is not a foot of the robot");
    }
    contact_of_foot_[w] = static_cast<int>(world_foot_.size());
    world_foot_.push_back(w);
  }
  for (const auto& c : controller_.contacts()) {
    feet_mid0_ += d0.position(c.frame) / static_cast<double>(controller_.contacts().size());
  }
  if (spec.single_leg) {
    support_ = controller_.contactIndex(spec.single_leg->support);
    if (support_ < 0) {
      throw InputError(
          spec.file.string(), "single_leg.support",
          "'" + spec.single_leg->support + "' is not a contact of controller '" + desc_.name + "'");
    }
    swing_ = support_ == 0 ? 1 : 0;
    const int f = controller_.contacts()[support_].frame;
    com_target_ = d0.position(f);
    com_target_.z() = com0_.z();
    swing_p0_ = d0.position(controller_.contacts()[swing_].frame);
    swing_R0_ = d0.rotation(controller_.contacts()[swing_].frame);
  }
}

bool WbcRunner::swingTracked() const { return spec_.single_leg && !refs_.contacts[swing_].active; }

int WbcRunner::swingFoot() const { return spec_.single_leg ? world_foot_[swing_] : -1; }

bool WbcRunner::footReleased(int foot) const {
  const int c = contact_of_foot_[foot];
  return c >= 0 && !refs_.contacts[c].active;
}

// While both feet carry weight during the shift: the preferred wrenches split the weight by
// where the CoM reference lies between the two soles (then the regularisation shifts weight
// from foot to foot instead of driving each centre of pressure to its sole's edge), the swing
// foot's share capped by its normal-force bound.
void WbcRunner::preferDistribution(double t, const sim::World& world, double swing_max) {
  Eigen::Vector3d r, rd, rdd;
  comReference(t, &r, &rd, &rdd);
  const Eigen::Vector3d ps = world.foot(world_foot_[support_]).p_WS;
  const Eigen::Vector3d pw = world.foot(world_foot_[swing_]).p_WS;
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
    auto& cr = refs_.contacts[c];
    const double fz = c == support_ ? fs : fw;
    const Eigen::Vector2d ft = fz / weight * fh;
    cr.has_preferred = true;
    cr.preferred.setZero();
    cr.preferred.head<3>() =
        world.foot(world_foot_[c]).R_WS.transpose() * Eigen::Vector3d(ft.x(), ft.y(), fz);
  }
}

// CoM reference r, ṙ, r̈ at time t.
void WbcRunner::comReference(double t, Eigen::Vector3d* r, Eigen::Vector3d* rd,
                             Eigen::Vector3d* rdd) const {
  *r = com0_;
  rd->setZero();
  rdd->setZero();
  if (!spec_.single_leg) return;
  const auto& leg = *spec_.single_leg;
  const double x = (t - leg.shift_start_s) / leg.shift_duration_s;
  const Eigen::Vector3d delta = com_target_ - com0_;
  *r = com0_ + smooth(x) * delta;
  *rd = smoothRate(x) / leg.shift_duration_s * delta;
  *rdd = smoothAcc(x) / (leg.shift_duration_s * leg.shift_duration_s) * delta;
}

void WbcRunner::scheduleContacts(double t, const sim::World& world) {
  for (std::size_t c = 0; c < refs_.contacts.size(); ++c) {
    auto& cr = refs_.contacts[c];
    world.surfaceMotion(world.foot(world_foot_[c]).p_WS, &cr.X_surface, &cr.V_surface,
                        &cr.A_surface);
  }
  if (!spec_.single_leg) return;
  const auto& leg = *spec_.single_leg;
  auto& cr = refs_.contacts[swing_];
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
    if (unload_from_ < 0.0) unload_from_ = std::max(0.0, world.foot(world_foot_[swing_]).wrench[2]);
    cr.active = true;
    cr.max_normal_force =
        unload_from_ * std::max(0.0, 1.0 - (t - unload_start) / leg.unload_duration_s);
    preferDistribution(t, world, cr.max_normal_force);
    return;
  }
  for (auto& c : refs_.contacts) c.has_preferred = false;
  if (cr.active) {
    // Lift-off: swing from where the sole is now, so the swing task pulls it nowhere sideways
    // while it still touches.
    swing_p0_ = world.foot(world_foot_[swing_]).p_WS;
    swing_R0_ = world.foot(world_foot_[swing_]).R_WS;
  }
  cr.active = false;
  cr.has_swing = true;
  cr.R_swing = swing_R0_;
  const double xl = (t - lift_start) / leg.lift_duration_s;
  Eigen::Vector3d p = swing_p0_, v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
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
  swing_error_ = (world.foot(world_foot_[swing_]).p_WS - p).norm();
}

const Eigen::VectorXd& WbcRunner::tick(double t, const sim::World& world,
                                       const robot::RobotData& d) {
  scheduleContacts(t, world);
  centroidal::MomentumState x;
  x.r = d.com();
  x.l = d.centroidalMomentum().head<3>();
  x.kappa = d.centroidalMomentum().tail<3>();
  feedback::MomentumReference ref;
  Eigen::Vector3d rd, rdd;
  comReference(t, &ref.state.r, &rd, &rdd);
  ref.state.l = model_.totalMass() * rd;
  ref.rate.head<3>() = model_.totalMass() * rdd;
  // On a moving platform the CoM reference rides along with the support (the feet's
  // midpoint as the surface carries it; for a tilting board about the feet this is ~0).
  const int nc = static_cast<int>(refs_.contacts.size());
  Eigen::Vector3d shift = Eigen::Vector3d::Zero(), v_s = Eigen::Vector3d::Zero(),
                  a_s = Eigen::Vector3d::Zero();
  for (int c = 0; c < nc; ++c) {
    const auto& cr = refs_.contacts[c];
    shift += (cr.X_surface * feet_mid0_ - feet_mid0_) / nc;
    v_s += cr.V_surface.head<3>() / nc;
    a_s += cr.A_surface.head<3>() / nc;
  }
  ref.state.r += shift;
  ref.state.l += model_.totalMass() * v_s;
  ref.rate.head<3>() += model_.totalMass() * a_s;
  pd_.evaluate(t, x, ref, {}, &feedback_out_);
  refs_.momentum_rate = feedback_out_.momentum_rate;
  com_ref_ = ref.state.r;
  // `d` is at the world's sensed state already: the controller reuses it.
  return controller_.update(d, refs_);
}

}  // namespace mocca::scenario::detail
