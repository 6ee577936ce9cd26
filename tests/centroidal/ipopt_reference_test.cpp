// The fast interior-point solver against Ipopt (exact Hessian, MUMPS) on the same problem from the
// same start: same optimum (cost, trajectory), and the same verdict on an infeasible plan.
#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "mocca/centroidal/solver.hpp"

namespace mocca::centroidal {
namespace {

void expectSameOptimum(const std::string& name) {
  SCOPED_TRACE(name);
  const testing::Case c = testing::shippedCase(name);
  const CentroidalProblem p(c.plan, c.params);
  const Eigen::VectorXd z0 = p.initialGuess();
  const SolverResult fast = solveInteriorPoint(p, z0);
  const SolverResult ipopt = solveIpopt(p, z0);
  ASSERT_EQ(fast.status, SolveStatus::kSolved);
  ASSERT_EQ(ipopt.status, SolveStatus::kSolved);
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
}

TEST(IpoptReference, SameOptimumOnJump) { expectSameOptimum("jump"); }
TEST(IpoptReference, SameOptimumOnHands) { expectSameOptimum("hands"); }
TEST(IpoptReference, SameOptimumOnSteppingStones) { expectSameOptimum("stepping-stones"); }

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
