#include "grapple/test_support/run_command.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace grapple::test_support {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandResult runCommand(const std::string& command_line) {
  static std::atomic<int> counter{0};
  const std::string tag = "/tmp/grapple_cmd_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string cmd = command_line + " >" + tag + ".out 2>" + tag + ".err";
  CommandResult r;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(tag + ".out");
  r.err = readFile(tag + ".err");
  std::remove((tag + ".out").c_str());
  std::remove((tag + ".err").c_str());
  return r;
}

}  // namespace grapple::test_support
