#include "grapple/test_support/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace grapple::test_support {

namespace {

using Clock = std::chrono::steady_clock;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

std::string binPath(const std::string& name) { return std::string(GRAPPLE_BIN_DIR) + "/" + name; }

ChildProcess::ChildProcess(const std::string& program, const std::vector<std::string>& args, ChildOptions options)
    : options_(std::move(options)) {
  std::vector<std::string> argv{program};
  argv.insert(argv.end(), args.begin(), args.end());
  start(argv);
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, ChildOptions options) : options_(std::move(options)) {
  if (argv.empty()) throw std::runtime_error("ChildProcess: empty argv");
  start(argv);
}

void ChildProcess::start(const std::vector<std::string>& argv_in) {
  const bool piped = options_.stdout_path.empty();
  std::vector<std::string> env_s = options_.env;  // putenv keeps the pointer: copies live until exec
  int in[2] = {-1, -1};
  int out[2] = {-1, -1};
  if (piped && (pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0)) {
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  std::vector<std::string> argv_s = argv_in;
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  if (piped) ::signal(SIGPIPE, SIG_IGN);  // a dead child must fail the test, not kill it
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);     // no orphans even if the test itself crashes
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    if (piped) {
      dup2(in[0], STDIN_FILENO);
      dup2(out[1], STDOUT_FILENO);
    } else {
      const int o = open(options_.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = options_.stderr_path.empty() ? o
                                                 : open(options_.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (o >= 0) dup2(o, STDOUT_FILENO);
      if (e >= 0) dup2(e, STDERR_FILENO);
    }
    for (const std::string& u : options_.unset_env) unsetenv(u.c_str());
    for (std::string& e : env_s) putenv(e.data());
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (piped) {
    close(in[0]);
    close(out[1]);
    stdin_fd_ = in[1];
    stdout_fd_ = out[0];
  }
}

ChildProcess::~ChildProcess() {
  if (running()) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (stdin_fd_ >= 0) close(stdin_fd_);
  if (stdout_fd_ >= 0) close(stdout_fd_);
  if (!options_.stdout_path.empty()) std::remove(options_.stdout_path.c_str());
  if (!options_.stderr_path.empty()) std::remove(options_.stderr_path.c_str());
}

std::optional<int> ChildProcess::wait(std::chrono::duration<double> timeout) {
  if (status_ || pid_ <= 0) return status_;
  const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  while (true) {
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) == pid_) {
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      if (stdout_fd_ >= 0) {  // keep the rest of its output for failure messages
        char chunk[4096];
        fcntl(stdout_fd_, F_SETFL, O_NONBLOCK);
        ssize_t n;
        while ((n = read(stdout_fd_, chunk, sizeof chunk)) > 0) {
          buffer_.append(chunk, static_cast<std::size_t>(n));
          transcript_.append(chunk, static_cast<std::size_t>(n));
        }
      }
      return status_;
    }
    if (Clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

int ChildProcess::waitOrKill(std::chrono::duration<double> timeout) {
  if (const std::optional<int> rc = wait(timeout)) return *rc;
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  status_ = -1;
  return -1;
}

void ChildProcess::signal(int sig) const {
  if (running()) kill(pid_, sig);
}

void ChildProcess::terminate() const { signal(SIGTERM); }

std::optional<std::string> ChildProcess::readLine(std::chrono::milliseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  while (true) {
    const std::size_t nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    if (stdout_fd_ < 0) return std::nullopt;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd p{stdout_fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    char chunk[4096];
    const ssize_t n = read(stdout_fd_, chunk, sizeof chunk);
    if (n <= 0) return std::nullopt;  // end of output
    buffer_.append(chunk, static_cast<std::size_t>(n));
    transcript_.append(chunk, static_cast<std::size_t>(n));
  }
}

void ChildProcess::writeLine(const std::string& line) {
  const std::string data = line + "\n";
  if (stdin_fd_ < 0 || write(stdin_fd_, data.data(), data.size()) != static_cast<ssize_t>(data.size())) {
    throw std::runtime_error("writing to child stdin failed");
  }
}

void ChildProcess::closeStdin() {
  if (stdin_fd_ >= 0) close(stdin_fd_);
  stdin_fd_ = -1;
}

std::string ChildProcess::out() const { return slurp(options_.stdout_path); }
std::string ChildProcess::err() const { return slurp(options_.stderr_path); }

}  // namespace grapple::test_support
