#pragma once
// Differential fuzzing of the hierarchical solver, the engine of `mocca qp fuzz` (docs/qp.md,
// "Proof"): a test fixture, in the testing library with the random hierarchies and the reference
// cascade it uses.

#include <nlohmann/json.hpp>
#include <string>

namespace mocca::qp {

/// The fuzzer's options (`mocca qp fuzz`'s flags).
struct FuzzOptions {
  unsigned long seed = 1;
  int trials = 200;
  int ticks = 100;
  int oracleEvery = 25;
  int maxVariables = 20;
  int maxLevels = 5;
  std::string failDir;  ///< where the first wrong ticks' hierarchies are written ("": nowhere)
};

// Differential fuzzing of the hierarchical solver (docs/qp.md, "Proof"): `trials` random degenerate
// hierarchies (qp::degenerateHierarchy; 3 … maxVariables variables, 2 … maxLevels levels, sparse
// rows or not, and the solver's options, each drawn at random), each drifting for `ticks` ticks and
// solved warm and cold. A tick is wrong when a solve is not optimal, x is not finite, a level's
// objective differs between the warm and the cold solve by more than 1e-8 (relative, at least
// absolute), the least-norm x differs between them by more than 1e-7 of its size, or, every
// `oracleEvery` ticks, the cold x is not of the reference cascade's size (within 10×, with
// minimalNorm) or is off its lexicographic optimum by more than 1e-7, or the reference's dense QPs
// fail. The reference is solved with the same engine, in the full space with explicit optimality
// constraints instead of a nullspace (tests/qp compares with Ipopt); ticks whose reference optimum
// is beyond 1e3 (ill-conditioned) are compared but reported apart. The first wrong ticks' problems
// are written to failDir as hierarchy files, to replay with `mocca qp solve`.
// @return the report `mocca qp fuzz` prints (wrong_ticks, the largest differences, first_wrong)
// @throws mocca::InputError for options out of range or a fail directory it cannot create
nlohmann::json fuzzHierarchies(const FuzzOptions& a);

}  // namespace mocca::qp
