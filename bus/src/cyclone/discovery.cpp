// Cyclone discovery: the DCPSPublication / DCPSSubscription / DCPSParticipant built-in topics.
#include <cstring>
#include <map>
#include <thread>

#include "../backend.hpp"
#include "cyclone.hpp"

namespace grapple::bus::cyclone {
namespace {

constexpr int kMaxBuiltinSamples = 4096;

QosSummary summarize(const dds_qos_t* qos) {
  QosSummary s;
  if (qos == nullptr) return s;
  dds_reliability_kind_t rel;
  dds_duration_t blocking;
  if (dds_qget_reliability(qos, &rel, &blocking)) s.reliable = rel == DDS_RELIABILITY_RELIABLE;
  dds_durability_kind_t dur;
  if (dds_qget_durability(qos, &dur)) s.transient_local = dur != DDS_DURABILITY_VOLATILE;
  dds_history_kind_t hist;
  int32_t depth;
  if (dds_qget_history(qos, &hist, &depth)) s.history_depth = hist == DDS_HISTORY_KEEP_ALL ? -1 : depth;
  uint32_t n = 0;
  char** names = nullptr;
  if (dds_qget_partition(qos, &n, &names)) {
    for (uint32_t i = 0; i < n; ++i) {
      s.partitions.emplace_back(names[i]);
      dds_free(names[i]);
    }
    dds_free(names);
  }
  return s;
}

// Calls f(sample) for every alive sample of a built-in reader, leaving them unread-able again.
template <class Sample, class F>
void readAlive(dds_entity_t reader, F&& f) {
  std::vector<void*> buffers(kMaxBuiltinSamples, nullptr);
  std::vector<dds_sample_info_t> infos(kMaxBuiltinSamples);
  const dds_return_t n = check(
      dds_read_mask(reader, buffers.data(), infos.data(), kMaxBuiltinSamples, kMaxBuiltinSamples,
                    DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE),
      "reading built-in topic");
  for (dds_return_t i = 0; i < n; ++i) {
    if (infos[static_cast<std::size_t>(i)].valid_data) {
      f(*static_cast<const Sample*>(buffers[static_cast<std::size_t>(i)]));
    }
  }
  if (n > 0) dds_return_loan(reader, buffers.data(), n);
}

}  // namespace

std::vector<ParticipantInfo> CycloneParticipant::readParticipants() {
  std::vector<ParticipantInfo> out;
  readAlive<dds_builtintopic_participant_t>(participants_, [&](const dds_builtintopic_participant_t& p) {
    if (std::memcmp(p.key.v, guid_.v, 12) == 0) return;  // ourselves
    ParticipantInfo info;
    info.guid = detail::hexBytes(p.key.v, 12);
    info.vendor = detail::vendorFromGuidPrefix(p.key.v[0], p.key.v[1]);
    char* name = nullptr;
    if (p.qos != nullptr && dds_qget_entity_name(p.qos, &name) && name != nullptr) {
      info.name = name;
      dds_free(name);
    }
    void* data = nullptr;
    size_t size = 0;
    if (p.qos != nullptr && dds_qget_userdata(p.qos, &data, &size) && data != nullptr) {
      info.announcement = decodeAnnouncement(std::string_view(static_cast<const char*>(data), size));
      dds_free(data);
    }
    out.push_back(std::move(info));
  });
  return out;
}

std::vector<ParticipantInfo> CycloneParticipant::discoverParticipants(std::chrono::milliseconds settle) {
  std::this_thread::sleep_for(settle);
  return readParticipants();
}

std::vector<TopicInfo> CycloneParticipant::discoverTopics(std::chrono::milliseconds settle) {
  std::this_thread::sleep_for(settle);
  std::map<std::string, ParticipantInfo> owners;  // participant guid prefix -> what it announced
  for (ParticipantInfo& p : readParticipants()) owners[p.guid] = std::move(p);
  std::vector<EndpointInfo> endpoints;
  const auto collect = [&](bool is_writer) {
    return [&, is_writer](const dds_builtintopic_endpoint_t& e) {
      if (std::memcmp(e.participant_key.v, guid_.v, 12) == 0) return;  // our own
      EndpointInfo info;
      info.topic = e.topic_name != nullptr ? e.topic_name : "";
      info.type_name = e.type_name != nullptr ? e.type_name : "";
      info.is_writer = is_writer;
      info.vendor = detail::vendorFromGuidPrefix(e.participant_key.v[0], e.participant_key.v[1]);
      info.participant_guid = detail::hexBytes(e.participant_key.v, 12);
      const auto it = owners.find(info.participant_guid);
      if (it != owners.end()) {
        info.participant_name = it->second.name;
        if (it->second.announcement) info.participant_host = it->second.announcement->host;
      }
      info.qos = summarize(e.qos);
      // Cyclone fills policies a peer did not send with defaults; only Cyclone sends HISTORY.
      if (info.vendor != "cyclonedds") info.qos.history_depth = 0;
      endpoints.push_back(std::move(info));
    };
  };
  readAlive<dds_builtintopic_endpoint_t>(publications_, collect(true));
  readAlive<dds_builtintopic_endpoint_t>(subscriptions_, collect(false));
  return detail::groupByTopic(std::move(endpoints));
}

}  // namespace grapple::bus::cyclone
