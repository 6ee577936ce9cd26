#pragma once
// Child processes for gnuplot (io's plots) and ffmpeg (the video library) without a shell (argv is
// passed as is, so no quoting or injection issues). A detail shared by those two, not an API for
// other modules.

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace mocca::io::detail {

/// Result of a finished child process.
struct ProcessResult {
  int exit_code = -1;  // exit status, or -1 if killed by a signal
  int signal = 0;      // the signal that killed it, or 0
  std::string output;  // everything it wrote to stdout and stderr
};

/// Runs argv[0] (looked up on PATH) with stdin from /dev/null, waits for it and captures its
/// output. @throws std::runtime_error if it cannot be started; the message says whether the
///         program is missing and `install_hint` (e.g. "install gnuplot-nox")
ProcessResult runProcess(const std::vector<std::string>& argv, const std::string& install_hint);

/// A child process fed through a pipe on its stdin, its stdout and stderr captured to a temporary
/// file (read back by finish()).
class PipedProcess {
 public:
  /// @throws std::runtime_error as runProcess
  PipedProcess(const std::vector<std::string>& argv, const std::string& install_hint);
  ~PipedProcess();  // closes the pipe and reaps the child, ignoring errors
  PipedProcess(const PipedProcess&) = delete;
  PipedProcess& operator=(const PipedProcess&) = delete;

  /// Writes all `size` bytes to the child's stdin. Returns false if the child has gone away (broken
  /// pipe) without raising SIGPIPE in this process.
  bool write(const void* data, std::size_t size);
  /// Closes the pipe, waits for the child and returns how it ended, with its captured output.
  ProcessResult finish();
  /// True until finish().
  bool running() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int output_fd_ = -1;
};

}  // namespace mocca::io::detail
