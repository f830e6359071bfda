#pragma once
// A Monte Carlo campaign (issue 17, docs/campaigns.md): a base scenario, a number of runs, a
// seed, dispersions on scenario keys and pass bounds on summary keys, read from a YAML file
// whose every error names the file, line and key as the scenario loader's do. Run i's values
// come from (seed, i) alone (SplitMix64 and our own uniform / normal draws, so no standard
// library's distribution decides them), and its dispersed scenario is the base scenario's YAML
// with those keys replaced.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace grapple::campaign {

class CampaignError : public std::runtime_error {
 public:
  explicit CampaignError(const std::string& what) : std::runtime_error(what) {}
};

// One dispersed scenario key: a scalar ("contact.restitution") or one component of a vector
// ("target.euler_rates_rad_s[0]").
struct Dispersion {
  std::string key;            // as written, with the [i]
  std::string path;           // without the index: "target.euler_rates_rad_s"
  std::optional<int> index;   // the component, for a vector
  enum class Kind : std::uint8_t { kUniform, kNormal, kValues } kind = Kind::kUniform;
  double a = 0.0, b = 0.0;    // uniform: [a, b]; normal: mean a, standard deviation b
  std::optional<double> min, max;  // normal: clipped to these
  std::vector<std::string> values;  // values: one of these (YAML scalars, as written)
  int line = 0;               // in the campaign file
};

// A pass bound on the summary: `outcome` one of a list, or a numeric key (every component of a
// vector key) within [min, max].
struct Bound {
  std::string key;
  std::vector<std::string> outcomes;  // key "outcome"
  std::optional<double> min, max;
  int line = 0;
};

struct Campaign {
  std::string file;           // the campaign YAML, as given
  std::string text;           // its contents (the store keeps them: --resume checks them)
  std::string name;
  std::string scenario;       // the base scenario, absolute
  std::string scenario_text;  // its contents when loaded (the store keeps them: --resume checks them)
  std::uint64_t runs = 0;
  std::uint64_t seed = 0;
  std::vector<Dispersion> dispersions;
  std::vector<Bound> bounds;
};

// Reads and checks a campaign file: every dispersed key must exist in the base scenario as a
// scalar (or a vector long enough for its index), every bound must name a summary key grapple
// prints. Throws CampaignError "FILE:LINE: KEY: what".
Campaign loadCampaign(const std::string& path);

// The value of one dispersed key in run i: a number, or for kValues the chosen YAML scalar.
struct Value {
  std::string key;
  std::optional<double> number;
  std::string text;  // kValues (and the number's text for the others)
};
std::vector<Value> sampleRun(const Campaign& c, std::uint64_t run);

// The base scenario's YAML (as loadCampaign read it) with run i's values in place and the
// robot's URDF made absolute (the dispersed file lives elsewhere). Throws CampaignError.
std::string dispersedScenario(const Campaign& c, const std::vector<Value>& values);

// The bounds a summary breaks ("" each when it holds them all): "measured_fmax_n 812.3 > 800".
std::vector<std::string> brokenBounds(const Campaign& c, const nlohmann::json& summary);

// Wilson score interval for k successes in n at 95 %: [lo, hi].
std::pair<double, double> wilson95(std::uint64_t k, std::uint64_t n);
// The p-th percentile (0..100) of values by linear interpolation between order statistics.
double percentile(std::vector<double> values, double p);

}  // namespace grapple::campaign
