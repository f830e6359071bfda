#pragma once
// Validating reader over yaml-cpp nodes: every error names the file, the line (1-based, from
// Node::Mark()), the key path and the offending value. Private to grapple_scenario.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace grapple::scenario::detail {

// "[1, 2, 3]" / "{a: 1}" / "text": the value as the user wrote it, for messages.
std::string repr(const YAML::Node& node);

[[noreturn]] void fail(const std::string& file, const YAML::Mark& mark, const std::string& key,
                       const std::string& problem, const YAML::Node& value);
[[noreturn]] void fail(const std::string& file, const YAML::Mark& mark, const std::string& key,
                       const std::string& problem);

// One YAML mapping. Every key asked for (present or not) becomes a known key; finish() rejects
// the keys nobody asked for, listing the known ones.
class MapReader {
 public:
  // `node` must be a map (else error at `mark`); an absent (undefined/null) node reads as empty.
  MapReader(std::string file, const YAML::Node& node, std::string path, YAML::Mark mark);

  bool has(const std::string& key);
  // Required value node; error "missing key" at the map's line.
  YAML::Node node(const std::string& key);
  const std::string& file() const { return file_; }
  std::string path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  YAML::Mark markOf(const std::string& key);  // line of the key (the map's if absent)
  YAML::Mark mark() const { return mark_; }

  // A sub-map (absent: empty reader, so its defaults apply).
  MapReader map(const std::string& key);

  // Typed getters. `check` returns an error text or "" when the value is acceptable.
  using Check = std::function<std::string(double)>;
  double number(const std::string& key, std::optional<double> fallback, const Check& check = {});
  int integer(const std::string& key, std::optional<int> fallback, int lo, int hi);
  std::uint64_t unsignedInteger(const std::string& key, std::optional<std::uint64_t> fallback);
  bool boolean(const std::string& key, std::optional<bool> fallback);
  std::string string(const std::string& key, std::optional<std::string> fallback);
  // A list of exactly n finite numbers (n < 0: any length >= 1).
  Eigen::VectorXd vector(const std::string& key, int n, std::optional<Eigen::VectorXd> fallback,
                         const Check& element_check = {});
  Eigen::Vector3d vector3(const std::string& key, std::optional<Eigen::Vector3d> fallback,
                          const Check& element_check = {});

  void finish();

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node, value;
    bool asked = false;
  };
  Entry* find(const std::string& key);
  std::string file_, path_;
  YAML::Mark mark_;
  std::vector<Entry> entries_;
  std::vector<std::string> known_;
};

// Checks for MapReader::number.
MapReader::Check positive();
MapReader::Check nonNegative();
MapReader::Check inRange(double lo, double hi, bool lo_open, bool hi_open);

// Reads one scalar as a finite double; error names the path.
double scalarNumber(const std::string& file, const YAML::Node& value, const std::string& path);

}  // namespace grapple::scenario::detail
