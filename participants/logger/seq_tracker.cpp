#include "seq_tracker.hpp"

namespace grapple::logger_node {

SeqResult SeqTracker::observe(const std::string& writer_id, std::uint64_t seq, std::uint64_t instance) {
  SeqResult r;
  const auto it = last_.find(writer_id);
  if (it == last_.end()) {
    last_.emplace(writer_id, Last{seq, instance});
    missed_at_start_ += seq;
    r.verdict = SeqVerdict::kFirst;
    return r;
  }
  Last& last = it->second;
  r.previous = last.seq;
  if (last.instance == 0) last.instance = instance;  // resumed from a log: this is its writer
  if (instance != 0 && instance != last.instance) {
    r.verdict = SeqVerdict::kRestart;
    ++restarts_;
    missed_at_start_ += seq;
    last = {seq, instance};
    return r;
  }
  if (seq == last.seq + 1) {
    r.verdict = SeqVerdict::kNext;
  } else if (seq > last.seq + 1) {
    r.verdict = SeqVerdict::kGap;
    r.lost = seq - last.seq - 1;
    lost_ += r.lost;
  } else if (seq == 0 && last.seq > 0) {
    r.verdict = SeqVerdict::kRestart;
    ++restarts_;
  } else {
    r.verdict = SeqVerdict::kDuplicate;
    ++duplicates_;
    return r;  // keeps `last`
  }
  last.seq = seq;
  return r;
}

}  // namespace grapple::logger_node
