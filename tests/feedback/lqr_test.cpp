// The LQRs: the finite-horizon gains converge to the stationary ones far from the horizon's
// end; the RK4 integration is converged at 10 ms steps and restarts at every switch; the
// closed-loop poles of every stance set of the shipped plans have Re ≤ −2 s⁻¹ with the default
// cost and with the shipped one (controllers/default-lqr.yaml); the CoM → angular-momentum
// coupling has the sign derived from the linearisation; Eq. 1 under the LQR wrenches returns
// from a perturbation along the stepping-stones plan; the law is consistent with Eq. 1 and
// allocates nothing; the stationary table follows an unloading foot.

#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "support/alloc_counter.hpp"

#include <yaml-cpp/yaml.h>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mocca/feedback/lqr.hpp"

namespace {

using namespace mocca;
using namespace mocca::feedback;

double spectralAbscissa(const Matrix9& M) {
  return Eigen::EigenSolver<Matrix9>(M, false).eigenvalues().real().maxCoeff();
}

// The reference of `traj` at t, slot = effector; and the plan's contacts as "measured".
void referenceAt(const centroidal::MomentumTrajectory& traj, double t, MomentumReference* ref,
                 std::vector<ContactMeasurement>* contacts) {
  ref->state = traj.state(t);
  const auto d = traj.rate(t);
  ref->rate << d.l_dot, d.kappa_dot;
  const OperatingPoint op = operatingPoint(traj, t);
  for (auto& w : ref->wrench_C) w.setZero();
  for (auto& c : *contacts) c.active = false;
  for (const LinearContact& c : op.contacts) {
    ref->wrench_C[c.slot] = c.wrench_C;
    (*contacts)[c.slot].active = true;
    (*contacts)[c.slot].surface = c.surface;
  }
}

int numEffectors(const centroidal::MomentumTrajectory& traj) {
  int n = 0;
  for (const auto& ph : traj.phases()) n = std::max(n, ph.effector + 1);
  return n;
}

// A humanoid sole (0.11 m × 0.06 m half-extents) at p_WC, turned by R_WC.
contact::ContactSurface sole(const Eigen::Vector3d& p_WC,
                             const Eigen::Matrix3d& R_WC = Eigen::Matrix3d::Identity()) {
  contact::ContactSurface s;
  s.p_WC = p_WC;
  s.R_WC = R_WC;
  s.half_extents = {0.11, 0.06};
  return s;
}

// The scaled model and the stationary Riccati solution at a trajectory's operating point at t.
struct Stationary {
  ScaledModel model;
  CareResult care;
};
Stationary stationaryAt(const centroidal::MomentumTrajectory& traj, double t, const LqrCost& cost) {
  Stationary st{scaledModel(operatingPoint(traj, t), cost), {}};
  st.care = solveStationary(st.model, cost);
  return st;
}

// How many heap allocations f() makes.
template <class F>
long allocationsOf(F&& f) {
  mocca::test::AllocationCounter counter;
  f();
  return counter.count();
}

TEST(TimeVaryingLqr, FiniteHorizonGainsConvergeToTheStationaryOnes) {
  const auto traj = fixtures::staticTrajectory(6.0);
  const LqrCost cost;
  const TimeVaryingLqr tv(traj, cost, {.max_step = 0.01, .stationary_terminal = false});
  const Stationary st = stationaryAt(traj, 0.0, cost);
  ASSERT_TRUE(st.care.converged);
  const Matrix9 Pst = st.care.P;
  // At the horizon's end P = 0; 5 s before it (many closed-loop time constants) P = P_stationary.
  EXPECT_EQ(tv.riccati(traj.duration()).norm(), 0.0);
  EXPECT_GT((tv.riccati(traj.duration() - 0.05) - Pst).norm(), 0.1 * Pst.norm());
  EXPECT_LT((tv.riccati(0.5) - Pst).norm(), 1e-6 * Pst.norm());
  EXPECT_LT((tv.riccati(0.0) - Pst).norm(), 1e-6 * Pst.norm());
}

TEST(TimeVaryingLqr, RestartsAtEverySwitchAndIsConvergedAtTenMillisecondSteps) {
  const auto& traj = fixtures::plannedTrajectory("stepping-stones");
  const LqrCost cost;
  const TimeVaryingLqr tv(traj, cost);
  const std::vector<double> sw = tv.switchTimes();
  for (const auto& ph : traj.phases()) {
    for (double t : {ph.t_start, ph.t_end}) {
      if (t <= 0.0 || t >= traj.duration()) continue;
      bool found = false;
      for (double s : sw) found = found || std::abs(s - t) < 1e-9;
      EXPECT_TRUE(found) << ph.name << " switch at " << t;
    }
  }
  EXPECT_GE(tv.numNodes(), traj.duration() / 0.01 + tv.numSegments());
  ASSERT_TRUE(tv.terminal().converged);
  // Against a 1 ms integration: the 10 ms RK4 is converged.
  const TimeVaryingLqr fine(traj, cost, {.max_step = 0.001});
  double worst = 0.0;
  for (double t = 0.0; t <= traj.duration(); t += 0.05) {
    const Matrix9 P = fine.riccati(t);
    worst = std::max(worst, (tv.riccati(t) - P).norm() / P.norm());
  }
  EXPECT_LT(worst, 1e-4);
}

// Every stance set of the shipped plans: the stationary solution satisfies its equation, and the
// stationary and time-varying closed loops have Re ≤ −2 s⁻¹.
void expectStablePoles(const LqrCost& cost) {
  for (const char* name : fixtures::kShippedPlans) {
    SCOPED_TRACE(name);
    const auto& traj = fixtures::plannedTrajectory(name);
    const TimeVaryingLqr tv(traj, cost);
    const std::vector<double> sw = tv.switchTimes();
    int stances = 0;
    for (std::size_t k = 0; k < sw.size(); ++k) {
      const double t1 = k + 1 < sw.size() ? sw[k + 1] : traj.duration();
      const double t = 0.5 * (sw[k] + t1);
      const OperatingPoint op = operatingPoint(traj, t);
      if (op.contacts.empty()) continue;  // flight: uncontrollable, K = 0
      ++stances;
      const ScaledModel m = scaledModel(op, cost);
      const CareResult st = solveStationary(m, cost);
      ASSERT_TRUE(st.converged) << "t = " << t;
      EXPECT_LT(riccatiResidual(m.A, m.S, cost.Q(), st.P).norm(),
                1e-9 * (cost.Q().norm() + st.P.norm()))
          << "t = " << t;
      const Matrix9 Pst = st.P;
      EXPECT_LE(spectralAbscissa(m.A - m.S * Pst), -2.0) << "stationary, t = " << t;
      EXPECT_LE(spectralAbscissa(m.A - m.S * tv.riccati(t)), -2.0) << "time-varying, t = " << t;
    }
    EXPECT_GT(stances, 0);
  }
}

TEST(Lqr, ClosedLoopPolesOfEveryStanceSetOfTheShippedPlans) { expectStablePoles(LqrCost{}); }

// The cost that ships (controllers/default-lqr.yaml's momentum_feedback.lqr, read here with
// yaml-cpp: the feedback module does not load controller descriptions) meets the same bound.
TEST(Lqr, ShippedCostClosedLoopPolesOfEveryStanceSetOfTheShippedPlans) {
  const YAML::Node n = YAML::LoadFile(std::string(MOCCA_SOURCE_DIR) +
                                      "/controllers/default-lqr.yaml")["momentum_feedback"]["lqr"];
  ASSERT_TRUE(n.IsMap());
  auto v3 = [&](const char* key) {
    const auto v = n[key].as<std::vector<double>>();
    return Eigen::Vector3d(v.at(0), v.at(1), v.at(2));
  };
  auto v2 = [&](const char* key) {
    const auto v = n[key].as<std::vector<double>>();
    return Eigen::Vector2d(v.at(0), v.at(1));
  };
  LqrCost cost;
  cost.q_com = v3("q_com");
  cost.q_com_velocity = v3("q_com_velocity");
  cost.q_angular = v3("q_angular");
  cost.r_force = v2("r_force");
  cost.r_torque = v2("r_torque");
  if (n["min_load"]) cost.min_load = n["min_load"].as<double>();
  if (n["r_angular_rate"]) cost.r_angular_rate = v3("r_angular_rate");
  expectStablePoles(cost);
}

// The price of κ̇ (LqrCost::r_angular_rate) is exactly an LQR on the stacked sole wrenches with
// the input cost Σ ũ_iᵀ(R̃_i/load_i)ũ_i + T̃ᵀ E T̃, T̃ = the moment rows of Σ G*_i ũ_i (an
// independent CARE on the 9 × 12 input, general solver): same P̃, and the law's per-contact
// corrections equal −m R_u⁻¹ B̃ᵀ P̃ S_x δx. With E = 0 the mix is the identity.
TEST(Lqr, AngularRateCostIsTheLqrOnTheStackedWrenches) {
  const contact::ContactSurface left = sole({0.01, 0.1, 0.0});
  const contact::ContactSurface right = sole(
      {-0.03, -0.1, 0.02}, Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix());
  const double m = fixtures::kMass;
  const OperatingPoint op = staticEquilibrium(m, {0.02, 0.03, 0.8}, {{0, left}, {1, right}});
  LqrCost cost;
  cost.r_force = {0.0625, 0.042};
  cost.r_torque = {4.0, 4.0};
  cost.r_angular_rate = {4.0, 2.0, 1.0};
  const ScaledModel sm = scaledModel(op, cost);
  EXPECT_LT((sm.S - sm.S.transpose()).norm(), 1e-12 * sm.S.norm());
  const CareResult st = solveStationary(sm, cost);
  ASSERT_TRUE(st.converged);

  // The stacked problem: z = (r, l/m, κ/m), ũ = u/m (12), ż = Ã z + [0; G̃] ũ.
  Eigen::MatrixXd G(6, 12), Ru = Eigen::MatrixXd::Zero(12, 12);
  for (int i = 0; i < 2; ++i) {
    const LinearContact& c = op.contacts[i];
    G.middleCols<6>(6 * i) = wrenchMap(c.surface.p_WC, c.surface.R_WC, op.state.r);
    const double load = std::max(cost.min_load, c.wrench_C(2) / (m * 9.81));
    Ru.block<6, 6>(6 * i, 6 * i) = (cost.inputWeights(c.surface.type) / load).asDiagonal();
  }
  Ru += G.bottomRows<3>().transpose() * cost.r_angular_rate.asDiagonal() * G.bottomRows<3>();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(9, 12);
  B.bottomRows<6>() = G;
  const Eigen::MatrixXd Su = B * Ru.ldlt().solve(B.transpose());
  const CareResult ref = solveCare(sm.A, Su, cost.Q());
  ASSERT_TRUE(ref.converged);
  EXPECT_LT((st.P - ref.P).norm(), 1e-8 * ref.P.norm());

  // The law's corrections against K_u = R_u⁻¹ B̃ᵀ P̃ on S_x δx.
  MomentumReference r;
  r.state = op.state;
  std::vector<ContactMeasurement> contacts(2);
  for (int i = 0; i < 2; ++i) {
    r.wrench_C[i] = op.contacts[i].wrench_C;
    contacts[i] = {true, op.contacts[i].surface};
  }
  Vector9 dx;
  dx << 0.01, -0.02, 0.005, 1.5, -2.0, 0.7, 0.9, -1.1, 0.3;
  MomentumState x = r.state;
  x.r += dx.head<3>();
  x.l += dx.segment<3>(3);
  x.kappa += dx.tail<3>();
  Vector9 z = dx;
  z.tail<6>() /= m;
  const Eigen::VectorXd du = -m * Ru.ldlt().solve(B.transpose() * ref.P * z);
  FeedbackOutput out;
  evaluateLaw(m, op.gravity_W, x, r, contacts, lawGains(m, st.P, sm), &out);
  for (int i = 0; i < 2; ++i) {
    const Vector6 d = out.preferred[i] - r.wrench_C[i];
    EXPECT_LT((d - du.segment<6>(6 * i)).norm(), 1e-7 * du.norm()) << "contact " << i;
  }
  // The total-wrench gain is that of the stacked law.
  const Eigen::Matrix<double, 6, 9> Kw = totalWrenchGain(m, st.P, sm);
  Eigen::Matrix<double, 9, 9> Sx = Eigen::Matrix<double, 9, 9>::Identity();
  Sx.bottomRightCorner<6, 6>() /= m;
  const Eigen::MatrixXd Kw_ref = m * G * Ru.ldlt().solve(B.transpose() * ref.P * Sx);
  EXPECT_LT((Kw - Kw_ref).norm(), 1e-7 * Kw_ref.norm());
  // No price: the mix is the identity.
  LqrCost free = cost;
  free.r_angular_rate.setZero();
  EXPECT_EQ(scaledModel(op, free).mix, (Eigen::Matrix<double, 6, 6>::Identity()));
}

// The time-varying LQR prices κ̇ the same way: far from the horizon's end of a static plan its
// gains are the stationary ones of the same cost (the (I + E M̃)⁻¹ factor evaluated per tick).
TEST(TimeVaryingLqr, AngularRateCostGainsConvergeToTheStationaryOnes) {
  const auto traj = fixtures::staticTrajectory(6.0);
  LqrCost cost;
  cost.r_angular_rate = {4.0, 4.0, 4.0};
  const TimeVaryingLqr tv(traj, cost, {.max_step = 0.01, .stationary_terminal = false});
  const Stationary st = stationaryAt(traj, 0.0, cost);
  ASSERT_TRUE(st.care.converged);
  MomentumReference ref;
  std::vector<ContactMeasurement> contacts(2);
  referenceAt(traj, 0.5, &ref, &contacts);
  const LawGains g = tv.gains(0.5, ref);
  const LawGains gs = lawGains(traj.mass(), st.care.P, st.model);
  EXPECT_LT((g.Y - gs.Y).norm(), 1e-4 * gs.Y.norm());
  // The per-tick factor allocates nothing.
  MomentumState x = ref.state;
  x.r.x() += 0.01;
  FeedbackOutput out;
  EXPECT_EQ(allocationsOf([&] { tv.evaluate(0.5, x, ref, contacts, &out); }), 0);
  EXPECT_TRUE(out.momentum_rate.allFinite());
  // and the price matters: without it the gains differ by far more than that.
  LqrCost free = cost;
  free.r_angular_rate.setZero();
  const TimeVaryingLqr tv0(traj, free, {.max_step = 0.01, .stationary_terminal = false});
  EXPECT_GT((tv0.gains(0.5, ref).Y - gs.Y).norm(), 0.05 * gs.Y.norm());
}

TEST(Lqr, CoMToAngularMomentumCouplingHasTheDerivedSign) {
  // From the linearisation: ∂κ̇/∂r = [F*]×, F* = m|g| ẑ, so a forward CoM error δr_x > 0 gives
  // κ̇_y = +m|g| δr_x (Ã(κ_y, r_x) = +|g|), and δr_y > 0 gives κ̇_x = −m|g| δr_y. Pushing the CoM
  // back takes a backward force δF_x < 0 at the soles, h below the CoM, whose moment about it,
  // −h ẑ × δF_x x̂ = −h δF_x ŷ, has the same sign. Both add up: the law asks for κ̇_y > 0 in
  // response to δr_x > 0 (the hip strategy: pitch the body forward to push the CoM back), and
  // κ̇_x < 0 in response to δr_y > 0. The optimal total torque does not cancel this, because
  // cancelling it with ankle torques would cost the push-back force.
  const auto traj = fixtures::staticTrajectory(3.0);
  const LqrCost cost;
  const Stationary st = stationaryAt(traj, 0.0, cost);
  const ScaledModel& m = st.model;
  EXPECT_NEAR(m.A(7, 0), 9.81, 1e-6);
  EXPECT_NEAR(m.A(6, 1), -9.81, 1e-6);
  ASSERT_TRUE(st.care.converged);
  const Matrix9 P = st.care.P;
  const Eigen::Matrix<double, 6, 9> K = totalWrenchGain(traj.mass(), P, m);
  EXPECT_GT(K(0, 0), 0.0);  // δF_x = −K δr_x < 0: push back
  EXPECT_GT(K(1, 1), 0.0);
  const Matrix9 Acl = m.A - m.S * P;
  EXPECT_GT(Acl(7, 0), 0.0);
  EXPECT_LT(Acl(6, 1), 0.0);
  // The same through the law's interface.
  std::vector<ContactMeasurement> contacts(2);
  MomentumReference ref;
  referenceAt(traj, 1.0, &ref, &contacts);
  const StationaryLqr lqr(
      traj.mass(), ref.state.r,
      std::vector<contact::ContactSurface>{contacts[0].surface, contacts[1].surface}, cost);
  FeedbackOutput base, out;
  lqr.evaluate(1.0, ref.state, ref, contacts, &base);
  MomentumState x = ref.state;
  x.r.x() += 0.01;
  lqr.evaluate(1.0, x, ref, contacts, &out);
  EXPECT_LT(out.momentum_rate(0) - base.momentum_rate(0), 0.0);  // l̇_x: back
  EXPECT_GT(out.momentum_rate(4) - base.momentum_rate(4), 0.0);  // κ̇_y: forward pitch
  x = ref.state;
  x.r.y() += 0.01;
  lqr.evaluate(1.0, x, ref, contacts, &out);
  EXPECT_LT(out.momentum_rate(1) - base.momentum_rate(1), 0.0);
  EXPECT_LT(out.momentum_rate(3) - base.momentum_rate(3), 0.0);
}

// Eq. 1 under the law's preferred wrenches (zero-order hold per 1 ms tick, RK4 inside), from
// x*(t0) + δ; returns the error at t0 + 1.5 s. Also checks ḣ_des against Eq. 1 every tick.
centroidal::MomentumState simulate(const centroidal::MomentumTrajectory& traj,
                                   const MomentumFeedback& fb, double t0,
                                   const centroidal::MomentumState& delta) {
  const double m = traj.mass(), dt = 1e-3;
  std::vector<ContactMeasurement> contacts(numEffectors(traj));
  MomentumReference ref;
  FeedbackOutput out;
  centroidal::MomentumState x = traj.state(t0);
  x.r += delta.r;
  x.l += delta.l;
  x.kappa += delta.kappa;
  const int ticks = 1500;
  for (int k = 0; k < ticks; ++k) {
    const double t = t0 + k * dt;
    referenceAt(traj, t, &ref, &contacts);
    fb.evaluate(t, x, ref, contacts, &out);
    std::vector<centroidal::WorldWrench> ws;
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      if (!contacts[i].active) continue;
      EXPECT_TRUE(out.has_preferred[i]);
      const auto& s = contacts[i].surface;
      ws.push_back(
          {s.p_WC, s.R_WC * out.preferred[i].head<3>(), s.R_WC * out.preferred[i].tail<3>()});
    }
    auto f = [&](const centroidal::MomentumState& s) {
      return centroidal::momentumRate(m, s, ws, traj.gravity());
    };
    const auto d0 = f(x);
    Vector6 h_dot;
    h_dot << d0.l_dot, d0.kappa_dot;
    EXPECT_LT((h_dot - out.momentum_rate).norm(), 1e-9 * m * 9.81);
    auto add = [](centroidal::MomentumState s, const centroidal::MomentumRate& d, double h) {
      s.r += h * d.r_dot;
      s.l += h * d.l_dot;
      s.kappa += h * d.kappa_dot;
      return s;
    };
    const auto d1 = f(add(x, d0, dt / 2)), d2 = f(add(x, d1, dt / 2)), d3 = f(add(x, d2, dt));
    centroidal::MomentumRate d;
    d.r_dot = (d0.r_dot + 2 * d1.r_dot + 2 * d2.r_dot + d3.r_dot) / 6;
    d.l_dot = (d0.l_dot + 2 * d1.l_dot + 2 * d2.l_dot + d3.l_dot) / 6;
    d.kappa_dot = (d0.kappa_dot + 2 * d1.kappa_dot + 2 * d2.kappa_dot + d3.kappa_dot) / 6;
    x = add(x, d, dt);
  }
  const auto xr = traj.state(t0 + ticks * dt);
  centroidal::MomentumState e;
  e.r = x.r - xr.r;
  e.l = x.l - xr.l;
  e.kappa = x.kappa - xr.kappa;
  return e;
}

TEST(TimeVaryingLqr, SteppingStonesRecoversFromAPerturbationWithinOneAndAHalfSeconds) {
  const auto& traj = fixtures::plannedTrajectory("stepping-stones");
  const TimeVaryingLqr tv(traj, LqrCost{});
  struct Push {
    Eigen::Vector3d dr, dl;
  };
  const Push pushes[] = {{{0.02, 0, 0}, {10, 0, 0}},
                         {{0, 0.02, 0}, {0, 10, 0}},
                         {{-0.02, 0, 0}, {0, -10, 0}},
                         {{0, 0, 0.02}, {0, 0, -10}},
                         {{0.0141, -0.0141, 0}, {-7.07, 7.07, 0}}};
  for (double t0 : {0.0, 2.0, 4.2, 7.0, traj.duration() - 1.6}) {
    for (const Push& p : pushes) {
      SCOPED_TRACE(::testing::Message() << "t0 = " << t0 << ", dr = " << p.dr.transpose()
                                        << ", dl = " << p.dl.transpose());
      centroidal::MomentumState delta;
      delta.r = p.dr;
      delta.l = p.dl;
      const auto e = simulate(traj, tv, t0, delta);
      EXPECT_LE(e.r.norm(), 0.1 * p.dr.norm());
      EXPECT_LE(e.l.norm(), 0.1 * p.dl.norm());
      EXPECT_LE(e.kappa.norm(), 1.0);  // [N·m·s], the push put none in
    }
  }
}

TEST(Lqr, LawIsExactAtTheReferenceAndAllocatesNothing) {
  const auto& traj = fixtures::plannedTrajectory("stepping-stones");
  const TimeVaryingLqr tv(traj, LqrCost{});
  std::vector<ContactMeasurement> contacts(numEffectors(traj));
  MomentumReference ref;
  FeedbackOutput out;
  for (double t = 0.0; t < traj.duration(); t += 0.37) {
    referenceAt(traj, t, &ref, &contacts);
    tv.evaluate(t, ref.state, ref, contacts, &out);
    // δx = 0: the planned wrenches and the planned rate.
    EXPECT_LT((out.momentum_rate - ref.rate).norm(), 1e-6 * traj.mass() * 9.81) << t;
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      if (contacts[i].active) {
        EXPECT_LT((out.preferred[i] - ref.wrench_C[i]).norm(), 1e-9);
      }
    }
  }
  referenceAt(traj, 3.0, &ref, &contacts);
  MomentumState x = ref.state;
  x.r.x() += 0.01;
  EXPECT_EQ(allocationsOf([&] {
              for (int k = 0; k < 100; ++k) tv.evaluate(3.0 + 1e-3 * k, x, ref, contacts, &out);
            }),
            0);
  EXPECT_TRUE(out.momentum_rate.allFinite());
  // A bad measurement: no NaN out, the feed-forward wrenches.
  x.r.x() = std::numeric_limits<double>::quiet_NaN();
  x.l.y() = std::numeric_limits<double>::infinity();
  tv.evaluate(3.0, x, ref, contacts, &out);
  EXPECT_TRUE(out.momentum_rate.allFinite());
  EXPECT_LT((out.momentum_rate - ref.rate).norm(), 1e-6 * traj.mass() * 9.81);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    if (contacts[i].active) {
      EXPECT_EQ(out.preferred[i], ref.wrench_C[i]);
    }
  }
}

TEST(StationaryLqr, TableFollowsAnUnloadingFootAndAllocatesNothing) {
  const contact::ContactSurface left = sole({0.0, 0.1, 0.0}), right = sole({0.0, -0.1, 0.0});
  const std::vector<contact::ContactSurface> feet{left, right};
  const double m = fixtures::kMass, mg = m * 9.81;
  const StationaryLqr lqr(m, {0.0, 0.0, 0.8}, feet, LqrCost{});
  // 3 sets, and per foot of the double stance the 4 unloading samples.
  EXPECT_EQ(lqr.table().size(), 3u + 8u);
  for (const auto& e : lqr.table()) EXPECT_TRUE(e.care.converged);
  std::array<double, kMaxContacts> load{};
  load[0] = 0.03;
  load[1] = 0.97;
  const auto* e = lqr.select(0b11, load);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->unloading, 0);
  EXPECT_NEAR(std::exp(e->log_load[0]), 0.02, 1e-9);
  load[0] = load[1] = 0.5;
  EXPECT_EQ(lqr.select(0b11, load)->unloading, -1);
  EXPECT_EQ(lqr.select(0b01, load)->mask, 0b01u);
  load[0] = -1.0;  // no planned loads: the equilibrium's entry
  EXPECT_EQ(lqr.select(0b11, load)->unloading, -1);

  // The unloading foot takes a much smaller share of the feedback.
  MomentumReference ref;
  ref.state.r = {0.0, 0.0, 0.8};
  ref.wrench_C[0] << 0, 0, 0.03 * mg, 0, 0, 0;
  ref.wrench_C[1] << 0, 0, 0.97 * mg, 0, 0, 0;
  std::vector<ContactMeasurement> contacts(2);
  contacts[0] = {true, left};
  contacts[1] = {true, right};
  MomentumState x = ref.state;
  x.r.x() += 0.02;
  FeedbackOutput out;
  EXPECT_EQ(allocationsOf([&] { lqr.evaluate(0.0, x, ref, contacts, &out); }), 0);
  const double d0 = (out.preferred[0] - ref.wrench_C[0]).head<3>().norm();
  const double d1 = (out.preferred[1] - ref.wrench_C[1]).head<3>().norm();
  EXPECT_GT(d1, 0.0);
  EXPECT_LT(d0, 0.1 * d1);
  // A forward CoM error: the law pushes back.
  EXPECT_LT(out.momentum_rate(0), 0.0);
}

// The one-foot sets of a two-foot stance are designed with the CoM over that foot: the CoM
// between the feet would need a CoP 0.1 m outside the sole, and the gains would trade f_z for κ̇_x
// through that lever (a sideways push on one foot then dropped the humanoid's CoM by 18 mm). So
// the one-foot entry is the LQR of that foot alone with the CoM above it, the two-foot entry is
// unchanged, and a sideways momentum error on one foot asks for no vertical force.
TEST(StationaryLqr, OneFootOfTwoIsDesignedWithTheCoMOverThatFoot) {
  const contact::ContactSurface left = sole({0.0, 0.1, 0.0}), right = sole({0.0, -0.1, 0.0});
  const std::vector<contact::ContactSurface> feet{left, right};
  const double m = fixtures::kMass, mg = m * 9.81;
  const Eigen::Vector3d com(0.0, 0.0, 0.8);
  const StationaryLqr both(m, com, feet, LqrCost{});
  const std::vector<contact::ContactSurface> one{left};
  const StationaryLqr alone(m, {0.0, 0.1, 0.8}, one, LqrCost{});
  std::array<double, kMaxContacts> balanced{};
  balanced[0] = -1.0;
  const auto* e1 = both.select(0b01, balanced);
  const auto* e0 = alone.select(0b01, balanced);
  ASSERT_NE(e1, nullptr);
  ASSERT_NE(e0, nullptr);
  EXPECT_LE((e1->P - e0->P).norm(), 1e-9 * e0->P.norm());
  // The two-foot entry: the equilibrium at the given CoM, as before.
  std::vector<LinearContact> set{{0, left, Vector6::Zero()}, {1, right, Vector6::Zero()}};
  const OperatingPoint eq = staticEquilibrium(m, com, set);
  const CareResult direct = solveStationary(scaledModel(eq, LqrCost{}), LqrCost{});
  ASSERT_TRUE(direct.converged);
  EXPECT_EQ(both.select(0b11, balanced)->P, direct.P);

  MomentumReference ref;
  ref.state.r = {0.0, 0.1, 0.8};
  ref.wrench_C[0] << 0, 0, mg, 0, 0, 0;
  std::vector<ContactMeasurement> contacts(2);
  contacts[0] = {true, left};
  contacts[1] = {false, right};
  MomentumState x = ref.state;
  x.l.y() = 6.5;  // a sideways push
  x.kappa.x() = 0.3;
  FeedbackOutput out;
  both.evaluate(0.0, x, ref, contacts, &out);
  EXPECT_LT(out.momentum_rate(1), -10.0);  // it brakes the push
  EXPECT_NEAR(out.momentum_rate(2), 0.0, 1e-6 * mg);
  EXPECT_NEAR(out.preferred[0](2), mg, 1e-6 * mg);
}

TEST(TimeVaryingLqr, FlightHasNoGainAndPropagatesTheFreeDynamics) {
  const auto& traj = fixtures::plannedTrajectory("jump");
  const LqrCost cost;
  const TimeVaryingLqr tv(traj, cost);
  const std::vector<double> sw = tv.switchTimes();
  int flights = 0;
  for (std::size_t k = 0; k < sw.size(); ++k) {
    const double t0 = sw[k], t1 = k + 1 < sw.size() ? sw[k + 1] : traj.duration();
    if (!operatingPoint(traj, 0.5 * (t0 + t1)).contacts.empty()) continue;
    ++flights;
    // Free dynamics: Ã = [0 I 0; 0 0 0; 0 0 0] is nilpotent (Ã² = 0), so backwards from P₁ at t1,
    // P(t1 − τ) = (I + Ãᵀτ) P₁ (I + Ãτ) + Qτ + (ÃᵀQ + QÃ) τ²/2 + ÃᵀQÃ τ³/3 (RK4 is exact on it).
    Matrix9 A = Matrix9::Zero();
    A.block<3, 3>(0, 3).setIdentity();
    const Matrix9 Q = cost.Q(), P1 = tv.riccati(t1 - 1e-12);
    const double tau = t1 - t0;
    const Matrix9 E = Matrix9::Identity() + A * tau;
    const Matrix9 P0 = E.transpose() * P1 * E + Q * tau +
                       (A.transpose() * Q + Q * A) * tau * tau / 2 +
                       A.transpose() * Q * A * tau * tau * tau / 3;
    EXPECT_LT((tv.riccati(t0) - P0).norm(), 1e-9 * P0.norm());
    // K = 0: no preferred wrench without contacts, and ḣ_des = [m g; 0] whatever the error.
    const double t = 0.5 * (t0 + t1);
    MomentumReference ref;
    ref.state = traj.state(t);
    const LawGains g = tv.gains(t, ref);
    EXPECT_EQ(g.Y.norm(), 0.0);
    MomentumState x = ref.state;
    x.r.x() += 0.05;
    FeedbackOutput out;
    std::vector<ContactMeasurement> none(2);
    tv.evaluate(t, x, ref, none, &out);
    EXPECT_LT((out.momentum_rate.head<3>() - traj.mass() * traj.gravity()).norm(), 1e-12);
    EXPECT_EQ(out.momentum_rate.tail<3>().norm(), 0.0);
  }
  EXPECT_GT(flights, 0);
}

}  // namespace
