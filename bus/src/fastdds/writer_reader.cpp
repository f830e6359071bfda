// Fast DDS typed writer and reader over the fastddsgen bindings.
#include <array>
#include <cstring>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fmt/format.h>

#include <thread>

#include "../backend.hpp"
#include "convert.hpp"
#include "fastdds.hpp"

namespace grapple::bus {
namespace fastdds {
namespace {

using Clock = std::chrono::steady_clock;

template <class F>
bool pollCount(int count, std::chrono::milliseconds timeout, F&& count_now) {
  const Clock::time_point deadline = Clock::now() + timeout;
  while (true) {
    if (count_now() >= count) return true;
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds d) {
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(d);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(s.count()),
                                        static_cast<uint32_t>((d - s).count()));
}

// The generated type support with a deserializer that never throws: fastddsgen 2.3's code
// catches only fastcdr's NotEnoughMemoryException, so a malformed sample from a peer (a bad
// encapsulation header: BadParamException) escaped take() and ended the participant (found by
// tests/bus/payload_fuzz_test.cpp). Here any fastcdr error is a sample that does not deserialize:
// Fast DDS drops it, as it drops a short one.
template <class Inner>
class CheckedType final : public dds::TopicDataType {
 public:
  CheckedType() {
    setName(inner_.getName());
    m_typeSize = inner_.m_typeSize;
    m_isGetKeyDefined = inner_.m_isGetKeyDefined;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    return inner_.serialize(data, payload);
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return inner_.deserialize(payload, data);
    } catch (const std::exception&) {  // fastcdr's exceptions derive from it; std::bad_alloc for a huge length
      return false;
    }
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override { return inner_.getSerializedSizeProvider(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    return inner_.getKey(data, handle, force_md5);
  }
  void* createData() override { return inner_.createData(); }
  void deleteData(void* data) override { inner_.deleteData(data); }

 private:
  Inner inner_;
};

template <class T>
class FastDdsWriter final : public Writer<T> {
 public:
  FastDdsWriter(FastDdsParticipant& p, const Topic<T>& topic)
      : participant_(p.handle()),
        description_(detail::describeEndpoint(true, topic.name, p.options())) {
    const detail::QosSpec spec = detail::qosSpec(topic.qos);
    dds::Topic* t = p.topic(std::string(topic.name),
                            dds::TypeSupport(new CheckedType<typename Traits<T>::PubSubType>()), spec);
    dds::PublisherQos pq = dds::PUBLISHER_QOS_DEFAULT;
    if (!p.options().run_id.empty()) pq.partition().push_back(p.options().run_id.c_str());
    publisher_ = participant_->create_publisher(pq);
    if (publisher_ == nullptr) throw BusError(description_ + ": creating publisher failed");
    writer_ = publisher_->create_datawriter(t, writerQos(spec));
    if (writer_ == nullptr) {
      participant_->delete_publisher(publisher_);
      // Fast DDS says no more than nullptr; with security the likely cause is the permissions.
      if (!p.options().security.dir.empty())
        throw BusError(detail::refusedBySecurity(p.options(), description_, true) +
                       "; or another failure: Fast DDS's log line above says which");
      throw BusError(description_ + ": creating writer failed");
    }
  }
  ~FastDdsWriter() override {
    publisher_->delete_datawriter(writer_);
    participant_->delete_publisher(publisher_);
  }

  void write(const T& sample) override {
    put(tx_, sample);
    // Fast DDS 2.9 can give up on a full keep-all history long before max_blocking_time (when
    // an acknowledgment frees nothing yet); keep trying until our own bound (bus.hpp) passes.
    const Clock::time_point deadline = Clock::now() + detail::kMaxBlockingWrite;
    ReturnCode_t rc = writer_->write(&tx_, dds::HANDLE_NIL);
    while (rc == ReturnCode_t::RETCODE_TIMEOUT && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::microseconds(50));
      rc = writer_->write(&tx_, dds::HANDLE_NIL);
    }
    if (rc == ReturnCode_t::RETCODE_TIMEOUT) {
      throw BusError(fmt::format("{}: write blocked for more than {} s (reader not keeping up)",
                                 description_, detail::kMaxBlockingWrite.count()));
    }
    check(rc, description_, "write");
  }

  bool waitForMatch(int count, std::chrono::milliseconds timeout) override {
    return pollCount(count, timeout, [this] { return matchedReaders(); });
  }

  int matchedReaders() const override {
    dds::PublicationMatchedStatus st;
    check(writer_->get_publication_matched_status(st), description_, "matched status");
    return st.current_count;
  }

  bool waitForAcknowledgments(std::chrono::milliseconds timeout) override {
    const ReturnCode_t rc = writer_->wait_for_acknowledgments(toDuration(timeout));
    if (rc == ReturnCode_t::RETCODE_TIMEOUT) return false;
    // Fast DDS 2.9 answers RETCODE_ERROR when a matched reader went away before acknowledging
    // (seen with a Cyclone late joiner that left): not every sample is acknowledged, no fault.
    if (rc == ReturnCode_t::RETCODE_ERROR) return false;
    check(rc, description_, "wait for acknowledgments");
    return true;
  }

  std::string describe() const override { return description_; }

 private:
  dds::DomainParticipant* participant_;
  std::string description_;
  dds::Publisher* publisher_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  typename Traits<T>::Idl tx_;
};

template <class T>
class FastDdsReader final : public Reader<T>, public WaitableReader {
 public:
  using Reader<T>::take;

  FastDdsReader(FastDdsParticipant& p, const Topic<T>& topic)
      : participant_(p.handle()),
        description_(detail::describeEndpoint(false, topic.name, p.options())) {
    const detail::QosSpec spec = detail::qosSpec(topic.qos);
    dds::Topic* t = p.topic(std::string(topic.name),
                            dds::TypeSupport(new CheckedType<typename Traits<T>::PubSubType>()), spec);
    dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
    if (!p.options().run_id.empty()) sq.partition().push_back(p.options().run_id.c_str());
    subscriber_ = participant_->create_subscriber(sq);
    if (subscriber_ == nullptr) throw BusError(description_ + ": creating subscriber failed");
    reader_ = subscriber_->create_datareader(t, readerQos(spec));
    if (reader_ == nullptr) {
      participant_->delete_subscriber(subscriber_);
      if (!p.options().security.dir.empty())
        throw BusError(detail::refusedBySecurity(p.options(), description_, false) +
                       "; or another failure: Fast DDS's log line above says which");
      throw BusError(description_ + ": creating reader failed");
    }
  }
  ~FastDdsReader() override {
    subscriber_->delete_datareader(reader_);
    participant_->delete_subscriber(subscriber_);
  }

  bool take(T& out, std::chrono::nanoseconds timeout) override {
    const Clock::time_point deadline = Clock::now() + timeout;
    while (true) {
      dds::SampleInfo info;
      const ReturnCode_t rc = reader_->take_next_sample(&rx_, &info);
      if (rc == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;  // instance-state change, not a sample
        get(out, rx_);
        // The writer's GUID (16 bytes), folded to 64 bits (FNV-1a): non-zero for a real writer.
        std::uint64_t h = 1469598103934665603ull;
        for (std::size_t i = 0; i < 16; ++i)
          h = (h ^ static_cast<std::uint8_t>(info.publication_handle.value[i])) * 1099511628211ull;
        last_writer_ = h != 0 ? h : 1;
        std::memcpy(last_writer_prefix_.data(), info.publication_handle.value, last_writer_prefix_.size());
        return true;
      }
      if (rc != ReturnCode_t::RETCODE_NO_DATA) check(rc, description_, "take");
      const Clock::duration left = deadline - Clock::now();
      if (left <= Clock::duration::zero()) return false;
      reader_->wait_for_unread_message(
          toDuration(std::chrono::duration_cast<std::chrono::nanoseconds>(left)));
    }
  }

  bool waitForMatch(int count, std::chrono::milliseconds timeout) override {
    return pollCount(count, timeout, [this] { return matchedWriters(); });
  }

  int matchedWriters() const override {
    dds::SubscriptionMatchedStatus st;
    check(reader_->get_subscription_matched_status(st), description_, "matched status");
    return st.current_count;
  }

  std::uint64_t lastWriter() const override { return last_writer_; }

  // Fast DDS's instance handle of a writer is its GUID: the first 12 bytes are the prefix.
  std::string lastWriterParticipant() const override {
    return last_writer_ == 0 ? std::string() : detail::hexBytes(last_writer_prefix_.data(), 12);
  }

  std::string describe() const override { return description_; }

  dds::DataReader* dataReader() const override { return reader_; }

  bool hasSample() override {
    dds::SampleInfo info;
    while (reader_->get_first_untaken_info(&info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
      // An instance-state change (writer gone) heads the queue: drop it, as take() would.
      const ReturnCode_t rc = reader_->take_next_sample(&rx_, &info);
      if (rc == ReturnCode_t::RETCODE_NO_DATA) return false;
      check(rc, description_, "drop");
    }
    return false;
  }

 private:
  std::uint64_t last_writer_ = 0;
  std::array<std::uint8_t, 12> last_writer_prefix_{};
  dds::DomainParticipant* participant_;
  std::string description_;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  typename Traits<T>::Idl rx_;
};

}  // namespace
}  // namespace fastdds

namespace detail {

template <class T>
std::unique_ptr<Writer<T>> fastddsWriter(Participant& p, const Topic<T>& topic) {
  return std::make_unique<fastdds::FastDdsWriter<T>>(static_cast<fastdds::FastDdsParticipant&>(p),
                                                     topic);
}
template <class T>
std::unique_ptr<Reader<T>> fastddsReader(Participant& p, const Topic<T>& topic) {
  return std::make_unique<fastdds::FastDdsReader<T>>(static_cast<fastdds::FastDdsParticipant&>(p),
                                                     topic);
}

#define GRAPPLE_FASTDDS_INSTANTIATE(M)                                                    \
  template std::unique_ptr<Writer<msg::M>> fastddsWriter(Participant&, const Topic<msg::M>&); \
  template std::unique_ptr<Reader<msg::M>> fastddsReader(Participant&, const Topic<msg::M>&);
GRAPPLE_FOR_EACH_TOPIC_TYPE(GRAPPLE_FASTDDS_INSTANTIATE)
#undef GRAPPLE_FASTDDS_INSTANTIATE

}  // namespace detail
}  // namespace grapple::bus
