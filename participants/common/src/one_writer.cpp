#include "grapple/participant/one_writer.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <utility>

namespace grapple::participant {

OneWriter::OneWriter(std::string topic, std::string what, std::string who, std::string role, bool strict)
    : topic_(std::move(topic)), what_(std::move(what)), who_(std::move(who)), role_(std::move(role)), strict_(strict) {}

OneWriter::Verdict OneWriter::refuse(std::uint64_t writer, int matched, std::string_view claimed,
                                     std::string_view why) {
  Verdict v;
  ++refused_;
  v.accept = false;
  if (strangers_.insert(writer).second) {
    v.error = true;
    v.note = fmt::format("refused {} from a writer of {} that {} (it calls itself '{}'; {} writers matched): {} "
                         "takes them from its run's one {} only",
                         what_, topic_, why, claimed, matched, who_, role_);
  }
  return v;
}

OneWriter::Verdict OneWriter::judge(std::uint64_t writer, int matched, std::string_view claimed,
                                    const std::function<WriterIdentity()>& identity) {
  Verdict v;
  if (writer == bound_) return v;
  if (strangers_.count(writer) != 0) return refuse(writer, matched, claimed, "");
  const WriterIdentity id = identity ? identity() : WriterIdentity::kUnknown;
  const bool is_role = id == WriterIdentity::kRole;
  if (strict_ && !is_role) {
    return refuse(writer, matched, claimed,
                  id == WriterIdentity::kOther ? "is another participant's" : "does not announce itself");
  }
  // The role's own writer displaces a bound one that is not (lenient: a stranger came first).
  const bool displace = is_role && bound_ != 0 && !bound_is_role_;
  if (bound_ == 0 || matched <= 1 || displace) {
    if (bound_ != 0)
      v.note = fmt::format("{} now from another writer of {} ('{}'): {}", what_, topic_, claimed,
                           displace ? "the run's " + role_ + ", not the writer taken before" : "the previous one has left");
    bound_ = writer;
    bound_is_role_ = is_role;
    return v;
  }
  // A second writer of the role while the bound one is still matched: the role's participant
  // restarted and its old incarnation has not left yet (a killed one leaves its peers after the
  // DDS lease, bus.hpp kParticipantLeaseS). Refused for now and judged again at its next sample,
  // so it binds once the old one has left; counted, and reported once.
  if (strict_ && is_role) {
    ++refused_;
    v.accept = false;
    if (waiting_.insert(writer).second)
      v.note = fmt::format("{} from a second writer of {} of the run's {} ('{}', {} writers matched): refused until "
                           "the bound one has left (a restarted {}?)",
                           what_, topic_, role_, claimed, matched, role_);
    return v;
  }
  return refuse(writer, matched, claimed, "is a second one");
}

std::function<void(bool, const std::string&)> stderrReport(std::string program) {
  return [program = std::move(program)](bool error, const std::string& line) {
    std::fprintf(stderr, "%s: %s%s\n", program.c_str(), error ? "error: " : "", line.c_str());
  };
}

WriterIdentity writerIdentity(bus::Participant& p, const std::string& writer_participant, std::string_view role) {
  if (writer_participant.empty()) return WriterIdentity::kUnknown;
  for (const bus::ParticipantInfo& info : p.discoverParticipants(std::chrono::milliseconds(0))) {
    if (info.guid != writer_participant) continue;
    if (!info.announcement) return WriterIdentity::kUnknown;
    return info.announcement->name == role && info.announcement->run_id == p.options().run_id ? WriterIdentity::kRole
                                                                                              : WriterIdentity::kOther;
  }
  return WriterIdentity::kUnknown;
}

}  // namespace grapple::participant
