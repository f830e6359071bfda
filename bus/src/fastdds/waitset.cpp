// Fast DDS wait-set: one dds::WaitSet, one ReadCondition (any sample, view and instance state)
// per attached reader.
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/ReadCondition.hpp>
#include <fmt/format.h>

#include <vector>

#include "fastdds.hpp"
#include "../backend.hpp"

namespace grapple::bus {
namespace fastdds {
namespace {

class FastDdsWaitSet final : public WaitSet {
 public:
  FastDdsWaitSet() {
    entries_.reserve(kMaxReaders);
    active_.reserve(kMaxReaders);  // wait() refills it in place: no allocation per call
  }

  ~FastDdsWaitSet() override {
    for (const Entry& e : entries_) {
      waitset_.detach_condition(*e.condition);
      e.reader->dataReader()->delete_readcondition(e.condition);
    }
  }
  FastDdsWaitSet(const FastDdsWaitSet&) = delete;
  FastDdsWaitSet& operator=(const FastDdsWaitSet&) = delete;

  int attach(ReaderBase& reader) override {
    auto* r = dynamic_cast<WaitableReader*>(&reader);
    bool attached = false;
    for (const Entry& e : entries_) attached = attached || e.reader == r;
    detail::checkAttach("fastdds", reader, r != nullptr, attached, size());
    dds::ReadCondition* condition = r->dataReader()->create_readcondition(
        dds::ANY_SAMPLE_STATE, dds::ANY_VIEW_STATE, dds::ANY_INSTANCE_STATE);
    if (condition == nullptr) throw BusError("fastdds: " + reader.describe() + ": creating read condition failed");
    const ReturnCode_t rc = waitset_.attach_condition(*condition);
    if (rc != ReturnCode_t::RETCODE_OK) {
      r->dataReader()->delete_readcondition(condition);
      check(rc, reader.describe() + ": attaching to wait-set");
    }
    entries_.push_back({r, condition});
    return size() - 1;
  }

  int size() const override { return static_cast<int>(entries_.size()); }

  ReadySet waitUntil(Clock::time_point deadline) override {
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now());
      const std::int64_t ns = left.count() < 0 ? 0 : left.count();
      const ReturnCode_t rc = waitset_.wait(
          active_, eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1'000'000'000),
                                                  static_cast<uint32_t>(ns % 1'000'000'000)));
      ReadySet ready;
      if (rc == ReturnCode_t::RETCODE_OK) {
        for (const dds::Condition* c : active_) {
          for (std::size_t i = 0; i < entries_.size(); ++i) {
            // The condition also holds for an instance-state change alone: not a sample.
            if (entries_[i].condition == c && entries_[i].reader->hasSample()) {
              ready.insert(static_cast<int>(i));
            }
          }
        }
      } else if (rc != ReturnCode_t::RETCODE_TIMEOUT) {
        check(rc, "fastdds wait-set: wait");
      }
      if (!ready.empty() || Clock::now() >= deadline) return ready;
    }
  }

 private:
  struct Entry {
    WaitableReader* reader;
    dds::ReadCondition* condition;
  };
  dds::WaitSet waitset_;
  std::vector<Entry> entries_;
  dds::ConditionSeq active_;
};

}  // namespace

std::unique_ptr<WaitSet> FastDdsParticipant::createWaitSet() {
  return std::make_unique<FastDdsWaitSet>();
}

}  // namespace fastdds
}  // namespace grapple::bus
