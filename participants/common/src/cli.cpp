#include "grapple/participant/cli.hpp"

#include <csignal>
#include <cstdio>
#include <exception>

namespace grapple::participant {
namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }
}  // namespace

void addNetworkFlags(CLI::App& app, bus::NetworkOptions& net, bool& print) {
  app.add_option("--iface", net.iface,
                 "network interface (name or this host's IPv4 address) for DDS (default: $GRAPPLE_DDS_IFACE, else "
                 "loopback)");
  app.add_option("--peers", net.peers,
                 "hosts whose participants to discover by unicast, comma-separated (default: $GRAPPLE_DDS_PEERS, "
                 "else multicast on --iface)")
      ->delimiter(',');
  app.add_flag("--print-dds-config", print,
               "print the DDS vendor configuration generated for these flags (to adapt and pass back as "
               "CYCLONEDDS_URI / FASTRTPS_DEFAULT_PROFILES_FILE) and exit");
}

void addSecurityFlags(CLI::App& app, bus::SecurityOptions& security, bool identity) {
  app.add_option("--secure", security.dir,
                 "DDS Security: the CA, governance and identities of scripts/make-security.sh DIR (docs/security.md)")
      ->check([](const std::string& dir) { return bus::securityDirProblem(dir); });
  if (identity)
    app.add_option("--identity", security.identity, "with --secure: the identity (a folder of DIR) to use")
        ->needs("--secure");
}

int printDdsConfig(const char* program, const bus::ParticipantOptions& options) {
  return run(program, [&] {
    std::printf("%s\n", bus::ddsConfig(options).c_str());
    return 0;
  });
}

std::optional<int> parse(CLI::App& app, int argc, char** argv, const char* program,
                         const std::string& dds, bus::Vendor& vendor) {
  try {
    app.parse(argc, argv);
    vendor = dds.empty() ? bus::defaultVendor() : bus::parseVendor(dds);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const std::exception& e) {  // CLI::ParseError and BusError: one line each
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  }
  return std::nullopt;
}

int run(const char* program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 1;
  }
}

std::atomic<bool>& installStopHandlers() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGHUP, onSignal);  // a closed terminal or a dropped ssh: end cleanly, like Ctrl-C
  return g_stop;
}

}  // namespace grapple::participant
