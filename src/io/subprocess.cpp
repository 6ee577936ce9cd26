#include "mocca/io/subprocess.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <stdexcept>

extern char** environ;

namespace mocca::io::detail {

namespace {

std::string describe(const std::vector<std::string>& argv) { return argv.empty() ? "" : argv[0]; }

// An anonymous temporary file (already unlinked) for a child's output.
int makeOutputFile() {
  char name[] = "/tmp/mocca-io-XXXXXX";
  const int fd = ::mkostemp(name, O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(std::string("mkstemp: ") + std::strerror(errno));
  ::unlink(name);
  return fd;
}

std::string readAll(int fd) {
  std::string out;
  if (::lseek(fd, 0, SEEK_SET) < 0) return out;
  char buf[4096];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

pid_t spawn(const std::vector<std::string>& argv, int stdin_fd, int output_fd,
            const std::string& install_hint) {
  if (argv.empty()) throw std::invalid_argument("spawn: empty argv");
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdin_fd >= 0) {
    posix_spawn_file_actions_adddup2(&actions, stdin_fd, STDIN_FILENO);
  } else {
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  }
  posix_spawn_file_actions_adddup2(&actions, output_fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, output_fd, STDERR_FILENO);
  // The child gets default signal dispositions (in particular SIGPIPE).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  sigset_t empty;
  sigemptyset(&empty);
  posix_spawnattr_setsigmask(&attr, &empty);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  const int err = ::posix_spawnp(&pid, argv[0].c_str(), &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (err == ENOENT) {
    throw std::runtime_error("'" + describe(argv) + "' not found on PATH (" + install_hint + ")");
  }
  if (err != 0) {
    throw std::runtime_error("cannot start '" + describe(argv) + "': " + std::strerror(err));
  }
  return pid;
}

ProcessResult reap(pid_t pid, int output_fd) {
  ProcessResult result;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      result.output = "waitpid: " + std::string(std::strerror(errno));
      return result;
    }
  }
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  result.output = readAll(output_fd);
  while (!result.output.empty() && (result.output.back() == '\n' || result.output.back() == '\r' ||
                                    result.output.back() == ' ')) {
    result.output.pop_back();
  }
  return result;
}

}  // namespace

ProcessResult runProcess(const std::vector<std::string>& argv, const std::string& install_hint) {
  const int out = makeOutputFile();
  ProcessResult result;
  try {
    const pid_t pid = spawn(argv, -1, out, install_hint);
    result = reap(pid, out);
  } catch (...) {
    ::close(out);
    throw;
  }
  ::close(out);
  return result;
}

PipedProcess::PipedProcess(const std::vector<std::string>& argv, const std::string& install_hint) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  try {
    output_fd_ = makeOutputFile();
    pid_ = spawn(argv, fds[0], output_fd_, install_hint);
  } catch (...) {
    ::close(fds[0]);
    ::close(fds[1]);
    if (output_fd_ >= 0) ::close(output_fd_);
    throw;
  }
  ::close(fds[0]);
  stdin_fd_ = fds[1];
}

PipedProcess::~PipedProcess() {
  if (running()) finish();
}

bool PipedProcess::write(const void* data, std::size_t size) {
  if (stdin_fd_ < 0) return false;
  // Block SIGPIPE for this thread while writing, so a dead child gives EPIPE instead of killing
  // us; then discard a SIGPIPE this write may have left pending.
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  const char* p = static_cast<const char*>(data);
  bool ok = true;
  bool broken = false;
  while (size > 0) {
    const ssize_t n = ::write(stdin_fd_, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      broken = errno == EPIPE;
      ok = false;
      break;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  if (broken) {
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE) && !sigismember(&old_set, SIGPIPE)) {
      const timespec zero{0, 0};
      sigtimedwait(&pipe_set, nullptr, &zero);
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  return ok;
}

ProcessResult PipedProcess::finish() {
  if (stdin_fd_ >= 0) {
    ::close(stdin_fd_);
    stdin_fd_ = -1;
  }
  ProcessResult result;
  if (pid_ > 0) {
    result = reap(pid_, output_fd_);
    pid_ = -1;
  }
  if (output_fd_ >= 0) {
    ::close(output_fd_);
    output_fd_ = -1;
  }
  return result;
}

}  // namespace mocca::io::detail
