// Cascade::solveStage() (cascade.hpp), a stage's start and end: its rows and their projection,
// and the next warm guess (the start policies between them: start_policies.cpp).
#include "cascade.hpp"

#include <algorithm>
#include <cmath>

namespace mocca::qp::detail {

bool Cascade::beginStage(Stage& stage) {
  LevelReport& rep = *stage.rep;
  auto& r = stage.r;
  auto& iMid = stage.iMid;
  auto& iEnd = stage.iEnd;
  auto& mEq = stage.mEq;
  auto& eqContiguous = stage.eqContiguous;
  auto& hasLinear = stage.hasLinear;
  auto& tolP = stage.tolP;
  auto& xScale = stage.xScale;
  const auto k = stage.k;
  const auto minNorm = stage.minNorm;
  r = basis_.r;
  iMid = minNorm ? ineqBegin[numLevels] : ineqBegin[k];
  iEnd = minNorm ? iMid : ineqBegin[k + 1];
  // The stage's equality rows: all n identity rows of the least-norm stage, else the level's rows
  // that are not identically zero (eqRow_: a zero row, e.g. a task axis of weight 0 or an
  // inactive contact's, adds nothing to the least squares nor to the elimination).
  mEq = 0;
  if (minNorm) {
    mEq = n_;
  } else {
    for (int e = eqBegin[k]; e < eqBegin[k + 1]; ++e)
      if (aeNorm_[e] > 0.0) eqRow_[mEq++] = e;
  }
  eqContiguous = !minNorm && mEq == eqBegin[k + 1] - eqBegin[k];
  mEqRows_ = minNorm ? 0 : mEq;
  presetRank_ = -1;
  savedRank_ = -1;
  hasLinear = !minNorm && (k == linearLevel);
  tolP = options.primalTol;
  // Feasibility tolerance of row j: relative to its bound and to the size of its terms.
  xScale = std::max(1.0, x_.cwiseAbs().maxCoeff());

  // Current-level rows start with their own bounds.
  for (int j = iMid; j < iEnd; ++j) {
    lower_[j] = li[j];
    upper_[j] = ui[j];
  }
  nFix_ = 0;
  fixesAll_ = false;
  const bool nothing = (mEq == 0 && iEnd == iMid && !hasLinear);
  if (r == 0 || nothing) {
    rep.skipped = true;
    for (int j = iMid; j < iEnd; ++j) state_[j] = kFree;
    relaxByViolation(iMid, iEnd);  // constant here
    if (!minNorm) {
      std::copy(state_.begin(), state_.begin() + iEnd,
                warm_.begin() + static_cast<long>(k) * std::max(maxIneq_, 1));
      warmValid_[k] = 1;
      consistent_[k] = 0;
    }
    return true;
  }
  return false;
}

void Cascade::projectStage(Stage& stage) {
  const auto r = stage.r;
  const auto iEnd = stage.iEnd;
  const auto mEq = stage.mEq;
  const auto eqContiguous = stage.eqContiguous;
  const auto hasLinear = stage.hasLinear;
  auto& wOff = stage.wOff;
  auto& warm = stage.warm;
  auto& pendSpent = stage.pendSpent;
  auto& linScale = stage.linScale;
  const auto k = stage.k;
  const auto minNorm = stage.minNorm;
  wOff = static_cast<long>(k) * std::max(maxIneq_, 1);
  warm = options.warmStart && !minNorm && (fromSolution_ || warmValid_[k]);
  // Deferred eliminations: Z is formed before a stage whose rows would cost more through the
  // pending reflectors (always before the least-norm stage, whose rows are Z itself).
  // Rows that come later (the iterations' entering rows) count against the same cost: once the
  // projections through the pending reflectors have cost more than forming Z, Z is formed (at
  // most twice the flops of the better choice made in hindsight).
  pendSpent = 0.0;
  if (basis_.nPend > 0) {
    const RowState* guess = warm ? (fromSolution_ ? lastActive_.data() : &warm_[wOff])
                                 : (options.seedFromHigherLevel ? state_.data() : nullptr);
    const double eqExtra = minNorm ? 0.0 : startExtra(mEq, 0, nullptr);
    if (minNorm || eqExtra + startExtra(0, iEnd, guess) > basis_.materialiseCost())
      basis_.materialise();
    else
      pendSpent = eqExtra;  // the equality rows' share, spent below
  }
  // The base (Z itself when nothing is pending): basis_.rBase columns.
  const int R0 = basis_.rBase;
  auto Zb = basis_.Z.middleCols(basis_.zOff, R0);
  // Projected least-squares rows of this stage: rows × Zb, then through the pending reflectors.
  if (minNorm) {
    if (basis_.identity)
      B_.topLeftCorner(n_, r).setIdentity();
    else
      B_.topLeftCorner(n_, r) = Zb;
    lsqTarget_.head(n_) = -x_;
  } else if (mEq > 0) {
    bool anySparse = false;
    for (int i = 0; i < mEq && !anySparse; ++i) anySparse = aeNnz_[eqRow_[i]] >= 0;
    const int ldB = static_cast<int>(B_.rows());
    if (basis_.identity && eqContiguous) {
      B_.topLeftCorner(mEq, R0) = AeT.middleCols(eqRow_[0], mEq).transpose();
    } else if (basis_.identity) {
      for (int i = 0; i < mEq; ++i) B_.row(i).head(R0) = AeT.col(eqRow_[i]).transpose();
    } else if (!anySparse && eqContiguous) {
      B_.topLeftCorner(mEq, R0).noalias() = AeT.middleCols(eqRow_[0], mEq).transpose() * Zb;
    } else {
      const size_t stride = sparseCap_ + 1;
      for (int i = 0; i < mEq; ++i) {
        const int e = eqRow_[i];
        if (aeNnz_[e] >= 0)
          basis_.projectSparse(&aeIdx_[e * stride], &aeVal_[e * stride], aeNnz_[e], B_.data() + i,
                               ldB);
        else
          B_.row(i).head(R0).noalias() = AeT.col(e).transpose() * Zb;
      }
    }
    basis_.finishRows(B_.data(), ldB, mEq);
    // Row norms column by column (B_ is column-major: a row's entries are strided).
    rowNorm_.head(mEq).setZero();
    for (int c = 0; c < r; ++c) rowNorm_.head(mEq) += B_.col(c).head(mEq).cwiseAbs2();
    for (int i = 0; i < mEq; ++i) {
      const int e = eqRow_[i];
      const double s = sqrtWe[e];
      const double rowNorm = std::sqrt(rowNorm_[i]);
      if (rowNorm <= options.rankTol * aeNorm_[e]) {
        B_.row(i).head(r).setZero();
        lsqTarget_[i] = 0.0;
      } else {
        B_.row(i).head(r) *= s;
        lsqTarget_[i] = s * (be[e] - AeT.col(e).dot(x_));
      }
    }
  }
  ++epoch_;
  // Rows are projected on demand (only working-set and soft-active rows need C_j Z); the ratio
  // test works in x-space.
  ++stamp_;
  if (iEnd > 0) {
    // C x: the rows a higher stage already had are carried (rowValue_ + rowChange_ at its end,
    // below).
    if (iEnd > valuedRows_) ineqValues(valuedRows_, iEnd, x_.data(), rowValue_.data());
    valuedRows_ = std::max(valuedRows_, iEnd);
    rowChange_.head(iEnd).setZero();
    lambda_.head(iEnd).setZero();
  }
  linScale = 0.0;
  if (hasLinear) {
    basis_.projectRow(linear.data(), -1, nullptr, nullptr, linearZ_.data());
    linScale = linearZ_.head(r).cwiseAbs().maxCoeff();
  }
}

bool Cascade::ensureProjected(Stage& stage, int j) {
  const auto r = stage.r;
  auto& pendSpent = stage.pendSpent;
  if (czStamp_[j] != stamp_) {
    czStamp_[j] = stamp_;
    if (basis_.nPend > 0) {
      pendSpent += basis_.pendingExtra(ciNnz_[j]);
      if (pendSpent > basis_.materialiseCost()) basis_.materialise();
    }
    const size_t at = static_cast<size_t>(j) * (sparseCap_ + 1);
    basis_.projectRow(CiT.col(j).data(), ciNnz_[j], &ciIdx_[at], &ciVal_[at], CZt_.col(j).data());
    const double nz = CZt_.col(j).head(r).norm();
    czNorm_[j] = nz <= options.rankTol * ciNorm_[j] ? 0.0 : nz;
  }
  return czNorm_[j] > 0.0;
}

void Cascade::finishStage(Stage& stage) {
  LevelReport& rep = *stage.rep;
  const auto iMid = stage.iMid;
  const auto iEnd = stage.iEnd;
  const auto wOff = stage.wOff;
  auto& dualIterations = stage.dualIterations;
  const auto status = stage.status;
  const auto it = stage.it;
  const auto nGuess = stage.nGuess;
  const auto forgetGuess = stage.forgetGuess;
  const auto forgetWeak = stage.forgetWeak;
  auto& rho = ws_.rank;
  const auto k = stage.k;
  const auto minNorm = stage.minNorm;
  // Rows not in a working set carry no multiplier.
  for (int j = 0; j < iEnd; ++j)
    if (state_[j] == kFree) lambda_[j] = 0.0;

  rep.iterations = it + dualIterations;
  rep.dualIterations = dualIterations;
  int active = 0;
  for (int j = 0; j < iEnd; ++j) active += state_[j] != kFree;
  rep.activeConstraints = active;

  basis_.applyZ(z_.data(), zInX_.data());
  x_ += zInX_.head(n_);
  // C x at the new x: rowChange_ = C Z z accumulated step by step (one pass over the rows fewer per
  // stage than recomputing them).
  for (int j = 0; j < iEnd; ++j) rowValue_[j] += rowChange_[j];
  // This level's rows become hard for the levels below, relaxed by their optimal violation.
  relaxByViolation(iMid, iEnd, rowValue_.data());
  if (!minNorm) {
    // The next tick's guess: this optimum's active set, less (on a consistent level with
    // freedom left) the higher levels' rows that have not blocked a step here within
    // kBlockMemory solves. Such a level's optimum is not unique: the rows it happened to reach
    // would stay in its guess, weakly active, tick after tick, each one costing the level's
    // factorisations; one that matters blocks the next step and is remembered. (Where the
    // working set and the level's rows fix z, the working set is what defines the point:
    // dropping its 22 rows there let one tick of TALOS-like drift take 155 iterations, test
    // WarmGuessSurvivesABlockedFirstStep.)
    // One row is forgotten per solve: rows remembered together (those a cold solve's dual start
    // held, or that blocked its iterations) would otherwise all leave the guess on the same
    // tick, and the ones that matter be found again one iteration each (seed 1 of
    // WarmGuessSurvivesABlockedFirstStep: 101 iterations at tick 100). Forgotten one at a time,
    // a row that matters blocks the next step and is remembered again.
    std::copy(state_.begin(), state_.begin() + iEnd, warm_.begin() + wOff);
    bool forgotten = false;
    auto forgetIfWeak = [&](int j) {
      if (!forgotten && j < iMid && blockedRecently_[wOff + j] == 0 && warm_[wOff + j] != kFree) {
        warm_[wOff + j] = kFree;
        forgotten = true;
      }
    };
    for (int i = 0; i < rho && forgetWeak; ++i) forgetIfWeak(ws_.rows[i]);
    for (int g = 0; g < nGuess && forgetGuess; ++g) forgetIfWeak(guessAt(g));  // direct step's
    for (int j = 0; j < iEnd; ++j)
      if (blockedRecently_[wOff + j] > 0) --blockedRecently_[wOff + j];
    warmValid_[k] = 1;
    consistent_[k] = status == SolveStatus::kOptimal && nFix_ == 0;
  }
}

}  // namespace mocca::qp::detail
