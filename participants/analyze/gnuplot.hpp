#pragma once
// Figures drawn by gnuplot (SVG and PNG) from data files written beside them: what
// grapple-analyze report and grapple-campaign report share. No plotting by hand: each figure is
// a data file and a gnuplot script kept in the output folder, so a reader can re-draw or adapt
// it (`gnuplot NAME.gp`). Needs Debian's gnuplot-nox (scripts/setup.sh installs it).
#include <filesystem>
#include <string>
#include <vector>

namespace grapple::plot {

using Rows = std::vector<std::vector<double>>;

// Tab-separated rows under a "# header" line. Throws std::runtime_error when it cannot write.
void writeRows(const std::filesystem::path& p, const std::string& header, const Rows& rows);
// A gnuplot string literal.
std::string gpQuote(const std::string& s);

class Figures {
 public:
  // Figures in `dir` (data files in dir/data), drawn by `tool` (named in each script).
  Figures(const std::filesystem::path& dir, std::string tool);
  // Writes NAME.gp and runs gnuplot for NAME.svg and NAME.png (960 x 440). self_contained: the
  // body sets its own terminals and outputs (a multiplot cannot replot). Throws
  // std::runtime_error naming gnuplot's last line when it fails, or how to install it.
  void draw(const std::string& name, const std::string& body, bool self_contained = false);
  // Writes data/FILE; returns its name quoted for a plot command.
  std::string data(const std::string& file, const std::string& header, const Rows& rows);
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::filesystem::path dir_;
  std::string tool_;
  std::vector<std::string> names_;
};

}  // namespace grapple::plot
