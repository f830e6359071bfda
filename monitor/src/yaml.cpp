// JSON -> YAML text, ros2-echo style (indentless block sequences under a key).
#include "grapple/monitor/yaml.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string_view>

namespace grapple::monitor {
namespace {

using json = Json;

bool looksLikeNumber(const std::string& s) {
  const char* begin = s.c_str();
  char* end = nullptr;
  std::strtod(begin, &end);
  if (end != begin && *end == '\0') return true;
  // YAML 1.1 readers also take these as numbers
  return s == ".nan" || s == ".NaN" || s == ".inf" || s == "-.inf" || s == "+.inf" ||
         s == ".Inf" || s == "-.Inf";
}

bool yamlKeyword(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s == "true" || s == "false" || s == "yes" || s == "no" || s == "on" || s == "off" ||
         s == "y" || s == "n" || s == "null" || s == "~";
}

// Plain when a YAML reader gives back the same string; else JSON's double-quoted form (valid
// YAML, escapes included).
std::string scalarString(const std::string& s) {
  bool plain = !s.empty() && !looksLikeNumber(s) && !yamlKeyword(s) && s.front() != ' ' &&
               s.back() != ' ' && std::string_view("-?:,[]{}#&*!|>'\"%@`").find(s.front()) ==
                                      std::string_view::npos;
  for (std::size_t i = 0; plain && i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) plain = false;
    if (c == ':' && (i + 1 == s.size() || s[i + 1] == ' ')) plain = false;
    if (c == '#' && i > 0 && s[i - 1] == ' ') plain = false;
  }
  return plain ? s : json(s).dump();
}

std::string scalar(const json& v) {
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isnan(d)) return ".nan";
    if (std::isinf(d)) return d > 0 ? ".inf" : "-.inf";
    return v.dump();  // shortest text that reads back to the same double
  }
  if (v.is_string()) return scalarString(v.get_ref<const std::string&>());
  if (v.is_object()) return "{}";  // only reached when empty
  if (v.is_array()) return "[]";
  return v.dump();  // integers, bools, null
}

class Emitter {
 public:
  explicit Emitter(const YamlOptions& o) : o_(o) {}

  bool block(const json& v) const {
    if (v.is_object()) return !v.empty();
    if (v.is_array()) return !v.empty() && !truncated(v);
    return false;
  }
  bool truncated(const json& v) const { return o_.max_array > 0 && v.size() > o_.max_array; }
  std::string leaf(const json& v) const {
    if (v.is_array() && truncated(v)) return "<array of " + std::to_string(v.size()) + ">";
    return scalar(v);
  }

  void map(const json& obj, std::size_t indent, std::string& out) const {
    for (const auto& [k, v] : obj.items()) {
      out.append(indent, ' ');
      out += scalarString(k);
      out += ':';
      if (v.is_object() && block(v)) {
        out += '\n';
        map(v, indent + 2, out);
      } else if (block(v)) {
        out += '\n';
        seq(v, indent, out);  // ros2 style: "- x" at the key's own indentation
      } else {
        out += ' ';
        out += leaf(v);
        out += '\n';
      }
    }
  }

  void seq(const json& arr, std::size_t indent, std::string& out) const {
    for (const json& item : arr) {
      if (block(item)) {
        // Render the nested block one level in, then put "- " over its first indentation.
        std::string inner;
        if (item.is_object()) {
          map(item, indent + 2, inner);
        } else {
          seq(item, indent + 2, inner);
        }
        inner.replace(indent, 2, "- ");
        out += inner;
      } else {
        out.append(indent, ' ');
        out += "- ";
        out += leaf(item);
        out += '\n';
      }
    }
  }

 private:
  YamlOptions o_;
};

}  // namespace

std::string toYaml(const json& value, const YamlOptions& options) {
  const Emitter e(options);
  std::string out;
  if (value.is_object() && e.block(value)) {
    e.map(value, 0, out);
  } else if (e.block(value)) {
    e.seq(value, 0, out);
  } else {
    out = e.leaf(value) + "\n";
  }
  return out;
}

}  // namespace grapple::monitor
