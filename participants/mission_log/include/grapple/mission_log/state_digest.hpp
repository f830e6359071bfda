// The plant's state digest (summary key state_digest): FNV-1a 64 over every robot and target
// state it publishes, header included, in step order (robot, then target). The plant computes
// it as it publishes; stateDigestOfLog recomputes it from a log's rows, so a log can be checked
// against the run that wrote it (grapple-analyze report, the replay test).
#pragma once

#include <cstdint>
#include <string>

#include "grapple/bus/messages.hpp"
#include "grapple/mission_log/log_file.hpp"

namespace grapple::mission_log {

class StateDigest {
 public:
  void addBytes(const void* data, std::size_t n);
  void add(double v) { addBytes(&v, sizeof v); }
  void add(std::uint64_t v) { addBytes(&v, sizeof v); }
  void add(const msg::RobotState& s);
  void add(const msg::TargetState& s);
  std::uint64_t value() const { return h_; }
  std::string hex() const;

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;  // FNV-1a 64 offset basis
};

// The digest of the plant's states in the log ("" when it holds none): per step, the robot
// then the target state, each once (the plant re-sends step 0 with the same seq until the first
// command arrives). Throws LogFileError.
std::string stateDigestOfLog(const LogFile& log);

}  // namespace grapple::mission_log
