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
#include "impact_flags.hpp"
#include "grapple/contact/contact_law.hpp"
#include "grapple/plant/impact_experiment.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::analyze {
namespace {

struct ImpactOptions : ImpactFlags {
  double substep = 0.0;
  CLI::Option* substep_opt = nullptr;
};

void run(const ImpactOptions& o) {
  const ImpactSetup setup = resolve(o);
  const scenario::Scenario& s = setup.scenario;
  const contact::ContactLaw& law = setup.law;
  plant::ImpactExperimentOptions eo;
  if (o.substep_opt->count() > 0) {
    if (!(std::isfinite(o.substep) && o.substep > 0.0 && o.substep <= s.sim.dt_s)) {
      throw std::invalid_argument(fmt::format("--substep must be in (0, sim.dt_s = {}] s, got {}", s.sim.dt_s, o.substep));
    }
    eo.substep_s = o.substep;
  }
  const plant::ImpactExperimentResult r = plant::runImpactExperiment(s, setup.theta_rad, law, setup.approach_speed_m_s, eo);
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
  o->add(cmd, /*law_shape=*/false);
  o->substep_opt = cmd->add_option("--substep", o->substep, "Contact sub-step [s] (default: the scenario's)");
  cmd->callback([o] { run(*o); });
}

}  // namespace grapple::analyze
