// The motion layer's per-tick pieces: SwingTrajectory::plan() (run once, in the tick that detects
// a lift-off), SwingTrajectory::evaluate() and ContactTracker::update() (every tick), on the
// stepping-stone climb's swings (plans/stepping-stones.yaml, a stone under every contact).

#include <benchmark/benchmark.h>

#include <vector>

#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/motion/contact_events.hpp"
#include "mocca/motion/swing_trajectory.hpp"

namespace {

using namespace mocca;

struct Stones {
  contact::ContactPlan plan =
      contact::loadContactPlan(sourceDir() / "plans" / "stepping-stones.yaml");
  std::vector<motion::ObstacleBox> boxes{motion::groundBox(0.0)};
  Stones() {
    for (const auto& e : plan.effectors) {
      for (const auto& c : e.contacts) {
        if (c.surface.p_WC.z() < 1e-6) continue;
        boxes.push_back(motion::boxFromTop(
            c.surface.p_WC, Eigen::Vector3d(0.15, 0.10, 0.5 * c.surface.p_WC.z() + 0.1),
            c.surface.R_WC));
      }
    }
  }
};

// Plans every swing of the climb in turn (8 swings, 9 boxes).
void BM_SwingPlan(benchmark::State& state) {
  const Stones s;
  motion::SwingTrajectory traj({}, s.boxes);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& e = s.plan.effectors[k % 2];
    const std::size_t i = (k / 2) % (e.contacts.size() - 1);
    const auto& a = e.contacts[i];
    const auto& b = e.contacts[i + 1];
    const auto status = traj.plan(a.t_end, a.surface.p_WC, a.surface.R_WC, b.t_start,
                                  b.surface.p_WC, b.surface.R_WC);
    benchmark::DoNotOptimize(status);
    ++k;
  }
}
BENCHMARK(BM_SwingPlan)->Unit(benchmark::kMicrosecond);

// The worst case: a wall no apex clears, so plan() tries all max_iterations (30) apexes.
void BM_SwingPlanUnreachable(benchmark::State& state) {
  const Stones s;
  std::vector<motion::ObstacleBox> boxes = s.boxes;
  boxes.push_back(
      motion::boxFromTop(Eigen::Vector3d(0.3, 0.12, 2.0), Eigen::Vector3d(0.05, 1.0, 1.0)));
  motion::SwingTrajectory traj({}, boxes);
  const auto& e = s.plan.effectors[0];
  const auto& a = e.contacts[0];
  const auto& b = e.contacts[1];
  for (auto _ : state) {
    const auto status = traj.plan(a.t_end, a.surface.p_WC, a.surface.R_WC, b.t_start,
                                  b.surface.p_WC, b.surface.R_WC);
    if (status != motion::SwingTrajectory::Status::kClearanceNotMet) state.SkipWithError("cleared");
    benchmark::DoNotOptimize(status);
  }
}
BENCHMARK(BM_SwingPlanUnreachable)->Unit(benchmark::kMicrosecond);

void BM_SwingEvaluate(benchmark::State& state) {
  const Stones s;
  motion::SwingTrajectory traj({}, s.boxes);
  const auto& e = s.plan.effectors[0];
  traj.plan(e.contacts[1].t_end, e.contacts[1].surface.p_WC, e.contacts[1].surface.R_WC,
            e.contacts[2].t_start, e.contacts[2].surface.p_WC, e.contacts[2].surface.R_WC);
  motion::SwingSample out;
  double t = traj.startTime();
  for (auto _ : state) {
    traj.evaluate(t, out);
    benchmark::DoNotOptimize(out.p_W.data());
    t += 0.001;
    if (t > traj.holdTime()) t = traj.startTime();
  }
}
BENCHMARK(BM_SwingEvaluate)->Unit(benchmark::kMicrosecond);

void BM_ContactTrackerUpdate(benchmark::State& state) {
  motion::ContactEventParams p;
  p.weight = 722.0;
  motion::ContactTracker tracker(p);
  tracker.reset(motion::ContactPhaseState::kLoaded, 0);
  motion::PlannedContact c;
  c.t_end = 1e9;
  c.fz = 300.0;
  motion::Vector6 w = motion::Vector6::Zero();
  w(2) = 300.0;
  double t = 0.0;
  for (auto _ : state) {
    const auto st =
        tracker.update(t, t, w, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), c);
    benchmark::DoNotOptimize(st.max_normal_force);
    t += 0.001;
  }
}
BENCHMARK(BM_ContactTrackerUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
