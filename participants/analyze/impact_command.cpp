// grapple-analyze impact --scenario FILE --joints-deg a,b,c[,...] [--model NAME] [--restitution C]
//   [--approach-speed V] [--substep S] [--json]
// The full-dynamics impact experiment of the paper's Table 3 on the Bullet plant
// (plant::runImpactExperiment): zero system momentum, end-effector at the approach speed along
// u_n, target at its initial state just touching, no torques, latch off, until separation.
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
#include "grapple/plant/impact_experiment.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::analyze {
namespace {

struct ImpactOptions {
  std::string scenario, joints_deg, model;
  double restitution = 0.0, approach_speed = 0.0, substep = 0.0;
  CLI::Option *restitution_opt = nullptr, *approach_opt = nullptr, *model_opt = nullptr, *substep_opt = nullptr;
  bool json = false;
};

std::vector<double> parseNumbers(const std::string& text, const char* flag) {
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

void run(const ImpactOptions& o) {
  const scenario::Scenario s = scenario::loadScenario(o.scenario);
  const std::vector<double> deg = parseNumbers(o.joints_deg, "--joints-deg");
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
  contact::validate(law);
  const double speed = o.approach_opt->count() > 0 ? o.approach_speed : s.capture.approach_speed_m_s;
  if (!(std::isfinite(speed) && speed > 0.0)) {
    throw std::invalid_argument(fmt::format("--approach-speed must be > 0, got {}", speed));
  }
  plant::ImpactExperimentOptions eo;
  if (o.substep_opt->count() > 0) {
    if (!(std::isfinite(o.substep) && o.substep > 0.0 && o.substep <= s.sim.dt_s)) {
      throw std::invalid_argument(fmt::format("--substep must be in (0, sim.dt_s = {}] s, got {}", s.sim.dt_s, o.substep));
    }
    eo.substep_s = o.substep;
  }
  const plant::ImpactExperimentResult r = plant::runImpactExperiment(s, theta, law, speed, eo);
  if (!r.separated) throw std::runtime_error("impact: no separation within the time budget");
  if (o.json) {
    const nlohmann::json j = {
        {"fmax_n", r.fmax_n},
        {"contact_duration_s", r.contact_duration_s},
        {"impulse_n_s", r.impulse_n_s},
        {"v0_m_s", r.v0_m_s},
        {"iem_kg", r.iem_kg},
        {"fmax_model_exact_n", r.fmax_model_exact_n},
        {"substeps", r.substeps},
    };
    fmt::print("{}\n", j.dump());
    return;
  }
  fmt::print("scenario              {}\n", o.scenario);
  fmt::print("joints [deg]          {}\n", o.joints_deg);
  fmt::print("contact law           {} K={:g} a={:g} c_r={:g}\n", contact::dampingModelName(law.model), law.stiffness,
             law.exponent, law.restitution);
  fmt::print("tip sphere radius     {:g} m, sub-step {:g} s ({} sub-steps)\n", r.tip_radius_m, r.substep_s, r.substeps);
  fmt::print("v0 at first touch     {:.6g} m/s (model {:.6g})\n", r.v0_m_s, r.v0_model_m_s);
  fmt::print("IEM M_ie (model)      {:.6g} kg\n", r.iem_kg);
  fmt::print("F_max plant           {:.6g} N\n", r.fmax_n);
  fmt::print("F_max model exact     {:.6g} N  ({:+.3f} %)\n", r.fmax_model_exact_n,
             100.0 * (r.fmax_n - r.fmax_model_exact_n) / r.fmax_model_exact_n);
  fmt::print("contact duration      {:.6g} s\n", r.contact_duration_s);
  fmt::print("impulse               {:.6g} N s\n", r.impulse_n_s);
  fmt::print("exit rate             {:.6g} m/s (restitution {:.4g})\n", r.exit_rate_m_s, -r.exit_rate_m_s / r.v0_m_s);
}

}  // namespace

void addImpactCommand(CLI::App& app) {
  auto o = std::make_shared<ImpactOptions>();
  CLI::App* cmd = app.add_subcommand("impact", "Full-dynamics impact on the Bullet plant at one configuration (Table 3)");
  cmd->add_option("--scenario", o->scenario, "Scenario YAML file")->required();
  cmd->add_option("--joints-deg", o->joints_deg, "Joint angles in degrees, comma separated")->required();
  o->model_opt = cmd->add_option("--model", o->model, "Damping model (default: the scenario's): " +
                                                          contact::dampingModelNames());
  o->restitution_opt = cmd->add_option("--restitution", o->restitution, "Coefficient of restitution c_r in (0, 1]");
  o->approach_opt = cmd->add_option("--approach-speed", o->approach_speed,
                                    "End-effector approach speed along u_n [m/s] (default: the scenario's)");
  o->substep_opt = cmd->add_option("--substep", o->substep, "Contact sub-step [s] (default: the scenario's)");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o] { run(*o); });
}

}  // namespace grapple::analyze
