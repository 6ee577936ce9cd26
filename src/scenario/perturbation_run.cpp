#include "perturbation_run.hpp"

#include <algorithm>

#include "mocca/common/error.hpp"
#include "plan_run.hpp"

namespace mocca::scenario {

sim::WorldSpec simulatedWorld(const ScenarioSpec& spec_in) {
  const ScenarioSpec spec = detail::withPlanTerrain(spec_in);
  sim::WorldSpec world = spec.world;
  const Perturbations& p = spec.perturbations;
  if (!p.stones.empty()) {
    bool contact_target = false;
    for (const auto& s : p.stones) contact_target = contact_target || s.stone < 0;
    std::optional<contact::ContactPlan> plan;
    if (contact_target && spec.plan_file) plan = detail::alignedPlan(spec);
    world.stones =
        perturbStones(p, spec.world.stones, plan ? &*plan : nullptr, spec.world.ground_height);
  }
  if (p.ground_friction) {
    world.friction = *p.ground_friction;
    world.friction_priority = true;
  }
  for (const CapturePush& c : p.pushes) {
    sim::PushSpec push;
    push.body = c.body;
    push.point_B = c.point_B;
    push.direction = c.direction;
    push.shape = c.shape;
    push.peak_n = 0.0;  // sized at its start (PerturbationRun::beforeStep)
    push.start_s = c.start_s;
    push.duration_s = c.duration_s;
    world.pushes.push_back(push);
  }
  return world;
}

std::unique_ptr<robot::RobotModel> controllerModel(const ScenarioSpec& spec,
                                                   const robot::RobotModel& truth) {
  const Perturbations& p = spec.perturbations;
  if (!p.controllerModelPerturbed()) return nullptr;
  std::shared_ptr<mjModel> m(mj_copyModel(nullptr, truth.mj()), mj_deleteModel);
  robot::scaleMasses(m.get(), p.controller_mass_scale, p.controller_body_mass_scale,
                     spec.file.string(), "perturbations.controller_body_mass_scale");
  return std::make_unique<robot::RobotModel>(truth.description(), std::move(m));
}

namespace detail {

PerturbationRun::PerturbationRun(const ScenarioSpec& spec, std::size_t nominal_pushes)
    : spec_(spec), first_push_(nominal_pushes), sized_(spec.perturbations.pushes.size()) {
  const Perturbations& p = spec.perturbations;
  if (p.stones.empty()) return;
  std::optional<contact::ContactPlan> plan;
  if (spec.plan_file) plan = alignedPlan(spec);
  (void)perturbStones(p, spec.world.stones, plan ? &*plan : nullptr, spec.world.ground_height,
                      &motions_);
}

std::vector<std::vector<motion::ContactOutcome>> PerturbationRun::onSimulatedSurfaces(
    const motion::PlanFollower& follower) {
  std::vector<std::vector<motion::ContactOutcome>> out = follower.outcomes();
  nominal_position_error_m_ = nominal_angle_error_rad_ = 0.0;
  contacts_on_moved_stones_ = 0;
  for (std::size_t s = 0; s < out.size(); ++s) {
    const int e = follower.effectorOf(static_cast<int>(s));
    const auto& contacts = follower.plan().effectors[e].contacts;
    for (std::size_t k = 0; k < out[s].size() && k < contacts.size(); ++k) {
      motion::ContactOutcome& o = out[s][k];
      if (!o.reached) continue;
      nominal_position_error_m_ = std::max(nominal_position_error_m_, o.position_error_m);
      nominal_angle_error_rad_ = std::max(nominal_angle_error_rad_, o.angle_error_rad);
      const contact::ContactSurface& c = contacts[k].surface;
      for (const SurfaceMotion& m : motions_) {
        if (!m.carries(c)) continue;
        ++contacts_on_moved_stones_;
        // The measured sole at touchdown, from its pose in the planned contact frame.
        const Eigen::Vector3d p = c.p_WC + c.R_WC * o.p_C;
        const double angle = o.rotation_C.norm();
        const Eigen::Vector3d axis =
            angle > 0.0 ? Eigen::Vector3d(o.rotation_C / angle) : Eigen::Vector3d::UnitZ();
        const Eigen::Matrix3d R = c.R_WC * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
        const Eigen::Vector3d p_sim = m.X * c.p_WC;
        const Eigen::Matrix3d R_sim = m.X.linear() * c.R_WC;
        o.position_error_m = (p - p_sim).norm();
        o.angle_error_rad = Eigen::AngleAxisd(R_sim.transpose() * R).angle();
        break;
      }
    }
  }
  return out;
}

void PerturbationRun::applyInitialState(const robot::RobotModel& truth, sim::World* world) const {
  const InitialPerturbation& init = spec_.perturbations.initial;
  if (!init.any()) return;
  const Eigen::VectorXd q =
      perturbedInitialConfiguration(truth, world->q(), init, spec_.file.string());
  world->reset(q, Eigen::VectorXd::Zero(truth.nv()));
}

void PerturbationRun::beforeStep(double t, double dt, const robot::RobotModel& truth,
                                 const robot::RobotData& data, sim::World* world) {
  const auto& pushes = spec_.perturbations.pushes;
  for (std::size_t j = 0; j < pushes.size(); ++j) {
    Sized& s = sized_[j];
    if (s.done || t + dt < pushes[j].start_s - 1e-9) continue;
    std::vector<int> loaded;
    const double weight = truth.totalMass() * -truth.gravity().z();
    for (std::size_t f = 0; f < truth.feet().size(); ++f) {
      if (world->foot(static_cast<int>(f)).wrench[2] > 0.03 * weight) {
        loaded.push_back(truth.feet()[f]);
        s.loaded.push_back(truth.frames()[truth.feet()[f]].name);
      }
    }
    s.done = true;
    s.t_s = t;
    if (!loaded.empty()) {
      s.impulse_ns = capturePushImpulse(truth, data, pushes[j], loaded, &s.bound_ns);
      s.peak_n = peakForImpulse(pushes[j].shape, pushes[j].duration_s, s.impulse_ns);
    }
    world->setPushPeak(first_push_ + j, s.peak_n);
  }
}

nlohmann::json PerturbationRun::report(const robot::RobotModel& truth,
                                       const robot::RobotModel& controller) const {
  const Perturbations& p = spec_.perturbations;
  nlohmann::json j;
  j["simulated_mass_kg"] = truth.totalMass();
  j["controller_mass_kg"] = controller.totalMass();
  j["controller_mass_scale"] = p.controller_mass_scale;
  nlohmann::json bodies = nlohmann::json::object();
  for (const auto& b : p.controller_body_mass_scale) bodies[b.body] = b.scale;
  j["controller_body_mass_scale"] = bodies;
  if (p.ground_friction) j["ground_friction"] = *p.ground_friction;
  if (p.sole_wrench_noise.any()) {
    j["sole_wrench_noise"] = {{"force_n", p.sole_wrench_noise.force_n},
                              {"torque_nm", p.sole_wrench_noise.torque_nm},
                              {"seed", p.sole_wrench_noise.seed}};
  }
  j["stones"] = nlohmann::json::array();
  for (const auto& s : p.stones) {
    nlohmann::json e = {{"height_m", s.height_m}, {"tilt_rad", s.tilt_rad}};
    if (s.stone >= 0) {
      e["stone"] = s.stone;
    } else {
      e["contact"] = {{"effector", s.effector}, {"index", s.contact}};
    }
    j["stones"].push_back(e);
  }
  if (p.initial.com_offset_m) {
    const auto& c = *p.initial.com_offset_m;
    j["initial"]["com_offset_m"] = {c.x(), c.y(), c.z()};
  }
  if (p.initial.any()) j["initial"]["base_pitch_rad"] = p.initial.base_pitch_rad;
  if (!p.stones.empty()) {
    j["contacts_on_perturbed_stones"] = contacts_on_moved_stones_;
    j["max_placement_error_to_nominal_plan_m"] = nominal_position_error_m_;
    j["max_placement_angle_error_to_nominal_plan_rad"] = nominal_angle_error_rad_;
  }
  j["pushes"] = nlohmann::json::array();
  for (std::size_t k = 0; k < p.pushes.size(); ++k) {
    const auto& d = p.pushes[k].direction;
    const Sized& s = sized_[k];
    j["pushes"].push_back({{"body", p.pushes[k].body},
                           {"direction", {d.x(), d.y(), d.z()}},
                           {"start_s", p.pushes[k].start_s},
                           {"capture_bound_fraction", p.pushes[k].capture_bound_fraction},
                           {"sized", s.done},
                           {"sized_at_s", s.t_s},
                           {"loaded_soles", s.loaded},
                           {"capture_bound_ns", s.bound_ns},
                           {"impulse_ns", s.impulse_ns},
                           {"peak_n", s.peak_n}});
  }
  return j;
}

}  // namespace detail

}  // namespace mocca::scenario
