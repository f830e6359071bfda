// Cyclone DDS (C API) backend: participant and QoS helpers shared by its sources. Private.
#pragma once

#include <dds/dds.h>

#include <memory>
#include <string>
#include <string_view>

#include "../qos.hpp"
#include "grapple/bus/bus.hpp"

namespace grapple::bus::cyclone {

// Throws BusError("cyclonedds: <what>: <dds_strretcode>").
[[noreturn]] void fail(dds_return_t rc, std::string_view what);
// fail() when rc < 0; returns rc otherwise. No allocation unless it fails (sample path).
inline dds_return_t check(dds_return_t rc, std::string_view what) {
  if (rc < 0) [[unlikely]] fail(rc, what);
  return rc;
}
// The same for "<endpoint>: <what>", the message built only on failure.
inline dds_return_t check(dds_return_t rc, const std::string& endpoint, const char* what) {
  if (rc < 0) [[unlikely]] fail(rc, endpoint + ": " + what);
  return rc;
}

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Every policy of the profile, set explicitly (qos.hpp). For topic, writer and reader alike.
QosPtr endpointQos(const detail::QosSpec& spec, bool is_writer);
// Partition = run id (empty run id: the default partition).
QosPtr groupQos(const std::string& run_id);

// What a Cyclone reader shows the wait-set (waitset.cpp). Implemented by every CycloneReader<T>.
class WaitableReader {
 public:
  virtual ~WaitableReader() = default;
  virtual dds_entity_t readerHandle() const = 0;
  // True when take() would return a sample now; drops leading instance-state changes (no
  // data) on the way. [no block] [no alloc]
  virtual bool hasSample() = 0;
};

// The domain XML of bus.hpp's "Transport defaults" for one domain id and network.
std::string domainConfigXml(int domain, const Network& net);
// True when CYCLONEDDS_URI names the user's own configuration.
bool userConfig();

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const ParticipantOptions& options);
  ~CycloneParticipant() override;
  CycloneParticipant(const CycloneParticipant&) = delete;
  CycloneParticipant& operator=(const CycloneParticipant&) = delete;

  Vendor vendor() const override { return Vendor::kCycloneDds; }
  const ParticipantOptions& options() const override { return options_; }
  std::vector<TopicInfo> discoverTopics(std::chrono::milliseconds settle) override;
  std::vector<ParticipantInfo> discoverParticipants(std::chrono::milliseconds settle) override;
  std::unique_ptr<WaitSet> createWaitSet() override;

  dds_entity_t handle() const { return participant_; }

 private:
  std::vector<ParticipantInfo> readParticipants();

  ParticipantOptions options_;
  dds_entity_t participant_ = 0;
  // Built-in readers, created at open so discovery accumulates from the start.
  dds_entity_t publications_ = 0;
  dds_entity_t subscriptions_ = 0;
  dds_entity_t participants_ = 0;
  dds_guid_t guid_{};
};

}  // namespace grapple::bus::cyclone
