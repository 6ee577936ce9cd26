#include "plan_run.hpp"

#include <algorithm>

#include "mocca/common/error.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/feedback/lqr.hpp"
#include "mocca/robot/description.hpp"
#include "mocca/sim/terrain.hpp"

namespace mocca::scenario::detail {

namespace {

contact::ContactPlan loadPlan(const ScenarioSpec& spec) {
  return contact::loadContactPlan(*spec.plan_file);
}

// The plan's effectors in the order of `names` (the controller's contacts), the others after.
void orderEffectors(const std::vector<std::string>& names, contact::ContactPlan* plan) {
  std::vector<contact::EndEffector> ordered;
  for (const auto& n : names) {
    for (const auto& e : plan->effectors)
      if (e.name == n) ordered.push_back(e);
  }
  for (const auto& e : plan->effectors) {
    if (std::find(names.begin(), names.end(), e.name) == names.end()) ordered.push_back(e);
  }
  plan->effectors = std::move(ordered);
}

}  // namespace

contact::ContactPlan alignedPlan(const ScenarioSpec& spec) {
  const contact::ContactPlan plan = loadPlan(spec);
  const robot::RobotModel model(robot::loadRobotDescription(spec.robot_file));
  const centroidal::RobotPlan rp = centroidal::planForRobot(plan, model);
  // The plan moved rigidly onto the robot (planForRobot's yaw and translation) but without its
  // t = 0 contacts set onto the measured soles: a sole a fraction of a degree off level at the
  // nominal posture (TALOS) would otherwise get a stone under it.
  contact::ContactPlan moved = plan;
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(rp.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (auto& e : moved.effectors) {
    for (auto& c : e.contacts) {
      c.surface.p_WC = Rz * c.surface.p_WC + rp.translation;
      c.surface.R_WC = Rz * c.surface.R_WC;
    }
  }
  return moved;
}

ScenarioSpec withPlanTerrain(const ScenarioSpec& spec) {
  if (!spec.plan_file || !spec.world.stones.empty()) return spec;
  const contact::ContactPlan moved = alignedPlan(spec);
  sim::TerrainOptions opt;
  opt.ground_height = spec.world.ground_height;
  ScenarioSpec out = spec;
  out.world.stones = sim::stonesFromPlan(moved, opt);
  return out;
}

nlohmann::json PlanStack::summary() const {
  return {{"file", robot_plan.plan.file.string()},
          {"solver", result.solver},
          {"status", centroidal::toString(result.status)},
          {"iterations", result.iterations},
          {"solve_time_ms", result.solve_time_ms},
          {"duration_s", result.trajectory.duration()},
          {"alignment_yaw_rad", robot_plan.yaw},
          {"max_first_contact_offset_m", robot_plan.max_first_contact_offset},
          {"max_vertical_acceleration_mps2", result.check.max_vertical_acceleration},
          {"max_reach_violation_m", result.check.max_reach_violation},
          {"feedback_law", law_name}};
}

nlohmann::json PlanStack::replanSummary() const {
  if (!replanner) return {{"enabled", false}};
  const motion::ReplanStats& st = replanner->stats();
  const motion::ReplanParams& p = replanner->params();
  const int solved = st.installed + st.failed;
  nlohmann::json failures = nlohmann::json::array();
  for (int i = 0; i < std::min(st.failed, motion::ReplanStats::kMaxFailures); ++i) {
    const auto& f = st.failures[i];
    failures.push_back({{"t_request_s", f.t_request_s},
                        {"status", f.mismatch ? std::string("phase mismatch")
                                              : std::string(centroidal::toString(f.status))}});
  }
  return {{"enabled", true},
          {"rate_hz", p.rate_hz},
          {"delay_s", p.delay_s},
          {"initial_state", p.soft_initial_state ? "soft" : "hard"},
          {"requested", st.requested},
          {"installed", st.installed},
          {"failed", st.failed},
          {"failures", failures},
          {"at_touchdown", st.at_touchdown},
          {"at_liftoff", st.at_liftoff},
          {"at_rate", st.at_rate},
          {"at_error", st.at_error},
          {"step_adjustment", p.step.enabled},
          {"steps_moved", st.steps_moved},
          {"max_step_shift_m", st.max_step_shift_m},
          {"error_velocity_mps", p.error_velocity_mps},
          {"max_com_jump_m", st.max_com_jump_m},
          {"max_momentum_jump_ns", st.max_momentum_jump_ns},
          {"solve_ms_mean", solved ? st.solve_ms_total / solved : 0.0},
          {"solve_ms_max", st.solve_ms_max},
          {"lqr_ms_mean", solved ? st.lqr_ms_total / solved : 0.0},
          {"lqr_ms_max", st.lqr_ms_max},
          {"wait_ms_total", st.wait_ms_total}};
}

std::unique_ptr<motion::PlanFollower> makePlanStack(const robot::RobotModel& model,
                                                    const motion::ContactSlots& slots,
                                                    const ScenarioSpec& spec,
                                                    const wbc::ControllerDescription& desc,
                                                    const robot::RobotData& d0, PlanStack* stack) {
  const contact::ContactPlan plan = loadPlan(spec);
  stack->robot_plan = centroidal::planForRobot(plan, model, &d0);
  stack->slot_names.clear();
  for (int s = 0; s < slots.size(); ++s)
    stack->slot_names.push_back(model.frames()[slots.frame[s]].name);
  // Effector i of the plan is slot i (the time-varying LQR's slots are the plan's effectors).
  orderEffectors(stack->slot_names, &stack->robot_plan.plan);
  stack->result = centroidal::planMomentum(stack->robot_plan.plan, stack->robot_plan.params);
  if (!stack->result.success) {
    throw InputError(spec.file.string(), "plan",
                     "the planner failed on " + spec.plan_file->string() + ": " +
                         centroidal::toString(stack->result.status));
  }
  std::vector<motion::ObstacleBox> boxes{motion::groundBox(spec.world.ground_height)};
  for (const auto& s : spec.world.stones) {
    boxes.push_back(motion::boxFromTop(s.top_center, s.half_extents,
                                       contact::rotationFromRpy(s.rpy[0], s.rpy[1], s.rpy[2])));
  }
  auto follower = std::make_unique<motion::PlanFollower>(model, slots, stack->robot_plan.plan,
                                                         stack->result.trajectory, boxes, d0);
  stack->follower = follower.get();
  if (desc.feedback_type == wbc::MomentumFeedbackType::kLqr) {
    stack->law = std::make_unique<feedback::TimeVaryingLqr>(
        stack->result.trajectory, desc.lqr, feedback::TimeVaryingOptions{}, desc.cop_bound);
    stack->law_name = "tv_lqr";
  } else {
    stack->law =
        std::make_unique<feedback::MomentumPd>(model.totalMass(), desc.kp_com, desc.kd_com,
                                               desc.kd_kappa, desc.cop_bound, model.gravity());
    stack->law_name = "pd";
  }
  if (spec.replan) {
    std::optional<feedback::LqrCost> cost;
    if (desc.feedback_type == wbc::MomentumFeedbackType::kLqr) cost = desc.lqr;
    stack->replanner = std::make_unique<motion::Replanner>(
        stack->robot_plan.plan, stack->robot_plan.params, *spec.replan, cost, desc.cop_bound);
  }
  // The pushes open the stance CoP margin's exemption windows (PlanCriteria::pushes).
  PlanCriteria criteria;
  for (const auto& p : spec.world.pushes)
    criteria.pushes.push_back({.start_s = p.start_s, .end_s = p.start_s + p.duration_s});
  for (const auto& p : spec.perturbations.pushes)
    criteria.pushes.push_back({.start_s = p.start_s, .end_s = p.start_s + p.duration_s});
  stack->metrics =
      std::make_unique<PlanMetrics>(model.totalMass() * -model.gravity().z(), criteria);
  return follower;
}

void observePlanTick(const motion::PlanFollower& follower, const motion::MotionOutput& out,
                     const robot::RobotModel& model, const robot::RobotData& data,
                     const robot::SensorSnapshot& sensors, bool controller_ok, int other_contacts,
                     PlanTick* tick, PlanMetrics* metrics) {
  const auto& slots = follower.slots();
  tick->slots.resize(slots.size());
  tick->t_s = sensors.time;
  tick->t_plan_s = follower.planTime();
  tick->com_m = data.com();
  tick->com_ref_m = out.momentum.state.r;
  tick->h = data.centroidalMomentum();
  tick->h_ref << out.momentum.state.l, out.momentum.state.kappa;
  for (int s = 0; s < slots.size(); ++s) {
    auto& st = tick->slots[s];
    st.state = follower.tracker(s).state();
    st.wrench_S = sensors.feet[slots.foot[s]].wrench_S;
    st.half_extents = model.frames()[slots.frame[s]].half_extents;
    st.R_WS = data.rotation(slots.frame[s]);
    // μ of the surface: the plan's contact the tracker is on (its stone's friction).
    const auto& contacts = follower.plan().effectors[follower.effectorOf(s)].contacts;
    const int k = follower.tracker(s).contact();
    st.friction = k >= 0 && k < static_cast<int>(contacts.size())
                      ? contacts[k].surface.friction
                      : model.frames()[slots.frame[s]].friction;
  }
  tick->controller_ok = controller_ok;
  tick->other_contacts = other_contacts;
  metrics->observe(*tick);
  if (out.failure != nullptr) metrics->fail(out.failure);
}

}  // namespace mocca::scenario::detail
