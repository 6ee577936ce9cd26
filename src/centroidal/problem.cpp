#include "mocca/centroidal/problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "mocca/common/error.hpp"
#include "mocca/contact/wrench_cone.hpp"
#include "segment.hpp"

namespace mocca::centroidal {

namespace {
constexpr double kTimeEps = 1e-7;  // [s]

std::string timeText(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", t);
  return buf;
}

PlannerParameters checked(const contact::ContactPlan& plan, const PlannerParameters& p) {
  const std::string file = plan.file.string();
  auto positive = [&](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InputError(file, field, "must be a positive number, got " + std::to_string(v));
    }
  };
  positive(p.mass, "mass_kg");
  positive(p.max_contact_distance, "max_contact_distance_m");
  positive(p.nominal_com_height, "nominal_com_height_m");
  positive(p.knot_dt, "planner.knot_dt_s");
  if (!(p.max_vertical_acceleration >= 0.0)) {
    throw InputError(file, "max_vertical_acceleration",
                     "must be >= 0, got " + std::to_string(p.max_vertical_acceleration));
  }
  if (!p.legs.empty() && !(p.min_leg_fraction >= 0.0 && p.min_leg_fraction < p.max_leg_fraction)) {
    throw InputError(file, "leg fractions",
                     "need 0 <= min < max, got " + std::to_string(p.min_leg_fraction) + ", " +
                         std::to_string(p.max_leg_fraction));
  }
  for (const LegLimits& leg : p.legs)
    positive(leg.length, ("legs (" + leg.effector + ").length").c_str());
  if (p.friction_facets < 3 || p.friction_facets > 64) {
    throw InputError(file, "planner.friction_facets",
                     "must be in [3, 64], got " + std::to_string(p.friction_facets));
  }
  if (!(p.friction_fraction > 0.0 && p.friction_fraction <= 1.0)) {
    throw InputError(file, "planner.friction_fraction",
                     "must be in (0, 1], got " + std::to_string(p.friction_fraction));
  }
  return p;
}
}  // namespace

double supportYaw(const std::vector<ContactPhase>& phases, double t) {
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  for (const ContactPhase& ph : phases) {
    if (ph.surface.type != contact::ContactType::kSurface) continue;
    if (t < ph.t_start - kTimeEps || t > ph.t_end + kTimeEps) continue;
    const Eigen::Vector2d h = ph.surface.R_WC.col(0).head<2>();
    if (h.norm() > 1e-9) x += h.normalized();
  }
  return x.norm() > 1e-9 ? std::atan2(x.y(), x.x()) : 0.0;
}

CentroidalProblem::CentroidalProblem(const contact::ContactPlan& plan,
                                     const PlannerParameters& params)
    : params_(checked(plan, params)),
      file_(plan.file.string()),
      reference_(params.reference
                     ? params.reference->shifted(params.reference_offset)
                     : CentroidalReference(plan, params.mass, params.nominal_com_height,
                                           params.reference_smoothing)) {
  contact::validate(plan);
  buildGrid(plan);
  if (params_.initial.state) {
    x_init_ = *params_.initial.state;
  } else {
    x_init_.r = plan.initial_com ? *plan.initial_com : reference_.com(0.0);
  }
  seg_row0_ = params_.initial.soft ? 0 : 9;
  buildLayout();
  buildCost();
}

void CentroidalProblem::buildGrid(const contact::ContactPlan& plan) {
  const double T = plan.duration;
  std::vector<double> bp{0.0, T};
  for (std::size_t e = 0; e < plan.effectors.size(); ++e) {
    const auto& eff = plan.effectors[e];
    for (std::size_t c = 0; c < eff.contacts.size(); ++c) {
      const auto& ct = eff.contacts[c];
      bp.push_back(ct.t_start);
      bp.push_back(std::min(ct.t_end, T));
      ContactPhase ph;
      ph.effector = static_cast<int>(e);
      ph.contact = static_cast<int>(c);
      ph.name = eff.name + "[" + std::to_string(c) + "]";
      ph.effector_name = eff.name;
      ph.surface = ct.surface;
      ph.t_start = ct.t_start;
      ph.t_end = std::min(ct.t_end, T);
      phases_.push_back(ph);
      contact::ContactSurface planned = ct.surface;  // the cone within friction_fraction · μ
      planned.friction *= params_.friction_fraction;
      cones_.push_back(contact::contactWrenchCone(planned, params_.friction_facets));
    }
  }
  std::sort(bp.begin(), bp.end());
  std::vector<double> merged;
  for (double t : bp) {
    if (merged.empty() || t - merged.back() > 1e-9) merged.push_back(t);
  }
  merged.back() = T;
  knots_ = {0.0};
  for (std::size_t i = 0; i + 1 < merged.size(); ++i) {
    const double a = merged[i], b = merged[i + 1];
    const int nseg = std::max(2, static_cast<int>(std::ceil((b - a) / params_.knot_dt - 1e-9)));
    for (int s = 1; s <= nseg; ++s) knots_.push_back(s == nseg ? b : a + (b - a) * s / nseg);
  }
}

void CentroidalProblem::buildLayout() {
  const int N = numKnots() - 1;
  x_col_.resize(N + 1);
  knot_blocks_.assign(N + 1, {});
  phase_blocks_.assign(phases_.size(), std::vector<int>(N + 1, -1));
  int col = 0;
  for (int k = 0; k <= N; ++k) {
    x_col_[k] = col;
    col += 9;
    for (std::size_t j = 0; j < phases_.size(); ++j) {
      const ContactPhase& ph = phases_[j];
      if (!carriesLoadAt(ph, knots_, k)) continue;
      const int b = static_cast<int>(ublocks_.size());
      ublocks_.push_back({static_cast<int>(j), k, col, ph.dim()});
      knot_blocks_[k].push_back(b);
      phase_blocks_[j][k] = b;
      col += ph.dim();
    }
  }
  n_ = col;
  buildBounds();
  // Equality rows and Jacobian blocks.
  int offset = 0;
  auto addEq = [&](int row, int c, int rows, int cols) {
    eq_blocks_.push_back({row, c, rows, cols, offset});
    offset += rows * cols;
  };
  if (!params_.initial.soft) addEq(0, x_col_[0], 9, 9);
  seg_block0_.resize(N);
  for (int k = 0; k < N; ++k) {
    const int row = seg_row0_ + 9 * k;
    seg_block0_[k] = static_cast<int>(eq_blocks_.size());
    addEq(row, x_col_[k], 9, 9);
    addEq(row, x_col_[k + 1], 9, 9);
    for (int b : knot_blocks_[k]) addEq(row, ublocks_[b].col, 9, ublocks_[b].dim);
    for (int b : knot_blocks_[k + 1]) addEq(row, ublocks_[b].col, 9, ublocks_[b].dim);
  }
  final_row0_ = seg_row0_ + 9 * N;
  me_ = final_row0_;
  if (params_.final_at_rest) {
    addEq(final_row0_, x_col_[N] + 3, 6, 6);
    me_ += 6;
  }
  eq_nnz_ = offset;
  // Inequality rows and blocks.
  offset = 0;
  int row = 0;
  cone_row_.resize(ublocks_.size());
  for (std::size_t b = 0; b < ublocks_.size(); ++b) {
    const int rows = static_cast<int>(cones_[ublocks_[b].phase].rows());
    cone_row_[b] = row;
    in_blocks_.push_back({row, ublocks_[b].col, rows, ublocks_[b].dim, offset});
    offset += rows * ublocks_[b].dim;
    row += rows;
  }
  reach_row0_ = row;
  for (std::size_t i = 0; i < reach_.size() + hip_low_.size(); ++i) {
    const int knot = i < reach_.size() ? reach_[i].knot : hip_low_[i - reach_.size()].knot;
    in_blocks_.push_back({row, x_col_[knot], 1, 3, offset});
    offset += 3;
    ++row;
  }
  low_row0_ = reach_row0_ + static_cast<int>(reach_.size());
  accel_row0_ = row;
  for (const Accel& a : accel_) {
    in_blocks_.push_back({row, a.col, 2, a.cols, offset});
    offset += 2 * a.cols;
    row += 2;
  }
  mi_ = row;
  in_nnz_ = offset;
  // Constraint-curvature pattern: per segment, the bilinear terms couple (r_k, v_k) and the forces
  // at both ends; per reach row, the diagonal of r_k.
  seg_hess_vars_.resize(N);
  seg_hess_offset_.resize(N);
  for (int k = 0; k < N; ++k) {
    std::vector<int>& vars = seg_hess_vars_[k];
    for (int i = 0; i < 6; ++i) vars.push_back(x_col_[k] + i);
    for (int kk : {k, k + 1}) {
      for (int b : knot_blocks_[kk]) {
        for (int i = 0; i < 3; ++i) vars.push_back(ublocks_[b].col + i);
      }
    }
    seg_hess_offset_[k] = static_cast<int>(hess_pattern_.size());
    for (std::size_t a = 0; a < vars.size(); ++a) {
      for (std::size_t c = 0; c <= a; ++c) {
        hess_pattern_.emplace_back(std::max(vars[a], vars[c]), std::min(vars[a], vars[c]));
      }
    }
  }
  reach_hess_offset_ = static_cast<int>(hess_pattern_.size());
  for (const Reach& r : reach_) {
    for (int i = 0; i < 3; ++i) hess_pattern_.emplace_back(x_col_[r.knot] + i, x_col_[r.knot] + i);
  }
}

void CentroidalProblem::buildBounds() {
  const int N = numKnots() - 1;
  std::vector<int> leg_of(phases_.size(), -1);
  for (std::size_t j = 0; j < phases_.size(); ++j) {
    if (phases_[j].surface.type != contact::ContactType::kSurface) continue;
    for (std::size_t l = 0; l < params_.legs.size(); ++l) {
      if (params_.legs[l].effector == phases_[j].effector_name) leg_of[j] = static_cast<int>(l);
    }
  }
  for (std::size_t j = 0; j < phases_.size(); ++j) {
    const ContactPhase& ph = phases_[j];
    for (int k = 0; k <= N; ++k) {
      if (knots_[k] < ph.t_start - kTimeEps || knots_[k] > ph.t_end + kTimeEps) continue;
      const int jj = static_cast<int>(j);
      if (leg_of[j] < 0) {
        reach_.push_back({jj, k, ph.surface.p_WC, params_.max_contact_distance, false});
        continue;
      }
      const LegLimits& leg = params_.legs[leg_of[j]];
      const Eigen::Vector3d o =
          Eigen::AngleAxisd(supportYaw(phases_, knots_[k]), Eigen::Vector3d::UnitZ()) *
          leg.hip_offset;
      // |r + o - p| <= f_max L and r_z + o_z - p_z >= f_min L.
      reach_.push_back({jj, k, ph.surface.p_WC - o, params_.max_leg_fraction * leg.length, true});
      hip_low_.push_back(
          {jj, k, ph.surface.p_WC.z() - o.z() + params_.min_leg_fraction * leg.length});
    }
  }
  if (params_.max_vertical_acceleration > 0.0) {
    for (int k = 0; k <= N; ++k) {
      if (knot_blocks_[k].empty()) continue;
      const int c0 = ublocks_[knot_blocks_[k].front()].col;
      accel_.push_back({k, c0, knotColumn(k + 1) - c0});
    }
  }
}

void CentroidalProblem::buildCost() {
  const int N = numKnots() - 1;
  const PlannerWeights& w = params_.weights;
  std::vector<Eigen::Triplet<double>> trip;
  q_ = Eigen::VectorXd::Zero(n_);
  c0_ = 0.0;
  auto quad = [&](int i, double weight, double ref) {  // weight (z_i - ref)^2
    trip.emplace_back(i, i, 2.0 * weight);
    q_(i) -= 2.0 * weight * ref;
    c0_ += weight * ref * ref;
  };
  for (int k = 0; k <= N; ++k) {
    const double hl = k > 0 ? knots_[k] - knots_[k - 1] : 0.0;
    const double hr = k < N ? knots_[k + 1] - knots_[k] : 0.0;
    const double wk = 0.5 * (hl + hr);
    const Eigen::Vector3d r_ref = reference_.com(knots_[k]);
    const Eigen::Vector3d v_ref = reference_.comVelocity(knots_[k]);
    for (int i = 0; i < 3; ++i) {
      quad(x_col_[k] + i, wk * w.com, r_ref(i));
      quad(x_col_[k] + 3 + i, wk * w.linear_momentum, v_ref(i));
      quad(x_col_[k] + 6 + i, wk * w.angular_momentum, 0.0);
    }
    for (int b : knot_blocks_[k]) {
      for (int i = 0; i < ublocks_[b].dim; ++i) {
        quad(ublocks_[b].col + i, wk * (i < 3 ? w.force : w.torque), 0.0);
      }
    }
  }
  if (params_.initial.soft) {
    const InitialStateOptions& in = params_.initial;
    for (int i = 0; i < 3; ++i) {
      quad(x_col_[0] + i, in.com_weight, x_init_.r(i));
      quad(x_col_[0] + 3 + i, in.linear_momentum_weight, x_init_.l(i) / params_.mass);
      quad(x_col_[0] + 6 + i, in.angular_momentum_weight, x_init_.kappa(i) / params_.mass);
    }
  }
  for (const InitialStateOptions::Wrench& u : params_.initial.wrenches) {
    for (std::size_t j = 0; j < phases_.size(); ++j) {
      if (phases_[j].effector != u.effector || phases_[j].contact != u.contact) continue;
      const int b = phase_blocks_[j][0];
      if (b < 0) continue;  // no load at t = 0
      for (int i = 0; i < ublocks_[b].dim; ++i) {
        const InitialStateOptions& in = params_.initial;
        quad(ublocks_[b].col + i, i < 3 ? in.force_weight : in.torque_weight,
             u.wrench_C(i) / params_.mass);
      }
    }
  }
  // Rates: (u_{k+1} - u_k)^2 / h per phase and segment (an absent knot value is zero).
  for (std::size_t j = 0; j < phases_.size(); ++j) {
    const int dim = phases_[j].dim();
    for (int k = 0; k < N; ++k) {
      const int a = phase_blocks_[j][k], b = phase_blocks_[j][k + 1];
      if (a < 0 && b < 0) continue;
      const double h = knots_[k + 1] - knots_[k];
      for (int i = 0; i < dim; ++i) {
        const double wr = (i < 3 ? w.force_rate : w.torque_rate) / h;
        if (a >= 0) trip.emplace_back(ublocks_[a].col + i, ublocks_[a].col + i, 2.0 * wr);
        if (b >= 0) trip.emplace_back(ublocks_[b].col + i, ublocks_[b].col + i, 2.0 * wr);
        if (a >= 0 && b >= 0) {
          trip.emplace_back(ublocks_[a].col + i, ublocks_[b].col + i, -2.0 * wr);
          trip.emplace_back(ublocks_[b].col + i, ublocks_[a].col + i, -2.0 * wr);
        }
      }
    }
  }
  Q_.resize(n_, n_);
  Q_.setFromTriplets(trip.begin(), trip.end());
}

double CentroidalProblem::cost(const Eigen::VectorXd& z) const {
  return 0.5 * z.dot(Q_ * z) + q_.dot(z) + c0_;
}

void CentroidalProblem::costGradient(const Eigen::VectorXd& z, Eigen::VectorXd& grad) const {
  grad = Q_ * z + q_;
}

Eigen::Matrix<double, 9, 1> CentroidalProblem::knotTerms(const Eigen::VectorXd& z, int k) const {
  Eigen::Matrix<double, 9, 1> t = Eigen::Matrix<double, 9, 1>::Zero();
  for (int b : knot_blocks_[k]) {
    const UBlock& ub = ublocks_[b];
    const auto& s = phases_[ub.phase].surface;
    const Eigen::Vector3d f = s.R_WC * z.segment<3>(ub.col);
    t.segment<3>(0) += f;
    if (ub.dim == 6) t.segment<3>(3) += s.R_WC * z.segment<3>(ub.col + 3);
    t.segment<3>(6) += s.p_WC.cross(f);
  }
  return t;
}

void CentroidalProblem::equalities(const Eigen::VectorXd& z, Eigen::VectorXd& c) const {
  const int N = numKnots() - 1;
  c.resize(me_);
  if (!params_.initial.soft) {
    c.segment<3>(0) = z.segment<3>(x_col_[0]) - x_init_.r;
    c.segment<3>(3) = z.segment<3>(x_col_[0] + 3) - x_init_.l / params_.mass;
    c.segment<3>(6) = z.segment<3>(x_col_[0] + 6) - x_init_.kappa / params_.mass;
  }
  Eigen::Matrix<double, 9, 1> t0 = knotTerms(z, 0);
  for (int k = 0; k < N; ++k) {
    const Eigen::Matrix<double, 9, 1> t1 = knotTerms(z, k + 1);
    const double h = knots_[k + 1] - knots_[k];
    const detail::UnitState x0{z.segment<3>(x_col_[k]), z.segment<3>(x_col_[k] + 3),
                               z.segment<3>(x_col_[k] + 6)};
    const detail::UnitState x1 = detail::integrateSegment(
        x0, {t0.segment<3>(0), t0.segment<3>(3), t0.segment<3>(6)},
        {t1.segment<3>(0), t1.segment<3>(3), t1.segment<3>(6)}, params_.gravity, h, h);
    const int row = seg_row0_ + 9 * k;
    c.segment<3>(row) = z.segment<3>(x_col_[k + 1]) - x1.r;
    c.segment<3>(row + 3) = z.segment<3>(x_col_[k + 1] + 3) - x1.v;
    c.segment<3>(row + 6) = z.segment<3>(x_col_[k + 1] + 6) - x1.k;
    t0 = t1;
  }
  if (params_.final_at_rest) c.segment<6>(final_row0_) = z.segment<6>(x_col_[N] + 3);
}

void CentroidalProblem::equalityJacobian(const Eigen::VectorXd& z,
                                         std::vector<double>& values) const {
  const int N = numKnots() - 1;
  values.assign(eq_nnz_, 0.0);
  auto block = [&](int i) {
    const SparseBlock& b = eq_blocks_[i];
    return Eigen::Map<Eigen::MatrixXd>(values.data() + b.offset, b.rows, b.cols);
  };
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  if (!params_.initial.soft) block(0).setIdentity();
  Eigen::Matrix<double, 9, 1> t0 = knotTerms(z, 0);
  for (int k = 0; k < N; ++k) {
    const Eigen::Matrix<double, 9, 1> t1 = knotTerms(z, k + 1);
    const double h = knots_[k + 1] - knots_[k];
    const detail::SegmentPoly p =
        detail::segmentPoly(z.segment<3>(x_col_[k]), z.segment<3>(x_col_[k] + 3), t0.segment<3>(0),
                            t1.segment<3>(0), params_.gravity, h);
    const Eigen::Matrix<double, 3, 12> dI = detail::crossIntegralJacobian(p, h);
    int bi = seg_block0_[k];
    auto X = block(bi++);
    X.block<3, 3>(0, 0) = -I3;
    X.block<3, 3>(0, 3) = -h * I3;
    X.block<3, 3>(3, 3) = -I3;
    X.block<3, 3>(6, 0) = dI.block<3, 3>(0, 0);
    X.block<3, 3>(6, 3) = dI.block<3, 3>(0, 3);
    X.block<3, 3>(6, 6) = -I3;
    block(bi++).setIdentity();
    for (int end = 0; end < 2; ++end) {
      const double cr = end == 0 ? h * h / 3.0 : h * h / 6.0;
      const Eigen::Matrix3d dIdF = dI.block<3, 3>(0, end == 0 ? 6 : 9);
      for (int b : knot_blocks_[k + end]) {
        const UBlock& ub = ublocks_[b];
        const auto& s = phases_[ub.phase].surface;
        auto U = block(bi++);
        U.block<3, 3>(0, 0) = -cr * s.R_WC;
        U.block<3, 3>(3, 0) = -0.5 * h * s.R_WC;
        U.block<3, 3>(6, 0) = -0.5 * h * detail::skew(s.p_WC) * s.R_WC + dIdF * s.R_WC;
        if (ub.dim == 6) U.block<3, 3>(6, 3) = -0.5 * h * s.R_WC;
      }
    }
    t0 = t1;
  }
  if (params_.final_at_rest) block(static_cast<int>(eq_blocks_.size()) - 1).setIdentity();
}

void CentroidalProblem::inequalities(const Eigen::VectorXd& z, Eigen::VectorXd& g) const {
  g.resize(mi_);
  for (std::size_t b = 0; b < ublocks_.size(); ++b) {
    const UBlock& ub = ublocks_[b];
    const Eigen::MatrixXd& A = cones_[ub.phase];
    g.segment(cone_row_[b], A.rows()) = A * z.segment(ub.col, ub.dim);
  }
  for (std::size_t i = 0; i < reach_.size(); ++i) {
    const Reach& r = reach_[i];
    const Eigen::Vector3d e = z.segment<3>(x_col_[r.knot]) - r.center;
    g(reach_row0_ + static_cast<int>(i)) = e.squaredNorm() - r.radius * r.radius;
  }
  for (std::size_t i = 0; i < hip_low_.size(); ++i) {
    g(low_row0_ + static_cast<int>(i)) = hip_low_[i].bound - z(x_col_[hip_low_[i].knot] + 2);
  }
  const double a = params_.max_vertical_acceleration;
  for (std::size_t i = 0; i < accel_.size(); ++i) {
    const double az = knotTerms(z, accel_[i].knot)(2) + params_.gravity.z();
    g(accel_row0_ + 2 * static_cast<int>(i)) = az - a;
    g(accel_row0_ + 2 * static_cast<int>(i) + 1) = -az - a;
  }
}

void CentroidalProblem::inequalityJacobian(const Eigen::VectorXd& z,
                                           std::vector<double>& values) const {
  values.assign(in_nnz_, 0.0);
  for (std::size_t b = 0; b < ublocks_.size(); ++b) {
    const SparseBlock& sb = in_blocks_[b];
    Eigen::Map<Eigen::MatrixXd>(values.data() + sb.offset, sb.rows, sb.cols) =
        cones_[ublocks_[b].phase];
  }
  for (std::size_t i = 0; i < reach_.size(); ++i) {
    const SparseBlock& sb = in_blocks_[ublocks_.size() + i];
    const Eigen::Vector3d e = z.segment<3>(x_col_[reach_[i].knot]) - reach_[i].center;
    for (int c = 0; c < 3; ++c) values[sb.offset + c] = 2.0 * e(c);
  }
  for (std::size_t i = 0; i < hip_low_.size(); ++i) {
    values[in_blocks_[ublocks_.size() + reach_.size() + i].offset + 2] = -1.0;
  }
  const std::size_t a0 = ublocks_.size() + reach_.size() + hip_low_.size();
  for (std::size_t i = 0; i < accel_.size(); ++i) {
    const SparseBlock& sb = in_blocks_[a0 + i];
    Eigen::Map<Eigen::MatrixXd> B(values.data() + sb.offset, 2, sb.cols);
    for (int b : knot_blocks_[accel_[i].knot]) {
      const UBlock& ub = ublocks_[b];
      const Eigen::RowVector3d rz = phases_[ub.phase].surface.R_WC.row(2);
      B.block<1, 3>(0, ub.col - sb.col) = rz;
      B.block<1, 3>(1, ub.col - sb.col) = -rz;
    }
  }
}

void CentroidalProblem::constraintHessian(const Eigen::VectorXd& y, const Eigen::VectorXd& lambda,
                                          bool include_equalities,
                                          std::vector<double>& values) const {
  values.assign(hess_pattern_.size(), 0.0);
  const int N = numKnots() - 1;
  if (include_equalities) {
    for (int k = 0; k < N; ++k) {
      const double h = knots_[k + 1] - knots_[k];
      const Eigen::Matrix<double, 12, 12> H12 =
          detail::crossIntegralHessian(y.segment<3>(seg_row0_ + 9 * k + 6), h);
      const int nloc = static_cast<int>(seg_hess_vars_[k].size());
      Eigen::MatrixXd T = Eigen::MatrixXd::Zero(12, nloc);
      T.block<6, 6>(0, 0).setIdentity();
      int c = 6;
      for (int end = 0; end < 2; ++end) {
        for (int b : knot_blocks_[k + end]) {
          T.block<3, 3>(end == 0 ? 6 : 9, c) = phases_[ublocks_[b].phase].surface.R_WC;
          c += 3;
        }
      }
      const Eigen::MatrixXd H = T.transpose() * H12 * T;
      int idx = seg_hess_offset_[k];
      for (int a = 0; a < nloc; ++a) {
        for (int b = 0; b <= a; ++b) values[idx++] = H(a, b);
      }
    }
  }
  int idx = reach_hess_offset_;
  for (std::size_t i = 0; i < reach_.size(); ++i) {
    const double l = lambda(reach_row0_ + static_cast<int>(i));
    for (int c = 0; c < 3; ++c) values[idx++] = 2.0 * l;
  }
}

Eigen::VectorXd CentroidalProblem::initialGuess() const {
  const int N = numKnots() - 1;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n_);
  const double g = params_.gravity.norm();
  for (int k = 0; k <= N; ++k) {
    if (k == 0) {
      z.segment<3>(x_col_[0]) = x_init_.r;
      z.segment<3>(x_col_[0] + 3) = x_init_.l / params_.mass;
      z.segment<3>(x_col_[0] + 6) = x_init_.kappa / params_.mass;
    } else {
      z.segment<3>(x_col_[k]) = reference_.com(knots_[k]);
      z.segment<3>(x_col_[k] + 3) = reference_.comVelocity(knots_[k]);
    }
    const int nb = static_cast<int>(knot_blocks_[k].size());
    for (int b : knot_blocks_[k]) z(ublocks_[b].col + 2) = g / nb;
  }
  return z;
}

Eigen::VectorXd CentroidalProblem::initialGuess(const MomentumTrajectory& previous,
                                                double time_offset) const {
  Eigen::VectorXd z = initialGuess();
  const int N = numKnots() - 1;
  for (int k = 1; k <= N; ++k) {
    const MomentumState x = previous.state(knots_[k] + time_offset);
    z.segment<3>(x_col_[k]) = x.r;
    z.segment<3>(x_col_[k] + 3) = x.l / params_.mass;
    z.segment<3>(x_col_[k] + 6) = x.kappa / params_.mass;
  }
  // A contact takes the wrench of the previous plan's contact of the same effector that is active
  // at the shifted time (so a plan cut at t_k, whose contact indices differ, still matches).
  for (const UBlock& ub : ublocks_) {
    const double tp = knots_[ub.knot] + time_offset;
    for (std::size_t jp = 0; jp < previous.phases().size(); ++jp) {
      const ContactPhase& pp = previous.phases()[jp];
      if (pp.effector_name != phases_[ub.phase].effector_name || pp.dim() != ub.dim) continue;
      if (tp < pp.t_start || tp > pp.t_end) continue;
      const Eigen::Matrix<double, 6, 1> w = previous.wrench(static_cast<int>(jp), tp);
      if (w(2) > 0.0) z.segment(ub.col, ub.dim) = w.head(ub.dim) / params_.mass;
    }
  }
  return z;
}

MomentumTrajectory CentroidalProblem::trajectory(const Eigen::VectorXd& z) const {
  std::vector<Eigen::MatrixXd> W(phases_.size(), Eigen::MatrixXd::Zero(6, numKnots()));
  for (const UBlock& ub : ublocks_) {
    W[ub.phase].col(ub.knot).head(ub.dim) = params_.mass * z.segment(ub.col, ub.dim);
  }
  MomentumState x0 = x_init_;
  if (params_.initial.soft) {  // x_0 is a variable
    x0.r = z.segment<3>(x_col_[0]);
    x0.l = params_.mass * z.segment<3>(x_col_[0] + 3);
    x0.kappa = params_.mass * z.segment<3>(x_col_[0] + 6);
  }
  return MomentumTrajectory(params_.mass, params_.gravity, knots_, phases_, std::move(W), x0);
}

std::string CentroidalProblem::describeEquality(int row) const {
  static const char* kNames[9] = {"r_x", "r_y",     "r_z",     "l_x",    "l_y",
                                  "l_z", "kappa_x", "kappa_y", "kappa_z"};
  if (row < seg_row0_) return std::string("initial state ") + kNames[row];
  if (row < final_row0_) {
    const int k = (row - seg_row0_) / 9;
    return std::string("dynamics (Eq. 1) ") + kNames[(row - seg_row0_) % 9] + " on [" +
           timeText(knots_[k]) + ", " + timeText(knots_[k + 1]) + "]";
  }
  return std::string("final state at rest ") + kNames[3 + (row - final_row0_)];
}

std::string CentroidalProblem::describeInequality(int row) const {
  if (row >= accel_row0_) {
    const Accel& a = accel_[(row - accel_row0_) / 2];
    return std::string("vertical CoM acceleration ") +
           ((row - accel_row0_) % 2 ? "below -" : "above +") +
           std::to_string(params_.max_vertical_acceleration) +
           " m/s^2 at t = " + timeText(knots_[a.knot]);
  }
  if (row >= low_row0_) {
    const HipLow& h = hip_low_[row - low_row0_];
    return "hip height above " + phases_[h.phase].name +
           " (>= " + std::to_string(params_.min_leg_fraction) +
           " of the leg) at t = " + timeText(knots_[h.knot]);
  }
  if (row >= reach_row0_) {
    const Reach& r = reach_[row - reach_row0_];
    return (r.hip ? "hip distance (<= " : "reach (CoM within ") + std::to_string(r.radius) +
           " m) of " + phases_[r.phase].name + " at t = " + timeText(knots_[r.knot]);
  }
  const auto it = std::upper_bound(cone_row_.begin(), cone_row_.end(), row);
  const int b = static_cast<int>(it - cone_row_.begin()) - 1;
  const UBlock& ub = ublocks_[b];
  const int i = row - cone_row_[b];
  const int facets = params_.friction_facets;
  std::string kind = i < facets ? "friction" : (i < facets + 4 ? "CoP" : "normal torque");
  return kind + " row " + std::to_string(i) + " of " + phases_[ub.phase].name +
         " at t = " + timeText(knots_[ub.knot]);
}

std::vector<ConstraintResidual> CentroidalProblem::worstConstraints(const Eigen::VectorXd& z,
                                                                    int count) const {
  Eigen::VectorXd c, g;
  equalities(z, c);
  inequalities(z, g);
  struct Item {
    double scaled;
    bool eq;
    int row;
  };
  std::vector<Item> items;
  for (int i = 0; i < me_; ++i) {
    if (std::abs(c(i)) > 0.0) items.push_back({std::abs(c(i)), true, i});
  }
  for (int i = 0; i < mi_; ++i) {
    if (g(i) > 0.0) items.push_back({g(i), false, i});
  }
  const int keep = std::min<int>(count, static_cast<int>(items.size()));
  std::partial_sort(items.begin(), items.begin() + keep, items.end(),
                    [](const Item& a, const Item& b) { return a.scaled > b.scaled; });
  std::vector<ConstraintResidual> out;
  const double m = params_.mass;
  for (int i = 0; i < keep; ++i) {
    const Item& it = items[i];
    ConstraintResidual r;
    if (it.eq) {
      r.description = describeEquality(it.row);
      const int comp = it.row < seg_row0_     ? it.row
                       : it.row < final_row0_ ? (it.row - seg_row0_) % 9
                                              : 3 + (it.row - final_row0_);
      r.value = comp < 3 ? it.scaled : m * it.scaled;
      r.unit = comp < 3 ? "m" : (comp < 6 ? "N·s" : "N·m·s");
    } else if (it.row >= accel_row0_) {
      r.description = describeInequality(it.row);
      r.value = it.scaled;
      r.unit = "m/s^2";
    } else if (it.row >= low_row0_) {
      r.description = describeInequality(it.row);
      r.value = it.scaled;
      r.unit = "m";
    } else if (it.row >= reach_row0_) {
      r.description = describeInequality(it.row);
      const double d = reach_[it.row - reach_row0_].radius;
      r.value = std::sqrt(it.scaled + d * d) - d;
      r.unit = "m";
    } else {
      r.description = describeInequality(it.row);
      const auto ib = std::upper_bound(cone_row_.begin(), cone_row_.end(), it.row);
      const int b = static_cast<int>(ib - cone_row_.begin()) - 1;
      const bool friction = it.row - cone_row_[b] < params_.friction_facets;
      r.value = m * it.scaled;
      r.unit = friction ? "N" : "N·m";
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace mocca::centroidal
