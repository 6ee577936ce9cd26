#include "mocca/contact/contact_plan.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "mocca/common/error.hpp"

namespace mocca::contact {
namespace {

const char* kPlan = R"(
mass_kg: 75.0
duration_s: 3.0
effectors:
  - name: left_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0.0, end_s: 1.0, position_m: [0, 0.1, 0]}
      - {start_s: 1.5, end_s: 3.0, position_m: [0.3, 0.1, 0.05], rpy_rad: [0.1, -0.2, 0.3]}
  - name: right_hand
    type: point
    friction: 0.5
    contacts:
      - {start_s: 0.5, end_s: 2.0, position_m: [0.5, -0.3, 1.0], quaternion_wxyz: [0.7071067811865476, 0, 0.7071067811865476, 0]}
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

// Expects an InputError whose field contains `field` and message contains `what`.
void expectError(const std::string& text, const std::string& field, const std::string& what) {
  try {
    parseContactPlan(text, "plan.yaml");
    FAIL() << "no error for " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "plan.yaml");
    EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(ContactPlan, ParsesAllFields) {
  const ContactPlan p = parseContactPlan(kPlan, "plan.yaml");
  EXPECT_DOUBLE_EQ(p.duration, 3.0);
  ASSERT_TRUE(p.mass.has_value());
  EXPECT_DOUBLE_EQ(*p.mass, 75.0);
  ASSERT_EQ(p.effectors.size(), 2u);
  EXPECT_EQ(p.numContacts(), 3);
  const Contact& c = p.effectors[0].contacts[1];
  EXPECT_DOUBLE_EQ(c.t_start, 1.5);
  EXPECT_EQ(c.surface.p_WC, Eigen::Vector3d(0.3, 0.1, 0.05));
  EXPECT_EQ(c.surface.half_extents, Eigen::Vector2d(0.11, 0.06));
  EXPECT_EQ(c.surface.type, ContactType::kSurface);
  // R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_LT((c.surface.R_WC - R).norm(), 1e-12);
  const Contact& h = p.effectors[1].contacts[0];
  EXPECT_EQ(h.surface.type, ContactType::kPoint);
  EXPECT_DOUBLE_EQ(h.surface.friction, 0.5);
  // 90 deg about y: the contact normal (z) points along world +x.
  EXPECT_LT((h.surface.R_WC.col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
}

TEST(ContactPlan, RejectsInvalidPlansNamingEffectorAndIndex) {
  expectError(replaced(kPlan, "{start_s: 1.5, end_s: 3.0", "{start_s: 0.8, end_s: 3.0"),
              "effectors[0] (left_foot).contacts[1].start_s", "overlaps");
  expectError(replaced(kPlan, "{start_s: 0.5, end_s: 2.0", "{start_s: 0.5, end_s: 3.5"),
              "effectors[1] (right_hand).contacts[0].end_s", "horizon");
  expectError(replaced(kPlan, "{start_s: 0.0, end_s: 1.0", "{start_s: 1.0, end_s: 1.0"),
              "effectors[0] (left_foot).contacts[0].end_s", "after start_s");
  expectError(replaced(kPlan, "{start_s: 0.0, end_s: 1.0", "{start_s: -0.5, end_s: 1.0"),
              "effectors[0] (left_foot).contacts[0].start_s", "-0.5");
  expectError(replaced(kPlan, "half_extents_m: [0.11, 0.06]", "half_extents_m: [0.11, -0.06]"),
              "effectors[0] (left_foot).contacts[0].half_extents_m", "positive");
  expectError(replaced(kPlan, "friction: 0.5", "friction: 0"),
              "effectors[1] (right_hand).contacts[0].friction", "> 0");
  expectError(replaced(kPlan, "[0.7071067811865476, 0, 0.7071067811865476, 0]", "[1, 0, 1, 0]"),
              "effectors[1] (right_hand).contacts[0].quaternion_wxyz", "unit quaternion");
  expectError(replaced(kPlan, "type: point", "type: knee"), "effectors[1] (right_hand).type",
              "knee");
  expectError(replaced(kPlan, "duration_s: 3.0", "duration_s: -1"), "duration_s", "positive");
  expectError(replaced(kPlan, "position_m: [0, 0.1, 0]", "position_m: [0, 0.1]"),
              "effectors[0] (left_foot).contacts[0].position_m", "3 numbers");
  expectError(replaced(kPlan, "position_m: [0, 0.1, 0]", "position_m: [0, x, 0]"),
              "effectors[0] (left_foot).contacts[0].position_m[1]", "'x'");
  expectError(replaced(kPlan, "mass_kg: 75.0", "mass_kg: 0"), "mass_kg", "> 0");
}

TEST(ContactPlan, RejectsUnknownAndMissingKeys) {
  expectError(replaced(kPlan, "duration_s: 3.0", "duration_s: 3.0\nhorizon: 2"), "horizon",
              "unknown key");
  expectError(replaced(kPlan, "friction: 0.7", "friction: 0.7\n    colour: red"),
              "effectors[0].colour", "unknown key");
  expectError(replaced(kPlan, "{start_s: 0.0, end_s: 1.0,", "{start_s: 0.0, end_s: 1.0, z: 1,"),
              "effectors[0] (left_foot).contacts[0].z", "unknown key");
  expectError(replaced(kPlan, "{start_s: 0.0, end_s: 1.0, position_m: [0, 0.1, 0]}",
                       "{start_s: 0.0, position_m: [0, 0.1, 0]}"),
              "effectors[0] (left_foot).contacts[0].end_s", "missing");
  expectError("duration_s: 1.0\n", "effectors", "missing");
  expectError("duration_s: [1.0\n", "", "malformed YAML");
}

TEST(ContactPlan, ValidatesPlansBuiltInCode) {
  ContactPlan p = parseContactPlan(kPlan, "plan.yaml");
  p.effectors[0].contacts[0].surface.R_WC *= 2.0;
  EXPECT_THROW(validate(p), InputError);
  p = parseContactPlan(kPlan, "plan.yaml");
  p.effectors[1].name = "left_foot";
  EXPECT_THROW(validate(p), InputError);
}

TEST(ContactPlan, ShippedPlansLoadAndNameTheirRobot) {
  const std::filesystem::path dir = std::filesystem::path(MOCCA_SOURCE_DIR) / "plans";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const ContactPlan p = loadContactPlan(entry.path());
    ASSERT_TRUE(p.robot.has_value());
    EXPECT_TRUE(std::filesystem::exists(*p.robot)) << p.robot->string();
    EXPECT_GE(p.numContacts(), 3);
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(ContactPlan, ReportsAMissingFile) {
  EXPECT_THROW(loadContactPlan("/nonexistent/plan.yaml"), InputError);
}

}  // namespace
}  // namespace mocca::contact
