#include "cascade.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "householder.hpp"

namespace mocca::qp::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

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
      dual_(std::max(n, 1), std::max(maxIneqRows, 1)),
      // Columns of N: a working set (≤ maxIneq rows) or a level's rows to eliminate (its
      // equality rows, a linear term and the inequality rows it fixes).
      ws_(std::max(n, 1), std::max({std::max(n, 1), maxEqRows + maxIneqRows + 1, 1}) + 1, maxB_,
          std::max(maxIneqRows, 1)),
      basis_(n) {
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
  zInX_.setZero(nn);
  x_.setZero(nn);
  CZt_.setZero(nn, mi);
  czStamp_.assign(mi, -1);
  sticky_.assign(mi, -1);
  stepX_.setZero(nn);
  czNorm_.setZero(mi);
  ciNorm_.setZero(mi);
  aeNorm_.setZero(std::max(maxEq_, 1));
  rowValue_.setZero(mi);
  rowChange_.setZero(mi);
  rowProducts_.setZero(mi);
  lo_.setZero(mi);
  hi_.setZero(mi);
  lambda_.setZero(mi);
  state_.assign(mi, kFree);
  fixed_.assign(mi, 0);
  fixList_.assign(mi, 0);
  fixLambda_.setZero(mi);
  warm_.assign(static_cast<size_t>(maxLevels_ + 1) * mi, kFree);
  warmValid_.assign(maxLevels_ + 1, 0);
  lastActive_.assign(mi, kFree);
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
  // Sizes the factor's storage. Not `lltC_ = LLT(nn)`: Eigen 3.4's LLT(size) leaves info()
  // unset, and the move assignment reads it (undefined behaviour; UBSan reports it).
  lltC_.compute(Eigen::MatrixXd::Identity(nn, nn));
  sigEq_.assign(maxLevels_ + 2, -1);
  sigIneq_.assign(maxLevels_ + 2, -1);

  // Columns of ws_.N: a working set (≤ maxIneq rows) or a level's rows to eliminate (its equality
  // rows, a linear term and the inequality rows it fixes).
  const int wide = std::max({nn, maxEq_ + maxIneq_ + 1, 1}) + 1;
  eqQr_.setZero(nn, std::max(maxEq_, 1));
  eqTau_.setZero(std::max(maxEq_, 1));
  rowv_.setZero(nn + 1);
  B_.setZero(maxB_, nn);
  K_.setZero(maxB_, nn);
  Ksort_.setZero(maxB_, nn);
  Yw_.setZero(nn, nn);
  rowNorm_.setZero(maxB_);
  rowOrder_.assign(maxB_, 0);
  lsqTarget_.setZero(maxB_);
  tauK_.setZero(nn);
  tauZ_.setZero(nn);
  norm2_.setZero(2 * std::max(wide, maxB_) + 2);
  lsqResidual_.setZero(maxB_);
  linearQ2_.setZero(nn);
  linearRz_.setZero(nn);
  stepQ2_.setZero(nn);
  z_.setZero(nn);
  step_.setZero(nn);
  guessStep_.setZero(nn);
  work_.setZero(std::max(nn, maxB_) + 1);
  termSize_.setZero(std::max(nn, maxB_) + 1);
  lsqSolution_.setZero(std::max(nn, maxB_) + 1);
  directRhs_.setZero(std::max(nn, maxB_) + 1);
  grad_.setZero(nn);
  linearZ_.setZero(nn);
  pendingGap_.setZero(nn);
  permK_.assign(nn, 0);
  S_.assign(mi, 0);
  V_.assign(mi, 0);
  kqV_.assign(mi, 0);
  eqRow_.assign(std::max(maxEq_, 1), 0);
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
  ineqValues(0, mI, g.data(), rowProducts_.data());
  if (!(violation(rowProducts_.data()) < at0)) return false;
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

  // The base of Z is I until a stage forms Z (basis_.identity: basis_.Z is not read; the
  // eliminations' reflectors may be pending on it, see "Deferred eliminations").
  basis_.identity = true;
  basis_.zOff = 0;
  cvRows_ = 0;
  basis_.r = n_;
  basis_.rBase = n_;
  basis_.nPend = 0;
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
  std::fill(state_.begin(), state_.begin() + std::max(mI, 1), kFree);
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
    rep.freedom = basis_.r;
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
        const signed char side = fixed_[j] != 0 ? fixed_[j] : static_cast<signed char>(state_[j]);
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
  for (int j = 0; j < mI; ++j) lastActive_[j] = static_cast<RowState>(result.active[j]);
  if (mE > 0) lsqResidual_.head(mE).noalias() = AeT.leftCols(mE).transpose() * x_;
  ineqValues(0, mI, x_.data(), rowProducts_.data());
  for (int k = 0; k < L; ++k) {
    LevelReport& rep = result.levels[k];
    double r2 = 0.0;
    for (int i = eqBegin[k]; i < eqBegin[k + 1]; ++i) {
      const double ri = lsqResidual_[i] - be[i];
      r2 += ri * ri;
    }
    double s2 = 0.0;
    for (int j = ineqBegin[k]; j < ineqBegin[k + 1]; ++j) {
      const double c = rowProducts_[j];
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
  Stage s;
  s.k = k;
  s.minNorm = minNorm;
  s.rep = &rep;
  ws_.reset();
  if (beginStage(s)) return SolveStatus::kOptimal;
  projectStage(s);
  seedActiveSet(s);
  directStep(s);
  dualStart(s);
  iterate(s);
  finishStage(s);
  return s.status;
}

double Cascade::startExtra(int mEq, int iEnd, const RowState* guess) const {
  double extra = 0.0;
  for (int i = 0; i < mEq; ++i) extra += basis_.pendingExtra(aeNnz_[eqRow_[i]]);
  if (guess != nullptr)
    for (int j = 0; j < iEnd; ++j)
      if (guess[j] != 0 && fixed_[j] == 0) extra += basis_.pendingExtra(ciNnz_[j]);
  return extra;
}

// Shrinks the nullspace basis by this level's equality rows and the inequality rows it fixes:
// Z ← Z Q₂ with (rows · Z)ᵀ Π = Q R.
void Cascade::eliminate(int k, LevelReport& rep) {
  const int m = mEqRows_;  // the stage's non-zero equality rows, eqRow_[0..m)
  const int r = basis_.r;
  if ((m == 0 && nFix_ == 0 && k != linearLevel) || r == 0) return;
  // The inequality rows this level fixes are held at their side by the levels below.
  for (int f = 0; f < nFix_; ++f) {
    const int j = fixList_[f];
    fixed_[j] = state_[j] > 0 ? 1 : -1;
    fixLambda_[j] = lambda_[j];
  }
  if (fixesAll_ && k != linearLevel) {
    basis_.clear();  // no freedom left: Z is not needed any more
    rep.rank = r;
    return;
  }
  const int ldN = static_cast<int>(ws_.N.rows());
  int rho = 0;
  if (presetRank_ >= 0) {
    rho = presetRank_;  // the stage's direct step factorised exactly these rows (nothing fixed)
  } else if (savedRank_ >= 0 && nFix_ == 0 && k != linearLevel) {
    // The stage factorised exactly these rows before its iterations (and fixed no other row).
    rho = savedRank_;
    ws_.N.topLeftCorner(r, m) = eqQr_.topLeftCorner(r, m);
    ws_.tau.head(rho) = eqTau_.head(rho);
  } else {
    int cols = 0;
    // The projected rows A_i Z are still in B_ (rows 0..m of this stage, weighted by √w; zero
    // where the projection was negligible, which the rank decision below would not pick either).
    for (int i = 0; i < m; ++i) {
      const int e = eqRow_[i];
      ws_.N.col(cols).head(r) = B_.row(i).head(r).transpose() / (sqrtWe[e] * aeNorm_[e]);
      ++cols;
    }
    // A linear term is part of the level's value too: the optimal set keeps cᵀx (c ⟂ the rows).
    if (k == linearLevel) {
      const double cn = linear.norm();
      if (cn > 0.0) {
        basis_.projectRow(linear.data(), -1, nullptr, nullptr, ws_.N.col(cols).data());
        ws_.N.col(cols).head(r) /= cn;
        ++cols;
      }
    }
    // The inequality rows this level fixed (projected and scaled during the stage).
    for (int f = 0; f < nFix_; ++f) {
      const int j = fixList_[f];
      ws_.N.col(cols).head(r) = CZt_.col(j).head(r) / czNorm_[j];
      ++cols;
    }
    rho = cols > 0 ? pivotedQr(ws_.N.data(), ldN, r, cols, 0.0, options.rankTol, ws_.perm.data(),
                               ws_.tau.data(), norm2_.data())
                   : 0;
  }
  // Z ← Z Q₂ (n × (r − ρ)), deferred: the ρ reflectors join the pending ones (acting on base
  // coordinates [S, R₀), S = basis_.nPend), applied to the rows later levels project, and to Z when
  // a stage forms it (basis_.materialise()). No freedom left: Z is not needed any more.
  basis_.eliminate(ws_.N.data(), ldN, ws_.tau.data(), rho);
  rep.rank = rho;
}

}  // namespace mocca::qp::detail
