#include "mocca/qp/hqp_solver.hpp"

#include <chrono>
#include <cmath>

#include "cascade.hpp"

namespace mocca::qp {

const char* toString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOptimal:
      return "optimal";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kUnbounded:
      return "unbounded";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kBadInput:
      return "bad_input";
  }
  return "unknown";
}

namespace {

InputCheck fail(int level, const char* field, int row, const char* what) {
  InputCheck c;
  c.ok = false;
  c.level = level;
  c.field = field;
  c.row = row;
  c.what = what;
  return c;
}

/// All entries finite: x·0 is 0 for a finite x and NaN otherwise, and the sum keeps a NaN
/// (vectorised, unlike a per-entry test).
bool allFiniteFast(const Eigen::MatrixXd& m) {
  return m.size() == 0 || (m.array() * 0.0).sum() == 0.0;
}

}  // namespace

InputCheck checkProblem(const HqpProblem& p) { return detail::checkProblem(p, true); }

InputCheck detail::checkProblem(const HqpProblem& p, bool matrixEntries) {
  if (p.n <= 0) return fail(-1, "n", -1, "the number of variables must be positive");
  for (int k = 0; k < static_cast<int>(p.levels.size()); ++k) {
    const HqpLevel& L = p.levels[k];
    const long mA = L.A.rows();
    const long mC = L.C.rows();
    if (mA > 0 && L.A.cols() != p.n) return fail(k, "A", -1, "A must have n columns");
    if (L.b.size() != mA) return fail(k, "b", -1, "b must have as many entries as A has rows");
    if (L.wA.size() != 0 && L.wA.size() != mA)
      return fail(k, "wA", -1, "wA must be empty or have as many entries as A has rows");
    if (mC > 0 && L.C.cols() != p.n) return fail(k, "C", -1, "C must have n columns");
    if (L.l.size() != mC || L.u.size() != mC)
      return fail(k, "l/u", -1, "l and u must have as many entries as C has rows");
    if (L.wC.size() != 0 && L.wC.size() != mC)
      return fail(k, "wC", -1, "wC must be empty or have as many entries as C has rows");
    // Whole-matrix checks first (contiguous); rows are scanned only to name the offending one.
    const bool aFinite = !matrixEntries || allFiniteFast(L.A);
    const bool cFinite = !matrixEntries || allFiniteFast(L.C);
    for (int i = 0; i < mA; ++i) {
      if (!aFinite && !L.A.row(i).allFinite())
        return fail(k, "A", i, "A has a NaN or infinite entry");
      if (!std::isfinite(L.b[i])) return fail(k, "b", i, "b has a NaN or infinite entry");
      if (L.wA.size() && !(std::isfinite(L.wA[i]) && L.wA[i] > 0.0))
        return fail(k, "wA", i, "weights must be finite and > 0");
    }
    for (int i = 0; i < mC; ++i) {
      if (!cFinite && !L.C.row(i).allFinite())
        return fail(k, "C", i, "C has a NaN or infinite entry");
      if (std::isnan(L.l[i]) || std::isnan(L.u[i])) return fail(k, "l/u", i, "a bound is NaN");
      if (L.l[i] > L.u[i]) return fail(k, "l/u", i, "lower bound above upper bound (l > u)");
      if (L.l[i] == INFINITY || L.u[i] == -INFINITY)
        return fail(k, "l/u", i, "l = +inf or u = -inf can never be met");
      if (L.wC.size() && !(std::isfinite(L.wC[i]) && L.wC[i] > 0.0))
        return fail(k, "wC", i, "weights must be finite and > 0");
    }
  }
  return InputCheck{};
}

HqpSolver::HqpSolver(int n, int maxLevels, int maxEqRows, int maxIneqRows, HqpOptions options)
    : cascade_(std::make_unique<detail::Cascade>(n, maxLevels, maxEqRows, maxIneqRows, options)) {
  cascade_->prepareResult(result_);
}

HqpSolver::~HqpSolver() = default;

HqpSolver::HqpSolver(HqpSolver&&) noexcept = default;
HqpSolver& HqpSolver::operator=(HqpSolver&&) noexcept = default;

const HqpOptions& HqpSolver::options() const { return cascade_->options; }
const Eigen::VectorXd& HqpSolver::startPoint() const { return cascade_->startPoint(); }
void HqpSolver::setOptions(const HqpOptions& options) { cascade_->options = options; }
void HqpSolver::resetWarmStart() { cascade_->resetWarm(); }

const HqpResult& HqpSolver::fail(const InputCheck& why, std::chrono::steady_clock::time_point t0) {
  result_.input = why;
  result_.numLevels = 0;
  result_.numIneqRows = 0;
  result_.status = SolveStatus::kBadInput;
  result_.x.setZero();
  result_.iterations = 0;
  for (LevelReport& r : result_.levels) r = LevelReport{};
  result_.minimalNorm = LevelReport{};
  result_.active.setZero();
  result_.lambda.setZero();
  result_.timeUs =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return result_;
}

const HqpResult& HqpSolver::solve(const HqpProblem& problem) {
  const auto t0 = std::chrono::steady_clock::now();
  detail::Cascade& c = *cascade_;
  // The matrices' entries are checked while they are staged (one pass); any failure is reported
  // by the full check, which names the first offending level, field and row.
  if (!detail::checkProblem(problem, false).ok) return fail(checkProblem(problem), t0);
  int mE = 0, mI = 0;
  for (const HqpLevel& L : problem.levels) {
    mE += static_cast<int>(L.A.rows());
    mI += static_cast<int>(L.C.rows());
  }
  InputCheck size;
  if (problem.n != c.n())
    size = InputCheck{false, -1, "n", -1, "n differs from the solver's size"};
  else if (static_cast<int>(problem.levels.size()) > c.maxLevels())
    size = InputCheck{false, -1, "levels", -1, "more levels than the solver's maximum"};
  else if (mE > c.maxEqRows())
    size = InputCheck{false, -1, "A", -1, "more equality rows than the solver's maximum"};
  else if (mI > c.maxIneqRows())
    size = InputCheck{false, -1, "C", -1, "more inequality rows than the solver's maximum"};
  if (!size.ok) {
    const InputCheck entries = checkProblem(problem);  // a bad entry is reported first
    return fail(entries.ok ? size : entries, t0);
  }

  // One pass over the levels; the staged buffers are all rewritten by the next call, so a
  // non-finite entry found on the way leaves nothing behind (run() is not reached).
  const int L = static_cast<int>(problem.levels.size());
  bool finite = true;
  int ie = 0, ii = 0;
  for (int k = 0; k < L; ++k) {
    const HqpLevel& lv = problem.levels[k];
    c.eqBegin[k] = ie;
    c.ineqBegin[k] = ii;
    const int mA = static_cast<int>(lv.A.rows());
    const int mC = static_cast<int>(lv.C.rows());
    finite &= c.stageEq(ie, lv.A);
    finite &= c.stageIneq(ii, lv.C);
    if (mA > 0) {
      c.be.segment(ie, mA) = lv.b;
      if (lv.wA.size())
        c.sqrtWe.segment(ie, mA) = lv.wA.cwiseSqrt();
      else
        c.sqrtWe.segment(ie, mA).setOnes();
    }
    if (mC > 0) {
      c.li.segment(ii, mC) = lv.l;
      c.ui.segment(ii, mC) = lv.u;
      if (lv.wC.size())
        c.wi.segment(ii, mC) = lv.wC;
      else
        c.wi.segment(ii, mC).setOnes();
    }
    ie += mA;
    ii += mC;
  }
  if (!finite) return fail(checkProblem(problem), t0);
  result_.input = InputCheck{};
  result_.numLevels = L;
  result_.numIneqRows = mI;
  c.numLevels = L;
  c.linearLevel = -1;
  c.eqBegin[L] = ie;
  c.ineqBegin[L] = ii;
  c.run(result_);
  result_.timeUs =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return result_;
}

}  // namespace mocca::qp
