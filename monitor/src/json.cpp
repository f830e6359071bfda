// Message <-> JSON. toJson destructures each struct with a structured binding of exactly its
// member count, so a field added to messages.hpp breaks the build here instead of going
// silently missing from every log.
#include "grapple/monitor/json.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace grapple::monitor {
namespace {

using json = Json;

template <class E, std::size_t N>
std::string_view nameOf(E v, const std::array<std::pair<E, std::string_view>, N>& table) {
  for (const auto& [e, n] : table) {
    if (e == v) return n;
  }
  return "UNKNOWN";  // a value outside the enum (corrupt sample): shown, never thrown
}

template <class E, std::size_t N>
E parseName(std::string_view name, const std::array<std::pair<E, std::string_view>, N>& table,
            std::string_view what) {
  std::string valid;
  for (const auto& [e, n] : table) {
    if (n == name) return e;
    valid += valid.empty() ? "" : ", ";
    valid += n;
  }
  throw IntrospectError("unknown " + std::string(what) + " '" + std::string(name) +
                        "' (valid: " + valid + ")");
}

constexpr std::array<std::pair<msg::ClockMode, std::string_view>, 2> kClockModes{{
    {msg::ClockMode::kLockstep, "LOCKSTEP"}, {msg::ClockMode::kRealtime, "REALTIME"}}};
constexpr std::array<std::pair<msg::CommandMode, std::string_view>, 4> kCommandModes{{
    {msg::CommandMode::kTorque, "TORQUE"},
    {msg::CommandMode::kZero, "ZERO"},
    {msg::CommandMode::kSafe, "SAFE"},
    {msg::CommandMode::kEnd, "END"}}};
constexpr std::array<std::pair<msg::TaskMode, std::string_view>, 2> kTaskModes{{
    {msg::TaskMode::kPosition, "POSITION"}, {msg::TaskMode::kPose, "POSE"}}};
// The phase names from their one table (grapple/mission/phase.hpp).
constexpr std::array<std::pair<msg::Phase, std::string_view>, std::size(mission::kPhases)> phaseTable() {
  std::array<std::pair<msg::Phase, std::string_view>, std::size(mission::kPhases)> t{};
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = {mission::kPhases[i], mission::phaseName(mission::kPhases[i])};
  return t;
}
constexpr auto kPhases = phaseTable();

// ---- reading: strict, every error names the key path -------------------------------------

std::string join(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  return std::string(path) + "." + std::string(key);
}

[[noreturn]] void fail(const std::string& path, const std::string& expected, const json& got) {
  std::string shown = got.dump();
  if (shown.size() > 80) shown = shown.substr(0, 77) + "...";
  throw IntrospectError((path.empty() ? std::string("<root>") : path) + ": expected " + expected +
                        ", got " + shown);
}

void read(const json& j, double& out, const std::string& path) {
  if (j.is_null()) {  // what dump() writes for a non-finite double
    out = std::numeric_limits<double>::quiet_NaN();
  } else if (j.is_number()) {
    out = j.get<double>();
  } else {
    fail(path, "a number", j);
  }
}

template <class U>
void readUnsigned(const json& j, U& out, const std::string& path) {
  if (!j.is_number_integer() || (j.is_number_integer() && !j.is_number_unsigned() &&
                                 j.get<std::int64_t>() < 0)) {
    fail(path, "a non-negative integer", j);
  }
  const std::uint64_t v = j.get<std::uint64_t>();
  if (v > std::numeric_limits<U>::max()) {
    fail(path, "an integer <= " + std::to_string(std::numeric_limits<U>::max()), j);
  }
  out = static_cast<U>(v);
}

void read(const json& j, std::uint64_t& out, const std::string& path) { readUnsigned(j, out, path); }
void read(const json& j, std::uint32_t& out, const std::string& path) { readUnsigned(j, out, path); }
void read(const json& j, std::uint8_t& out, const std::string& path) { readUnsigned(j, out, path); }

void read(const json& j, bool& out, const std::string& path) {
  if (!j.is_boolean()) fail(path, "true or false", j);
  out = j.get<bool>();
}

void read(const json& j, std::string& out, const std::string& path) {
  if (!j.is_string()) fail(path, "a string", j);
  out = j.get<std::string>();
}

template <std::size_t N>
void read(const json& j, std::array<double, N>& out, const std::string& path) {
  if (!j.is_array() || j.size() != N) fail(path, "an array of " + std::to_string(N) + " numbers", j);
  for (std::size_t i = 0; i < N; ++i) read(j[i], out[i], path + "." + std::to_string(i));
}

template <class E>
void read(const json& j, std::vector<E>& out, const std::string& path) {
  if (!j.is_array()) fail(path, "an array", j);
  out.resize(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) read(j[i], out[i], path + "." + std::to_string(i));
}

template <class E, E (*Parse)(std::string_view)>
void readEnum(const json& j, E& out, const std::string& path) {
  if (!j.is_string()) fail(path, "an enum name (string)", j);
  try {
    out = Parse(j.get_ref<const std::string&>());
  } catch (const IntrospectError& e) {
    throw IntrospectError(path + ": " + e.what());
  }
}
void read(const json& j, msg::ClockMode& out, const std::string& path) {
  readEnum<msg::ClockMode, parseClockMode>(j, out, path);
}
void read(const json& j, msg::CommandMode& out, const std::string& path) {
  readEnum<msg::CommandMode, parseCommandMode>(j, out, path);
}
void read(const json& j, msg::TaskMode& out, const std::string& path) {
  readEnum<msg::TaskMode, parseTaskMode>(j, out, path);
}
void read(const json& j, msg::Phase& out, const std::string& path) {
  readEnum<msg::Phase, parsePhase>(j, out, path);
}

// Nested message structs go through the public fromJson overloads.
template <class T>
auto read(const json& j, T& out, const std::string& path) -> decltype(fromJson(j, out, path)) {
  fromJson(j, out, path);
}

// Reads the keys of one object and rejects missing and extra ones.
class Fields {
 public:
  Fields(const json& j, std::string_view path) : j_(j), path_(path) {
    if (!j.is_object()) fail(path_, "an object", j);
  }
  template <class T>
  Fields& operator()(const char* key, T& out) {
    const auto it = j_.find(key);
    const std::string p = join(path_, key);
    if (it == j_.end()) throw IntrospectError(p + ": missing");
    read(*it, out, p);
    seen_.insert(key);
    return *this;
  }
  // Call last: an unknown key is an error (a newer writer or a typo must not pass silently).
  void done() const {
    for (const auto& [k, v] : j_.items()) {
      if (seen_.count(k) == 0) throw IntrospectError(join(path_, k) + ": unknown key");
    }
  }

 private:
  const json& j_;
  std::string path_;
  std::set<std::string> seen_;
};

// ---- writing ------------------------------------------------------------------------------

json arr(const msg::Vec3& v) { return json::array({v[0], v[1], v[2]}); }
json arr(const msg::Quat& v) { return json::array({v[0], v[1], v[2], v[3]}); }
json arr(const std::vector<double>& v) { return json(v); }
json arr(const std::vector<std::uint8_t>& v) {
  json a = json::array();
  for (std::uint8_t x : v) a.push_back(static_cast<unsigned>(x));
  return a;
}

}  // namespace

std::string_view toName(msg::ClockMode v) { return nameOf(v, kClockModes); }
std::string_view toName(msg::CommandMode v) { return nameOf(v, kCommandModes); }
std::string_view toName(msg::TaskMode v) { return nameOf(v, kTaskModes); }
std::string_view toName(msg::Phase v) { return nameOf(v, kPhases); }
msg::ClockMode parseClockMode(std::string_view n) { return parseName(n, kClockModes, "clock mode"); }
msg::CommandMode parseCommandMode(std::string_view n) {
  return parseName(n, kCommandModes, "command mode");
}
msg::TaskMode parseTaskMode(std::string_view n) { return parseName(n, kTaskModes, "task mode"); }
msg::Phase parsePhase(std::string_view n) { return parseName(n, kPhases, "phase"); }

json toJson(const msg::Header& v) {
  const auto& [step, sim_time_s, writer_id, seq] = v;
  return {{"step", step}, {"sim_time_s", sim_time_s}, {"writer_id", writer_id}, {"seq", seq}};
}

json toJson(const msg::Pose& v) {
  const auto& [position_m, orientation] = v;
  return {{"position_m", arr(position_m)}, {"orientation", arr(orientation)}};
}

json toJson(const msg::Twist& v) {
  const auto& [linear_m_s, angular_rad_s] = v;
  return {{"linear_m_s", arr(linear_m_s)}, {"angular_rad_s", arr(angular_rad_s)}};
}

json toJson(const msg::Clock& v) {
  const auto& [header, dt_s, mode, realtime_factor, wall_time_s] = v;
  return {{"header", toJson(header)},
          {"dt_s", dt_s},
          {"mode", toName(mode)},
          {"realtime_factor", realtime_factor},
          {"wall_time_s", wall_time_s}};
}

json toJson(const msg::RobotState& v) {
  const auto& [header, base_pose_I, base_twist_I, q_rad, qd_rad_s, tau_applied_Nm, at_limit,
               ee_pose_I, ee_twist_I, system_com_I_m, linear_momentum_I_Ns,
               angular_momentum_I_Nms] = v;
  return {{"header", toJson(header)},
          {"base_pose_I", toJson(base_pose_I)},
          {"base_twist_I", toJson(base_twist_I)},
          {"q_rad", arr(q_rad)},
          {"qd_rad_s", arr(qd_rad_s)},
          {"tau_applied_Nm", arr(tau_applied_Nm)},
          {"at_limit", arr(at_limit)},
          {"ee_pose_I", toJson(ee_pose_I)},
          {"ee_twist_I", toJson(ee_twist_I)},
          {"system_com_I_m", arr(system_com_I_m)},
          {"linear_momentum_I_Ns", arr(linear_momentum_I_Ns)},
          {"angular_momentum_I_Nms", arr(angular_momentum_I_Nms)}};
}

json toJson(const msg::TargetState& v) {
  const auto& [header, pose_I, twist_I, grasp_pose_I, grasp_twist_I, euler_torque_T_Nm, latched] =
      v;
  return {{"header", toJson(header)},
          {"pose_I", toJson(pose_I)},
          {"twist_I", toJson(twist_I)},
          {"grasp_pose_I", toJson(grasp_pose_I)},
          {"grasp_twist_I", toJson(grasp_twist_I)},
          {"euler_torque_T_Nm", arr(euler_torque_T_Nm)},
          {"latched", latched}};
}

json toJson(const msg::ActuatorCommand& v) {
  const auto& [header, mode, base_force_I_N, base_torque_I_Nm, joint_torque_Nm, capture_plan_id,
               detumble_plan_id] = v;
  return {{"header", toJson(header)},
          {"mode", toName(mode)},
          {"base_force_I_N", arr(base_force_I_N)},
          {"base_torque_I_Nm", arr(base_torque_I_Nm)},
          {"joint_torque_Nm", arr(joint_torque_Nm)},
          {"capture_plan_id", capture_plan_id},
          {"detumble_plan_id", detumble_plan_id}};
}

json toJson(const msg::ContactEvent& v) {
  const auto& [header, contact_id, in_contact, penetration_m, penetration_rate_m_s, normal_I,
               point_I_m, force_N, peak_force_N, impulse_N_s, onset_velocity_m_s, duration_s] = v;
  return {{"header", toJson(header)},
          {"contact_id", contact_id},
          {"in_contact", in_contact},
          {"penetration_m", penetration_m},
          {"penetration_rate_m_s", penetration_rate_m_s},
          {"normal_I", arr(normal_I)},
          {"point_I_m", arr(point_I_m)},
          {"force_N", force_N},
          {"peak_force_N", peak_force_N},
          {"impulse_N_s", impulse_N_s},
          {"onset_velocity_m_s", onset_velocity_m_s},
          {"duration_s", duration_s}};
}

json toJson(const msg::StepState& v) {
  const auto& [header, step_clock, robot, target] = v;
  return {{"header", toJson(header)}, {"step_clock", toJson(step_clock)}, {"robot", toJson(robot)}, {"target", toJson(target)}};
}

json toJson(const msg::ContactTrace& v) {
  const auto& [header, contact_id, start_time_s, end_time_s, onset_velocity_m_s, lambda,
               ended_by_latch, truncated, t_s, penetration_m, penetration_rate_m_s, force_N] = v;
  return {{"header", toJson(header)},
          {"contact_id", contact_id},
          {"start_time_s", start_time_s},
          {"end_time_s", end_time_s},
          {"onset_velocity_m_s", onset_velocity_m_s},
          {"lambda", lambda},
          {"ended_by_latch", ended_by_latch},
          {"truncated", truncated},
          {"t_s", arr(t_s)},
          {"penetration_m", arr(penetration_m)},
          {"penetration_rate_m_s", arr(penetration_rate_m_s)},
          {"force_N", arr(force_N)}};
}

json toJson(const msg::CaptureEvent& v) {
  const auto& [header, capture_id, capture_time_s, robot, target, grasp_in_ee] = v;
  return {{"header", toJson(header)},
          {"capture_id", capture_id},
          {"capture_time_s", capture_time_s},
          {"robot", toJson(robot)},
          {"target", toJson(target)},
          {"grasp_in_ee", toJson(grasp_in_ee)}};
}

json toJson(const msg::CapturePlan& v) {
  const auto& [header, plan_id, task, gain, joint_count, t_s, q_rad, qd_rad_s, qdd_rad_s2,
               capture_time_s, capture_q_rad, capture_grasp_pose_I, predicted_iem_kg,
               predicted_fmax_N, baseline_capture_q_rad, baseline_iem_kg, baseline_fmax_N,
               predicted_contact_velocity_m_s] = v;
  return {{"header", toJson(header)},
          {"plan_id", plan_id},
          {"task", toName(task)},
          {"gain", gain},
          {"joint_count", joint_count},
          {"t_s", arr(t_s)},
          {"q_rad", arr(q_rad)},
          {"qd_rad_s", arr(qd_rad_s)},
          {"qdd_rad_s2", arr(qdd_rad_s2)},
          {"capture_time_s", capture_time_s},
          {"capture_q_rad", arr(capture_q_rad)},
          {"capture_grasp_pose_I", toJson(capture_grasp_pose_I)},
          {"predicted_iem_kg", predicted_iem_kg},
          {"predicted_fmax_N", predicted_fmax_N},
          {"baseline_capture_q_rad", arr(baseline_capture_q_rad)},
          {"baseline_iem_kg", baseline_iem_kg},
          {"baseline_fmax_N", baseline_fmax_N},
          {"predicted_contact_velocity_m_s", predicted_contact_velocity_m_s}};
}

json toJson(const msg::DetumblePlan& v) {
  const auto& [header, plan_id, capture_id, degree, control_points_rad, phi_f_rad, T_s,
               start_time_s, cost, iterations, converged_iteration, solve_time_s, rejected_reason] = v;
  return {{"header", toJson(header)},
          {"plan_id", plan_id},
          {"capture_id", capture_id},
          {"degree", degree},
          {"control_points_rad", arr(control_points_rad)},
          {"phi_f_rad", arr(phi_f_rad)},
          {"T_s", T_s},
          {"start_time_s", start_time_s},
          {"cost", cost},
          {"iterations", iterations},
          {"converged_iteration", converged_iteration},
          {"solve_time_s", solve_time_s},
          {"rejected_reason", rejected_reason}};
}

json toJson(const msg::MissionStatus& v) {
  const auto& [header, phase, reason, target_rate_rad_s, base_rate_rad_s] = v;
  return {{"header", toJson(header)},
          {"phase", toName(phase)},
          {"reason", reason},
          {"target_rate_rad_s", target_rate_rad_s},
          {"base_rate_rad_s", base_rate_rad_s}};
}

void fromJson(const json& j, msg::Header& o, std::string_view path) {
  Fields(j, path)("step", o.step)("sim_time_s", o.sim_time_s)("writer_id", o.writer_id)(
      "seq", o.seq).done();
}

void fromJson(const json& j, msg::Pose& o, std::string_view path) {
  Fields(j, path)("position_m", o.position_m)("orientation", o.orientation).done();
}

void fromJson(const json& j, msg::Twist& o, std::string_view path) {
  Fields(j, path)("linear_m_s", o.linear_m_s)("angular_rad_s", o.angular_rad_s).done();
}

void fromJson(const json& j, msg::Clock& o, std::string_view path) {
  Fields(j, path)("header", o.header)("dt_s", o.dt_s)("mode", o.mode)(
      "realtime_factor", o.realtime_factor)("wall_time_s", o.wall_time_s).done();
}

void fromJson(const json& j, msg::RobotState& o, std::string_view path) {
  Fields(j, path)("header", o.header)("base_pose_I", o.base_pose_I)("base_twist_I", o.base_twist_I)(
      "q_rad", o.q_rad)("qd_rad_s", o.qd_rad_s)("tau_applied_Nm", o.tau_applied_Nm)(
      "at_limit", o.at_limit)("ee_pose_I", o.ee_pose_I)("ee_twist_I", o.ee_twist_I)(
      "system_com_I_m", o.system_com_I_m)("linear_momentum_I_Ns", o.linear_momentum_I_Ns)(
      "angular_momentum_I_Nms", o.angular_momentum_I_Nms).done();
}

void fromJson(const json& j, msg::TargetState& o, std::string_view path) {
  Fields(j, path)("header", o.header)("pose_I", o.pose_I)("twist_I", o.twist_I)(
      "grasp_pose_I", o.grasp_pose_I)("grasp_twist_I", o.grasp_twist_I)(
      "euler_torque_T_Nm", o.euler_torque_T_Nm)("latched", o.latched).done();
}

void fromJson(const json& j, msg::ActuatorCommand& o, std::string_view path) {
  Fields(j, path)("header", o.header)("mode", o.mode)("base_force_I_N", o.base_force_I_N)(
      "base_torque_I_Nm", o.base_torque_I_Nm)("joint_torque_Nm", o.joint_torque_Nm)(
      "capture_plan_id", o.capture_plan_id)("detumble_plan_id", o.detumble_plan_id).done();
}

void fromJson(const json& j, msg::ContactEvent& o, std::string_view path) {
  Fields(j, path)("header", o.header)("contact_id", o.contact_id)("in_contact", o.in_contact)(
      "penetration_m", o.penetration_m)("penetration_rate_m_s", o.penetration_rate_m_s)(
      "normal_I", o.normal_I)("point_I_m", o.point_I_m)("force_N", o.force_N)(
      "peak_force_N", o.peak_force_N)("impulse_N_s", o.impulse_N_s)(
      "onset_velocity_m_s", o.onset_velocity_m_s)("duration_s", o.duration_s).done();
}

void fromJson(const json& j, msg::StepState& o, std::string_view path) {
  Fields(j, path)("header", o.header)("step_clock", o.step_clock)("robot", o.robot)("target", o.target).done();
}

void fromJson(const json& j, msg::ContactTrace& o, std::string_view path) {
  Fields(j, path)("header", o.header)("contact_id", o.contact_id)("start_time_s", o.start_time_s)(
      "end_time_s", o.end_time_s)("onset_velocity_m_s", o.onset_velocity_m_s)("lambda", o.lambda)(
      "ended_by_latch", o.ended_by_latch)("truncated", o.truncated)("t_s", o.t_s)(
      "penetration_m", o.penetration_m)("penetration_rate_m_s", o.penetration_rate_m_s)(
      "force_N", o.force_N).done();
}

void fromJson(const json& j, msg::CaptureEvent& o, std::string_view path) {
  Fields(j, path)("header", o.header)("capture_id", o.capture_id)(
      "capture_time_s", o.capture_time_s)("robot", o.robot)("target", o.target)(
      "grasp_in_ee", o.grasp_in_ee).done();
}

void fromJson(const json& j, msg::CapturePlan& o, std::string_view path) {
  Fields(j, path)("header", o.header)("plan_id", o.plan_id)("task", o.task)("gain", o.gain)(
      "joint_count", o.joint_count)("t_s", o.t_s)("q_rad", o.q_rad)("qd_rad_s", o.qd_rad_s)(
      "qdd_rad_s2", o.qdd_rad_s2)("capture_time_s", o.capture_time_s)(
      "capture_q_rad", o.capture_q_rad)("capture_grasp_pose_I", o.capture_grasp_pose_I)(
      "predicted_iem_kg", o.predicted_iem_kg)("predicted_fmax_N", o.predicted_fmax_N)(
      "baseline_capture_q_rad", o.baseline_capture_q_rad)("baseline_iem_kg", o.baseline_iem_kg)(
      "baseline_fmax_N", o.baseline_fmax_N)(
      "predicted_contact_velocity_m_s", o.predicted_contact_velocity_m_s).done();
}

void fromJson(const json& j, msg::DetumblePlan& o, std::string_view path) {
  Fields(j, path)("header", o.header)("plan_id", o.plan_id)("capture_id", o.capture_id)(
      "degree", o.degree)("control_points_rad", o.control_points_rad)("phi_f_rad", o.phi_f_rad)(
      "T_s", o.T_s)("start_time_s", o.start_time_s)("cost", o.cost)("iterations", o.iterations)(
      "converged_iteration", o.converged_iteration)("solve_time_s", o.solve_time_s)(
      "rejected_reason", o.rejected_reason).done();
}

void fromJson(const json& j, msg::MissionStatus& o, std::string_view path) {
  Fields(j, path)("header", o.header)("phase", o.phase)("reason", o.reason)(
      "target_rate_rad_s", o.target_rate_rad_s)("base_rate_rad_s", o.base_rate_rad_s).done();
}

}  // namespace grapple::monitor
