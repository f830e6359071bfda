// The one writer a participant takes a topic's samples from (docs/distributed.md "Runs that
// never mix"): the run has one participant of each role, so a second writer of, say, the plant's
// states in the same run is a stranger (a second launch with the same run id, a test tool, a
// peer that guessed the run id) and its samples are refused. The writer is the middleware's id
// (bus Reader::lastWriter), not header.writer_id, which anyone sets; who owns it, by the
// announcement of its participant (bus Announcement).
//
// Strict (the participants of a grapple-launch mission, --strict-writers): only a writer whose
// participant announces the role in this run is taken; the first one binds. Lenient (a
// participant run by hand against a user's own tools): the first writer binds whoever it is,
// and a writer announced as the role displaces a bound one that is not. Either way a bound writer
// is replaced only when it has left and the new one is the only writer matched (the role's
// participant restarted); every refused writer is reported once and its samples counted.
// Strict, a second writer of the role is refused while the bound one is matched and judged again
// at each sample: it binds once the old one has left (a killed participant leaves after the DDS
// lease); a writer refused as another participant's or unannounced stays refused.
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <string_view>

#include "grapple/bus/bus.hpp"

namespace grapple::participant {

// Who owns a writer, as discovery tells: the run's participant of the role, another announced
// participant, or unknown (not announced: not grapple's).
enum class WriterIdentity { kUnknown, kRole, kOther };

class OneWriter {
 public:
  // topic: "grapple/step_state"; what: "states"; who: "the controller"; role: "plant".
  OneWriter(std::string topic, std::string what, std::string who, std::string role, bool strict);

  struct Verdict {
    bool accept = true;
    std::string note;  // a line to report: a writer refused (error), a rebind (warning)
    bool error = false;
  };
  // For the sample just taken: `writer` = reader.lastWriter(), `matched` = reader.matchedWriters(),
  // `claimed` = its header.writer_id (for the message only); `identity` is asked only for a writer
  // not bound yet (writerIdentity below). [allocates only for a note]
  Verdict judge(std::uint64_t writer, int matched, std::string_view claimed,
                const std::function<WriterIdentity()>& identity);

  // judge() for the sample `reader` (a bus::Reader<T>) just took from `p`'s bus, the identity from
  // p's discovery; a note goes to `report(error, line)`. Returns whether to take the sample.
  template <class Reader>
  bool accept(bus::Participant& p, const Reader& reader, std::string_view claimed,
              const std::function<void(bool error, const std::string& line)>& report);

  std::uint64_t refused() const { return refused_; }
  const std::string& role() const { return role_; }

 private:
  Verdict refuse(std::uint64_t writer, int matched, std::string_view claimed, std::string_view why);

  std::string topic_, what_, who_, role_;
  bool strict_;
  std::uint64_t bound_ = 0;
  bool bound_is_role_ = false;
  std::uint64_t refused_ = 0;
  std::set<std::uint64_t> strangers_;
  std::set<std::uint64_t> waiting_;  // strict: the role's second writers, reported once
};

// The identity of the participant owning a writer (hex GUID prefix, bus
// Reader::lastWriterParticipant) as announced on `p`'s domain, judged against `role` in p's run.
// [allocates]
WriterIdentity writerIdentity(bus::Participant& p, const std::string& writer_participant, std::string_view role);

// A report for OneWriter::accept: "<program>: [error: ]<line>" on stderr.
std::function<void(bool, const std::string&)> stderrReport(std::string program);

template <class Reader>
bool OneWriter::accept(bus::Participant& p, const Reader& reader, std::string_view claimed,
                       const std::function<void(bool error, const std::string& line)>& report) {
  const Verdict v = judge(reader.lastWriter(), reader.matchedWriters(), claimed,
                          [&] { return writerIdentity(p, reader.lastWriterParticipant(), role_); });
  if (!v.note.empty()) report(v.error, v.note);
  return v.accept;
}

}  // namespace grapple::participant
