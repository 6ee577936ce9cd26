#include "mocca/wbc/tasks.hpp"

#include <cmath>
#include <limits>

#include "mocca/common/skew.hpp"
#include "mocca/common/so3.hpp"
#include "mocca/contact/wrench_cone.hpp"

namespace mocca::wbc {

namespace {

int numContacts(const Context& ctx) { return static_cast<int>(ctx.contacts->size()); }

// Pose error of a frame from (p_t, R_t), world-aligned [linear; angular].
Vector6 poseError(const robot::RobotData& d, int frame, const Eigen::Vector3d& p_t,
                  const Eigen::Matrix3d& R_t) {
  Vector6 e;
  e.head<3>() = d.position(frame) - p_t;
  e.tail<3>() = logSO3(d.rotation(frame) * R_t.transpose());
  return e;
}

}  // namespace

int NewtonEulerTask::equalityRows(const Context& ctx) const {
  return static_cast<int>(ctx.unactuated.size());
}

void NewtonEulerTask::equalities(const Context& ctx, RowBlock A, VecBlock b) const {
  const auto& M = ctx.data->massMatrix();
  const auto& h = ctx.data->nonlinearEffects();
  for (std::size_t r = 0; r < ctx.unactuated.size(); ++r) {
    const int i = ctx.unactuated[r];
    A.row(r).head(ctx.nv) = M.row(i);
    A.row(r).tail(ctx.nlambda) = -ctx.J_lambda->row(i);
    b[r] = -h[i];
  }
}

int ContactTask::equalityRows(const Context& ctx) const { return 6 * numContacts(ctx); }

void ContactTask::equalities(const Context& ctx, RowBlock A, VecBlock b) const {
  for (int c = 0; c < numContacts(ctx); ++c) {
    const auto& ref = ctx.refs->contacts[c];
    if (!ref.active) {
      // An inactive contact's wrench is zero: λ_c = 0 in the same six rows (the problem's shape
      // does not change). Its wrench cone (f_z ≤ 0) says so too, through 17 rows active at one
      // degenerate vertex that every lower level would carry; as equalities of this level they
      // are eliminated once and the cone rows project to nothing.
      A.block(6 * c, ctx.nv + 6 * c, 6, 6).setIdentity();
      continue;
    }
    const auto& st = (*ctx.contacts)[c];
    const Eigen::Vector3d p_t = ref.X_surface * st.p_land;
    const Eigen::Matrix3d R_t = ref.X_surface.linear() * st.R_land;
    const Vector6 e = poseError(*ctx.data, st.frame, p_t, R_t);
    A.block(6 * c, 0, 6, ctx.nv) = ctx.data->jacobian(st.frame);
    b.segment<6>(6 * c) = ref.A_surface - kd * (ctx.data->twist(st.frame) - ref.V_surface) -
                          kp * e - ctx.data->drift(st.frame);
  }
}

int WrenchConeTask::inequalityRows(const Context& ctx) const {
  return (contact::surfaceWrenchConeRows(facets) + 1) * numContacts(ctx);
}

void WrenchConeTask::inequalities(const Context& ctx, RowBlock C, VecBlock l, VecBlock u) const {
  const int rows = contact::surfaceWrenchConeRows(facets);
  int active = 0;
  for (const auto& ref : ctx.refs->contacts) active += ref.active ? 1 : 0;
  const double least =
      active > 0 ? -min_normal_fraction * ctx.model->totalMass() * ctx.model->gravity().z() / active
                 : 0.0;
  for (int c = 0; c < numContacts(ctx); ++c) {
    const auto& st = (*ctx.contacts)[c];
    const auto& ref = ctx.refs->contacts[c];
    const int r0 = (rows + 1) * c;
    const int col = ctx.nv + 6 * c;
    // λ_c = 0 already (the contact task's equalities): the cone would only add its rows, all
    // active at its vertex, to every working set below. They stay zero (the solver drops them).
    if (!ref.active && inactive_wrench_fixed) continue;
    // The friction of the surface when the motion layer knows it, else the sole's.
    const double mu = ref.friction > 0.0 ? ref.friction : st.friction;
    // The CoP kept ref.cop_margin inside the sole's edges (at most half the sole given away).
    const Eigen::Vector2d half = (st.half_extents.array() - std::max(0.0, ref.cop_margin))
                                     .max(0.5 * st.half_extents.array())
                                     .matrix();
    contact::surfaceWrenchCone(half, mu, facets, C.block(r0, col, rows, 6));
    u.segment(r0, rows).setZero();
    // The normal force bound: 0 for an inactive contact (the cone then forces λ_c = 0).
    C(r0 + rows, col + 2) = 1.0;
    u[r0 + rows] = ref.active ? std::max(0.0, ref.max_normal_force) : 0.0;
    if (ref.active && least > 0.0) l[r0 + rows] = std::min(least, u[r0 + rows]);
  }
}

int TorqueLimitTask::inequalityRows(const Context& ctx) const { return ctx.model->na(); }

void TorqueLimitTask::inequalities(const Context& ctx, RowBlock C, VecBlock l, VecBlock u) const {
  const auto& M = ctx.data->massMatrix();
  const auto& h = ctx.data->nonlinearEffects();
  const auto& dofs = ctx.model->actuatedDofs();
  for (int a = 0; a < ctx.model->na(); ++a) {
    const int i = dofs[a];
    C.row(a).head(ctx.nv) = M.row(i);
    C.row(a).tail(ctx.nlambda) = -ctx.J_lambda->row(i);
    l[a] = -ctx.model->torqueLimits()[a] - h[i];
    u[a] = ctx.model->torqueLimits()[a] - h[i];
  }
}

int JointLimitTask::inequalityRows(const Context& ctx) const { return ctx.model->na(); }

void JointLimitTask::inequalities(const Context& ctx, RowBlock C, VecBlock l, VecBlock u) const {
  const auto& model = *ctx.model;
  const double dt = ctx.dt, a_max = max_deceleration;
  for (int a = 0; a < model.na(); ++a) {
    const double q = ctx.data->q()[model.actuatedQposIndices()[a]];
    const double v = ctx.data->v()[model.actuatedDofs()[a]];
    C(a, model.actuatedDofs()[a]) = 1.0;
    // Viability under semi-implicit Euler (v⁺ = v + a dt, q⁺ = q + v⁺ dt, as MuJoCo): after one
    // step the joint must still be able to stop before its limit with deceleration a_max,
    // v⁺ ≤ sqrt(2 a_max (q_max − q⁺)), i.e. v⁺ ≤ −a_max dt + sqrt((a_max dt)² + 2 a_max (q_max −
    // q)). Never ask for more than a_max of deceleration (the bounds stay consistent when a limit
    // is already violated).
    double hi = std::numeric_limits<double>::infinity(), lo = -hi;
    const double ad = a_max * dt;
    if (std::isfinite(model.positionUpper()[a])) {
      const double room = std::max(0.0, model.positionUpper()[a] - q);
      hi = (-ad + std::sqrt(ad * ad + 2.0 * a_max * room) - v) / dt;
    }
    if (std::isfinite(model.positionLower()[a])) {
      const double room = std::max(0.0, q - model.positionLower()[a]);
      lo = (ad - std::sqrt(ad * ad + 2.0 * a_max * room) - v) / dt;
    }
    const double v_max = model.velocityLimits()[a];
    if (std::isfinite(v_max)) {
      hi = std::min(hi, (v_max - v) / dt);
      lo = std::max(lo, (-v_max - v) / dt);
    }
    hi = std::max(hi, -a_max);
    lo = std::min(lo, a_max);
    if (lo > hi) lo = hi = 0.5 * (lo + hi);
    l[a] = lo;
    u[a] = hi;
  }
}

void MomentumTask::equalities(const Context& ctx, RowBlock A, VecBlock b) const {
  const Eigen::Vector3d r = ctx.data->com();
  for (int c = 0; c < numContacts(ctx); ++c) {
    const auto& st = (*ctx.contacts)[c];
    const Eigen::Matrix3d& R = ctx.data->rotation(st.frame);
    const Eigen::Vector3d p = ctx.data->position(st.frame);
    const int col = ctx.nv + 6 * c;
    A.block<3, 3>(0, col) = R;
    A.block<3, 3>(3, col) = skew(p - r) * R;
    A.block<3, 3>(3, col + 3) = R;
  }
  b = ctx.refs->momentum_rate;
  b.head<3>() -= ctx.model->totalMass() * ctx.model->gravity();
  if (posture_return > 0.0) {
    const auto& model = *ctx.model;
    const auto& A_G = ctx.data->centroidalMomentumMatrix();
    for (int a = 0; a < model.na(); ++a) {
      if (onConstrainedChain(ctx, a)) continue;
      const int i = model.actuatedDofs()[a];
      const double e = ctx.refs->q_posture[a] - ctx.data->q()[model.actuatedQposIndices()[a]];
      const double rate = posture_return * e - posture_return_damping * ctx.data->v()[i];
      b.tail<3>() += rate * A_G.col(i).tail<3>();
    }
  }
  if (swing_damping > 0.0) {
    const auto& model = *ctx.model;
    const auto& A_G = ctx.data->centroidalMomentumMatrix();
    for (int a = 0; a < model.na(); ++a) {
      if (!onSwingChain(ctx, a)) continue;
      const int i = model.actuatedDofs()[a];
      A.block<3, 1>(3, i) = -A_G.col(i).tail<3>();
      b.tail<3>() += swing_damping * ctx.data->v()[i] * A_G.col(i).tail<3>();
    }
  }
  for (int i = 0; i < 6; ++i) {
    A.row(i) *= axis_weights[i];
    b[i] *= axis_weights[i];
  }
}

int SwingFootTask::equalityRows(const Context& ctx) const { return 6 * numContacts(ctx); }

void SwingFootTask::equalities(const Context& ctx, RowBlock A, VecBlock b) const {
  for (int c = 0; c < numContacts(ctx); ++c) {
    const auto& ref = ctx.refs->contacts[c];
    if (ref.active || !ref.has_swing) continue;
    const int f = (*ctx.contacts)[c].frame;
    const Vector6 e = poseError(*ctx.data, f, ref.p_swing, ref.R_swing);
    A.block(6 * c, 0, 6, ctx.nv) = ctx.data->jacobian(f);
    b.segment<6>(6 * c) =
        ref.A_swing - kp * e + kd * (ref.V_swing - ctx.data->twist(f)) - ctx.data->drift(f);
  }
}

void BaseOrientationTask::equalities(const Context& ctx, RowBlock A, VecBlock b) const {
  const int f = ctx.model->baseFrame();
  A.leftCols(ctx.nv) = ctx.data->jacobian(f).bottomRows<3>();
  b = kp * logSO3(ctx.refs->R_base * ctx.data->rotation(f).transpose()) +
      kd * (ctx.refs->w_base - ctx.data->twist(f).tail<3>()) - ctx.data->drift(f).tail<3>();
}

int PostureTask::equalityRows(const Context& ctx) const { return ctx.model->na(); }

void PostureTask::equalities(const Context& ctx, RowBlock A, VecBlock b) const {
  const auto& model = *ctx.model;
  const auto& dofs = model.actuatedDofs();
  for (int a = 0; a < model.na(); ++a) {
    A(a, dofs[a]) = 1.0;
    b[a] = kp * (ctx.refs->q_posture[a] - ctx.data->q()[model.actuatedQposIndices()[a]]) -
           kd * ctx.data->v()[dofs[a]];
  }
  if (!skip_constrained_chains) return;
  for (int a = 0; a < model.na(); ++a) {
    if (!onConstrainedChain(ctx, a)) continue;
    A.row(a).setZero();  // a zero row, which the solver drops
    b[a] = 0.0;
  }
}

namespace {

// Whether actuated joint a is on the short chain (≤ 6 actuated joints) of a sole that is active
// (unless swing_only) or inactive with a swing reference.
bool onChain(const Context& ctx, int a, bool swing_only) {
  const auto& dofs = ctx.model->actuatedDofs();
  for (int c = 0; c < numContacts(ctx); ++c) {
    const auto& ref = ctx.refs->contacts[c];
    const bool swinging = !ref.active && ref.has_swing;
    if (swing_only ? !swinging : !(ref.active || swinging)) continue;
    // The chain of a sole: the actuated joints whose columns of its Jacobian are non-zero.
    const auto& J = ctx.data->jacobian((*ctx.contacts)[c].frame);
    if (J.col(dofs[a]).isZero(0.0)) continue;
    int chain = 0;
    for (int dof : dofs) chain += J.col(dof).isZero(0.0) ? 0 : 1;
    if (chain <= 6) return true;  // longer chains are redundant: the posture resolves them
  }
  return false;
}

}  // namespace

bool onConstrainedChain(const Context& ctx, int a) { return onChain(ctx, a, false); }

bool onSwingChain(const Context& ctx, int a) { return onChain(ctx, a, true); }

void ForceRegularisationTask::equalities(const Context& ctx, RowBlock A, VecBlock b) const {
  int active = 0;
  for (const auto& ref : ctx.refs->contacts) active += ref.active ? 1 : 0;
  const double share = active > 0 ? -ctx.model->totalMass() * ctx.model->gravity().z() / active : 0;
  A.rightCols(ctx.nlambda).setIdentity();
  for (int c = 0; c < numContacts(ctx); ++c) {
    const auto& ref = ctx.refs->contacts[c];
    Vector6 w = Vector6::Zero();
    if (ref.has_preferred) {
      w = ref.preferred;
    } else if (ref.active) {
      // The weight's share along the sole normal, in the sole frame.
      w.head<3>() =
          ctx.data->rotation((*ctx.contacts)[c].frame).transpose() * Eigen::Vector3d(0, 0, share);
    }
    b.segment<6>(6 * c) = w;
    if (!load_weighting || !ref.active || !(share > 0.0)) continue;
    // The planned load (the even split when nothing is preferred), at least a fraction of it.
    const double load = std::max(ref.has_preferred ? w[2] : share, min_load_fraction * share);
    const double scale = std::sqrt(share / load);
    for (int i : {0, 1, 3, 4, 5}) {
      A(6 * c + i, ctx.nv + 6 * c + i) = scale;
      b[6 * c + i] *= scale;
    }
  }
}

}  // namespace mocca::wbc
