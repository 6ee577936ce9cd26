#pragma once
// Shared by the plan-following tests (tests/motion: plan_follower_test, replanner_test):
// plans/walk.yaml planned for the shipped humanoid at rest in its nominal posture, the feet's
// contact slots and a sensor snapshot at that posture (no simulation; its first 2 s are double
// support).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mocca/centroidal/planner.hpp"
#include "mocca/centroidal/robot_plan.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/motion/plan_follower.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/robot/robot_model.hpp"
#include "support/robots.hpp"

namespace mocca::test {

struct WalkPlan {
  const robot::RobotModel& model = humanoid();
  robot::RobotData data{model};
  centroidal::RobotPlan rp;
  centroidal::PlanResult result;
  motion::ContactSlots slots;
  robot::SensorSnapshot snap{model};  ///< at the nominal configuration, no wrench measured
  std::vector<motion::SupportMotion> support = std::vector<motion::SupportMotion>(2);
  double weight = 0.0;        ///< m g [N]
  int left = -1, right = -1;  ///< the feet's slots

  WalkPlan() {
    data.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()));
    rp = centroidal::planForRobot(contact::loadContactPlan(mocca::sourceDir() / "plans/walk.yaml"),
                                  model, &data);
    result = centroidal::planMomentum(rp.plan, rp.params);
    slots = motion::ContactSlots::of(model, model.feet());
    for (int s = 0; s < slots.size(); ++s) {
      const std::string& n = model.frames()[slots.frame[s]].name;
      (n == "left_foot" ? left : right) = s;
    }
    snap.q = model.nominalConfiguration();
    weight = model.totalMass() * -model.gravity().z();
  }
  /// A follower of the planned walk on flat ground.
  motion::PlanFollower follower() const {
    return motion::PlanFollower(model, slots, rp.plan, result.trajectory, {motion::groundBox()},
                                data);
  }
  /// The measured wrench of `slot`'s foot: a normal force fz [N] alone.
  void setForce(int slot, double fz) {
    snap.feet[slots.foot[slot]].wrench_S.setZero();
    snap.feet[slots.foot[slot]].wrench_S[2] = fz;
  }
};

}  // namespace mocca::test
