#include "cpu_placement.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace grapple::launch {
namespace {

std::string lockDir() {
  const char* d = std::getenv("GRAPPLE_CPU_LOCK_DIR");
  return d != nullptr && *d != '\0' ? d : "/tmp";
}

// Opens CPU `cpu`'s lock file and takes its lock if nobody holds it. Returns the descriptor
// (locked) or -1: held by another launcher (`busy`), or not usable (`why`: a directory or file
// this user cannot open).
int tryClaim(int cpu, bool& busy, std::string& why) {
  busy = false;
  const std::string path = fmt::format("{}/grapple-step-cpu-{}.lock", lockDir(), cpu);
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) {
    why = fmt::format("cannot open {}: {}", path, std::strerror(errno));
    return -1;
  }
  (void)fchmod(fd, 0666);  // other users' launchers claim through the same file (umask aside)
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    close(fd);
    if (e == EWOULDBLOCK) {
      busy = true;
    } else {
      why = fmt::format("cannot lock {}: {}", path, std::strerror(e));
    }
    return -1;
  }
  return fd;
}

std::vector<int> without(const std::vector<int>& all, int cpu) {
  std::vector<int> out;
  for (int c : all)
    if (c != cpu) out.push_back(c);
  return out;
}

}  // namespace

std::vector<int> allowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> out;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return out;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) out.push_back(c);
  return out;
}

std::string cpuList(const std::vector<int>& cpus) {
  std::string out;
  for (std::size_t i = 0; i < cpus.size();) {
    std::size_t j = i;
    while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += j == i ? fmt::format("{}", cpus[i]) : fmt::format("{}-{}", cpus[i], cpus[j]);
    i = j + 1;
  }
  return out;
}

std::string cpusProblem(const std::string& spec) {
  if (spec == "auto" || spec == "off") return "";
  int cpu = -1;
  std::size_t used = 0;
  try {
    cpu = std::stoi(spec, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != spec.size() || cpu < 0 || !std::isdigit(static_cast<unsigned char>(spec[0])))
    return fmt::format("'{}' is not auto, off or a CPU number", spec);
  const std::vector<int> allowed = allowedCpus();
  if (std::find(allowed.begin(), allowed.end(), cpu) == allowed.end())
    return fmt::format("CPU {} is not one this launcher may run on (CPUs {})", cpu, cpuList(allowed));
  return "";
}

CpuClaim::CpuClaim(const std::string& spec, bool step_path_here) {
  placement_.mode = spec;
  if (spec == "off") return;
  const std::vector<int> allowed = allowedCpus();
  const char* const not_here = "neither the plant nor the controller runs here: nothing pinned";
  if (spec == "auto") {
    if (!step_path_here) {
      placement_.note = not_here;
      return;
    }
    if (allowed.size() < 2) {
      placement_.note = fmt::format("{} CPU allowed (CPUs {}): nothing to separate", allowed.size(), cpuList(allowed));
      return;
    }
    std::string why;
    for (int c : allowed) {
      bool busy = false;
      fd_ = tryClaim(c, busy, why);
      if (fd_ >= 0) {
        placement_.step_path = {c};
        placement_.off_path = without(allowed, c);
        return;
      }
    }
    placement_.note = why.empty() ? fmt::format("every allowed CPU ({}) is the step path of another grapple-launch: "
                                                "nothing pinned", cpuList(allowed))
                                  : why + ": nothing pinned";
    return;
  }
  // A CPU number.
  if (const std::string problem = cpusProblem(spec); !problem.empty()) throw std::invalid_argument("--cpus: " + problem);
  const int cpu = std::stoi(spec);
  if (!step_path_here) {
    placement_.note = not_here;
    return;
  }
  placement_.step_path = {cpu};
  placement_.off_path = without(allowed, cpu);
  bool busy = false;
  std::string why;
  fd_ = tryClaim(cpu, busy, why);
  if (busy) placement_.note = fmt::format("CPU {} is also the step path of another grapple-launch", cpu);
  else if (fd_ < 0) placement_.note = why;
}

CpuClaim::~CpuClaim() {
  if (fd_ >= 0) close(fd_);  // releases the lock
}

}  // namespace grapple::launch
