// grapple-monitor: wiring only (style.md 3); the logic is in grapple_monitor.
#include <atomic>
#include <csignal>

#include "grapple/monitor/cli.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);  // `echo ... | head -1`: a failed write ends the loop instead
  return grapple::monitor::monitorMain(argc, argv, g_stop);
}
