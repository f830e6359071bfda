#include "faults.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "launch.hpp"

namespace grapple::launch {
namespace {

std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// A number of seconds: finite, at least `min` (strictly above it when `strict`).
double seconds(const std::string& fault, const std::string& word, const char* what, double min, bool strict) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(word, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != word.size() || !std::isfinite(v) || v < min || (strict && v == min))
    throw std::invalid_argument(fmt::format("--inject '{}': {} '{}' is not a number of seconds {} {}", fault, what,
                                            word, strict ? ">" : ">=", min));
  return v;
}

Fault parseOne(const std::string& fault) {
  std::istringstream in(fault);
  std::vector<std::string> w;
  for (std::string word; in >> word;) w.push_back(word);
  const auto expect = [&](std::size_t i, const char* word) {
    if (i >= w.size() || w[i] != word)
      throw std::invalid_argument(fmt::format("--inject '{}': expected '{}' {}", fault, word,
                                              i < w.size() ? fmt::format("where it says '{}'", w[i]) : "at the end"));
  };
  Fault f;
  if (w.empty() || (w[0] != "kill" && w[0] != "stop"))
    throw std::invalid_argument(fmt::format(
        "--inject '{}': a fault is 'kill NAME at T [restart after D]' or 'stop NAME at T [for D]'", fault));
  f.kind = w[0] == "kill" ? Fault::Kind::kKill : Fault::Kind::kStop;
  if (w.size() < 2 || std::find(kParticipants.begin(), kParticipants.end(), w[1]) == kParticipants.end())
    throw std::invalid_argument(fmt::format("--inject '{}': unknown participant '{}' (plant, controller, "
                                            "capture-planner, detumbler, logger)",
                                            fault, w.size() < 2 ? "" : w[1]));
  f.participant = w[1];
  expect(2, "at");
  if (w.size() < 4) throw std::invalid_argument(fmt::format("--inject '{}': no sim time after 'at'", fault));
  f.at_s = seconds(fault, w[3], "sim time", 0.0, false);
  std::size_t i = 4;
  if (f.kind == Fault::Kind::kKill && i < w.size()) {
    expect(i, "restart");
    expect(i + 1, "after");
    if (i + 2 >= w.size()) throw std::invalid_argument(fmt::format("--inject '{}': no delay after 'restart after'", fault));
    f.then_s = seconds(fault, w[i + 2], "restart delay", 0.0, true);
    i += 3;
  } else if (f.kind == Fault::Kind::kStop && i < w.size()) {
    expect(i, "for");
    if (i + 1 >= w.size()) throw std::invalid_argument(fmt::format("--inject '{}': no duration after 'for'", fault));
    f.then_s = seconds(fault, w[i + 1], "stop duration", 0.0, true);
    i += 2;
  }
  if (i < w.size()) throw std::invalid_argument(fmt::format("--inject '{}': unexpected '{}' at the end", fault, w[i]));
  f.text = fmt::format("{} {} at {}", w[0], f.participant, f.at_s);
  if (f.then_s >= 0)
    f.text += f.kind == Fault::Kind::kKill ? fmt::format(" restart after {}", f.then_s) : fmt::format(" for {}", f.then_s);
  return f;
}

}  // namespace

std::vector<Fault> parseFaults(const std::vector<std::string>& specs) {
  std::vector<Fault> out;
  for (const std::string& spec : specs) {
    std::size_t pos = 0;
    while (pos <= spec.size()) {
      const std::size_t semi = spec.find(';', pos);
      const std::string one = trim(spec.substr(pos, semi == std::string::npos ? std::string::npos : semi - pos));
      if (one.empty()) throw std::invalid_argument(fmt::format("--inject '{}': an empty fault", spec));
      out.push_back(parseOne(one));
      if (semi == std::string::npos) break;
      pos = semi + 1;
    }
  }
  return out;
}

}  // namespace grapple::launch
