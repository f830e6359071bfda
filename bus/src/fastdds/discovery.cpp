// Fast DDS discovery: the participant listener's on_*_discovery callbacks.
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <thread>

#include "../backend.hpp"
#include "fastdds.hpp"

namespace grapple::bus::fastdds {
namespace {

using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
using eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

std::string prefixHex(const GUID_t& guid) { return detail::hexBytes(guid.guidPrefix.value, 12); }
std::string guidHex(const GUID_t& guid) {
  return prefixHex(guid) + detail::hexBytes(guid.entityId.value, 4);
}

template <class ProxyQos>
QosSummary summarize(const ProxyQos& q) {
  QosSummary s;
  s.reliable = q.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS;
  s.transient_local = q.m_durability.kind != dds::VOLATILE_DURABILITY_QOS;
  s.history_depth = 0;  // HISTORY is not part of the discovery data Fast DDS receives
  for (const std::string& name : q.m_partition.names()) s.partitions.push_back(name);
  return s;
}

template <class Proxy>
EndpointInfo endpointInfo(const Proxy& data, bool is_writer) {
  EndpointInfo e;
  e.topic = data.topicName().to_string();
  e.type_name = data.typeName().to_string();
  e.is_writer = is_writer;
  const auto& prefix = data.guid().guidPrefix.value;
  e.vendor = detail::vendorFromGuidPrefix(prefix[0], prefix[1]);
  e.participant_guid = prefixHex(data.guid());
  e.qos = summarize(data.m_qos);
  return e;
}

}  // namespace

void DiscoveryListener::on_participant_discovery(dds::DomainParticipant*,
                                                 ParticipantDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string prefix = prefixHex(info.info.m_guid);
  if (info.status == ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
      info.status == ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT) {
    ParticipantInfo& p = participants_[prefix];
    p.guid = prefix;
    p.vendor = detail::vendorFromGuidPrefix(info.info.m_guid.guidPrefix.value[0], info.info.m_guid.guidPrefix.value[1]);
    p.name = info.info.m_participantName.to_string();
    const auto& data = info.info.m_userData.data_vec();
    p.announcement = decodeAnnouncement(std::string_view(reinterpret_cast<const char*>(data.data()), data.size()));
  } else {
    participants_.erase(prefix);
    // A participant gone takes its endpoints with it, whether or not they were announced.
    for (auto it = endpoints_.begin(); it != endpoints_.end();) {
      it = it->second.participant_guid == prefix ? endpoints_.erase(it) : std::next(it);
    }
  }
}

void DiscoveryListener::on_publisher_discovery(dds::DomainParticipant*, WriterDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string key = guidHex(info.info.guid());
  if (info.status == WriterDiscoveryInfo::DISCOVERED_WRITER ||
      info.status == WriterDiscoveryInfo::CHANGED_QOS_WRITER) {
    endpoints_[key] = endpointInfo(info.info, true);
  } else {
    endpoints_.erase(key);
  }
}

void DiscoveryListener::on_subscriber_discovery(dds::DomainParticipant*, ReaderDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string key = guidHex(info.info.guid());
  if (info.status == ReaderDiscoveryInfo::DISCOVERED_READER ||
      info.status == ReaderDiscoveryInfo::CHANGED_QOS_READER) {
    endpoints_[key] = endpointInfo(info.info, false);
  } else {
    endpoints_.erase(key);
  }
}

std::vector<EndpointInfo> DiscoveryListener::endpoints(const std::string& self) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<EndpointInfo> out;
  for (const auto& [key, e] : endpoints_) {
    if (e.participant_guid == self) continue;
    out.push_back(e);
    const auto it = participants_.find(e.participant_guid);
    if (it != participants_.end()) {
      out.back().participant_name = it->second.name;
      if (it->second.announcement) out.back().participant_host = it->second.announcement->host;
    }
  }
  return out;
}

std::vector<ParticipantInfo> DiscoveryListener::participants(const std::string& self) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<ParticipantInfo> out;
  for (const auto& [prefix, p] : participants_)
    if (prefix != self) out.push_back(p);
  return out;
}

std::vector<ParticipantInfo> FastDdsParticipant::discoverParticipants(std::chrono::milliseconds settle) {
  std::this_thread::sleep_for(settle);
  return listener_.participants(prefix_);
}

std::vector<TopicInfo> FastDdsParticipant::discoverTopics(std::chrono::milliseconds settle) {
  std::this_thread::sleep_for(settle);
  return detail::groupByTopic(listener_.endpoints(prefix_));
}

}  // namespace grapple::bus::fastdds
