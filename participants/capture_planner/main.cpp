// grapple-capture-planner: the capture planner on the bus (mission.md "Participants").
// Flags, then capture_node::run until SIGINT/SIGTERM. Bad flags -> one line on stderr, exit 2;
// a set-up failure (bad scenario, bus error, no state within --wait-s) -> exit 1.
#include <cstdio>

#include "capture_planner_node.hpp"
#include "grapple/participant/cli.hpp"

int main(int argc, char** argv) {
  namespace cn = grapple::capture_node;
  namespace gp = grapple::participant;
  CLI::App app{"grapple-capture-planner: plans the capture approach (null-space IEM descent) and publishes it"};
  cn::NodeOptions o;
  std::string dds;
  gp::addCommonFlags(app, o, dds, "accepted for the common flags; the planner is event driven",
                     "how long to wait for the first robot + target state [s]");
  if (const auto code = gp::parse(app, argc, argv, "grapple-capture-planner", dds, o.vendor)) return *code;
  std::atomic<bool>& stop = gp::installStopHandlers();
  return gp::run("grapple-capture-planner", [&] {
    const cn::RunSummary s = cn::run(o, stop);
    std::printf("grapple-capture-planner: %llu plans, last %s\n", static_cast<unsigned long long>(s.plans),
                s.last_status.c_str());
    return 0;
  });
}
