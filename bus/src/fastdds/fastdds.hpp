// Fast DDS (C++ API) backend: participant, discovery listener, QoS helpers. Private.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <mutex>
#include <string>
#include <string_view>

#include "../qos.hpp"
#include "grapple/bus/bus.hpp"

namespace grapple::bus::fastdds {

namespace dds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

// Name of the participant's flow controller that paces large samples.
inline constexpr const char* kPacedFlowController = "grapple_paced";

// Throws BusError("fastdds: <what>: <code>").
[[noreturn]] void fail(const ReturnCode_t& rc, std::string_view what);
// fail() unless rc is OK. No allocation unless it fails (sample path).
inline void check(const ReturnCode_t& rc, std::string_view what) {
  if (rc != ReturnCode_t::RETCODE_OK) [[unlikely]] fail(rc, what);
}
// The same for "<endpoint>: <what>", the message built only on failure.
inline void check(const ReturnCode_t& rc, const std::string& endpoint, const char* what) {
  if (rc != ReturnCode_t::RETCODE_OK) [[unlikely]] fail(rc, endpoint + ": " + what);
}

// Every policy of the profile, set explicitly (qos.hpp).
dds::DataWriterQos writerQos(const detail::QosSpec& spec);
dds::DataReaderQos readerQos(const detail::QosSpec& spec);
dds::TopicQos topicQos(const detail::QosSpec& spec);

// What a Fast DDS reader shows the wait-set (waitset.cpp). Implemented by every FastDdsReader<T>.
class WaitableReader {
 public:
  virtual ~WaitableReader() = default;
  virtual dds::DataReader* dataReader() const = 0;
  // True when take() would return a sample now; drops leading instance-state changes (no
  // data) on the way. [no block] [no alloc]
  virtual bool hasSample() = 0;
};

// Collects remote endpoints from the participant's discovery callbacks.
class DiscoveryListener final : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(dds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  // Alive remote endpoints, participant names filled in, own prefix `self` excluded.
  std::vector<EndpointInfo> endpoints(const std::string& self) const;
  // Alive remote participants, own prefix `self` excluded.
  std::vector<ParticipantInfo> participants(const std::string& self) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, EndpointInfo> endpoints_;  // by endpoint GUID
  std::map<std::string, ParticipantInfo> participants_;  // by participant prefix
};

class FastDdsParticipant final : public Participant {
 public:
  explicit FastDdsParticipant(const ParticipantOptions& options);
  ~FastDdsParticipant() override;
  FastDdsParticipant(const FastDdsParticipant&) = delete;
  FastDdsParticipant& operator=(const FastDdsParticipant&) = delete;

  Vendor vendor() const override { return Vendor::kFastDds; }
  const ParticipantOptions& options() const override { return options_; }
  std::vector<TopicInfo> discoverTopics(std::chrono::milliseconds settle) override;
  std::vector<ParticipantInfo> discoverParticipants(std::chrono::milliseconds settle) override;
  std::unique_ptr<WaitSet> createWaitSet() override;

  dds::DomainParticipant* handle() const { return participant_; }
  // The topic of that name, created (type registered) on first use. [thread-safe]
  dds::Topic* topic(const std::string& name, dds::TypeSupport type, const detail::QosSpec& spec);

 private:
  ParticipantOptions options_;
  DiscoveryListener listener_;  // outlives participant_ (declared first, destroyed last)
  dds::DomainParticipant* participant_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, dds::Topic*> topics_;
  std::string prefix_;  // own GUID prefix, hex
};

}  // namespace grapple::bus::fastdds
