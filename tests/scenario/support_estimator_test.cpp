// motion::SupportEstimator on the shipped platforms in MuJoCo: the whole-body controller rides the
// board on the estimate alone (the loop of a scenario run: sensors → estimate → Standing → PD →
// controller), and the estimate is judged against the platform's ground truth
// (sim::World::surfaceMotion, which the controller no longer reads).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "mocca/common/paths.hpp"
#include "mocca/feedback/momentum_feedback.hpp"
#include "mocca/motion/standing.hpp"
#include "mocca/motion/support_estimator.hpp"
#include "mocca/robot/robot_data.hpp"
#include "mocca/scenario/scenario.hpp"
#include "mocca/sim/world.hpp"
#include "mocca/wbc/controller.hpp"

namespace {

using mocca::motion::SupportMotion;

struct EstimateErrors {
  double position_m = 0.0;    ///< max |X̂ p₀ − X p₀| over the slots and ticks
  double rotation_rad = 0.0;  ///< max angle of R̂ Rᵀ
  double travel_m = 0.0;      ///< max |X p₀ − p₀|: how far the board carried the sole
  double travel_rad = 0.0;    ///< max board rotation
  /// RMS of the acceleration's error and of the true acceleration, linear [m/s²] and angular
  /// [rad/s²] (on the tilting board the soles lie on the hinge's line: the angular part moves).
  Eigen::Vector2d accel_rms = Eigen::Vector2d::Zero(), accel_true_rms = Eigen::Vector2d::Zero();
  bool fell = false;
};

// Runs `file` (a shipped platform scenario) for `duration_s` with the whole-body controller on
// the estimated support, comparing the estimate with the board's true motion at every tick.
EstimateErrors rideOnTheEstimate(const char* file, double duration_s) {
  namespace motion = mocca::motion;
  const auto spec = mocca::scenario::loadScenario(mocca::sourceDir() / "scenarios" / file);
  const mocca::robot::RobotModel model(mocca::robot::loadRobotDescription(spec.robot_file));
  mocca::sim::World world(model, spec.world);
  mocca::robot::RobotData data(model);
  data.update(world.q(), world.v());
  const auto desc = mocca::wbc::loadControllerDescription(spec.wbc_description, model);
  mocca::wbc::WholeBodyController controller(model, desc, spec.world.control_dt);
  std::vector<int> frames;
  for (const auto& c : controller.contacts()) frames.push_back(c.frame);
  const auto slots = motion::ContactSlots::of(model, frames);
  motion::Standing standing(model, slots, data);
  const mocca::feedback::MomentumPd law(model.totalMass(), desc.kp_com, desc.kd_com, desc.kd_kappa);
  motion::SupportEstimator estimator(slots, spec.world.control_dt);
  motion::MotionOutput out = standing.makeOutput();
  mocca::feedback::FeedbackOutput scratch;
  std::vector<SupportMotion> support(slots.size());
  std::vector<Eigen::Vector3d> p0;
  p0.reserve(static_cast<std::size_t>(slots.size()));
  for (int s = 0; s < slots.size(); ++s) p0.push_back(data.position(slots.frame[s]));
  const double z0 = world.q()[2];

  EstimateErrors e;
  Eigen::Vector2d a2 = Eigen::Vector2d::Zero(), at2 = Eigen::Vector2d::Zero();
  long n = 0;
  const int steps = static_cast<int>(std::lround(duration_s / spec.world.control_dt));
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.na());
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) world.step(tau);
    const auto& sensors = world.sensors();
    data.update(sensors.q, sensors.v);
    estimator.update(sensors, data, out.refs, support);
    for (int s = 0; s < slots.size(); ++s) {
      Eigen::Isometry3d X;
      Eigen::Matrix<double, 6, 1> V, A;
      world.surfaceMotion(support[s].X * p0[s], &X, &V, &A);  // at the board point's estimate
      e.position_m = std::max(e.position_m, (support[s].X * p0[s] - X * p0[s]).norm());
      const Eigen::AngleAxisd dR(support[s].X.linear() * X.linear().transpose());
      e.rotation_rad = std::max(e.rotation_rad, std::abs(dR.angle()));
      e.travel_m = std::max(e.travel_m, (X * p0[s] - p0[s]).norm());
      e.travel_rad = std::max(e.travel_rad, std::abs(Eigen::AngleAxisd(X.linear()).angle()));
      const Eigen::Matrix<double, 6, 1> dA = support[s].A - A;
      a2 += Eigen::Vector2d(dA.head<3>().squaredNorm(), dA.tail<3>().squaredNorm());
      at2 += Eigen::Vector2d(A.head<3>().squaredNorm(), A.tail<3>().squaredNorm());
      ++n;
    }
    standing.update(sensors, data, support, &out);
    motion::applyFeedback(law, sensors.time, data, &scratch, &out);
    tau = controller.update(data, out.refs);
    if (world.q()[2] < 0.75 * z0 || world.otherContacts() > 0) {
      e.fell = true;
      break;
    }
  }
  e.accel_rms = (a2 / static_cast<double>(n)).cwiseSqrt();
  e.accel_true_rms = (at2 / static_cast<double>(n)).cwiseSqrt();
  return e;
}

void expectGoodEstimate(const EstimateErrors& e, bool rolling) {
  EXPECT_FALSE(e.fell);
  // Issue 21's bounds on the estimate against ground truth.
  EXPECT_LE(e.position_m, 0.002);
  EXPECT_LE(e.rotation_rad, 0.01);
  // The board did move (the bounds are not met by a board at rest), and the estimate's
  // acceleration follows the profile's: its RMS error is below half the signal's. (A sanity
  // bound, not issue 21's. The "truth" is the profile's analytic acceleration; the board's drive
  // rings about it and the soles rock on it, and the estimate sees both through its 10 Hz filter.
  // Measured: rolling 15 % humanoid, 11 % TALOS, 11 % light; tilting 14 %, 34 %, 13 %.)
  const int part = rolling ? 0 : 1;  // the acceleration's moving part: linear or angular
  if (rolling) {
    EXPECT_GT(e.travel_m, 0.03);
  } else {
    EXPECT_GT(e.travel_rad, 0.03);
  }
  EXPECT_GT(e.accel_true_rms[part], 0.05);
  EXPECT_LT(e.accel_rms[part], 0.5 * e.accel_true_rms[part]);
  ::testing::Test::RecordProperty("position_error_m", std::to_string(e.position_m));
  ::testing::Test::RecordProperty("rotation_error_rad", std::to_string(e.rotation_rad));
  std::printf(
      "estimate vs ground truth: position %.3g m, rotation %.3g rad; acceleration RMS "
      "error %.3g of %.3g m/s^2, %.3g of %.3g rad/s^2; board travel %.3g m, %.3g rad\n",
      e.position_m, e.rotation_rad, e.accel_rms[0], e.accel_true_rms[0], e.accel_rms[1],
      e.accel_true_rms[1], e.travel_m, e.travel_rad);
}

// The six shipped platform scenarios (humanoid, TALOS when ../shared is present, the light
// robot), their first 4 s: the ramp and a full cycle.
class ShippedPlatform : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedPlatform, EstimateMatchesTheBoard) {
  const std::string file = GetParam();
  if (file.find("talos") != std::string::npos && !mocca::sharedDir()) {
    GTEST_SKIP() << "TALOS needs ../shared";
  }
  expectGoodEstimate(rideOnTheEstimate(file.c_str(), 4.0), file.rfind("rolling", 0) == 0);
}

INSTANTIATE_TEST_SUITE_P(SupportEstimator, ShippedPlatform,
                         ::testing::Values("rolling-platform.yaml", "tilting-platform.yaml",
                                           "rolling-platform-talos.yaml",
                                           "tilting-platform-talos.yaml",
                                           "rolling-platform-light.yaml",
                                           "tilting-platform-light.yaml"));

}  // namespace
