// The HQP problem file: round trip (including ±inf), the shipped example, and clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mocca/common/error.hpp"
#include "mocca/qp/hqp_solver.hpp"
#include "mocca/qpfile/hqp_file.hpp"
#include "mocca/testing/random_problems.hpp"

namespace mocca::qp {
namespace {

std::filesystem::path tempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("mocca_hqp_file_test_" + name);
}

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(HqpFile, RoundTripIsExact) {
  qp::TalosLikeGenerator gen(2, qp::TalosLikeGenerator::Regime::kSaturated);
  qp::HqpProblem p;
  gen.sample(p);
  p.levels[2].wA = Eigen::VectorXd::LinSpaced(12, 0.5, 3.0);
  const auto path = tempFile("roundtrip.json");
  writeHqpFile(path, p);
  const qp::HqpProblem q = readHqpFile(path);
  ASSERT_EQ(q.n, p.n);
  ASSERT_EQ(q.levels.size(), p.levels.size());
  for (size_t k = 0; k < p.levels.size(); ++k) {
    EXPECT_EQ(q.levels[k].name, p.levels[k].name);
    // nlohmann writes doubles with round-trip precision: bit-exact.
    EXPECT_EQ(q.levels[k].A, p.levels[k].A);
    EXPECT_EQ(q.levels[k].b, p.levels[k].b);
    EXPECT_EQ(q.levels[k].wA, p.levels[k].wA);
    EXPECT_EQ(q.levels[k].C, p.levels[k].C);
    EXPECT_EQ(q.levels[k].l, p.levels[k].l);  // includes −inf entries
    EXPECT_EQ(q.levels[k].u, p.levels[k].u);
  }
  // The same solution from the file as from memory.
  qp::HqpSolver a(p.n, 5, 68, 86), b(p.n, 5, 68, 86);
  EXPECT_EQ(a.solve(p).x, b.solve(q).x);
  std::filesystem::remove(path);
}

TEST(HqpFile, ShippedExampleSolves) {
  const qp::HqpProblem p = readHqpFile(MOCCA_SOURCE_DIR "/examples/hqp/two_tasks.json");
  ASSERT_EQ(p.levels.size(), 3u);
  qp::HqpSolver s(3, 3, 3, 2);
  const qp::HqpResult& r = s.solve(p);
  ASSERT_EQ(r.status, qp::SolveStatus::kOptimal);
  // Level 2 reaches x2 = −9 but only x1 = 1 (limit); x2 + x3 ≥ −1 then forces x3 ≥ 8, so the
  // posture task x3 = 0.5 ends at x3 = 8. Rounding-level tolerance.
  EXPECT_NEAR(r.x[0], 1.0, 1e-14);
  EXPECT_NEAR(r.x[1], -9.0, 1e-14);
  EXPECT_NEAR(r.x[2], 8.0, 1e-14);
  EXPECT_NEAR(r.levels[1].residualNorm, 4.0, 1e-14);
}

struct BadCase {
  const char* text;
  const char* field;  // expected in the message
};

TEST(HqpFile, BadFilesNameTheFieldAndValue) {
  const BadCase cases[] = {
      {R"({"format": "mocca-hqp", "version": 1, "n": 2, "levels": [], "extra": 1})", "extra"},
      {R"({"format": "other", "version": 1, "n": 2, "levels": []})", "format"},
      {R"({"format": "mocca-hqp", "version": 2, "n": 2, "levels": []})", "version"},
      {R"({"format": "mocca-hqp", "version": 1, "n": -3, "levels": []})", "n"},
      {R"({"format": "mocca-hqp", "version": 1, "n": 2, "levels": [{"equalities": {"A": [[1, 2, 3]], "b": [1]}}]})",
       "levels[0].equalities.A[0]"},
      {R"({"format": "mocca-hqp", "version": 1, "n": 2, "levels": [{"equalities": {"A": [[1, 2]], "b": [1, 2]}}]})",
       "levels[0].equalities.b"},
      {R"({"format": "mocca-hqp", "version": 1, "n": 2, "levels": [{"inequalities": {"C": [[1, "x"]]}}]})",
       "levels[0].inequalities.C[0][1]"},
      {R"({"format": "mocca-hqp", "version": 1, "n": 2, "levels": [{"tasks": []}]})",
       "levels[0].tasks"},
      {R"({"format": "mocca-hqp", "version": 1, "n": 2, "levels": [{"equalities": {"A": [[1, 0]]}}]})",
       "levels[0].equalities"},
      {R"({"format": "mocca-hqp", "version": 1, "n": 2, "levels": [)", ""},
  };
  int i = 0;
  for (const BadCase& c : cases) {
    const auto path = tempFile("bad" + std::to_string(i++) + ".json");
    writeText(path, c.text);
    try {
      readHqpFile(path);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path.string());
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
  }
  EXPECT_THROW(readHqpFile(tempFile("does_not_exist.json")), InputError);
}

TEST(HqpFile, NonFiniteValuesLoadAndTheSolverRejectsThem) {
  const auto path = tempFile("nan.json");
  writeText(path, R"({"format": "mocca-hqp", "version": 1, "n": 2, "levels": [
      {"equalities": {"A": [[1, "nan"]], "b": [1]}}]})");
  const qp::HqpProblem p = readHqpFile(path);
  EXPECT_TRUE(std::isnan(p.levels[0].A(0, 1)));
  qp::HqpSolver s(2, 1, 1, 0);
  EXPECT_EQ(s.solve(p).status, qp::SolveStatus::kBadInput);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mocca::qp
