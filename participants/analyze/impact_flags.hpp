// What the `iem` and `impact` subcommands share: the list parser, their common flags and their
// resolution against the scenario (joint angles checked for count, contact-law overrides).
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include <string>
#include <vector>

#include "grapple/contact/contact_law.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::analyze {

// "a,b,c" -> numbers; every field must be a finite number. Throws std::invalid_argument naming
// the flag, the bad field and the whole text.
std::vector<double> parseNumberList(const std::string& text, const char* flag);

struct ImpactFlags {
  std::string scenario, joints_deg, model;
  double restitution = 0.0, stiffness = 0.0, exponent = 0.0, approach_speed = 0.0;
  CLI::Option *model_opt = nullptr, *restitution_opt = nullptr, *stiffness_opt = nullptr,
              *exponent_opt = nullptr, *approach_opt = nullptr;
  bool json = false;
  // --scenario, --joints-deg, --model, --restitution, --approach-speed, --json; with
  // `law_shape` also --stiffness and --exponent.
  void add(CLI::App* cmd, bool law_shape);
};

struct ImpactSetup {
  scenario::Scenario scenario;
  Eigen::VectorXd theta_rad;      // from --joints-deg, model joint order
  contact::ContactLaw law;        // the scenario's, with the flags' overrides, validated
  double approach_speed_m_s = 0;  // the flag's, else the scenario's; > 0
};

// Loads the scenario and applies the flags. Throws ScenarioError / ContactError /
// std::invalid_argument naming the flag and value.
ImpactSetup resolve(const ImpactFlags& flags);

}  // namespace grapple::analyze
