// The message schema, written once: the field list of every msg:: struct (X-macros). The
// IDL structs of idl/grapple.idl use the same member names, so a field added to one side
// without the other fails to compile in both backends' conversions; the JSON of the monitor
// and the logger (grapple_introspect: toJson, fromJson, fieldNames) and the logger's SQL views
// are generated from these lists, so a field added to the IDL and here reaches every one of
// them without another edit (tests/monitor: SchemaOnce.*).
#pragma once

#define GRAPPLE_FIELDS_Header(F) F(step) F(sim_time_s) F(writer_id) F(seq)
#define GRAPPLE_FIELDS_Pose(F) F(position_m) F(orientation)
#define GRAPPLE_FIELDS_Twist(F) F(linear_m_s) F(angular_rad_s)
#define GRAPPLE_FIELDS_Clock(F) F(header) F(dt_s) F(mode) F(realtime_factor) F(wall_time_s)
#define GRAPPLE_FIELDS_RobotState(F)                                                       \
  F(header) F(base_pose_I) F(base_twist_I) F(q_rad) F(qd_rad_s) F(tau_applied_Nm) F(at_limit) \
  F(ee_pose_I) F(ee_twist_I) F(system_com_I_m) F(linear_momentum_I_Ns) F(angular_momentum_I_Nms)
#define GRAPPLE_FIELDS_TargetState(F) \
  F(header) F(pose_I) F(twist_I) F(grasp_pose_I) F(grasp_twist_I) F(euler_torque_T_Nm) F(latched)
#define GRAPPLE_FIELDS_StepState(F) F(header) F(step_clock) F(robot) F(target)
#define GRAPPLE_FIELDS_ActuatorCommand(F)                                                      \
  F(header) F(mode) F(base_force_I_N) F(base_torque_I_Nm) F(joint_torque_Nm) F(capture_plan_id) \
  F(detumble_plan_id)
#define GRAPPLE_FIELDS_ContactEvent(F)                                                      \
  F(header) F(contact_id) F(in_contact) F(penetration_m) F(penetration_rate_m_s) F(normal_I) \
  F(point_I_m) F(force_N) F(peak_force_N) F(impulse_N_s) F(onset_velocity_m_s) F(duration_s)
#define GRAPPLE_FIELDS_ContactTrace(F)                                                     \
  F(header) F(contact_id) F(start_time_s) F(end_time_s) F(onset_velocity_m_s) F(lambda)     \
  F(ended_by_latch) F(truncated) F(t_s) F(penetration_m) F(penetration_rate_m_s) F(force_N)
#define GRAPPLE_FIELDS_CaptureEvent(F) \
  F(header) F(capture_id) F(capture_time_s) F(robot) F(target) F(grasp_in_ee)
#define GRAPPLE_FIELDS_CapturePlan(F)                                                          \
  F(header) F(plan_id) F(task) F(gain) F(joint_count) F(t_s) F(q_rad) F(qd_rad_s) F(qdd_rad_s2) \
  F(capture_time_s) F(capture_q_rad) F(capture_grasp_pose_I) F(predicted_iem_kg)                \
  F(predicted_fmax_N) F(baseline_capture_q_rad) F(baseline_iem_kg) F(baseline_fmax_N) \
  F(predicted_contact_velocity_m_s)
#define GRAPPLE_FIELDS_DetumblePlan(F)                                                        \
  F(header) F(plan_id) F(capture_id) F(degree) F(control_points_rad) F(phi_f_rad) F(T_s)       \
  F(start_time_s) F(cost) F(iterations) F(converged_iteration) F(solve_time_s) F(rejected_reason)
#define GRAPPLE_FIELDS_MissionStatus(F) \
  F(header) F(phase) F(reason) F(target_rate_rad_s) F(base_rate_rad_s)
#define GRAPPLE_FIELDS_Heartbeat(F) F(header) F(name) F(host) F(pid) F(beat) F(period_s) F(leaving)

// (msg type, IDL type name) for every struct, nested ones first.
#define GRAPPLE_FOR_EACH_STRUCT(S)                                                     \
  S(Header, SampleHeader) S(Pose, Pose) S(Twist, Twist) S(Clock, Clock)                  \
  S(RobotState, RobotState) S(TargetState, TargetState) S(StepState, StepState)                  \
  S(ActuatorCommand, ActuatorCommand) \
  S(ContactEvent, ContactEvent) S(ContactTrace, ContactTrace) S(CaptureEvent, CaptureEvent) \
  S(CapturePlan, CapturePlan) S(DetumblePlan, DetumblePlan) S(MissionStatus, MissionStatus) \
  S(Heartbeat, Heartbeat)

// The twelve topic types.
#define GRAPPLE_FOR_EACH_TOPIC_TYPE(S)                                                      \
  S(Clock) S(RobotState) S(TargetState) S(StepState) S(ActuatorCommand) S(ContactEvent) S(ContactTrace) \
  S(CaptureEvent) S(CapturePlan) S(DetumblePlan) S(MissionStatus) S(Heartbeat)
