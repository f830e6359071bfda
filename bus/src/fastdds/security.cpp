// Fast DDS Security: the property names of Fast DDS 2.9's builtin plugins (PKIDH.cpp,
// Permissions.cpp: "dds.sec.auth.builtin.PKI-DH." and "dds.sec.access.builtin.Access-Permissions."
// prefixes; file URIs "file://" + path).
#include "security.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace grapple::bus::fastdds {

std::vector<std::pair<std::string, std::string>> securityProperties(const detail::SecurityFiles& f) {
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.", access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", detail::fileUri(f.ca)},
      {auth + "identity_certificate", detail::fileUri(f.cert)},
      {auth + "private_key", detail::fileUri(f.key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", detail::fileUri(f.ca)},
      {access + "governance", detail::fileUri(f.governance)},
      {access + "permissions", detail::fileUri(f.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

void setSecurityProperties(eprosima::fastdds::dds::DomainParticipantQos& qos, const detail::SecurityFiles& f) {
  auto& props = qos.properties().properties();
  for (const auto& [name, value] : securityProperties(f)) {
    const auto same = [&n = name](const eprosima::fastrtps::rtps::Property& p) { return p.name() == n; };
    props.erase(std::remove_if(props.begin(), props.end(), same), props.end());
    props.emplace_back(name, value);
  }
}

std::string securityPropertiesXml(const detail::SecurityFiles& f) {
  std::string out = "      <propertiesPolicy>\n        <properties>\n";
  for (const auto& [name, value] : securityProperties(f))
    out += fmt::format("          <property><name>{}</name><value>{}</value></property>\n", name, value);
  return out + "        </properties>\n      </propertiesPolicy>\n";
}

}  // namespace grapple::bus::fastdds
