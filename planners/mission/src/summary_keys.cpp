#include "grapple/mission/summary_keys.hpp"

#include <cstdio>

namespace grapple::mission {
namespace {
template <class T>
nlohmann::json opt(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

void addMeasuredKeys(const Observations& ob, const scenario::Scenario& sc, nlohmann::ordered_json& j) {
  j["capture_time_s"] = opt(ob.capture_time_s);
  j["predicted_iem_kg"] = opt(ob.predicted_iem_kg);
  j["predicted_fmax_n"] = opt(ob.predicted_fmax_n);
  j["max_contact_force_n"] = opt(sc.capture.max_contact_force_n);  // the scenario's limit (issue 15), null: none
  j["measured_fmax_n"] = opt(ob.measured_fmax_n);
  j["contact_duration_s"] = opt(ob.contact_duration_s);
  j["contact_time_s"] = opt(ob.contact_time_s);
  j["predicted_contact_time_s"] = opt(ob.predicted_contact_time_s);
  j["contact_onset_velocity_m_s"] = opt(ob.contact_onset_velocity_m_s);
  j["predicted_contact_velocity_m_s"] = opt(ob.predicted_contact_velocity_m_s);
  j["fmax_error"] = ob.measured_fmax_n && ob.predicted_fmax_n && *ob.predicted_fmax_n > 0
                        ? nlohmann::json(*ob.measured_fmax_n / *ob.predicted_fmax_n - 1.0)
                        : nlohmann::json(nullptr);
  j["detumble_T_s"] = opt(ob.detumble_T_s);
  j["detumble_time_s"] = (ob.capture_time_s && ob.stabilized_time_s)
                             ? nlohmann::json(*ob.stabilized_time_s - *ob.capture_time_s)
                             : nlohmann::json(nullptr);
  // Measured from the plant's states in the log (null without one); tracking against the
  // path the detumbler published (the controller's own figures are in its summary line).
  const auto measured = [&](const auto& v) { return ob.states_measured ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["max_abs_ee_torque_nm"] = measured(ob.max_abs_ee_torque_nm);
  j["latch_peak_ee_torque_nm"] = measured(ob.latch_peak_ee_torque_nm);
  j["max_base_rate_rad_s"] = measured(ob.max_base_rate_rad_s);
  j["max_base_rate_settled_rad_s"] = measured(ob.max_base_rate_settled_rad_s);
  j["max_ee_pos_err_m"] = measured(ob.max_ee_pos_err_m);
  j["max_ee_att_err"] = measured(ob.max_ee_att_err);
  j["final_target_rate_rad_s"] = measured(ob.final_target_rate_rad_s);
  j["max_approach_joint_torque_nm"] = measured(ob.max_approach_joint_torque_nm);
  j["states_measured"] = ob.states_measured ? nlohmann::json(ob.robot_states + ob.target_states) : nlohmann::json(nullptr);
}

std::pair<std::string, std::string> outcomeOf(const Observations& ob) {
  if (ob.plant_safe) return {"SAFE", ob.plant_safe_reason};
  if (ob.terminal) return {phaseName(ob.phase), ob.phase_reason};
  return {"TIMEOUT", "the plant reached the end of the run without a terminal phase from the controller"};
}

bool succeeded(const std::string& outcome, const scenario::Scenario& sc) {
  return outcome == "STABILIZED" || (outcome == "CAPTURED" && !sc.has_detumble);
}

void printSummary(const nlohmann::ordered_json& j, bool json) {
  if (json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    for (auto it = j.begin(); it != j.end(); ++it)
      std::printf("%-24s %s\n", it.key().c_str(),
                  it.value().is_string() ? it.value().get<std::string>().c_str() : it.value().dump().c_str());
  }
  std::fflush(stdout);
}

}  // namespace grapple::mission
