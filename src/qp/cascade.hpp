#pragma once
// The engine shared by HqpSolver and QpSolver (internal to mocca_qp): a cascade of least-squares
// levels solved by nullspace elimination and a primal active-set method. The caller stages the
// rows in the public buffers (sized at construction), then calls run(). See docs/qp.md.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "dual_qp.hpp"
#include "mocca/qp/hqp_solver.hpp"
#include "nullspace_basis.hpp"
#include "working_set_qr.hpp"

namespace mocca::qp::detail {

/// checkProblem(), optionally without the pass over the matrices' entries (HqpSolver checks
/// those while staging them).
InputCheck checkProblem(const HqpProblem& problem, bool matrixEntries);

/// The state of an inequality row in a stage (Cascade::state_) and in a level's guess (warm_).
/// Its sign is the side: > 0 the upper bound, < 0 the lower.
enum RowState : signed char {
  kFree = 0,          ///< not in the working set nor in the objective
  kAtUpper = 1,       ///< a hard row in the working set at its upper bound; a soft row (of the
                      ///< stage's level) above it, in the objective
  kAtLower = -1,      ///< the same at the lower bound
  kHeldAtUpper = 2,   ///< a soft row held at its upper bound as a hard row of the working set
  kHeldAtLower = -2,  ///< the same at the lower bound
};
/// kAtUpper for side > 0, else kAtLower.
inline RowState atSide(int side) { return side > 0 ? kAtUpper : kAtLower; }
/// kHeldAtUpper for side > 0, else kHeldAtLower.
inline RowState heldAtSide(int side) { return side > 0 ? kHeldAtUpper : kHeldAtLower; }
inline bool isHeld(RowState s) { return s == kHeldAtUpper || s == kHeldAtLower; }
/// At a bound and not held: a hard row in the working set, or a soft row in the objective.
inline bool isAtBound(RowState s) { return s == kAtUpper || s == kAtLower; }
/// A held soft row released into the objective at the same side.
inline RowState unheld(RowState s) { return s > 0 ? kAtUpper : kAtLower; }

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
  // ε of the dual start (dualStart()), relative to the largest diagonal entry of BᵀB: small
  // enough that the strictly convex QP's active set is one of the level's optima (bench hqp),
  // large enough that H's condition number, at most 1 + r · 1e8 (BᵀB's largest eigenvalue is at
  // most its trace, r times its largest diagonal entry), leaves the dual method's factors accurate.
  static constexpr double kDualRegularisation = 1e-8;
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
    // Its projection and start (projectStage(), seedActiveSet(), directStep(), dualStart()).
    long wOff = 0;           ///< offset of the level's rows in warm_ and blockedRecently_
    bool warm = false;       ///< the level starts from a guess
    double pendSpent = 0.0;  ///< flops spent on projections through pending reflectors
    double linScale = 0.0;
    bool startViolated = false, consistentGuess = false;
    int nGuessed = 0, higherActive = 0;
    int dualIterations = 0;
    bool dualEligible = false, stepEnded = false;
    int stepViolates = 0;
    int ldN = 0;
    SolveStatus status = SolveStatus::kMaxIterations;
    int it = 0;
    int lastReleased = -1;
    bool emptyStart = false;
    int nGuess = 0, nDepGuess = 0, guessRank = 0;
    bool forgetGuess = false;
    // The active-set iterations (iterate()).
    int pendingBlocks = 0;    ///< blocked steps while warm rows were still pending
    bool lsqStale = false;    ///< a row joined the working set after the last least-squares solve
    int guessAdds = 0;        ///< rows a blocked warm guess was completed with (ratioTest())
    bool forgetWeak = false;  ///< the optimum is that of a consistent level (finishStage())
    int t = 0, nV = 0;        ///< hard rows S_[0..t), soft rows in the objective V_[0..nV)
    int ldQ = 0;
    bool updates = false;  ///< options.factorizationUpdates
    // One iteration's step and ratio test.
    bool anyPending = false, ray = false, guessing = false;
    int mB = 0;
    double endViolation = 0.0, alpha = 0.0, pNorm = 0.0;
    int endRow = -1, block = -1, worst = -1;
    signed char endSide = 0, side = 0;
    bool toObjective = false;
  };
  SolveStatus solveStage(int k, bool minNormStage, LevelReport& report, HqpResult& result);
  // The pieces of solveStage(), in their order (cascade_stage.cpp, cascade_iterate.cpp).
  /// The stage's rows; true if it is skipped (no freedom, or nothing to optimise).
  bool beginStage(Stage& s);
  /// Forms Z if the stage's rows would cost more through the pending reflectors; projects the
  /// equality rows into B_, lsqTarget_; C x, and the linear term.
  void projectStage(Stage& s);
  /// Projects inequality row j onto Z (once a stage); false if it is fixed by higher levels.
  bool ensureProjected(Stage& s, int j);
  /// The initial active set: the warm guess or the higher level's, the rows the start violates.
  void seedActiveSet(Stage& s);
  /// The direct step from the QR of the level's equality rows (docs/qp.md, step 1).
  void directStep(Stage& s);
  /// The direct step's guess rows put at their bounds (step_ += Q [0; y₂]); returns guessRank.
  void directStepToGuess(Stage& s, int rhoE);
  /// Whether the direct step's end (step_) holds every row it must; rowChange_ ← the rows' motion.
  bool directStepEnds(Stage& s, bool full);
  /// The dual start of a cold level (Goldfarb–Idnani, dual_qp.hpp).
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
  // guessRow_[g]: row j held at its upper bound as j + 1, at its lower as −(j + 1).
  static int guessCode(int j, int side) { return side > 0 ? j + 1 : -(j + 1); }
  int guessAt(int g) const { return std::abs(guessRow_[g]) - 1; }
  auto Q1(const Stage& s) { return ws_.Q.topLeftCorner(s.r, ws_.rank); }
  auto Q2(const Stage& s) { return ws_.Q.block(0, ws_.rank, s.r, s.r - ws_.rank); }
  bool minNormLsq(int mB, int kdim, bool hasLinear, double rayTol);
  void minNormLsqWide(int mB, int kdim);
  void eliminate(int k, LevelReport& report);
  /// HqpOptions::crashStart: x_ ← the weighted least-squares point of the mE equality rows if
  /// the mI inequality rows are violated less there than at x_ = 0. Returns whether it did.
  bool crashStart(int mE, int mI);
  void accumulateQ2(int r, int rho, Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>> W);

  int n_, maxLevels_, maxEq_, maxIneq_, maxB_;
  DualQp dual_;  // a cold level's starting active set (solveStage())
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
  Eigen::VectorXd czNorm_, ciNorm_, aeNorm_, lo_, hi_, lambda_;
  Eigen::VectorXd rowValue_;   // C x of the inequality rows at the stage's start
  Eigen::VectorXd rowChange_;  // C Z z: their change since (accumulated step by step)
  Eigen::VectorXd
      rowProducts_;  // C v for a v: a step's motion of the rows (rowMotion()), or values
  int cvRows_ = 0;   // rows [0, cvRows_) of rowValue_ hold C x at x_
  std::vector<RowState> state_;
  // Rows fixed by a higher level's optimality (eliminated into Z with that level's equalities):
  // ±1 the side they are held at, 0 free. fixList_[0..nFix_): the rows the current stage fixes.
  std::vector<signed char> fixed_;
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
  /// The direct step's guess rows: j + 1 held at the upper bound, −(j + 1) at the lower;
  /// guessStamp_[j] == stamp_ marks them.
  std::vector<int> guessRow_;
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
  // The dual start's strictly convex QP (solveStage()): Hessian, gradient, the candidate rows'
  // projected normals, values, bounds and tolerances, and which rows they are.
  Eigen::MatrixXd Hd_, Nd_;
  Eigen::VectorXd gd_, cd_, lod_, hid_, tolD_;
  std::vector<int> dualRow_;
  // The crash start's normal equations (crashStart()) and whether the last solve took it.
  Eigen::MatrixXd Hc_;
  Eigen::VectorXd xc_;
  Eigen::LLT<Eigen::MatrixXd> lltC_;
  bool crashUsed_ = false;
  Eigen::VectorXd xStart_;   // n: where the last run() started (startPoint())
  bool crashStale_ = false;  // the last solve took more than two iterations a level
  std::vector<int> sigEq_, sigIneq_;
  int sigLevels_ = -1, sigLinear_ = -2;
  // Active-set iteration workspace.
  Eigen::MatrixXd B_, K_, Ksort_;
  std::vector<int> kqV_;  // the soft rows whose B rows ws_.K was formed with
  Eigen::MatrixXd Yw_;    // scratch columns (the direct step's guess rows)
  Eigen::VectorXd rowv_;
  Eigen::VectorXd rowNorm_;
  std::vector<int> rowOrder_;
  Eigen::VectorXd lsqTarget_;    // d: the least-squares rows' targets, B z ≈ d (rows of B_)
  Eigen::VectorXd lsqResidual_;  // e = B z − d (then Qᵀe inside minNormLsq())
  Eigen::VectorXd stepQ2_;       // the least-squares step in Q₂'s coordinates (minNormLsq())
  Eigen::VectorXd linearQ2_;     // Q₂ᵀ c: the linear term on the working set's nullspace
  Eigen::VectorXd linearRz_;     // linearQ2_ permuted and through the RZ reflectors
  Eigen::VectorXd linearZ_;      // Zᵀ c: the linear term projected
  Eigen::VectorXd z_;            // the stage's point in z (x = x* + Z z)
  Eigen::VectorXd step_;         // the step p in z (the direct step, or an iteration's)
  Eigen::VectorXd guessStep_;    // p₀: the step onto the pending warm rows (pendingStep())
  Eigen::VectorXd pendingGap_;   // the working set's rows' gaps to their bounds, unit-scaled
  Eigen::VectorXd grad_;         // Bᵀe (+ c): the gradient at a full step
  Eigen::VectorXd termSize_;     // |d| + |B||z|: the gradient's terms' size (checkMultipliers())
  Eigen::VectorXd lsqSolution_;  // minNormLsq()'s solution before its permutation
  Eigen::VectorXd directRhs_;    // the direct step's right-hand sides (equality and guess rows)
  Eigen::VectorXd work_;         // scratch of the multipliers, R solves and sorting
  Eigen::VectorXd tauK_, tauZ_, norm2_;  // the least-squares QR's and RZ's τ, column norms
  std::vector<int> permK_, S_, V_;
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
  /// Bounds [lo_, hi_] of rows [begin, end) ← [l, u] shifted by their violation at x_ (rowProducts_
  /// gets their values): the rows hold for the levels below with their optimal slack. `values`: C x
  /// of the rows at x_ (nullptr: computed here).
  void relaxByViolation(int begin, int end, const double* values = nullptr);
  /// pendingExtra() summed over a stage's mEq equality rows (eqRow_) and the inequality rows
  /// of its initial guess (`guess`: warm_ or lastActive_ from row 0, or nullptr).
  double startExtra(int mEq, int iEnd, const RowState* guess) const;
};

}  // namespace mocca::qp::detail
