// grapple-analyze SUBCOMMAND [flags]: offline studies on the libraries, no DDS.
#include <cstdio>
#include <exception>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"grapple-analyze: offline studies on the grapple libraries (no DDS)"};
  app.require_subcommand(1);
  // One line per subcommand.
  grapple::analyze::addIemCommand(app);
  grapple::analyze::addImpactCommand(app);
  grapple::analyze::addDetumbleCommand(app);
  grapple::analyze::addCaptureCommand(app);
  grapple::analyze::addReportCommand(app);
  grapple::analyze::addMissionCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {  // a command's result that is not a success, printed already
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "grapple-analyze: error: %s\n", e.what());
    return e.get_exit_code() != 0 ? e.get_exit_code() : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-analyze: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
