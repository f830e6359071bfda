#include "seq_tracker.hpp"

namespace grapple::logger_node {

SeqResult SeqTracker::observe(const std::string& writer_id, std::uint64_t seq) {
  SeqResult r;
  const auto it = last_.find(writer_id);
  if (it == last_.end()) {
    last_.emplace(writer_id, seq);
    missed_at_start_ += seq;
    r.verdict = SeqVerdict::kFirst;
    return r;
  }
  r.previous = it->second;
  if (seq == it->second + 1) {
    r.verdict = SeqVerdict::kNext;
  } else if (seq > it->second + 1) {
    r.verdict = SeqVerdict::kGap;
    r.lost = seq - it->second - 1;
    lost_ += r.lost;
  } else if (seq == 0 && it->second > 0) {
    r.verdict = SeqVerdict::kRestart;
    ++restarts_;
  } else {
    r.verdict = SeqVerdict::kDuplicate;
    ++duplicates_;
    return r;  // keeps `last`
  }
  it->second = seq;
  return r;
}

}  // namespace grapple::logger_node
