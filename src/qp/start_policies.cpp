// Cascade::solveStage() (cascade.hpp), the start policies of a level: its initial active set
// (the warm guess or the higher level's), the direct step and the dual start (docs/qp.md).
#include "cascade.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "householder.hpp"

namespace mocca::qp::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

// The level's start policies, in the order solveStage() tries them: one of the two guesses
// (the warm one or the higher level's), then the direct step, then the dual start. A policy that
// solves the level (status kOptimal) ends the loop.
const Cascade::LevelStart Cascade::kLevelStarts[] = {
    {"warm guess", &Cascade::warmGuessApplies, &Cascade::warmGuess},
    {"higher level's active set", &Cascade::higherLevelApplies, &Cascade::higherLevelGuess},
    {"direct step", &Cascade::directStepApplies, &Cascade::directStep},
    {"dual start", &Cascade::dualStartApplies, &Cascade::dualStart},
};

void Cascade::startStage(Stage& s) {
  s.dualIterations = 0;
  s.dualEligible = !s.warm && options.dualStart && !s.minNorm && !s.hasLinear && s.mEq > 0 &&
                   s.iMid == s.iEnd && s.iMid > 0;
  s.stepEnded = false;
  s.stepViolates = 0;
  z_.head(s.r).setZero();
  s.ldN = static_cast<int>(ws_.N.rows());
  s.status = SolveStatus::kMaxIterations;
  s.it = 0;
  s.lastReleased = -1;
  s.startViolated = false;
  s.nGuessed = 0;
  s.higherActive = 0;
  s.consistentGuess = s.warm && !fromSolution_ && consistent_[s.k] != 0;
}

bool Cascade::warmGuessApplies(Stage& s) { return s.warm; }

void Cascade::warmGuess(Stage& s) {
  // The previous solution's active set (warmStartFromSolution), or the level's own of the last
  // solve.
  for (int j = 0; j < s.iEnd; ++j) state_[j] = fromSolution_ ? lastActive_[j] : warm_[s.wOff + j];
  admitStartRows(s);
}

bool Cascade::higherLevelApplies(Stage& s) { return !s.warm; }

void Cascade::higherLevelGuess(Stage& s) {
  // The higher levels' rows keep the states the higher level's optimum left them in
  // (options.seedFromHigherLevel; else none), the level's own rows start free.
  for (int j = 0; j < s.iEnd; ++j) {
    if (j < s.iMid && state_[j] != kFree && fixed_[j] == kFree) ++s.higherActive;
    if (j >= s.iMid || !options.seedFromHigherLevel) state_[j] = kFree;
  }
  admitStartRows(s);
}

void Cascade::admitStartRows(Stage& stage) {
  const auto iMid = stage.iMid;
  const auto iEnd = stage.iEnd;
  auto& startViolated = stage.startViolated;
  const auto consistentGuess = stage.consistentGuess;
  auto& nGuessed = stage.nGuessed;
  // The guess loses the rows it cannot hold (constant, fixed by a higher level, at an infinite
  // bound); the level's rows that the start point violates must be soft-active. The guess of a
  // consistent level (see the direct step): its rows and sides, before the rows the start
  // violates are put in the objective.
  for (int j = 0; j < iEnd; ++j) {
    if (inert(j)) {
      state_[j] = kFree;
      continue;
    }
    if ((isUpper(state_[j]) && upper_[j] == kInf) || (isLower(state_[j]) && lower_[j] == -kInf))
      state_[j] = kFree;
    const RowState guessed = state_[j];
    if (j >= iMid) {
      const double c = rowValue_[j];
      if (aboveUpper(stage, j, c))
        state_[j] = kAtUpper, startViolated = true;
      else if (belowLower(stage, j, c))
        state_[j] = kAtLower, startViolated = true;
    }
    if (state_[j] != kFree && !ensureProjected(stage, j)) {  // fixed by higher levels
      state_[j] = kFree;
      continue;
    }
    if (consistentGuess && guessed != kFree) guessRow_[nGuessed++] = {j, guessed};
  }
}

bool Cascade::directStepApplies(Stage& s) {
  // A level whose equality rows are independent, with no linear term and an empty initial working
  // set (no guess, no row violated at the start), e.g. Newton–Euler first: its least-squares
  // optimum meets the rows exactly, and its least-norm step is z = Q [R⁻ᵀ Πᵀ d̂; 0] from the QR of
  // its unit-scaled rows, (B̂)ᵀ Π = Q R, which the elimination needs anyway. If that step blocks
  // on no inequality row (the ratio test below, as the iterations' first one would run it), it is
  // the level's optimum (objective zero, nothing active): no least-squares factorisation and no
  // iteration. Otherwise the iterations start from z = 0 as usual.
  // Dependent rows (rank ρ < their number): the weighted least squares in their row space,
  // z = Q [y; 0] with y = argmin ‖diag(σ) Π R(0:ρ, :)ᵀ y − d‖ (σᵢ the row's weight times its norm):
  // one QR of the mB × ρ matrix instead of the pivoted QR and RZ of the level's own, and the
  // rank is the one the elimination decides. When the step blocks, the QR is kept (eqQr_) for the
  // elimination. With inequality rows about, only levels with fewer rows than z has dimensions,
  // or that left freedom at the last solve, are tried: a level whose rows take all the freedom
  // needs no elimination, and its own least squares alone is cheaper.
  //
  // Started from the previous solution, a few guess rows (that solution's active set, usually
  // rows a lower level pushes against) may be in the working set: with independent rows, the
  // step then also puts them at their bounds, z = z₀ + Q [0; y₂] with y₂ the least-norm solution
  // of (W Q₂) y₂ = w − W z₀ in the rows' nullspace (Q₂ = Q's last r − ρ columns), the least-norm
  // z meeting both. If nothing blocks, the level's objective is zero there: its optimum, the
  // guess rows weakly active.
  //
  // A level whose last solve was consistent (consistentGuess) tries its own guess the same way
  // in the default warm start, whatever its start violates: guess rows that depend on the
  // others are left to them and must end within rowTol of their bound, and the step's end is
  // checked instead of its path (every other row inside its interval, those violated at the
  // start included): the objective is zero there and every higher row holds.
  auto& emptyStart = s.emptyStart;
  auto& nGuess = s.nGuess;
  emptyStart = !s.minNorm && !s.hasLinear && s.mEq > 0 &&
               (s.iEnd == 0 || s.mEq < s.r || leftFreedom_[s.k] != 0);
  nGuess = 0, s.nDepGuess = 0, s.guessRank = 0;
  s.forgetGuess = false;  // the direct step met a consistent level's guess, with freedom left
  if (emptyStart && s.consistentGuess) {
    nGuess = s.nGuessed;
  } else if (emptyStart) {
    for (int j = 0; j < s.iEnd; ++j)
      if (state_[j] != kFree) guessRow_[nGuess++] = {j, state_[j]};
    if (nGuess > 0 && !(fromSolution_ && !s.startViolated && nGuess <= kDirectGuess))
      emptyStart = false;
  }
  for (int g = 0; g < nGuess && emptyStart; ++g) guessStamp_[guessAt(g)] = stamp_;
  return emptyStart;
}

void Cascade::directStep(Stage& stage) {
  const auto r = stage.r;
  const auto iMid = stage.iMid;
  const auto iEnd = stage.iEnd;
  const auto mEq = stage.mEq;
  const auto ldN = stage.ldN;
  auto& status = stage.status;
  auto& it = stage.it;
  const auto nGuess = stage.nGuess;
  const auto& guessRank = stage.guessRank;
  auto& forgetGuess = stage.forgetGuess;
  int cols = 0;
  for (int i = 0; i < mEq; ++i) {
    const int e = eqRow_[i];
    scaledColumn(ws_.N, cols++, r, B_.row(i).head(r).transpose(), lsqTarget_[i],
                 1.0 / (sqrtWe[e] * aeNorm_[e]));
  }
  const int rhoE = pivotedQr(ws_.N.data(), ldN, r, cols, 0.0, options.rankTol, ws_.perm.data(),
                             ws_.tau.data(), columnNorms_.data());
  bool full = rhoE == cols;
  if (full) {
    step_.head(r).setZero();
    for (int c = 0; c < rhoE; ++c) step_[c] = directRhs_[ws_.perm[c]];
    solveUpperT(ws_.N.data(), ldN, rhoE, step_.data());
    applyQ(ws_.N.data(), ldN, r, rhoE, ws_.tau.data(), step_.data());
  } else if (rhoE > 0 && nGuess == 0) {
    double* M = lsqMatrix_.data();
    const int ldK = static_cast<int>(lsqMatrix_.rows());
    for (int c = 0; c < cols; ++c) {
      const int e = eqRow_[ws_.perm[c]];
      const double sigma = sqrtWe[e] * aeNorm_[e];
      const double* rc = ws_.N.data() + static_cast<long>(c) * ldN;  // R(:, c), upper part
      for (int q = 0; q < rhoE; ++q)
        M[c + static_cast<long>(q) * ldK] = q <= c ? sigma * rc[q] : 0.0;
      work_[c] = lsqTarget_[ws_.perm[c]];
    }
    const int rm = pivotedQr(M, ldK, cols, rhoE, 0.0, 0.0, rowOrder_.data(), rzTau_.data(),
                             columnNorms_.data());
    if (rm == rhoE) {
      applyQt(M, ldK, cols, rm, rzTau_.data(), work_.data());
      solveUpper(M, ldK, rm, work_.data());
      step_.head(r).setZero();
      for (int q = 0; q < rm; ++q) step_[rowOrder_[q]] = work_[q];
      applyQ(ws_.N.data(), ldN, r, rhoE, ws_.tau.data(), step_.data());
      full = true;
    }
  }
  // More guess rows than freedom (at most n columns fit in guessColumns_): the iterations instead.
  if (nGuess > r - rhoE) full = false;
  if (full && nGuess > 0) directStepToGuess(stage, rhoE);
  full = directStepEnds(stage, full);
  if (full) {
    // The guess rows are at their bounds, weakly active (held, for the level's own rows);
    // nothing else is.
    for (int j = 0; j < iEnd; ++j) state_[j] = kFree;
    for (int g = 0; g < nGuess; ++g) {
      const int j = guessAt(g);
      const int side = isUpper(guessRow_[g].side) ? 1 : -1;
      if (guessStamp_[j] != stamp_) {  // dependent: active if it ended at its bound
        const double bnd = side > 0 ? upper_[j] : lower_[j];
        if (std::abs(rowValue_[j] + rowChange_[j] - bnd) > rowTol(stage, j, bnd)) continue;
      }
      state_[j] = j >= iMid && options.holdSoftRows ? heldAtSide(side) : atSide(side);
    }
    forgetGuess = nGuess > 0 && rhoE + guessRank < r;
    z_.head(r) = step_.head(r);
    presetRank_ = rhoE;
    lsqRank_ = rhoE;
    status = SolveStatus::kOptimal;
    it = 1;
  } else {
    eqQr_.topLeftCorner(r, cols) = ws_.N.topLeftCorner(r, cols);
    eqTau_.head(rhoE) = ws_.tau.head(rhoE);
    savedRank_ = rhoE;
  }
}

void Cascade::directStepToGuess(Stage& stage, int rhoE) {
  const auto r = stage.r;
  const auto ldN = stage.ldN;
  const auto nGuess = stage.nGuess;
  auto& nDepGuess = stage.nDepGuess;
  auto& guessRank = stage.guessRank;
  const int keep = r - rhoE;
  // Qᵀ (W Z)ᵀ with W's rows unit-scaled, all columns at once (guessColumns_ is scratch here); its
  // rows ρ.. are G = (W Q₂)ᵀ.
  const int ldG = static_cast<int>(guessColumns_.rows());
  int nW = 0;
  for (int g = 0; g < nGuess; ++g) {
    const int j = guessAt(g);
    const double bnd = isUpper(guessRow_[g].side) ? upper_[j] : lower_[j];
    // CZt_ projected when the guess was taken.
    scaledColumn(guessColumns_, nW++, r, CZt_.col(j).head(r),
                 bnd - rowValue_[j] - CZt_.col(j).head(r).dot(step_.head(r)), 1.0 / czNorm_[j]);
  }
  applyQtToColumns(ws_.N.data(), ldN, r, rhoE, ws_.tau.data(), guessColumns_.data(), ldG, nW);
  double* G = guessColumns_.data() + rhoE;
  const int rw = deferredQr(G, ldG, keep, nW, options.rankTol, lsqPerm_.data(), lsqTau_.data());
  // Guess rows that depend on the others (the rw taken first are independent), e.g. a
  // wrench cone's rows at its vertex, are left to the others and checked at the end.
  nDepGuess = nW - rw;
  guessRank = rw;
  for (int c = rw; c < nW; ++c) guessStamp_[guessAt(lsqPerm_[c])] = -stamp_ - 1;
  stepQ2_.head(keep).setZero();
  for (int c = 0; c < rw; ++c) stepQ2_[c] = directRhs_[lsqPerm_[c]];
  solveUpperT(G, ldG, rw, stepQ2_.data());
  applyQ(G, ldG, keep, rw, lsqTau_.data(), stepQ2_.data());
  work_.head(rhoE).setZero();
  work_.segment(rhoE, keep) = stepQ2_.head(keep);
  applyQ(ws_.N.data(), ldN, r, rhoE, ws_.tau.data(), work_.data());
  step_.head(r) += work_.head(r);
}

bool Cascade::directStepEnds(Stage& stage, bool full) {
  const double pNorm = full ? step_.head(stage.r).cwiseAbs().maxCoeff() : 0.0;
  if (full && stage.iEnd > 0 && (pNorm > 0.0 || stage.startViolated || stage.nDepGuess > 0)) {
    const double pxNorm = rowMotion(stage.iEnd);
    if (stage.dualEligible && stage.nGuess == 0) {
      stage.stepEnded = true;
      for (int j = 0; j < stage.iEnd; ++j) {
        if (inert(j)) continue;
        const double end = rowValue_[j] + rowProducts_[j];
        stage.stepViolates += aboveUpper(stage, j, end) || belowLower(stage, j, end);
      }
    }
    for (int j = 0; j < stage.iEnd && full; ++j) {
      if (inert(j) || guessStamp_[j] == stamp_) continue;
      const double sj = rowProducts_[j];
      const double end = rowValue_[j] + sj;
      if (guessStamp_[j] == -stamp_ - 1) {  // a dependent guess row: met to rounding
        full = end <= upper_[j] + rowTol(stage, j, upper_[j]) &&
               end >= lower_[j] - rowTol(stage, j, lower_[j]);
        continue;
      }
      if (state_[j] != kFree) {  // outside its interval at the start: inside at the end
        full = end <= upper_[j] && end >= lower_[j];
        continue;
      }
      if (std::abs(sj) <= 1e-13 * ciNorm_[j] * pxNorm) continue;
      full = sj > 0.0 ? end <= upper_[j] : end >= lower_[j];
    }
    if (full) rowChange_.head(stage.iEnd) = rowProducts_.head(stage.iEnd);
  }
  return full;
}

bool Cascade::dualStartApplies(Stage& s) {
  // A cold level whose objective is its equality tasks alone, under the higher levels' rows,
  // starts from the active set of the same QP made strictly convex, min ½‖B z − d‖² + ½ε‖z‖²
  // (ε = DualStart::kRegularisation × the largest diagonal entry of BᵀB), solved by the
  // Goldfarb–Idnani dual method (dual_start.hpp). On the saturated bench hqp's momentum level it
  // takes as many iterations as the primal ones from the higher level's active set (77 for 31
  // active rows, 1.5–3.3 per row on seeds 1–5), each about 2.6 µs against 6.7, and leaves the
  // primal iterations one. The guess only decides where the primal iterations below start; they
  // make the point the level's exact optimum (ε does not enter it). If the dual solve stops short
  // (its own limit, half of maxIterations; rounding), the usual start is kept, with the primal
  // iterations' whole limit.
  //
  // It comes after the direct step, and only where many rows are likely to be active: more than
  // options.dualStartRows end outside their intervals at the direct step's end or, where that
  // step is not tried (a seeded start, or more rows than freedom), more than that many were
  // active at the higher level's optimum; never after a direct step that solved the level. With
  // fewer, the primal iterations add them for less than its set-up (projecting every row, BᵀB,
  // the dual solver's factorisation: ≈ 25–50 µs a level on bench hqp, whose balancing regime's
  // cold momentum and posture levels meet 0–4 rows; the saturated regime's momentum level
  // starts from 11–16 seeded rows and ends on ≈ 31).
  return s.dualEligible && s.status != SolveStatus::kOptimal &&
         (s.stepEnded ? s.stepViolates : s.higherActive) > options.dualStartRows;
}

void Cascade::dualStart(Stage& s) {
  const int r = s.r;
  dualStart_.clear(r);
  for (int j = 0; j < s.iMid; ++j) {
    if (inert(j) || (lower_[j] == -kInf && upper_[j] == kInf)) continue;
    if (!ensureProjected(s, j)) continue;
    dualStart_.addRow(j, CZt_.col(j).data(), rowValue_[j], lower_[j], upper_[j],
                      rowTol(s, j,
                             std::max(lower_[j] == -kInf ? 0.0 : std::abs(lower_[j]),
                                      upper_[j] == kInf ? 0.0 : std::abs(upper_[j]))));
  }
  const bool solved = dualStart_.solve(B_.data(), static_cast<int>(B_.rows()), s.mEq,
                                       lsqTarget_.data(), options.maxIterations / 2);
  s.dualIterations = dualStart_.iterations();
  if (!solved) return;
  for (int c = 0; c < dualStart_.numRows(); ++c) state_[dualStart_.row(c)] = kFree;
  // The rows it holds are the ones the level's least-norm preference pushes against, as a row
  // blocking a primal step is: remembered alike (see the next tick's guess, finishStage()).
  for (int a = 0; a < dualStart_.numActive(); ++a) {
    const int j = dualStart_.activeRow(a);
    state_[j] = atSide(dualStart_.activeSide(a));
    blockedRecently_[s.wOff + j] = kBlockMemory;
  }
}

}  // namespace mocca::qp::detail
