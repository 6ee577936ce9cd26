// The fast interior-point solver against Ipopt (exact Hessian, MUMPS) on the same problem from the
// same start: same optimum (cost, trajectory), and the same verdict on an infeasible plan. The
// shipped plans are set up for their robot, so the hip-distance and vertical-acceleration rows are
// in the problem; on the jump both bind at the optimum.
#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "mocca/centroidal/solver.hpp"

namespace mocca::centroidal {
namespace {

// Rows of a kind (describeInequality prefix) active at z (within tol, problem units).
int activeRows(const CentroidalProblem& p, const Eigen::VectorXd& z, const std::string& kind,
               double tol = 1e-6) {
  Eigen::VectorXd g;
  p.inequalities(z, g);
  int n = 0;
  for (int i = 0; i < p.numInequalities(); ++i) {
    n += p.describeInequality(i).rfind(kind, 0) == 0 && g(i) > -tol;
  }
  return n;
}

void expectSameOptimum(const std::string& name, const testing::Case* given = nullptr) {
  SCOPED_TRACE(name);
  const testing::Case c = given ? *given : testing::shippedCase(name);
  const CentroidalProblem p(c.plan, c.params);
  const Eigen::VectorXd z0 = p.initialGuess();
  const SolverResult fast = solveInteriorPoint(p, z0);
  const SolverResult ipopt = solveIpopt(p, z0);
  ASSERT_EQ(fast.status, SolveStatus::kOptimal);
  ASSERT_EQ(ipopt.status, SolveStatus::kOptimal);
  EXPECT_NEAR(fast.cost, ipopt.cost, 1e-6 * std::abs(ipopt.cost));
  const MomentumTrajectory a = p.trajectory(fast.z), b = p.trajectory(ipopt.z);
  const double mg = c.params.mass * 9.81;
  for (int i = 0; i <= 100; ++i) {
    const double t = c.plan.duration * i / 100.0;
    EXPECT_LT((a.state(t).r - b.state(t).r).norm(), 1e-4) << t;
    EXPECT_LT((a.state(t).l - b.state(t).l).norm(), 1e-4 * mg) << t;
    EXPECT_LT((a.state(t).kappa - b.state(t).kappa).norm(), 1e-4 * mg) << t;
    for (std::size_t j = 0; j < a.phases().size(); ++j) {
      EXPECT_LT((a.wrench(static_cast<int>(j), t) - b.wrench(static_cast<int>(j), t)).norm(),
                1e-3 * mg)
          << a.phases()[j].name << " at " << t;
    }
  }
  // The fast solver is also faster, in iterations (a conservative check of the point of it).
  EXPECT_LT(fast.iterations, ipopt.iterations);
  if (name == "jump") {
    for (const SolverResult* r : {&fast, &ipopt}) {
      EXPECT_GT(activeRows(p, r->z, "hip distance"), 0);
      EXPECT_GT(activeRows(p, r->z, "vertical CoM acceleration"), 0);
    }
  }
}

TEST(IpoptReference, SameOptimumOnJump) { expectSameOptimum("jump"); }
TEST(IpoptReference, SameOptimumOnHands) { expectSameOptimum("hands"); }
TEST(IpoptReference, SameOptimumOnSteppingStones) { expectSameOptimum("stepping-stones"); }

// Re-planning from a pushed state held by a penalty (x_0 free, no initial-state rows).
TEST(IpoptReference, SameOptimumFromAPenalisedPushedState) {
  testing::Case c = testing::shippedCase("stepping-stones");
  MomentumState x;
  x.r = *c.plan.initial_com + Eigen::Vector3d(0.02, -0.01, 0.0);
  x.l = c.params.mass * Eigen::Vector3d(0.1, 0.3, -0.1);
  c.params.initial.state = x;
  c.params.initial.soft = true;
  expectSameOptimum("stepping-stones, pushed", &c);
}

TEST(IpoptReference, BothReportTheInfeasiblePlan) {
  const testing::Case c = testing::yamlCase(testing::kInfeasiblePlan);
  const CentroidalProblem p(c.plan, c.params);
  const SolverResult fast = solveInteriorPoint(p, p.initialGuess());
  const SolverResult ipopt = solveIpopt(p, p.initialGuess());
  EXPECT_EQ(fast.status, SolveStatus::kInfeasible);
  EXPECT_EQ(ipopt.status, SolveStatus::kInfeasible);
  EXPECT_GT(fast.primal_residual, 1e-3);
  EXPECT_GT(ipopt.primal_residual, 1e-3);
}

}  // namespace
}  // namespace mocca::centroidal
