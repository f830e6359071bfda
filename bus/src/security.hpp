// The DDS Security files of a participant (bus.hpp SecurityOptions), resolved and checked before
// either backend creates anything. Private to bus/.
#pragma once

#include <optional>
#include <string>

#include "grapple/bus/bus.hpp"

namespace grapple::bus::detail {

struct SecurityFiles {
  std::string dir;          // absolute
  std::string identity;     // SecurityOptions::identity, else the participant's name
  std::string ca;           // absolute paths
  std::string governance;
  std::string cert;
  std::string key;
  std::string permissions;
};

// Highest DDS domain id of a secured participant (make-security.sh's governance and permissions).
inline constexpr int kMaxSecureDomain = 230;

// nullopt when options.security.dir is empty. Throws BusError naming the directory (--secure),
// the identity and the first missing or unreadable file, or a bad identity name.
std::optional<SecurityFiles> securityFiles(const ParticipantOptions& options);

// "file:///abs/path": the URI form both vendors' plugins read ("file://" then the path).
std::string fileUri(const std::string& path);

// The three builtin plugins, for messages ("PKI-DH authentication, ...").
inline constexpr const char* kPluginsText =
    "builtin plugins: PKI-DH authentication, Access-Permissions access control, AES-GCM-GMAC cryptography";

}  // namespace grapple::bus::detail
