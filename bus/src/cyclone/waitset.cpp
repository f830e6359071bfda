// Cyclone wait-set: one dds_waitset, one read condition (any sample state) per attached reader,
// the reader's index as the attach argument.
#include <array>
#include <vector>

#include <fmt/format.h>

#include "cyclone.hpp"
#include "../backend.hpp"

namespace grapple::bus {
namespace cyclone {
namespace {

class CycloneWaitSet final : public WaitSet {
 public:
  explicit CycloneWaitSet(dds_entity_t participant)
      : waitset_(check(dds_create_waitset(participant), "creating waitset")) {}

  ~CycloneWaitSet() override {
    dds_delete(waitset_);  // detaches the conditions
    for (const Entry& e : entries_) dds_delete(e.condition);
  }
  CycloneWaitSet(const CycloneWaitSet&) = delete;
  CycloneWaitSet& operator=(const CycloneWaitSet&) = delete;

  int attach(ReaderBase& reader) override {
    auto* r = dynamic_cast<WaitableReader*>(&reader);
    bool attached = false;
    for (const Entry& e : entries_) attached = attached || e.reader == r;
    detail::checkAttach("cyclonedds", reader, r != nullptr, attached, size());
    const int index = size();
    const dds_entity_t condition =
        check(dds_create_readcondition(r->readerHandle(), DDS_ANY_STATE),
              reader.describe() + ": read condition");
    const dds_return_t rc = dds_waitset_attach(waitset_, condition, static_cast<dds_attach_t>(index));
    if (rc < 0) {
      dds_delete(condition);
      check(rc, reader.describe() + ": attaching to waitset");
    }
    entries_.push_back({r, condition});
    return index;
  }

  int size() const override { return static_cast<int>(entries_.size()); }

  ReadySet waitUntil(Clock::time_point deadline) override {
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now());
      const dds_duration_t timeout = left.count() < 0 ? 0 : left.count();
      const dds_return_t n = check(dds_waitset_wait(waitset_, triggered_.data(),
                                                    triggered_.size(), timeout),
                                   "cyclonedds wait-set: wait");
      ReadySet ready;
      for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(triggered_.size()); ++i) {
        const int index = static_cast<int>(triggered_[static_cast<std::size_t>(i)]);
        // The condition also holds for an instance-state change alone: not a sample.
        if (entries_[static_cast<std::size_t>(index)].reader->hasSample()) ready.insert(index);
      }
      if (!ready.empty() || Clock::now() >= deadline) return ready;
    }
  }

 private:
  struct Entry {
    WaitableReader* reader;
    dds_entity_t condition;
  };
  dds_entity_t waitset_;
  std::vector<Entry> entries_;
  std::array<dds_attach_t, kMaxReaders> triggered_{};
};

}  // namespace

std::unique_ptr<WaitSet> CycloneParticipant::createWaitSet() {
  return std::make_unique<CycloneWaitSet>(participant_);
}

}  // namespace cyclone
}  // namespace grapple::bus
