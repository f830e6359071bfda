// JSON value -> YAML text in the style of `ros2 topic echo`: block mappings and sequences,
// keys in the message's field order, scalars plain unless YAML would misread them.
#pragma once

#include <string>

#include "grapple/monitor/json.hpp"

namespace grapple::monitor {

struct YamlOptions {
  // Arrays longer than this print as "<array of N>" (like `ros2 topic echo --no-arr` beyond a
  // size); 0 = print every element.
  std::size_t max_array = 0;
};

// One YAML document (no "---"), ending in a newline. A scalar root prints as the scalar alone.
// Non-finite doubles print as .nan / .inf / -.inf. [allocates]
std::string toYaml(const Json& value, const YamlOptions& options = {});

}  // namespace grapple::monitor
