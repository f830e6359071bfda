// DDS Security files (security.hpp): the layout scripts/make-security.sh writes, checked file by
// file so a wrong --secure DIR or identity is one line naming what is missing.
#include "security.hpp"
#include "backend.hpp"

#include <unistd.h>

#include <filesystem>

#include <fmt/format.h>

namespace grapple::bus {
namespace {

namespace fs = std::filesystem;

// "" when `path` is a readable regular file, else why not.
std::string fileProblem(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return "no such file";
  if (!fs::is_regular_file(st)) return "not a regular file";
  if (::access(path.c_str(), R_OK) != 0) return "not readable";
  return "";
}

constexpr const char* kHint = "scripts/make-security.sh DIR writes them";

}  // namespace

std::string securityDirProblem(std::string_view dir_text) {
  const std::string dir(dir_text);
  if (dir.empty()) return "empty directory name";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return fmt::format("{}: no such directory ({})", dir, kHint);
  for (const char* f : {"ca.pem", "governance.p7s"}) {
    const fs::path p = fs::path(dir) / f;
    if (const std::string why = fileProblem(p); !why.empty()) return fmt::format("{}: {} ({})", p.string(), why, kHint);
  }
  return "";
}


namespace detail {

std::string fileUri(const std::string& path) { return "file://" + path; }

std::string refusedBySecurity(const ParticipantOptions& options, const std::string& endpoint, bool is_writer) {
  const std::string identity = options.security.identity.empty() ? options.name : options.security.identity;
  return fmt::format("{}: refused by DDS security: identity '{}' ({}/{}/permissions.p7s) may not {} this topic "
                     "(docs/security.md)",
                     endpoint, identity, options.security.dir, identity, is_writer ? "publish" : "subscribe to");
}

std::optional<SecurityFiles> securityFiles(const ParticipantOptions& options) {
  const SecurityOptions& s = options.security;
  if (s.dir.empty()) {
    if (!s.identity.empty())
      throw BusError(fmt::format("identity '{}' given without --secure DIR", s.identity));
    return std::nullopt;
  }
  if (const std::string why = securityDirProblem(s.dir); !why.empty()) throw BusError("--secure: " + why);
  SecurityFiles f;
  std::error_code ec;
  f.dir = fs::absolute(s.dir, ec).lexically_normal().string();
  if (ec) f.dir = s.dir;
  if (!f.dir.empty() && f.dir.back() == '/' && f.dir.size() > 1) f.dir.pop_back();
  f.identity = s.identity.empty() ? options.name : s.identity;
  if (f.identity.empty())
    throw BusError(fmt::format("--secure {}: the participant has no name, so no identity: give one", s.dir));
  // An identity is a folder of DIR, never a path out of it.
  if (f.identity == "." || f.identity == ".." ||
      f.identity.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") !=
          std::string::npos)
    throw BusError(fmt::format("identity '{}': not a name (use letters, digits, '.', '_' and '-')", f.identity));
  const fs::path dir(f.dir), id = dir / f.identity;
  f.ca = (dir / "ca.pem").string();
  f.governance = (dir / "governance.p7s").string();
  f.cert = (id / "cert.pem").string();
  f.key = (id / "key.pem").string();
  f.permissions = (id / "permissions.p7s").string();
  if (!fs::is_directory(id, ec))
    throw BusError(fmt::format("--secure {}: no identity '{}' (no folder {}; {} per participant)", s.dir, f.identity,
                               id.string(), kHint));
  for (const std::string* p : {&f.cert, &f.key, &f.permissions}) {
    if (const std::string why = fileProblem(*p); !why.empty())
      throw BusError(fmt::format("--secure {}: identity '{}': {}: {} ({})", s.dir, f.identity, *p, why, kHint));
  }
  if (options.domain > kMaxSecureDomain)
    throw BusError(fmt::format("--secure: DDS domain {}: secured participants use domains 0..{} (Cyclone DDS 0.10's "
                               "access control refuses governance and permissions naming a higher id)",
                               options.domain, kMaxSecureDomain));
  return f;
}

}  // namespace detail
}  // namespace grapple::bus
