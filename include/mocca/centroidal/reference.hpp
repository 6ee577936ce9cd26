#pragma once
// The naive kinematic reference of the planner, from the contact plan alone: the CoM over the
// centre of the active support (the mean of the active surface contacts' origins, or of the
// active point contacts when no surface is active) at a nominal height above it, interpolated
// linearly through phases without support, then smoothed by two passes of a centred moving average;
// l_ref = m r_ref', kappa_ref = 0. With a given initial CoM (plan.initial_com, e.g. the robot's),
// the reference starts there and reaches the support-based one linearly at the first contact event
// (a contact starting or ending after t = 0), before the smoothing. It need not be dynamically
// feasible.

#include <Eigen/Core>
#include <vector>

#include "mocca/contact/contact_plan.hpp"

namespace mocca::centroidal {

class CentroidalReference {
 public:
  /// @param mass total mass [kg]
  /// @param nominal_com_height CoM height above the support centre [m]
  /// @param smoothing_s width of the moving-average window [s] (0: no smoothing)
  CentroidalReference(const contact::ContactPlan& plan, double mass, double nominal_com_height,
                      double smoothing_s = 0.6);

  /// The same reference seen from t_offset [s] on: shifted(τ).com(t) = com(t + τ) (re-planning
  /// a plan cut at τ tracks the full plan's reference, not one built from the cut plan, whose
  /// smoothing window would be truncated at the cut).
  CentroidalReference shifted(double t_offset) const;

  Eigen::Vector3d com(double t) const;             ///< r_ref(t) [m]
  Eigen::Vector3d comVelocity(double t) const;     ///< r_ref'(t) [m/s]
  Eigen::Vector3d linearMomentum(double t) const;  ///< l_ref(t) = m r_ref'(t) [N·s]
  Eigen::Vector3d angularMomentum(double) const { return Eigen::Vector3d::Zero(); }  ///< [N·m·s]

 private:
  double mass_;
  double dt_ = 0.01;                // sample spacing [s]
  double t0_ = 0.0;                 // time offset of the samples (shifted()) [s]
  std::vector<Eigen::Vector3d> r_;  // samples of r_ref
  std::vector<Eigen::Vector3d> v_;  // samples of r_ref'
  Eigen::Vector3d sample(const std::vector<Eigen::Vector3d>& s, double t) const;
};

}  // namespace mocca::centroidal
