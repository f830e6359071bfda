// What the vendor-neutral front (participant.cpp) needs from each backend. Private to bus/.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "grapple/bus/bus.hpp"

namespace grapple::bus::detail {

std::unique_ptr<Participant> openCyclone(const ParticipantOptions& options);
std::unique_ptr<Participant> openFastDds(const ParticipantOptions& options);
// The SPDP unicast port of participant index i on `domain` (RTPS 9.6.1.1: PB + DG*domain + d1 +
// PG*i), where both backends' generated configurations send discovery to each peer host.
inline int spdpUnicastPort(int domain, int index) { return 7400 + 250 * domain + 10 + 2 * index; }
// Each backend's generated configuration text (bus.hpp ddsConfig).
std::string cycloneConfig(const ParticipantOptions& options);
std::string fastddsConfig(const ParticipantOptions& options);
// The message of a writer/reader that DDS Security access control refused: the endpoint (as
// describeEndpoint), the identity and its permissions file (security.cpp).
std::string refusedBySecurity(const ParticipantOptions& options, const std::string& endpoint, bool is_writer);
// Throws BusError naming a Cyclone DDS Security plugin library that is not installed.
void checkCycloneSecurityPlugins();

// Explicitly instantiated for every message type in cyclone/writer_reader.cpp and
// fastdds/writer_reader.cpp. `p` must be that backend's participant.
template <class T>
std::unique_ptr<Writer<T>> cycloneWriter(Participant& p, const Topic<T>& topic);
template <class T>
std::unique_ptr<Reader<T>> cycloneReader(Participant& p, const Topic<T>& topic);
template <class T>
std::unique_ptr<Writer<T>> fastddsWriter(Participant& p, const Topic<T>& topic);
template <class T>
std::unique_ptr<Reader<T>> fastddsReader(Participant& p, const Topic<T>& topic);

// "cyclonedds" / "fastdds" / "unknown (0xVVVV)" from the first two GUID-prefix bytes (the
// RTPS vendor id: 0x0110 Eclipse Cyclone DDS, 0x010f eProsima Fast DDS).
std::string vendorFromGuidPrefix(std::uint8_t b0, std::uint8_t b1);
// Lower-case hex of `n` bytes.
std::string hexBytes(const std::uint8_t* bytes, int n);
// "writer grapple/clock (fastdds, domain 3, partition 'run-7')"
std::string describeEndpoint(bool is_writer, std::string_view topic, const ParticipantOptions& o);
// Groups endpoints by topic name, counting writers and readers, sorted by name.
std::vector<TopicInfo> groupByTopic(std::vector<EndpointInfo> endpoints);
// The rules of WaitSet::attach that every backend keeps, with one message each: the reader is
// of this wait-set's vendor (own_vendor), not attached yet, and there is room. Throws BusError.
void checkAttach(std::string_view vendor, const ReaderBase& reader, bool own_vendor, bool attached, int size);

}  // namespace grapple::bus::detail
