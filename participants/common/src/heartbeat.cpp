#include "grapple/participant/heartbeat.hpp"

#include <unistd.h>

#include <array>
#include <exception>

namespace grapple::participant {

Heartbeat::Heartbeat(bus::Participant& participant, std::string name, double period_s)
    : w_(participant.createWriter(bus::kHeartbeat)),
      period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(period_s))) {
  sample_.name = std::move(name);
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) == 0) sample_.host = host.data();
  sample_.pid = static_cast<std::uint32_t>(getpid());
  sample_.period_s = period_s;
  // No beat yet: the first comes from the loop's first beat(), so the waits of a start-up
  // (discovery, peers on other hosts) are not judged as silence.
}

Heartbeat::~Heartbeat() {
  if (sample_.beat == 0) return;  // never beat: nobody judges it
  try {
    send(true);
  } catch (const std::exception&) {
    // A bus that is going down takes the last beat with it; the reader's timeout remains.
  }
}

void Heartbeat::send(bool leaving) {
  ++sample_.beat;
  sample_.leaving = leaving;
  w_->publish(sample_, step_, sim_time_s_);
  next_ = std::chrono::steady_clock::now() + period_;
}

}  // namespace grapple::participant
