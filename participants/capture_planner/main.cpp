// grapple-capture-planner: the capture planner on the bus (mission.md "Participants").
// Flags, then capture_node::run until SIGINT/SIGTERM. Bad flags -> one line on stderr, exit 2;
// a set-up failure (bad scenario, bus error, no state within --wait-s) -> exit 1.
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>

#include "capture_planner_node.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  namespace cn = grapple::capture_node;
  CLI::App app{"grapple-capture-planner: plans the capture approach (null-space IEM descent) and publishes it"};
  cn::NodeOptions o;
  std::string dds;
  app.add_option("--scenario", o.scenario, "Scenario YAML file")->required();
  app.add_option("--dds", dds, "cyclonedds | fastdds (default: $GRAPPLE_DDS, else cyclonedds)");
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--run-id", o.run_id, "run id (DDS partition)");
  app.add_option("--realtime", o.realtime, "accepted for the common flags; the planner is event driven")
      ->check(CLI::PositiveNumber);
  app.add_option("--wait-s", o.wait_s, "how long to wait for the first robot + target state [s]")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
    o.vendor = dds.empty() ? grapple::bus::defaultVendor() : grapple::bus::parseVendor(dds);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "grapple-capture-planner: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-capture-planner: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    const cn::RunSummary s = cn::run(o, g_stop);
    std::printf("grapple-capture-planner: %llu plans, last %s\n", static_cast<unsigned long long>(s.plans),
                s.last_status.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-capture-planner: error: %s\n", e.what());
    return 1;
  }
}
