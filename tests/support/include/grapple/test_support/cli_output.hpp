#pragma once
// What tests of the command-line tools share: a folder of the test process's own, and the JSON
// object a grapple tool prints on the last line of stdout (--json).
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace grapple::test_support {

// <tmp>/<prefix>_<pid>, created on first use.
inline std::filesystem::path processTempDir(const std::string& prefix) {
  std::filesystem::path p = std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(p);
  return p;
}

// The last line of `out` that starts a JSON object (the whole of `out` when it is one); a
// discarded value (is_discarded()) when it does not parse.
inline nlohmann::json lastJsonObject(const std::string& out) {
  const std::size_t b = out.rfind("\n{");
  return nlohmann::json::parse(b == std::string::npos ? out : out.substr(b + 1), nullptr, false);
}

}  // namespace grapple::test_support
