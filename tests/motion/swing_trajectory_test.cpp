// The swing-foot trajectory: C² continuity, derivatives against finite differences, clearance of
// every sole corner against every box (sampled at 1 kHz) on the shipped plans and harder
// geometries, orientation timing, the constant-speed descent along the landing normal, and what
// happens past the planned touchdown.

#include "mocca/motion/swing_trajectory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mocca/common/error.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/motion/ramp.hpp"

namespace mocca::motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// One swing: lift-off and landing poses, times, and the world's boxes.
struct Swing {
  std::string name;
  double t0 = 0, t1 = 0;
  Vector3d p0, p1;
  Matrix3d R0, R1;
  std::vector<ObstacleBox> boxes;
};

// A stone under every contact above the ground (top face = the contact frame's plane, centred on
// it; 0.15 × 0.10 half-extents, reaching below the ground), plus the ground.
std::vector<ObstacleBox> stonesOf(const contact::ContactPlan& plan) {
  std::vector<ObstacleBox> boxes{groundBox(0.0)};
  for (const auto& e : plan.effectors) {
    for (const auto& c : e.contacts) {
      if (c.surface.p_WC.z() < 1e-6) continue;
      const double half_height = 0.5 * c.surface.p_WC.z() + 0.1;
      boxes.push_back(
          boxFromTop(c.surface.p_WC, Vector3d(0.15, 0.10, half_height), c.surface.R_WC));
    }
  }
  return boxes;
}

// Every swing of a shipped plan: from the end of a contact to the start of the next.
std::vector<Swing> swingsOf(const std::string& file) {
  const auto plan =
      contact::loadContactPlan(std::filesystem::path(MOCCA_SOURCE_DIR) / "plans" / file);
  const auto boxes = stonesOf(plan);
  std::vector<Swing> swings;
  for (const auto& e : plan.effectors) {
    for (std::size_t k = 0; k + 1 < e.contacts.size(); ++k) {
      const auto& a = e.contacts[k].surface;
      const auto& b = e.contacts[k + 1].surface;
      swings.push_back({file + ":" + e.name + "[" + std::to_string(k) + "]", e.contacts[k].t_end,
                        e.contacts[k + 1].t_start, a.p_WC, b.p_WC, a.R_WC, b.R_WC, boxes});
    }
  }
  return swings;
}

// Harder geometries: a much higher, tilted next stone; a tall box between the stones; a landing
// tilted 20° in both roll and pitch from a stone tilted the other way; a step down.
std::vector<Swing> hardSwings() {
  std::vector<Swing> out;
  const Matrix3d I = Matrix3d::Identity();
  {
    Swing s{"higher_tilted_next",
            1.0,
            1.7,
            Vector3d(0, 0, 0.1),
            Vector3d(0.4, 0, 0.25),
            I,
            contact::rotationFromRpy(0.0, 0.349, 0.0),
            {groundBox(0.0)}};
    s.boxes.push_back(boxFromTop(s.p0, Vector3d(0.15, 0.1, 0.1)));
    s.boxes.push_back(boxFromTop(s.p1, Vector3d(0.15, 0.1, 0.2), s.R1));
    out.push_back(s);
  }
  {
    Swing s{"box_between",   0.0, 0.8, Vector3d(0, 0, 0), Vector3d(0.6, 0.05, 0.06), I, I,
            {groundBox(0.0)}};
    s.boxes.push_back(boxFromTop(s.p1, Vector3d(0.15, 0.1, 0.05)));
    s.boxes.push_back(boxFromTop(Vector3d(0.3, 0.0, 0.2), Vector3d(0.05, 0.3, 0.1)));
    out.push_back(s);
  }
  {
    Swing s{"opposite_tilts",
            2.0,
            2.7,
            Vector3d(0, 0.12, 0.12),
            Vector3d(0.6, 0.12, 0.24),
            contact::rotationFromRpy(-0.349, 0.349, 0.0),
            contact::rotationFromRpy(0.349, -0.349, 0.2),
            {groundBox(0.0)}};
    s.boxes.push_back(boxFromTop(s.p0, Vector3d(0.15, 0.1, 0.1), s.R0));
    s.boxes.push_back(boxFromTop(s.p1, Vector3d(0.15, 0.1, 0.15), s.R1));
    s.boxes.push_back(boxFromTop(Vector3d(0.3, -0.12, 0.18), Vector3d(0.15, 0.1, 0.12),
                                 contact::rotationFromRpy(0.349, 0.2, 0.0)));
    out.push_back(s);
  }
  {
    Swing s{"step_down",     0.0, 0.7, Vector3d(0, 0, 0.2), Vector3d(0.35, 0, 0.0), I, I,
            {groundBox(0.0)}};
    s.boxes.push_back(boxFromTop(s.p0, Vector3d(0.15, 0.1, 0.1)));
    out.push_back(s);
  }
  return out;
}

std::vector<Swing> allSwings() {
  std::vector<Swing> all = swingsOf("stepping-stones.yaml");
  for (const auto& s : swingsOf("walk.yaml")) all.push_back(s);
  for (const auto& s : hardSwings()) all.push_back(s);
  return all;
}

SwingTrajectory planned(const Swing& s, const SwingParams& params = {}) {
  SwingTrajectory traj(params, s.boxes);
  const auto status = traj.plan(s.t0, s.p0, s.R0, s.t1, s.p1, s.R1);
  EXPECT_EQ(status, SwingTrajectory::Status::kOk) << s.name;
  return traj;
}

double angleBetween(const Matrix3d& A, const Matrix3d& B) {
  return logSO3(A.transpose() * B).norm();
}

TEST(SwingTrajectory, ShippedPlansHaveTheExpectedSwings) {
  const auto stones = swingsOf("stepping-stones.yaml");
  const auto walk = swingsOf("walk.yaml");
  EXPECT_EQ(stones.size(), 8u);
  EXPECT_EQ(walk.size(), 10u);
  for (const auto& s : stones) EXPECT_NEAR(s.t1 - s.t0, 0.7, 1e-9) << s.name;
  for (const auto& s : walk) EXPECT_NEAR(s.t1 - s.t0, 1.0, 1e-9) << s.name;
}

TEST(SwingTrajectory, StartsAtLiftOffAndLandsOnTheSurfaceAtTouchdown) {
  for (const auto& s : allSwings()) {
    const auto traj = planned(s);
    const auto a = traj.evaluate(s.t0);
    EXPECT_LT((a.p_W - s.p0).norm(), 1e-12) << s.name;
    EXPECT_LT(angleBetween(a.R_W, s.R0), 1e-12) << s.name;
    EXPECT_LT(a.V_W.norm(), 1e-12) << s.name;
    EXPECT_LT(a.A_W.norm(), 1e-12) << s.name;
    const auto b = traj.evaluate(s.t1);
    EXPECT_LT((b.p_W - s.p1).norm(), 1e-9) << s.name;
    EXPECT_LT(angleBetween(b.R_W, s.R1), 1e-9) << s.name;
  }
}

// Every piece boundary: position, velocity and acceleration (linear and angular) just before
// and just after agree to what the jerk allows over 2e-7 s.
TEST(SwingTrajectory, ContinuousInPositionVelocityAndAccelerationAcrossPieces) {
  for (const auto& s : allSwings()) {
    const auto traj = planned(s);
    const double knots[] = {
        traj.startTime(),        traj.clearanceWindowStart(), traj.clearanceWindowEnd(),
        traj.descentStartTime(), traj.touchdownTime(),        traj.orientationReachedTime(),
        traj.holdTime()};
    for (double tk : knots) {
      const double e = 1e-7;
      const auto a = traj.evaluate(tk - e);
      const auto b = traj.evaluate(tk + e);
      EXPECT_LT((a.p_W - b.p_W).norm(), 1e-6) << s.name << " t=" << tk;
      EXPECT_LT(angleBetween(a.R_W, b.R_W), 1e-6) << s.name << " t=" << tk;
      EXPECT_LT((a.V_W - b.V_W).norm(), 1e-4) << s.name << " t=" << tk;
      EXPECT_LT((a.A_W - b.A_W).norm(), 2e-2) << s.name << " t=" << tk;
    }
    // And everywhere at 10 µs steps: no jump in acceleration. The largest jerk of these swings
    // is about 3000 m/s³ (the opposite tilts turn by 66°), so at 10 µs steps a continuous
    // acceleration changes by at most 0.03 m/s²; a jump of 0.1 m/s² would show as 1e4.
    auto prev = traj.evaluate(s.t0 - 0.01);
    double worst_jerk = 0.0;
    for (double t = s.t0 - 0.01; t < traj.holdTime() + 0.05; t += 1e-5) {
      const auto cur = traj.evaluate(t);
      worst_jerk = std::max(worst_jerk, (cur.A_W - prev.A_W).norm() / 1e-5);
      prev = cur;
    }
    EXPECT_LT(worst_jerk, 1e4) << s.name;
  }
}

TEST(SwingTrajectory, VelocityAndAccelerationMatchCentralDifferences) {
  const double h = 1e-5;
  for (const auto& s : allSwings()) {
    const auto traj = planned(s);
    for (double t = s.t0 + 0.0005; t < traj.holdTime() + 0.02; t += 0.003) {
      const auto m = traj.evaluate(t - h), c = traj.evaluate(t), p = traj.evaluate(t + h);
      const Vector3d v_fd = (p.p_W - m.p_W) / (2 * h);
      const Vector3d w_fd = logSO3(p.R_W * m.R_W.transpose()) / (2 * h);
      const Vector6 a_fd = (p.V_W - m.V_W) / (2 * h);
      EXPECT_LT((v_fd - c.V_W.head<3>()).norm(), 1e-5 * (1 + c.V_W.norm())) << s.name << " " << t;
      EXPECT_LT((w_fd - c.V_W.tail<3>()).norm(), 1e-5 * (1 + c.V_W.norm())) << s.name << " " << t;
      EXPECT_LT((a_fd - c.A_W).norm(), 1e-4 * (1 + c.A_W.norm())) << s.name << " " << t;
    }
  }
}

// All four sole corners against every box at 1 kHz: at least `clearance` in between, and during
// the normal lift and the final descent at least the sole's height above the surface it leaves or
// approaches (those parts are translations along the normals), until the last 2 cm of descent.
TEST(SwingTrajectory, EveryCornerClearsEveryBoxByThreeCentimetres) {
  const SwingParams params;
  const double hx = params.sole_half_extents.x(), hy = params.sole_half_extents.y();
  for (const auto& s : allSwings()) {
    const auto traj = planned(s);
    const Vector3d n0 = s.R0.col(2), n1 = s.R1.col(2);
    double least_middle = 1e9;
    int samples = 0;
    for (int k = 0;; ++k) {
      const double t = s.t0 + 0.001 * k;
      const auto x = traj.evaluate(t);
      const double up = n0.dot(x.p_W - s.p0), down = n1.dot(x.p_W - s.p1);
      if (t > traj.clearanceWindowEnd() && down < 0.02) break;
      const double required = std::min({params.clearance, up, down});
      for (int c = 0; c < 4; ++c) {
        const Vector3d corner = x.p_W + x.R_W * Vector3d(c & 1 ? hx : -hx, c & 2 ? hy : -hy, 0);
        for (const auto& b : s.boxes) {
          const double d = signedDistance(b, corner);
          EXPECT_GE(d, required - 1e-9) << s.name << " t=" << t << " corner " << c;
          if (required >= params.clearance) least_middle = std::min(least_middle, d);
        }
      }
      ++samples;
    }
    EXPECT_GT(samples, 300) << s.name;
    EXPECT_GE(least_middle, params.clearance) << s.name;
    EXPECT_GE(traj.minClearance(), params.clearance) << s.name;
  }
}

TEST(SwingTrajectory, ObstacleRaisesTheApex) {
  Swing s = hardSwings()[1];  // the tall box between the stones: top at z = 0.2
  const auto traj = planned(s);
  EXPECT_GE(traj.apexHeight(), 0.2 + 0.03);
  Swing free = s;
  free.boxes.pop_back();
  EXPECT_LT(planned(free).apexHeight(), 0.15);
}

TEST(SwingTrajectory, ReportsClearanceNotMetForAWallTooHigh) {
  Swing s = hardSwings()[1];
  s.boxes.back() = boxFromTop(Vector3d(0.3, 0.0, 2.0), Vector3d(0.05, 0.5, 1.0));
  SwingTrajectory traj({}, s.boxes);
  EXPECT_EQ(traj.plan(s.t0, s.p0, s.R0, s.t1, s.p1, s.R1),
            SwingTrajectory::Status::kClearanceNotMet);
  EXPECT_LT(traj.minClearance(), 0.03);
  // Still a usable trajectory to the landing pose.
  EXPECT_LT((traj.evaluate(s.t1).p_W - s.p1).norm(), 1e-9);
}

TEST(SwingTrajectory, OrientationReachedAtLeastLeadBeforeTouchdown) {
  for (const auto& s : allSwings()) {
    const auto traj = planned(s);
    EXPECT_LE(traj.orientationReachedTime(), s.t1 - 0.1 + 1e-12) << s.name;
    for (double t = s.t1 - 0.1; t < traj.holdTime() + 0.1; t += 0.001) {
      const auto x = traj.evaluate(t);
      EXPECT_LT(angleBetween(x.R_W, s.R1), 1e-9) << s.name << " t=" << t;
      EXPECT_LT(x.V_W.tail<3>().norm(), 1e-9) << s.name;
    }
    // And it does turn before: halfway through the window the angle to R1 is not zero (when the
    // surfaces differ).
    if (angleBetween(s.R0, s.R1) > 0.05) {
      const double tm = 0.5 * (traj.clearanceWindowStart() + traj.clearanceWindowEnd());
      EXPECT_GT(angleBetween(traj.evaluate(tm).R_W, s.R1), 1e-3) << s.name;
    }
  }
}

TEST(SwingTrajectory, FinalDescentAlongTheNormalAtConstantSpeed) {
  const SwingParams params;
  for (const auto& s : allSwings()) {
    const auto traj = planned(s);
    const Vector3d n1 = s.R1.col(2);
    // The last descent_length before t1 and on to max_overshoot − brake_length past it.
    const double t_a = s.t1 - params.descent_length / params.descent_speed;
    const double t_b = s.t1 + (params.max_overshoot - params.brake_length) / params.descent_speed;
    for (double t = t_a; t <= t_b; t += 0.001) {
      const auto x = traj.evaluate(t);
      EXPECT_LT((x.V_W.head<3>() + params.descent_speed * n1).norm(), 1e-9) << s.name << " " << t;
      EXPECT_LT(x.A_W.norm(), 1e-9) << s.name << " " << t;
      // On the normal through the landing point.
      const Vector3d e = x.p_W - s.p1;
      EXPECT_LT((e - n1.dot(e) * n1).norm(), 1e-9) << s.name << " " << t;
    }
    EXPECT_GE(params.descent_speed, 0.1);
    EXPECT_LE(params.descent_speed, 0.2);
  }
}

TEST(SwingTrajectory, PastTouchdownGoesOnAtMostThreeCentimetresThenHolds) {
  const SwingParams params;
  for (const auto& s : allSwings()) {
    const auto traj = planned(s);
    EXPECT_DOUBLE_EQ(traj.depthBelowSurface(s.t1 - 0.05), 0.0);
    EXPECT_NEAR(traj.depthBelowSurface(s.t1 + 0.1), 0.1 * params.descent_speed, 1e-12);
    double deepest = 0.0;
    for (double t = s.t1; t < s.t1 + 1.0; t += 0.001) {
      deepest = std::max(deepest, traj.depthBelowSurface(t));
      EXPECT_EQ(traj.missed(t), t >= traj.holdTime()) << s.name;
    }
    EXPECT_NEAR(deepest, params.max_overshoot, 1e-12) << s.name;
    const auto held = traj.evaluate(traj.holdTime() + 0.5);
    EXPECT_LT(held.V_W.norm() + held.A_W.norm(), 1e-12);
    EXPECT_NEAR(traj.depthBelowSurface(held.p_W), params.max_overshoot, 1e-12);
    // The brake takes 2·brake_length/v_d.
    EXPECT_NEAR(traj.holdTime() - s.t1,
                (params.max_overshoot + params.brake_length) / params.descent_speed, 1e-12);
    // Measured depth of a point 1 cm below the landing surface along its normal.
    EXPECT_NEAR(traj.depthBelowSurface(Vector3d(s.p1 - 0.01 * s.R1.col(2))), 0.01, 1e-12);
  }
}

TEST(SwingTrajectory, ShortSwingIsRetimedAndBadInputHolds) {
  const Swing s = hardSwings()[0];
  SwingTrajectory traj({}, s.boxes);
  EXPECT_EQ(traj.plan(1.0, s.p0, s.R0, 1.2, s.p1, s.R1), SwingTrajectory::Status::kRetimed);
  EXPECT_DOUBLE_EQ(traj.touchdownTime(), 1.4);
  EXPECT_LT((traj.evaluate(1.4).p_W - s.p1).norm(), 1e-9);

  EXPECT_EQ(traj.plan(1.0, s.p0, s.R0, 0.9, s.p1, s.R1), SwingTrajectory::Status::kInvalid);
  const auto x = traj.evaluate(1.5);
  EXPECT_EQ(x.p_W, s.p0);
  EXPECT_EQ(x.V_W, Vector6::Zero());
  EXPECT_FALSE(traj.missed(10.0));
  Vector3d bad = s.p1;
  bad.x() = std::nan("");
  EXPECT_EQ(traj.plan(1.0, s.p0, s.R0, 1.7, bad, s.R1), SwingTrajectory::Status::kInvalid);
  // A wall as landing surface (normal horizontal).
  EXPECT_EQ(traj.plan(1.0, s.p0, s.R0, 1.7, s.p1, contact::rotationFromRpy(0, 1.5708, 0)),
            SwingTrajectory::Status::kInvalid);
}

// A measured lift-off pose is not exactly the planned surface: 4 mm up and rolled by 0.05 rad
// (a corner 3 mm in the stone). Still planned, C², from exactly that pose, clear in the window.
TEST(SwingTrajectory, StartsFromAMeasuredPoseOffTheSurface) {
  Swing s = swingsOf("stepping-stones.yaml")[2];
  s.p0 += 0.004 * s.R0.col(2);
  s.R0 = s.R0 * expSO3(Vector3d(0.05, 0.0, 0.0));
  const auto traj = planned(s);
  EXPECT_LT((traj.evaluate(s.t0).p_W - s.p0).norm(), 1e-12);
  EXPECT_LT(angleBetween(traj.evaluate(s.t0).R_W, s.R0), 1e-12);
  EXPECT_GE(traj.minClearance(), 0.03);
  // The lift is along the measured sole's normal.
  const auto x = traj.evaluate(0.5 * (s.t0 + traj.clearanceWindowStart()));
  const Vector3d e = x.p_W - s.p0;
  EXPECT_LT((e - e.dot(s.R0.col(2)) * s.R0.col(2)).norm(), 1e-12);
  EXPECT_GT(e.norm(), 1e-3);
  EXPECT_LT((traj.evaluate(s.t1).p_W - s.p1).norm(), 1e-9);
  EXPECT_TRUE(traj.evaluate(std::nan("")).p_W.allFinite());
}

// A stone 2 cm lower than its box (the scenario's stone-down perturbation): the foot lifts off
// 2 cm inside the box. The box is taken as lowered to the sole for that swing: the swing is
// planned with its full clearance above the surface the foot left (without that, no apex met
// the clearance at the window's start, where the sole is only 1.5 cm above the box's top).
TEST(SwingTrajectory, LiftOffBelowItsStonesBoxLowersThatBox) {
  Swing s = swingsOf("stepping-stones.yaml")[2];
  const Vector3d n0 = s.R0.col(2);
  const double sunk = 0.02;
  s.p0 -= sunk * n0;
  SwingTrajectory traj({}, s.boxes);
  ASSERT_EQ(traj.plan(s.t0, s.p0, s.R0, s.t1, s.p1, s.R1), SwingTrajectory::Status::kOk);
  // Clearance held against the lowered box (its top through the sole), not the given one.
  const SwingParams params;
  double least_lowered = 1e9, least_given = 1e9;
  for (double t = traj.clearanceWindowStart(); t <= traj.clearanceWindowEnd(); t += 1e-3) {
    const auto x = traj.evaluate(t);
    for (int c = 0; c < 4; ++c) {
      const Vector3d corner =
          x.p_W + x.R_W * Vector3d(c & 1 ? 0.11 : -0.11, c & 2 ? 0.06 : -0.06, 0);
      for (const auto& b : s.boxes) {
        const bool own = signedDistance(b, s.p0 + sunk * n0) > -2e-3 &&
                         signedDistance(b, s.p0 + sunk * n0) < 2e-3;
        const Vector3d lift = own ? Vector3d(sunk * b.X_WB.linear().col(2)) : Vector3d::Zero();
        const double d = signedDistance(b, corner + lift);
        least_lowered = std::min(least_lowered, d);
        least_given = std::min(least_given, signedDistance(b, corner));
      }
    }
  }
  EXPECT_GE(least_lowered, params.clearance - 1e-3);
  EXPECT_LT(least_given, params.clearance);  // the given box is closer: it is not the stone
  // A sole within 5 mm of its box's top (the soft contact's sinking) changes nothing.
  Swing shallow = swingsOf("stepping-stones.yaml")[2];
  SwingTrajectory a({}, shallow.boxes), b({}, shallow.boxes);
  a.plan(shallow.t0, shallow.p0, shallow.R0, shallow.t1, shallow.p1, shallow.R1);
  shallow.p0 -= 0.003 * n0;
  b.plan(shallow.t0, shallow.p0, shallow.R0, shallow.t1, shallow.p1, shallow.R1);
  EXPECT_NEAR(a.apexHeight(), b.apexHeight(), 0.01);
  EXPECT_GE(b.minClearance(), params.clearance);
}

// A lift-off sole turned 5° against its box (the stone tilted more than planned: the sole turned
// onto it while landing) has its centre on the box's top and its toe ≈ 1 cm inside: the box is
// lowered by that deepest corner, and the swing clears it with an apex near the untilted one's
// (before, the window lacked clearance at its start and the apex went to max_apex).
TEST(SwingTrajectory, LiftOffSoleTiltedIntoItsBoxLowersThatBox) {
  const Swing s = swingsOf("stepping-stones.yaml")[2];
  SwingTrajectory flat({}, s.boxes), tilted({}, s.boxes);
  ASSERT_EQ(flat.plan(s.t0, s.p0, s.R0, s.t1, s.p1, s.R1), SwingTrajectory::Status::kOk);
  const Eigen::Matrix3d R0 = s.R0 * Eigen::AngleAxisd(0.0873, Vector3d::UnitY()).toRotationMatrix();
  EXPECT_EQ(tilted.plan(s.t0, s.p0, R0, s.t1, s.p1, s.R1), SwingTrajectory::Status::kOk);
  EXPECT_NEAR(tilted.apexHeight(), flat.apexHeight(), 0.03);
  EXPECT_GE(tilted.minClearance(), SwingParams{}.clearance - 0.011);  // against the given box
}

TEST(SwingTrajectory, RejectsBadParameters) {
  SwingParams p;
  p.descent_speed = 0.0;
  EXPECT_THROW(SwingTrajectory{p}, InputError);
  p = SwingParams{};
  p.brake_length = 0.05;
  try {
    SwingTrajectory traj(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "swing.brake_length");
  }
}

TEST(Obstacles, SignedDistanceToABox) {
  const ObstacleBox b = boxFromTop(Vector3d(1, 2, 0.5), Vector3d(0.2, 0.1, 0.25),
                                   contact::rotationFromRpy(0, 0, M_PI / 2));
  // Rotated by 90° about z: x half-extent now along world y.
  EXPECT_NEAR(signedDistance(b, Vector3d(1, 2, 0.6)), 0.1, 1e-12);
  EXPECT_NEAR(signedDistance(b, Vector3d(1, 2.25, 0.4)), 0.05, 1e-12);
  EXPECT_NEAR(signedDistance(b, Vector3d(1.13, 2, 0.4)), 0.03, 1e-12);
  EXPECT_NEAR(signedDistance(b, Vector3d(1, 2, 0.45)), -0.05, 1e-12);
  EXPECT_NEAR(signedDistance(b, Vector3d(1.1 + 0.03, 2.2 + 0.04, 0.5)), 0.05, 1e-12);
  EXPECT_NEAR(signedDistance(groundBox(0.1), Vector3d(3, -4, 0.15)), 0.05, 1e-12);
}

}  // namespace
}  // namespace mocca::motion
