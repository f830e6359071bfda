// Where a launcher's participants run on this host's CPUs (grapple-launch --cpus; docs/performance.md
// "CPU placement"). The lockstep step is a chain: the plant sends a step's state, the controller
// answers with its command, the plant steps; exactly one of them runs at any instant. Kept on one
// CPU, each hand-off is a switch on that CPU; spread over two, each one is a cross-CPU wake-up (an
// inter-processor interrupt, a VM exit on a virtual machine) and the chain queues behind whatever
// runs on the other CPU (the logger's JSON and SQLite work). So the plant and the controller share
// one CPU, the step path's, and the participants off the step path (logger, capture planner,
// detumbler) get the others.
//
// The step path's CPU is claimed with a lock file per CPU (flock, released by the kernel when the
// launcher dies however it dies), so launchers running side by side on one host (a test suite at
// -j2, a campaign's jobs) take different CPUs; when every allowed CPU is claimed, or only one is
// allowed, nothing is pinned and the placement says why.
#pragma once

#include <string>
#include <vector>

namespace grapple::launch {

struct CpuPlacement {
  std::string mode;            // "auto", "off", or the CPU number given to --cpus
  std::vector<int> step_path;  // the plant's and the controller's CPU (empty: not pinned)
  std::vector<int> off_path;   // the logger's, capture planner's and detumbler's (empty: not pinned)
  std::string note;            // why nothing is pinned, or that the CPU is shared with another launcher
};

// The CPUs this process may run on (sched_getaffinity), ascending.
std::vector<int> allowedCpus();

// "0-1,4" for {0, 1, 4}.
std::string cpuList(const std::vector<int>& cpus);

// "" when SPEC is auto, off or a CPU number this process may run on, else why not (without the
// flag's name: "'x' is not auto, off or a CPU number"). The command line checks with it.
std::string cpusProblem(const std::string& spec);

// The placement of --cpus SPEC, holding the step path's CPU claimed until destroyed.
//   auto: the first allowed CPU no other launcher has claimed, the other allowed CPUs off the path;
//   off:  nothing pinned;
//   N:    CPU N for the step path (claimed, or shared with the launcher holding it, said in `note`).
// Lock files are `grapple-step-cpu-N.lock` in $GRAPPLE_CPU_LOCK_DIR, else /tmp.
class CpuClaim {
 public:
  // Throws std::invalid_argument naming --cpus when SPEC is none of the above or N is not allowed.
  // Without `step_path_here` (a launcher of part of a mission that runs neither the plant nor the
  // controller) nothing is claimed or pinned; the spec is still checked.
  explicit CpuClaim(const std::string& spec, bool step_path_here = true);
  ~CpuClaim();
  CpuClaim(const CpuClaim&) = delete;
  CpuClaim& operator=(const CpuClaim&) = delete;

  const CpuPlacement& placement() const { return placement_; }

 private:
  CpuPlacement placement_;
  int fd_ = -1;  // the lock file of the claimed CPU
};

}  // namespace grapple::launch
