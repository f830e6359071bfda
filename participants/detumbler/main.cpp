// grapple-detumbler: the detumble planner on the bus (mission.md "Participants").
// Flags, then detumbler_node::run until SIGINT/SIGTERM. Bad flags -> one line on stderr, exit 2;
// a set-up failure (bad scenario, bus error, no capture event within --wait-s) -> exit 1.
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>

#include "detumbler_node.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  namespace dn = grapple::detumbler_node;
  CLI::App app{"grapple-detumbler: plans the detumbling path (Bezier + PSO) on a capture event"};
  dn::NodeOptions o;
  std::string dds;
  bool no_workspace = false;
  app.add_option("--scenario", o.scenario, "Scenario YAML file")->required();
  app.add_option("--dds", dds, "cyclonedds | fastdds (default: $GRAPPLE_DDS, else cyclonedds)");
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--run-id", o.run_id, "run id (DDS partition)");
  app.add_option("--realtime", o.realtime, "accepted for the common flags; the detumbler is event driven")
      ->check(CLI::PositiveNumber);
  app.add_option("--wait-s", o.wait_s, "how long to wait for the first capture event [s]; 0: forever")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--no-workspace", no_workspace, "skip the inverse-kinematics workspace check");
  try {
    app.parse(argc, argv);
    o.workspace = !no_workspace;
    o.vendor = dds.empty() ? grapple::bus::defaultVendor() : grapple::bus::parseVendor(dds);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-detumbler: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    const dn::RunSummary s = dn::run(o, g_stop);
    std::printf("grapple-detumbler: %llu plans, %llu re-sent, last %s\n",
                static_cast<unsigned long long>(s.plans),
                static_cast<unsigned long long>(s.republished), s.last_status.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-detumbler: error: %s\n", e.what());
    return 1;
  }
}
