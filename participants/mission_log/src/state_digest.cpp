#include "grapple/mission_log/state_digest.hpp"

#include <cstdio>
#include <map>
#include <optional>

#include "grapple/bus/topics.hpp"
#include "grapple/monitor/json.hpp"

namespace grapple::mission_log {
namespace {

void add(StateDigest& d, const msg::Vec3& v) {
  for (double x : v) d.add(x);
}
void add(StateDigest& d, const msg::Pose& p) {
  add(d, p.position_m);
  for (double x : p.orientation) d.add(x);
}
void add(StateDigest& d, const msg::Twist& t) {
  add(d, t.linear_m_s);
  add(d, t.angular_rad_s);
}
void add(StateDigest& d, const msg::Header& h) {
  d.add(h.step);
  d.add(h.sim_time_s);
  d.addBytes(h.writer_id.data(), h.writer_id.size());
  d.add(h.seq);
}

}  // namespace

void StateDigest::addBytes(const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h_ ^= p[i];
    h_ *= 0x100000001b3ULL;  // FNV-1a 64 prime
  }
}

std::string StateDigest::hex() const {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
  return buf;
}

void StateDigest::add(const msg::RobotState& s) {
  mission_log::add(*this, s.header);
  mission_log::add(*this, s.base_pose_I);
  mission_log::add(*this, s.base_twist_I);
  for (double x : s.q_rad) add(x);
  for (double x : s.qd_rad_s) add(x);
  for (double x : s.tau_applied_Nm) add(x);
  addBytes(s.at_limit.data(), s.at_limit.size());
  mission_log::add(*this, s.ee_pose_I);
  mission_log::add(*this, s.ee_twist_I);
  mission_log::add(*this, s.system_com_I_m);
  mission_log::add(*this, s.linear_momentum_I_Ns);
  mission_log::add(*this, s.angular_momentum_I_Nms);
}

void StateDigest::add(const msg::TargetState& s) {
  mission_log::add(*this, s.header);
  mission_log::add(*this, s.pose_I);
  mission_log::add(*this, s.twist_I);
  mission_log::add(*this, s.grasp_pose_I);
  mission_log::add(*this, s.grasp_twist_I);
  mission_log::add(*this, s.euler_torque_T_Nm);
  const std::uint8_t latched = s.latched ? 1 : 0;
  addBytes(&latched, 1);
}

std::string stateDigestOfLog(const LogFile& log) {
  // Arrival order across the two topics is not the plant's order: collect per step.
  std::map<std::uint64_t, std::pair<std::optional<msg::RobotState>, std::optional<msg::TargetState>>> steps;
  const std::string robot_topic(bus::kRobotState.name), target_topic(bus::kTargetState.name);
  log.forEachSample({bus::kRobotState.name, bus::kTargetState.name}, [&](const SampleRow& row) {
    if (row.writer_id != "plant") return;
    auto& slot = steps[row.step];
    const monitor::Json j = monitor::Json::parse(row.payload);
    if (row.topic == bus::kRobotState.name) {
      if (slot.first) return;  // a re-send of the same state
      slot.first.emplace();
      monitor::fromJson(j, *slot.first, robot_topic);
    } else {
      if (slot.second) return;
      slot.second.emplace();
      monitor::fromJson(j, *slot.second, target_topic);
    }
  });
  if (steps.empty()) return "";
  StateDigest d;
  for (const auto& [step, s] : steps) {
    if (s.first) d.add(*s.first);
    if (s.second) d.add(*s.second);
  }
  return d.hex();
}

}  // namespace grapple::mission_log
