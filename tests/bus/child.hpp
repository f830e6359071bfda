// A child process for multi-process tests: stdin and stdout piped, killed (SIGKILL) and reaped
// when the Child goes out of scope, and killed by the kernel if the test process dies first
// (PR_SET_PDEATHSIG), so a failing or timed-out test leaves no orphans.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace grapple::bus::testing {

class Child {
 public:
  // Starts `program` (a path) with `args` and extra environment entries "NAME=value".
  // Throws std::runtime_error if it cannot.
  Child(const std::string& program, const std::vector<std::string>& args,
        const std::vector<std::string>& env = {});
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Next line of the child's stdout (without '\n'), or nullopt on time-out / end of output.
  std::optional<std::string> readLine(std::chrono::milliseconds timeout);
  // Everything the child printed so far (all lines read, for failure messages).
  const std::string& transcript() const { return transcript_; }
  // Writes `line` + '\n' to the child's stdin.
  void writeLine(const std::string& line);
  // Closes the child's stdin (our probes exit when it closes).
  void closeStdin();
  // Waits for exit; the exit code, or nullopt on time-out (the child is then still running).
  std::optional<int> wait(std::chrono::milliseconds timeout);
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int stdout_fd_ = -1;
  std::string buffer_;
  std::string transcript_;
  std::optional<int> status_;
};

// GRAPPLE_BIN_DIR "/grapple-bus-probe".
std::string probePath();

}  // namespace grapple::bus::testing
