// grapple-detumbler: the detumble planner on the bus (mission.md "Participants").
// Flags, then detumbler_node::run until SIGINT/SIGTERM. Bad flags -> one line on stderr, exit 2;
// a set-up failure (bad scenario, bus error, no capture event within --wait-s) -> exit 1.
#include <cstdio>

#include "detumbler_node.hpp"
#include "grapple/participant/cli.hpp"

int main(int argc, char** argv) {
  namespace dn = grapple::detumbler_node;
  namespace gp = grapple::participant;
  CLI::App app{"grapple-detumbler: plans the detumbling path (Bezier + PSO) on a capture event"};
  dn::NodeOptions o;
  std::string dds;
  bool print_dds_config = false;
  bool no_workspace = false;
  gp::addCommonFlags(app, o, dds, print_dds_config, "accepted for the common flags; the detumbler is event driven",
                     "how long to wait for the first capture event [s]; 0: forever");
  app.add_flag("--no-workspace", no_workspace, "skip the inverse-kinematics workspace check");
  app.add_flag("--strict-writers", o.strict_writers,
               "take inputs only from writers announced as their role in this run (grapple-launch sets it)");
  if (const auto code = gp::parse(app, argc, argv, "grapple-detumbler", dds, o.vendor)) return *code;
  if (const auto code = gp::printDdsConfigIf(print_dds_config, "grapple-detumbler", o, "detumbler")) return *code;
  o.workspace = !no_workspace;
  std::atomic<bool>& stop = gp::installStopHandlers();
  return gp::run("grapple-detumbler", [&] {
    const dn::RunSummary s = dn::run(o, stop);
    std::printf("grapple-detumbler: %llu plans, %llu re-sent, last %s\n",
                static_cast<unsigned long long>(s.plans),
                static_cast<unsigned long long>(s.republished), s.last_status.c_str());
    // For the launcher's summary (foreign_samples).
    std::printf("grapple-detumbler: final {\"plans\":%llu,\"foreign_samples\":%llu}\n",
                static_cast<unsigned long long>(s.plans), static_cast<unsigned long long>(s.foreign_samples));
    return 0;
  });
}
