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
  kRestart,    // the writer started again (new process, same id): another DDS writer under the id
               // (or, without `instance`, seq 0 after last > 0); missed_at_start += seq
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
  // `instance`: the DDS writer the sample came from (bus Reader::lastWriter, non-zero); 0 when
  // unknown. A writer id is one participant's; a new instance under it is that participant
  // restarted, whose seq starts again (its first samples are not re-sends).
  SeqResult observe(const std::string& writer_id, std::uint64_t seq, std::uint64_t instance = 0);
  // A log continued (grapple-logger --append): a writer already logged from first_seq to
  // last_seq (its first_seq counted as missed at start, as observe() counted it), and the
  // samples the log's seq_gaps already count as lost for this topic.
  // The writer's DDS instance is not in the log: the first one seen adopts the entry.
  void resume(const std::string& writer_id, std::uint64_t first_seq, std::uint64_t last_seq) {
    last_[writer_id] = {last_seq, 0};
    missed_at_start_ += first_seq;
  }
  void resumeLost(std::uint64_t lost) { lost_ += lost; }

  std::uint64_t lost() const { return lost_; }
  std::uint64_t missedAtStart() const { return missed_at_start_; }
  std::uint64_t duplicates() const { return duplicates_; }
  std::uint64_t restarts() const { return restarts_; }
  std::uint64_t writers() const { return last_.size(); }

 private:
  struct Last {
    std::uint64_t seq = 0;
    std::uint64_t instance = 0;
  };
  std::map<std::string, Last, std::less<>> last_;
  std::uint64_t lost_ = 0, missed_at_start_ = 0, duplicates_ = 0, restarts_ = 0;
};

}  // namespace grapple::logger_node
