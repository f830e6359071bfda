// grapple-analyze detumble --scenario FILE | --case 20|50|heavy [--weights w1,w2] [--degree M]
//   [--seed S] [--particles N] [--iterations N] [--no-warm-start] [--repeat N] [--json]
// Plans the detumbling path (detumble.md §2-3) from the capture-instant state. With --scenario
// the file's detumble section and capture_state are used; --case NAME takes the capture-instant
// state and estimated inertia of detumble.md §5 instead (built in; with --scenario too, the
// scenario's other settings are kept). The heavy case has no estimate offset in the spec: its
// estimate is the true inertia.
#include "detumble_command.hpp"

#include <fmt/core.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "impact_flags.hpp"
#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/from_scenario.hpp"
#include "grapple/detumble/paper_cases.hpp"

namespace grapple::analyze {
namespace {

struct DetumbleOptions {
  std::string scenario;
  std::string case_name;
  std::string weights;
  int degree = 0;
  std::uint64_t seed = 0;
  int repeat = 1;
  bool json = false;
  bool no_warm_start = false;
  int particles = 0, iterations = 0;
  CLI::Option *degree_opt = nullptr, *seed_opt = nullptr, *particles_opt = nullptr,
              *iterations_opt = nullptr;
};

std::string statusText(detumble::DetumbleStatus s) { return detumble::toString(s); }

void run(const DetumbleOptions& o) {
  if (o.scenario.empty() && o.case_name.empty())
    throw std::invalid_argument("detumble: give --scenario FILE or --case 20|50|heavy");
  if (o.repeat < 1) throw std::invalid_argument(fmt::format("--repeat: {} < 1", o.repeat));
  detumble::DetumbleProblem problem;
  detumble::PsoOptions options;
  if (!o.scenario.empty()) {
    const scenario::Scenario sc = scenario::loadScenario(o.scenario);
    problem = detumble::problemFromScenarioCaptureState(sc);
    options = detumble::optionsFromScenario(sc);
  } else {
    // Built-in case with the scenario format's defaults (docs/scenarios.md: w1 = w2 = 1).
    problem = detumble::paperCase(o.case_name);
    problem.weight_effort = 1.0;
  }
  if (!o.case_name.empty() && !o.scenario.empty()) {
    const detumble::DetumbleProblem c = detumble::paperCase(o.case_name);
    problem.phi_start_rad = c.phi_start_rad;
    problem.phi_dot_start_rad_s = c.phi_dot_start_rad_s;
    problem.inertia_B_kgm2 = c.inertia_B_kgm2;
  }
  if (!o.weights.empty()) {
    const std::vector<double> w = parseNumberList(o.weights, "--weights");
    if (w.size() != 2) throw std::invalid_argument(fmt::format("--weights: expected w1,w2, got '{}'", o.weights));
    problem.weight_time = w[0];
    problem.weight_effort = w[1];
  }
  if (o.degree_opt->count() > 0) problem.degree = o.degree;
  if (o.seed_opt->count() > 0) options.seed = o.seed;
  if (o.particles_opt->count() > 0) options.particles = o.particles;
  if (o.iterations_opt->count() > 0) options.iterations = o.iterations;
  if (o.no_warm_start) options.warm_start = false;

  detumble::DetumbleResult r;
  double time_sum = 0.0;
  for (int k = 0; k < o.repeat; ++k) {
    r = detumble::solveDetumble(problem, options);  // throws DetumbleError on bad input
    time_sum += r.solve_time_s;
  }
  const double mean_time = time_sum / o.repeat;
  const int m = r.path.degree;

  if (o.json) {
    nlohmann::json j;
    j["status"] = statusText(r.status);
    j["T_s"] = r.path.duration_s;
    j["phi_f_rad"] = {r.phi_f_rad.x(), r.phi_f_rad.y(), r.phi_f_rad.z()};
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (int c = 0; c < r.path.control_points.cols(); ++c)
        row.push_back(r.path.control_points(i, c));
      rows.push_back(row);
    }
    j["control_points"] = rows;
    j["degree"] = m;
    j["cost"] = r.cost;
    j["weights"] = {problem.weight_time, problem.weight_effort};
    j["seed"] = options.seed;
    j["particles"] = options.particles;
    j["warm_start"] = options.warm_start;
    j["iterations"] = r.iterations;
    j["converged_iteration"] = r.converged_iteration;
    j["max_abs_torque_nm"] = {r.max_abs_torque_Nm.x(), r.max_abs_torque_Nm.y(),
                              r.max_abs_torque_Nm.z()};
    j["torque_bound_nm"] = {r.torque_bound_Nm.x(), r.torque_bound_Nm.y(), r.torque_bound_Nm.z()};
    j["torque_limit_nm"] = {problem.torque_limit_Nm.x(), problem.torque_limit_Nm.y(),
                            problem.torque_limit_Nm.z()};
    j["solve_time_s"] = mean_time;
    j["repeat"] = o.repeat;
    std::printf("%s\n", j.dump().c_str());
  } else {
    fmt::print("status              {}\n", statusText(r.status));
    fmt::print("T                   {:.6f} s (degree {})\n", r.path.duration_s, m);
    fmt::print("phi_f               ({:.6f}, {:.6f}, {:.6f}) rad\n", r.phi_f_rad.x(),
               r.phi_f_rad.y(), r.phi_f_rad.z());
    fmt::print("cost                {:.9f} (w1 {}, w2 {})\n", r.cost, problem.weight_time,
               problem.weight_effort);
    fmt::print("converged iteration {} of {}\n", r.converged_iteration, r.iterations);
    fmt::print(
        "max |tau| (dense)   ({:.6f}, {:.6f}, {:.6f}) N m, certified bound ({:.6f}, "
        "{:.6f}, {:.6f})\n",
        r.max_abs_torque_Nm.x(), r.max_abs_torque_Nm.y(), r.max_abs_torque_Nm.z(),
        r.torque_bound_Nm.x(), r.torque_bound_Nm.y(), r.torque_bound_Nm.z());
    fmt::print("solve time          {:.6f} s (mean of {})\n", mean_time, o.repeat);
  }
  if (r.status != detumble::DetumbleStatus::kSolved)
    throw std::runtime_error("detumble: no plan (" + statusText(r.status) + ")");
}

}  // namespace

void addDetumbleCommand(CLI::App& app) {
  auto o = std::make_shared<DetumbleOptions>();
  CLI::App* cmd = app.add_subcommand(
      "detumble", "Plan the detumbling path (Bezier + PSO) from the capture-instant state");
  cmd->add_option("--scenario", o->scenario,
                  "Scenario YAML file (its detumble section and detumble.capture_state)");
  cmd->add_option("--case", o->case_name,
                  "Capture-instant state and estimated inertia of detumble.md §5: 20, 50 or heavy")
      ->check(CLI::IsMember({"20", "50", "heavy"}));
  cmd->add_option("--weights", o->weights, "w1,w2 of eq. 23 (default: the scenario's)");
  o->degree_opt = cmd->add_option("--degree", o->degree, "Bezier degree m (4..16)");
  o->seed_opt = cmd->add_option("--seed", o->seed, "PSO seed");
  o->particles_opt = cmd->add_option("--particles", o->particles, "PSO swarm size (paper: 10)");
  o->iterations_opt =
      cmd->add_option("--iterations", o->iterations, "PSO iterations (paper: 100)");
  cmd->add_flag("--no-warm-start", o->no_warm_start,
                "The paper's random swarm: no particle starts at the decoupled time-optimal path");
  cmd->add_option("--repeat", o->repeat, "Solve N times; solve_time_s is the mean");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o] { run(*o); });
}

}  // namespace grapple::analyze
