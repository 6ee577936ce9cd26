#include "mocca/testing/fuzz.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "mocca/common/error.hpp"
#include "mocca/qp/hqp_solver.hpp"
#include "mocca/qpfile/hqp_file.hpp"
#include "mocca/testing/random_problems.hpp"
#include "mocca/testing/reference_cascade.hpp"

namespace mocca::qp {

namespace {

// A solver sized for the problem's levels and rows.
HqpSolver solverFor(const HqpProblem& p, const HqpOptions& options) {
  int mE = 0, mI = 0;
  for (const HqpLevel& L : p.levels) {
    mE += static_cast<int>(L.A.rows());
    mI += static_cast<int>(L.C.rows());
  }
  return HqpSolver(p.n, std::max<int>(1, static_cast<int>(p.levels.size())), mE, mI, options);
}

}  // namespace

nlohmann::json fuzzHierarchies(const FuzzOptions& a) {
  if (a.trials < 1 || a.ticks < 1 || a.oracleEvery < 1)
    throw InputError("", "--trials/--ticks/--oracle-every", "must be ≥ 1");
  if (a.maxVariables < 3 || a.maxLevels < 2)
    throw InputError("", "--max-variables/--max-levels", "must be ≥ 3 and ≥ 2");
  if (!a.failDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.failDir, ec);
    if (ec) throw InputError(a.failDir, "--fail-dir", "cannot create it: " + ec.message());
  }
  constexpr double kObjTol = 1e-8, kLexTol = 1e-7, kXTol = 1e-7;
  constexpr int kMaxSaved = 10;
  std::mt19937_64 rng(a.seed);
  long ticks = 0, wrong = 0, compared = 0, oracleFailures = 0, illConditioned = 0;
  double maxLex = 0.0, maxDiff = 0.0, maxLexIll = 0.0, maxDx = 0.0;
  nlohmann::json saved = nlohmann::json::array();
  // Shape, sparsity and options are drawn independently for each hierarchy.
  auto coin = [&rng](double p) { return std::bernoulli_distribution(p)(rng); };
  for (int trial = 0; trial < a.trials; ++trial) {
    const int n = std::uniform_int_distribution<int>(3, a.maxVariables)(rng);
    const int L = std::uniform_int_distribution<int>(2, a.maxLevels)(rng);
    HqpOptions o;
    o.holdSoftRows = coin(0.8);
    o.factorizationUpdates = coin(0.85);
    o.minimalNorm = coin(0.67);
    o.warmStartFromSolution = coin(0.5);
    o.dualStart = coin(0.75);
    HqpProblem p = degenerateHierarchy(rng, n, L, coin(0.5));
    const HqpProblem p0 = p;
    HqpSolver warm = solverFor(p, o);
    HqpOptions co = o;
    co.warmStart = false;
    HqpSolver cold = solverFor(p, co);
    const double speed = std::uniform_real_distribution<double>(0.02, 0.12)(rng);
    for (int t = 0; t < a.ticks; ++t) {
      for (int k = 0; k < L; ++k) {
        HqpLevel& lv = p.levels[k];
        for (Eigen::Index i = 0; i < lv.C.rows(); ++i) {
          const double sh = 0.5 * std::sin(speed * t + static_cast<double>(i + k));
          lv.u[i] = p0.levels[k].u[i] + sh;
          lv.l[i] = std::min(p0.levels[k].l[i] + sh, lv.u[i]);
        }
        for (Eigen::Index i = 0; i < lv.A.rows(); ++i)
          lv.b[i] = p0.levels[k].b[i] * std::cos(speed * t + 3.0 * static_cast<double>(i));
      }
      ++ticks;
      const HqpResult& rw = warm.solve(p);
      const Eigen::VectorXd xw = rw.x;
      const bool warmOk = rw.status == SolveStatus::kOptimal;
      const HqpResult& rc = cold.solve(p);
      std::string why;
      if (!warmOk || rc.status != SolveStatus::kOptimal) why = "not optimal";
      if (why.empty() && (!xw.allFinite() || !rc.x.allFinite())) why = "x not finite";
      // Comparisons are written !(e <= tol): a NaN fails them.
      for (int k = 0; k < L && why.empty(); ++k) {
        const double fw = levelObjective(p.levels[k], xw);
        const double fc = levelObjective(p.levels[k], rc.x);
        const double d = std::abs(fw - fc) / std::max(1.0, std::abs(fc));
        maxDiff = std::max(maxDiff, d);
        if (!(d <= kObjTol)) why = "warm and cold differ at level " + std::to_string(k + 1);
      }
      // After the least-norm stage x itself is unique.
      const double xScale = std::max(1.0, rc.x.lpNorm<Eigen::Infinity>());
      if (why.empty() && o.minimalNorm) {
        const double dx = (xw - rc.x).lpNorm<Eigen::Infinity>() / xScale;
        maxDx = std::max(maxDx, dx);
        if (!(dx <= kXTol)) why = "warm and cold least-norm x differ";
      }
      if (why.empty() && t % a.oracleEvery == a.oracleEvery - 1) {
        const ReferenceCascade ref = solveReferenceCascade(p);
        if (ref.status != SolveStatus::kOptimal) {
          ++oracleFailures;  // the reference's own dense QPs failed: a finding too
          why = std::string("reference cascade ") + toString(ref.status);
        } else {
          const double e = lexicographicError(p, rc.x, ref.objectives);
          // A reference optimum 1e3 times the generator's scale (rows, bounds and targets of
          // order 1) is that of an ill-conditioned hierarchy: there both cascades carry their
          // levels' rounding down at that size, and they are compared but not judged, unless
          // the solver's x is not of the reference's size (a step blown up by rounding; both
          // are least-norm points only with minimalNorm).
          const double refScale = std::max(1.0, ref.x.lpNorm<Eigen::Infinity>());
          if (o.minimalNorm && !(xScale <= 10.0 * refScale && refScale <= 10.0 * xScale)) {
            why = "x not of the reference cascade's size";
          } else if (refScale > 1e3) {
            ++illConditioned;
            maxLexIll = std::max(maxLexIll, e);
          } else {
            ++compared;
            maxLex = std::max(maxLex, e);
            if (!(e <= kLexTol)) why = "off the reference cascade";
          }
        }
      }
      if (why.empty()) continue;
      ++wrong;
      nlohmann::json w = {{"trial", trial}, {"tick", t}, {"why", why}};
      if (!a.failDir.empty() && static_cast<int>(saved.size()) < kMaxSaved) {
        const std::string f =
            a.failDir + "/fuzz-" + std::to_string(trial) + "-" + std::to_string(t) + ".json";
        writeHqpFile(f, p);
        w["file"] = f;
      }
      if (static_cast<int>(saved.size()) < kMaxSaved) saved.push_back(w);
    }
  }
  nlohmann::json j = {{"fuzz", "hqp"},
                      {"seed", a.seed},
                      {"trials", a.trials},
                      {"ticks", ticks},
                      {"wrong_ticks", wrong},
                      {"max_warm_cold_difference", maxDiff},
                      {"max_warm_cold_x_difference", maxDx},
                      {"oracle_compared", compared},
                      {"oracle_failures", oracleFailures},
                      {"max_lexicographic_error", maxLex},
                      {"ill_conditioned_compared", illConditioned},
                      {"ill_conditioned_max_lexicographic_error", maxLexIll},
                      {"first_wrong", saved}};
  return j;
}

}  // namespace mocca::qp
