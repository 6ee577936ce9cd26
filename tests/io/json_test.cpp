#include "mocca/io/json.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "io/test_util.hpp"
#include "mocca/common/error.hpp"

namespace mocca::io {
namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(Json, NonFiniteRoundTrip) {
  json j;
  j["success"] = true;
  j["status"] = "ok";
  j["max_error_m"] = kInf;
  j["min_margin_m"] = -kInf;
  j["cop_error_m"] = kNan;
  j["solve_time_us"] = 12.5;
  j["nested"]["values_m"] = json::array({1.0, kNan, json::array({kInf})});
  j["vec_m"] = toJson(Eigen::Vector3d(1.0, kNan, -kInf));

  const auto dir = testing::freshDir("json");
  const auto path = dir / "metrics.json";
  writeJsonFile(path, j);
  const json back = readJsonFile(path);
  EXPECT_EQ(back["max_error_m"], "inf");
  EXPECT_EQ(back["min_margin_m"], "-inf");
  EXPECT_EQ(back["cop_error_m"], "nan");
  EXPECT_EQ(back["nested"]["values_m"][2][0], "inf");
  EXPECT_EQ(toDouble(back["max_error_m"]), kInf);
  EXPECT_EQ(toDouble(back["min_margin_m"]), -kInf);
  EXPECT_TRUE(std::isnan(toDouble(back["cop_error_m"])));
  EXPECT_EQ(toDouble(back["solve_time_us"]), 12.5);
  EXPECT_TRUE(std::isnan(toDouble(back["nested"]["values_m"][1])));
  const Eigen::VectorXd v = toVector(back["vec_m"]);
  ASSERT_EQ(v.size(), 3);
  EXPECT_EQ(v[0], 1.0);
  EXPECT_TRUE(std::isnan(v[1]));
  EXPECT_EQ(v[2], -kInf);
  EXPECT_TRUE(back["success"].get<bool>());
  EXPECT_THROW(toDouble(json("infinite")), std::invalid_argument);
  EXPECT_THROW(toDouble(json(nullptr)), std::invalid_argument);

  // The file itself is valid JSON without bare Infinity/NaN or null in their place.
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("null"), std::string::npos) << text;
  EXPECT_EQ(text.find("Infinity"), std::string::npos) << text;
}

TEST(Json, NumberOrFallsBackOnlyForAbsentValues) {
  const json j = {{"a_m", 1.5}, {"b_m", "inf"}, {"c_m", nullptr}, {"d", "text"}};
  EXPECT_EQ(numberOr(j, "a_m"), 1.5);
  EXPECT_EQ(numberOr(j, "b_m"), kInf);
  EXPECT_TRUE(std::isnan(numberOr(j, "c_m")));       // null: absent
  EXPECT_TRUE(std::isnan(numberOr(j, "missing")));   // no key
  EXPECT_EQ(numberOr(j, "missing", -1.0), -1.0);     // the given fallback
  EXPECT_TRUE(std::isnan(numberOr(json(), "a_m")));  // not an object
  EXPECT_TRUE(std::isnan(numberOr(json::array({1.0}), "a_m")));
  EXPECT_THROW(numberOr(j, "d"), std::invalid_argument);  // present but not a number
}

TEST(Json, AtomicWriteReplacesAndLeavesNoTemporary) {
  const auto dir = testing::freshDir("json");
  const auto path = dir / "metrics.json";
  writeJsonFile(path, json{{"success", false}, {"status", "first"}});
  writeJsonFile(path, json{{"success", true}, {"status", "second"}});
  EXPECT_EQ(readJsonFile(path)["status"], "second");
  const auto perms = std::filesystem::status(path).permissions();
  EXPECT_NE(perms & std::filesystem::perms::others_read, std::filesystem::perms::none);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "metrics.json");
  }
  EXPECT_EQ(files, 1);
}

TEST(Json, FailedWriteKeepsOldFile) {
  const auto dir = testing::freshDir("json");
  const auto path = dir / "metrics.json";
  writeJsonFile(path, json{{"success", true}, {"status", "kept"}});
  // A directory in the target's place: rename fails, the temporary file must be removed.
  const auto blocked = dir / "sub";
  std::filesystem::create_directories(blocked / "inner");
  EXPECT_THROW(writeJsonFile(blocked, json{{"a", 1}}), std::runtime_error);
  EXPECT_THROW(writeJsonFile(dir / "no" / "such" / "dir.json", json{{"a", 1}}), std::runtime_error);
  EXPECT_EQ(readJsonFile(path)["status"], "kept");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2);  // metrics.json and sub/
}

TEST(Json, ReadErrorsNameTheFile) {
  const auto dir = testing::freshDir("json");
  std::ofstream(dir / "bad.json") << "{\"a\": ";
  try {
    readJsonFile(dir / "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
  }
  EXPECT_THROW(readJsonFile(dir / "missing.json"), InputError);
}

TEST(Json, CheckMetrics) {
  EXPECT_TRUE(checkMetrics(json{{"success", true}, {"status", "ok"}, {"max_err_m", 1.0}}).empty());
  EXPECT_EQ(checkMetrics(json{{"status", "ok"}}).size(), 1u);
  EXPECT_EQ(checkMetrics(json{{"success", 1}, {"status", "ok"}}).size(), 1u);
  const auto problems =
      checkMetrics(json{{"success", true}, {"status", "ok"}, {"inner", {{"BadKey", 1}}}});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("inner.BadKey"), std::string::npos);
  EXPECT_FALSE(checkMetrics(json::array()).empty());
}

}  // namespace
}  // namespace mocca::io
