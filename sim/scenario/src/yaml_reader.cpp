#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "grapple/scenario/scenario.hpp"

namespace grapple::scenario::detail {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

bool isAbsent(const YAML::Node& n) { return !n.IsDefined() || n.IsNull(); }

}  // namespace

std::string repr(const YAML::Node& node) {
  if (!node.IsDefined()) return "<absent>";
  switch (node.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return node.Scalar();
    case YAML::NodeType::Sequence: {
      std::string out = "[";
      for (std::size_t i = 0; i < node.size(); ++i) {
        if (i) out += ", ";
        out += repr(node[i]);
      }
      return out + "]";
    }
    case YAML::NodeType::Map: {
      std::string out = "{";
      bool first = true;
      for (const auto& kv : node) {
        if (!first) out += ", ";
        first = false;
        out += repr(kv.first) + ": " + repr(kv.second);
      }
      return out + "}";
    }
    default: return "?";
  }
}

void fail(const std::string& file, const YAML::Mark& mark, const std::string& key,
          const std::string& problem) {
  const std::string line = mark.is_null() ? "?" : std::to_string(mark.line + 1);
  throw ScenarioError(file + ":" + line + ": " + key + ": " + problem);
}

void fail(const std::string& file, const YAML::Mark& mark, const std::string& key,
          const std::string& problem, const YAML::Node& value) {
  fail(file, mark, key, problem + " (value: " + repr(value) + ")");
}

double scalarNumber(const std::string& file, const YAML::Node& value, const std::string& path) {
  if (!value.IsScalar()) fail(file, value.Mark(), path, "expected a number", value);
  double v = 0.0;
  if (!YAML::convert<double>::decode(value, v)) {
    fail(file, value.Mark(), path, "expected a number", value);
  }
  if (!std::isfinite(v)) fail(file, value.Mark(), path, "must be finite", value);
  return v;
}

MapReader::MapReader(std::string file, const YAML::Node& node, std::string key_path, YAML::Mark mark)
    : file_(std::move(file)), path_(std::move(key_path)), mark_(mark) {
  if (isAbsent(node)) return;
  if (!node.IsMap()) fail(file_, node.Mark(), path_.empty() ? "<root>" : path_, "expected a mapping", node);
  // A block map's own mark is its first entry; the key that opened it (mark) reads better.
  if (mark_.is_null()) mark_ = node.Mark();
  for (const auto& kv : node) {
    Entry e;
    if (!kv.first.IsScalar()) fail(file_, kv.first.Mark(), path_, "keys must be plain names", kv.first);
    e.key = kv.first.Scalar();
    e.key_node = kv.first;
    e.value = kv.second;
    for (const Entry& other : entries_) {
      if (other.key == e.key) fail(file_, kv.first.Mark(), path(e.key), "duplicate key");
    }
    entries_.push_back(std::move(e));
  }
}

MapReader::Entry* MapReader::find(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  for (Entry& e : entries_) {
    if (e.key == key) {
      e.asked = true;
      return &e;
    }
  }
  return nullptr;
}

bool MapReader::has(const std::string& key) {
  const Entry* e = find(key);
  return e != nullptr && !isAbsent(e->value);
}

YAML::Mark MapReader::markOf(const std::string& key) {
  const Entry* e = find(key);
  return e ? e->key_node.Mark() : mark_;
}

YAML::Node MapReader::node(const std::string& key) {
  const Entry* e = find(key);
  if (!e || isAbsent(e->value)) fail(file_, e ? e->key_node.Mark() : mark_, path(key), "missing required key");
  return e->value;
}

MapReader MapReader::map(const std::string& key) {
  const Entry* e = find(key);
  if (!e) return MapReader(file_, YAML::Node(), path(key), mark_);
  if (!isAbsent(e->value) && !e->value.IsMap()) {
    fail(file_, e->key_node.Mark(), path(key), "expected a mapping", e->value);
  }
  return MapReader(file_, e->value, path(key), e->key_node.Mark());
}

double MapReader::number(const std::string& key, std::optional<double> fallback, const Check& check) {
  const Entry* e = find(key);
  if (!e || isAbsent(e->value)) {
    if (fallback) return *fallback;
    fail(file_, e ? e->key_node.Mark() : mark_, path(key), "missing required key");
  }
  if (!e->value.IsScalar()) fail(file_, e->key_node.Mark(), path(key), "expected a number", e->value);
  const double v = scalarNumber(file_, e->value, path(key));
  if (check) {
    const std::string why = check(v);
    if (!why.empty()) fail(file_, e->key_node.Mark(), path(key), why, e->value);
  }
  return v;
}

int MapReader::integer(const std::string& key, std::optional<int> fallback, int lo, int hi) {
  const double v = number(key, fallback ? std::optional<double>(*fallback) : std::nullopt,
                          [lo, hi](double x) -> std::string {
                            if (x != std::floor(x)) return "expected an integer";
                            if (x < lo || x > hi) {
                              return "must be an integer in [" + std::to_string(lo) + ", " +
                                     std::to_string(hi) + "]";
                            }
                            return "";
                          });
  return static_cast<int>(v);
}

std::uint64_t MapReader::unsignedInteger(const std::string& key, std::optional<std::uint64_t> fallback) {
  const Entry* e = find(key);
  if (!e || isAbsent(e->value)) {
    if (fallback) return *fallback;
    fail(file_, e ? e->key_node.Mark() : mark_, path(key), "missing required key");
  }
  std::uint64_t v = 0;
  const std::string s = e->value.IsScalar() ? e->value.Scalar() : std::string();
  if (s.empty() || s[0] == '-' || !YAML::convert<std::uint64_t>::decode(e->value, v)) {
    fail(file_, e->key_node.Mark(), path(key), "expected a non-negative integer", e->value);
  }
  return v;
}

bool MapReader::boolean(const std::string& key, std::optional<bool> fallback) {
  const Entry* e = find(key);
  if (!e || isAbsent(e->value)) {
    if (fallback) return *fallback;
    fail(file_, e ? e->key_node.Mark() : mark_, path(key), "missing required key");
  }
  bool v = false;
  if (!e->value.IsScalar() || !YAML::convert<bool>::decode(e->value, v)) {
    fail(file_, e->key_node.Mark(), path(key), "expected true or false", e->value);
  }
  return v;
}

std::string MapReader::string(const std::string& key, std::optional<std::string> fallback) {
  const Entry* e = find(key);
  if (!e || isAbsent(e->value)) {
    if (fallback) return *fallback;
    fail(file_, e ? e->key_node.Mark() : mark_, path(key), "missing required key");
  }
  if (!e->value.IsScalar()) fail(file_, e->key_node.Mark(), path(key), "expected a string", e->value);
  return e->value.Scalar();
}

Eigen::VectorXd MapReader::vector(const std::string& key, int n, std::optional<Eigen::VectorXd> fallback,
                                  const Check& element_check) {
  const Entry* e = find(key);
  if (!e || isAbsent(e->value)) {
    if (fallback) return *fallback;
    fail(file_, e ? e->key_node.Mark() : mark_, path(key), "missing required key");
  }
  const YAML::Node& v = e->value;
  if (!v.IsSequence()) {
    fail(file_, e->key_node.Mark(), path(key),
         n > 0 ? "expected a list of " + std::to_string(n) + " numbers" : "expected a list of numbers", v);
  }
  if ((n > 0 && static_cast<int>(v.size()) != n) || (n <= 0 && v.size() == 0)) {
    fail(file_, e->key_node.Mark(), path(key),
         "expected " + (n > 0 ? std::to_string(n) : std::string("at least 1")) + " numbers, got " +
             std::to_string(v.size()), v);
  }
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = path(key) + "[" + std::to_string(i) + "]";
    YAML::Node item = v[i];
    const YAML::Mark at = item.Mark().is_null() ? e->key_node.Mark() : item.Mark();
    if (!item.IsScalar()) fail(file_, at, p, "expected a number", item);
    out[static_cast<Eigen::Index>(i)] = scalarNumber(file_, item, p);
    if (element_check) {
      const std::string why = element_check(out[static_cast<Eigen::Index>(i)]);
      if (!why.empty()) fail(file_, at, p, why, item);
    }
  }
  return out;
}

Eigen::Vector3d MapReader::vector3(const std::string& key, std::optional<Eigen::Vector3d> fallback,
                                   const Check& element_check) {
  std::optional<Eigen::VectorXd> fb;
  if (fallback) fb = Eigen::VectorXd(*fallback);
  return vector(key, 3, fb, element_check);
}

void MapReader::finish() {
  for (const Entry& e : entries_) {
    if (e.asked) continue;
    std::string known;
    for (const std::string& k : known_) known += (known.empty() ? "" : ", ") + k;
    fail(file_, e.key_node.Mark(), path(e.key), "unknown key (known keys here: " + known + ")");
  }
}

MapReader::Check positive() {
  return [](double v) { return v > 0.0 ? std::string() : std::string("must be > 0"); };
}
MapReader::Check nonNegative() {
  return [](double v) { return v >= 0.0 ? std::string() : std::string("must be >= 0"); };
}
MapReader::Check inRange(double lo, double hi, bool lo_open, bool hi_open) {
  return [=](double v) -> std::string {
    const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (ok) return "";
    return "must be in " + std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  };
}

}  // namespace grapple::scenario::detail
