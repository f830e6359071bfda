// A child process started by grapple-launch (a participant) or grapple-campaign (a run): its
// stdout kept whole (the summary JSON line is read from it), its stderr forwarded line by line
// with a "[name] " prefix (the last line is kept as the reason when it fails). It runs in its
// own process group and dies with its parent however that dies (PR_SET_PDEATHSIG).
#pragma once

#include <sys/types.h>

#include <cstdio>
#include <string>
#include <vector>

namespace grapple::launch {

class Process {
 public:
  // Starts argv[0] (a path) with argv, `nice` added to its nice value (0: as the launcher's) and
  // run on `cpus` (empty: the launcher's CPUs); a failure to renice or to pin is not an error.
  // Throws std::runtime_error naming the program when it cannot be started (missing, not
  // executable).
  Process(std::string name, std::vector<std::string> argv, int nice = 0, const std::vector<int>& cpus = {});
  ~Process();  // a still-running child is killed (SIGKILL) and reaped
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  // Reaps the child if it has exited (non-blocking).
  bool running();
  // Exit code once !running(): the code, or 128 + signal number.
  int exitCode() const { return exit_code_; }
  // The signal that killed it (0 if it exited).
  int exitSignal() const { return signal_; }
  // "exited with code N" or "was killed by signal SIGKILL", once !running().
  std::string exitDescription() const;
  void signal(int sig);
  // Stopped by a signal (SIGSTOP/SIGTSTP) or a tracer: its /proc state is T or t.
  bool isStopped() const;
  // Reads what the child has written so far (non-blocking); stderr lines go to `forward`.
  void pump(std::FILE* forward);
  const std::string& out() const { return out_; }
  const std::string& lastLine() const { return last_err_; }  // last stderr line
  // The last stderr line that reports an error ("error", "ERROR", "[critical]"); "" if none.
  const std::string& lastErrorLine() const { return last_error_; }
  std::string commandLine() const;

 private:
  std::string name_;
  std::vector<std::string> argv_;
  pid_t pid_ = -1;
  int out_fd_ = -1, err_fd_ = -1;
  bool exited_ = false;
  int exit_code_ = -1;
  int signal_ = 0;
  std::string out_, err_partial_, last_err_, last_error_;
};

}  // namespace grapple::launch
