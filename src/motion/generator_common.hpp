#pragma once
// Internal to the motion module: what Standing and SingleLeg share — the measured contacts the
// feedback law sees, the carry-along of a reference with the support's motion, and the planned
// wrenches u* of a static weight distribution. Nothing here allocates.

#include <span>

#include "mocca/motion/motion_generator.hpp"

namespace mocca::motion::detail {

/// out->contacts[s] for every slot: active as out->refs.contacts[s], the sole's surface at the
/// model data's pose (data.position/rotation of the slot's frame), its half-extents and friction.
void measureContacts(const robot::RobotModel& model, const ContactSlots& slots,
                     const robot::RobotData& data, MotionOutput* out);

/// Copies the support motion of each slot into the controller's contact references.
void copySupport(std::span<const SupportMotion> support, References* refs);

/// The mean over the slots of the support's displacement of `p0_W` (X·p0 − p0), and of the
/// surface points' linear velocities and accelerations (the carry-along of a reference that rides
/// with the support: the feet's midpoint as the surface moves it).
void carryAlong(const References& refs, const Eigen::Vector3d& p0_W, Eigen::Vector3d* shift,
                Eigen::Vector3d* v, Eigen::Vector3d* a);

/// The planned wrenches u* (sole frame, at the sole centre) of the active measured slots for the
/// reference's state and rate: slot i carries share[i] of the total force ḣ*_lin − m g and the
/// same share of the moment about r* that the forces leave (as a sole torque), so that
/// Σ G(r*, p_i) u*_i = ḣ* − [m g; 0] exactly. Inactive slots get zero. `share` sums to 1 over the
/// active slots.
void plannedWrenches(double mass, const Eigen::Vector3d& gravity_W, std::span<const double> share,
                     MotionOutput* out);

/// Shares of the weight between the active slots: with two active slots, by where r_W lies
/// between their soles (projected on the line through them, clamped); otherwise even.
void weightShares(const MotionOutput& out, const Eigen::Vector3d& r_W, std::span<double> share);

}  // namespace mocca::motion::detail
