// Cyclone DDS Security: participant QoS properties (DDS Security 1.1 7.2.4.1 names; Cyclone 0.10
// takes them over its domain configuration's <Security>, ddsi_participant.c
// check_and_load_security_config) pointing at the builtin plugins and the identity's files.
#include "security.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include <array>

#include "../backend.hpp"

namespace grapple::bus::cyclone {
namespace {

// Debian's libddsc0debian installs the plugins outside the default library path (CMake finds
// the folder: GRAPPLE_CYCLONE_SECURITY_DIR); Cyclone dlopens a name with '/' as it is.
#ifndef GRAPPLE_CYCLONE_SECURITY_DIR
#define GRAPPLE_CYCLONE_SECURITY_DIR "/usr/lib/x86_64-linux-gnu/libddsc0debian"
#endif

struct Plugin {
  const char* kind;  // the property infix: auth, access, crypto
  const char* file;
  const char* init;
  const char* finalize;
  const char* element;  // the <Security> child
};
constexpr std::array<Plugin, 3> kPlugins{{
    {"auth", "libdds_security_auth.so", "init_authentication", "finalize_authentication", "Authentication"},
    {"access", "libdds_security_ac.so", "init_access_control", "finalize_access_control", "AccessControl"},
    {"crypto", "libdds_security_crypto.so", "init_crypto", "finalize_crypto", "Cryptographic"},
}};

std::string pluginPath(const Plugin& p) {
  std::string path = fmt::format("{}/{}", GRAPPLE_CYCLONE_SECURITY_DIR, p.file);
  if (::access(path.c_str(), R_OK) != 0)
    throw BusError(fmt::format("cyclonedds: DDS Security plugin {} is not installed (Debian: package "
                               "libddsc0debian; {})",
                               path, detail::kPluginsText));
  return path;
}

}  // namespace

void setSecurityQos(dds_qos_t* qos, const detail::SecurityFiles& f) {
  for (const Plugin& p : kPlugins) {
    const std::string prefix = fmt::format("dds.sec.{}.library.", p.kind);
    dds_qset_prop(qos, (prefix + "path").c_str(), pluginPath(p).c_str());
    dds_qset_prop(qos, (prefix + "init").c_str(), p.init);
    dds_qset_prop(qos, (prefix + "finalize").c_str(), p.finalize);
  }
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", detail::fileUri(f.ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", detail::fileUri(f.cert).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", detail::fileUri(f.key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", detail::fileUri(f.ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", detail::fileUri(f.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", detail::fileUri(f.permissions).c_str());
}

std::string securityXml(const detail::SecurityFiles& f) {
  std::array<std::string, 3> lib;
  for (std::size_t i = 0; i < kPlugins.size(); ++i)
    lib[i] = fmt::format("<Library path=\"{}\" initFunction=\"{}\" finalizeFunction=\"{}\"/>", pluginPath(kPlugins[i]),
                         kPlugins[i].init, kPlugins[i].finalize);
  return fmt::format(
      "<Security>"
      "<Authentication>{}<IdentityCA>{}</IdentityCA><IdentityCertificate>{}</IdentityCertificate>"
      "<PrivateKey>{}</PrivateKey></Authentication>"
      "<AccessControl>{}<PermissionsCA>{}</PermissionsCA><Governance>{}</Governance>"
      "<Permissions>{}</Permissions></AccessControl>"
      "<Cryptographic>{}</Cryptographic>"
      "</Security>",
      lib[0], detail::fileUri(f.ca), detail::fileUri(f.cert), detail::fileUri(f.key), lib[1], detail::fileUri(f.ca),
      detail::fileUri(f.governance), detail::fileUri(f.permissions), lib[2]);
}

}  // namespace grapple::bus::cyclone

namespace grapple::bus::detail {
void checkCycloneSecurityPlugins() {
  for (const cyclone::Plugin& p : cyclone::kPlugins) cyclone::pluginPath(p);
}
}  // namespace grapple::bus::detail
