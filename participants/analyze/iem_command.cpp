// grapple-analyze iem --scenario FILE --joints-deg a,b,c[,...] [--model NAME] [--restitution C]
//   [--stiffness K] [--exponent A] [--approach-speed V] [--json]
// Effective mass, integrated effective mass and contact peak forces at one configuration, base
// at its scenario pose, target at its initial state (scenario::predictImpact).
#include <fmt/core.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "grapple/contact/contact_law.hpp"
#include "grapple/scenario/impact_prediction.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::analyze {
namespace {

struct IemOptions {
  std::string scenario;
  std::string joints_deg;
  std::string model;
  double restitution = 0.0, stiffness = 0.0, exponent = 0.0, approach_speed = 0.0;
  CLI::Option *restitution_opt = nullptr, *stiffness_opt = nullptr, *exponent_opt = nullptr,
              *approach_opt = nullptr, *model_opt = nullptr;
  bool json = false;
};

// "a,b,c" -> numbers; every field must be a whole finite number.
std::vector<double> parseList(const std::string& text, const char* flag) {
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

void run(const IemOptions& o) {
  const scenario::Scenario s = scenario::loadScenario(o.scenario);
  const std::vector<double> deg = parseList(o.joints_deg, "--joints-deg");
  const int nj = s.robot.model->nj();
  if (static_cast<int>(deg.size()) != nj) {
    throw std::invalid_argument(fmt::format("--joints-deg: the robot of {} has {} joints, got {} values ('{}')",
                                            o.scenario, nj, deg.size(), o.joints_deg));
  }
  Eigen::VectorXd theta(nj);
  for (int j = 0; j < nj; ++j) theta[j] = deg[static_cast<std::size_t>(j)] * M_PI / 180.0;

  contact::ContactLaw law = s.contact.law;
  if (o.model_opt->count() > 0) law.model = contact::dampingModelFromName(o.model);
  if (o.restitution_opt->count() > 0) law.restitution = o.restitution;
  if (o.stiffness_opt->count() > 0) law.stiffness = o.stiffness;
  if (o.exponent_opt->count() > 0) law.exponent = o.exponent;
  contact::validate(law);
  const double speed = o.approach_opt->count() > 0 ? o.approach_speed : s.capture.approach_speed_m_s;
  if (!(std::isfinite(speed) && speed > 0.0)) {
    throw std::invalid_argument(fmt::format("--approach-speed must be > 0, got {}", speed));
  }

  const scenario::ImpactPrediction p = scenario::predictImpact(s, theta, law, speed);
  if (o.json) {
    const nlohmann::json j = {
        {"m_e_kg", p.m_e_kg},
        {"iem_kg", p.iem_kg},
        {"v0_m_s", p.v0_m_s},
        {"delta_max_m", p.delta_max_m},
        {"fmax_closed_form_n", p.fmax_closed_form_n},
        {"fmax_exact_n", p.fmax_exact_n},
    };
    fmt::print("{}\n", j.dump());
    return;
  }
  fmt::print("scenario            {}\n", o.scenario);
  fmt::print("joints [deg]        {}\n", o.joints_deg);
  fmt::print("contact law         {} K={:g} a={:g} c_r={:g}\n", contact::dampingModelName(law.model),
             law.stiffness, law.exponent, law.restitution);
  fmt::print("u_n in I            [{:.6g}, {:.6g}, {:.6g}]\n", p.u_n_I.x(), p.u_n_I.y(), p.u_n_I.z());
  fmt::print("m_e(u_n)            {:.6g} kg\n", p.m_e_kg);
  fmt::print("IEM M_ie            {:.6g} kg\n", p.iem_kg);
  fmt::print("v0                  {:.6g} m/s\n", p.v0_m_s);
  fmt::print("delta_max           {:.6g} m\n", p.delta_max_m);
  fmt::print("F_max closed form   {:.6g} N  (eq. 23, K delta_max^a)\n", p.fmax_closed_form_n);
  fmt::print("F_max exact         {:.6g} N  (reduced model peak)\n", p.fmax_exact_n);
}

}  // namespace

void addIemCommand(CLI::App& app) {
  auto o = std::make_shared<IemOptions>();
  CLI::App* cmd = app.add_subcommand("iem", "Effective mass, IEM and contact peak forces at one configuration");
  cmd->add_option("--scenario", o->scenario, "Scenario YAML file")->required();
  cmd->add_option("--joints-deg", o->joints_deg, "Joint angles in degrees, comma separated")->required();
  o->model_opt = cmd->add_option("--model", o->model, "Damping model (default: the scenario's): " +
                                                          contact::dampingModelNames());
  o->restitution_opt = cmd->add_option("--restitution", o->restitution, "Coefficient of restitution c_r in (0, 1]");
  o->stiffness_opt = cmd->add_option("--stiffness", o->stiffness, "Contact stiffness K [N/m^a]");
  o->exponent_opt = cmd->add_option("--exponent", o->exponent, "Contact exponent a");
  o->approach_opt = cmd->add_option("--approach-speed", o->approach_speed,
                                    "End-effector approach speed along u_n [m/s] (default: the scenario's)");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o] { run(*o); });
}

}  // namespace grapple::analyze
