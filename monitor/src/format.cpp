// Text and JSON for `list` and `info`, from what Participant::discoverTopics returned.
#include <algorithm>
#include <ostream>

#include <fmt/format.h>

#include "grapple/monitor/cli.hpp"

namespace grapple::monitor {
namespace {

std::string qosText(const bus::QosSummary& q) {
  return fmt::format("{}, {}, {}", q.reliable ? "reliable" : "best-effort",
                     q.transient_local ? "transient-local" : "volatile",
                     q.history_depth < 0 ? std::string("keep-all")
                                         : fmt::format("keep-last {}", q.history_depth));
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + (x.empty() ? "\"\"" : x);
  return s;
}

// Vendors of the writers, each once, in first-seen order.
std::vector<std::string> writerVendors(const bus::TopicInfo& t) {
  std::vector<std::string> v;
  for (const bus::EndpointInfo& e : t.endpoints) {
    if (e.is_writer && std::find(v.begin(), v.end(), e.vendor) == v.end()) v.push_back(e.vendor);
  }
  return v;
}

Json endpointJson(const bus::EndpointInfo& e) {
  return {{"kind", e.is_writer ? "writer" : "reader"},
          {"type", e.type_name},
          {"vendor", e.vendor},
          {"participant_guid", e.participant_guid},
          {"participant_name", e.participant_name},
          {"participant_host", e.participant_host},
          {"reliable", e.qos.reliable},
          {"transient_local", e.qos.transient_local},
          {"history_depth", e.qos.history_depth},
          {"partitions", e.qos.partitions}};
}

}  // namespace

std::vector<bus::TopicInfo> filterByRun(const std::vector<bus::TopicInfo>& topics,
                                        const std::string& run_id) {
  if (run_id.empty()) return topics;
  std::vector<bus::TopicInfo> kept;
  for (const bus::TopicInfo& t : topics) {
    bus::TopicInfo k{t.name, t.type_name, 0, 0, {}};
    for (const bus::EndpointInfo& e : t.endpoints) {
      const auto& p = e.qos.partitions;
      if (std::find(p.begin(), p.end(), run_id) == p.end()) continue;
      k.endpoints.push_back(e);
      ++(e.is_writer ? k.writers : k.readers);
    }
    if (!k.endpoints.empty()) kept.push_back(std::move(k));
  }
  return kept;
}

void printList(const std::vector<bus::TopicInfo>& topics, bool json, std::ostream& out) {
  std::size_t width = 0;
  for (const bus::TopicInfo& t : topics) width = std::max(width, t.name.size());
  for (const bus::TopicInfo& t : topics) {
    const std::vector<std::string> vendors = writerVendors(t);
    if (json) {
      out << Json{{"topic", t.name},     {"type", t.type_name},
                            {"writers", t.writers}, {"readers", t.readers},
                            {"writer_vendors", vendors}}
                 .dump()
          << '\n';
    } else {
      out << fmt::format("{:<{}}  [{}]  writers: {}{}  readers: {}\n", t.name, width, t.type_name,
                         t.writers, vendors.empty() ? "" : " (" + joined(vendors) + ")",
                         t.readers);
    }
  }
  out.flush();
}

void printInfo(const TopicEntry& topic, const bus::TopicInfo* seen, bool json, std::ostream& out) {
  const std::string wire_type = seen ? seen->type_name : "";
  const int writers = seen ? seen->writers : 0;
  const int readers = seen ? seen->readers : 0;
  if (json) {
    Json endpoints = Json::array();
    if (seen) {
      for (const bus::EndpointInfo& e : seen->endpoints) endpoints.push_back(endpointJson(e));
    }
    out << Json{{"topic", topic.name},
                          {"type", wire_type},
                          {"message_type", topic.message_type},
                          {"qos_profile", qosProfileName(topic.qos)},
                          {"qos", qosProfileDescription(topic.qos)},
                          {"writers", writers},
                          {"readers", readers},
                          {"endpoints", endpoints}}
               .dump()
        << '\n';
    out.flush();
    return;
  }
  out << fmt::format("Topic: {}\nType: {} (message {})\nQoS profile: {} ({})\n"
                     "Writer count: {}\nReader count: {}\n",
                     topic.name, wire_type.empty() ? "?" : wire_type, topic.message_type,
                     qosProfileName(topic.qos), qosProfileDescription(topic.qos), writers,
                     readers);
  if (seen) {
    for (const bus::EndpointInfo& e : seen->endpoints) {
      out << fmt::format("\nEndpoint: {}\n  Vendor: {}\n  Participant: {}{}{}\n  Type: {}\n"
                         "  QoS: {}\n  Partitions: {}\n",
                         e.is_writer ? "writer" : "reader", e.vendor,
                         e.participant_name.empty() ? "" : e.participant_name + " ",
                         "(" + e.participant_guid + ")",
                         e.participant_host.empty() ? "" : " on host " + e.participant_host, e.type_name,
                         qosText(e.qos),
                         e.qos.partitions.empty() ? "(default)" : joined(e.qos.partitions));
    }
  }
  out.flush();
}

}  // namespace grapple::monitor
