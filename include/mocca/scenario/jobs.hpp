#pragma once
// Sweeps as jobs (docs/scenario.md "Sweeps as jobs"): a sweep is a set of independent jobs, run in
// stages (a stage's jobs may read the results of earlier stages), plus a merge step. Every job is
// keyed by a SHA-256 of all its inputs (the scenario file, the robot description, the model's file
// tree, the controller description, the plan file), its parameters and the code's version; its
// result is stored in a cache directory under that key, so that asking again computes only what
// is missing. Jobs run locally in a process pool (runLocal) or on a Slurm cluster as job arrays
// with the merge as a dependent job (submitSlurm); either way one job is `mocca job run DIR`
// (runJob), and the merged output is the same.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocca/scenario/scenario.hpp"

namespace mocca::scenario {

/// SHA-256 (FIPS 180-4) of `bytes`, as 64 lowercase hex digits.
std::string sha256Hex(std::string_view bytes);
/// SHA-256 of a file's bytes. @throws InputError(file) if it cannot be read.
std::string fileSha256(const std::filesystem::path& file);
/// SHA-256 of a directory tree: of the sorted list of its regular files' paths (relative to `dir`)
/// and their SHA-256s. Symbolic links are followed.
std::string treeSha256(const std::filesystem::path& dir);

/// The code's version, fixed at build time (cmake/code_version.cmake): `commit` (git's HEAD, or
/// "unknown" outside a checkout) and `diff_sha256` (of the uncommitted changes and the untracked
/// files; "" for a clean tree).
nlohmann::json codeVersion();

/// What a scenario's runs depend on besides their parameters: SHA-256s of the scenario file, the
/// robot description, the model's file tree (the directory of the robot's MJCF file), the
/// controller description (wbc), the plan file (if any), and the code's version.
nlohmann::json scenarioInputs(const ScenarioSpec& spec);

/// One job: a kind (which function runs it: runJob), its parameters (everything it needs, files
/// by absolute path), the inputs it depends on (scenarioInputs) and the keys of the jobs whose
/// results it reads.
struct Job {
  std::string kind;
  nlohmann::json params;
  nlohmann::json inputs;
  std::vector<std::string> after;
  /// SHA-256 of {kind, params, inputs, after} (nlohmann's dump: keys sorted).
  std::string key() const;
  nlohmann::json toJson() const;
  static Job fromJson(const nlohmann::json& j);
};

/// A sweep's jobs, stage by stage: every job of a stage may read the results of every job of the
/// earlier stages, none of its own stage's.
using JobStages = std::vector<std::vector<Job>>;

/// Where a job stands in the cache.
enum class JobState {
  kMissing,  ///< never started
  kStarted,  ///< started (started.json) without a result or a failure: killed, or still running
  kFailed,   ///< it failed (failed.json: its error)
  kDone,     ///< result.json
};
const char* jobStateName(JobState s);

/// The cache: one directory per job key, CACHE/<key>/ holding job.json (the job), started.json
/// (host, pid, time), then result.json (written atomically) or failed.json ({"error"}).
class JobCache {
 public:
  explicit JobCache(const std::filesystem::path& dir);
  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path dir(const std::string& key) const { return root_ / key; }
  /// Writes the job's job.json (unless there).
  void put(const Job& job) const;
  JobState state(const std::string& key) const;
  /// The result of a done job.
  std::optional<nlohmann::json> result(const std::string& key) const;
  /// What went wrong with a job that is not done ("" if done).
  std::string problem(const std::string& key) const;
  /// Records a failure (used by the pool for a job killed by a signal).
  void fail(const std::string& key, const std::string& error) const;

 private:
  std::filesystem::path root_;
};

/// Runs the job in `job_dir` (its job.json) in this process: writes started.json, then result.json
/// or failed.json. Returns 0 if it succeeded, 1 if it failed (the error is in failed.json).
int runJob(const std::filesystem::path& job_dir);

/// What an execution did: jobs found done in the cache, run now, and not done afterwards.
struct JobAccounting {
  int total = 0, cached = 0, ran = 0;
  std::vector<std::string> not_done;  ///< keys
};

/// Runs every job that is not done, stage by stage, on `workers` (≤ 0:
/// std::thread::hardware_concurrency()) persistent child processes (fork) of this one, each
/// running one job at a time, as many as it is given, in this process's image. A worker that dies
/// during a job (a crash, a signal) has that job recorded as failed ("killed by signal N") and is
/// replaced. Progress on stderr if `progress`.
JobAccounting runLocal(const JobCache& cache, const JobStages& stages, int workers, bool progress);

struct SlurmOptions {
  std::filesystem::path mocca;           ///< the mocca executable (absolute) the jobs run
  std::filesystem::path work_dir;        ///< where the scripts, job lists and Slurm logs go
  std::string merge_command;             ///< a shell command that merges (run after every stage)
  std::vector<std::string> sbatch_args;  ///< extra sbatch options (e.g. --partition=P)
  bool wait = false;  ///< block until the merge job ends (sbatch --wait); its exit code returned
};

/// Submits the jobs not done: one `sbatch --array` per non-empty stage (each after the previous
/// one ended: --dependency=afterany), then the merge as a job after the last (afterany). Returns
/// the merge job's exit code with `wait`, else 0; prints the Slurm job ids on stderr.
/// @throws std::runtime_error if sbatch fails.
int submitSlurm(const JobCache& cache, const JobStages& stages, const SlurmOptions& options);

/// How to run a sweep's jobs: in one process without a cache (today's sequential sweep: `jobs`
/// = 0), locally on `jobs` processes (< 0: all cores), or on Slurm; `merge_only` runs nothing and
/// merges what the cache holds (the Slurm merge job).
struct JobOptions {
  int jobs = -1;
  std::filesystem::path cache_dir;  ///< empty: OUT/cache
  bool slurm = false;
  SlurmOptions slurm_options;
  bool merge_only = false;
  bool progress = true;
};

/// The 95 % Wilson score interval of a binomial proportion: `successes` of `n` (n > 0).
struct WilsonInterval {
  double low = 0.0, high = 1.0;
};
WilsonInterval wilsonInterval(int successes, int n, double z = 1.959963984540054);

}  // namespace mocca::scenario
