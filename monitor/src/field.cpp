#include "grapple/monitor/field.hpp"

#include <charconv>
#include <optional>

namespace grapple::monitor {
namespace {

using json = Json;

std::string keysOf(const json& obj) {
  std::string keys;
  for (const auto& [k, v] : obj.items()) {
    keys += keys.empty() ? "" : ", ";
    keys += k;
  }
  return keys;
}

std::string kindOf(const json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a bool";
  if (v.is_null()) return "null";
  return "a value";
}

std::optional<std::size_t> index(const std::string& s) {
  std::size_t i = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return i;
}

// Walks the path; with `lenient_empty`, an index into an empty array ends the walk (valid).
const json* walk(const json& root, const std::vector<std::string>& parts, const std::string& text,
                 bool lenient_empty) {
  const json* cur = &root;
  std::string at;  // path walked so far
  for (const std::string& p : parts) {
    if (cur->is_object()) {
      const auto it = cur->find(p);
      if (it == cur->end()) {
        throw FieldError("unknown field '" + p + "' in --field '" + text + "' (fields " +
                         (at.empty() ? std::string("at the top level") : "of '" + at + "'") +
                         ": " + keysOf(*cur) + ")");
      }
      cur = &*it;
    } else if (cur->is_array()) {
      const auto i = index(p);
      if (!i) {
        throw FieldError("'" + at + "' is an array of " + std::to_string(cur->size()) +
                         "; '" + p + "' in --field '" + text + "' is not an index");
      }
      if (cur->empty() && lenient_empty) return nullptr;
      if (*i >= cur->size()) {
        throw FieldError("index " + p + " out of range for '" + at + "' (size " +
                         std::to_string(cur->size()) + ") in --field '" + text + "'");
      }
      cur = &(*cur)[*i];
    } else {
      throw FieldError("'" + at + "' is " + kindOf(*cur) + ", it has no field '" + p +
                       "' (--field '" + text + "')");
    }
    at += at.empty() ? p : "." + p;
  }
  return cur;
}

}  // namespace

FieldPath FieldPath::parse(std::string_view text) {
  FieldPath f;
  f.text_ = std::string(text);
  if (text.empty()) throw FieldError("--field: empty field path");
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = text.find('.', start);
    const std::string_view part =
        text.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
    if (part.empty()) {
      throw FieldError("--field '" + f.text_ + "': empty component (use a.b.2)");
    }
    f.parts_.emplace_back(part);
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return f;
}

Json FieldPath::select(const Json& value) const {
  return *walk(value, parts_, text_, false);
}

void FieldPath::validate(const Json& default_sample) const {
  walk(default_sample, parts_, text_, true);
}

}  // namespace grapple::monitor
