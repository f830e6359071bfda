// Run one command to completion through the shell and keep what it printed (CLI tests).
#pragma once

#include <string>

namespace grapple::test_support {

struct CommandResult {
  int exit_code = -1;  // -1 if it did not exit normally
  std::string out, err;
};

// `command_line` goes to /bin/sh as is; stdout and stderr are captured separately.
CommandResult runCommand(const std::string& command_line);

// The whole file, or "" if it cannot be read.
std::string readFile(const std::string& path);

}  // namespace grapple::test_support
