// `mocca qp solve FILE`: solve a saved hierarchy and print the solution, status and per-level
// report. `mocca qp fuzz`: warm against cold solves and the reference cascade on random
// degenerate hierarchies. `mocca bench hqp`: cold and warm solve times on the TALOS-sized
// hierarchy (bench JSON).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_timing.hpp"
#include "commands.hpp"
#include "mocca/common/error.hpp"
#include "mocca/io/json.hpp"
#include "mocca/qp/hqp_solver.hpp"
#include "mocca/qpfile/hqp_file.hpp"
#include "mocca/testing/fuzz.hpp"
#include "mocca/testing/random_problems.hpp"
#include "mocca/testing/reference_cascade.hpp"

namespace mocca::cli {

namespace {

struct SolveArgs {
  std::string file;
  bool json = false;
  bool reference = false;
};

// A solver sized for the problem's levels and rows.
qp::HqpSolver solverFor(const qp::HqpProblem& p, const qp::HqpOptions& options = {}) {
  int mE = 0, mI = 0;
  for (const qp::HqpLevel& L : p.levels) {
    mE += static_cast<int>(L.A.rows());
    mI += static_cast<int>(L.C.rows());
  }
  return qp::HqpSolver(p.n, std::max<int>(1, static_cast<int>(p.levels.size())), mE, mI, options);
}

int runSolve(const SolveArgs& a) {
  const qp::HqpProblem p = qp::readHqpFile(a.file);
  qp::HqpSolver solver = solverFor(p);
  const qp::HqpResult& r = solver.solve(p);
  if (r.status == qp::SolveStatus::kBadInput) {
    const std::string where = r.input.level >= 0
                                  ? "levels[" + std::to_string(r.input.level) + "]." + r.input.field
                                  : std::string(r.input.field);
    throw InputError(a.file,
                     where + (r.input.row >= 0 ? "[" + std::to_string(r.input.row) + "]" : ""),
                     std::string("bad_input: ") + r.input.what);
  }
  double lexError = -1.0;
  if (a.reference) {
    const qp::ReferenceCascade ref = qp::solveReferenceCascade(p);
    lexError = qp::lexicographicError(p, r.x, ref.objectives);
  }
  if (a.json) {
    nlohmann::json j;
    j["status"] = qp::toString(r.status);
    j["success"] = r.status == qp::SolveStatus::kOptimal;
    j["iterations"] = r.iterations;
    j["time_us"] = r.timeUs;
    j["x"] = io::toJson(r.x);
    nlohmann::json levels = nlohmann::json::array();
    for (int k = 0; k < r.numLevels; ++k) {
      const qp::LevelReport& L = r.levels[k];
      levels.push_back({{"name", p.levels[k].name},
                        {"freedom", L.freedom},
                        {"rank", L.rank},
                        {"residual_norm", io::toJson(L.residualNorm)},
                        {"slack_norm", io::toJson(L.slackNorm)},
                        {"iterations", L.iterations},
                        {"active_constraints", L.activeConstraints},
                        {"skipped", L.skipped},
                        {"time_us", L.timeUs}});
    }
    j["levels"] = levels;
    if (lexError >= 0.0) j["lexicographic_error"] = lexError;
    std::printf("%s\n", io::encodeNonFinite(j).dump(2).c_str());
  } else {
    std::printf("status: %s\niterations: %d\ntime_us: %.1f\n", qp::toString(r.status), r.iterations,
                r.timeUs);
    std::printf("%-5s %-20s %7s %5s %13s %13s %5s %6s %8s\n", "level", "name", "freedom", "rank",
                "residual", "slack", "iter", "active", "time_us");
    for (int k = 0; k < r.numLevels; ++k) {
      const qp::LevelReport& L = r.levels[k];
      std::printf("%-5d %-20s %7d %5d %13.6e %13.6e %5d %6d %8.1f%s\n", k + 1,
                  p.levels[k].name.c_str(), L.freedom, L.rank, L.residualNorm, L.slackNorm,
                  L.iterations, L.activeConstraints, L.timeUs, L.skipped ? "  (skipped)" : "");
    }
    if (lexError >= 0.0) std::printf("lexicographic_error: %.3e\n", lexError);
    std::printf("x:");
    for (Eigen::Index i = 0; i < r.x.size(); ++i) std::printf(" %.17g", r.x[i]);
    std::printf("\n");
  }
  return r.status == qp::SolveStatus::kOptimal ? 0 : 1;
}

struct BenchArgs {
  unsigned long seed = 1;
  int cold = 200;
  int ticks = 1000;
  int oracleEvery = 10;
};

nlohmann::json stats(std::vector<double> t, double iterations) {
  const double n = static_cast<double>(t.size());
  nlohmann::json j = timingCase(std::move(t));
  j["mean_iterations"] = iterations / n;
  return j;
}

// What every regime's run adds to: the largest lexicographic error, and whether all were optimal.
struct BenchRun {
  double lexError = 0.0;
  bool allOptimal = true;
};

// One regime of the generator: `cold` solves from scratch, then a drifting sequence solved warm
// with `options`, into j["cases"][coldName / warmName] and j[levelsKey] (per level, warm).
// coldName nullptr: the cold problems are drawn (same warm sequence) but not solved.
void benchRegime(const BenchArgs& a, qp::TalosLikeGenerator::Regime regime,
                 const qp::HqpOptions& options, const char* coldName, const char* warmName,
                 const char* levelsKey, nlohmann::json& j, BenchRun& run) {
  int levels, eqRows, ineqRows;
  qp::TalosLikeGenerator::shape(levels, eqRows, ineqRows);
  qp::HqpSolver solver(qp::TalosLikeGenerator::kN, levels, eqRows, ineqRows, options);
  qp::TalosLikeGenerator gen(a.seed, regime);
  qp::HqpProblem p;
  auto check = [&](const qp::HqpResult& r) {
    const qp::ReferenceCascade ref = qp::solveReferenceCascade(p);
    run.lexError = std::max(run.lexError, qp::lexicographicError(p, r.x, ref.objectives));
  };
  std::vector<double> coldT, warmT;
  double coldIt = 0, warmIt = 0;
  // Per level (and the final least-norm stage): times and iterations of the warm sequence.
  std::vector<std::vector<double>> levelT(levels + 1);
  std::vector<double> levelIt(levels + 1, 0.0);
  for (int i = 0; i < a.cold; ++i) {
    gen.sample(p);
    if (!coldName) continue;  // the same warm sequence as the regime's other case, unsolved
    solver.resetWarmStart();
    const qp::HqpResult& r = solver.solve(p);
    coldT.push_back(r.timeUs);
    coldIt += r.iterations;
    run.allOptimal = run.allOptimal && r.status == qp::SolveStatus::kOptimal;
    if (i % a.oracleEvery == 0) check(r);
  }
  gen.sample(p);
  solver.resetWarmStart();
  solver.solve(p);
  for (int t = 0; t < a.ticks; ++t) {
    gen.drift(p);
    const qp::HqpResult& r = solver.solve(p);
    warmT.push_back(r.timeUs);
    warmIt += r.iterations;
    for (int k = 0; k <= levels; ++k) {
      const qp::LevelReport& L = k < levels ? r.levels[k] : r.minimalNorm;
      levelT[k].push_back(L.timeUs);
      levelIt[k] += L.iterations;
    }
    run.allOptimal = run.allOptimal && r.status == qp::SolveStatus::kOptimal;
    if (t % (a.oracleEvery * 5) == 0) check(r);
  }
  if (coldName) j["cases"][coldName] = stats(coldT, coldIt);
  j["cases"][warmName] = stats(warmT, warmIt);
  nlohmann::json perLevel = nlohmann::json::array();
  for (int k = 0; k <= levels; ++k) {
    nlohmann::json e = stats(levelT[k], levelIt[k]);
    e["level"] = k < levels ? p.levels[k].name : std::string("minimal norm");
    perLevel.push_back(e);
  }
  j[levelsKey] = perLevel;
}

int runBench(const BenchArgs& a) {
  if (a.cold < 1 || a.ticks < 1 || a.oracleEvery < 1)
    throw InputError("", "--cold/--ticks/--oracle-every", "must be ≥ 1");
  using Regime = qp::TalosLikeGenerator::Regime;
  nlohmann::json j;
  j["benchmark"] = "hqp";
  BenchRun run;
  // `cold` / `warm`: the balancing regime, a robot on one foot with the controller's physics
  // (docs/qp.md, "Benchmark"); also warm from the solution, as the whole-body controller solves.
  benchRegime(a, Regime::kBalancing, {}, "cold", "warm", "warm_levels", j, run);
  qp::HqpOptions fromSolution;
  fromSolution.warmStartFromSolution = true;
  benchRegime(a, Regime::kBalancing, fromSolution, nullptr, "warm_from_solution",
              "warm_from_solution_levels", j, run);
  // The saturated regime, the bench of sessions 1–10 (its targets cannot be met within the
  // limits; about 32 rows active at the momentum level): a stress case.
  benchRegime(a, Regime::kSaturated, {}, "cold_saturated", "warm_saturated",
              "warm_saturated_levels", j, run);
  j["max_lexicographic_error"] = run.lexError;
  std::printf("%s\n", io::encodeNonFinite(j).dump(2).c_str());
  return run.allOptimal ? 0 : 1;
}

// `mocca qp fuzz`: the fuzzer is a test fixture (mocca/testing/fuzz.hpp); the CLI prints its
// report and exits 1 if a tick was wrong.
int runFuzz(const qp::FuzzOptions& a) {
  const nlohmann::json j = qp::fuzzHierarchies(a);
  std::printf("%s\n", io::encodeNonFinite(j).dump(2).c_str());
  return j["wrong_ticks"].get<long>() == 0 ? 0 : 1;
}

}  // namespace

void registerQp(CLI::App& app, Action& selected) {
  CLI::App* qpCmd = app.add_subcommand("qp", "Quadratic programs and hierarchies");
  qpCmd->require_subcommand(1);
  auto args = std::make_shared<SolveArgs>();
  CLI::App* solve = qpCmd->add_subcommand(
      "solve",
      "Solve a hierarchy file (docs/hqp-problem-file.md); prints x, status, per-level report");
  solve->add_option("FILE", args->file, "HQP problem file (JSON)")->required();
  solve->add_flag("--json", args->json, "print the result as JSON");
  solve->add_flag("--reference", args->reference,
                  "also solve the slow reference cascade and print the lexicographic error");
  solve->callback([&selected, args] { selected = [args] { return runSolve(*args); }; });

  auto fargs = std::make_shared<qp::FuzzOptions>();
  CLI::App* fuzz = qpCmd->add_subcommand(
      "fuzz",
      "Warm against cold solves and the reference cascade on random degenerate hierarchies; "
      "exit code 1 if any tick is wrong");
  fuzz->add_option("--seed", fargs->seed, "random seed")->capture_default_str();
  fuzz->add_option("--trials", fargs->trials, "number of random hierarchies")
      ->capture_default_str();
  fuzz->add_option("--ticks", fargs->ticks, "drifting ticks per hierarchy")->capture_default_str();
  fuzz->add_option("--oracle-every", fargs->oracleEvery,
                   "compare every k-th tick's cold solve with the reference cascade")
      ->capture_default_str();
  fuzz->add_option("--max-variables", fargs->maxVariables, "hierarchies of 3 … N variables")
      ->capture_default_str();
  fuzz->add_option("--max-levels", fargs->maxLevels, "hierarchies of 2 … L levels")
      ->capture_default_str();
  fuzz->add_option("--fail-dir", fargs->failDir,
                   "write the first wrong ticks' problems here (hierarchy files)");
  fuzz->callback([&selected, fargs] { selected = [fargs] { return runFuzz(*fargs); }; });
}

void registerBenchHqp(CLI::App& bench, Action& selected) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = bench.add_subcommand(
      "hqp", "Hierarchical QP on a TALOS-sized inverse-dynamics hierarchy: cold and warm solves");
  cmd->add_option("--seed", args->seed, "random seed of the problems")->capture_default_str();
  cmd->add_option("--cold", args->cold, "number of cold solves")->capture_default_str();
  cmd->add_option("--ticks", args->ticks, "length of the warm sequence")->capture_default_str();
  cmd->add_option("--oracle-every", args->oracleEvery,
                  "check every k-th cold solve (5k-th warm) against the reference cascade")
      ->capture_default_str();
  cmd->callback([&selected, args] { selected = [args] { return runBench(*args); }; });
}

}  // namespace mocca::cli
