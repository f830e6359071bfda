#include "impact_flags.hpp"

#include <fmt/core.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace grapple::analyze {

std::vector<double> parseNumberList(const std::string& text, const char* flag) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string field = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    const bool blank_tail = end && std::string(end).find_first_not_of(" \t") == std::string::npos;
    if (field.find_first_not_of(" \t") == std::string::npos || !blank_tail || !std::isfinite(v)) {
      throw std::invalid_argument(std::string(flag) + ": '" + field + "' is not a number (in '" + text + "')");
    }
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void ImpactFlags::add(CLI::App* cmd, bool law_shape) {
  cmd->add_option("--scenario", scenario, "Scenario YAML file")->required();
  cmd->add_option("--joints-deg", joints_deg, "Joint angles in degrees, comma separated")->required();
  model_opt = cmd->add_option("--model", model, "Damping model (default: the scenario's): " +
                                                    contact::dampingModelNames());
  restitution_opt = cmd->add_option("--restitution", restitution, "Coefficient of restitution c_r in (0, 1]");
  if (law_shape) {
    stiffness_opt = cmd->add_option("--stiffness", stiffness, "Contact stiffness K [N/m^a]");
    exponent_opt = cmd->add_option("--exponent", exponent, "Contact exponent a");
  }
  approach_opt = cmd->add_option("--approach-speed", approach_speed,
                                 "End-effector approach speed along u_n [m/s] (default: the scenario's)");
  cmd->add_flag("--json", json, "Print one JSON object");
}

ImpactSetup resolve(const ImpactFlags& o) {
  ImpactSetup out{scenario::loadScenario(o.scenario), {}, {}, 0.0};
  const scenario::Scenario& s = out.scenario;
  const std::vector<double> deg = parseNumberList(o.joints_deg, "--joints-deg");
  const int nj = s.robot.model->nj();
  if (static_cast<int>(deg.size()) != nj) {
    throw std::invalid_argument(fmt::format("--joints-deg: the robot of {} has {} joints, got {} values ('{}')",
                                            o.scenario, nj, deg.size(), o.joints_deg));
  }
  out.theta_rad.resize(nj);
  for (int j = 0; j < nj; ++j) out.theta_rad[j] = deg[static_cast<std::size_t>(j)] * M_PI / 180.0;

  out.law = s.contact.law;
  if (o.model_opt->count() > 0) out.law.model = contact::dampingModelFromName(o.model);
  if (o.restitution_opt->count() > 0) out.law.restitution = o.restitution;
  if (o.stiffness_opt && o.stiffness_opt->count() > 0) out.law.stiffness = o.stiffness;
  if (o.exponent_opt && o.exponent_opt->count() > 0) out.law.exponent = o.exponent;
  contact::validate(out.law);
  out.approach_speed_m_s = o.approach_opt->count() > 0 ? o.approach_speed : s.capture.approach_speed_m_s;
  if (!(std::isfinite(out.approach_speed_m_s) && out.approach_speed_m_s > 0.0)) {
    throw std::invalid_argument(fmt::format("--approach-speed must be > 0, got {}", out.approach_speed_m_s));
  }
  return out;
}

}  // namespace grapple::analyze
