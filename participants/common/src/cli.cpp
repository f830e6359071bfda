#include "grapple/participant/cli.hpp"

#include <csignal>
#include <cstdio>
#include <exception>

namespace grapple::participant {
namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }
}  // namespace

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
