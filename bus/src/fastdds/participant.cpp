// Fast DDS participant: loopback UDPv4 transport with initial peers (or the user's XML
// profile), topics, and the explicit QoS of every profile.
#include <cstdlib>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fmt/format.h>

#include "../backend.hpp"
#include "fastdds.hpp"

namespace grapple::bus {
namespace fastdds {

using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

void fail(const ReturnCode_t& rc, std::string_view what) {
  throw BusError(fmt::format("fastdds: {}: return code {}", what, rc()));
}

namespace {

template <class Q>
void setCommon(Q& q, const detail::QosSpec& spec, int max_samples) {
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = Duration_t(static_cast<int32_t>(detail::kMaxBlockingWrite.count()), 0);
  q.durability().kind =
      spec.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  if (spec.depth < 0) {
    q.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    q.history().depth = 1;
  } else {
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = spec.depth;
  }
  q.resource_limits().max_samples = max_samples;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = max_samples;
  q.resource_limits().allocated_samples = std::min(max_samples, 100);
  q.destination_order().kind = dds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS;
  q.ownership().kind = dds::SHARED_OWNERSHIP_QOS;
  q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
  q.deadline().period = eprosima::fastrtps::c_TimeInfinite;
  q.latency_budget().duration = Duration_t(0, 0);
  q.lifespan().duration = eprosima::fastrtps::c_TimeInfinite;
}

}  // namespace

dds::DataWriterQos writerQos(const detail::QosSpec& spec) {
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  setCommon(q, spec, spec.writer_max_samples);
  q.writer_data_lifecycle().autodispose_unregistered_instances = true;
  // Plans and events go asynchronously and paced: a multi-MB sample sent synchronously in
  // 64 KB datagrams overruns the receiver's socket buffer and a Cyclone reader then never
  // completes it (seen with 2.5 MB samples). States and commands stay synchronous: small, and
  // latency-critical (asynchronous sends also stalled Fast DDS -> Cyclone keep-all streams here).
  if (spec.paced) {
    q.publish_mode().kind = dds::ASYNCHRONOUS_PUBLISH_MODE;
    q.publish_mode().flow_controller_name = kPacedFlowController;
  } else {
    q.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
    // Fast DDS restarts a reader proxy's NACK-suppression timer on every sample it sends; with
    // the default duration 0 that wakes the event thread once per sample and reader, and its
    // callback takes the writer's mutex while the next write wants it (docs/performance.md:
    // ~25 % of the plant's publishing per step). With 10 ms the timer is still pending at the
    // next step's write, so it neither wakes nor contends. Repair is unchanged in substance: a
    // NACK for a sample sent less than 10 ms ago is answered at the next heartbeat (100 ms).
    q.reliable_writer_qos().times.nackSupressionDuration = Duration_t(0, 10'000'000);
  }
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  q.data_sharing().off();  // same-vendor shortcut; never across vendors
  // Repair lost fragments of large samples quickly (Fast DDS default: 3 s).
  q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100'000'000);
  return q;
}

dds::DataReaderQos readerQos(const detail::QosSpec& spec) {
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  setCommon(q, spec, spec.reader_max_samples);
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  q.data_sharing().off();
  return q;
}

dds::TopicQos topicQos(const detail::QosSpec& spec) {
  dds::TopicQos q = dds::TOPIC_QOS_DEFAULT;
  setCommon(q, spec, spec.reader_max_samples);
  return q;
}

FastDdsParticipant::FastDdsParticipant(const ParticipantOptions& options) : options_(options) {
  dds::DomainParticipantFactory* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  const char* profiles = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  if (profiles != nullptr && *profiles != '\0') {
    factory->get_default_participant_qos(qos);  // the user's XML default profile wins (bus.hpp)
  } else {
    qos = dds::PARTICIPANT_QOS_DEFAULT;
    // UDPv4 only: Fast DDS's SHM transport never reaches another vendor (platform-notes.md).
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    // Room for a burst of fragments of a multi-MB sample (capped by net.core.rmem_max).
    udp->receiveBufferSize = 4u << 20;
    udp->sendBufferSize = 4u << 20;
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(udp);
    // Initial peers: the SPDP unicast port of every participant index on 127.0.0.1, so a Fast
    // DDS participant finds Cyclone ones started before it (Cyclone does not multicast on lo).
    for (int i = 0; i <= kMaxParticipantIndex; ++i) {
      Locator_t peer;
      IPLocator::setIPv4(peer, 127, 0, 0, 1);
      peer.port = static_cast<uint32_t>(7400 + 250 * options.domain + 10 + 2 * i);
      qos.wire_protocol().builtin.initialPeersList.push_back(peer);
    }
  }
  // Paces large samples (see writerQos): at most 64 KiB per millisecond per writer.
  auto paced = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
  paced->name = kPacedFlowController;
  paced->max_bytes_per_period = 64 * 1024;
  paced->period_ms = 1;
  qos.flow_controllers().push_back(paced);
  if (!options.name.empty()) qos.name(options.name);
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(options.domain), qos,
                                             &listener_, dds::StatusMask::none());
  if (participant_ == nullptr) {
    throw BusError(fmt::format("fastdds: creating participant on domain {} failed", options.domain));
  }
  const auto& prefix = participant_->guid().guidPrefix.value;
  prefix_ = detail::hexBytes(prefix, 12);
}

FastDdsParticipant::~FastDdsParticipant() {
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* FastDdsParticipant::topic(const std::string& name, dds::TypeSupport type,
                                      const detail::QosSpec& spec) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  if (participant_->find_type(type.get_type_name()).empty()) {
    check(type.register_type(participant_), "registering type " + type.get_type_name());
  }
  dds::Topic* t = participant_->create_topic(name, type.get_type_name(), topicQos(spec));
  if (t == nullptr) throw BusError("fastdds: creating topic " + name + " failed");
  topics_[name] = t;
  return t;
}

}  // namespace fastdds

namespace detail {
std::unique_ptr<Participant> openFastDds(const ParticipantOptions& options) {
  return std::make_unique<fastdds::FastDdsParticipant>(options);
}
}  // namespace detail
}  // namespace grapple::bus
