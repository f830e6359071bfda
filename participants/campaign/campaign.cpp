// Campaign files, run values, dispersed scenarios, bounds and the statistics: campaign.hpp.
#include "campaign.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "grapple/mission/summary_keys.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::campaign {
namespace {

namespace fs = std::filesystem;

int lineOf(const YAML::Node& n) { return n.Mark().is_null() ? 0 : n.Mark().line + 1; }

[[noreturn]] void fail(const std::string& file, int line, const std::string& key, const std::string& what) {
  throw CampaignError(fmt::format("{}:{}: {}: {}", file, line > 0 ? std::to_string(line) : "?", key, what));
}

double number(const std::string& file, const YAML::Node& n, const std::string& key) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) fail(file, lineOf(n), key, fmt::format("'{}' is not a finite number", n.Scalar()));
    return v;
  } catch (const YAML::Exception&) {
    fail(file, lineOf(n), key, fmt::format("'{}' is not a number", n.IsScalar() ? n.Scalar() : std::string("(not a scalar)")));
  }
}

// "a.b[2]" -> ("a.b", 2).
void splitKey(const std::string& file, int line, const std::string& key, std::string& path, std::optional<int>& index) {
  path = key;
  index.reset();
  const std::size_t open = key.find('[');
  if (open == std::string::npos) return;
  if (key.back() != ']' || open == 0) fail(file, line, key, "write a vector component as key[i]");
  const std::string digits = key.substr(open + 1, key.size() - open - 2);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
    fail(file, line, key, fmt::format("'{}' is not a component index", digits));
  path = key.substr(0, open);
  index = std::stoi(digits);
}

// The node at a dotted path of a scenario (null node when some part is missing).
YAML::Node at(YAML::Node root, const std::string& path, std::string& missing) {
  YAML::Node n;
  n.reset(root);
  std::stringstream parts(path);
  std::string part, walked;
  while (std::getline(parts, part, '.')) {
    walked += (walked.empty() ? "" : ".") + part;
    if (!n.IsMap() || !n[part]) {
      missing = walked;
      return YAML::Node(YAML::NodeType::Undefined);
    }
    n.reset(n[part]);  // rebind (operator= would overwrite the node's content in the tree)
  }
  return n;
}

Dispersion readDispersion(const std::string& file, const std::string& key, const YAML::Node& spec) {
  Dispersion d;
  d.key = key;
  d.line = lineOf(spec);
  splitKey(file, d.line, key, d.path, d.index);
  if (!spec.IsMap() || spec.size() != 1)
    fail(file, d.line, key, "give one of {uniform: [lo, hi]}, {normal: {mean, sd[, min, max]}}, {values: [...]}");
  const std::string kind = spec.begin()->first.as<std::string>();
  const YAML::Node v = spec.begin()->second;
  if (kind == "uniform") {
    d.kind = Dispersion::Kind::kUniform;
    if (!v.IsSequence() || v.size() != 2) fail(file, lineOf(v), key + ".uniform", "give [lo, hi]");
    d.a = number(file, v[0], key + ".uniform[0]");
    d.b = number(file, v[1], key + ".uniform[1]");
    if (!(d.a <= d.b)) fail(file, lineOf(v), key + ".uniform", fmt::format("lo {} > hi {}", d.a, d.b));
  } else if (kind == "normal") {
    d.kind = Dispersion::Kind::kNormal;
    if (!v.IsMap()) fail(file, lineOf(v), key + ".normal", "give {mean: M, sd: S[, min: A, max: B]}");
    for (const auto& kv : v) {
      const std::string k = kv.first.as<std::string>();
      if (k != "mean" && k != "sd" && k != "min" && k != "max")
        fail(file, lineOf(kv.first), key + ".normal." + k, "unknown (mean, sd, min, max)");
    }
    if (!v["mean"] || !v["sd"]) fail(file, lineOf(v), key + ".normal", "give mean and sd");
    d.a = number(file, v["mean"], key + ".normal.mean");
    d.b = number(file, v["sd"], key + ".normal.sd");
    if (d.b < 0) fail(file, lineOf(v["sd"]), key + ".normal.sd", fmt::format("{} < 0", d.b));
    if (v["min"]) d.min = number(file, v["min"], key + ".normal.min");
    if (v["max"]) d.max = number(file, v["max"], key + ".normal.max");
    if (d.min && d.max && *d.min > *d.max) fail(file, lineOf(v), key + ".normal", fmt::format("min {} > max {}", *d.min, *d.max));
  } else if (kind == "values") {
    d.kind = Dispersion::Kind::kValues;
    if (!v.IsSequence() || v.size() == 0) fail(file, lineOf(v), key + ".values", "give a non-empty list");
    for (const auto& x : v) {
      if (!x.IsScalar()) fail(file, lineOf(x), key + ".values", "each value is a scalar");
      d.values.push_back(x.Scalar());
    }
  } else {
    fail(file, d.line, key, fmt::format("unknown dispersion '{}' (uniform, normal, values)", kind));
  }
  return d;
}

// The keys of grapple's mission summary (the launcher's and grapple-analyze mission's).
std::set<std::string> summaryKeys(const scenario::Scenario& sc) {
  nlohmann::ordered_json j;
  mission::addMeasuredKeys(mission::Observations{}, sc, j);
  std::set<std::string> keys = {"outcome", "sim_time_s", "steps", "wall_time_s"};
  for (auto it = j.begin(); it != j.end(); ++it) keys.insert(it.key());
  return keys;
}

Bound readBound(const std::string& file, const std::string& key, const YAML::Node& spec,
                const std::set<std::string>& known) {
  Bound b;
  b.key = key;
  b.line = lineOf(spec);
  if (!known.count(key)) {
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    fail(file, b.line, "pass." + key, "not a summary key (" + list + ")");
  }
  if (key == "outcome") {
    if (spec.IsScalar()) b.outcomes.push_back(spec.Scalar());
    else if (spec.IsSequence())
      for (const auto& x : spec) b.outcomes.push_back(x.as<std::string>());
    else fail(file, b.line, "pass.outcome", "give an outcome or a list of them");
    for (const std::string& o : b.outcomes)
      if (o != "STABILIZED" && o != "CAPTURED" && o != "ABORTED" && o != "SAFE" && o != "TIMEOUT")
        fail(file, b.line, "pass.outcome", fmt::format("'{}' is not an outcome (STABILIZED, CAPTURED, ABORTED, SAFE, TIMEOUT)", o));
    return b;
  }
  if (!spec.IsMap()) fail(file, b.line, "pass." + key, "give {max: X} and/or {min: X}");
  for (const auto& kv : spec) {
    const std::string k = kv.first.as<std::string>();
    if (k == "max") b.max = number(file, kv.second, "pass." + key + ".max");
    else if (k == "min") b.min = number(file, kv.second, "pass." + key + ".min");
    else fail(file, lineOf(kv.first), "pass." + key + "." + k, "unknown (min, max)");
  }
  if (!b.min && !b.max) fail(file, b.line, "pass." + key, "give max and/or min");
  return b;
}

// SplitMix64: the run's stream of 64-bit numbers from (seed, run, key index) alone.
struct Stream {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

}  // namespace

Campaign loadCampaign(const std::string& path) {
  Campaign c;
  c.file = path;
  {
    std::ifstream in(path);
    if (!in) throw CampaignError(fmt::format("{}: cannot read the campaign file", path));
    std::stringstream ss;
    ss << in.rdbuf();
    c.text = ss.str();
  }
  YAML::Node root;
  try {
    root = YAML::Load(c.text);
  } catch (const YAML::Exception& e) {
    throw CampaignError(fmt::format("{}:{}: not YAML: {}", path, e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) fail(path, lineOf(root), "<root>", "a campaign is a YAML mapping");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k != "name" && k != "scenario" && k != "runs" && k != "seed" && k != "dispersions" && k != "pass")
      fail(path, lineOf(kv.first), k, "unknown key (name, scenario, runs, seed, dispersions, pass)");
  }
  for (const char* k : {"scenario", "runs", "seed"})
    if (!root[k]) fail(path, lineOf(root), k, "missing required key");
  c.name = root["name"] ? root["name"].as<std::string>() : fs::path(path).stem().string();
  if (c.name.empty() || c.name.find_first_of(" */\\?") != std::string::npos)
    fail(path, lineOf(root["name"]), "name", fmt::format("'{}': letters, digits, '-' and '_' only", c.name));
  const fs::path scenario = fs::path(root["scenario"].as<std::string>());
  c.scenario = fs::absolute(scenario.is_absolute() ? scenario : fs::path(path).parent_path() / scenario).lexically_normal().string();
  const double runs = number(path, root["runs"], "runs");
  if (!(runs >= 1 && runs <= 1e7 && runs == std::floor(runs)))
    fail(path, lineOf(root["runs"]), "runs", fmt::format("{} is not a whole number in [1, 1e7]", runs));
  c.runs = static_cast<std::uint64_t>(runs);
  try {
    c.seed = root["seed"].as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    fail(path, lineOf(root["seed"]), "seed", fmt::format("'{}' is not a whole number >= 0", root["seed"].Scalar()));
  }
  scenario::Scenario sc;
  YAML::Node base;
  try {
    sc = scenario::loadScenario(c.scenario);
    std::ifstream in(c.scenario);
    std::stringstream ss;
    ss << in.rdbuf();
    c.scenario_text = ss.str();
    base = YAML::Load(c.scenario_text);
  } catch (const std::exception& e) {
    fail(path, lineOf(root["scenario"]), "scenario", e.what());
  }
  if (root["dispersions"]) {
    if (!root["dispersions"].IsMap()) fail(path, lineOf(root["dispersions"]), "dispersions", "give key: {kind: ...} pairs");
    for (const auto& kv : root["dispersions"]) {
      Dispersion d = readDispersion(path, kv.first.as<std::string>(), kv.second);
      std::string missing;
      const YAML::Node n = at(base, d.path, missing);
      if (!n.IsDefined())
        fail(path, d.line, d.key, fmt::format("the scenario {} has no key '{}'", c.scenario, missing));
      if (d.index && !(n.IsSequence() && static_cast<std::size_t>(*d.index) < n.size()))
        fail(path, d.line, d.key, fmt::format("{} in {} is not a vector with a component {}", d.path, c.scenario, *d.index));
      if (!d.index && !n.IsScalar())
        fail(path, d.line, d.key, fmt::format("{} in {} is not a scalar (disperse a component: {}[i])", d.path, c.scenario, d.path));
      c.dispersions.push_back(std::move(d));
    }
  }
  if (root["pass"]) {
    if (!root["pass"].IsMap()) fail(path, lineOf(root["pass"]), "pass", "give summary key: bound pairs");
    const std::set<std::string> known = summaryKeys(sc);
    for (const auto& kv : root["pass"]) c.bounds.push_back(readBound(path, kv.first.as<std::string>(), kv.second, known));
  }
  return c;
}

std::vector<Value> sampleRun(const Campaign& c, std::uint64_t run) {
  std::vector<Value> out;
  for (std::size_t k = 0; k < c.dispersions.size(); ++k) {
    const Dispersion& d = c.dispersions[k];
    // One stream per (seed, run, key): adding a key leaves the others' values as they were.
    Stream s{c.seed * 0x9e3779b97f4a7c15ULL ^ (run + 1) * 0xc2b2ae3d27d4eb4fULL ^ (k + 1) * 0x165667b19e3779f9ULL};
    s.next();
    Value v;
    v.key = d.key;
    if (d.kind == Dispersion::Kind::kUniform) {
      v.number = d.a + (d.b - d.a) * s.unit();
    } else if (d.kind == Dispersion::Kind::kNormal) {
      const double u1 = 1.0 - s.unit(), u2 = s.unit();  // Box-Muller, u1 in (0, 1]
      double x = d.a + d.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
      if (d.min) x = std::max(x, *d.min);
      if (d.max) x = std::min(x, *d.max);
      v.number = x;
    } else {
      v.text = d.values[static_cast<std::size_t>(s.next() % d.values.size())];
      try {
        std::size_t used = 0;
        const double x = std::stod(v.text, &used);
        if (used == v.text.size()) v.number = x;
      } catch (const std::exception&) {
      }
    }
    if (d.kind != Dispersion::Kind::kValues) v.text = fmt::format("{}", *v.number);
    out.push_back(std::move(v));
  }
  return out;
}

std::string dispersedScenario(const Campaign& c, const std::vector<Value>& values) {
  YAML::Node root = YAML::Load(c.scenario_text);  // the text loadCampaign read (and checked)
  for (std::size_t k = 0; k < values.size(); ++k) {
    const Dispersion& d = c.dispersions[k];
    std::string missing;
    YAML::Node n = at(root, d.path, missing);
    if (!n.IsDefined()) fail(c.file, d.line, d.key, fmt::format("the scenario has no key '{}'", missing));
    if (d.index) n[static_cast<std::size_t>(*d.index)] = values[k].text;
    else n = values[k].text;
  }
  // The URDF relative to the base scenario's folder, wherever the dispersed file goes.
  if (root["robot"] && root["robot"]["urdf"]) {
    const fs::path urdf = root["robot"]["urdf"].as<std::string>();
    if (urdf.is_relative()) root["robot"]["urdf"] = (fs::path(c.scenario).parent_path() / urdf).lexically_normal().string();
  }
  YAML::Emitter e;
  e << root;
  return fmt::format("# dispersed by grapple-campaign from {} ({})\n{}\n", c.scenario, c.file, e.c_str());
}

std::vector<std::string> brokenBounds(const Campaign& c, const nlohmann::json& s) {
  std::vector<std::string> broken;
  for (const Bound& b : c.bounds) {
    if (b.key == "outcome") {
      const std::string o = s.value("outcome", "");
      if (std::find(b.outcomes.begin(), b.outcomes.end(), o) == b.outcomes.end())
        broken.push_back(fmt::format("outcome {}", o.empty() ? "missing" : o));
      continue;
    }
    const nlohmann::json v = s.contains(b.key) ? s[b.key] : nlohmann::json(nullptr);
    std::vector<std::pair<std::string, nlohmann::json>> parts;
    if (v.is_array())
      for (std::size_t i = 0; i < v.size(); ++i) parts.emplace_back(fmt::format("{}[{}]", b.key, i), v[i]);
    else parts.emplace_back(b.key, v);
    for (const auto& [name, x] : parts) {
      if (!x.is_number()) {
        broken.push_back(fmt::format("{} is {}", name, x.dump()));
        continue;
      }
      const double d = x.get<double>();
      if (b.max && d > *b.max) broken.push_back(fmt::format("{} {:.6g} > {:.6g}", name, d, *b.max));
      if (b.min && d < *b.min) broken.push_back(fmt::format("{} {:.6g} < {:.6g}", name, d, *b.min));
    }
  }
  return broken;
}

std::pair<double, double> wilson95(std::uint64_t k, std::uint64_t n) {
  if (n == 0) return {0.0, 1.0};
  const double z = 1.959963984540054, nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  const double centre = (p + z * z / (2 * nn)) / (1 + z * z / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / (1 + z * z / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double r = p / 100.0 * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(r));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (r - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

}  // namespace grapple::campaign
