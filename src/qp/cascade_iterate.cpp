// Cascade::solveStage() (cascade.hpp), its primal active-set iterations and the working set's
// QR with its Givens add/drop updates.
#include "cascade.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "givens.hpp"
#include "householder.hpp"

namespace mocca::qp::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void Cascade::iterate(Stage& stage) {
  auto& it = stage.it;
  auto& ldQ = stage.ldQ;
  auto& updates = stage.updates;
  // Factorisation of the working set of hard rows. `fact`: ws_.N (implicit Householder Q) or, when
  // `explicitQ`, ws_.Q/ws_.R (explicit Q, updated by Givens rotations when one row enters or
  // leaves) hold Nᵀ = Q R for the rows ws_.rows[0..rho) in that order.
  ldQ = static_cast<int>(ws_.Q.rows());
  updates = options.factorizationUpdates;
  // K = B Q₂ of the last least-squares step, kept across iterations (kq*): when a row enters or
  // leaves, the rotations that update Q₂ update K's columns too (O(mB r) instead of the O(mB r²)
  // product); valid while the factorisation is only updated and the least-squares rows are the
  // same (equality rows, and the same soft rows in the objective).
  // maxIterations bounds these iterations; a dual start has its own limit, half as many, so
  // that one that stops short does not take a solvable level to kMaxIterations.
  for (; presetRank_ < 0 && it < options.maxIterations; ++it) {
    formWorkingSet(stage);
    pendingStep(stage);
    if (!leastSquaresStep(stage)) continue;
    ratioTest(stage);
    const StepOutcome next = takeStep(stage);
    if (next == StepOutcome::kNextIteration) continue;
    if (next == StepOutcome::kStop) break;
    if (checkMultipliers(stage)) break;
    releaseWorst(stage);
  }
}

void Cascade::formWorkingSet(Stage& stage) {
  const auto r = stage.r;
  const auto iMid = stage.iMid;
  const auto iEnd = stage.iEnd;
  auto& t = stage.t;
  auto& nV = stage.nV;
  auto& rho = ws_.rank;
  auto& fact = ws_.updatable;
  const auto updates = stage.updates;
  t = 0;
  nV = 0;
  // Soft rows of this level: kAtUpper/kAtLower in the objective (V), held (isHeld()) as hard rows.
  for (int j = iMid; j < iEnd; ++j)
    if (isAtBound(state_[j])) softRows_[nV++] = j;

  if (!fact) {
    for (int j = 0; j < iMid; ++j)
      if (state_[j] != kFree) hardRows_[t++] = j;
    for (int j = iMid; j < iEnd; ++j)
      if (isHeld(state_[j])) hardRows_[t++] = j;
    // Working set of hard rows: Nᵀ Π = Q R, rows scaled to unit norm.
    for (int c = 0; c < t; ++c)
      ws_.N.col(c).head(r) = CZt_.col(hardRows_[c]).head(r) / czNorm_[hardRows_[c]];
    rho = ws_.factorise(r, t, options.rankTol);
    for (int c = rho; c < t; ++c) {  // dependent on the others
      state_[hardRows_[ws_.perm[c]]] = kFree;
      depEpoch_[hardRows_[ws_.perm[c]]] = epoch_;
    }
    for (int i = 0; i < rho; ++i) ws_.rows[i] = hardRows_[ws_.perm[i]];
    fact = updates;
  }
}

void Cascade::pendingStep(Stage& stage) {
  const auto r = stage.r;
  const auto ldN = stage.ldN;
  auto& rho = ws_.rank;
  auto& explicitQ = ws_.explicitQ;
  const auto ldQ = stage.ldQ;
  auto& anyPending = stage.anyPending;

  // Rows of the working set that the current point does not meet yet (warm guesses).
  anyPending = false;
  for (int i = 0; i < rho; ++i) {
    const int j = ws_.rows[i];
    const double bnd = isUpper(state_[j]) ? upper_[j] : lower_[j];
    const double gap = bnd - (rowValue_[j] + rowChange_[j]);
    pending_[i] = std::abs(gap) > rowTol(stage, j, bnd);
    anyPending = anyPending || pending_[i];
    pendingGap_[i] = gap / czNorm_[j];
  }
  guessStep_.head(r).setZero();
  if (anyPending && explicitQ) {
    for (int i = 0; i < rho; ++i) work_[i] = pendingGap_[i];
    solveUpperT(ws_.R.data(), ldQ, rho, work_.data());
    guessStep_.head(r).noalias() = Q1(stage) * work_.head(rho);
  } else if (anyPending) {
    for (int i = 0; i < rho; ++i) guessStep_[i] = pendingGap_[i];
    solveUpperT(ws_.N.data(), ldN, rho, guessStep_.data());
    applyQ(ws_.N.data(), ldN, r, rho, ws_.tau.data(), guessStep_.data());
  }
}

bool Cascade::leastSquaresStep(Stage& stage) {
  const auto r = stage.r;
  const auto mEq = stage.mEq;
  const auto hasLinear = stage.hasLinear;
  const auto linScale = stage.linScale;
  const auto ldN = stage.ldN;
  const auto nV = stage.nV;
  auto& rho = ws_.rank;
  auto& fact = ws_.updatable;
  auto& explicitQ = ws_.explicitQ;
  auto& kqValid = ws_.kValid;
  auto& kqMB = ws_.kRows;
  auto& kqNV = ws_.kSoft;
  auto& kqUpdates = ws_.kUpdates;
  const auto anyPending = stage.anyPending;
  auto& ray = stage.ray;
  auto& mB = stage.mB;

  // The working set's nullspace is Q₂ = Q[:, ρ:], kept implicit: its products are formed by
  // applying the ρ reflectors (cheaper than forming Q₂).
  const int kdim = r - rho;
  // Soft rows of this level join the least-squares matrix.
  for (int a = 0; a < nV; ++a) {
    const int j = softRows_[a];
    // Violations count in the row's own scale: dist(C_j x, [l, u]) / ‖C_j‖ (docs/qp.md).
    const double s = std::sqrt(wi[j]) / ciNorm_[j];
    B_.row(mEq + a).head(r) = s * CZt_.col(j).head(r).transpose();
    lsqTarget_[mEq + a] = s * ((isUpper(state_[j]) ? ui[j] : li[j]) - rowValue_[j]);
  }
  mB = mEq + nV;
  auto B = B_.topLeftCorner(mB, r);
  work_.head(r) = z_.head(r) + guessStep_.head(r);
  lsqResidual_.head(mB).noalias() = B * work_.head(r);
  lsqResidual_.head(mB) -= lsqTarget_.head(mB);
  // Q₂ formed (backward accumulation, 4ρr(r − ρ), then products with it) when that is cheaper
  // than applying the ρ reflectors to the mB rows of B (4 mB r ρ): little freedom left.
  const bool q2Formed =
      !explicitQ && rho > 0 && kdim > 0 && kdim * (4.0 * rho + 2.0 * mB) < 4.0 * mB * rho;
  const bool reuseK =
      kqValid && fact && mB == kqMB && nV == kqNV &&
      std::equal(softRows_.begin(), softRows_.begin() + nV, trackedSoftRows_.begin());
  if (q2Formed) {
    auto W = Q2(stage);
    W.setZero();
    W.bottomRows(kdim).setIdentity();
    accumulateQ2(r, rho, W);
  }
  if (reuseK) {
    lsqMatrix_.topLeftCorner(mB, kdim) = ws_.K.topLeftCorner(mB, kdim);
  } else if (explicitQ || q2Formed) {
    lsqMatrix_.topLeftCorner(mB, kdim).noalias() = B * Q2(stage);
  } else if (rho == 0) {
    lsqMatrix_.topLeftCorner(mB, r) = B;
  } else {
    // K = B Q₂: the reflectors applied from the right to all rows at once (column-wise), then
    // the columns ρ.. shifted to the front.
    lsqMatrix_.topLeftCorner(mB, r) = B;
    applyQtToRows(ws_.N.data(), ldN, r, rho, ws_.tau.data(), lsqMatrix_.data(),
                  static_cast<int>(lsqMatrix_.rows()), mB);
    for (int c = 0; c < kdim; ++c) lsqMatrix_.col(c).head(mB) = lsqMatrix_.col(rho + c).head(mB);
  }
  if (!reuseK && fact) {
    ws_.K.topLeftCorner(mB, kdim) = lsqMatrix_.topLeftCorner(mB, kdim);
    kqValid = true;
    kqMB = mB;
    kqNV = nV;
    kqUpdates = 0;
    std::copy(softRows_.begin(), softRows_.begin() + nV, trackedSoftRows_.begin());
  }
  if (hasLinear && (explicitQ || q2Formed)) {
    linearQ2_.head(kdim).noalias() = Q2(stage).transpose() * linearZ_.head(r);
  } else if (hasLinear) {
    linearQt_.head(r) = linearZ_.head(r);
    applyQt(ws_.N.data(), ldN, r, rho, ws_.tau.data(), linearQt_.data());
    linearQ2_.head(kdim) = linearQt_.segment(rho, kdim);
  }
  // Squared row norms of K (rowNorm_) and of B (columnNorms_), column by column (contiguous).
  const bool sortRows = mB > 1 && kdim > 0 && (hasLinear || mB >= kdim);  // see minNormLsqWide()
  if (rho > 0 || sortRows) {
    rowNorm_.head(mB).setZero();
    for (int c = 0; c < kdim; ++c) rowNorm_.head(mB) += lsqMatrix_.col(c).head(mB).cwiseAbs2();
  }
  // A row that the working set's nullspace annihilates (to rankTol of its own size: it depends
  // on the working set, e.g. a soft row parallel to a held one) cannot be moved by the step;
  // what is left of it is rounding, which the least squares would amplify into a huge step
  // (1e16 on an unsatisfiable level with opposite rows). It is zeroed.
  if (rho > 0) {
    auto bNorm2 = columnNorms_.head(mB);
    bNorm2.setZero();
    for (int c = 0; c < r; ++c) bNorm2 += B_.col(c).head(mB).cwiseAbs2();
    const double tol2 = options.rankTol * options.rankTol;
    for (int i = 0; i < mB; ++i)
      if (rowNorm_[i] <= tol2 * bNorm2[i]) {
        lsqMatrix_.row(i).head(kdim).setZero();
        rowNorm_[i] = 0.0;
      }
  }
  // Rows in decreasing norm: Householder QR with column pivoting is then accurate for rows of
  // very different scales (row-wise stability, Powell–Reid / Cox–Higham).
  if (sortRows) {
    for (int i = 0; i < mB; ++i) rowOrder_[i] = i;
    std::sort(rowOrder_.begin(), rowOrder_.begin() + mB,
              [&](int a, int b) { return rowNorm_[a] > rowNorm_[b]; });
    const int ldK = static_cast<int>(lsqMatrix_.rows());
    for (int c = 0; c < kdim; ++c) {
      const double* src = lsqMatrix_.data() + static_cast<long>(c) * ldK;
      double* dst = lsqSorted_.data() + static_cast<long>(c) * ldK;
      for (int i = 0; i < mB; ++i) dst[i] = src[rowOrder_[i]];
    }
    for (int i = 0; i < mB; ++i) rowNorm_[i] = lsqResidual_[rowOrder_[i]];
    lsqMatrix_.topLeftCorner(mB, kdim) = lsqSorted_.topLeftCorner(mB, kdim);
    lsqResidual_.head(mB) = rowNorm_.head(mB);
  }
  ray = minNormLsq(mB, kdim, hasLinear, options.dualTol * linScale);
  if (ray && anyPending) {
    for (int i = 0; i < rho; ++i)
      if (pending_[i]) state_[ws_.rows[i]] = kFree;
    fact = false;
    ++epoch_;
    return false;
  }
  if (explicitQ || q2Formed) {
    step_.head(r).noalias() = Q2(stage) * stepQ2_.head(kdim);
  } else if (rho == 0) {
    step_.head(r) = stepQ2_.head(r);
  } else {
    step_.head(rho).setZero();
    step_.segment(rho, kdim) = stepQ2_.head(kdim);
    applyQ(ws_.N.data(), ldN, r, rho, ws_.tau.data(), step_.data());
  }
  if (!ray) step_.head(r) += guessStep_.head(r);
  return true;
}

void Cascade::ratioTest(Stage& stage) {
  const auto r = stage.r;
  const auto iEnd = stage.iEnd;
  const auto guessAdds = stage.guessAdds;
  const auto anyPending = stage.anyPending;
  const auto ray = stage.ray;
  auto& guessing = stage.guessing;
  auto& endViolation = stage.endViolation;
  auto& alpha = stage.alpha;
  auto& pNorm = stage.pNorm;
  auto& endRow = stage.endRow;
  auto& block = stage.block;
  auto& endSide = stage.endSide;
  auto& side = stage.side;

  // Ratio test over the rows that are not in a working set.
  guessing = anyPending && !ray && guessAdds < kGuessAdds;
  endViolation = 0.0;  // largest violation (in the row's own scale) at the step's end
  endRow = -1;
  endSide = 0;
  alpha = ray ? kInf : 1.0;
  block = -1;
  side = 0;
  pNorm = step_.head(r).cwiseAbs().maxCoeff();
  if (iEnd > 0 && pNorm > 0.0) {
    const double pxNorm = rowMotion(iEnd);
    for (int j = 0; j < iEnd; ++j) {
      if (state_[j] != kFree || fixed_[j] != kFree || (czStamp_[j] == stamp_ && czNorm_[j] == 0.0))
        continue;
      // Rows found dependent on the working set cannot block a step in its nullspace by more
      // than rounding; a step that also moves pending warm rows moves them too, so then they
      // are tested like any other (a rank-1 working set of one pending row and two rows
      // dependent on it let a last level step 0.5 through one of them).
      if (!anyPending && depEpoch_[j] == epoch_) continue;
      const double s = rowProducts_[j];
      if (std::abs(s) <= 1e-13 * ciNorm_[j] * pxNorm) continue;
      const double val = rowValue_[j] + rowChange_[j];
      if (s > 0.0 && upper_[j] < kInf) {
        const double a = std::max(0.0, upper_[j] - val) / s;
        if (a < alpha) {
          alpha = a;
          block = j;
          side = 1;
        }
        const double over = val + s - upper_[j];  // at the end of the step
        if (guessing && over > rowTol(stage, j, upper_[j]) && over / ciNorm_[j] > endViolation) {
          endViolation = over / ciNorm_[j];
          endRow = j;
          endSide = 1;
        }
      } else if (s < 0.0 && lower_[j] > -kInf) {
        const double a = std::max(0.0, val - lower_[j]) / (-s);
        if (a < alpha) {
          alpha = a;
          block = j;
          side = -1;
        }
        const double under = lower_[j] - val - s;
        if (guessing && under > rowTol(stage, j, lower_[j]) && under / ciNorm_[j] > endViolation) {
          endViolation = under / ciNorm_[j];
          endRow = j;
          endSide = -1;
        }
      }
    }
  }
}

Cascade::StepOutcome Cascade::takeStep(Stage& stage) {
  const auto r = stage.r;
  const auto iMid = stage.iMid;
  const auto iEnd = stage.iEnd;
  const auto wOff = stage.wOff;
  auto& status = stage.status;
  auto& it = stage.it;
  auto& lastReleased = stage.lastReleased;
  auto& pendingBlocks = stage.pendingBlocks;
  auto& lsqStale = stage.lsqStale;
  auto& guessAdds = stage.guessAdds;
  auto& fact = ws_.updatable;
  const auto updates = stage.updates;
  const auto anyPending = stage.anyPending;
  const auto ray = stage.ray;
  const auto guessing = stage.guessing;
  auto& alpha = stage.alpha;
  const auto pNorm = stage.pNorm;
  const auto endRow = stage.endRow;
  auto& block = stage.block;
  const auto endSide = stage.endSide;
  auto& side = stage.side;
  const auto minNorm = stage.minNorm;
  // A row released at the last check that blocks the very next step where it stands: its
  // multiplier's sign was rounding (the step leaves its interval at once), and releasing it
  // again would cycle (`mocca qp fuzz --trials 5000 --seed 8`, trial 2667: 500 iterations).
  // For the rest of the stage it leaves only on a multiplier 1e3 times the dual tolerance.
  // (Judged on this ratio test's own block, before a warm guess's completion below.)
  if (lastReleased >= 0) {
    if (block == lastReleased && alpha <= 1e-12) sticky_[block] = stamp_;
    lastReleased = -1;
  }
  // A step towards a warm guess that is blocked: the guess is completed with the row that the
  // end of the step violates most, and the point does not move (that row, not at its bound
  // yet, becomes one more pending row). The first row crossed on the way is usually not one
  // the optimum needs: adding it, stepping to it and dropping the guess after kPendingBlocks
  // such steps took 38–58 iterations on ticks whose optimal set differed from the guess by
  // two rows (TALOS-like drift, seeds 3, 6, 9, 10; test WarmGuessSurvivesABlockedFirstStep).
  if (guessing && block >= 0 && endRow >= 0) {
    alpha = 0.0;
    block = endRow;
    side = endSide;
    ++guessAdds;
  }
  if (ray && block < 0) {
    status = SolveStatus::kUnbounded;
    ++it;
    return StepOutcome::kStop;
  }
  if (alpha > 0.0) {
    z_.head(r) += alpha * step_.head(r);
    if (iEnd > 0 && pNorm > 0.0) rowChange_.head(iEnd) += alpha * rowProducts_.head(iEnd);
  }
  bool atMinimiser = false;
  lsqStale = false;
  if (block >= 0) {
    // Without factorisation updates every iteration refactorises the working set, which
    // cannot tell a blocking row that depends on it from an independent one before the next
    // step: the pending rows are dropped at the first block (else a dependent row blocking
    // with the pending rows' motion cycled to the iteration limit).
    const bool positive = alpha > 1e-12;
    if (anyPending && (!updates || (positive && ++pendingBlocks > kPendingBlocks)))
      dropPending(stage);
    // Blocked within rounding of the full step: the point is the minimiser on the working set
    // and stays so with the blocking row held at its bound (or passed over), so the
    // multipliers are checked now rather than after another, zero-length step. Warm ticks
    // meet this every other tick: a row reaching its bound together with the guessed ones.
    const bool full = !ray && 1.0 - alpha <= 1e-12;
    if (ensureProjected(stage, block)) {
      // A soft row of this level that reaches its bound is held there as a hard row (its
      // factors updated, not the least-squares matrix refactorised) until its multiplier asks
      // for a violation (then it joins the objective) or for the inside (then it leaves).
      const bool hold = block >= iMid && options.holdSoftRows;
      if (!minNorm) blockedRecently_[wOff + block] = kBlockMemory;
      state_[block] = hold ? heldAtSide(side) : atSide(side);
      if (fact && (block < iMid || hold)) {
        if (addRow(stage, block)) {
          atMinimiser = full;
          lsqStale = full;  // lsqRank_ is of B Q₂ without this row
        } else if (hold) {
          state_[block] = atSide(side);  // dependent on the working set: in the objective instead
        } else if (anyPending && !full) {
          // Dependent on the working set, but the step also moves the pending (guessed) rows,
          // and with them this row: the guess and this row's bound do not go together. The
          // pending rows are dropped; the next step stays in the working set's nullspace.
          // (Passing the row over instead let a lower level step through five such rows of
          // the contact level, 3.9 N·m of torque over its limit, humanoid single-leg t=10.169.)
          state_[block] = kFree;
          dropPending(stage);
        } else {
          // Dependent on the working set (to rankTol): it cannot block a step in the working
          // set's nullspace by more than rounding, so it is passed over until a row leaves.
          state_[block] = kFree;
          depEpoch_[block] = epoch_;
          atMinimiser = full;
        }
      }
    }
    if (!atMinimiser) return StepOutcome::kNextIteration;
  }
  return StepOutcome::kCheckMultipliers;
}

bool Cascade::checkMultipliers(Stage& stage) {
  const auto r = stage.r;
  const auto iMid = stage.iMid;
  const auto hasLinear = stage.hasLinear;
  const auto linScale = stage.linScale;
  const auto ldN = stage.ldN;
  auto& status = stage.status;
  auto& it = stage.it;
  const auto lsqStale = stage.lsqStale;
  auto& forgetWeak = stage.forgetWeak;
  const auto nV = stage.nV;
  auto& rho = ws_.rank;
  auto& explicitQ = ws_.explicitQ;
  const auto ldQ = stage.ldQ;
  const auto mB = stage.mB;
  auto& worst = stage.worst;
  auto& toObjective = stage.toObjective;
  const auto minNorm = stage.minNorm;
  auto B = B_.topLeftCorner(mB, r);

  // Full step: z minimises the level on its working set. Check the multipliers.
  lsqResidual_.head(mB).noalias() = B * z_.head(r);
  lsqResidual_.head(mB) -= lsqTarget_.head(mB);
  grad_.head(r).noalias() = B.transpose() * lsqResidual_.head(mB);
  if (hasLinear) grad_.head(r) += linearZ_.head(r);
  // Relative to the gradient where we are, with a floor at rounding level of the gradient's
  // terms, |B|ᵀ|d| (a consistent level has a vanishing gradient at its optimum, and so has an
  // inconsistent one whose residual the remaining freedom cannot reduce: there Bᵀd cancels,
  // and a floor from it let multipliers of rounding size (1e-13 against |d| = 361 N in a
  // 1 kHz TALOS tick) release and re-add the same row until the iteration limit).
  // The terms include B z's: far from the origin (a step along a nearly flat direction of an
  // ill-conditioned level) e = B z − d is a difference of large numbers, and so is the
  // gradient (without them, rounding-size multipliers there were taken as strong and rows fixed
  // that other optima leave inactive: `mocca qp fuzz --trials 5000`, trial 3767).
  double termScale = 0.0;
  termSize_.head(mB) = lsqTarget_.head(mB).cwiseAbs();
  termSize_.head(mB).noalias() += B.cwiseAbs() * z_.head(r).cwiseAbs();
  for (int c = 0; c < r; ++c)
    termScale = std::max(termScale, B.col(c).cwiseAbs().dot(termSize_.head(mB)));
  const double tolD =
      options.dualTol * std::max(grad_.head(r).cwiseAbs().maxCoeff(), linScale) + 1e-14 * termScale;
  if (explicitQ) {
    work_.head(rho).noalias() = Q1(stage).transpose() * grad_.head(r);
    solveUpper(ws_.R.data(), ldQ, rho, work_.data());
  } else {
    for (int i = 0; i < r; ++i) work_[i] = grad_[i];
    applyQt(ws_.N.data(), ldN, r, rho, ws_.tau.data(), work_.data());
    solveUpper(ws_.N.data(), ldN, rho, work_.data());
  }
  worst = -1;
  toObjective = false;  // the worst is a held soft row that asks to be violated
  double worstViol = tolD;
  for (int i = 0; i < rho; ++i) {
    const int j = ws_.rows[i];
    const double lamHat = work_[i];
    lambda_[j] = lamHat / czNorm_[j];
    const double viol = isLower(state_[j]) ? -lamHat : lamHat;
    if (sticky_[j] == stamp_ && std::abs(viol) <= 1e3 * tolD) continue;
    if (viol > worstViol) {
      worstViol = viol;
      worst = j;
      toObjective = false;
    } else if (j >= iMid && -viol > worstViol) {
      worstViol = -viol;
      worst = j;
      toObjective = true;
    }
  }
  for (int a = 0; a < nV; ++a) {
    const int j = softRows_[a];
    const double bnd = isUpper(state_[j]) ? ui[j] : li[j];
    const double w = rowValue_[j] + rowChange_[j] - bnd;
    const double we = wi[j] / (ciNorm_[j] * ciNorm_[j]);
    lambda_[j] = -we * w;
    // A soft row's multiplier is its violation: its sign is judged in the row's own units
    // (scale-invariant), its size against the others in gradient units.
    const double wrong = isUpper(state_[j]) ? -w : w;
    const double gradTol = sticky_[j] == stamp_ ? 1e3 * tolD : tolD;
    const bool release = wrong > rowTol(stage, j, bnd) || we * wrong * czNorm_[j] > gradTol;
    if (release) {
      const double viol = std::max(we * wrong * czNorm_[j], worstViol * (1.0 + 1e-12));
      if (worst < 0 || viol > worstViol) {
        worstViol = viol;
        worst = j;
      }
    }
  }
  if (worst < 0) {
    status = SolveStatus::kOptimal;
    ++it;
    // Rows whose value every optimum of this level shares are fixed for the levels below
    // (eliminated into Z with the equality rows): a hard row whose multiplier has the right
    // sign and clearly more than rounding size (for a convex QP, a multiplier λⱼ > 0 of one
    // optimum means row j is active at every optimum), and a soft row left violated (its
    // distance is part of the unique optimal residual). A row with a zero multiplier stays an
    // inequality: a lower level may still move it inside.
    if (!minNorm) {
      const double tolStrong = 1e3 * tolD;
      for (int i = 0; i < rho; ++i) {
        const int j = ws_.rows[i];
        if (j >= iMid) continue;  // held soft rows leave the working set on either sign
        const double right = isLower(state_[j]) ? work_[i] : -work_[i];
        if (right > tolStrong) fixList_[nFix_++] = j;
      }
      for (int a = 0; a < nV; ++a) {
        const int j = softRows_[a];
        const double bnd = isUpper(state_[j]) ? ui[j] : li[j];
        const double w = rowValue_[j] + rowChange_[j] - bnd;
        if ((isUpper(state_[j]) ? w : -w) > rowTol(stage, j, bnd)) fixList_[nFix_++] = j;
      }
      // Every multiplier of rounding size, no row left violated, and freedom left beside the
      // working set and the level's rows: the level is consistent and its optimum is not
      // unique. The higher levels' rows it happened to reach, which have not blocked a step
      // of this level recently, are left out of its next guess.
      forgetWeak = nFix_ == 0 && !lsqStale && rho + lsqRank_ < r;
      for (int i = 0; i < rho && forgetWeak; ++i) forgetWeak = std::abs(work_[i]) <= tolStrong;
      // Every row of the working set and of the objective fixed, and together they span z:
      // no freedom is left, which the factors already show (no elimination QR needed).
      fixesAll_ = !lsqStale && nFix_ == rho + nV && rho + lsqRank_ == r;
    }
    return true;
  }
  return false;
}

void Cascade::releaseWorst(Stage& stage) {
  const auto iMid = stage.iMid;
  auto& lastReleased = stage.lastReleased;
  auto& fact = ws_.updatable;
  const auto worst = stage.worst;
  const auto toObjective = stage.toObjective;
  if (worst >= iMid && (isHeld(state_[worst]))) {
    // A held soft row: into the objective (still at its bound) or out of the working set.
    state_[worst] = toObjective ? unheld(state_[worst]) : kFree;
    ++epoch_;
    if (fact) {
      int pos = 0;
      while (ws_.rows[pos] != worst) ++pos;
      dropRow(stage, pos);
    }
  } else if (worst >= iMid) {
    // A soft row leaves at the side of its interval where it now is (normally inside).
    const double val = rowValue_[worst] + rowChange_[worst];
    const RowState was = state_[worst];
    state_[worst] = kFree;
    if (isUpper(was) && val < li[worst]) state_[worst] = kAtLower;
    if (isLower(was) && val > ui[worst]) state_[worst] = kAtUpper;
  } else {
    state_[worst] = kFree;
    ++epoch_;  // the working set lost a row: dependent rows may block again
    if (fact) {
      int pos = 0;
      while (ws_.rows[pos] != worst) ++pos;
      dropRow(stage, pos);
    }
  }
  lambda_[worst] = 0.0;
  lastReleased = worst;
}

void Cascade::dropPending(Stage& stage) {
  auto& rho = ws_.rank;
  auto& fact = ws_.updatable;
  // Warm rows not reached yet stay in the working set: the next step aims at them again
  // with the blocking row added (each block adds an independent row, so this ends). They
  // are dropped, and found again by the ratio test if they matter, only after more than
  // kPendingBlocks blocked steps. Dropping them whenever a step was blocked early (α < ½,
  // session 3's rule) made some ticks of slow drift re-add 20–90 rows one by one
  // (test WarmGuessSurvivesABlockedFirstStep). A zero step (a row already at its bound)
  // says nothing about the guess.
  for (int i = 0; i < rho; ++i) {
    if (!pending_[i]) continue;
    const int j = ws_.rows[i];
    const double bnd = isUpper(state_[j]) ? upper_[j] : lower_[j];
    if (std::abs(bnd - (rowValue_[j] + rowChange_[j])) > rowTol(stage, j, bnd)) {
      state_[j] = kFree;
      fact = false;
      ++epoch_;
    }
  }
}

bool Cascade::addRow(Stage& stage, int j) {
  return ws_.add(stage.r, CZt_.col(j).data(), czNorm_[j], j, options.rankTol);
}

void Cascade::dropRow(Stage& stage, int pos) {
  ws_.drop(stage.r, pos, CZt_, czNorm_, B_, options.rankTol);
}

}  // namespace mocca::qp::detail
