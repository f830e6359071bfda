// Fast DDS Security (security.cpp): the builtin plugins compiled into Debian's libfastrtps 2.9
// (HAVE_SECURITY), configured by participant properties. Private to the Fast DDS backend.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <string>
#include <utility>
#include <vector>

#include "../security.hpp"

namespace grapple::bus::fastdds {

// The dds.sec.* properties of the builtin plugins (name, value), in the order set.
std::vector<std::pair<std::string, std::string>> securityProperties(const detail::SecurityFiles& files);
// Sets them on `qos`, replacing properties of the same name (a user's profile's own).
void setSecurityProperties(eprosima::fastdds::dds::DomainParticipantQos& qos, const detail::SecurityFiles& files);
// The same as the <propertiesPolicy> of an XML participant profile's <rtps>, indented for it.
std::string securityPropertiesXml(const detail::SecurityFiles& files);

}  // namespace grapple::bus::fastdds
