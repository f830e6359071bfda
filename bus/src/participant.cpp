// Vendor-neutral front: vendor names, Participant::open, and the createWriter/createReader
// templates, dispatched to the backend chosen at run time and instantiated for every topic type.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>

#include <fmt/format.h>

#include "backend.hpp"
#include "security.hpp"

namespace grapple::bus {

Vendor parseVendor(std::string_view name) {
  if (name == "cyclonedds") return Vendor::kCycloneDds;
  if (name == "fastdds") return Vendor::kFastDds;
  throw BusError(fmt::format("unknown DDS vendor '{}' (valid: cyclonedds, fastdds)", name));
}

std::string_view vendorName(Vendor v) {
  return v == Vendor::kFastDds ? "fastdds" : "cyclonedds";
}

Vendor defaultVendor() {
  const char* env = std::getenv("GRAPPLE_DDS");
  if (env == nullptr || *env == '\0') return Vendor::kCycloneDds;
  try {
    return parseVendor(env);
  } catch (const BusError& e) {
    throw BusError(fmt::format("GRAPPLE_DDS: {}", e.what()));
  }
}

void throwNoMatch(const std::string& endpoint, std::string_view peer_kind, int wanted, int matched,
                  std::chrono::milliseconds timeout) {
  throw BusError(fmt::format(
      "{}: timed out after {} ms waiting for {} matching {}(s), {} matched (is the other side "
      "running on the same domain and --run-id, with matching QoS?)",
      endpoint, timeout.count(), wanted, peer_kind, matched));
}

std::string runIdProblem(std::string_view run_id) {
  if (run_id.size() > kMaxRunIdLength) {
    return (fmt::format("run id '{}...' is {} characters long (at most {})", run_id.substr(0, 32),
                               run_id.size(), kMaxRunIdLength));
  }
  for (std::size_t i = 0; i < run_id.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(run_id[i]);
    if (std::isalnum(c) != 0 || c == '.' || c == '_' || c == '-') continue;
    const std::string what = c == '*' || c == '?' || c == '[' || c == ']' || c == '\\'
                                 ? fmt::format("'{}' is a DDS partition wildcard: the run would join other runs",
                                               static_cast<char>(c))
                                 : (std::isprint(c) != 0 ? fmt::format("'{}' is not allowed", static_cast<char>(c))
                                                         : fmt::format("byte 0x{:02x} is not allowed", c));
    return fmt::format("run id '{}': {} (use letters, digits, '.', '_' and '-', at most {} characters)", run_id,
                       what, kMaxRunIdLength);
  }
  return "";
}

void checkRunId(std::string_view run_id) {
  if (std::string why = runIdProblem(run_id); !why.empty()) throw BusError(why);
}

std::unique_ptr<Participant> Participant::open(const ParticipantOptions& options) {
  if (options.domain < 0 || options.domain > 232) {
    throw BusError(fmt::format("DDS domain {} out of range (valid: 0..232)", options.domain));
  }
  checkRunId(options.run_id);
  checkSecurity(options);  // a missing file throws before either backend creates anything
  return options.vendor == Vendor::kFastDds ? detail::openFastDds(options)
                                            : detail::openCyclone(options);
}

void checkSecurity(const ParticipantOptions& options) {
  if (detail::securityFiles(options) && options.vendor == Vendor::kCycloneDds) detail::checkCycloneSecurityPlugins();
}

std::string ddsConfig(const ParticipantOptions& options) {
  return options.vendor == Vendor::kFastDds ? detail::fastddsConfig(options) : detail::cycloneConfig(options);
}

template <class T>
std::unique_ptr<Writer<T>> Participant::createWriter(const Topic<T>& topic) {
  std::unique_ptr<Writer<T>> w = vendor() == Vendor::kFastDds ? detail::fastddsWriter(*this, topic)
                                                              : detail::cycloneWriter(*this, topic);
  w->stamper_.writer_id = options().name;
  return w;
}

template <class T>
std::unique_ptr<Reader<T>> Participant::createReader(const Topic<T>& topic) {
  return vendor() == Vendor::kFastDds ? detail::fastddsReader(*this, topic)
                                      : detail::cycloneReader(*this, topic);
}

#define GRAPPLE_BUS_INSTANTIATE(T)                                                  \
  template std::unique_ptr<Writer<T>> Participant::createWriter(const Topic<T>&); \
  template std::unique_ptr<Reader<T>> Participant::createReader(const Topic<T>&);
GRAPPLE_BUS_INSTANTIATE(msg::Clock)
GRAPPLE_BUS_INSTANTIATE(msg::RobotState)
GRAPPLE_BUS_INSTANTIATE(msg::TargetState)
GRAPPLE_BUS_INSTANTIATE(msg::StepState)
GRAPPLE_BUS_INSTANTIATE(msg::ActuatorCommand)
GRAPPLE_BUS_INSTANTIATE(msg::ContactEvent)
GRAPPLE_BUS_INSTANTIATE(msg::ContactTrace)
GRAPPLE_BUS_INSTANTIATE(msg::CaptureEvent)
GRAPPLE_BUS_INSTANTIATE(msg::CapturePlan)
GRAPPLE_BUS_INSTANTIATE(msg::DetumblePlan)
GRAPPLE_BUS_INSTANTIATE(msg::MissionStatus)
GRAPPLE_BUS_INSTANTIATE(msg::Heartbeat)
#undef GRAPPLE_BUS_INSTANTIATE

namespace detail {

std::string vendorFromGuidPrefix(std::uint8_t b0, std::uint8_t b1) {
  if (b0 == 0x01 && b1 == 0x10) return "cyclonedds";
  if (b0 == 0x01 && b1 == 0x0f) return "fastdds";
  return fmt::format("unknown (0x{:02x}{:02x})", b0, b1);
}

std::string hexBytes(const std::uint8_t* bytes, int n) {
  std::string s;
  s.reserve(static_cast<std::size_t>(2 * n));
  for (int i = 0; i < n; ++i) s += fmt::format("{:02x}", bytes[i]);
  return s;
}

std::string describeEndpoint(bool is_writer, std::string_view topic, const ParticipantOptions& o) {
  return fmt::format("{} {} ({}, domain {}, partition '{}')", is_writer ? "writer" : "reader",
                     topic, vendorName(o.vendor), o.domain, o.run_id);
}

void checkAttach(std::string_view vendor, const ReaderBase& reader, bool own_vendor, bool attached, int size) {
  if (!own_vendor)
    throw BusError(fmt::format("{} wait-set: cannot attach {} (one vendor per wait-set)", vendor, reader.describe()));
  if (attached) throw BusError(fmt::format("{} wait-set: {} attached twice", vendor, reader.describe()));
  if (size >= WaitSet::kMaxReaders)
    throw BusError(fmt::format("{} wait-set: more than {} readers ({})", vendor, WaitSet::kMaxReaders, reader.describe()));
}

std::vector<TopicInfo> groupByTopic(std::vector<EndpointInfo> endpoints) {
  std::map<std::string, TopicInfo> by_name;
  for (EndpointInfo& e : endpoints) {
    TopicInfo& t = by_name[e.topic];
    t.name = e.topic;
    if (t.type_name.empty()) t.type_name = e.type_name;
    (e.is_writer ? t.writers : t.readers) += 1;
    t.endpoints.push_back(std::move(e));
  }
  std::vector<TopicInfo> out;
  out.reserve(by_name.size());
  for (auto& [name, t] : by_name) out.push_back(std::move(t));
  return out;
}

}  // namespace detail
}  // namespace grapple::bus
