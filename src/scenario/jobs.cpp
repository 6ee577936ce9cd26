// Sweeps as jobs: the cache, one job in this process, the local process pool and Slurm arrays.
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "jobs_detail.hpp"
#include "mocca/common/error.hpp"
#include "mocca/io/json.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

const char* jobStateName(JobState s) {
  switch (s) {
    case JobState::kMissing:
      return "missing";
    case JobState::kStarted:
      return "started";
    case JobState::kFailed:
      return "failed";
    case JobState::kDone:
      return "done";
  }
  return "?";
}

JobCache::JobCache(const fs::path& dir) : root_(fs::absolute(dir)) {
  fs::create_directories(root_);
}

void JobCache::put(const Job& job) const {
  const fs::path d = dir(job.key());
  if (fs::exists(d / "job.json")) return;
  fs::create_directories(d);
  io::writeJsonFile(d / "job.json", job.toJson());
}

JobState JobCache::state(const std::string& key) const {
  const fs::path d = dir(key);
  if (fs::exists(d / "result.json")) return JobState::kDone;
  if (fs::exists(d / "failed.json")) return JobState::kFailed;
  if (fs::exists(d / "started.json")) return JobState::kStarted;
  return JobState::kMissing;
}

std::optional<nlohmann::json> JobCache::result(const std::string& key) const {
  if (state(key) != JobState::kDone) return std::nullopt;
  return io::readJsonFile(dir(key) / "result.json");
}

std::string JobCache::problem(const std::string& key) const {
  const fs::path d = dir(key);
  switch (state(key)) {
    case JobState::kDone:
      return "";
    case JobState::kMissing:
      return "not run";
    case JobState::kFailed: {
      const auto f = io::readJsonFile(d / "failed.json");
      return "failed: " + f.value("error", std::string("?"));
    }
    case JobState::kStarted: {
      const auto s = io::readJsonFile(d / "started.json");
      return "killed or still running (started on " + s.value("host", std::string("?")) + ", pid " +
             std::to_string(s.value("pid", 0)) + ", at " + s.value("time", std::string("?")) +
             "; no result)";
    }
  }
  return "?";
}

void JobCache::fail(const std::string& key, const std::string& error) const {
  io::writeJsonFile(dir(key) / "failed.json", {{"error", error}});
}

namespace detail {

ScenarioSpec jobScenario(const nlohmann::json& params) {
  ScenarioSpec spec = loadScenario(params.at("scenario").get<std::string>());
  if (params.contains("controller")) spec.wbc_description = params["controller"].get<std::string>();
  return spec;
}

nlohmann::json scenarioParams(const ScenarioSpec& spec) {
  nlohmann::json p;
  p["scenario"] = fs::absolute(spec.file).string();
  if (spec.controller_type == "wbc") p["controller"] = fs::absolute(spec.wbc_description).string();
  return p;
}

}  // namespace detail

namespace {

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// The diagnostic kind "echo": the result is its params' "value"; "fail" (a message) makes it
// throw, "signal" (a number) makes it kill itself (the tests' stand-ins for failing and killed
// jobs; `mocca job run` on one checks a cluster's set-up).
nlohmann::json runEchoJob(const Job& job) {
  if (job.params.contains("signal")) std::raise(job.params["signal"].get<int>());
  if (job.params.contains("fail")) {
    throw std::runtime_error(job.params["fail"].get<std::string>());
  }
  return {{"value", job.params.value("value", nlohmann::json())}};
}

}  // namespace

int runJob(const fs::path& job_dir) {
  fs::path dir = fs::absolute(job_dir).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "CACHE/<key>/"
  const JobCache cache(dir.parent_path());
  const std::string key = dir.filename().string();
  std::error_code ec;
  fs::remove(dir / "failed.json", ec);
  char host[256] = "?";
  gethostname(host, sizeof host - 1);
  try {
    const Job job = Job::fromJson(io::readJsonFile(dir / "job.json"));
    if (job.key() != key) {
      throw std::runtime_error("job.json's key " + job.key() + " is not its directory's");
    }
    io::writeJsonFile(dir / "started.json",
                      {{"host", host}, {"pid", static_cast<int>(getpid())}, {"time", utcNow()}});
    nlohmann::json result;
    if (job.kind == "push_unpushed") {
      result = detail::runPushUnpushedJob(job, dir);
    } else if (job.kind == "push_direction") {
      result = detail::runPushDirectionJob(job, dir, cache);
    } else if (job.kind == "monte_carlo_run") {
      result = detail::runMonteCarloJob(job, dir);
    } else if (job.kind.starts_with("report_")) {
      result = detail::runReportJob(job, dir, cache);
    } else if (job.kind == "echo") {
      result = runEchoJob(job);
    } else {
      throw std::runtime_error("unknown job kind '" + job.kind + "'");
    }
    io::writeJsonFile(dir / "result.json", result);
    return 0;
  } catch (const std::exception& e) {
    try {
      cache.fail(key, e.what());
    } catch (const std::exception&) {
    }
    std::fprintf(stderr, "mocca job %s: failed: %s\n", key.c_str(), e.what());
    return 1;
  }
}

namespace {

// A persistent worker: a child process that runs jobs one after another (as the sequential sweep
// runs its trials in one process: a process's start-up and its heap's first page faults are paid
// once per worker, not once per job). The parent sends a key (64 hex digits and a newline) per
// job; the worker answers with one byte, runJob's exit code. End of file: it exits.
struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;
  std::string key;  ///< the job it runs ("" if idle)
};

bool readAll(int fd, char* buf, std::size_t n) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = read(fd, buf + got, n - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    got += static_cast<std::size_t>(r);
  }
  return true;
}

bool writeAll(int fd, const char* buf, std::size_t n) {
  std::size_t put = 0;
  while (put < n) {
    const ssize_t r = write(fd, buf + put, n - put);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    put += static_cast<std::size_t>(r);
  }
  return true;
}

Worker spawnWorker(const JobCache& cache, const std::vector<Worker>& pool) {
  int down[2], up[2];
  if (pipe(down) != 0 || pipe(up) != 0) throw std::runtime_error("pipe failed");
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(down[1]);
    close(up[0]);
    for (const Worker& w : pool) {  // the other workers' pipes: their ends of file are theirs
      if (w.pid > 0) {
        close(w.to);
        close(w.from);
      }
    }
    char line[65];
    while (readAll(down[0], line, sizeof line)) {
      const char code = static_cast<char>(runJob(cache.dir(std::string(line, 64))));
      std::fflush(nullptr);
      if (!writeAll(up[1], &code, 1)) break;
    }
    _exit(0);
  }
  close(down[0]);
  close(up[1]);
  return {.pid = pid, .to = down[1], .from = up[0], .key = ""};
}

// A worker that died (its pipe closed): reaped; the job it ran is recorded as failed unless it
// left a result or a failure itself.
void buryWorker(const JobCache& cache, Worker* w) {
  close(w->to);
  close(w->from);
  int status = 0;
  waitpid(w->pid, &status, 0);
  if (!w->key.empty() && cache.state(w->key) != JobState::kDone &&
      cache.state(w->key) != JobState::kFailed) {
    cache.fail(w->key, WIFSIGNALED(status)
                           ? "killed by signal " + std::to_string(WTERMSIG(status))
                           : "its worker exited with code " + std::to_string(WEXITSTATUS(status)) +
                                 " without a result");
  }
  *w = Worker{};
}

// Runs the keys on the pool (spawning workers up to its size); returns when all have ended.
void runOnPool(const JobCache& cache, const std::vector<std::string>& todo,
               std::vector<Worker>& pool, bool progress) {
  std::size_t next = 0, finished = 0;
  for (;;) {
    for (Worker& w : pool) {
      if (next >= todo.size() || !w.key.empty()) continue;
      if (w.pid < 0) w = spawnWorker(cache, pool);
      const std::string line = todo[next] + "\n";
      w.key = todo[next++];
      if (!writeAll(w.to, line.data(), line.size())) {
        buryWorker(cache, &w);
        ++finished;
      }
    }
    std::vector<pollfd> fds;
    std::vector<Worker*> busy;
    for (Worker& w : pool) {
      if (w.key.empty()) continue;
      fds.push_back({.fd = w.from, .events = POLLIN, .revents = 0});
      busy.push_back(&w);
    }
    if (fds.empty()) return;
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("poll failed");
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].revents == 0) continue;
      Worker& w = *busy[i];
      const std::string key = w.key;
      char code = 0;
      if (readAll(w.from, &code, 1)) {
        w.key.clear();
      } else {
        buryWorker(cache, &w);
      }
      ++finished;
      if (progress) {
        std::fprintf(stderr, "jobs: %zu / %zu of this stage ran (%s: %s)\n", finished, todo.size(),
                     key.substr(0, 12).c_str(), jobStateName(cache.state(key)));
      }
    }
  }
}

}  // namespace

JobAccounting runLocal(const JobCache& cache, const JobStages& stages, int workers, bool progress) {
  if (workers <= 0) workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  JobAccounting acc;
  // A worker that died leaves a closed pipe, not a SIGPIPE for the parent.
  struct sigaction ignore {
  }, old{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &old);
  std::vector<Worker> pool(static_cast<std::size_t>(workers));
  for (const auto& stage : stages) {
    std::vector<std::string> todo;
    for (const auto& job : stage) {
      ++acc.total;
      cache.put(job);
      const std::string key = job.key();
      if (key.size() != 64) throw std::invalid_argument("a job key of " + key);
      if (cache.state(key) == JobState::kDone) {
        ++acc.cached;
      } else {
        todo.push_back(key);
      }
    }
    runOnPool(cache, todo, pool, progress);
    acc.ran += static_cast<int>(todo.size());
  }
  for (Worker& w : pool) {  // end of file: each worker exits
    if (w.pid < 0) continue;
    close(w.to);
    close(w.from);
    waitpid(w.pid, nullptr, 0);
  }
  sigaction(SIGPIPE, &old, nullptr);
  for (const auto& stage : stages) {
    for (const auto& job : stage) {
      if (cache.state(job.key()) != JobState::kDone) acc.not_done.push_back(job.key());
    }
  }
  return acc;
}

namespace {

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `command`, returns its stdout and (in *code) its exit code.
std::string capture(const std::string& command, int* code) {
  std::FILE* p = popen(command.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run: " + command);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return out;
}

// sbatch ... script: the job id (--parsable prints "id" or "id;cluster").
std::string sbatch(const SlurmOptions& o, const std::vector<std::string>& args,
                   const fs::path& script, int* code) {
  std::string cmd = "sbatch --parsable";
  auto append = [&cmd](const std::string& a) {
    cmd.push_back(' ');
    cmd.append(shellQuote(a));
  };
  for (const auto& a : args) append(a);
  for (const auto& a : o.sbatch_args) append(a);
  append(script.string());
  int rc = 0;
  std::string out = capture(cmd, &rc);
  const std::string id = out.substr(0, out.find_first_of(";\n"));
  if (id.empty() || (rc != 0 && !o.wait)) {
    throw std::runtime_error("sbatch failed (exit " + std::to_string(rc) + "): " + cmd);
  }
  if (code) *code = rc;
  return id;
}

void writeScript(const fs::path& path, const std::string& body) {
  std::ofstream s(path);
  s << "#!/bin/bash\n" << body;
  s.close();
  if (!s) throw std::runtime_error("cannot write " + path.string());
  fs::permissions(path, fs::perms::owner_all, fs::perm_options::add);
}

}  // namespace

int submitSlurm(const JobCache& cache, const JobStages& stages, const SlurmOptions& o) {
  const fs::path dir = fs::absolute(o.work_dir) / "slurm";
  fs::create_directories(dir);
  std::string previous;
  for (std::size_t s = 0; s < stages.size(); ++s) {
    std::vector<std::string> todo;
    for (const auto& job : stages[s]) {
      cache.put(job);
      if (cache.state(job.key()) != JobState::kDone) todo.push_back(job.key());
    }
    if (todo.empty()) continue;
    const fs::path list = dir / ("stage" + std::to_string(s) + ".txt");
    std::ofstream l(list);
    for (const auto& k : todo) l << cache.dir(k).string() << "\n";
    l.close();
    const fs::path script = dir / ("stage" + std::to_string(s) + ".sh");
    writeScript(script, "# One job of the list per array task (mocca job run DIR).\nexec " +
                            shellQuote(o.mocca.string()) + " job run \"$(sed -n \"$((" +
                            "SLURM_ARRAY_TASK_ID + 1))p\" " + shellQuote(list.string()) + ")\"\n");
    std::vector<std::string> args = {
        "--array=0-" + std::to_string(todo.size() - 1),
        "--job-name=mocca-stage" + std::to_string(s),
        "--output=" + (dir / ("stage" + std::to_string(s) + "_%A_%a.out")).string()};
    if (!previous.empty()) args.push_back("--dependency=afterany:" + previous);
    previous = sbatch(o, args, script, nullptr);
    std::fprintf(stderr, "slurm: stage %zu: %zu jobs, array job %s\n", s, todo.size(),
                 previous.c_str());
  }
  const fs::path merge = dir / "merge.sh";
  writeScript(merge, "exec " + o.merge_command + "\n");
  std::vector<std::string> args = {"--job-name=mocca-merge",
                                   "--output=" + (dir / "merge_%j.out").string()};
  if (!previous.empty()) args.push_back("--dependency=afterany:" + previous);
  if (o.wait) args.push_back("--wait");
  int code = 0;
  const std::string id = sbatch(o, args, merge, &code);
  std::fprintf(stderr, "slurm: merge job %s (after %s)%s\n", id.c_str(),
               previous.empty() ? "nothing: every job is cached" : previous.c_str(),
               o.wait ? "" : "; its output goes to the sweep's --out");
  return o.wait ? code : 0;
}

}  // namespace mocca::scenario
