// The mission in one process: mission_run.hpp. The step order is the lockstep protocol of the
// distributed run (docs/plant.md, docs/controller.md): the plant's state of step k goes to the
// capture planner and the controller; the controller answers once its step has what it needs
// (the capture plan, the capture event of a latched state, the detumble plan); the plant applies
// the answer, steps one period and hands over the events of that period (stamped k + 1), which
// reach the controller and the detumbler before the state of step k + 1.
#include "mission_run.hpp"

#include <fmt/core.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>
#include <vector>

#include "capture_planner_core.hpp"
#include "controller_core.hpp"
#include "detumbler_core.hpp"
#include "grapple/mission/phase.hpp"
#include "grapple/mission/summary_keys.hpp"
#include "grapple/mission_log/mission_observer.hpp"
#include "grapple/scenario/scenario.hpp"
#include "plant_core.hpp"

namespace grapple::in_process {
namespace {

using Clock = std::chrono::steady_clock;

std::shared_ptr<spdlog::logger> plantLogger() {  // grapple-plant's own (its lines, on stderr)
  auto l = spdlog::get("grapple-plant");
  if (!l) l = spdlog::stderr_color_mt("grapple-plant");
  return l;
}

// Wall time spent in one core [s].
struct Stopwatch {
  double total_s = 0.0;
  template <class F>
  decltype(auto) operator()(F&& f) {
    const auto t0 = Clock::now();
    struct Add {
      Stopwatch& w;
      Clock::time_point t0;
      ~Add() { w.total_s += std::chrono::duration<double>(Clock::now() - t0).count(); }
    } add{*this, t0};
    return f();
  }
};

// The headers each participant's writers would stamp (bus Writer::stamp), one per topic.
struct Stampers {
  msg::HeaderStamper clock{"plant"}, robot{"plant"}, target{"plant"}, step{"plant"}, contact{"plant"},
      trace{"plant"}, capture{"plant"}, plant_status{"plant"};
  msg::HeaderStamper capture_plan{"capture-planner"}, detumble_plan{"detumbler"};
  msg::HeaderStamper command{"controller"}, controller_status{"controller"};
};

class Run : plant_node::Outputs {
 public:
  explicit Run(const MissionOptions& o)
      : o_(o),
        sc_(scenario::loadScenario(o.scenario)),
        plant_(sc_, o.end_time_s > 0 ? o.end_time_s : sc_.sim.end_time_s, 0.0,
               plant_node::Stampers{.clock = &st_.clock, .robot = &st_.robot, .target = &st_.target,
                                    .step = &st_.step, .contact = &st_.contact, .trace = &st_.trace,
                                    .capture = &st_.capture, .status = &st_.plant_status},
               *this, plantLogger()),
        planner_(sc_, o.progress),
        detumbler_(sc_, o.workspace, o.progress),
        controller_(sc_, {.realtime = false, .end_after_terminal_s = o.end_after_terminal_s},
                    [this](msg::MissionStatus& s) {
                      st_.controller_status.stamp(s.header, s.header.step, s.header.sim_time_s);
                      observer_.apply(s);
                    },
                    o.progress),
        observer_(sc_) {}

  nlohmann::ordered_json run();
  bool succeeded(const std::string& outcome) const { return mission::succeeded(outcome, sc_); }

 private:
  // plant_node::Outputs: the plant's events of a period, held until the period is stepped and
  // then handed to the participants that read them (deliver).
  void contact(const msg::ContactEvent& e) override { contacts_.push_back(e); }
  void trace(const msg::ContactTrace&) override { ++traces_; }  // the logger's alone
  void capture(const msg::CaptureEvent& e) override { captures_.push_back(e); }
  void status(const msg::MissionStatus& s) override { observer_.apply(s); }
  void deliver();

  void capturePlanner(std::uint64_t k, const msg::StepState& s);
  bool answer(std::uint64_t k, const msg::StepState& s);
  nlohmann::ordered_json summary(std::uint64_t steps);

  const MissionOptions& o_;
  const scenario::Scenario sc_;
  Stampers st_;
  plant_node::Core plant_;
  capture_node::Core planner_;
  detumbler_node::Core detumbler_;
  controller_node::Core controller_;
  mission_log::MissionObserver observer_;
  std::vector<msg::RobotState> robot_states_;  // measured after the run, as the launcher does from the log
  std::vector<msg::TargetState> target_states_;
  msg::ActuatorCommand cmd_;
  std::vector<msg::ContactEvent> contacts_;  // of the period just stepped
  std::vector<msg::CaptureEvent> captures_;
  std::uint64_t traces_ = 0;
  Stopwatch plant_watch_, planner_watch_, detumbler_watch_, controller_watch_;
  const Clock::time_point t0_ = Clock::now();
};

void Run::deliver() {
  for (const msg::ContactEvent& e : contacts_) {
    observer_.apply(e);
    controller_watch_([&] { controller_.onContact(e); });
  }
  contacts_.clear();
  for (const msg::CaptureEvent& e : captures_) {
    observer_.apply(e);
    controller_.storeCapture(e);
    if (!sc_.has_detumble) continue;  // grapple-launch starts no detumbler then
    std::optional<msg::DetumblePlan> plan = detumbler_watch_([&] { return detumbler_.onCapture(e); });
    if (!plan) continue;
    st_.detumble_plan.stamp(plan->header, plan->header.step, plan->header.sim_time_s);
    observer_.apply(*plan);
    controller_.storeDetumblePlan(*plan);
  }
  captures_.clear();
}

void Run::capturePlanner(std::uint64_t, const msg::StepState& s) {
  std::optional<msg::CapturePlan> plan = planner_watch_([&] { return planner_.onState(s); });
  if (!plan) return;
  st_.capture_plan.stamp(plan->header, plan->header.step, plan->header.sim_time_s);
  observer_.apply(*plan);
  controller_watch_([&] { controller_.offerCapturePlan(*plan); });
}

// The controller's answer to step k, as its lockstep loop gives it: what the step needs is here
// by now (the other cores answered at once); what is not is never coming, and the mission
// aborts naming it as the distributed controller does when its wait runs out.
bool Run::answer(std::uint64_t k, const msg::StepState& s) {
  return controller_watch_([&] {
    controller_.begin(s);
    if (controller_.needsCapturePlan())
      controller_.abort(fmt::format("no capture plan: the capture planner made none from the state of step {}", k));
    if (controller_.needsCapture(s.target)) {
      if (!controller_.hasCaptureEvent())
        controller_.abort(fmt::format("target latched at step {} but no capture event", k));
      controller_.takeCapture(k);
    }
    if (controller_.needsDetumblePlan()) {
      if (!controller_.hasDetumblePlanOfCapture())
        controller_.abort(fmt::format("no detumble plan for capture {}", controller_.mission().captureId()));
      controller_.takeDetumblePlan();
    }
    cmd_ = controller_.answer(k);
    st_.command.stamp(cmd_.header, cmd_.header.step, cmd_.header.sim_time_s);
    controller_.reportStatus(k);
    return controller_.mission().ended();
  });
}

nlohmann::ordered_json Run::run() {
  std::uint64_t k = 0;
  std::optional<std::uint64_t> answered;  // the controller's last answered step
  bool controller_done = false;           // it ended the run (END) and stopped
  for (;; ++k) {
    const msg::StepState& s = plant_watch_([&]() -> const msg::StepState& {
      return plant_.state(k, std::chrono::duration<double>(Clock::now() - t0_).count());
    });
    robot_states_.push_back(s.robot);
    target_states_.push_back(s.target);
    if (!plant_.endsHere().empty()) break;
    // Lockstep: the capture planner has step 0's state only (grapple-capture-planner reads it from
    // grapple/initial_state; the plan of step 0 is the one flown).
    if (k == 0) capturePlanner(k, s);
    if (!controller_done) {
      controller_done = answer(k, s);
      answered = k;
      // Lockstep in SAFE: the plant takes no more commands and runs to its end (grapple-plant).
      if (!plant_.safe()) plant_watch_([&] { plant_.apply(cmd_, k); });
    }
    plant_watch_([&] { plant_.advance(k); });
    deliver();
  }
  if (answered) controller_.finalStatus(*answered);
  observer_.beginStates();
  for (std::size_t i = 0; i < robot_states_.size(); ++i) {
    observer_.applyState(robot_states_[i]);
    observer_.applyState(target_states_[i]);
  }
  observer_.endStates();
  return summary(k + 1);
}

nlohmann::ordered_json Run::summary(std::uint64_t steps) {
  const mission::Observations& ob = observer_.observations();
  const auto [outcome, reason] = mission::outcomeOf(ob);
  nlohmann::ordered_json j;
  j["scenario"] = o_.scenario;
  j["outcome"] = outcome;
  j["reason"] = reason;
  j["mode"] = "in-process";
  j["sim_time_s"] = plant_.plant().time_s();
  j["wall_time_s"] = std::chrono::duration<double>(Clock::now() - t0_).count();
  j["steps"] = steps;
  mission::addMeasuredKeys(ob, sc_, j);
  j["state_digest"] = plant_.digest();
  j["state_digest_source"] = "plant";
  j["rejected_commands"] = plant_.rejectedCommands();
  j["plans"] = {{"capture", planner_.plans()}, {"detumble", detumbler_.plans()}, {"contact_traces", traces_}};
  j["controller"] = controller_.mission().summary();
  // Wall time in each core, the whole run [s]: the mission's compute with no transport at all.
  j["compute_s"] = {{"plant", plant_watch_.total_s},
                    {"controller", controller_watch_.total_s},
                    {"capture-planner", planner_watch_.total_s},
                    {"detumbler", detumbler_watch_.total_s}};
  return j;
}

}  // namespace

MissionResult runMission(const MissionOptions& options) {
  Run run(options);
  MissionResult r;
  r.summary = run.run();
  r.succeeded = run.succeeded(r.summary.value("outcome", ""));
  return r;
}

}  // namespace grapple::in_process
