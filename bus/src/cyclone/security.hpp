// Cyclone DDS Security (security.cpp): the builtin plugins that Debian ships beside libddsc,
// configured per participant through its QoS properties. Private to the Cyclone backend.
#pragma once

#include <dds/dds.h>

#include <string>

#include "../security.hpp"

namespace grapple::bus::cyclone {

// Sets the dds.sec.* properties Cyclone 0.10 requires (the three plugin libraries by full path,
// their init/finalize functions, the CA, certificate, key, governance and permissions) on a
// participant QoS. Throws BusError naming a plugin library that is not installed.
void setSecurityQos(dds_qos_t* qos, const detail::SecurityFiles& files);
// The same as a <Security> element of the domain XML (for ddsConfig: a user's CYCLONEDDS_URI
// file with it secures every participant that has no dds.sec.* properties of its own).
std::string securityXml(const detail::SecurityFiles& files);

}  // namespace grapple::bus::cyclone
