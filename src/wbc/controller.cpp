#include "mocca/wbc/controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "mocca/common/error.hpp"
#include "mocca/common/gravity.hpp"
#include "mocca/common/yaml.hpp"

namespace mocca::wbc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A hinge counts as a sole axis' joint when its axis is within acos(0.95) ≈ 18° of it.
constexpr double kAxisAlignment = 0.95;

const char* const kTaskTypes[] = {
    "newton_euler", "contact",    "wrench_cone",      "torque_limits", "joint_limits",
    "momentum",     "swing_foot", "base_orientation", "posture",       "force_regularisation"};

std::unique_ptr<Task> makeTask(const TaskSpec& s) {
  std::unique_ptr<Task> t;
  auto gains = [&](auto* task) {
    if (s.kp >= 0) task->kp = s.kp;
    if (s.kd >= 0) task->kd = s.kd;
  };
  if (s.type == "newton_euler") {
    t = std::make_unique<NewtonEulerTask>();
  } else if (s.type == "contact") {
    auto c = std::make_unique<ContactTask>();
    gains(c.get());
    t = std::move(c);
  } else if (s.type == "wrench_cone") {
    auto w = std::make_unique<WrenchConeTask>(s.facets);
    w->min_normal_fraction = s.min_normal_fraction;
    t = std::move(w);
  } else if (s.type == "torque_limits") {
    t = std::make_unique<TorqueLimitTask>();
  } else if (s.type == "joint_limits") {
    auto j = std::make_unique<JointLimitTask>();
    j->max_deceleration = s.max_deceleration;
    t = std::move(j);
  } else if (s.type == "momentum") {
    auto m = std::make_unique<MomentumTask>();
    m->axis_weights = s.axis_weights;
    m->posture_return = s.posture_return;
    m->posture_return_damping = s.posture_return_damping;
    m->swing_damping = s.swing_damping;
    t = std::move(m);
  } else if (s.type == "swing_foot") {
    auto w = std::make_unique<SwingFootTask>();
    gains(w.get());
    t = std::move(w);
  } else if (s.type == "base_orientation") {
    auto b = std::make_unique<BaseOrientationTask>();
    gains(b.get());
    t = std::move(b);
  } else if (s.type == "posture") {
    auto p = std::make_unique<PostureTask>();
    gains(p.get());
    p->skip_constrained_chains = s.skip_constrained_chains;
    t = std::move(p);
  } else if (s.type == "force_regularisation") {
    auto f = std::make_unique<ForceRegularisationTask>();
    f->load_weighting = s.load_weighting;
    f->min_load_fraction = s.min_load_fraction;
    t = std::move(f);
  }
  t->weight = s.weight;
  return t;
}

// Positive (or, with allow_zero, non-negative) finite weights, exactly `size` of them.
Eigen::VectorXd positiveWeights(const YamlNode& n, int size, bool allow_zero = false) {
  const Eigen::VectorXd w = n.asVector(size);
  const auto items = n.elements();
  for (int i = 0; i < w.size(); ++i) {
    const bool ok = allow_zero ? w[i] >= 0.0 : w[i] > 0.0;
    if (!ok || !std::isfinite(w[i])) {
      items[i].fail(std::string("weights must be ") + (allow_zero ? "non-negative" : "positive") +
                    ", got " + items[i].asString());
    }
  }
  return w;
}

feedback::LqrCost loadLqrCost(const YamlNode& n) {
  n.allowOnly({"q_com", "q_com_velocity", "q_angular", "r_force", "r_torque", "r_angular_rate",
               "min_load"});
  feedback::LqrCost c;
  if (const auto q = n.optional("q_com")) c.q_com = positiveWeights(*q, 3);
  if (const auto q = n.optional("q_com_velocity")) c.q_com_velocity = positiveWeights(*q, 3);
  if (const auto q = n.optional("q_angular")) c.q_angular = positiveWeights(*q, 3);
  if (const auto r = n.optional("r_force")) c.r_force = positiveWeights(*r, 2);
  if (const auto r = n.optional("r_torque")) c.r_torque = positiveWeights(*r, 2);
  if (const auto r = n.optional("r_angular_rate")) c.r_angular_rate = positiveWeights(*r, 3, true);
  if (const auto l = n.optional("min_load")) {
    c.min_load = l->asPositive();
    if (c.min_load > 1.0) l->fail("min_load is a load fraction in (0, 1], got " + l->asString());
  }
  return c;
}

}  // namespace

feedback::SoleTorqueLimit soleTorqueLimit(const robot::RobotModel& model, int frame) {
  feedback::SoleTorqueLimit lim;
  if (frame < 0 || frame >= static_cast<int>(model.frames().size())) return lim;
  robot::RobotData data(model);
  data.update(model.nominalConfiguration(), Eigen::VectorXd::Zero(model.nv()));
  const mjModel* m = model.mj();
  const mjData* md = data.mj();
  const Eigen::Vector3d p_WC = data.position(frame);
  const Eigen::Matrix3d R_WC = data.rotation(frame);
  const auto& dofs = model.actuatedDofs();
  bool found[2] = {false, false};  // [0]: the joint bounding the CoP's x (axis along C's y)
  for (int b = model.frames()[frame].body; b > 0 && b != model.baseBody();
       b = m->body_parentid[b]) {
    for (int j = m->body_jntadr[b]; j < m->body_jntadr[b] + m->body_jntnum[b]; ++j) {
      if (m->jnt_type[j] != mjJNT_HINGE) continue;
      const Eigen::Vector3d u_C =
          R_WC.transpose() * Eigen::Map<const Eigen::Vector3d>(md->xaxis + 3 * j);
      const Eigen::Vector3d a_C =
          R_WC.transpose() * (Eigen::Map<const Eigen::Vector3d>(md->xanchor + 3 * j) - p_WC);
      // Along C's y: it bounds the CoP's x (k = 0); along C's x: the CoP's y (k = 1).
      const int k = std::abs(u_C.y()) >= kAxisAlignment   ? 0
                    : std::abs(u_C.x()) >= kAxisAlignment ? 1
                                                          : -1;
      if (k < 0 || found[k]) continue;
      found[k] = true;
      const auto it = std::find(dofs.begin(), dofs.end(), m->jnt_dofadr[j]);
      const double tau = it == dofs.end() ? 0.0 : model.torqueLimits()[it - dofs.begin()];
      // The moment of a normal force f_z at p about the axis: f_z (u_x (p − a)_y − u_y (p − a)_x).
      lim.torque_nm(k) = tau / std::abs(k == 0 ? u_C.y() : u_C.x());
      lim.axis_C(k) = a_C(k);
    }
    if (found[0] && found[1]) break;
  }
  return lim;
}

std::string_view toString(FallbackReason r) {
  switch (r) {
    case FallbackReason::kNone:
      return "";
    case FallbackReason::kBadState:
      return "bad state";
    case FallbackReason::kWrongSize:
      return "bad state: q (nq), v (nv), the posture reference (na) or the contact references (one "
             "per declared contact) of the wrong size";
    case FallbackReason::kOtherModel:
      return "bad state: data of another model";
    case FallbackReason::kSolverFailed:
      return "solver failed";
    case FallbackReason::kHardViolated:
      return "hard constraints violated";
    case FallbackReason::kInactiveWrench:
      return "an inactive contact carries a wrench";
  }
  return "unknown";
}

ControllerDescription loadControllerDescription(const std::filesystem::path& file,
                                                const robot::RobotModel& model) {
  const auto root = YamlNode::loadFile(file);
  root.allowOnly({"name", "contacts", "momentum_feedback", "joint_friction", "levels"});
  ControllerDescription d;
  d.file = std::filesystem::absolute(file).lexically_normal();
  d.name = root.required("name").asString();
  for (const auto& c : root.required("contacts").elements()) {
    const std::string name = c.asString();
    const int f = model.frameIndex(name);
    if (f < 0 || model.frames()[f].role != robot::Frame::Role::kFoot) {
      std::string feet;
      for (int i : model.feet()) feet += (feet.empty() ? "" : ", ") + model.frames()[i].name;
      c.fail("'" + name + "' is not a foot of robot '" + model.description().name +
             "' (its feet: " + feet + ")");
    }
    d.contacts.push_back(name);
  }
  if (const auto mf = root.optional("momentum_feedback")) {
    mf->allowOnly({"type", "kp_com", "kd_com", "kd_kappa", "lqr", "cop_bound", "cop_bound_margin_m",
                   "cop_bound_min_margin_m", "cop_bound_torque_limits"});
    if (const auto t = mf->optional("type")) {
      const std::string type = t->asString();
      if (type == "lqr") {
        d.feedback_type = MomentumFeedbackType::kLqr;
      } else if (type != "pd") {
        t->fail("unknown momentum feedback '" + type + "' (types: pd, lqr)");
      }
    }
    if (const auto lqr = mf->optional("lqr")) {
      if (d.feedback_type != MomentumFeedbackType::kLqr) {
        lqr->fail("an lqr block needs momentum_feedback.type: lqr");
      }
      d.lqr = loadLqrCost(*lqr);
    }
    auto gain3 = [](const YamlNode& n) {
      const Eigen::Vector3d g = n.asVector(3);
      if (!(g.minCoeff() >= 0.0)) n.fail("gains must be non-negative");
      return g;
    };
    if (const auto g = mf->optional("kp_com")) d.kp_com = gain3(*g);
    if (const auto g = mf->optional("kd_com")) d.kd_com = gain3(*g);
    if (const auto g = mf->optional("kd_kappa")) d.kd_kappa = gain3(*g);
    if (const auto b = mf->optional("cop_bound")) d.cop_bound.enabled = b->asBool();
    if (const auto b = mf->optional("cop_bound_margin_m"))
      d.cop_bound.margin_m = b->asNonNegative();
    if (const auto b = mf->optional("cop_bound_min_margin_m"))
      d.cop_bound.min_margin_m = b->asNonNegative();
    if (const auto b = mf->optional("cop_bound_torque_limits")) {
      d.cop_bound.torque_limits = b->asBool();
    }
  }
  if (d.cop_bound.torque_limits) {
    for (std::size_t i = 0; i < d.contacts.size() && i < d.cop_bound.soles.size(); ++i) {
      d.cop_bound.soles[i] = soleTorqueLimit(model, model.frameIndex(d.contacts[i]));
    }
  }
  if (const auto jf = root.optional("joint_friction")) {
    jf->allowOnly({"compensate", "lookahead_s", "velocity_scale"});
    if (const auto c = jf->optional("compensate")) d.joint_friction.enabled = c->asBool();
    if (const auto l = jf->optional("lookahead_s"))
      d.joint_friction.lookahead_s = l->asNonNegative();
    if (const auto v = jf->optional("velocity_scale"))
      d.joint_friction.velocity_scale = v->asPositive();
  }
  const auto levels = root.required("levels");
  for (const auto& l : levels.elements()) {
    l.allowOnly({"name", "tasks"});
    LevelSpec level;
    level.name = l.required("name").asString();
    const auto tasks = l.required("tasks");
    for (const auto& t : tasks.elements()) {
      t.allowOnly({"type", "weight", "kp", "kd", "facets", "max_deceleration", "axis_weights",
                   "skip_constrained_chains", "posture_return", "posture_return_damping",
                   "swing_damping", "min_normal_fraction", "load_weighting", "min_load_fraction"});
      TaskSpec s;
      const auto type = t.required("type");
      s.type = type.asString();
      bool known = false;
      std::string list;
      for (const char* k : kTaskTypes) {
        known = known || s.type == k;
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      if (!known) type.fail("unknown task '" + s.type + "' (tasks: " + list + ")");
      if (const auto w = t.optional("weight")) {
        s.weight = w->asDouble();
        if (!(s.weight > 0.0) || !std::isfinite(s.weight))
          w->fail("weight must be positive, got " + w->asString());
      }
      if (const auto k = t.optional("kp")) s.kp = k->asNonNegative();
      if (const auto k = t.optional("kd")) s.kd = k->asNonNegative();
      if (const auto f = t.optional("facets")) {
        s.facets = f->asInt();
        if (s.facets < 3) f->fail("a friction pyramid needs at least 3 facets");
      }
      if (const auto a = t.optional("max_deceleration")) s.max_deceleration = a->asNonNegative();
      if (const auto k = t.optional("min_normal_fraction")) {
        if (s.type != "wrench_cone") k->fail("min_normal_fraction is a wrench_cone task key");
        s.min_normal_fraction = k->asNonNegative();
      }
      if (const auto k = t.optional("skip_constrained_chains")) {
        if (s.type != "posture") k->fail("skip_constrained_chains is a posture task key");
        s.skip_constrained_chains = k->asBool();
      }
      if (const auto k = t.optional("posture_return")) {
        if (s.type != "momentum") k->fail("posture_return is a momentum task key");
        s.posture_return = k->asNonNegative();
      }
      if (const auto k = t.optional("posture_return_damping")) {
        if (s.type != "momentum") k->fail("posture_return_damping is a momentum task key");
        s.posture_return_damping = k->asNonNegative();
      }
      if (const auto k = t.optional("swing_damping")) {
        if (s.type != "momentum") k->fail("swing_damping is a momentum task key");
        s.swing_damping = k->asNonNegative();
      }
      if (const auto k = t.optional("load_weighting")) {
        if (s.type != "force_regularisation")
          k->fail("load_weighting is a force_regularisation key");
        s.load_weighting = k->asBool();
      }
      if (const auto k = t.optional("min_load_fraction")) {
        if (s.type != "force_regularisation") {
          k->fail("min_load_fraction is a force_regularisation key");
        }
        s.min_load_fraction = k->asPositive();
        if (s.min_load_fraction > 1.0) {
          k->fail("min_load_fraction is a fraction of the weight's share in (0, 1], got " +
                  k->asString());
        }
      }
      if (const auto a = t.optional("axis_weights")) {
        s.axis_weights = a->asVector(6);
        if (!(s.axis_weights.minCoeff() >= 0.0)) a->fail("weights must be non-negative");
      }
      level.tasks.push_back(s);
    }
    if (level.tasks.empty()) tasks.fail("level '" + level.name + "' has no tasks");
    d.levels.push_back(level);
  }
  if (d.levels.empty()) levels.fail("no levels");
  return d;
}

WholeBodyController::WholeBodyController(const robot::RobotModel& model,
                                         const ControllerDescription& description, double dt)
    : model_(model), desc_(description), data_(model) {
  const int nv = model.nv();
  for (const auto& name : desc_.contacts) {
    ContactState c;
    c.frame = model.frameIndex(name);
    c.half_extents = model.frames()[c.frame].half_extents;
    c.friction = model.frames()[c.frame].friction;
    contacts_.push_back(c);
  }
  const int nlambda = 6 * static_cast<int>(contacts_.size());
  J_lambda_.setZero(nv, nlambda);
  ctx_.model = &model;
  ctx_.data = &data_;
  ctx_.contacts = &contacts_;
  ctx_.J_lambda = &J_lambda_;
  ctx_.dt = dt;
  ctx_.nv = nv;
  ctx_.nlambda = nlambda;
  std::vector<bool> actuated(nv, false);
  for (int i : model.actuatedDofs()) actuated[i] = true;
  for (int i = 0; i < nv; ++i) {
    if (!actuated[i]) ctx_.unactuated.push_back(i);
  }
  // Shapes need references for nothing but sizes: row counts depend on the model and contacts.
  const int n = nv + nlambda;
  problem_.n = n;
  int eq_total = 0, ineq_total = 0;
  for (std::size_t k = 0; k < desc_.levels.size(); ++k) {
    std::vector<std::unique_ptr<Task>> tasks;
    qp::HqpLevel level;
    level.name = desc_.levels[k].name;
    int eq = 0, ineq = 0;
    bool hard = false;
    for (const auto& spec : desc_.levels[k].tasks) {
      tasks.push_back(makeTask(spec));
      eq += tasks.back()->equalityRows(ctx_);
      ineq += tasks.back()->inequalityRows(ctx_);
      hard = hard || spec.type == "wrench_cone" || spec.type == "torque_limits";
    }
    if (hard && hard_level_ < 0) hard_level_ = static_cast<int>(k);
    level.A.setZero(eq, n);
    level.b.setZero(eq);
    level.wA.setOnes(eq);
    level.C.setZero(ineq, n);
    level.l.setZero(ineq);
    level.u.setZero(ineq);
    level.wC.setOnes(ineq);
    eq_total += eq;
    ineq_total += ineq;
    problem_.levels.push_back(std::move(level));
    levels_.push_back(std::move(tasks));
  }
  // A wrench cone at or below the contact task's level need not say λ_c = 0 for an inactive
  // contact: the contact task does (WrenchConeTask::inactive_wrench_fixed).
  int contact_level = -1;
  for (std::size_t k = 0; k < levels_.size() && contact_level < 0; ++k)
    for (const auto& t : levels_[k])
      if (dynamic_cast<const ContactTask*>(t.get()) != nullptr) contact_level = static_cast<int>(k);
  for (std::size_t k = 0; contact_level >= 0 && k < levels_.size(); ++k)
    for (auto& t : levels_[k])
      if (auto* cone = dynamic_cast<WrenchConeTask*>(t.get()))
        cone->inactive_wrench_fixed = static_cast<int>(k) >= contact_level;
  // Each tick starts from the previous tick's solution (x and its active set): the controller's
  // optimum moves little between ticks, and the higher levels' optima reached from there do not
  // touch the wrench-cone rows that a path from x = 0 meets at the cone's vertex.
  qp::HqpOptions options;
  options.warmStartFromSolution = true;
  solver_ = std::make_unique<qp::HqpSolver>(n, static_cast<int>(problem_.levels.size()), eq_total,
                                            ineq_total, options);
  x_.setZero(n);
  friction_loss_.setZero(model.na());
  if (desc_.joint_friction.enabled) {
    for (int a = 0; a < model.na(); ++a)
      friction_loss_[a] = model.mj()->dof_frictionloss[model.actuatedDofs()[a]];
  }
  tau_.setZero(model.na());
  tau_good_.setZero(model.na());
  report_.hard_level = hard_level_;
}

WholeBodyController::~WholeBodyController() = default;

References WholeBodyController::makeReferences() const {
  References r;
  r.contacts.resize(contacts_.size());
  r.q_posture.resize(model_.na());
  for (int a = 0; a < model_.na(); ++a) {
    r.q_posture[a] = model_.nominalConfiguration()[model_.actuatedQposIndices()[a]];
  }
  r.momentum_rate.setZero();
  return r;
}

int WholeBodyController::contactIndex(const std::string& name) const {
  for (std::size_t c = 0; c < desc_.contacts.size(); ++c) {
    if (desc_.contacts[c] == name) return static_cast<int>(c);
  }
  return -1;
}

void WholeBodyController::fallback(FallbackReason reason) {
  report_.ok = false;
  report_.fallback = reason;
  report_.reason = toString(reason);
  report_.max_torque_ratio = 0.0;
  report_.torque_rows_at_limit = 0;
  report_.max_friction_torque = 0.0;
  for (int a = 0; a < model_.na(); ++a) {
    const double lim = model_.torqueLimits()[a];
    tau_[a] = std::isfinite(tau_good_[a]) ? std::clamp(tau_good_[a], -lim, lim) : 0.0;
    const double ratio = std::abs(tau_[a]) / lim;
    report_.max_torque_ratio = std::max(report_.max_torque_ratio, ratio);
    if (ratio >= 0.99) ++report_.torque_rows_at_limit;
  }
}

const Eigen::VectorXd& WholeBodyController::update(const Eigen::VectorXd& q,
                                                   const Eigen::VectorXd& v,
                                                   const References& refs) {
  const auto t0 = std::chrono::steady_clock::now();
  report_.ok = true;
  report_.fallback = FallbackReason::kNone;
  report_.reason = toString(FallbackReason::kNone);
  if (q.size() != model_.nq() || v.size() != model_.nv() || !sizesMatch(refs)) {
    fallback(FallbackReason::kWrongSize);
    return tau_;
  }
  if (!q.allFinite() || !v.allFinite()) {
    fallback(FallbackReason::kBadState);
    return tau_;
  }
  data_.update(q, v);
  compute(data_, refs);
  report_.time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return tau_;
}

const Eigen::VectorXd& WholeBodyController::update(const robot::RobotData& data,
                                                   const References& refs) {
  const auto t0 = std::chrono::steady_clock::now();
  report_.ok = true;
  report_.fallback = FallbackReason::kNone;
  report_.reason = toString(FallbackReason::kNone);
  if (&data.model() != &model_) {
    fallback(FallbackReason::kOtherModel);
    return tau_;
  }
  if (!sizesMatch(refs)) {
    fallback(FallbackReason::kWrongSize);
    return tau_;
  }
  if (!data.q().allFinite() || !data.v().allFinite()) {
    fallback(FallbackReason::kBadState);
    return tau_;
  }
  compute(data, refs);
  report_.time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return tau_;
}

bool WholeBodyController::sizesMatch(const References& refs) const {
  return refs.contacts.size() == contacts_.size() && refs.q_posture.size() == model_.na();
}

double WholeBodyController::inactiveWrench(const References& refs) const {
  double largest = 0.0;
  for (std::size_t c = 0; c < contacts_.size(); ++c)
    if (!refs.contacts[c].active)
      largest = std::max(largest, x_.segment<6>(ctx_.nv + 6 * c).cwiseAbs().maxCoeff());
  return largest;
}

void WholeBodyController::compute(const robot::RobotData& data, const References& refs) {
  ctx_.data = &data;
  ctx_.refs = &refs;
  for (std::size_t c = 0; c < contacts_.size(); ++c) {
    auto& st = contacts_[c];
    const bool active = refs.contacts[c].active;
    if (active && !st.was_active) {
      // Landing: the contact holds the sole where it is now (relative to its surface).
      const Eigen::Isometry3d X_inv = refs.contacts[c].X_surface.inverse();
      st.p_land = X_inv * data.position(st.frame);
      st.R_land = X_inv.linear() * data.rotation(st.frame);
    }
    st.was_active = active;
    const Eigen::Matrix3d& R = data.rotation(st.frame);
    const auto& J = data.jacobian(st.frame);
    J_lambda_.block(0, 6 * c, ctx_.nv, 3).noalias() = J.topRows<3>().transpose() * R;
    J_lambda_.block(0, 6 * c + 3, ctx_.nv, 3).noalias() = J.bottomRows<3>().transpose() * R;
  }
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    auto& level = problem_.levels[k];
    level.A.setZero();
    level.b.setZero();
    level.C.setZero();
    level.l.setConstant(-kInf);
    level.u.setConstant(kInf);
    int eq = 0, ineq = 0;
    for (const auto& task : levels_[k]) {
      const int me = task->equalityRows(ctx_), mi = task->inequalityRows(ctx_);
      if (me > 0) {
        task->equalities(ctx_, level.A.middleRows(eq, me), level.b.segment(eq, me));
        level.wA.segment(eq, me).setConstant(task->weight);
      }
      if (mi > 0) {
        task->inequalities(ctx_, level.C.middleRows(ineq, mi), level.l.segment(ineq, mi),
                           level.u.segment(ineq, mi));
        level.wC.segment(ineq, mi).setConstant(task->weight);
      }
      eq += me;
      ineq += mi;
    }
  }
  const auto& result = solver_->solve(problem_);
  report_.result = &result;
  report_.status = result.status;
  report_.solve_us = result.timeUs;
  report_.hard_slack = hard_level_ >= 0 ? result.levels[hard_level_].slackNorm : 0.0;
  x_ = result.x;
  if (result.status != qp::SolveStatus::kOptimal || !x_.allFinite()) {
    fallback(FallbackReason::kSolverFailed);
  } else if (report_.hard_slack > 1e-6 * model_.totalMass() * kStandardGravity) {
    fallback(FallbackReason::kHardViolated);
  } else if (inactiveWrench(refs) > 1e-6 * model_.totalMass() * kStandardGravity) {
    fallback(FallbackReason::kInactiveWrench);
  } else {
    const auto& M = data.massMatrix();
    const auto& h = data.nonlinearEffects();
    const auto& jf = desc_.joint_friction;
    report_.max_torque_ratio = 0.0;
    report_.torque_rows_at_limit = 0;
    report_.max_friction_torque = 0.0;
    for (int a = 0; a < model_.na(); ++a) {
      const int i = model_.actuatedDofs()[a];
      // Dry friction opposes the motion the solution asks for: v + T v̇ (a joint held by
      // stiction has v ≈ 0, but v̇ says where the tasks want it to go).
      const double heading = data.v()[i] + jf.lookahead_s * x_[i];
      const double tau_f = friction_loss_[a] * std::clamp(heading / jf.velocity_scale, -1.0, 1.0);
      report_.max_friction_torque = std::max(report_.max_friction_torque, std::abs(tau_f));
      const double t = M.row(i).dot(x_.head(ctx_.nv)) + h[i] -
                       J_lambda_.row(i).dot(x_.tail(ctx_.nlambda)) + tau_f;
      const double lim = model_.torqueLimits()[a];
      const double ratio = std::abs(t) / lim;  // before clamping: saturation is visible
      report_.max_torque_ratio = std::max(report_.max_torque_ratio, ratio);
      if (ratio >= 0.99) ++report_.torque_rows_at_limit;
      tau_[a] = std::clamp(t, -lim, lim);
    }
    tau_good_ = tau_;
  }
}

}  // namespace mocca::wbc
