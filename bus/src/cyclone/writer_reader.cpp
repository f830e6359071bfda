// Cyclone typed writer and reader over the idlc bindings.
#include <thread>

#include <dds/ddsi/ddsi_serdata.h>

#include <fmt/format.h>

#include "../backend.hpp"
#include "convert.hpp"
#include "cyclone.hpp"

namespace grapple::bus {
namespace cyclone {
namespace {

using Clock = std::chrono::steady_clock;

// Polls `count_now` every millisecond until it reaches `count` or the time-out passes.
template <class F>
bool pollCount(int count, std::chrono::milliseconds timeout, F&& count_now) {
  const Clock::time_point deadline = Clock::now() + timeout;
  while (true) {
    if (count_now() >= count) return true;
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

// Topic + publisher/subscriber (partition) + endpoint, deleted in reverse order.
struct Entities {
  dds_entity_t topic = 0;
  dds_entity_t group = 0;
  dds_entity_t endpoint = 0;
  ~Entities() {
    if (endpoint > 0) dds_delete(endpoint);
    if (group > 0) dds_delete(group);
    if (topic > 0) dds_delete(topic);
  }
};

template <class T>
void createEntities(Entities& e, CycloneParticipant& p, const Topic<T>& topic, bool is_writer) {
  const detail::QosSpec spec = detail::qosSpec(topic.qos);
  const std::string name(topic.name);
  QosPtr qos = endpointQos(spec, is_writer);
  e.topic = check(dds_create_topic(p.handle(), Traits<T>::descriptor(), name.c_str(), qos.get(),
                                   nullptr),
                  "creating topic " + name);
  QosPtr group = groupQos(p.options().run_id);
  if (is_writer) {
    e.group = check(dds_create_publisher(p.handle(), group.get(), nullptr), "creating publisher");
    e.endpoint = dds_create_writer(e.group, e.topic, qos.get(), nullptr);
    if (e.endpoint == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
      throw BusError(detail::refusedBySecurity(p.options(), detail::describeEndpoint(true, name, p.options()), true));
    check(e.endpoint, "creating writer on " + name);
  } else {
    e.group = check(dds_create_subscriber(p.handle(), group.get(), nullptr), "creating subscriber");
    e.endpoint = dds_create_reader(e.group, e.topic, qos.get(), nullptr);
    if (e.endpoint == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
      throw BusError(detail::refusedBySecurity(p.options(), detail::describeEndpoint(false, name, p.options()), false));
    check(e.endpoint, "creating reader on " + name);
  }
}

template <class T>
class CycloneWriter final : public Writer<T> {
 public:
  CycloneWriter(CycloneParticipant& p, const Topic<T>& topic)
      : description_(detail::describeEndpoint(true, topic.name, p.options())) {
    createEntities(e_, p, topic, true);
  }

  void write(const T& sample) override {
    put(tx_, sample);  // borrows sample's buffers: no copy, no allocation
    const dds_return_t rc = dds_write(e_.endpoint, &tx_);
    if (rc == DDS_RETCODE_TIMEOUT) {
      throw BusError(fmt::format("{}: write blocked for more than {} s (reader not keeping up)",
                                 description_, detail::kMaxBlockingWrite.count()));
    }
    check(rc, description_, "write");
  }

  bool waitForMatch(int count, std::chrono::milliseconds timeout) override {
    return pollCount(count, timeout, [this] { return matchedReaders(); });
  }

  int matchedReaders() const override {
    dds_publication_matched_status_t st{};
    check(dds_get_publication_matched_status(e_.endpoint, &st), description_, "matched status");
    return static_cast<int>(st.current_count);
  }

  bool waitForAcknowledgments(std::chrono::milliseconds timeout) override {
    const dds_return_t rc = dds_wait_for_acks(
        e_.endpoint, std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count());
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    check(rc, description_, "wait for acks");
    return true;
  }

  std::string describe() const override { return description_; }

 private:
  std::string description_;
  Entities e_;
  typename Traits<T>::Idl tx_{};  // only borrowed pointers: never freed
};

template <class T>
class CycloneReader final : public Reader<T>, public WaitableReader {
 public:
  using Reader<T>::take;

  CycloneReader(CycloneParticipant& p, const Topic<T>& topic)
      : description_(detail::describeEndpoint(false, topic.name, p.options())) {
    createEntities(e_, p, topic, false);
    waitset_ = check(dds_create_waitset(p.handle()), "creating waitset");
    condition_ = check(dds_create_readcondition(e_.endpoint, DDS_ANY_STATE), "read condition");
    check(dds_waitset_attach(waitset_, condition_, 0), "attaching read condition");
  }

  ~CycloneReader() override {
    dds_delete(waitset_);
    dds_delete(condition_);
    dds_sample_free(&rx_, Traits<T>::descriptor(), DDS_FREE_CONTENTS);
  }

  bool take(T& out, std::chrono::nanoseconds timeout) override {
    const Clock::time_point deadline = Clock::now() + timeout;
    while (true) {
      // rx_ is ours: Cyclone deserializes into it, reusing its sequence buffers.
      void* buffer = &rx_;
      dds_sample_info_t info;
      const dds_return_t n = check(dds_take(e_.endpoint, &buffer, &info, 1, 1),
                                   description_, "take");
      if (n == 1 && info.valid_data) {
        get(out, rx_);
        last_writer_ = info.publication_handle;
        return true;
      }
      if (n == 1) continue;  // instance-state change (writer gone): not a sample
      const Clock::duration left = deadline - Clock::now();
      if (left <= Clock::duration::zero()) return false;
      check(dds_waitset_wait(waitset_, nullptr, 0,
                             std::chrono::duration_cast<std::chrono::nanoseconds>(left).count()),
            description_, "wait");
    }
  }

  bool waitForMatch(int count, std::chrono::milliseconds timeout) override {
    return pollCount(count, timeout, [this] { return matchedWriters(); });
  }

  int matchedWriters() const override {
    dds_subscription_matched_status_t st{};
    check(dds_get_subscription_matched_status(e_.endpoint, &st),
          description_, "matched status");
    return static_cast<int>(st.current_count);
  }

  std::string describe() const override { return description_; }
  std::uint64_t lastWriter() const override { return last_writer_; }

  std::string lastWriterParticipant() const override {
    if (last_writer_ == 0) return "";
    dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(e_.endpoint, last_writer_);
    if (e == nullptr) return "";
    std::string prefix = detail::hexBytes(e->participant_key.v, 12);
    dds_builtintopic_free_endpoint(e);
    return prefix;
  }

  dds_entity_t readerHandle() const override { return e_.endpoint; }

  bool hasSample() override {
    while (true) {
      // The serialized sample only (a reference): no deserialization, no copy.
      ddsi_serdata* sd = nullptr;
      dds_sample_info_t info;
      if (check(dds_readcdr(e_.endpoint, &sd, 1, &info, DDS_ANY_STATE), description_, "peek") == 0) {
        return false;
      }
      ddsi_serdata_unref(sd);
      if (info.valid_data) return true;
      // An instance-state change (writer gone) heads the queue: drop it, as take() would.
      if (check(dds_takecdr(e_.endpoint, &sd, 1, &info, DDS_ANY_STATE), description_, "drop") > 0) {
        ddsi_serdata_unref(sd);
      }
    }
  }

 private:
  std::uint64_t last_writer_ = 0;
  std::string description_;
  Entities e_;
  dds_entity_t waitset_ = 0;
  dds_entity_t condition_ = 0;
  typename Traits<T>::Idl rx_{};  // owns what Cyclone allocated into it
};

}  // namespace
}  // namespace cyclone

namespace detail {

template <class T>
std::unique_ptr<Writer<T>> cycloneWriter(Participant& p, const Topic<T>& topic) {
  return std::make_unique<cyclone::CycloneWriter<T>>(static_cast<cyclone::CycloneParticipant&>(p),
                                                     topic);
}
template <class T>
std::unique_ptr<Reader<T>> cycloneReader(Participant& p, const Topic<T>& topic) {
  return std::make_unique<cyclone::CycloneReader<T>>(static_cast<cyclone::CycloneParticipant&>(p),
                                                     topic);
}

#define GRAPPLE_CYCLONE_INSTANTIATE(M)                                                    \
  template std::unique_ptr<Writer<msg::M>> cycloneWriter(Participant&, const Topic<msg::M>&); \
  template std::unique_ptr<Reader<msg::M>> cycloneReader(Participant&, const Topic<msg::M>&);
GRAPPLE_FOR_EACH_TOPIC_TYPE(GRAPPLE_CYCLONE_INSTANTIATE)
#undef GRAPPLE_CYCLONE_INSTANTIATE

}  // namespace detail
}  // namespace grapple::bus
