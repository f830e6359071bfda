// Checks for number flags that say what they want: CLI11's PositiveNumber and NonNegativeNumber
// let "nan" through (a NaN compares false with everything) and print DBL_MAX in full when they
// refuse. Header only (CLI11), for every command line: the participants, the launcher, the
// monitor, grapple-analyze and grapple-campaign.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <exception>
#include <string>

namespace grapple::participant {

// "" when `value` is a whole finite number > 0 (>= 0 with zero_ok), else why not.
inline std::string numberFlagProblem(const std::string& value, bool zero_ok) {
  try {
    std::size_t used = 0;
    const double x = std::stod(value, &used);
    if (used == value.size() && std::isfinite(x) && (x > 0.0 || (zero_ok && x == 0.0))) return "";
  } catch (const std::exception&) {
  }
  return "'" + value + "' is not a finite number " + (zero_ok ? ">= 0" : "> 0");
}

inline const CLI::Validator kPositiveNumber([](std::string& v) { return numberFlagProblem(v, false); }, "> 0");
inline const CLI::Validator kNonNegativeNumber([](std::string& v) { return numberFlagProblem(v, true); }, ">= 0");

}  // namespace grapple::participant
