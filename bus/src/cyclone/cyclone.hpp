// Cyclone DDS (C API) backend: participant and QoS helpers shared by its sources. Private.
#pragma once

#include <dds/dds.h>

#include <memory>
#include <string>

#include "../qos.hpp"
#include "grapple/bus/bus.hpp"

namespace grapple::bus::cyclone {

// Throws BusError("<what>: <dds_strretcode>") when rc < 0; returns rc otherwise.
dds_return_t check(dds_return_t rc, const std::string& what);

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Every policy of the profile, set explicitly (qos.hpp). For topic, writer and reader alike.
QosPtr endpointQos(const detail::QosSpec& spec, bool is_writer);
// Partition = run id (empty run id: the default partition).
QosPtr groupQos(const std::string& run_id);

// The domain XML of bus.hpp's "Transport defaults" for one domain id.
std::string domainConfigXml(int domain);

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const ParticipantOptions& options);
  ~CycloneParticipant() override;
  CycloneParticipant(const CycloneParticipant&) = delete;
  CycloneParticipant& operator=(const CycloneParticipant&) = delete;

  Vendor vendor() const override { return Vendor::kCycloneDds; }
  const ParticipantOptions& options() const override { return options_; }
  std::vector<TopicInfo> discoverTopics(std::chrono::milliseconds settle) override;

  dds_entity_t handle() const { return participant_; }

 private:
  ParticipantOptions options_;
  dds_entity_t participant_ = 0;
  // Built-in readers, created at open so discovery accumulates from the start.
  dds_entity_t publications_ = 0;
  dds_entity_t subscriptions_ = 0;
  dds_entity_t participants_ = 0;
  dds_guid_t guid_{};
};

}  // namespace grapple::bus::cyclone
