// The cascade's start policies (docs/qp.md: the direct step, the dual start, the crash start,
// the warm starts) on small hand-made hierarchies whose optimum is known in closed form: each
// policy is taken where it should be (the level's report and HqpResult::start say so) and
// reaches the same optimum as the solve without it.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>

#include "mocca/qp/hqp_solver.hpp"

namespace {

using mocca::qp::HqpLevel;
using mocca::qp::HqpOptions;
using mocca::qp::HqpProblem;
using mocca::qp::HqpResult;
using mocca::qp::HqpSolver;
using mocca::qp::SolveStatus;
using mocca::qp::StartPoint;

constexpr double kInf = std::numeric_limits<double>::infinity();

HqpLevel equalities(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  HqpLevel level;
  level.A = A;
  level.b = b;
  level.C.resize(0, A.cols());
  return level;
}

HqpLevel inequalities(const Eigen::MatrixXd& C, const Eigen::VectorXd& l,
                      const Eigen::VectorXd& u) {
  HqpLevel level;
  level.A.resize(0, C.cols());
  level.C = C;
  level.l = l;
  level.u = u;
  return level;
}

// Level 1: x₀ + x₁ = 2, x₂ = 1, with the inequality x₀ ≤ bound.
HqpProblem directStepProblem(double bound) {
  HqpProblem p;
  p.n = 4;
  HqpLevel level = equalities((Eigen::MatrixXd(2, 4) << 1, 1, 0, 0, 0, 0, 1, 0).finished(),
                              Eigen::Vector2d(2.0, 1.0));
  level.C = (Eigen::MatrixXd(1, 4) << 1, 0, 0, 0).finished();
  level.l = Eigen::VectorXd::Constant(1, -kInf);
  level.u = Eigen::VectorXd::Constant(1, bound);
  p.levels.push_back(level);
  return p;
}

TEST(StartPolicies, TheDirectStepSolvesALevelItsRowsMeetWithoutIterating) {
  HqpSolver solver(4, 1, 2, 1);
  const HqpResult& free = solver.solve(directStepProblem(5.0));
  ASSERT_EQ(free.status, SolveStatus::kOptimal);
  EXPECT_EQ(free.levels[0].iterations, 1);  // the direct step alone
  EXPECT_EQ(free.levels[0].rank, 2);
  EXPECT_LE((free.x - Eigen::Vector4d(1, 1, 1, 0)).cwiseAbs().maxCoeff(), 1e-14);  // least norm

  HqpSolver blocked(4, 1, 2, 1);
  const HqpResult& r = blocked.solve(directStepProblem(0.5));  // the step crosses x₀ ≤ 0.5
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_GT(r.levels[0].iterations, 1);
  EXPECT_LE((r.x - Eigen::Vector4d(0.5, 1.5, 1, 0)).cwiseAbs().maxCoeff(), 1e-12);
}

// Level 1: x ≤ −1 row by row (12 rows); level 2: x = 0. Every row of level 1 is active at level
// 2's optimum x = −1.
HqpProblem manyActiveRows() {
  const int n = 12;
  HqpProblem p;
  p.n = n;
  p.levels.push_back(inequalities(Eigen::MatrixXd::Identity(n, n),
                                  Eigen::VectorXd::Constant(n, -kInf),
                                  Eigen::VectorXd::Constant(n, -1.0)));
  p.levels.push_back(equalities(Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n)));
  return p;
}

TEST(StartPolicies, TheDualStartTakesALevelThatMeetsManyRows) {
  const HqpProblem p = manyActiveRows();
  HqpSolver dual(12, 2, 12, 12);
  const HqpResult& r = dual.solve(p);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_GT(r.levels[1].dualIterations, 0);
  EXPECT_EQ(r.levels[1].activeConstraints, 12);
  EXPECT_LE((r.x + Eigen::VectorXd::Ones(12)).cwiseAbs().maxCoeff(), 1e-12);

  HqpOptions off;
  off.dualStart = false;
  HqpSolver primal(12, 2, 12, 12, off);
  const HqpResult& q = primal.solve(p);
  ASSERT_EQ(q.status, SolveStatus::kOptimal);
  EXPECT_EQ(q.levels[1].dualIterations, 0);
  EXPECT_LE((q.x + Eigen::VectorXd::Ones(12)).cwiseAbs().maxCoeff(), 1e-12);

  HqpOptions few;  // more rows than the level meets are needed for the dual start
  few.dualStartRows = 12;
  HqpSolver gated(12, 2, 12, 12, few);
  EXPECT_EQ(gated.solve(p).levels[1].dualIterations, 0);
}

// Level 1: x₀ ≥ 1 (violated at x = 0); level 2: x₀ = 3, x₁ = 0, met at the crash point (3, 0).
HqpProblem crashProblem() {
  HqpProblem p;
  p.n = 2;
  p.levels.push_back(inequalities((Eigen::MatrixXd(1, 2) << 1, 0).finished(),
                                  Eigen::VectorXd::Constant(1, 1.0),
                                  Eigen::VectorXd::Constant(1, kInf)));
  p.levels.push_back(equalities(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d(3.0, 0.0)));
  return p;
}

TEST(StartPolicies, TheCrashStartBeginsAtTheTasksLeastSquaresPointWhereItHelps) {
  HqpSolver crash(2, 2, 2, 1);
  const HqpResult& r = crash.solve(crashProblem());
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_EQ(r.start, StartPoint::kCrash);
  EXPECT_LE((crash.startPoint() - Eigen::Vector2d(3.0, 0.0)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LE((r.x - Eigen::Vector2d(3.0, 0.0)).cwiseAbs().maxCoeff(), 1e-12);

  HqpOptions off;
  off.crashStart = false;
  HqpSolver zero(2, 2, 2, 1, off);
  const HqpResult& q = zero.solve(crashProblem());
  EXPECT_EQ(q.start, StartPoint::kZero);
  EXPECT_LE((q.x - Eigen::Vector2d(3.0, 0.0)).cwiseAbs().maxCoeff(), 1e-12);

  // Where x = 0 meets every row there is nothing to gain: the cascade starts at 0.
  HqpProblem met = crashProblem();
  met.levels[0].l[0] = -1.0;
  HqpSolver none(2, 2, 2, 1);
  EXPECT_EQ(none.solve(met).start, StartPoint::kZero);
}

TEST(StartPolicies, WarmStartsReachTheColdOptimumInOneIterationALevel) {
  const HqpProblem p = manyActiveRows();
  HqpSolver solver(12, 2, 12, 12);
  const Eigen::VectorXd cold = solver.solve(p).x;
  const HqpResult& warm = solver.solve(p);  // the levels' own active sets
  ASSERT_EQ(warm.status, SolveStatus::kOptimal);
  EXPECT_LE(warm.levels[1].iterations, 1);
  EXPECT_EQ(warm.levels[1].dualIterations, 0);
  EXPECT_LE((warm.x - cold).cwiseAbs().maxCoeff(), 1e-14);

  HqpOptions fromSolution;
  fromSolution.warmStartFromSolution = true;
  HqpSolver again(12, 2, 12, 12, fromSolution);
  again.solve(p);
  const HqpResult& r = again.solve(p);
  EXPECT_EQ(r.start, StartPoint::kPreviousSolution);
  EXPECT_LE(r.iterations, 2);
  EXPECT_LE((r.x - cold).cwiseAbs().maxCoeff(), 1e-14);
}

}  // namespace
