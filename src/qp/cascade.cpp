#include "cascade.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "givens.hpp"
#include "householder.hpp"

namespace mocca::qp::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// ε of the dual start (solveStage()), relative to the largest diagonal entry of BᵀB: small enough
// that the strictly convex QP's active set is one of the level's optima (bench hqp), large enough
// that H's condition number, at most 1 + r · 1e8 (BᵀB's largest eigenvalue is at most its trace,
// r times its largest diagonal entry), leaves the dual method's factors accurate.
constexpr double kDualRegularisation = 1e-8;

double microsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Cascade::Cascade(int n, int maxLevels, int maxEqRows, int maxIneqRows, const HqpOptions& opt)
    : options(opt),
      n_(n),
      maxLevels_(maxLevels),
      maxEq_(maxEqRows),
      maxIneq_(maxIneqRows),
      maxB_(std::max(maxEqRows, n) + maxIneqRows),
      dual_(std::max(n, 1), std::max(maxIneqRows, 1)) {
  const int nn = std::max(n, 1);
  AeT.setZero(nn, std::max(maxEq_, 1));
  be.setZero(std::max(maxEq_, 1));
  sqrtWe.setOnes(std::max(maxEq_, 1));
  CiT.setZero(nn, std::max(maxIneq_, 1));
  li.setZero(std::max(maxIneq_, 1));
  ui.setZero(std::max(maxIneq_, 1));
  wi.setOnes(std::max(maxIneq_, 1));
  eqBegin.assign(maxLevels_ + 2, 0);
  ineqBegin.assign(maxLevels_ + 2, 0);
  linear.setZero(nn);

  const int mi = std::max(maxIneq_, 1);
  Z_.setZero(nn, nn);
  Vb_.setZero(nn, nn);
  Wm_.setZero(nn, nn);
  Pm_.setZero(nn, nn);
  tauB_.setZero(nn);
  yb_.setZero(nn);
  zx_.setZero(nn);
  x_.setZero(nn);
  CZt_.setZero(nn, mi);
  Qd_.setZero(nn, nn);
  Rd_.setZero(nn, nn);
  czStamp_.assign(mi, -1);
  sticky_.assign(mi, -1);
  px_.setZero(nn);
  czNorm_.setZero(mi);
  ciNorm_.setZero(mi);
  aeNorm_.setZero(std::max(maxEq_, 1));
  cv_.setZero(mi);
  vz_.setZero(mi);
  sAll_.setZero(mi);
  lo_.setZero(mi);
  hi_.setZero(mi);
  lambda_.setZero(mi);
  state_.assign(mi, 0);
  fixed_.assign(mi, 0);
  fixList_.assign(mi, 0);
  fixLambda_.setZero(mi);
  warm_.assign(static_cast<size_t>(maxLevels_ + 1) * mi, 0);
  warmValid_.assign(maxLevels_ + 1, 0);
  lastActive_.assign(mi, 0);
  leftFreedom_.assign(maxLevels_ + 1, 0);
  consistent_.assign(maxLevels_ + 1, 0);
  guessRow_.assign(mi, 0);
  guessStamp_.assign(mi, -1);
  blockedRecently_.assign(static_cast<size_t>(maxLevels_ + 1) * mi, 0);
  Hd_.setZero(nn, nn);
  Nd_.setZero(nn, mi);
  gd_.setZero(nn);
  cd_.setZero(mi);
  lod_.setZero(mi);
  hid_.setZero(mi);
  tolD_.setZero(mi);
  dualRow_.assign(mi, 0);
  Hc_.setZero(nn, nn);
  xStart_.setZero(n);
  xc_.setZero(nn);
  lltC_ = Eigen::LLT<Eigen::MatrixXd>(nn);
  sigEq_.assign(maxLevels_ + 2, -1);
  sigIneq_.assign(maxLevels_ + 2, -1);

  // Columns of Nt_: a working set (≤ maxIneq rows) or a level's rows to eliminate (its equality
  // rows, a linear term and the inequality rows it fixes).
  const int wide = std::max({nn, maxEq_ + maxIneq_ + 1, 1}) + 1;
  Nt_.setZero(nn, wide);
  Ne_.setZero(nn, std::max(maxEq_, 1));
  tauE_.setZero(std::max(maxEq_, 1));
  rowv_.setZero(nn + 1);
  B_.setZero(maxB_, nn);
  K_.setZero(maxB_, nn);
  Ksort_.setZero(maxB_, nn);
  Kq_.setZero(maxB_, nn);
  Yw_.setZero(nn, nn);
  rowNorm_.setZero(maxB_);
  rowOrder_.assign(maxB_, 0);
  d_.setZero(maxB_);
  tauN_.setZero(wide);
  tauK_.setZero(nn);
  tauZ_.setZero(nn);
  norm2_.setZero(2 * std::max(wide, maxB_) + 2);
  e_.setZero(maxB_);
  h_.setZero(nn);
  ht_.setZero(nn);
  q_.setZero(nn);
  z_.setZero(nn);
  p_.setZero(nn);
  p0_.setZero(nn);
  tmp_.setZero(std::max(nn, maxB_) + 1);
  tmp2_.setZero(std::max(nn, maxB_) + 1);
  grad_.setZero(nn);
  cLin_.setZero(nn);
  delta_.setZero(nn);
  permN_.assign(wide, 0);
  permK_.assign(nn, 0);
  S_.assign(mi, 0);
  V_.assign(mi, 0);
  kqV_.assign(mi, 0);
  eqRow_.assign(std::max(maxEq_, 1), 0);
  Seff_.assign(mi, 0);
  pending_.assign(nn, 0);
  depEpoch_.assign(mi, -1);
  sparseCap_ = nn / 4;
  ciNnz_.assign(mi, -1);
  aeNnz_.assign(std::max(maxEq_, 1), -1);
  ciIdx_.assign(static_cast<size_t>(mi) * (sparseCap_ + 1), 0);
  ciVal_.assign(static_cast<size_t>(mi) * (sparseCap_ + 1), 0.0);
  aeIdx_.assign(static_cast<size_t>(std::max(maxEq_, 1)) * (sparseCap_ + 1), 0);
  aeVal_.assign(static_cast<size_t>(std::max(maxEq_, 1)) * (sparseCap_ + 1), 0.0);
}

bool Cascade::crashStart(int mE, int mI) {
  if (mE == 0 || mI == 0) return false;
  // Σ_j violation / ‖C_j‖ with row values c (nullptr: at x = 0); constant rows do not count.
  auto violation = [&](const double* c) {
    double sum = 0.0;
    for (int j = 0; j < mI; ++j) {
      const double v = c ? c[j] : 0.0;
      if (ciNorm_[j] > 0.0) sum += std::max({0.0, li[j] - v, v - ui[j]}) / ciNorm_[j];
    }
    return sum;
  };
  const double at0 = violation(nullptr);
  if (!(at0 > 0.0)) return false;  // nothing to gain where x = 0 meets every row
  const int n = n_;
  // Normal equations Σ w a aᵀ x = Σ w b a (lower triangle), sparse rows from their non-zeros.
  auto H = Hc_.topLeftCorner(n, n);
  H.triangularView<Eigen::Lower>().setZero();
  auto g = xc_.head(n);
  g.setZero();
  const size_t stride = sparseCap_ + 1;
  for (int e = 0; e < mE; ++e) {
    const double w = sqrtWe[e] * sqrtWe[e];
    if (w == 0.0) continue;
    const int nnz = aeNnz_[e];
    if (nnz >= 0) {
      const int* idx = &aeIdx_[e * stride];
      const double* val = &aeVal_[e * stride];
      for (int s = 0; s < nnz; ++s) {
        const double ws = w * val[s];
        g[idx[s]] += ws * be[e];
        for (int t = 0; t < nnz; ++t)
          if (idx[t] >= idx[s]) H(idx[t], idx[s]) += ws * val[t];
      }
    } else {
      const double* a = AeT.data() + static_cast<long>(e) * AeT.rows();
      for (int j = 0; j < n; ++j) {
        const double wa = w * a[j];
        if (wa == 0.0) continue;
        g[j] += wa * be[e];
        double* col = H.data() + static_cast<long>(j) * Hc_.rows();
        for (int i = j; i < n; ++i) col[i] += wa * a[i];
      }
    }
  }
  const double ridge = 1e-10 * std::max(H.diagonal().maxCoeff(), 1e-300);
  H.diagonal().array() += ridge;
  lltC_.compute(H.selfadjointView<Eigen::Lower>());
  if (lltC_.info() != Eigen::Success) return false;
  lltC_.solveInPlace(g);  // g is now the start point
  if (!g.allFinite()) return false;
  ineqValues(0, mI, g.data(), sAll_.data());
  if (!(violation(sAll_.data()) < at0)) return false;
  x_.head(n) = g;
  return true;
}

void Cascade::resetWarm() {
  std::fill(warmValid_.begin(), warmValid_.end(), 0);
  std::fill(leftFreedom_.begin(), leftFreedom_.end(), 0);
  std::fill(consistent_.begin(), consistent_.end(), 0);
  lastValid_ = false;
  std::fill(blockedRecently_.begin(), blockedRecently_.end(), 0);
}

void Cascade::prepareResult(HqpResult& result) const {
  result.x.setZero(n_);
  result.levels.assign(maxLevels_, LevelReport{});
  result.active.setZero(std::max(maxIneq_, 1));
  result.lambda.setZero(std::max(maxIneq_, 1));
}

void Cascade::run(HqpResult& result) {
  const auto t0 = std::chrono::steady_clock::now();
  const int L = numLevels;
  const int mE = eqBegin[L];
  const int mI = ineqBegin[L];

  // Warm start survives only if the shape is unchanged.
  bool same = (L == sigLevels_) && (linearLevel == sigLinear_);
  for (int k = 0; k <= L && same; ++k)
    same = sigEq_[k] == eqBegin[k] && sigIneq_[k] == ineqBegin[k];
  if (!same || !options.warmStart) {
    resetWarm();
    sigLevels_ = L;
    sigLinear_ = linearLevel;
    for (int k = 0; k <= L; ++k) {
      sigEq_[k] = eqBegin[k];
      sigIneq_[k] = ineqBegin[k];
    }
  }

  // The base of Z is I until a stage forms Z (zIdentity_: Z_ is not read; the eliminations'
  // reflectors may be pending on it, see "Deferred eliminations").
  zIdentity_ = true;
  zOff_ = 0;
  cvRows_ = 0;
  r_ = n_;
  rBase_ = n_;
  nPend_ = 0;
  // From the previous solution (options.warmStartFromSolution): the cascade starts at its x, and
  // every level's guess is its active set (lastActive_), instead of x = 0 and the level's own
  // active set of the previous call.
  fromSolution_ = options.warmStart && options.warmStartFromSolution && lastValid_;
  if (!fromSolution_) x_.setZero();
  // The crash start: computed on a cold solve; a warm solve after one that took it starts at
  // the same point again (the levels' guesses were reached from there), computed afresh only
  // when the last solve needed more than two iterations a level.
  result.start = fromSolution_ ? StartPoint::kPreviousSolution : StartPoint::kZero;
  if (!fromSolution_ && options.crashStart) {
    const bool cold = !(options.warmStart && warmValid_[0]);
    if (cold || (crashUsed_ && crashStale_)) {
      crashUsed_ = crashStart(mE, mI);
      if (crashUsed_) result.start = StartPoint::kCrash;
    } else if (crashUsed_) {
      x_.head(n_) = xc_.head(n_);
      result.start = StartPoint::kCrashReused;
    }
  }
  xStart_ = x_.head(n_);
  if (mI > 0) lambda_.head(mI).setZero();
  std::fill(state_.begin(), state_.begin() + std::max(mI, 1), 0);
  std::fill(fixed_.begin(), fixed_.begin() + std::max(mI, 1), 0);

  result.status = SolveStatus::kOptimal;
  result.iterations = 0;
  for (int j = 0; j < mI; ++j) {
    result.active[j] = 0;
    result.lambda[j] = 0.0;
  }
  for (int k = 0; k <= L; ++k) {
    const bool minNorm = (k == L);
    LevelReport& rep = minNorm ? result.minimalNorm : result.levels[k];
    rep = LevelReport{};
    rep.freedom = r_;
    if (minNorm && !options.minimalNorm) {
      rep.skipped = true;
      break;
    }
    const auto tl = std::chrono::steady_clock::now();
    SolveStatus st = solveStage(k, minNorm, rep, result);
    const int rows = minNorm ? mI : ineqBegin[k + 1];
    if (multiplierStage < 0 ? !rep.skipped : k == multiplierStage) {
      for (int j = 0; j < mI; ++j) {
        const bool used = j < rows && !rep.skipped;
        const signed char side = fixed_[j] != 0 ? fixed_[j] : state_[j];
        result.active[j] = used ? (side > 0) - (side < 0) : 0;
        result.lambda[j] = used ? (fixed_[j] != 0 ? fixLambda_[j] : lambda_[j]) : 0.0;
      }
    }
    if (st != SolveStatus::kOptimal && result.status == SolveStatus::kOptimal) result.status = st;
    if (!minNorm) {
      eliminate(k, rep);
      leftFreedom_[k] = rep.rank < rep.freedom;
    }
    rep.timeUs = microsSince(tl);
    result.iterations += rep.iterations;
    if (st == SolveStatus::kUnbounded) {
      for (int j = k + 1; j < L; ++j) result.levels[j] = LevelReport{};
      break;
    }
  }

  // Report at the returned x; keep it, and its active set, for a warm start from the solution.
  result.x.head(n_) = x_;
  lastValid_ = result.status == SolveStatus::kOptimal && x_.allFinite();
  crashStale_ = result.iterations > 2 * L;
  for (int j = 0; j < mI; ++j) lastActive_[j] = static_cast<signed char>(result.active[j]);
  if (mE > 0) e_.head(mE).noalias() = AeT.leftCols(mE).transpose() * x_;
  ineqValues(0, mI, x_.data(), sAll_.data());
  for (int k = 0; k < L; ++k) {
    LevelReport& rep = result.levels[k];
    double r2 = 0.0;
    for (int i = eqBegin[k]; i < eqBegin[k + 1]; ++i) {
      const double ri = e_[i] - be[i];
      r2 += ri * ri;
    }
    double s2 = 0.0;
    for (int j = ineqBegin[k]; j < ineqBegin[k + 1]; ++j) {
      const double c = sAll_[j];
      const double w = c - std::clamp(c, li[j], ui[j]);
      s2 += w * w;
    }
    rep.residualNorm = std::sqrt(r2);
    rep.slackNorm = std::sqrt(s2);
  }
  result.timeUs = microsSince(t0);
}

SolveStatus Cascade::solveStage(int k, bool minNorm, LevelReport& rep, HqpResult& result) {
  (void)result;
  const int r = r_;
  const int iMid = minNorm ? ineqBegin[numLevels] : ineqBegin[k];
  const int iEnd = minNorm ? iMid : ineqBegin[k + 1];
  // The stage's equality rows: all n identity rows of the least-norm stage, else the level's rows
  // that are not identically zero (eqRow_: a zero row, e.g. a task axis of weight 0 or an
  // inactive contact's, adds nothing to the least squares nor to the elimination).
  int mEq = 0;
  if (minNorm) {
    mEq = n_;
  } else {
    for (int e = eqBegin[k]; e < eqBegin[k + 1]; ++e)
      if (aeNorm_[e] > 0.0) eqRow_[mEq++] = e;
  }
  const bool eqContiguous = !minNorm && mEq == eqBegin[k + 1] - eqBegin[k];
  mEqRows_ = minNorm ? 0 : mEq;
  presetRank_ = -1;
  savedRank_ = -1;
  const bool hasLinear = !minNorm && (k == linearLevel);
  const double tolP = options.primalTol;
  // Feasibility tolerance of row j: relative to its bound and to the size of its terms.
  const double xScale = std::max(1.0, x_.cwiseAbs().maxCoeff());
  auto rowTol = [&](int j, double bnd) {
    return tolP * std::max(std::abs(bnd), ciNorm_[j] * xScale);
  };

  // Current-level rows start with their own bounds.
  for (int j = iMid; j < iEnd; ++j) {
    lo_[j] = li[j];
    hi_[j] = ui[j];
  }
  nFix_ = 0;
  fixesAll_ = false;
  const bool nothing = (mEq == 0 && iEnd == iMid && !hasLinear);
  if (r == 0 || nothing) {
    rep.skipped = true;
    for (int j = iMid; j < iEnd; ++j) state_[j] = 0;
    relaxByViolation(iMid, iEnd);  // constant here
    if (!minNorm) {
      std::copy(state_.begin(), state_.begin() + iEnd,
                warm_.begin() + static_cast<long>(k) * std::max(maxIneq_, 1));
      warmValid_[k] = 1;
      consistent_[k] = 0;
    }
    return SolveStatus::kOptimal;
  }

  const long wOff = static_cast<long>(k) * std::max(maxIneq_, 1);
  const bool warm = options.warmStart && !minNorm && (fromSolution_ || warmValid_[k]);
  // Deferred eliminations: Z is formed before a stage whose rows would cost more through the
  // pending reflectors (always before the least-norm stage, whose rows are Z itself).
  // Rows that come later (the iterations' entering rows) count against the same cost: once the
  // projections through the pending reflectors have cost more than forming Z, Z is formed (at
  // most twice the flops of the better choice made in hindsight).
  double pendSpent = 0.0;
  if (nPend_ > 0) {
    const signed char* guess = warm ? (fromSolution_ ? lastActive_.data() : &warm_[wOff])
                                    : (options.seedFromHigherLevel ? state_.data() : nullptr);
    const double eqExtra = minNorm ? 0.0 : startExtra(mEq, 0, nullptr);
    if (minNorm || eqExtra + startExtra(0, iEnd, guess) > materialiseCost())
      materialise();
    else
      pendSpent = eqExtra;  // the equality rows' share, spent below
  }
  // The base (Z itself when nothing is pending): rBase_ columns.
  const int R0 = rBase_;
  auto Zb = Z_.middleCols(zOff_, R0);
  // Projected least-squares rows of this stage: rows × Zb, then through the pending reflectors.
  if (minNorm) {
    if (zIdentity_)
      B_.topLeftCorner(n_, r).setIdentity();
    else
      B_.topLeftCorner(n_, r) = Zb;
    d_.head(n_) = -x_;
  } else if (mEq > 0) {
    bool anySparse = false;
    for (int i = 0; i < mEq && !anySparse; ++i) anySparse = aeNnz_[eqRow_[i]] >= 0;
    const int ldB = static_cast<int>(B_.rows());
    if (zIdentity_ && eqContiguous) {
      B_.topLeftCorner(mEq, R0) = AeT.middleCols(eqRow_[0], mEq).transpose();
    } else if (zIdentity_) {
      for (int i = 0; i < mEq; ++i) B_.row(i).head(R0) = AeT.col(eqRow_[i]).transpose();
    } else if (!anySparse && eqContiguous) {
      B_.topLeftCorner(mEq, R0).noalias() = AeT.middleCols(eqRow_[0], mEq).transpose() * Zb;
    } else {
      const size_t stride = sparseCap_ + 1;
      for (int i = 0; i < mEq; ++i) {
        const int e = eqRow_[i];
        if (aeNnz_[e] >= 0)
          projectSparse(&aeIdx_[e * stride], &aeVal_[e * stride], aeNnz_[e], B_.data() + i, ldB);
        else
          B_.row(i).head(R0).noalias() = AeT.col(e).transpose() * Zb;
      }
    }
    finishRows(B_.data(), ldB, mEq);
    // Row norms column by column (B_ is column-major: a row's entries are strided).
    rowNorm_.head(mEq).setZero();
    for (int c = 0; c < r; ++c) rowNorm_.head(mEq) += B_.col(c).head(mEq).cwiseAbs2();
    for (int i = 0; i < mEq; ++i) {
      const int e = eqRow_[i];
      const double s = sqrtWe[e];
      const double rowNorm = std::sqrt(rowNorm_[i]);
      if (rowNorm <= options.rankTol * aeNorm_[e]) {
        B_.row(i).head(r).setZero();
        d_[i] = 0.0;
      } else {
        B_.row(i).head(r) *= s;
        d_[i] = s * (be[e] - AeT.col(e).dot(x_));
      }
    }
  }
  ++epoch_;
  // Rows are projected on demand (only working-set and soft-active rows need C_j Z); the ratio
  // test works in x-space.
  ++stamp_;
  auto ensure = [&](int j) {
    if (czStamp_[j] != stamp_) {
      czStamp_[j] = stamp_;
      if (nPend_ > 0) {
        pendSpent += pendingExtra(ciNnz_[j]);
        if (pendSpent > materialiseCost()) materialise();
      }
      const size_t at = static_cast<size_t>(j) * (sparseCap_ + 1);
      projectRow(CiT.col(j).data(), ciNnz_[j], &ciIdx_[at], &ciVal_[at], CZt_.col(j).data());
      const double nz = CZt_.col(j).head(r).norm();
      czNorm_[j] = nz <= options.rankTol * ciNorm_[j] ? 0.0 : nz;
    }
    return czNorm_[j] > 0.0;
  };
  if (iEnd > 0) {
    // C x: the rows a higher stage already had are carried (cv_ + vz_ at its end, below).
    if (iEnd > cvRows_) ineqValues(cvRows_, iEnd, x_.data(), cv_.data());
    cvRows_ = std::max(cvRows_, iEnd);
    vz_.head(iEnd).setZero();
    lambda_.head(iEnd).setZero();
  }
  double linScale = 0.0;
  if (hasLinear) {
    projectRow(linear.data(), -1, nullptr, nullptr, cLin_.data());
    linScale = cLin_.head(r).cwiseAbs().maxCoeff();
  }

  // Initial active sets: the warm guess (or the higher level's active set), then the rows that the
  // start point violates must be soft-active.
  bool startViolated = false;  // a row of this level is outside its interval at the start
  // The guess of a consistent level (see the direct step below): its rows and sides, before the
  // rows the start violates are put in the objective.
  const bool consistentGuess = warm && !fromSolution_ && consistent_[k] != 0;
  int nGuessed = 0;
  // guessRow_[g]: row j held at its upper bound as j + 1, at its lower as −(j + 1).
  auto guessCode = [](int j, int side) { return side > 0 ? j + 1 : -(j + 1); };
  auto guessAt = [&](int g) { return std::abs(guessRow_[g]) - 1; };
  int higherActive = 0;  // rows active at the higher level's optimum (a cold level's seeds)
  for (int j = 0; j < iEnd; ++j) {
    if (!warm && j < iMid && state_[j] != 0 && fixed_[j] == 0) ++higherActive;
    if (warm) state_[j] = fromSolution_ ? lastActive_[j] : warm_[wOff + j];
    if (!warm && (j >= iMid || !options.seedFromHigherLevel)) state_[j] = 0;
    if (ciNorm_[j] == 0.0 || fixed_[j] != 0) {
      state_[j] = 0;
      continue;
    }
    if ((state_[j] > 0 && hi_[j] == kInf) || (state_[j] < 0 && lo_[j] == -kInf)) state_[j] = 0;
    const signed char guessed = state_[j];
    if (j >= iMid) {
      const double c = cv_[j];
      if (c > hi_[j] + rowTol(j, hi_[j]))
        state_[j] = 1, startViolated = true;
      else if (c < lo_[j] - rowTol(j, lo_[j]))
        state_[j] = -1, startViolated = true;
    }
    if (state_[j] != 0 && !ensure(j)) {  // fixed by higher levels
      state_[j] = 0;
      continue;
    }
    if (consistentGuess && guessed != 0) guessRow_[nGuessed++] = guessCode(j, guessed);
  }

  constexpr unsigned char kBlockMemory = 100;  // solves a blocking row stays in the guess
  int dualIterations = 0;
  const bool dualEligible = !warm && options.dualStart && !minNorm && !hasLinear && mEq > 0 &&
                            iMid == iEnd && iMid > 0;
  bool stepEnded = false;  // the direct step was computed and its end checked on every row
  int stepViolates = 0;    // rows outside their intervals at its end
  z_.head(r).setZero();
  const int ldN = static_cast<int>(Nt_.rows());
  SolveStatus status = SolveStatus::kMaxIterations;
  int it = 0;
  int lastReleased = -1;  // the row the last multiplier check released (see the ratio test)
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
  // rank is the one the elimination decides. When the step blocks, the QR is kept (Ne_) for the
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
  constexpr int kDirectGuess = 8;
  bool emptyStart = !minNorm && !hasLinear && mEq > 0 &&
                    (iEnd == 0 || mEq < r || leftFreedom_[k] != 0);
  int nGuess = 0, nDepGuess = 0, guessRank = 0;
  bool forgetGuess = false;  // the direct step met a consistent level's guess, with freedom left
  if (emptyStart && consistentGuess) {
    nGuess = nGuessed;
  } else if (emptyStart) {
    for (int j = 0; j < iEnd; ++j)
      if (state_[j] != 0) guessRow_[nGuess++] = guessCode(j, state_[j]);
    if (nGuess > 0 && !(fromSolution_ && !startViolated && nGuess <= kDirectGuess))
      emptyStart = false;
  }
  for (int g = 0; g < nGuess && emptyStart; ++g) guessStamp_[guessAt(g)] = stamp_;
  if (emptyStart) {
    int cols = 0;
    for (int i = 0; i < mEq; ++i) {
      const int e = eqRow_[i];
      const double scale = 1.0 / (sqrtWe[e] * aeNorm_[e]);
      Nt_.col(cols).head(r) = B_.row(i).head(r).transpose() * scale;
      tmp2_[cols] = d_[i] * scale;
      ++cols;
    }
    const int rhoE = pivotedQr(Nt_.data(), ldN, r, cols, 0.0, options.rankTol, permN_.data(),
                               tauN_.data(), norm2_.data());
    bool full = rhoE == cols;
    if (full) {
      p_.head(r).setZero();
      for (int c = 0; c < rhoE; ++c) p_[c] = tmp2_[permN_[c]];
      solveUpperT(Nt_.data(), ldN, rhoE, p_.data());
      applyQ(Nt_.data(), ldN, r, rhoE, tauN_.data(), p_.data());
    } else if (rhoE > 0 && nGuess == 0) {
      double* M = K_.data();
      const int ldK = static_cast<int>(K_.rows());
      for (int c = 0; c < cols; ++c) {
        const int e = eqRow_[permN_[c]];
        const double sigma = sqrtWe[e] * aeNorm_[e];
        const double* rc = Nt_.data() + static_cast<long>(c) * ldN;  // R(:, c), upper part
        for (int q = 0; q < rhoE; ++q) M[c + static_cast<long>(q) * ldK] = q <= c ? sigma * rc[q] : 0.0;
        tmp_[c] = d_[permN_[c]];
      }
      const int rm = pivotedQr(M, ldK, cols, rhoE, 0.0, 0.0, rowOrder_.data(), tauZ_.data(),
                               norm2_.data());
      if (rm == rhoE) {
        applyQt(M, ldK, cols, rm, tauZ_.data(), tmp_.data());
        solveUpper(M, ldK, rm, tmp_.data());
        p_.head(r).setZero();
        for (int q = 0; q < rm; ++q) p_[rowOrder_[q]] = tmp_[q];
        applyQ(Nt_.data(), ldN, r, rhoE, tauN_.data(), p_.data());
        full = true;
      }
    }
    // More guess rows than freedom (at most n columns fit in Yw_): the iterations instead.
    if (nGuess > r - rhoE) full = false;
    if (full && nGuess > 0) {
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
        tmp2_[nW] = (bnd - cv_[j] - CZt_.col(j).head(r).dot(p_.head(r))) * sc;
        ++nW;
      }
      applyQtToColumns(Nt_.data(), ldN, r, rhoE, tauN_.data(), Yw_.data(), ldG, nW);
      double* G = Yw_.data() + rhoE;
      const int rw = deferredQr(G, ldG, keep, nW, options.rankTol, permK_.data(), tauK_.data());
      // Guess rows that depend on the others (the rw taken first are independent), e.g. a
      // wrench cone's rows at its vertex, are left to the others and checked at the end.
      nDepGuess = nW - rw;
      guessRank = rw;
      for (int c = rw; c < nW; ++c) guessStamp_[guessAt(permK_[c])] = -stamp_ - 1;
      q_.head(keep).setZero();
      for (int c = 0; c < rw; ++c) q_[c] = tmp2_[permK_[c]];
      solveUpperT(G, ldG, rw, q_.data());
      applyQ(G, ldG, keep, rw, tauK_.data(), q_.data());
      tmp_.head(rhoE).setZero();
      tmp_.segment(rhoE, keep) = q_.head(keep);
      applyQ(Nt_.data(), ldN, r, rhoE, tauN_.data(), tmp_.data());
      p_.head(r) += tmp_.head(r);
    }
    const double pNorm = full ? p_.head(r).cwiseAbs().maxCoeff() : 0.0;
    if (full && iEnd > 0 && (pNorm > 0.0 || startViolated || nDepGuess > 0)) {
      const double pxNorm = rowMotion(iEnd);
      if (dualEligible && nGuess == 0) {
        stepEnded = true;
        for (int j = 0; j < iEnd; ++j) {
          if (fixed_[j] != 0 || ciNorm_[j] == 0.0) continue;
          const double end = cv_[j] + sAll_[j];
          stepViolates += end > hi_[j] + rowTol(j, hi_[j]) || end < lo_[j] - rowTol(j, lo_[j]);
        }
      }
      for (int j = 0; j < iEnd && full; ++j) {
        if (fixed_[j] != 0 || ciNorm_[j] == 0.0 || guessStamp_[j] == stamp_) continue;
        const double sj = sAll_[j];
        const double end = cv_[j] + sj;
        if (guessStamp_[j] == -stamp_ - 1) {  // a dependent guess row: met to rounding
          full = end <= hi_[j] + rowTol(j, hi_[j]) && end >= lo_[j] - rowTol(j, lo_[j]);
          continue;
        }
        if (state_[j] != 0) {  // outside its interval at the start: inside at the end
          full = end <= hi_[j] && end >= lo_[j];
          continue;
        }
        if (std::abs(sj) <= 1e-13 * ciNorm_[j] * pxNorm) continue;
        full = sj > 0.0 ? end <= hi_[j] : end >= lo_[j];
      }
      if (full) vz_.head(iEnd) = sAll_.head(iEnd);
    }
    if (full) {
      // The guess rows are at their bounds, weakly active (held, for the level's own rows);
      // nothing else is.
      for (int j = 0; j < iEnd; ++j) state_[j] = 0;
      for (int g = 0; g < nGuess; ++g) {
        const int j = guessAt(g);
        const signed char side = guessRow_[g] > 0 ? 1 : -1;
        if (guessStamp_[j] != stamp_) {  // dependent: active if it ended at its bound
          const double bnd = side > 0 ? hi_[j] : lo_[j];
          if (std::abs(cv_[j] + vz_[j] - bnd) > rowTol(j, bnd)) continue;
        }
        state_[j] = j >= iMid && options.holdSoftRows ? static_cast<signed char>(2 * side) : side;
      }
      forgetGuess = nGuess > 0 && rhoE + guessRank < r;
      z_.head(r) = p_.head(r);
      presetRank_ = rhoE;
      lsqRank_ = rhoE;
      status = SolveStatus::kOptimal;
      it = 1;
    } else {
      Ne_.topLeftCorner(r, cols) = Nt_.topLeftCorner(r, cols);
      tauE_.head(rhoE) = tauN_.head(rhoE);
      savedRank_ = rhoE;
    }
  }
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
      if (!ensure(j)) continue;
      dualRow_[mc] = j;
      Nd_.col(mc).head(r) = CZt_.col(j).head(r);
      cd_[mc] = cv_[j];
      lod_[mc] = lo_[j];
      hid_[mc] = hi_[j];
      tolD_[mc] = rowTol(j, std::max(lo_[j] == -kInf ? 0.0 : std::abs(lo_[j]),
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
      gd_.head(r).noalias() = B.transpose() * d_.head(mEq);
      gd_.head(r) = -gd_.head(r);
      const SolveStatus ds =
          dual_.solve(r, mc, Hd_.data(), static_cast<int>(Hd_.rows()), gd_.data(), Nd_.data(),
                      static_cast<int>(Nd_.rows()), cd_.data(), lod_.data(), hid_.data(),
                      tolD_.data(), options.maxIterations / 2);
      dualIterations = dual_.iterations();
      if (ds == SolveStatus::kOptimal) {
        for (int c = 0; c < mc; ++c) state_[dualRow_[c]] = 0;
        // The rows it holds are the ones the level's least-norm preference pushes against, as a
        // row blocking a primal step is: remembered alike (see the next tick's guess, below).
        for (int a = 0; a < dual_.numActive(); ++a) {
          const int j = dualRow_[dual_.activeRow(a)];
          state_[j] = static_cast<signed char>(dual_.activeSide(a));
          blockedRecently_[wOff + j] = kBlockMemory;
        }
      }
    }
  }

  int pendingBlocks = 0;  // blocked steps while warm rows were still pending
  bool lsqStale = false;  // a row joined the working set after the last least-squares solve
  constexpr int kPendingBlocks = 4;
  constexpr int kGuessAdds = 8;  // rows a blocked warm guess may be completed with (see below)
  int guessAdds = 0;
  bool forgetWeak = false;  // the optimum is that of a consistent level (see the end)
  int t = 0, nV = 0, rho = 0;
  // Factorisation of the working set of hard rows. `fact`: Nt_ (implicit Householder Q) or, when
  // `explicitQ`, Qd_/Rd_ (explicit Q, updated by Givens rotations when one row enters or leaves)
  // hold Nᵀ = Q R for the rows Seff_[0..rho) in that order.
  bool fact = false, explicitQ = false;
  const int ldQ = static_cast<int>(Qd_.rows());
  const bool updates = options.factorizationUpdates;
  // K = B Q₂ of the last least-squares step, kept across iterations (kq*): when a row enters or
  // leaves, the rotations that update Q₂ update K's columns too (O(mB r) instead of the O(mB r²)
  // product); valid while the factorisation is only updated and the least-squares rows are the
  // same (equality rows, and the same soft rows in the objective).
  bool kqValid = false;
  int kqMB = 0, kqNV = 0, kqUpdates = 0;
  constexpr int kKqUpdates = 32;  // updates before K is formed afresh (rounding)
  auto Q1 = [&]() { return Qd_.topLeftCorner(r, rho); };
  auto Q2 = [&]() { return Qd_.block(0, rho, r, r - rho); };
  auto makeExplicit = [&]() {
    Qd_.topLeftCorner(r, r).setIdentity();
    applyQtToRows(Nt_.data(), ldN, r, rho, tauN_.data(), Qd_.data(), ldQ, r);
    for (int c = 0; c < rho; ++c) Rd_.col(c).head(c + 1) = Nt_.col(c).head(c + 1);
    explicitQ = true;
  };
  // Appends row j (unit-scaled C_j Z) to the factorisation; false if it depends on the others.
  // The first row after a factorisation from scratch (on a warm tick, usually the one row that
  // completes the guess) joins the implicit Q as one more Householder column (Qᵀu, then a
  // reflector on its last r − ρ entries: what the QR does with a last column), without forming
  // Q, which costs about as much as that factorisation (bench hqp's momentum level: p99 tick
  // −8 µs). Later rows go by Givens rotations on the explicit Q: with Q implicit, each later
  // iteration's K = B Q₂ costs 4 mB r ρ flops instead of 2 mB r (r − ρ) (cold solves slower).
  constexpr int kImplicitAdds = 1;
  int implicitAdds = 0;
  // Q₂'s first column has joined Q₁ (a row entered): K = B Q₂ loses its first column.
  auto kqLoseFirstColumn = [&]() {
    for (int c = 0; c + 1 < r - rho; ++c) Kq_.col(c).head(kqMB) = Kq_.col(c + 1).head(kqMB);
    kqValid = ++kqUpdates < kKqUpdates;
  };
  auto addRow = [&](int j) {
    if (!explicitQ && implicitAdds > 0) {
      --implicitAdds;
      if (rho >= r) return false;
      Nt_.col(rho).head(r) = CZt_.col(j).head(r) * (1.0 / czNorm_[j]);
      double* col = Nt_.data() + static_cast<long>(rho) * ldN;
      applyQt(Nt_.data(), ldN, r, rho, tauN_.data(), col);
      if (!(Nt_.col(rho).segment(rho, r - rho).norm() > options.rankTol)) return false;
      tauN_[rho] = makeReflector(col + rho, r - rho);
      if (kqValid) {  // K = B Q₂ ← K H (the new reflector on Q₂'s columns)
        applyReflectorToRows(col + rho, tauN_[rho], Kq_.data(), Kq_.rows(), kqMB, r - rho);
        kqLoseFirstColumn();
      }
      Seff_[rho] = j;
      ++rho;
      return true;
    }
    if (!explicitQ) makeExplicit();
    tmp_.head(r - rho).noalias() = Q2().transpose() * CZt_.col(j).head(r);
    tmp_.head(r - rho) /= czNorm_[j];
    for (int i = r - rho - 1; i >= 1; --i) {
      const double a = tmp_[i - 1], b = tmp_[i];
      if (b == 0.0) continue;
      const double h = givensNorm(a, b), c = a / h, sn = b / h;
      tmp_[i - 1] = h;
      tmp_[i] = 0.0;
      rotateColumns(&Qd_(0, rho + i - 1), &Qd_(0, rho + i), r, c, sn);
      if (kqValid) rotateColumns(&Kq_(0, i - 1), &Kq_(0, i), kqMB, c, sn);
    }
    if (rho >= r || !(std::abs(tmp_[0]) > options.rankTol)) return false;
    if (kqValid) kqLoseFirstColumn();  // Q₂'s first column joins Q₁
    Rd_.col(rho).head(rho).noalias() = Q1().transpose() * CZt_.col(j).head(r);
    Rd_.col(rho).head(rho) /= czNorm_[j];
    Rd_(rho, rho) = tmp_[0];
    Seff_[rho] = j;
    ++rho;
    return true;
  };
  // Removes the row at position pos of the factorisation. With Q implicit, the first pos
  // reflectors are those of the rows before pos (the QR takes its columns in order), so they are
  // kept and only the rows after pos are factorised again, through them: on a warm tick the row
  // released is usually one of the last (rows in index order, limits last), where forming Q for
  // Givens rotations cost about as much as the working set's factorisation (bench hqp's p99 ticks:
  // the momentum level releases one limit row of its guess).
  auto dropRow = [&](int pos) {
    if (!explicitQ) {
      const int tail = rho - 1 - pos;
      double* T = Nt_.data() + static_cast<long>(pos) * ldN;
      for (int c = 0; c < tail; ++c) {
        const int j = Seff_[pos + 1 + c];
        Seff_[pos + c] = j;
        Nt_.col(pos + c).head(r) = CZt_.col(j).head(r) * (1.0 / czNorm_[j]);
      }
      applyQtToColumns(Nt_.data(), ldN, r, pos, tauN_.data(), T, ldN, tail);
      // The rows after pos stay independent of the others (to rounding): deferredQr() then
      // leaves them in their order. If it finds one dependent, the working set is factorised
      // from scratch at the next iteration instead, which drops it as usual.
      const int rk = tail > 0 ? deferredQr(T + pos, ldN, r - pos, tail, options.rankTol,
                                           permK_.data(), tauN_.data() + pos)
                              : 0;
      if (rk < tail) fact = false;
      rho = pos + rk;
      kqValid = false;
      return;
    }
    for (int c = pos; c + 1 < rho; ++c) Seff_[c] = Seff_[c + 1];
    deleteTriangularColumn(Rd_.data(), ldQ, rho, pos, Qd_.data(), ldQ, r);
    --rho;
    if (kqValid) {  // Q₁'s last column joins Q₂ in front: K gains B q as its first column
      for (int c = r - rho - 1; c >= 1; --c) Kq_.col(c).head(kqMB) = Kq_.col(c - 1).head(kqMB);
      Kq_.col(0).head(kqMB).noalias() = B_.topLeftCorner(kqMB, r) * Qd_.col(rho).head(r);
      kqValid = ++kqUpdates < kKqUpdates;
    }
  };
  // maxIterations bounds these iterations; a dual start has its own limit, half as many, so
  // that one that stops short does not take a solvable level to kMaxIterations.
  for (; presetRank_ < 0 && it < options.maxIterations; ++it) {
    t = 0;
    nV = 0;
    // Soft rows of this level: ±1 in the objective (V), ±2 held at their bound as hard rows.
    for (int j = iMid; j < iEnd; ++j)
      if (state_[j] == 1 || state_[j] == -1) V_[nV++] = j;

    if (!fact) {
      for (int j = 0; j < iMid; ++j)
        if (state_[j] != 0) S_[t++] = j;
      for (int j = iMid; j < iEnd; ++j)
        if (state_[j] == 2 || state_[j] == -2) S_[t++] = j;
      // Working set of hard rows: Nᵀ Π = Q R, rows scaled to unit norm.
      for (int c = 0; c < t; ++c) Nt_.col(c).head(r) = CZt_.col(S_[c]).head(r) / czNorm_[S_[c]];
      rho = t > 0 ? deferredQr(Nt_.data(), ldN, r, t, options.rankTol, permN_.data(), tauN_.data())
                  : 0;
      for (int c = rho; c < t; ++c) {  // dependent on the others
        state_[S_[permN_[c]]] = 0;
        depEpoch_[S_[permN_[c]]] = epoch_;
      }
      for (int i = 0; i < rho; ++i) Seff_[i] = S_[permN_[i]];
      fact = updates;
      explicitQ = false;
      kqValid = false;
      implicitAdds = kImplicitAdds;
    }

    // Rows of the working set that the current point does not meet yet (warm guesses).
    bool anyPending = false;
    for (int i = 0; i < rho; ++i) {
      const int j = Seff_[i];
      const double bnd = state_[j] > 0 ? hi_[j] : lo_[j];
      const double gap = bnd - (cv_[j] + vz_[j]);
      pending_[i] = std::abs(gap) > rowTol(j, bnd);
      anyPending = anyPending || pending_[i];
      delta_[i] = gap / czNorm_[j];
    }
    p0_.head(r).setZero();
    if (anyPending && explicitQ) {
      for (int i = 0; i < rho; ++i) tmp_[i] = delta_[i];
      solveUpperT(Rd_.data(), ldQ, rho, tmp_.data());
      p0_.head(r).noalias() = Q1() * tmp_.head(rho);
    } else if (anyPending) {
      for (int i = 0; i < rho; ++i) p0_[i] = delta_[i];
      solveUpperT(Nt_.data(), ldN, rho, p0_.data());
      applyQ(Nt_.data(), ldN, r, rho, tauN_.data(), p0_.data());
    }

    // The working set's nullspace is Q₂ = Q[:, ρ:], kept implicit: its products are formed by
    // applying the ρ reflectors (cheaper than forming Q₂).
    const int kdim = r - rho;
    // Soft rows of this level join the least-squares matrix.
    for (int a = 0; a < nV; ++a) {
      const int j = V_[a];
      // Violations count in the row's own scale: dist(C_j x, [l, u]) / ‖C_j‖ (docs/qp.md).
      const double s = std::sqrt(wi[j]) / ciNorm_[j];
      B_.row(mEq + a).head(r) = s * CZt_.col(j).head(r).transpose();
      d_[mEq + a] = s * ((state_[j] > 0 ? ui[j] : li[j]) - cv_[j]);
    }
    const int mB = mEq + nV;
    auto B = B_.topLeftCorner(mB, r);
    tmp_.head(r) = z_.head(r) + p0_.head(r);
    e_.head(mB).noalias() = B * tmp_.head(r);
    e_.head(mB) -= d_.head(mB);
    // Q₂ formed (backward accumulation, 4ρr(r − ρ), then products with it) when that is cheaper
    // than applying the ρ reflectors to the mB rows of B (4 mB r ρ): little freedom left.
    const bool q2Formed =
        !explicitQ && rho > 0 && kdim > 0 && kdim * (4.0 * rho + 2.0 * mB) < 4.0 * mB * rho;
    const bool reuseK = kqValid && fact && mB == kqMB && nV == kqNV &&
                        std::equal(V_.begin(), V_.begin() + nV, kqV_.begin());
    if (q2Formed) {
      auto W = Q2();
      W.setZero();
      W.bottomRows(kdim).setIdentity();
      accumulateQ2(r, rho, W);
    }
    if (reuseK) {
      K_.topLeftCorner(mB, kdim) = Kq_.topLeftCorner(mB, kdim);
    } else if (explicitQ || q2Formed) {
      K_.topLeftCorner(mB, kdim).noalias() = B * Q2();
    } else if (rho == 0) {
      K_.topLeftCorner(mB, r) = B;
    } else {
      // K = B Q₂: the reflectors applied from the right to all rows at once (column-wise), then
      // the columns ρ.. shifted to the front.
      K_.topLeftCorner(mB, r) = B;
      applyQtToRows(Nt_.data(), ldN, r, rho, tauN_.data(), K_.data(), static_cast<int>(K_.rows()),
                    mB);
      for (int c = 0; c < kdim; ++c) K_.col(c).head(mB) = K_.col(rho + c).head(mB);
    }
    if (!reuseK && fact) {
      Kq_.topLeftCorner(mB, kdim) = K_.topLeftCorner(mB, kdim);
      kqValid = true;
      kqMB = mB;
      kqNV = nV;
      kqUpdates = 0;
      std::copy(V_.begin(), V_.begin() + nV, kqV_.begin());
    }
    if (hasLinear && (explicitQ || q2Formed)) {
      h_.head(kdim).noalias() = Q2().transpose() * cLin_.head(r);
    } else if (hasLinear) {
      rowv_.head(r) = cLin_.head(r);
      applyQt(Nt_.data(), ldN, r, rho, tauN_.data(), rowv_.data());
      h_.head(kdim) = rowv_.segment(rho, kdim);
    }
    // Squared row norms of K (rowNorm_) and of B (norm2_), column by column (contiguous).
    const bool sortRows = mB > 1 && kdim > 0 && (hasLinear || mB >= kdim);  // see minNormLsqWide()
    if (rho > 0 || sortRows) {
      rowNorm_.head(mB).setZero();
      for (int c = 0; c < kdim; ++c) rowNorm_.head(mB) += K_.col(c).head(mB).cwiseAbs2();
    }
    // A row that the working set's nullspace annihilates (to rankTol of its own size: it depends
    // on the working set, e.g. a soft row parallel to a held one) cannot be moved by the step;
    // what is left of it is rounding, which the least squares would amplify into a huge step
    // (1e16 on an unsatisfiable level with opposite rows). It is zeroed.
    if (rho > 0) {
      auto bNorm2 = norm2_.head(mB);
      bNorm2.setZero();
      for (int c = 0; c < r; ++c) bNorm2 += B_.col(c).head(mB).cwiseAbs2();
      const double tol2 = options.rankTol * options.rankTol;
      for (int i = 0; i < mB; ++i)
        if (rowNorm_[i] <= tol2 * bNorm2[i]) {
          K_.row(i).head(kdim).setZero();
          rowNorm_[i] = 0.0;
        }
    }
    // Rows in decreasing norm: Householder QR with column pivoting is then accurate for rows of
    // very different scales (row-wise stability, Powell–Reid / Cox–Higham).
    if (sortRows) {
      for (int i = 0; i < mB; ++i) rowOrder_[i] = i;
      std::sort(rowOrder_.begin(), rowOrder_.begin() + mB,
                [&](int a, int b) { return rowNorm_[a] > rowNorm_[b]; });
      const int ldK = static_cast<int>(K_.rows());
      for (int c = 0; c < kdim; ++c) {
        const double* src = K_.data() + static_cast<long>(c) * ldK;
        double* dst = Ksort_.data() + static_cast<long>(c) * ldK;
        for (int i = 0; i < mB; ++i) dst[i] = src[rowOrder_[i]];
      }
      for (int i = 0; i < mB; ++i) rowNorm_[i] = e_[rowOrder_[i]];
      K_.topLeftCorner(mB, kdim) = Ksort_.topLeftCorner(mB, kdim);
      e_.head(mB) = rowNorm_.head(mB);
    }
    const bool ray = minNormLsq(mB, kdim, hasLinear, options.dualTol * linScale);
    if (ray && anyPending) {
      for (int i = 0; i < rho; ++i)
        if (pending_[i]) state_[Seff_[i]] = 0;
      fact = false;
      ++epoch_;
      continue;
    }
    if (explicitQ || q2Formed) {
      p_.head(r).noalias() = Q2() * q_.head(kdim);
    } else if (rho == 0) {
      p_.head(r) = q_.head(r);
    } else {
      p_.head(rho).setZero();
      p_.segment(rho, kdim) = q_.head(kdim);
      applyQ(Nt_.data(), ldN, r, rho, tauN_.data(), p_.data());
    }
    if (!ray) p_.head(r) += p0_.head(r);

    // Ratio test over the rows that are not in a working set.
    const bool guessing = anyPending && !ray && guessAdds < kGuessAdds;
    double endViolation = 0.0;  // largest violation (in the row's own scale) at the step's end
    int endRow = -1;
    signed char endSide = 0;
    double alpha = ray ? kInf : 1.0;
    int block = -1;
    signed char side = 0;
    const double pNorm = p_.head(r).cwiseAbs().maxCoeff();
    if (iEnd > 0 && pNorm > 0.0) {
      const double pxNorm = rowMotion(iEnd);
      for (int j = 0; j < iEnd; ++j) {
        if (state_[j] != 0 || fixed_[j] != 0 || (czStamp_[j] == stamp_ && czNorm_[j] == 0.0))
          continue;
        // Rows found dependent on the working set cannot block a step in its nullspace by more
        // than rounding; a step that also moves pending warm rows moves them too, so then they
        // are tested like any other (a rank-1 working set of one pending row and two rows
        // dependent on it let a last level step 0.5 through one of them).
        if (!anyPending && depEpoch_[j] == epoch_) continue;
        const double s = sAll_[j];
        if (std::abs(s) <= 1e-13 * ciNorm_[j] * pxNorm) continue;
        const double val = cv_[j] + vz_[j];
        if (s > 0.0 && hi_[j] < kInf) {
          const double a = std::max(0.0, hi_[j] - val) / s;
          if (a < alpha) {
            alpha = a;
            block = j;
            side = 1;
          }
          const double over = val + s - hi_[j];  // at the end of the step
          if (guessing && over > rowTol(j, hi_[j]) && over / ciNorm_[j] > endViolation) {
            endViolation = over / ciNorm_[j];
            endRow = j;
            endSide = 1;
          }
        } else if (s < 0.0 && lo_[j] > -kInf) {
          const double a = std::max(0.0, val - lo_[j]) / (-s);
          if (a < alpha) {
            alpha = a;
            block = j;
            side = -1;
          }
          const double under = lo_[j] - val - s;
          if (guessing && under > rowTol(j, lo_[j]) && under / ciNorm_[j] > endViolation) {
            endViolation = under / ciNorm_[j];
            endRow = j;
            endSide = -1;
          }
        }
      }
    }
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
      break;
    }
    if (alpha > 0.0) {
      z_.head(r) += alpha * p_.head(r);
      if (iEnd > 0 && pNorm > 0.0) vz_.head(iEnd) += alpha * sAll_.head(iEnd);
    }
    bool atMinimiser = false;
    lsqStale = false;
    if (block >= 0) {
      // Warm rows not reached yet stay in the working set: the next step aims at them again
      // with the blocking row added (each block adds an independent row, so this ends). They
      // are dropped, and found again by the ratio test if they matter, only after more than
      // kPendingBlocks blocked steps. Dropping them whenever a step was blocked early (α < ½,
      // session 3's rule) made some ticks of slow drift re-add 20–90 rows one by one
      // (test WarmGuessSurvivesABlockedFirstStep). A zero step (a row already at its bound)
      // says nothing about the guess.
      auto dropPending = [&]() {
        for (int i = 0; i < rho; ++i) {
          if (!pending_[i]) continue;
          const int j = Seff_[i];
          const double bnd = state_[j] > 0 ? hi_[j] : lo_[j];
          if (std::abs(bnd - (cv_[j] + vz_[j])) > rowTol(j, bnd)) {
            state_[j] = 0;
            fact = false;
            ++epoch_;
          }
        }
      };
      // Without factorisation updates every iteration refactorises the working set, which
      // cannot tell a blocking row that depends on it from an independent one before the next
      // step: the pending rows are dropped at the first block (else a dependent row blocking
      // with the pending rows' motion cycled to the iteration limit).
      const bool positive = alpha > 1e-12;
      if (anyPending && (!updates || (positive && ++pendingBlocks > kPendingBlocks))) dropPending();
      // Blocked within rounding of the full step: the point is the minimiser on the working set
      // and stays so with the blocking row held at its bound (or passed over), so the
      // multipliers are checked now rather than after another, zero-length step. Warm ticks
      // meet this every other tick: a row reaching its bound together with the guessed ones.
      const bool full = !ray && 1.0 - alpha <= 1e-12;
      if (ensure(block)) {
        // A soft row of this level that reaches its bound is held there as a hard row (its
        // factors updated, not the least-squares matrix refactorised) until its multiplier asks
        // for a violation (then it joins the objective) or for the inside (then it leaves).
        const bool hold = block >= iMid && options.holdSoftRows;
        if (!minNorm) blockedRecently_[wOff + block] = kBlockMemory;
        state_[block] = hold ? static_cast<signed char>(2 * side) : side;
        if (fact && (block < iMid || hold)) {
          if (addRow(block)) {
            atMinimiser = full;
            lsqStale = full;  // lsqRank_ is of B Q₂ without this row
          } else if (hold) {
            state_[block] = side;  // dependent on the working set: in the objective instead
          } else if (anyPending && !full) {
            // Dependent on the working set, but the step also moves the pending (guessed) rows,
            // and with them this row: the guess and this row's bound do not go together. The
            // pending rows are dropped; the next step stays in the working set's nullspace.
            // (Passing the row over instead let a lower level step through five such rows of
            // the contact level, 3.9 N·m of torque over its limit, humanoid single-leg t=10.169.)
            state_[block] = 0;
            dropPending();
          } else {
            // Dependent on the working set (to rankTol): it cannot block a step in the working
            // set's nullspace by more than rounding, so it is passed over until a row leaves.
            state_[block] = 0;
            depEpoch_[block] = epoch_;
            atMinimiser = full;
          }
        }
      }
      if (!atMinimiser) continue;
    }

    // Full step: z minimises the level on its working set. Check the multipliers.
    e_.head(mB).noalias() = B * z_.head(r);
    e_.head(mB) -= d_.head(mB);
    grad_.head(r).noalias() = B.transpose() * e_.head(mB);
    if (hasLinear) grad_.head(r) += cLin_.head(r);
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
    tmp2_.head(mB) = d_.head(mB).cwiseAbs();
    tmp2_.head(mB).noalias() += B.cwiseAbs() * z_.head(r).cwiseAbs();
    for (int c = 0; c < r; ++c)
      termScale = std::max(termScale, B.col(c).cwiseAbs().dot(tmp2_.head(mB)));
    const double tolD = options.dualTol * std::max(grad_.head(r).cwiseAbs().maxCoeff(), linScale) +
                        1e-14 * termScale;
    if (explicitQ) {
      tmp_.head(rho).noalias() = Q1().transpose() * grad_.head(r);
      solveUpper(Rd_.data(), ldQ, rho, tmp_.data());
    } else {
      for (int i = 0; i < r; ++i) tmp_[i] = grad_[i];
      applyQt(Nt_.data(), ldN, r, rho, tauN_.data(), tmp_.data());
      solveUpper(Nt_.data(), ldN, rho, tmp_.data());
    }
    int worst = -1;
    bool toObjective = false;  // the worst is a held soft row that asks to be violated
    double worstViol = tolD;
    for (int i = 0; i < rho; ++i) {
      const int j = Seff_[i];
      const double lamHat = tmp_[i];
      lambda_[j] = lamHat / czNorm_[j];
      const double viol = state_[j] < 0 ? -lamHat : lamHat;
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
      const int j = V_[a];
      const double bnd = state_[j] > 0 ? ui[j] : li[j];
      const double w = cv_[j] + vz_[j] - bnd;
      const double we = wi[j] / (ciNorm_[j] * ciNorm_[j]);
      lambda_[j] = -we * w;
      // A soft row's multiplier is its violation: its sign is judged in the row's own units
      // (scale-invariant), its size against the others in gradient units.
      const double wrong = state_[j] > 0 ? -w : w;
      const double gradTol = sticky_[j] == stamp_ ? 1e3 * tolD : tolD;
      const bool release = wrong > rowTol(j, bnd) || we * wrong * czNorm_[j] > gradTol;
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
          const int j = Seff_[i];
          if (j >= iMid) continue;  // held soft rows leave the working set on either sign
          const double right = state_[j] < 0 ? tmp_[i] : -tmp_[i];
          if (right > tolStrong) fixList_[nFix_++] = j;
        }
        for (int a = 0; a < nV; ++a) {
          const int j = V_[a];
          const double bnd = state_[j] > 0 ? ui[j] : li[j];
          const double w = cv_[j] + vz_[j] - bnd;
          if ((state_[j] > 0 ? w : -w) > rowTol(j, bnd)) fixList_[nFix_++] = j;
        }
        // Every multiplier of rounding size, no row left violated, and freedom left beside the
        // working set and the level's rows: the level is consistent and its optimum is not
        // unique. The higher levels' rows it happened to reach, which have not blocked a step
        // of this level recently, are left out of its next guess.
        forgetWeak = nFix_ == 0 && !lsqStale && rho + lsqRank_ < r;
        for (int i = 0; i < rho && forgetWeak; ++i) forgetWeak = std::abs(tmp_[i]) <= tolStrong;
        // Every row of the working set and of the objective fixed, and together they span z:
        // no freedom is left, which the factors already show (no elimination QR needed).
        fixesAll_ = !lsqStale && nFix_ == rho + nV && rho + lsqRank_ == r;
      }
      break;
    }
    if (worst >= iMid && (state_[worst] == 2 || state_[worst] == -2)) {
      // A held soft row: into the objective (still at its bound) or out of the working set.
      state_[worst] = toObjective ? static_cast<signed char>(state_[worst] / 2) : 0;
      ++epoch_;
      if (fact) {
        int pos = 0;
        while (Seff_[pos] != worst) ++pos;
        dropRow(pos);
      }
    } else if (worst >= iMid) {
      // A soft row leaves at the side of its interval where it now is (normally inside).
      const double val = cv_[worst] + vz_[worst];
      const signed char was = state_[worst];
      state_[worst] = 0;
      if (was > 0 && val < li[worst]) state_[worst] = -1;
      if (was < 0 && val > ui[worst]) state_[worst] = 1;
    } else {
      state_[worst] = 0;
      ++epoch_;  // the working set lost a row: dependent rows may block again
      if (fact) {
        int pos = 0;
        while (Seff_[pos] != worst) ++pos;
        dropRow(pos);
      }
    }
    lambda_[worst] = 0.0;
    lastReleased = worst;
  }
  // Rows not in a working set carry no multiplier.
  for (int j = 0; j < iEnd; ++j)
    if (state_[j] == 0) lambda_[j] = 0.0;

  rep.iterations = it + dualIterations;
  rep.dualIterations = dualIterations;
  int active = 0;
  for (int j = 0; j < iEnd; ++j) active += state_[j] != 0;
  rep.activeConstraints = active;

  applyZ(z_.data(), zx_.data());
  x_ += zx_.head(n_);
  // C x at the new x: vz_ = C Z z accumulated step by step (one pass over the rows fewer per
  // stage than recomputing them).
  for (int j = 0; j < iEnd; ++j) cv_[j] += vz_[j];
  // This level's rows become hard for the levels below, relaxed by their optimal violation.
  relaxByViolation(iMid, iEnd, cv_.data());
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
      if (!forgotten && j < iMid && blockedRecently_[wOff + j] == 0 && warm_[wOff + j] != 0) {
        warm_[wOff + j] = 0;
        forgotten = true;
      }
    };
    for (int i = 0; i < rho && forgetWeak; ++i) forgetIfWeak(Seff_[i]);
    for (int g = 0; g < nGuess && forgetGuess; ++g) forgetIfWeak(guessAt(g));  // direct step's
    for (int j = 0; j < iEnd; ++j)
      if (blockedRecently_[wOff + j] > 0) --blockedRecently_[wOff + j];
    warmValid_[k] = 1;
    consistent_[k] = status == SolveStatus::kOptimal && nFix_ == 0;
  }
  return status;
}


}  // namespace mocca::qp::detail
