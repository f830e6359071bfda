#include "grapple/test_support/security_files.hpp"

#include <stdlib.h>

#include <filesystem>
#include <vector>

#include "grapple/test_support/run_command.hpp"

namespace grapple::test_support {

std::string SecurityFiles::script() { return std::string(GRAPPLE_SOURCE_DIR) + "/scripts/make-security.sh"; }

SecurityFiles::SecurityFiles(const std::string& prefix) {
  std::string tmpl = "/tmp/" + prefix + "XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr) {
    error = "mkdtemp " + tmpl + " failed";
    return;
  }
  root = buf.data();
  dir = root + "/sec";
  const CommandResult r = runCommand(script() + " " + dir);
  out = r.out;
  if (r.exit_code != 0) error = script() + " failed: " + r.err;
}

SecurityFiles::~SecurityFiles() {
  std::error_code ec;
  if (!root.empty()) std::filesystem::remove_all(root, ec);
}

}  // namespace grapple::test_support
