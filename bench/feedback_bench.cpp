// The LQR momentum feedback: time-varying gains over the shipped plans (backward Riccati, RK4 at
// ≤ 10 ms), the per-tick evaluation of the law (the 1 kHz path), and one stationary solve (CARE
// by the matrix sign function) per contact set.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mocca/centroidal/planner.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/feedback/lqr.hpp"

namespace {

using namespace mocca;

// The plan with the mocca humanoid's numbers (robots/humanoid.yaml) unless it overrides them,
// planned once.
const centroidal::MomentumTrajectory& trajectory(const std::string& name) {
  static std::map<std::string, centroidal::MomentumTrajectory> cache;
  if (auto it = cache.find(name); it != cache.end()) return it->second;
  const auto plan = contact::loadContactPlan(sourceDir() / "plans" / (name + ".yaml"));
  const auto params = centroidal::plannerParameters(plan, plan.mass.value_or(73.6),
                                                    plan.max_contact_distance.value_or(1.0),
                                                    plan.nominal_com_height.value_or(0.80));
  return cache.emplace(name, centroidal::planMomentum(plan, params).trajectory).first->second;
}

// Arg 1: with the price of κ̇ (r_angular_rate 2, as controllers/default-lqr.yaml), 0: without.
feedback::LqrCost benchCost(std::int64_t priced) {
  feedback::LqrCost cost;
  if (priced != 0) cost.r_angular_rate.setConstant(2.0);
  return cost;
}

void BM_TimeVaryingGains(benchmark::State& state, const std::string& name) {
  const auto& traj = trajectory(name);
  const feedback::LqrCost cost = benchCost(state.range(0));
  int nodes = 0;
  for (auto _ : state) {
    const feedback::TimeVaryingLqr lqr(traj, cost);
    nodes = lqr.numNodes();
    benchmark::DoNotOptimize(lqr.riccati(0.0)(0, 0));
  }
  state.counters["nodes"] = nodes;
  state.counters["duration_s"] = traj.duration();
}
BENCHMARK_CAPTURE(BM_TimeVaryingGains, stepping_stones, "stepping-stones")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TimeVaryingGains, walk, "walk")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One tick: P̃(t) interpolated, the gains at the reference's loads, the law (ḣ_des and the
// preferred wrenches). The references are prepared outside the timed loop, 1 ms apart.
void BM_EvaluateTimeVarying(benchmark::State& state) {
  const auto& traj = trajectory("stepping-stones");
  const feedback::TimeVaryingLqr lqr(traj, benchCost(state.range(0)));
  const int n = 2000;
  std::vector<feedback::MomentumReference> refs(n);
  std::vector<std::vector<feedback::ContactMeasurement>> contacts(
      n, std::vector<feedback::ContactMeasurement>(2));
  std::vector<double> ts(n);
  for (int k = 0; k < n; ++k) {
    ts[k] = 1.0 + 1e-3 * k;
    refs[k].state = traj.state(ts[k]);
    for (const auto& c : feedback::operatingPoint(traj, ts[k]).contacts) {
      refs[k].wrench_C[c.slot] = c.wrench_C;
      contacts[k][c.slot] = {true, c.surface};
    }
  }
  feedback::FeedbackOutput out;
  int k = 0;
  for (auto _ : state) {
    centroidal::MomentumState x = refs[k].state;
    x.r.x() += 0.01;
    lqr.evaluate(ts[k], x, refs[k], contacts[k], &out);
    benchmark::DoNotOptimize(out.momentum_rate.data());
    k = (k + 1) % n;
  }
}
BENCHMARK(BM_EvaluateTimeVarying)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Two level soles at y = ±0.1 m (half-extents h), the CoM 0.8 m above their middle, 1 cm
// forward, and the reference's normal forces split left_share : 1 − left_share of 722 N.
struct TwoFeet {
  std::vector<contact::ContactSurface> feet;
  std::vector<feedback::ContactMeasurement> contacts;
  feedback::MomentumReference ref;
  centroidal::MomentumState x;
};
TwoFeet twoFeet(const Eigen::Vector2d& h, double left_share) {
  TwoFeet t;
  t.feet.resize(2);
  for (int i = 0; i < 2; ++i) {
    t.feet[i].p_WC = {0.0, i == 0 ? 0.1 : -0.1, 0.0};
    t.feet[i].half_extents = h;
    t.contacts.push_back({true, t.feet[i]});
  }
  t.ref.state.r = {0.0, 0.0, 0.8};
  t.ref.wrench_C[0] << 0, 0, left_share * 722.0, 0, 0, 0;
  t.ref.wrench_C[1] << 0, 0, (1.0 - left_share) * 722.0, 0, 0, 0;
  t.x = t.ref.state;
  t.x.r.x() += 0.01;
  return t;
}

void timeEvaluate(benchmark::State& state, const feedback::MomentumFeedback& law,
                  const TwoFeet& t) {
  feedback::FeedbackOutput out;
  for (auto _ : state) {
    law.evaluate(0.0, t.x, t.ref, t.contacts, &out);
    benchmark::DoNotOptimize(out.momentum_rate.data());
  }
}

void BM_EvaluateStationary(benchmark::State& state) {
  const TwoFeet t = twoFeet(Eigen::Vector2d::Zero(), 0.3);
  timeEvaluate(state, feedback::StationaryLqr(73.6, t.ref.state.r, t.feet, feedback::LqrCost{}), t);
}
BENCHMARK(BM_EvaluateStationary)->Unit(benchmark::kMicrosecond);

// The same with the shipped CoP bound (20 mm margin, 5 mm capture margin) and a push-sized
// velocity (0.5 m/s forward) so that the bound scales the feedback; Arg(1): with the ankle torque
// limits of the light robot (11 / 6 N·m), so that the torque-limited polygon binds too; Arg(2):
// the humanoid's (200 / 150 N·m), which do not bind.
void BM_EvaluateStationaryBounded(benchmark::State& state) {
  TwoFeet t = twoFeet({0.11, 0.06}, 0.5);  // soles with a polygon to bound in
  t.x.l.x() = 0.5 * 73.6;
  feedback::CopBound bound;
  bound.enabled = true;
  bound.margin_m = 0.02;
  bound.min_margin_m = 0.005;
  bound.torque_limits = state.range(0) != 0;
  for (auto& sole : bound.soles) {
    sole.torque_nm =
        state.range(0) == 1 ? Eigen::Vector2d(11.0, 6.0) : Eigen::Vector2d(200.0, 150.0);
  }
  const feedback::StationaryLqr lqr(73.6, t.ref.state.r, t.feet, feedback::LqrCost{}, {},
                                    centroidal::kGravity_W, bound);
  feedback::FeedbackOutput out, free;
  feedback::StationaryLqr(73.6, t.ref.state.r, t.feet, feedback::LqrCost{})
      .evaluate(0.0, t.x, t.ref, t.contacts, &free);
  lqr.evaluate(0.0, t.x, t.ref, t.contacts, &out);
  if (out.momentum_rate == free.momentum_rate) state.SkipWithError("the bound does not bind");
  timeEvaluate(state, lqr, t);
}
BENCHMARK(BM_EvaluateStationaryBounded)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// One contact set's stationary solution: static equilibrium, scaled model, CARE.
void BM_StationarySolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<feedback::LinearContact> set(n);
  for (int i = 0; i < n; ++i) {
    set[i].slot = i;
    set[i].surface.p_WC = {0.05 * i, i == 0 ? 0.1 : -0.1, 0.0};
  }
  const feedback::LqrCost cost;
  int iterations = 0;
  for (auto _ : state) {
    const auto op = feedback::staticEquilibrium(73.6, {0.0, 0.0, 0.8}, set);
    const auto care = feedback::solveStationary(feedback::scaledModel(op, cost), cost);
    if (!care.converged) state.SkipWithError("not converged");
    iterations = care.iterations;
    benchmark::DoNotOptimize(care.P.data());
  }
  state.counters["sign_iterations"] = iterations;
}
BENCHMARK(BM_StationarySolve)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
