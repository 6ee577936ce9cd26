#pragma once
// The engine shared by HqpSolver and QpSolver (internal to mocca_qp): a cascade of least-squares
// levels solved by nullspace elimination and a primal active-set method. The caller stages the
// rows in the public buffers (sized at construction), then calls run(). See docs/qp.md.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "crash_start.hpp"
#include "dual_start.hpp"
#include "mocca/qp/hqp_solver.hpp"
#include "nullspace_basis.hpp"
#include "working_set_qr.hpp"

namespace mocca::qp::detail {

/// checkProblem(), optionally without the pass over the matrices' entries (HqpSolver checks
/// those while staging them).
InputCheck checkProblem(const HqpProblem& problem, bool matrixEntries);

/// The state of an inequality row in a stage (Cascade::state_), in a level's guess (warm_), and of
/// a row a higher level fixed (fixed_: kFree, kAtUpper or kAtLower). Its sign is the side: > 0
/// the upper bound, < 0 the lower (use isUpper(), isLower()).
enum RowState : signed char {
  kFree = 0,          ///< not in the working set nor in the objective
  kAtUpper = 1,       ///< a hard row in the working set at its upper bound; a soft row (of the
                      ///< stage's level) above it, in the objective
  kAtLower = -1,      ///< the same at the lower bound
  kHeldAtUpper = 2,   ///< a soft row held at its upper bound as a hard row of the working set
  kHeldAtLower = -2,  ///< the same at the lower bound
};
/// At (or held at) the upper bound; at (or held at) the lower bound.
inline bool isUpper(RowState s) { return s == kAtUpper || s == kHeldAtUpper; }
inline bool isLower(RowState s) { return s == kAtLower || s == kHeldAtLower; }
/// kAtUpper for side > 0, else kAtLower.
inline RowState atSide(int side) { return side > 0 ? kAtUpper : kAtLower; }
/// kHeldAtUpper for side > 0, else kHeldAtLower.
inline RowState heldAtSide(int side) { return side > 0 ? kHeldAtUpper : kHeldAtLower; }
inline bool isHeld(RowState s) { return s == kHeldAtUpper || s == kHeldAtLower; }
/// At a bound and not held: a hard row in the working set, or a soft row in the objective.
inline bool isAtBound(RowState s) { return s == kAtUpper || s == kAtLower; }
/// A held soft row released into the objective at the same side.
inline RowState unheld(RowState s) { return isUpper(s) ? kAtUpper : kAtLower; }
/// The side of a state as HqpResult::active reports it: +1 upper, −1 lower, 0 free.
inline int sideOf(RowState s) { return isUpper(s) ? 1 : isLower(s) ? -1 : 0; }
/// The state HqpResult::active's side gives (kAtUpper, kAtLower or kFree).
inline RowState stateOfSide(int side) { return side > 0 ? kAtUpper : side < 0 ? kAtLower : kFree; }

class Cascade {
 public:
  Cascade(int n, int maxLevels, int maxEqRows, int maxIneqRows, const HqpOptions& options);

  // ---- staging (filled by the caller before run()) ----
  int numLevels = 0;
  /// n × maxEq: the equality rows of all levels stacked, one per column (written by stageEq(),
  /// or directly and then analyseEq()).
  Eigen::MatrixXd AeT;
  Eigen::VectorXd be;          ///< targets
  Eigen::VectorXd sqrtWe;      ///< square roots of the weights
  Eigen::MatrixXd CiT;         ///< n × maxIneq: the inequality rows, one per column (as AeT)
  Eigen::VectorXd li, ui;      ///< bounds (±inf allowed)
  Eigen::VectorXd wi;          ///< weights of the violations
  std::vector<int> eqBegin;    ///< level k owns equality rows [eqBegin[k], eqBegin[k+1])
  std::vector<int> ineqBegin;  ///< level k owns inequality rows [ineqBegin[k], ineqBegin[k+1])
  Eigen::VectorXd linear;      ///< n: linear objective term cᵀx of level linearLevel
  int linearLevel = -1;        ///< −1: no linear term anywhere
  /// Stage whose active set and multipliers go to the result; −1: the last stage that optimised.
  int multiplierStage = -1;
  HqpOptions options;

  /// Stages rows [at, at + m) from the m × n matrix `rows` (transposed into AeT / CiT, with
  /// their norms and sparsity, in one pass). Returns false if an entry is not finite.
  bool stageEq(int at, const Eigen::MatrixXd& rows);
  bool stageIneq(int at, const Eigen::MatrixXd& rows);
  /// Records norms and sparsity of rows [at, at + m) written into AeT / CiT directly.
  void analyseEq(int at, int m);
  void analyseIneq(int at, int m);

  /// Solves the staged cascade into `result` (x, levels, minimalNorm, active, lambda, iterations,
  /// status). `result` must have been sized by prepareResult().
  void run(HqpResult& result);
  void prepareResult(HqpResult& result) const;
  void resetWarm();

  /// What staging recorded of row `row` of AeT (eq) or CiT: its norm, its non-zeros (−1: more
  /// than n/4, dense) and, when sparse, their indices and values (cascade_rows.cpp).
  double rowNorm(bool eq, int row) const { return (eq ? aeNorm_ : ciNorm_)[row]; }
  int rowNonZeros(bool eq, int row) const { return (eq ? aeNnz_ : ciNnz_)[row]; }
  const int* rowIndices(bool eq, int row) const {
    return (eq ? aeIdx_ : ciIdx_).data() + static_cast<size_t>(row) * (sparseCap_ + 1);
  }
  const double* rowValues(bool eq, int row) const {
    return (eq ? aeVal_ : ciVal_).data() + static_cast<size_t>(row) * (sparseCap_ + 1);
  }
  /// C_j x for the inequality rows j in [begin, end) (from their recorded non-zeros when sparse).
  void rowValuesAt(int begin, int end, const double* x, double* out) const {
    ineqValues(begin, end, x, out);
  }

  int n() const { return n_; }
  const Eigen::VectorXd& startPoint() const { return xStart_; }
  int maxLevels() const { return maxLevels_; }
  int maxEqRows() const { return maxEq_; }
  int maxIneqRows() const { return maxIneq_; }

 private:
  /// The unit tests of the pieces that work on the cascade's own buffers
  /// (tests/qp/cascade_lsq_test.cpp: the least-squares step).
  friend struct CascadeTestAccess;
  static constexpr unsigned char kBlockMemory = 100;  // solves a blocking row stays in the guess
  static constexpr int kDirectGuess = 8;    // guess rows the direct step may hold (directStep())
  static constexpr int kPendingBlocks = 4;  // blocked steps before pending warm rows are dropped
  static constexpr int kGuessAdds = 8;      // rows a blocked warm guess may be completed with
  /// What one stage (a level, or the least-norm stage) shares between the pieces of
  /// solveStage(): its rows, its start, and the state of its active-set iterations.
  struct Stage {
    // The stage's rows (beginStage()).
    int k = 0;
    bool minNorm = false;
    LevelReport* rep = nullptr;
    int r = 0;               ///< dimension of z (columns of Z)
    int iMid = 0, iEnd = 0;  ///< inequality rows [0, iMid) hard (higher levels'), [iMid, iEnd) soft
    int mEq = 0;             ///< the stage's non-zero equality rows (eqRow_), or n
    bool eqContiguous = false, hasLinear = false;
    double tolP = 0.0, xScale = 0.0;  ///< rowTol()'s primal tolerance and size of x
    // Its projection (projectStage()).
    long wOff = 0;           ///< offset of the level's rows in warm_ and blockedRecently_
    bool warm = false;       ///< the level starts from a guess
    double pendSpent = 0.0;  ///< flops spent on projections through pending reflectors
    double linScale = 0.0;   ///< ‖Zᵀc‖∞ of the linear term (0 without one)
    // Its start (startStage() and the start policies, kLevelStarts).
    bool startViolated = false;    ///< a row of this level is outside its interval at the start
    bool consistentGuess = false;  ///< the level's last solve was consistent (consistent_)
    int nGuessed = 0;              ///< a consistent level's guess rows recorded in guessRow_
    int higherActive = 0;    ///< rows active at the higher level's optimum (a cold level's seeds)
    int dualIterations = 0;  ///< the dual start's iterations
    bool dualEligible = false;  ///< the dual start may be taken (a cold level of equalities)
    bool stepEnded = false;     ///< the direct step was computed and its end checked on every row
    int stepViolates = 0;       ///< rows outside their intervals at the direct step's end
    int ldN = 0;                ///< leading dimension of ws_.N
    SolveStatus status = SolveStatus::kMaxIterations;  ///< kOptimal once the stage is solved
    int it = 0;                ///< primal iterations (the direct step counts one)
    int lastReleased = -1;     ///< the row the last multiplier check released (ratioTest())
    bool emptyStart = false;   ///< the direct step is tried (directStepApplies())
    int nGuess = 0;            ///< guess rows the direct step holds (guessRow_[0..nGuess))
    int nDepGuess = 0;         ///< of them, dependent on the others
    int guessRank = 0;         ///< of them, independent ones (directStepToGuess())
    bool forgetGuess = false;  ///< the direct step met a consistent level's guess, freedom left
    // The active-set iterations (iterate()).
    int pendingBlocks = 0;    ///< blocked steps while warm rows were still pending
    bool lsqStale = false;    ///< a row joined the working set after the last least-squares solve
    int guessAdds = 0;        ///< rows a blocked warm guess was completed with (ratioTest())
    bool forgetWeak = false;  ///< the optimum is that of a consistent level (finishStage())
    int t = 0;                ///< hard rows in the working set, hardRows_[0..t)
    int nV = 0;               ///< soft rows in the objective, softRows_[0..nV)
    int ldQ = 0;              ///< leading dimension of ws_.Q
    bool updates = false;     ///< options.factorizationUpdates
    // One iteration's step and ratio test.
    bool anyPending = false;    ///< working-set rows the point does not meet yet (pendingStep())
    bool ray = false;           ///< the least-squares step is a descent ray (unbounded direction)
    bool guessing = false;      ///< a blocked step completes the warm guess (ratioTest())
    int mB = 0;                 ///< rows of the least-squares matrix B (equality and soft rows)
    double endViolation = 0.0;  ///< the largest violation at the step's end, in the row's scale
    double alpha = 0.0;         ///< the step length the ratio test allows
    double pNorm = 0.0;         ///< ‖p‖∞ of the step
    int endRow = -1;            ///< the row violated most at the step's end (−1: none)
    int block = -1;             ///< the blocking row (−1: none)
    int worst = -1;             ///< the row the multiplier check releases (−1: optimal)
    signed char endSide = 0, side = 0;  ///< endRow's and block's side (+1 upper, −1 lower)
    bool toObjective = false;           ///< the worst is a held soft row asking to be violated
  };
  /// Solves stage k (the least-norm stage when minNormStage): its rows, the level's start
  /// policies in turn, the iterations, its end.
  SolveStatus solveStage(int k, bool minNormStage, LevelReport& report);
  /// A start policy of a level (start_policies.cpp): whether it applies to the stage as the
  /// policies before it left it (it may record what its start needs), and the start it takes:
  /// an initial active set, or the level's optimum (Stage::status kOptimal, which ends the loop).
  struct LevelStart {
    const char* name;
    bool (Cascade::*applies)(Stage&);
    void (Cascade::*take)(Stage&);
  };
  static const LevelStart kLevelStarts[4];
  // The pieces of solveStage(), in their order (cascade_stage.cpp, start_policies.cpp,
  // cascade_iterate.cpp).
  /// The stage's rows; true if it is skipped (no freedom, or nothing to optimise).
  bool beginStage(Stage& s);
  /// Forms Z if the stage's rows would cost more through the pending reflectors; projects the
  /// equality rows into B_, lsqTarget_; C x, and the linear term.
  void projectStage(Stage& s);
  /// Projects inequality row j onto Z (once a stage); false if it is fixed by higher levels.
  bool ensureProjected(Stage& s, int j);
  /// The state of a stage's start before the policies (no step, no iteration, nothing solved).
  void startStage(Stage& s);
  /// Warm: the guess is the previous solution's active set or the level's own last one.
  bool warmGuessApplies(Stage& s);
  void warmGuess(Stage& s);
  /// Cold: the guess is the higher level's active set (options.seedFromHigherLevel).
  bool higherLevelApplies(Stage& s);
  void higherLevelGuess(Stage& s);
  /// After either guess: rows it cannot hold leave it, the rows the start violates join the
  /// objective, a consistent level's guess is recorded for the direct step.
  void admitStartRows(Stage& s);
  /// The direct step from the QR of the level's equality rows (docs/qp.md, step 1): tried on a
  /// level of equality rows with an empty initial working set (or a few guess rows to hold).
  bool directStepApplies(Stage& s);
  void directStep(Stage& s);
  /// The direct step's guess rows put at their bounds (step_ += Q [0; y₂]); returns guessRank.
  void directStepToGuess(Stage& s, int rhoE);
  /// Whether the direct step's end (step_) holds every row it must; rowChange_ ← the rows' motion.
  bool directStepEnds(Stage& s, bool full);
  /// The dual start of a cold level (dual_start.hpp): where many rows are likely to be active.
  bool dualStartApplies(Stage& s);
  void dualStart(Stage& s);
  /// The primal active-set iterations, and their pieces.
  void iterate(Stage& s);
  void formWorkingSet(Stage& s);
  void pendingStep(Stage& s);
  /// The least-squares step step_ on the working set's nullspace; false: start the next iteration.
  bool leastSquaresStep(Stage& s);
  void ratioTest(Stage& s);
  /// What takeStep() leaves the iteration to do.
  enum class StepOutcome { kNextIteration, kStop, kCheckMultipliers };
  /// Takes the step to its block: kStop on an unbounded ray, kCheckMultipliers at the working
  /// set's minimiser, else kNextIteration.
  StepOutcome takeStep(Stage& s);
  /// At the working set's minimiser: the multipliers; true if optimal (the stage ends).
  bool checkMultipliers(Stage& s);
  void releaseWorst(Stage& s);
  void dropPending(Stage& s);
  /// Row j (CZt_, czNorm_) into / out of the working set's QR (ws_).
  bool addRow(Stage& s, int j);
  void dropRow(Stage& s, int pos);
  /// x += Z z; the level's rows relaxed for the levels below; its next warm guess.
  void finishStage(Stage& s);
  /// Feasibility tolerance of row j: relative to its bound and to the size of its terms.
  double rowTol(const Stage& s, int j, double bnd) const {
    return s.tolP * std::max(std::abs(bnd), ciNorm_[j] * s.xScale);
  }
  int guessAt(int g) const { return guessRow_[g].row; }
  /// Row j takes no part in a stage: constant (zero norm) or fixed by a higher level.
  bool inert(int j) const { return fixed_[j] != kFree || ciNorm_[j] == 0.0; }
  /// Value c of row j above its upper bound (below its lower one) by more than rowTol().
  bool aboveUpper(const Stage& s, int j, double c) const {
    return c > upper_[j] + rowTol(s, j, upper_[j]);
  }
  bool belowLower(const Stage& s, int j, double c) const {
    return c < lower_[j] - rowTol(s, j, lower_[j]);
  }
  /// The direct step's column c of M (first r entries) and right-hand side directRhs_[c]: a row's
  /// coefficients and target, both times scale (the row unit-scaled).
  template <class Coefficients>
  void scaledColumn(Eigen::MatrixXd& M, int c, int r, const Coefficients& a, double target,
                    double scale) {
    M.col(c).head(r) = a * scale;
    directRhs_[c] = target * scale;
  }
  auto Q1(const Stage& s) { return ws_.Q.topLeftCorner(s.r, ws_.rank); }
  auto Q2(const Stage& s) { return ws_.Q.block(0, ws_.rank, s.r, s.r - ws_.rank); }
  bool minNormLsq(int mB, int kdim, bool hasLinear, double rayTol);
  void minNormLsqWide(int mB, int kdim);
  void eliminate(int k, LevelReport& report);
  /// The solve's start point x_ (and fromSolution_): the previous solution, the crash start's
  /// point (crash_start.hpp: computed on a cold solve, reused by the warm solves after it) or 0.
  StartPoint chooseStartPoint(int mE, int mI);
  void accumulateQ2(int r, int rho, Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>> W);

  int n_, maxLevels_, maxEq_, maxIneq_, maxB_;
  DualStart dualStart_;  // a cold level's starting active set (dualStart())
  /// The working set's QR (iterate()); its N, tau and perm are also the scratch of the QRs of a
  /// level's equality rows (directStep(), eliminate()).
  WorkingSetQr ws_;
  NullspaceBasis basis_;  // Z, with the levels' eliminations deferred
  Eigen::VectorXd zInX_;  // Z z at a stage's end
  Eigen::VectorXd x_;
  // Inequality rows, projected.
  Eigen::MatrixXd CZt_;  // column j: (C_j Z)ᵀ, valid when czStamp_[j] == stamp_
  // Stamps and epochs count stages and working-set changes for as long as the solver lives
  // (tens of thousands a second at 1 kHz): 64-bit, so they do not wrap (a 32-bit int would
  // overflow, undefined behaviour, after about two days).
  std::vector<long long> czStamp_;
  std::vector<long long> sticky_;  // == stamp_: released and re-blocked at once in this stage
  long long stamp_ = 0;
  Eigen::VectorXd stepX_;  // the step in x-space, Z p (rowMotion())
  Eigen::VectorXd czNorm_;  // ‖C_j Z‖ of the projected inequality rows (0: fixed by higher levels)
  Eigen::VectorXd ciNorm_, aeNorm_;  // ‖C_j‖, ‖A_i‖ (staging)
  Eigen::VectorXd lower_, upper_;    // the rows' bounds in this stage (relaxByViolation())
  Eigen::VectorXd lambda_;           // the rows' multipliers
  Eigen::VectorXd rowValue_;         // C x of the inequality rows at the stage's start
  Eigen::VectorXd rowChange_;        // C Z z: their change since (accumulated step by step)
  Eigen::VectorXd
      rowProducts_;     // C v for a v: a step's motion of the rows (rowMotion()), or values
  int valuedRows_ = 0;  // rows [0, valuedRows_) of rowValue_ hold C x at x_
  std::vector<RowState> state_;
  // Rows fixed by a higher level's optimality (eliminated into Z with that level's equalities):
  // kAtUpper / kAtLower the side they are held at, kFree not fixed. fixList_[0..nFix_): the rows
  // the current stage fixes.
  std::vector<RowState> fixed_;
  std::vector<int> fixList_;
  int nFix_ = 0;
  bool fixesAll_ = false;   // the stage's fixed rows and equality rows leave no freedom
  std::vector<int> eqRow_;  // the stage's non-zero equality rows (solveStage())
  int mEqRows_ = 0;
  int lsqRank_ = 0;  // rank of the last least-squares matrix B Q₂
  /// ≥ 0: the stage was solved by its direct step (solveStage()) and left the QR of its
  /// unit-scaled equality rows in ws_.N, of this rank, for eliminate(); −1: eliminate() factorises.
  int presetRank_ = -1;
  /// ≥ 0: the stage factorised its unit-scaled equality rows before iterating (eqQr_, eqTau_: the
  /// QR eliminate() would compute, of this rank) but needed the iterations; eliminate() reuses it
  /// when the level fixed no inequality row. −1: none.
  int savedRank_ = -1;
  std::vector<char> leftFreedom_;  // per level: its last solve left z freedom (rank < freedom)
  /// Per level: its last solve ended optimal fixing no inequality row (no multiplier clearly
  /// non-zero, no soft row left violated), so its next warm guess is tried by the direct step.
  std::vector<char> consistent_;
  /// The direct step's guess rows: the row and the side it is held at (isUpper(side): its
  /// upper bound); guessStamp_[j] == stamp_ marks them.
  struct GuessRow {
    int row = 0;
    RowState side = kFree;
  };
  std::vector<GuessRow> guessRow_;
  std::vector<long long> guessStamp_;
  Eigen::MatrixXd eqQr_;
  Eigen::VectorXd eqTau_;
  Eigen::VectorXd fixLambda_;   // their multiplier at the stage that fixed them
  std::vector<RowState> warm_;  // (maxLevels+1) × maxIneq
  std::vector<char> warmValid_;
  // The previous solution's active set (result.active; x is x_ itself), valid when that solve
  // was optimal and the shape has not changed since; fromSolution_: this solve starts from it.
  std::vector<RowState> lastActive_;
  bool lastValid_ = false, fromSolution_ = false;
  /// Per level and row (as warm_): solves left during which the row, having blocked a step of
  /// that level, stays in its guess even when weakly active (see solveStage()).
  std::vector<unsigned char> blockedRecently_;
  // The crash start (chooseStartPoint()) and whether the last solve took it.
  CrashStart crash_;
  bool crashUsed_ = false;
  Eigen::VectorXd xStart_;   // n: where the last run() started (startPoint())
  bool crashStale_ = false;  // the last solve took more than two iterations a level
  // The shape of the last problem (levels, their row offsets, the linear term's level): a warm
  // start needs the same.
  std::vector<int> shapeEq_, shapeIneq_;
  int shapeLevels_ = -1, shapeLinear_ = -2;
  // Active-set iteration workspace.
  Eigen::MatrixXd B_;          // the least-squares rows B (weighted equality rows, then soft rows)
  Eigen::MatrixXd lsqMatrix_;  // K = B Q₂, then its QR (minNormLsq()); also the direct step's
  Eigen::MatrixXd lsqSorted_;  // K's rows in decreasing norm (or Kᵀ: minNormLsqWide())
  std::vector<int> trackedSoftRows_;  // the soft rows whose B rows ws_.K was formed with
  Eigen::MatrixXd guessColumns_;      // the direct step's guess rows, Qᵀ (W Z)ᵀ
  Eigen::VectorXd linearQt_;          // Qᵀ Zᵀc: the linear term through the working set's Q
  Eigen::VectorXd rowNorm_;
  std::vector<int> rowOrder_;
  Eigen::VectorXd lsqTarget_;       // d: the least-squares rows' targets, B z ≈ d (rows of B_)
  Eigen::VectorXd lsqResidual_;     // e = B z − d (then Qᵀe inside minNormLsq())
  Eigen::VectorXd stepQ2_;          // the least-squares step in Q₂'s coordinates (minNormLsq())
  Eigen::VectorXd linearQ2_;        // Q₂ᵀ c: the linear term on the working set's nullspace
  Eigen::VectorXd linearRz_;        // linearQ2_ permuted and through the RZ reflectors
  Eigen::VectorXd linearZ_;         // Zᵀ c: the linear term projected
  Eigen::VectorXd z_;               // the stage's point in z (x = x* + Z z)
  Eigen::VectorXd step_;            // the step p in z (the direct step, or an iteration's)
  Eigen::VectorXd guessStep_;       // p₀: the step onto the pending warm rows (pendingStep())
  Eigen::VectorXd pendingGap_;      // the working set's rows' gaps to their bounds, unit-scaled
  Eigen::VectorXd grad_;            // Bᵀe (+ c): the gradient at a full step
  Eigen::VectorXd termSize_;        // |d| + |B||z|: the gradient's terms' size (checkMultipliers())
  Eigen::VectorXd lsqSolution_;     // minNormLsq()'s solution before its permutation
  Eigen::VectorXd directRhs_;       // the direct step's right-hand sides (equality and guess rows)
  Eigen::VectorXd work_;            // scratch of the multipliers, R solves and sorting
  Eigen::VectorXd lsqTau_, rzTau_;  // the least-squares QR's and RZ's τ
  Eigen::VectorXd columnNorms_;     // the pivoted QRs' column norms (and B's row norms)
  std::vector<int> lsqPerm_;        // the least-squares QR's column permutation
  std::vector<int> hardRows_, softRows_;  // the working set's candidates and the objective's rows
  std::vector<char> pending_;
  // Rows found dependent on the working set since it last lost a row (depEpoch_[j] == epoch_)
  // do not block the ratio test.
  std::vector<long long> depEpoch_;
  long long epoch_ = 0;
  // Sparse rows (at most n/4 non-zeros, e.g. bounds, posture and wrench rows): their projections
  // onto Z are sums of a few rows of Z. nnz −1: dense. Indices and values from k·(n/4 + 1).
  int sparseCap_ = 0;
  std::vector<int> ciNnz_, aeNnz_, ciIdx_, aeIdx_;
  std::vector<double> ciVal_, aeVal_;
  /// Records the norms, sparsity and finiteness of rows [at, at + m) of AeT (eq) or CiT: for
  /// each, its norm and, with at most sparseCap_ non-zeros, their indices and values (nnz −1:
  /// dense). Returns false if an entry is not finite.
  bool analyseRows(int at, int m, bool eq);
  /// Records row `row` of AeT (eq) or CiT from its sum of squares and non-zero count: its norm,
  /// its sparsity (indices and values when at most sparseCap_, unless `compact` is false: the
  /// caller wrote them). False if an entry is not finite.
  bool recordRow(int row, double ss, int count, bool eq, bool compact = true);
  /// Stages the m × n matrix `rows` from column `at` of AeT (eq) or CiT, with what
  /// analyseRows() records, in one pass over the source. Returns false if an entry is not finite.
  bool stageRows(const Eigen::MatrixXd& rows, int at, bool eq);
  /// out[j] ← C_j x for the inequality rows j in [begin, end) (sparse rows from their non-zeros).
  void ineqValues(int begin, int end, const double* x, double* out) const;
  /// The step step_ (in z) in x-space, stepX_ = Z p, and the motion of rows [0, end) along it,
  /// rowProducts_ = C px. Returns ‖px‖.
  double rowMotion(int end);
  /// Bounds [lower_, upper_] of rows [begin, end) ← [l, u] shifted by their violation at x_
  /// (rowProducts_ gets their values): the rows hold for the levels below with their optimal slack.
  /// `values`: C x of the rows at x_ (nullptr: computed here).
  void relaxByViolation(int begin, int end, const double* values = nullptr);
  /// pendingExtra() summed over a stage's mEq equality rows (eqRow_) and the inequality rows
  /// of its initial guess (`guess`: warm_ or lastActive_ from row 0, or nullptr).
  double startExtra(int mEq, int iEnd, const RowState* guess) const;
};

}  // namespace mocca::qp::detail
