// A child process for multi-process tests: SIGKILLed and reaped when the ChildProcess goes out of
// scope, and killed by the kernel if the test process dies first (PR_SET_PDEATHSIG), so a
// failing or timed-out test leaves no orphans. Output either through pipes (stdin and stdout,
// read line by line) or into log files that are removed on destruction.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace grapple::test_support {

struct ChildOptions {
  // Empty: stdin and stdout are pipes (writeLine, readLine), stderr is inherited.
  // Otherwise stdout goes to this file, read with out().
  std::string stdout_path;
  // With stdout_path: stderr goes to this file (err()); empty: into stdout_path too.
  std::string stderr_path;
  std::vector<std::string> env;        // extra "NAME=value" entries
  std::vector<std::string> unset_env;  // variables removed from the child's environment
};

// stdout and stderr into one log file.
inline ChildOptions logFile(std::string path) {
  ChildOptions o;
  o.stdout_path = std::move(path);
  return o;
}
// Pipes, and extra "NAME=value" environment entries.
inline ChildOptions withEnv(std::vector<std::string> env) {
  ChildOptions o;
  o.env = std::move(env);
  return o;
}

// GRAPPLE_BIN_DIR "/" + name.
std::string binPath(const std::string& name);

class ChildProcess {
 public:
  // Starts `program` (a path) with `args`. Throws std::runtime_error if it cannot fork.
  ChildProcess(const std::string& program, const std::vector<std::string>& args, ChildOptions options = {});
  // argv[0] is the program.
  ChildProcess(const std::vector<std::string>& argv, ChildOptions options = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool started() const { return pid_ > 0; }
  bool running() const { return pid_ > 0 && !status_; }

  // Waits for exit: the exit code (128 + signal for a signal death), or nullopt on time-out
  // (the child is then still running).
  std::optional<int> wait(std::chrono::duration<double> timeout);
  // As wait, but on time-out the child is SIGKILLed and -1 returned.
  int waitOrKill(std::chrono::duration<double> timeout);
  void signal(int sig) const;  // if still running
  void terminate() const;      // SIGTERM

  // Pipe mode: next stdout line (without '\n'), or nullopt on time-out / end of output.
  std::optional<std::string> readLine(std::chrono::milliseconds timeout);
  // Pipe mode: everything read from stdout so far (for failure messages).
  const std::string& transcript() const { return transcript_; }
  // Pipe mode: writes `line` + '\n' to the child's stdin; closeStdin closes it.
  void writeLine(const std::string& line);
  void closeStdin();

  // File mode: the contents of the stdout / stderr files so far; output() == out().
  std::string out() const;
  std::string err() const;
  std::string output() const { return out(); }

 private:
  void start(const std::vector<std::string>& argv);

  ChildOptions options_;
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int stdout_fd_ = -1;
  std::string buffer_;
  std::string transcript_;
  std::optional<int> status_;
};

}  // namespace grapple::test_support
