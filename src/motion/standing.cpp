#include "mocca/motion/standing.hpp"

#include <array>
#include <utility>

#include "generator_common.hpp"

namespace mocca::motion {

Eigen::VectorXd nominalPosture(const robot::RobotModel& model) {
  Eigen::VectorXd q(model.na());
  for (int a = 0; a < model.na(); ++a) {
    q[a] = model.nominalConfiguration()[model.actuatedQposIndices()[a]];
  }
  return q;
}

MotionOutput makeMotionOutput(const robot::RobotModel& model, int slots,
                              const Eigen::Matrix3d& R_base) {
  MotionOutput out;
  out.contacts.resize(slots);
  out.refs.contacts.resize(slots);
  out.refs.q_posture = nominalPosture(model);
  out.refs.R_base = R_base;
  return out;
}

Standing::Standing(const robot::RobotModel& model, ContactSlots slots, const robot::RobotData& d0)
    : model_(model),
      slots_(std::move(slots)),
      com0_(d0.com()),
      feet_mid0_(Eigen::Vector3d::Zero()),
      R_base0_(d0.rotation(model.baseFrame())),
      q_posture_(nominalPosture(model)) {
  for (int s = 0; s < slots_.size(); ++s) {
    feet_mid0_ += d0.position(slots_.frame[s]) / static_cast<double>(slots_.size());
  }
}

MotionOutput Standing::makeOutput() const {
  return makeMotionOutput(model_, slots_.size(), R_base0_);
}

void Standing::update(const robot::SensorSnapshot& sensors, const robot::RobotData& data,
                      std::span<const SupportMotion> support, MotionOutput* out) {
  (void)sensors;
  References& refs = out->refs;
  detail::copySupport(support, &refs);
  for (auto& c : refs.contacts) {
    c.active = true;
    c.max_normal_force = 1e9;
    c.has_swing = false;
    c.has_preferred = false;
  }
  refs.R_base = R_base0_;
  refs.w_base.setZero();
  refs.q_posture = q_posture_;
  // The CoM reference rides along with the support (the feet's midpoint as the surface carries
  // it; for a tilting board about the feet this is ~0).
  const double m = model_.totalMass();
  Eigen::Vector3d shift, v_s, a_s;
  detail::carryAlong(refs, feet_mid0_, &shift, &v_s, &a_s);
  auto& ref = out->momentum;
  ref.state.r = com0_;
  ref.state.l = m * Eigen::Vector3d::Zero();
  ref.state.kappa.setZero();
  ref.rate.setZero();
  ref.state.r += shift;
  ref.state.l += m * v_s;
  ref.rate.head<3>() += m * a_s;
  detail::measureContacts(model_, slots_, data, out);
  std::array<double, feedback::kMaxContacts> share{};
  detail::weightShares(*out, ref.state.r, std::span<double>(share.data(), slots_.size()));
  detail::plannedWrenches(m, model_.gravity(), std::span<const double>(share.data(), slots_.size()),
                          out);
  out->swing_error_m = 0.0;
  out->swing_tracked = false;
  out->failure = nullptr;
}

}  // namespace mocca::motion
