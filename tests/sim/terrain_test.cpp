// Terrain from a contact plan: the stepping-stones plan's contacts each on their stone's top face,
// 3 cm inside it, the stones reaching below the ground with the plan's friction in the compiled
// model; ground contacts without stones; coinciding contacts sharing one; conflicts and overlaps
// as input errors; a foot on a tilted stone senses it, with the stone's friction acting.

#include <gtest/gtest.h>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/contact/contact_plan.hpp"
#include "mocca/sim/terrain.hpp"
#include "mocca/sim/world.hpp"
#include "support/robots.hpp"

namespace {

using mocca::contact::ContactPlan;
using mocca::contact::ContactSurface;
using mocca::sim::StoneSpec;
using mocca::sim::stonesFromPlan;

// The 8 corners of a stone's box, in the world.
std::vector<Eigen::Vector3d> corners(const StoneSpec& s) {
  const Eigen::Matrix3d R = mocca::sim::rotationFromRpy(s.rpy);
  const Eigen::Vector3d c = s.top_center - R.col(2) * s.half_extents.z();
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
    out.push_back(c + R * sign.cwiseProduct(s.half_extents));
  }
  return out;
}

// A plan with one surface effector and the given contacts (one second each).
ContactPlan planWith(const std::vector<ContactSurface>& surfaces) {
  ContactPlan plan;
  plan.file = "test-plan.yaml";
  plan.effectors.push_back({"left_foot", mocca::contact::ContactType::kSurface, {}});
  double t = 0.0;
  for (const auto& s : surfaces) {
    plan.effectors[0].contacts.push_back({t, t + 1.0, s});
    t += 2.0;
  }
  plan.duration = t;
  return plan;
}

ContactSurface surface(const Eigen::Vector3d& p, const Eigen::Vector3d& rpy, double mu = 0.7) {
  ContactSurface s;
  s.p_WC = p;
  s.R_WC = mocca::sim::rotationFromRpy(rpy);
  s.half_extents = Eigen::Vector2d(0.11, 0.06);
  s.friction = mu;
  return s;
}

TEST(Terrain, SteppingStonesPlanContactsLieOnTheirStones) {
  const ContactPlan plan =
      mocca::contact::loadContactPlan(mocca::sourceDir() / "plans/stepping-stones.yaml");
  const std::vector<StoneSpec> stones = stonesFromPlan(plan);
  ASSERT_EQ(stones.size(), 8u);  // 10 contacts, the two initial ones on the ground
  int on_stones = 0;
  for (const auto& e : plan.effectors) {
    for (const auto& c : e.contacts) {
      const auto& s = c.surface;
      if (mocca::sim::onGround(s, 0.0)) continue;
      ++on_stones;
      const StoneSpec* stone = nullptr;
      for (const auto& st : stones) {
        if ((st.top_center - s.p_WC).norm() < 1e-3) stone = &st;
      }
      ASSERT_NE(stone, nullptr) << e.name << " at " << s.p_WC.transpose();
      const Eigen::Matrix3d R = mocca::sim::rotationFromRpy(stone->rpy);
      EXPECT_LT((R - s.R_WC).norm(), 1e-9);
      for (int i = 0; i < 4; ++i) {
        // Each sole corner, in the stone's top-face frame: on the face within 1 mm, at least 3 cm
        // inside its edges.
        const Eigen::Vector3d corner =
            s.p_WC + s.R_WC * Eigen::Vector3d((i & 1 ? 1 : -1) * s.half_extents.x(),
                                              (i & 2 ? 1 : -1) * s.half_extents.y(), 0.0);
        const Eigen::Vector3d local = R.transpose() * (corner - stone->top_center);
        EXPECT_LT(std::abs(local.z()), 1e-3);
        EXPECT_GE(stone->half_extents.x() - std::abs(local.x()), 0.03 - 1e-12);
        EXPECT_GE(stone->half_extents.y() - std::abs(local.y()), 0.03 - 1e-12);
      }
      // The stone's bottom face: below the ground at every corner (the four lowest box corners
      // are the bottom face's; all eight checked against the top face's height).
      int below = 0;
      for (const auto& p : corners(*stone)) below += p.z() < -0.05 + 1e-9;
      EXPECT_EQ(below, 4) << e.name;
      ASSERT_TRUE(stone->friction.has_value());
      EXPECT_EQ(*stone->friction, s.friction);
    }
  }
  EXPECT_EQ(on_stones, 8);

  // Compiled into a world: each stone geom is where the spec says, with the plan's friction
  // (0.7, the world's default being 1) and the priority that makes it the contact's.
  const auto desc = mocca::robot::loadRobotDescription(mocca::test::robotYaml("humanoid"));
  mocca::sim::WorldSpec spec;
  spec.stones = stones;
  const auto m = mocca::sim::World::compileModel(desc, spec, 0.0);
  for (std::size_t k = 0; k < stones.size(); ++k) {
    const int g = mj_name2id(m.get(), mjOBJ_GEOM, ("mocca_stone_" + std::to_string(k)).c_str());
    ASSERT_GE(g, 0);
    EXPECT_DOUBLE_EQ(m->geom_friction[3 * g], 0.7);
    EXPECT_EQ(m->geom_priority[g], 1);
    const Eigen::Quaterniond q(m->geom_quat[4 * g], m->geom_quat[4 * g + 1],
                               m->geom_quat[4 * g + 2], m->geom_quat[4 * g + 3]);
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d top =
        Eigen::Map<const Eigen::Vector3d>(m->geom_pos + 3 * g) + R.col(2) * m->geom_size[3 * g + 2];
    EXPECT_LT((top - stones[k].top_center).norm(), 1e-9);
    EXPECT_LT((R - mocca::sim::rotationFromRpy(stones[k].rpy)).norm(), 1e-9);
  }
  const int ground = mj_name2id(m.get(), mjOBJ_GEOM, "mocca_ground");
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * ground], 1.0);
}

TEST(Terrain, StoneDepthReachesBelowTheGroundForAnyTilt) {
  // A steep (55°) stone high above a raised ground: its bottom face's highest corner is exactly
  // depth_below_ground below the ground.
  mocca::sim::TerrainOptions o;
  o.ground_height = 0.2;
  o.depth_below_ground = 0.1;
  const auto stones = stonesFromPlan(planWith({surface({0, 0, 0.5}, {0.6, -0.8, 0.3})}), o);
  ASSERT_EQ(stones.size(), 1u);
  std::vector<double> z;
  for (const auto& p : corners(stones[0])) z.push_back(p.z());
  std::sort(z.begin(), z.end());
  EXPECT_NEAR(z[3], 0.2 - 0.1, 1e-12);  // the highest of the four bottom corners
  EXPECT_GT(z[4], 0.2);                 // the top face's corners above the ground
}

TEST(Terrain, GroundContactsNeedNoStoneAndRepeatedContactsShareOne) {
  const auto plan = planWith({surface({0, 0, 0}, {0, 0, 0.4}),      // on the ground, turned
                              surface({0.5, 0, 0.1}, {0.1, 0, 0}),  // a stone
                              surface({1.5, 0, 0}, {0, 0.2, 0}),    // tilted at ground height
                              surface({0.5, 0, 0.1}, {0.1, 0, 0})});
  auto bigger = plan;
  bigger.effectors[0].contacts[3].surface.half_extents = Eigen::Vector2d(0.15, 0.05);
  const auto stones = stonesFromPlan(bigger, {});
  ASSERT_EQ(stones.size(), 2u);
  EXPECT_LT((stones[0].top_center - Eigen::Vector3d(0.5, 0, 0.1)).norm(), 1e-12);
  EXPECT_NEAR(stones[0].half_extents.x(), 0.15 + 0.03, 1e-12);  // the larger sole's
  EXPECT_NEAR(stones[0].half_extents.y(), 0.06 + 0.03, 1e-12);
  EXPECT_LT((stones[1].top_center - Eigen::Vector3d(1.5, 0, 0)).norm(), 1e-12);
  mocca::sim::TerrainOptions wide;
  wide.margin = 0.05;
  EXPECT_NEAR(stonesFromPlan(plan, wide)[0].half_extents.y(), 0.06 + 0.05, 1e-12);
}

void expectInputError(const ContactPlan& plan, const std::vector<std::string>& parts) {
  try {
    stonesFromPlan(plan);
    FAIL() << "no error";
  } catch (const mocca::InputError& e) {
    for (const auto& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
    }
  }
}

TEST(Terrain, ConflictsAndOverlapsAreInputErrors) {
  // The same stone stepped on with another friction.
  expectInputError(
      planWith({surface({0.5, 0, 0.1}, {0, 0, 0}, 0.7), surface({0.5, 0, 0.1}, {0, 0, 0}, 0.5)}),
      {"test-plan.yaml", "effectors[0].contacts[1]", "friction 0.5"});
  // Two stones 0.2 m apart at different heights: the higher one covers part of the lower one's
  // sole area (each is 0.28 m long).
  expectInputError(planWith({surface({0.5, 0, 0.1}, {0, 0, 0}), surface({0.7, 0, 0.2}, {0, 0, 0})}),
                   {"effectors[0].contacts[", "overlap"});
  // A stone next to a ground contact, reaching into the space above its sole.
  expectInputError(planWith({surface({0, 0, 0}, {0, 0, 0}), surface({0.25, 0, 0.1}, {0, 0, 0})}),
                   {"effectors[0].contacts[1]", "effectors[0].contacts[0]", "on the ground"});
  // Below the ground; too steep.
  expectInputError(planWith({surface({0.5, 0, -0.1}, {0, 0, 0})}), {"below the ground"});
  expectInputError(planWith({surface({0.5, 0, 0.1}, {1.5, 0, 0})}), {"too steep"});
  // Stones far enough apart are fine, however deep they reach.
  EXPECT_EQ(stonesFromPlan(planWith({surface({0.5, 0, 0.1}, {0, 0.3, 0}),
                                     surface({0.9, 0, 0.2}, {0, -0.3, 0})}))
                .size(),
            2u);
}

TEST(Terrain, RpyFromRotationInvertsRotationFromRpy) {
  for (const Eigen::Vector3d& rpy :
       {Eigen::Vector3d(0.3, -0.2, 1.0), Eigen::Vector3d(-1, 1.2, -3), Eigen::Vector3d(0, 0, 0)}) {
    EXPECT_LT((mocca::sim::rpyFromRotation(mocca::sim::rotationFromRpy(rpy)) - rpy).norm(), 1e-12);
  }
}

TEST(Terrain, FootOnATiltedStoneSensesItWithTheStonesFriction) {
  const auto model = mocca::robot::RobotModel::fromYaml(mocca::test::robotYaml("humanoid"));
  const Eigen::Vector3d rpy(0.2, -0.15, 0.1);
  const ContactSurface target = surface({0.4, 0.3, 0.15}, rpy, 0.6);
  mocca::sim::WorldSpec spec;
  spec.stones = stonesFromPlan(planWith({target}));
  mocca::sim::World world(model, spec);
  // Move the whole robot (nominal posture) rigidly so that its left sole lies on the stone's top
  // face, 1 mm into it.
  const auto& sole = world.foot(0);
  const Eigen::Matrix3d R = target.R_WC * sole.R_WS.transpose();
  const Eigen::Vector3d p_target = target.p_WC - target.R_WC.col(2) * 1e-3;
  Eigen::VectorXd q = model.nominalConfiguration();
  const Eigen::Vector3d p_base = q.head<3>();
  q.head<3>() = p_target + R * (p_base - sole.p_WS);
  const Eigen::Quaterniond q_base(q[3], q[4], q[5], q[6]);
  const Eigen::Quaterniond q_new(R * q_base.toRotationMatrix());
  q.segment<4>(3) << q_new.w(), q_new.x(), q_new.y(), q_new.z();
  world.reset(q, Eigen::VectorXd::Zero(model.nv()));
  ASSERT_LT((world.foot(0).p_WS - p_target).norm(), 1e-9);
  EXPECT_GE(world.foot(0).contacts, 3);
  EXPECT_EQ(world.foot(1).contacts, 0);  // the right foot in the air, off the stone
  EXPECT_EQ(world.otherContacts(), 0);
  EXPECT_EQ(world.sensors().feet[0].contacts, world.foot(0).contacts);
  // The contacts carry the stone's friction (0.6, below the sole geom's 1).
  const mjData* d = world.mjData_();
  for (int c = 0; c < d->ncon; ++c) EXPECT_DOUBLE_EQ(d->contact[c].friction[0], 0.6);
  // Pressed into the stone, the sole is pushed out along its normal.
  world.step(Eigen::VectorXd::Zero(model.na()));
  EXPECT_GT(world.sensors().feet[0].wrench_S[2], 0.0);
}

}  // namespace
