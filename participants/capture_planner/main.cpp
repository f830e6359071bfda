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
  bool print_dds_config = false;
  gp::addCommonFlags(app, o, dds, print_dds_config, "accepted for the common flags; the planner is event driven",
                     "how long to wait for the first robot + target state [s]");
  app.add_flag("--strict-writers", o.strict_writers,
               "take inputs only from writers announced as their role in this run (grapple-launch sets it)");
  if (const auto code = gp::parse(app, argc, argv, "grapple-capture-planner", dds, o.vendor)) return *code;
  if (const auto code = gp::printDdsConfigIf(print_dds_config, "grapple-capture-planner", o, "capture-planner")) return *code;
  std::atomic<bool>& stop = gp::installStopHandlers();
  return gp::run("grapple-capture-planner", [&] {
    const cn::RunSummary s = cn::run(o, stop);
    std::printf("grapple-capture-planner: %llu plans, last %s\n", static_cast<unsigned long long>(s.plans),
                s.last_status.c_str());
    // For the launcher's summary (foreign_samples).
    std::printf("grapple-capture-planner: final {\"plans\":%llu,\"foreign_samples\":%llu}\n",
                static_cast<unsigned long long>(s.plans), static_cast<unsigned long long>(s.foreign_samples));
    return 0;
  });
}
