// Figures by gnuplot: gnuplot.hpp.
#include "gnuplot.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace grapple::plot {

namespace fs = std::filesystem;

void writeRows(const fs::path& p, const std::string& header, const Rows& rows) {
  std::ofstream out(p);
  out << "# " << header << "\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) out << (i ? "\t" : "") << fmt::format("{:.10g}", r[i]);
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

std::string gpQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}

Figures::Figures(const fs::path& dir, std::string tool) : dir_(dir), tool_(std::move(tool)) {
  fs::create_directories(dir_ / "data");
}

void Figures::draw(const std::string& name, const std::string& body, bool self_contained) {
  const std::string script = self_contained ? fmt::format(
      "# {0}: drawn by {2} from data/*.tsv (re-draw: gnuplot {0}.gp)\n{1}", name, body, tool_) : fmt::format(
      "# {0}: drawn by {2} from data/*.tsv (re-draw: gnuplot {0}.gp)\n"
      "set terminal svg size 960,440 dynamic enhanced font 'Helvetica,13' background rgb 'white'\n"
      "set output '{0}.svg'\n"
      "set grid lc rgb '#dddddd'\nset key top right box opaque\nset border lw 1\nset autoscale xfix\n"
      "{1}"
      "set terminal pngcairo size 960,440 enhanced font 'Helvetica,11' background rgb 'white'\n"
      "set output '{0}.png'\nreplot\nunset output\n",
      name, body, tool_);
  const fs::path gp = dir_ / (name + ".gp");
  {
    std::ofstream out(gp);
    out << script;
    if (!out) throw std::runtime_error("cannot write " + gp.string());
  }
  const std::string cmd =
      fmt::format("cd {} && gnuplot {} > {} 2>&1", gpQuote(dir_.string()), gpQuote(name + ".gp"), gpQuote(name + ".log"));
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::ifstream in(dir_ / (name + ".log"));
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    if (WIFEXITED(rc) && WEXITSTATUS(rc) == 127)
      throw std::runtime_error("gnuplot not found: install Debian's gnuplot-nox (scripts/setup.sh does)");
    throw std::runtime_error(fmt::format("gnuplot failed on {}: {}", gp.string(), last));
  }
  fs::remove(dir_ / (name + ".log"));
  names_.push_back(name);
}

std::string Figures::data(const std::string& file, const std::string& header, const Rows& rows) {
  writeRows(dir_ / "data" / file, header, rows);
  return gpQuote("data/" + file);
}

}  // namespace grapple::plot
