#include "mocca/centroidal/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "mocca/common/error.hpp"
#include "mocca/contact/wrench_cone.hpp"

namespace mocca::centroidal {

namespace {
// The reach bound is enforced at knots; between them the CoM (a cubic) may bulge out by
// O(h^2 |r''|): about 1 mm with 0.1 s segments when the bound is active. Tolerated up to 5 mm.
constexpr double kReachToleranceBetweenKnots = 5e-3;  // [m]

double number(const YAML::Node& n, const std::string& file, const std::string& field) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) throw InputError(file, field, "must be finite");
    return v;
  } catch (const YAML::Exception&) {
    throw InputError(file, field,
                     "expected a number, got '" + (n.IsScalar() ? n.Scalar() : "?") + "'");
  }
}
}  // namespace

PlannerParameters plannerParameters(const contact::ContactPlan& plan, double mass,
                                    double max_contact_distance, double nominal_com_height) {
  PlannerParameters p;
  p.mass = mass;
  p.max_contact_distance = max_contact_distance;
  p.nominal_com_height = nominal_com_height;
  const std::string file = plan.file.string();
  if (!plan.planner) return p;
  const YAML::Node& node = *plan.planner;
  if (!node || node.IsNull()) return p;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string field = "planner." + key;
    const YAML::Node v = kv.second;
    if (key == "knot_dt_s") {
      p.knot_dt = number(v, file, field);
      if (!(p.knot_dt > 0.0)) throw InputError(file, field, "must be > 0, got " + v.Scalar());
    } else if (key == "friction_facets") {
      const double f = number(v, file, field);
      if (f != std::floor(f) || f < 3 || f > 64) {
        throw InputError(file, field, "must be an integer in [3, 64], got " + v.Scalar());
      }
      p.friction_facets = static_cast<int>(f);
    } else if (key == "friction_fraction") {
      p.friction_fraction = number(v, file, field);
      if (!(p.friction_fraction > 0.0 && p.friction_fraction <= 1.0)) {
        throw InputError(file, field, "must be in (0, 1], got " + v.Scalar());
      }
    } else if (key == "final_at_rest") {
      try {
        p.final_at_rest = v.as<bool>();
      } catch (const YAML::Exception&) {
        throw InputError(file, field, "expected true or false");
      }
    } else if (key == "reference_smoothing_s") {
      p.reference_smoothing = number(v, file, field);
      if (p.reference_smoothing < 0.0) throw InputError(file, field, "must be >= 0");
    } else if (key == "weights") {
      if (!v.IsMap()) throw InputError(file, field, "expected a mapping");
      for (const auto& wk : v) {
        const std::string name = wk.first.as<std::string>();
        const std::string wf = field + "." + name;
        const double w = number(wk.second, file, wf);
        if (!(w >= 0.0)) throw InputError(file, wf, "must be >= 0, got " + wk.second.Scalar());
        PlannerWeights& W = p.weights;
        if (name == "com")
          W.com = w;
        else if (name == "linear_momentum")
          W.linear_momentum = w;
        else if (name == "angular_momentum")
          W.angular_momentum = w;
        else if (name == "force")
          W.force = w;
        else if (name == "torque")
          W.torque = w;
        else if (name == "force_rate")
          W.force_rate = w;
        else if (name == "torque_rate")
          W.torque_rate = w;
        else {
          throw InputError(file, wf,
                           "unknown key (allowed: com, linear_momentum, angular_momentum, force, "
                           "torque, force_rate, torque_rate)");
        }
      }
    } else {
      throw InputError(file, field,
                       "unknown key (allowed: knot_dt_s, friction_facets, friction_fraction, "
                       "final_at_rest, reference_smoothing_s, weights)");
    }
  }
  return p;
}

TrajectoryCheck checkTrajectory(const MomentumTrajectory& traj, const PlannerParameters& p,
                                double dt) {
  TrajectoryCheck chk;
  const auto& phases = traj.phases();
  std::vector<Eigen::MatrixXd> cones;
  for (const ContactPhase& ph : phases) {
    contact::ContactSurface planned = ph.surface;  // the planner's cone: friction_fraction · μ
    planned.friction *= p.friction_fraction;
    cones.push_back(contact::contactWrenchCone(planned, p.friction_facets));
  }
  std::vector<int> leg_of(phases.size(), -1);
  for (std::size_t j = 0; j < phases.size(); ++j) {
    for (std::size_t l = 0; l < p.legs.size(); ++l) {
      if (phases[j].surface.type == contact::ContactType::kSurface &&
          p.legs[l].effector == phases[j].effector_name) {
        leg_of[j] = static_cast<int>(l);
      }
    }
  }
  const auto& knots = traj.knots();
  std::vector<bool> loaded(knots.size());
  for (std::size_t k = 0; k < knots.size(); ++k)
    loaded[k] = traj.knotCarriesLoad(static_cast<int>(k));
  const int n = static_cast<int>(std::floor(traj.duration() / dt + 1e-9)) + 1;
  for (int i = 0; i < n; ++i) {
    const double t = std::min(i * dt, traj.duration());
    const Eigen::Vector3d r = traj.state(t).r;
    // Vertical acceleration, outside the segments touching a knot without load.
    {
      const auto it = std::upper_bound(knots.begin(), knots.end(), t);
      const int k = std::clamp(static_cast<int>(it - knots.begin()) - 1, 0,
                               static_cast<int>(knots.size()) - 2);
      if (loaded[k] && loaded[k + 1]) {
        const double az = std::abs(traj.rate(t).l_dot.z() / traj.mass());
        chk.max_vertical_acceleration = std::max(chk.max_vertical_acceleration, az);
        if (p.max_vertical_acceleration > 0.0) {
          chk.max_vertical_acceleration_violation =
              std::max(chk.max_vertical_acceleration_violation, az - p.max_vertical_acceleration);
        }
      }
    }
    const double yaw = p.legs.empty() ? 0.0 : supportYaw(phases, t);
    for (std::size_t j = 0; j < phases.size(); ++j) {
      const ContactPhase& ph = phases[j];
      const Eigen::Matrix<double, 6, 1> w = traj.wrench(static_cast<int>(j), t);
      if (t < ph.t_start || t > ph.t_end) {
        chk.max_inactive_wrench = std::max(chk.max_inactive_wrench, w.cwiseAbs().maxCoeff());
        continue;
      }
      if (leg_of[j] >= 0) {
        const LegLimits& leg = p.legs[leg_of[j]];
        const Eigen::Vector3d h =
            r + Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * leg.hip_offset;
        const double dist = (ph.surface.p_WC - h).norm();
        chk.max_hip_distance_below =
            std::max(chk.max_hip_distance_below, p.min_leg_fraction * leg.length - dist);
        chk.max_hip_distance_above =
            std::max(chk.max_hip_distance_above, dist - p.max_leg_fraction * leg.length);
      } else {
        const double reach = (ph.surface.p_WC - r).norm() - p.max_contact_distance;
        chk.max_reach_violation = std::max(chk.max_reach_violation, reach);
      }
      const int dim = ph.dim();
      const Eigen::VectorXd a = cones[j] * w.head(dim);
      const int facets = p.friction_facets;
      for (int k = 0; k < a.size(); ++k) {
        if (k < facets) {
          chk.max_friction_violation = std::max(chk.max_friction_violation, a(k));
        } else if (k >= facets + 4) {
          chk.max_normal_torque_violation = std::max(chk.max_normal_torque_violation, a(k));
        }
      }
      if (dim == 6) {
        const Eigen::Vector2d half = ph.surface.half_extents;
        if (w(2) > 1e-6) {
          const Eigen::Vector2d cop = contact::centerOfPressure(w);
          const double out = std::max(std::abs(cop.x()) - half.x(), std::abs(cop.y()) - half.y());
          chk.max_cop_violation = std::max(chk.max_cop_violation, out);
        } else {
          // No pressure (the CoP is undefined): a torque is a violation of the CoP rows beyond
          // what the solver's tolerance on them admits (1e-8 per unit mass, 1e-6 N·m for 100 kg).
          const double tol = 1e-8 * traj.mass();
          chk.max_cop_violation = std::max(
              chk.max_cop_violation, w.segment<2>(3).cwiseAbs().maxCoeff() > tol ? INFINITY : 0.0);
        }
      }
    }
    ++chk.samples;
  }
  return chk;
}

contact::ContactPlan cutPlan(const contact::ContactPlan& plan, double t_cut) {
  if (!(t_cut >= 0.0 && t_cut < plan.duration)) {
    throw InputError(
        plan.file.string(), "t_cut",
        "must be in [0, " + std::to_string(plan.duration) + "), got " + std::to_string(t_cut));
  }
  constexpr double kEps = 1e-9;  // [s]
  contact::ContactPlan out = plan;
  out.duration = plan.duration - t_cut;
  out.initial_com.reset();
  for (auto& e : out.effectors) {
    std::vector<contact::Contact> kept;
    for (contact::Contact c : e.contacts) {
      if (c.t_end <= t_cut + kEps) continue;
      c.t_start = std::max(0.0, c.t_start - t_cut);
      c.t_end = std::min(out.duration, c.t_end - t_cut);
      kept.push_back(c);
    }
    e.contacts = std::move(kept);
  }
  return out;
}

PlanResult planMomentum(const contact::ContactPlan& plan, const PlannerParameters& params,
                        const PlanOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const CentroidalProblem problem(plan, params);
  const Eigen::VectorXd z0 =
      options.warm_start != nullptr
          ? problem.initialGuess(*options.warm_start, options.warm_start_offset)
          : problem.initialGuess();
  PlanResult out;
  out.setup_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.num_knots = problem.numKnots();
  out.num_variables = problem.numVariables();
  out.num_equalities = problem.numEqualities();
  out.num_inequalities = problem.numInequalities();
  SolverResult res = options.solver == SolverKind::kIpopt
                         ? solveIpopt(problem, z0, options.solver_options)
                         : solveInteriorPoint(problem, z0, options.solver_options);
  out.solver = options.solver == SolverKind::kIpopt ? "ipopt" : "interior_point";
  out.status = res.status;
  out.iterations = res.iterations;
  out.solve_time_ms = res.solve_time_ms;
  out.cost = res.cost;
  out.trajectory = problem.trajectory(res.z);
  // Residual of the exact segment integral of Eq. 1 at the solver's knots, in SI units.
  Eigen::VectorXd c;
  problem.equalities(res.z, c);
  for (int k = 0; k + 1 < problem.numKnots(); ++k) {
    const int i = problem.segmentRow(k);
    out.max_com_residual =
        std::max(out.max_com_residual, c.segment<3>(i).lpNorm<Eigen::Infinity>());
    out.max_linear_momentum_residual =
        std::max(out.max_linear_momentum_residual,
                 params.mass * c.segment<3>(i + 3).lpNorm<Eigen::Infinity>());
    out.max_angular_momentum_residual =
        std::max(out.max_angular_momentum_residual,
                 params.mass * c.segment<3>(i + 6).lpNorm<Eigen::Infinity>());
  }
  out.check = checkTrajectory(out.trajectory, params);
  const bool checks_ok =
      out.check.max_friction_violation <= 1e-3 && out.check.max_cop_violation <= 1e-5 &&
      out.check.max_normal_torque_violation <= 1e-3 &&
      out.check.max_reach_violation <= kReachToleranceBetweenKnots &&
      out.check.max_hip_distance_below <= kReachToleranceBetweenKnots &&
      out.check.max_hip_distance_above <= kReachToleranceBetweenKnots &&
      out.check.max_vertical_acceleration_violation <= 1e-3 && out.check.max_inactive_wrench == 0.0;
  out.success = res.status == SolveStatus::kOptimal && checks_ok;
  if (!out.success) out.worst_constraints = problem.worstConstraints(res.z, 5);
  return out;
}

}  // namespace mocca::centroidal
