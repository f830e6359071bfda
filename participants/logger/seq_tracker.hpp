// samples_lost from header.seq (messages.hpp: per-writer sequence from 0; gaps = lost samples),
// per (topic, writer_id). Pure, no DDS.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace grapple::logger_node {

enum class SeqVerdict {
  kFirst,      // first sample of this writer; missed_at_start += seq
  kNext,       // seq == last + 1
  kGap,        // seq > last + 1; lost += seq - last - 1
  kRestart,    // seq == 0 after last > 0: the writer started again (new process, same id)
  kDuplicate,  // seq <= last otherwise: a re-send (the plant re-sends step 0 with its seq)
};

struct SeqResult {
  SeqVerdict verdict = SeqVerdict::kFirst;
  std::uint64_t previous = 0;  // last seq before this one (kGap, kRestart, kDuplicate)
  std::uint64_t lost = 0;      // samples missing before this one (kGap)
};

// One per topic.
class SeqTracker {
 public:
  SeqResult observe(const std::string& writer_id, std::uint64_t seq);

  std::uint64_t lost() const { return lost_; }
  std::uint64_t missedAtStart() const { return missed_at_start_; }
  std::uint64_t duplicates() const { return duplicates_; }
  std::uint64_t restarts() const { return restarts_; }
  std::uint64_t writers() const { return last_.size(); }

 private:
  std::map<std::string, std::uint64_t, std::less<>> last_;
  std::uint64_t lost_ = 0, missed_at_start_ = 0, duplicates_ = 0, restarts_ = 0;
};

}  // namespace grapple::logger_node
