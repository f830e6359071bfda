// grapple-capture-fake-states: a stand-in for the plant in the capture planner's bus tests.
// Publishes robot_state (the scenario's robot, held at its initial state) and target_state
// (the scenario's true target, moving torque free; optionally displaced by --target-jump-m
// along x from --target-jump-at-s on) with step numbers and sim time, --dt-s of sim time per
// sample at --rate Hz wall, until --duration-s of sim time; then it exits.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <thread>

#include "grapple/bus/bus.hpp"
#include "grapple/capture/target_motion.hpp"
#include "grapple/scenario/scenario.hpp"

int main(int argc, char** argv) {
  using namespace grapple;
  CLI::App app{"grapple-capture-fake-states: robot + target states for the capture planner tests"};
  std::string scenario_file, dds;
  int domain = 0, wait_readers = 1;
  std::string run_id;
  double rate_hz = 50.0, dt_s = 0.05, duration_s = 4.0, jump_at_s = -1.0, jump_m = 0.0;
  app.add_option("--scenario", scenario_file)->required();
  app.add_option("--dds", dds);
  app.add_option("--domain", domain);
  app.add_option("--run-id", run_id);
  app.add_option("--rate", rate_hz);
  app.add_option("--dt-s", dt_s);
  app.add_option("--duration-s", duration_s);
  app.add_option("--target-jump-at-s", jump_at_s);
  app.add_option("--target-jump-m", jump_m);
  app.add_option("--wait-readers", wait_readers);
  CLI11_PARSE(app, argc, argv);
  try {
    const scenario::Scenario sc = scenario::loadScenario(scenario_file);
    const model::Model& m = *sc.robot.model;
    model::Data d(m);
    const model::State s0 = sc.robot.initialState();
    model::forwardKinematics(m, d, s0);
    const Eigen::Isometry3d X_E = model::pointPose(m, d, sc.robot.endEffector());

    bus::ParticipantOptions po;
    po.vendor = dds.empty() ? bus::defaultVendor() : bus::parseVendor(dds);
    po.domain = domain;
    po.run_id = run_id;
    po.name = "plant";
    auto p = bus::Participant::open(po);
    auto step_w = p->createWriter(bus::kStepState);  // as the plant: one sample per step
    step_w->requireMatch(wait_readers, std::chrono::seconds(30));
    // Volatile states are lost until both sides have matched; seeing the planner's plan writer
    // from here too (discovery in our direction) and a short settle make the start reliable.
    auto plan_r = p->createReader(bus::kCapturePlan);
    if (wait_readers > 0) plan_r->requireMatch(1, std::chrono::seconds(30));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));

    msg::StepState step;
    step.step_clock.mode = msg::ClockMode::kRealtime;  // paced at --rate: the planner's re-plan mode
    msg::RobotState& rs = step.robot;
    rs.base_pose_I.position_m = {s0.p_B_I.x(), s0.p_B_I.y(), s0.p_B_I.z()};
    rs.base_pose_I.orientation = {s0.q_IB.w(), s0.q_IB.x(), s0.q_IB.y(), s0.q_IB.z()};
    rs.q_rad.assign(s0.theta_rad.data(), s0.theta_rad.data() + m.nj());
    rs.qd_rad_s.assign(static_cast<std::size_t>(m.nj()), 0.0);
    rs.tau_applied_Nm.assign(static_cast<std::size_t>(m.nj()), 0.0);
    rs.at_limit.assign(static_cast<std::size_t>(m.nj()), 0);
    rs.ee_pose_I.position_m = {X_E.translation().x(), X_E.translation().y(), X_E.translation().z()};
    capture::TargetMotionState t0;
    t0.p_T_I_m = sc.target.p_T_I_m;
    t0.q_IT = sc.target.q_IT;
    t0.v_T_I_m_s = sc.target.v_T_I_m_s;
    t0.w_T_I_rad_s = sc.target.w_T_I_rad_s;
    msg::TargetState& ts = step.target;
    auto next = std::chrono::steady_clock::now();
    const int n = static_cast<int>(duration_s / dt_s + 0.5);
    for (int k = 0; k <= n; ++k) {
      const double t = k * dt_s;
      capture::TargetMotionState st = capture::propagateTorqueFree(t0, sc.target.truth.I_kgm2, t);
      if (jump_at_s >= 0.0 && t >= jump_at_s) st.p_T_I_m.x() += jump_m;
      const Eigen::Vector3d g = capture::graspPosition(st, sc.target.p_TG_T_m);
      for (msg::Header* h : {&step.header, &step.step_clock.header, &rs.header, &ts.header}) {
        h->step = static_cast<std::uint64_t>(k);
        h->sim_time_s = t;
        h->writer_id = "plant";
        h->seq = static_cast<std::uint64_t>(k);
      }
      ts.pose_I.position_m = {st.p_T_I_m.x(), st.p_T_I_m.y(), st.p_T_I_m.z()};
      ts.pose_I.orientation = {st.q_IT.w(), st.q_IT.x(), st.q_IT.y(), st.q_IT.z()};
      ts.twist_I.linear_m_s = {st.v_T_I_m_s.x(), st.v_T_I_m_s.y(), st.v_T_I_m_s.z()};
      ts.twist_I.angular_rad_s = {st.w_T_I_rad_s.x(), st.w_T_I_rad_s.y(), st.w_T_I_rad_s.z()};
      ts.grasp_pose_I.position_m = {g.x(), g.y(), g.z()};
      step_w->write(step);
      next += std::chrono::microseconds(static_cast<long>(1e6 / rate_hz));
      std::this_thread::sleep_until(next);
    }
    step_w->waitForAcknowledgments(std::chrono::seconds(5));
    std::printf("fake-states: published %d steps\n", n + 1);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fake-states: %s\n", e.what());
    return 1;
  }
}
