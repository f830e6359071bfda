#pragma once
// A copy of a scenario YAML with one key added to one of its top-level sections, written to
// another folder: paths inside a scenario are relative to its file, so the copy's robot.urdf is
// made absolute (the source's). For tests that fly a variant of a shipped scenario.
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

namespace grapple::test_support {

// The scenario text with its robot.urdf made absolute (paths inside a scenario are relative to
// its file, `base` its folder), so the text works from another folder.
inline std::string withAbsoluteUrdf(std::string text, const std::filesystem::path& base) {
  std::smatch m;
  const std::regex urdf(R"((\n  urdf:[ \t]*)([^ \t\n#]+))");
  if (std::regex_search(text, m, urdf) && !std::filesystem::path(m[2].str()).is_absolute())
    text.replace(static_cast<std::size_t>(m.position(2)), static_cast<std::size_t>(m.length(2)),
                 (base / m[2].str()).lexically_normal().string());
  return text;
}

// source: the scenario file; dir: where the copy goes (created); section: "capture", ...;
// line: "key: value" (indented by two spaces in the copy). Returns the copy's path.
inline std::string writeScenarioWithKey(const std::string& source, const std::string& dir, const std::string& section,
                                        const std::string& line, const std::string& name = "scenario.yaml") {
  namespace fs = std::filesystem;
  std::ifstream in(source);
  if (!in) throw std::runtime_error("cannot read " + source);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = withAbsoluteUrdf(ss.str(), fs::absolute(fs::path(source)).parent_path());
  const std::string head = "\n" + section + ":\n";
  const std::size_t at = text.find(head);
  if (at == std::string::npos) throw std::runtime_error(source + ": no section " + section);
  text.insert(at + head.size(), "  " + line + "\n");
  fs::create_directories(dir);
  const std::string out = (fs::path(dir) / name).string();
  std::ofstream(out) << text;
  return out;
}

}  // namespace grapple::test_support
