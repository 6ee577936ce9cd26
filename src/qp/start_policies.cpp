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

void Cascade::seedActiveSet(Stage& stage) {
  const auto iMid = stage.iMid;
  const auto iEnd = stage.iEnd;
  const auto wOff = stage.wOff;
  const auto warm = stage.warm;
  auto& startViolated = stage.startViolated;
  auto& consistentGuess = stage.consistentGuess;
  auto& nGuessed = stage.nGuessed;
  auto& higherActive = stage.higherActive;
  const auto k = stage.k;
  // Initial active sets: the warm guess (or the higher level's active set), then the rows that the
  // start point violates must be soft-active.
  startViolated = false;  // a row of this level is outside its interval at the start
  // The guess of a consistent level (see the direct step below): its rows and sides, before the
  // rows the start violates are put in the objective.
  consistentGuess = warm && !fromSolution_ && consistent_[k] != 0;
  nGuessed = 0;
  higherActive = 0;  // rows active at the higher level's optimum (a cold level's seeds)
  for (int j = 0; j < iEnd; ++j) {
    if (!warm && j < iMid && state_[j] != 0 && fixed_[j] == 0) ++higherActive;
    if (warm) state_[j] = fromSolution_ ? lastActive_[j] : warm_[wOff + j];
    if (!warm && (j >= iMid || !options.seedFromHigherLevel)) state_[j] = kFree;
    if (ciNorm_[j] == 0.0 || fixed_[j] != 0) {
      state_[j] = kFree;
      continue;
    }
    if ((state_[j] > 0 && hi_[j] == kInf) || (state_[j] < 0 && lo_[j] == -kInf)) state_[j] = kFree;
    const RowState guessed = state_[j];
    if (j >= iMid) {
      const double c = rowValue_[j];
      if (c > hi_[j] + rowTol(stage, j, hi_[j]))
        state_[j] = kAtUpper, startViolated = true;
      else if (c < lo_[j] - rowTol(stage, j, lo_[j]))
        state_[j] = kAtLower, startViolated = true;
    }
    if (state_[j] != 0 && !ensureProjected(stage, j)) {  // fixed by higher levels
      state_[j] = kFree;
      continue;
    }
    if (consistentGuess && guessed != 0) guessRow_[nGuessed++] = guessCode(j, guessed);
  }
}

void Cascade::directStep(Stage& stage) {
  const auto r = stage.r;
  const auto iMid = stage.iMid;
  const auto iEnd = stage.iEnd;
  const auto mEq = stage.mEq;
  const auto hasLinear = stage.hasLinear;
  const auto warm = stage.warm;
  const auto startViolated = stage.startViolated;
  const auto consistentGuess = stage.consistentGuess;
  const auto nGuessed = stage.nGuessed;
  auto& dualIterations = stage.dualIterations;
  auto& dualEligible = stage.dualEligible;
  auto& stepEnded = stage.stepEnded;
  auto& stepViolates = stage.stepViolates;
  auto& ldN = stage.ldN;
  auto& status = stage.status;
  auto& it = stage.it;
  auto& lastReleased = stage.lastReleased;
  auto& emptyStart = stage.emptyStart;
  auto& nGuess = stage.nGuess;
  auto& nDepGuess = stage.nDepGuess;
  auto& guessRank = stage.guessRank;
  auto& forgetGuess = stage.forgetGuess;
  const auto k = stage.k;
  const auto minNorm = stage.minNorm;
  dualIterations = 0;
  dualEligible =
      !warm && options.dualStart && !minNorm && !hasLinear && mEq > 0 && iMid == iEnd && iMid > 0;
  stepEnded = false;  // the direct step was computed and its end checked on every row
  stepViolates = 0;   // rows outside their intervals at its end
  z_.head(r).setZero();
  ldN = static_cast<int>(ws_.N.rows());
  status = SolveStatus::kMaxIterations;
  it = 0;
  lastReleased = -1;  // the row the last multiplier check released (see the ratio test)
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
  emptyStart = !minNorm && !hasLinear && mEq > 0 && (iEnd == 0 || mEq < r || leftFreedom_[k] != 0);
  nGuess = 0, nDepGuess = 0, guessRank = 0;
  forgetGuess = false;  // the direct step met a consistent level's guess, with freedom left
  if (emptyStart && consistentGuess) {
    nGuess = nGuessed;
  } else if (emptyStart) {
    for (int j = 0; j < iEnd; ++j)
      if (state_[j] != 0) guessRow_[nGuess++] = guessCode(j, state_[j]);
    if (nGuess > 0 && !(fromSolution_ && !startViolated && nGuess <= kDirectGuess))
      emptyStart = false;
  }
  for (int g = 0; g < nGuess && emptyStart; ++g) guessStamp_[guessAt(g)] = stamp_;
  if (!emptyStart) return;
  int cols = 0;
  for (int i = 0; i < mEq; ++i) {
    const int e = eqRow_[i];
    const double scale = 1.0 / (sqrtWe[e] * aeNorm_[e]);
    ws_.N.col(cols).head(r) = B_.row(i).head(r).transpose() * scale;
    directRhs_[cols] = lsqTarget_[i] * scale;
    ++cols;
  }
  const int rhoE = pivotedQr(ws_.N.data(), ldN, r, cols, 0.0, options.rankTol, ws_.perm.data(),
                             ws_.tau.data(), norm2_.data());
  bool full = rhoE == cols;
  if (full) {
    step_.head(r).setZero();
    for (int c = 0; c < rhoE; ++c) step_[c] = directRhs_[ws_.perm[c]];
    solveUpperT(ws_.N.data(), ldN, rhoE, step_.data());
    applyQ(ws_.N.data(), ldN, r, rhoE, ws_.tau.data(), step_.data());
  } else if (rhoE > 0 && nGuess == 0) {
    double* M = K_.data();
    const int ldK = static_cast<int>(K_.rows());
    for (int c = 0; c < cols; ++c) {
      const int e = eqRow_[ws_.perm[c]];
      const double sigma = sqrtWe[e] * aeNorm_[e];
      const double* rc = ws_.N.data() + static_cast<long>(c) * ldN;  // R(:, c), upper part
      for (int q = 0; q < rhoE; ++q)
        M[c + static_cast<long>(q) * ldK] = q <= c ? sigma * rc[q] : 0.0;
      work_[c] = lsqTarget_[ws_.perm[c]];
    }
    const int rm =
        pivotedQr(M, ldK, cols, rhoE, 0.0, 0.0, rowOrder_.data(), tauZ_.data(), norm2_.data());
    if (rm == rhoE) {
      applyQt(M, ldK, cols, rm, tauZ_.data(), work_.data());
      solveUpper(M, ldK, rm, work_.data());
      step_.head(r).setZero();
      for (int q = 0; q < rm; ++q) step_[rowOrder_[q]] = work_[q];
      applyQ(ws_.N.data(), ldN, r, rhoE, ws_.tau.data(), step_.data());
      full = true;
    }
  }
  // More guess rows than freedom (at most n columns fit in Yw_): the iterations instead.
  if (nGuess > r - rhoE) full = false;
  if (full && nGuess > 0) directStepToGuess(stage, rhoE);
  full = directStepEnds(stage, full);
  if (full) {
    // The guess rows are at their bounds, weakly active (held, for the level's own rows);
    // nothing else is.
    for (int j = 0; j < iEnd; ++j) state_[j] = kFree;
    for (int g = 0; g < nGuess; ++g) {
      const int j = guessAt(g);
      const signed char side = guessRow_[g] > 0 ? 1 : -1;
      if (guessStamp_[j] != stamp_) {  // dependent: active if it ended at its bound
        const double bnd = side > 0 ? hi_[j] : lo_[j];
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
  // Qᵀ (W Z)ᵀ with W's rows unit-scaled, all columns at once (Yw_ is scratch here); its
  // rows ρ.. are G = (W Q₂)ᵀ.
  const int ldG = static_cast<int>(Yw_.rows());
  int nW = 0;
  for (int g = 0; g < nGuess; ++g) {
    const int j = guessAt(g);
    const double sc = 1.0 / czNorm_[j];
    Yw_.col(nW).head(r) = CZt_.col(j).head(r) * sc;  // projected when the guess was taken
    const double bnd = guessRow_[g] > 0 ? hi_[j] : lo_[j];
    directRhs_[nW] = (bnd - rowValue_[j] - CZt_.col(j).head(r).dot(step_.head(r))) * sc;
    ++nW;
  }
  applyQtToColumns(ws_.N.data(), ldN, r, rhoE, ws_.tau.data(), Yw_.data(), ldG, nW);
  double* G = Yw_.data() + rhoE;
  const int rw = deferredQr(G, ldG, keep, nW, options.rankTol, permK_.data(), tauK_.data());
  // Guess rows that depend on the others (the rw taken first are independent), e.g. a
  // wrench cone's rows at its vertex, are left to the others and checked at the end.
  nDepGuess = nW - rw;
  guessRank = rw;
  for (int c = rw; c < nW; ++c) guessStamp_[guessAt(permK_[c])] = -stamp_ - 1;
  stepQ2_.head(keep).setZero();
  for (int c = 0; c < rw; ++c) stepQ2_[c] = directRhs_[permK_[c]];
  solveUpperT(G, ldG, rw, stepQ2_.data());
  applyQ(G, ldG, keep, rw, tauK_.data(), stepQ2_.data());
  work_.head(rhoE).setZero();
  work_.segment(rhoE, keep) = stepQ2_.head(keep);
  applyQ(ws_.N.data(), ldN, r, rhoE, ws_.tau.data(), work_.data());
  step_.head(r) += work_.head(r);
}

bool Cascade::directStepEnds(Stage& stage, bool full) {
  const auto r = stage.r;
  const auto iEnd = stage.iEnd;
  const auto startViolated = stage.startViolated;
  const auto dualEligible = stage.dualEligible;
  auto& stepEnded = stage.stepEnded;
  auto& stepViolates = stage.stepViolates;
  const auto nGuess = stage.nGuess;
  auto& nDepGuess = stage.nDepGuess;
  const double pNorm = full ? step_.head(r).cwiseAbs().maxCoeff() : 0.0;
  if (full && iEnd > 0 && (pNorm > 0.0 || startViolated || nDepGuess > 0)) {
    const double pxNorm = rowMotion(iEnd);
    if (dualEligible && nGuess == 0) {
      stepEnded = true;
      for (int j = 0; j < iEnd; ++j) {
        if (fixed_[j] != 0 || ciNorm_[j] == 0.0) continue;
        const double end = rowValue_[j] + rowProducts_[j];
        stepViolates +=
            end > hi_[j] + rowTol(stage, j, hi_[j]) || end < lo_[j] - rowTol(stage, j, lo_[j]);
      }
    }
    for (int j = 0; j < iEnd && full; ++j) {
      if (fixed_[j] != 0 || ciNorm_[j] == 0.0 || guessStamp_[j] == stamp_) continue;
      const double sj = rowProducts_[j];
      const double end = rowValue_[j] + sj;
      if (guessStamp_[j] == -stamp_ - 1) {  // a dependent guess row: met to rounding
        full = end <= hi_[j] + rowTol(stage, j, hi_[j]) && end >= lo_[j] - rowTol(stage, j, lo_[j]);
        continue;
      }
      if (state_[j] != 0) {  // outside its interval at the start: inside at the end
        full = end <= hi_[j] && end >= lo_[j];
        continue;
      }
      if (std::abs(sj) <= 1e-13 * ciNorm_[j] * pxNorm) continue;
      full = sj > 0.0 ? end <= hi_[j] : end >= lo_[j];
    }
    if (full) rowChange_.head(iEnd) = rowProducts_.head(iEnd);
  }
  return full;
}

void Cascade::dualStart(Stage& stage) {
  const auto r = stage.r;
  const auto iMid = stage.iMid;
  const auto mEq = stage.mEq;
  const auto wOff = stage.wOff;
  const auto higherActive = stage.higherActive;
  auto& dualIterations = stage.dualIterations;
  const auto dualEligible = stage.dualEligible;
  auto& stepEnded = stage.stepEnded;
  auto& stepViolates = stage.stepViolates;
  const auto status = stage.status;
  // A cold level whose objective is its equality tasks alone, under the higher levels' rows,
  // starts from the active set of the same QP made strictly convex, min ½‖B z − d‖² + ½ε‖z‖²
  // (ε = kDualRegularisation × the largest diagonal entry of BᵀB), solved by the Goldfarb–Idnani
  // dual method (dual_qp.hpp). On the saturated bench hqp's momentum level it takes as many
  // iterations as the primal ones from the higher level's active set (77 for 31 active rows,
  // 1.5–3.3 per row on seeds 1–5), each about 2.6 µs against 6.7, and leaves the primal
  // iterations one. The guess only decides where the primal iterations below start; they make
  // the point the level's exact optimum (ε does not enter it). If the dual solve stops short (its
  // own limit, half of maxIterations; rounding), the usual start is kept, with the primal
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
  if (dualEligible && status != SolveStatus::kOptimal &&
      (stepEnded ? stepViolates : higherActive) > options.dualStartRows) {
    int mc = 0;
    for (int j = 0; j < iMid; ++j) {
      if (fixed_[j] != 0 || ciNorm_[j] == 0.0 || (lo_[j] == -kInf && hi_[j] == kInf)) continue;
      if (!ensureProjected(stage, j)) continue;
      dualRow_[mc] = j;
      Nd_.col(mc).head(r) = CZt_.col(j).head(r);
      cd_[mc] = rowValue_[j];
      lod_[mc] = lo_[j];
      hid_[mc] = hi_[j];
      tolD_[mc] = rowTol(stage, j,
                         std::max(lo_[j] == -kInf ? 0.0 : std::abs(lo_[j]),
                                  hi_[j] == kInf ? 0.0 : std::abs(hi_[j])));
      ++mc;
    }
    auto B = B_.topLeftCorner(mEq, r);
    auto H = Hd_.topLeftCorner(r, r);
    H.noalias() = B.transpose() * B;
    const double hMax = H.diagonal().maxCoeff();
    if (mc > 0 && hMax > 0.0) {
      H.diagonal().array() += kDualRegularisation * hMax;
      // −Bᵀd as a product and a sign flip: Eigen evaluates a negated product into a temporary
      // on the heap, noalias() or not (tests/qp/alloc_test.cpp sees it).
      gd_.head(r).noalias() = B.transpose() * lsqTarget_.head(mEq);
      gd_.head(r) = -gd_.head(r);
      const SolveStatus ds =
          dual_.solve(r, mc, Hd_.data(), static_cast<int>(Hd_.rows()), gd_.data(), Nd_.data(),
                      static_cast<int>(Nd_.rows()), cd_.data(), lod_.data(), hid_.data(),
                      tolD_.data(), options.maxIterations / 2);
      dualIterations = dual_.iterations();
      if (ds == SolveStatus::kOptimal) {
        for (int c = 0; c < mc; ++c) state_[dualRow_[c]] = kFree;
        // The rows it holds are the ones the level's least-norm preference pushes against, as a
        // row blocking a primal step is: remembered alike (see the next tick's guess, below).
        for (int a = 0; a < dual_.numActive(); ++a) {
          const int j = dualRow_[dual_.activeRow(a)];
          state_[j] = static_cast<RowState>(dual_.activeSide(a));
          blockedRecently_[wOff + j] = kBlockMemory;
        }
      }
    }
  }
}

}  // namespace mocca::qp::detail
