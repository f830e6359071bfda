#include "process.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace grapple::launch {
namespace {

void setNonBlocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

}  // namespace

Process::Process(std::string name, std::vector<std::string> argv, int nice_increment, const std::vector<int>& cpus)
    : name_(std::move(name)), argv_(std::move(argv)) {
  if (argv_.empty()) throw std::runtime_error(name_ + ": no program");
  if (access(argv_[0].c_str(), X_OK) != 0)
    throw std::runtime_error(name_ + ": cannot run " + argv_[0] + ": " + std::strerror(errno));
  int out[2], err[2], status[2];
  if (pipe(out) != 0 || pipe(err) != 0 || pipe2(status, O_CLOEXEC) != 0)
    throw std::runtime_error(name_ + ": pipe: " + std::strerror(errno));
  std::vector<char*> args;
  for (std::string& a : argv_) args.push_back(a.data());
  args.push_back(nullptr);
  cpu_set_t cpu_set;
  CPU_ZERO(&cpu_set);
  for (int c : cpus)
    if (c >= 0 && c < CPU_SETSIZE) CPU_SET(c, &cpu_set);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error(name_ + ": fork: " + std::strerror(errno));
  if (pid_ == 0) {
    // Child: own process group (a terminal Ctrl-C reaches the launcher, which forwards it), and
    // SIGTERM when the launcher dies, however it dies (SIGKILL included): no participant
    // outlives it. If it died before prctl took effect, the child is already orphaned.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(128 + SIGTERM);
    if (nice_increment != 0) (void)!nice(nice_increment);
    if (!cpus.empty()) (void)sched_setaffinity(0, sizeof cpu_set, &cpu_set);
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    close(out[0]);
    close(out[1]);
    close(err[0]);
    close(err[1]);
    close(status[0]);
    execv(args[0], args.data());
    const int e = errno;
    (void)!write(status[1], &e, sizeof e);
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  close(status[1]);
  int e = 0;
  const ssize_t n = read(status[0], &e, sizeof e);  // EOF (0) when exec succeeded
  close(status[0]);
  out_fd_ = out[0];
  err_fd_ = err[0];
  setNonBlocking(out_fd_);
  setNonBlocking(err_fd_);
  if (n == static_cast<ssize_t>(sizeof e)) {
    waitpid(pid_, nullptr, 0);
    exited_ = true;
    throw std::runtime_error(name_ + ": cannot run " + argv_[0] + ": " + std::strerror(e));
  }
}

Process::~Process() {
  if (pid_ > 0 && !exited_) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

bool Process::running() {
  if (exited_) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == 0) return true;
  exited_ = true;
  if (r < 0) {
    exit_code_ = 255;
  } else if (WIFEXITED(status)) {
    exit_code_ = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    exit_code_ = 128 + WTERMSIG(status);
    signal_ = WTERMSIG(status);
  }
  return false;
}

std::string Process::exitDescription() const {
  if (signal_ > 0) {
    const char* abbrev = sigabbrev_np(signal_);
    return std::string("was killed by signal ") + (abbrev ? std::string("SIG") + abbrev : std::to_string(signal_));
  }
  return "exited with code " + std::to_string(exit_code_);
}

bool Process::isStopped() const {
  if (pid_ <= 0 || exited_) return false;
  std::FILE* f = std::fopen(("/proc/" + std::to_string(pid_) + "/stat").c_str(), "r");
  if (f == nullptr) return false;
  char buf[512] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string stat(buf, n);
  const std::size_t paren = stat.rfind(')');  // "pid (comm) S ..."; comm may hold spaces
  return paren != std::string::npos && paren + 2 < stat.size() && (stat[paren + 2] == 'T' || stat[paren + 2] == 't');
}

void Process::signal(int sig) {
  if (pid_ > 0 && !exited_) kill(pid_, sig);
}

void Process::pump(std::FILE* forward) {
  char buf[8192];
  for (;;) {
    const ssize_t n = read(out_fd_, buf, sizeof buf);
    if (n <= 0) break;
    out_.append(buf, static_cast<std::size_t>(n));
  }
  for (;;) {
    const ssize_t n = read(err_fd_, buf, sizeof buf);
    if (n <= 0) break;
    err_partial_.append(buf, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = err_partial_.find('\n')) != std::string::npos) {
      const std::string line = err_partial_.substr(0, nl);
      err_partial_.erase(0, nl + 1);
      if (!line.empty()) last_err_ = line;
      if (line.find("error") != std::string::npos || line.find("ERROR") != std::string::npos ||
          line.find("[critical]") != std::string::npos)
        last_error_ = line;
      if (forward != nullptr) std::fprintf(forward, "[%s] %s\n", name_.c_str(), line.c_str());
    }
  }
}

std::string Process::commandLine() const {
  std::string s;
  for (const std::string& a : argv_) s += (s.empty() ? "" : " ") + a;
  return s;
}

}  // namespace grapple::launch
