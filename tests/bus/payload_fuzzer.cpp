// grapple-test-payload-fuzzer: a hostile peer that writes malformed samples on every grapple
// topic of a run (issue 14, item 4), for the fuzz test of the participants' readers
// (tests/bus/payload_fuzz_test.cpp). A Fast DDS writer per topic whose type carries the real
// type's name but serializes whatever bytes it is handed: the matched readers (of either vendor)
// receive them as samples of their type and must survive them. The bytes are, in turn: a valid
// serialization of a default sample with a few bytes flipped, truncated or extended, a sequence
// length replaced by a huge or odd value, or plain random bytes (with or without a valid
// encapsulation header). Seeded: the same --seed writes the same bytes.
//
//   grapple-test-payload-fuzzer --domain D --run-id R [--seconds S] [--seed N] [--rate-hz H]
// Prints one line per topic ("<topic>: N samples written") and exits 0.
#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <grapple_idl_fastdds/grapplePubSubTypes.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "grapple/bus/bus.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// The bytes of one sample.
struct Blob {
  std::vector<std::uint8_t> bytes;
};

// A type named as `Inner`'s that writes a Blob's bytes as the serialized sample.
template <class Inner>
class RawType final : public fdds::TopicDataType {
 public:
  RawType() {
    setName(inner_.getName());
    m_typeSize = 1u << 20;  // room for any blob below
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const Blob& b = *static_cast<Blob*>(data);
    if (b.bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, b.bytes.data(), b.bytes.size());
    payload->length = static_cast<std::uint32_t>(b.bytes.size());
    return true;
  }
  bool deserialize(rtps::SerializedPayload_t*, void*) override { return false; }  // never reads
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    const std::size_t n = static_cast<Blob*>(data)->bytes.size();
    return [n] { return static_cast<uint32_t>(n); };
  }
  void* createData() override { return new Blob(); }
  void deleteData(void* data) override { delete static_cast<Blob*>(data); }
  bool getKey(void*, rtps::InstanceHandle_t*, bool) override { return false; }

  // A valid serialization of a default sample of the real type (the mutations' seed).
  std::vector<std::uint8_t> validDefault() {
    typename Inner::type sample;
    rtps::SerializedPayload_t p(inner_.getSerializedSizeProvider(&sample)() + 64);
    if (!inner_.serialize(&sample, &p)) return {0, 1, 0, 0};
    return {p.data, p.data + p.length};
  }

 private:
  Inner inner_;
};

struct TopicFuzz {
  std::string name;
  bool transient_local = false;
  std::unique_ptr<fdds::TopicDataType> type;  // owned by the TypeSupport once registered
  std::vector<std::uint8_t> valid;
  fdds::DataWriter* writer = nullptr;
  std::uint64_t written = 0;
};

template <class Inner>
TopicFuzz topic(const char* name, bool transient_local) {
  auto* t = new RawType<Inner>();
  TopicFuzz f;
  f.name = name;
  f.transient_local = transient_local;
  f.valid = t->validDefault();
  f.type.reset(t);
  return f;
}

std::vector<std::uint8_t> mutate(const std::vector<std::uint8_t>& valid, std::mt19937_64& rng) {
  std::vector<std::uint8_t> b = valid;
  const auto u = [&](std::size_t n) { return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n); };
  switch (rng() % 6) {
    case 0:  // a few bytes flipped
      for (int i = 0, n = 1 + static_cast<int>(u(8)); i < n && !b.empty(); ++i) b[u(b.size())] ^= static_cast<std::uint8_t>(1 + u(255));
      break;
    case 1:  // truncated
      b.resize(u(b.size()));
      break;
    case 2:  // extended with junk
      for (std::size_t i = 0, n = 1 + u(4096); i < n; ++i) b.push_back(static_cast<std::uint8_t>(rng()));
      break;
    case 3: {  // a 4-byte word (a sequence length, a string length) replaced
      if (b.size() >= 8) {
        const std::size_t at = 4 + 4 * u((b.size() - 4) / 4);
        const std::uint32_t words[] = {0xFFFFFFFFu, 0x7FFFFFFFu, 0x10000000u, 0x00100000u, 1000u, 3u, 0u};
        const std::uint32_t w = words[u(sizeof words / sizeof words[0])];
        std::memcpy(&b[std::min(at, b.size() - 4)], &w, 4);
      }
      break;
    }
    case 4: {  // random bytes behind a valid encapsulation header
      b.assign(4 + u(2048), 0);
      for (std::size_t i = 4; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(rng());
      b[0] = 0;
      b[1] = 1;  // CDR little endian
      break;
    }
    default: {  // plain random bytes, header included
      b.assign(u(512), 0);
      for (auto& x : b) x = static_cast<std::uint8_t>(rng());
      break;
    }
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grapple-test-payload-fuzzer: malformed samples on every grapple topic of a run"};
  int domain = 0;
  std::string run_id;
  double seconds = 5.0, rate_hz = 200.0;
  std::uint64_t seed = 1;
  app.add_option("--domain", domain)->required();
  app.add_option("--run-id", run_id)->required();
  app.add_option("--seconds", seconds);
  app.add_option("--seed", seed);
  app.add_option("--rate-hz", rate_hz, "samples per second per topic");
  CLI11_PARSE(app, argc, argv);

  // The participant profile grapple's own Fast DDS participants use (loopback, initial peers),
  // so it finds the run's participants of either vendor.
  grapple::bus::ParticipantOptions po;
  po.vendor = grapple::bus::Vendor::kFastDds;
  po.domain = domain;
  po.run_id = run_id;
  po.name = "payload-fuzzer";
  const std::string xml = grapple::bus::ddsConfig(po);
  std::smatch m;
  if (!std::regex_search(xml, m, std::regex("profile_name=\"([^\"]+)\""))) {
    std::fprintf(stderr, "payload-fuzzer: no profile in the generated configuration\n");
    return 1;
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_string(xml.c_str(), xml.size()) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "payload-fuzzer: loading the profile failed\n");
    return 1;
  }
  fdds::DomainParticipant* p = factory->create_participant_with_profile(domain, m[1].str());
  if (p == nullptr) {
    std::fprintf(stderr, "payload-fuzzer: creating the participant failed\n");
    return 1;
  }
  namespace gi = grapple::idl;
  std::vector<TopicFuzz> topics;
  topics.push_back(topic<gi::ClockPubSubType>("grapple/clock", false));
  topics.push_back(topic<gi::RobotStatePubSubType>("grapple/robot_state", false));
  topics.push_back(topic<gi::TargetStatePubSubType>("grapple/target_state", false));
  topics.push_back(topic<gi::StepStatePubSubType>("grapple/step_state", false));
  topics.push_back(topic<gi::StepStatePubSubType>("grapple/initial_state", true));
  topics.push_back(topic<gi::ActuatorCommandPubSubType>("grapple/actuator_command", false));
  topics.push_back(topic<gi::ContactEventPubSubType>("grapple/contact_event", true));
  topics.push_back(topic<gi::ContactTracePubSubType>("grapple/contact_trace", true));
  topics.push_back(topic<gi::CaptureEventPubSubType>("grapple/capture_event", true));
  topics.push_back(topic<gi::CapturePlanPubSubType>("grapple/capture_plan", true));
  topics.push_back(topic<gi::DetumblePlanPubSubType>("grapple/detumble_plan", true));
  topics.push_back(topic<gi::MissionStatusPubSubType>("grapple/mission_status", true));
  topics.push_back(topic<gi::HeartbeatPubSubType>("grapple/heartbeat", false));

  fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
  pq.partition().push_back(run_id.c_str());
  fdds::Publisher* pub = p->create_publisher(pq);
  for (TopicFuzz& t : topics) {
    fdds::TypeSupport ts(t.type.release());
    ts.register_type(p);
    fdds::Topic* topic = p->create_topic(t.name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wq.durability().kind = t.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 1;
    wq.data_sharing().off();
    wq.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    t.writer = pub->create_datawriter(topic, wq);
    if (t.writer == nullptr) {
      std::fprintf(stderr, "payload-fuzzer: creating the writer of %s failed\n", t.name.c_str());
      return 1;
    }
  }
  std::mt19937_64 rng(seed);
  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  Blob blob;
  for (std::uint64_t i = 0;; ++i) {
    const auto next = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * static_cast<double>(i));
    if (std::chrono::duration<double>(next - start).count() > seconds) break;
    std::this_thread::sleep_until(next);
    for (TopicFuzz& t : topics) {
      blob.bytes = mutate(t.valid, rng);
      if (t.writer->write(&blob)) ++t.written;
    }
  }
  for (const TopicFuzz& t : topics) std::printf("%s: %llu samples written\n", t.name.c_str(), static_cast<unsigned long long>(t.written));
  std::fflush(stdout);
  p->delete_contained_entities();
  factory->delete_participant(p);
  return 0;
}
