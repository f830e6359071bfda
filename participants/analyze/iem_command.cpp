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
#include "impact_flags.hpp"
#include "grapple/contact/contact_law.hpp"
#include "grapple/scenario/impact_prediction.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::analyze {
namespace {

void run(const ImpactFlags& o) {
  const ImpactSetup setup = resolve(o);
  const contact::ContactLaw& law = setup.law;
  const scenario::ImpactPrediction p = scenario::predictImpact(setup.scenario, setup.theta_rad, law, setup.approach_speed_m_s);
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
  auto o = std::make_shared<ImpactFlags>();
  CLI::App* cmd = app.add_subcommand("iem", "Effective mass, IEM and contact peak forces at one configuration");
  o->add(cmd, /*law_shape=*/true);
  cmd->callback([o] { run(*o); });
}

}  // namespace grapple::analyze
