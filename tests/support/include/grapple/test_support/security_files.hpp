// The files of scripts/make-security.sh (a CA, an identity per participant, governance and
// permissions) in a fresh temporary folder, removed with the object: what every secured test
// starts from.
#pragma once

#include <string>

namespace grapple::test_support {

struct SecurityFiles {
  // Makes /tmp/<prefix>XXXXXX and runs the script into its "sec" folder; `error` says why not.
  explicit SecurityFiles(const std::string& prefix);
  ~SecurityFiles();
  SecurityFiles(const SecurityFiles&) = delete;
  SecurityFiles& operator=(const SecurityFiles&) = delete;

  std::string root;    // the temporary folder (room for broken copies beside dir)
  std::string dir;     // root + "/sec": what --secure takes
  std::string out;     // the script's stdout
  std::string error;   // "" when dir holds the files
  static std::string script();  // scripts/make-security.sh of this source tree
};

}  // namespace grapple::test_support
