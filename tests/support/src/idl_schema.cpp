#include "grapple/test_support/idl_schema.hpp"

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace grapple::test_support {

std::map<std::string, IdlStruct> readIdl(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = std::regex_replace(ss.str(), std::regex("//[^\n]*"), "");
  std::map<std::string, IdlStruct> out;
  const std::regex st(R"(struct\s+(\w+)\s*\{([^}]*)\})");
  const std::regex member(R"(([\w<>: ]+?)\s+(\w+)\s*(\[\d+\])?\s*;)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), st); it != std::sregex_iterator(); ++it) {
    IdlStruct s;
    const std::string body = (*it)[2].str();
    for (auto m = std::sregex_iterator(body.begin(), body.end(), member); m != std::sregex_iterator(); ++m) {
      const std::string type = std::regex_replace((*m)[1].str(), std::regex(R"(^\s+|\s+$)"), "");
      s.fields.push_back((*m)[2].str());
      s.type_of[(*m)[2].str()] = type;
    }
    out[(*it)[1].str()] = s;
  }
  return out;
}

std::string msgStructName(const std::string& idl_struct) { return idl_struct == "SampleHeader" ? "Header" : idl_struct; }

}  // namespace grapple::test_support
