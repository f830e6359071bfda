# 7-DOF robot of detumble.md §5 (the paper's Table 1), lower mass ratio case: a 100 kg target.
# From the paper: target true mass properties, grasp point, the capture-instant
# states (capture_state), torque limit 0.6 N m, PSO settings (eq. 50), gains Kd = 4, Kp = 6.
# OUR CHOICE, not the paper's (it gives no approach): initial joints and base state, target
# initial state (its capture-instant attitude and rates, placed 0.3 m ahead of the initial
# end-effector along the contact normal), target shape, grasp orientation and normal, contact
# law, capture task timing, the estimate offset (the paper gives no estimate for this case),
# weights w1 w2, search box, stop threshold, rates and sim settings.
# Schema: docs/scenarios.md.
name: wang7dof-heavy
description: 7-DOF capture and detumble of a 100 kg target, lower mass ratio (detumble.md §5)

robot:
  urdf: robots/wang7dof.urdf
  end_effector_link: ee
  tip_offset_m: [0, 0, 0]
  initial_joints_deg: [0, 30, 0, 60, 0, 90, 0]  # ours: tool axis along -z_I, ee at (0.90, -1.25, -2.21) m
  base:
    position_m: [0, 0, 0]
    quaternion_wxyz: [1, 0, 0, 0]
    velocity_m_s: [0, 0, 0]
    angular_velocity_rad_s: [0, 0, 0]

target:
  mass_kg: 100
  inertia_kgm2: [18.45, 30.18, 32.84]
  shape:                              # ours: the grasp point lies on the top (+z) face
    box_size_m: [1.0, 0.8, 0.855]
  position_m: [1.6208, -1.0697, -2.5189]  # ours: grasp point 0.3 m from the initial ee along u_n
  euler_zyx_rad: [-0.1124, -0.6708, 0.3707]  # the paper's capture-instant attitude
  euler_rates_rad_s: [-0.0786, -0.0270, 0.0325]  # and rates
  velocity_m_s: [0, 0, 0]
  grasp:
    point_m: [-0.35, 0, 0.4275]       # rho_tg (paper)
    normal: [0, 0, -1]                # ours: approach from above the top face
    quaternion_wxyz: [0, 1, 0, 0]     # ours: G = T turned 180 deg about x, so the tool axis z_G = -z_T

estimate:
  offset: 0.2                         # ours: 120 kg, diag(22.14, 36.216, 39.408)

contact:
  model: herbert-mcwhannell
  stiffness_n_per_m_pow_a: 1.0e9
  exponent: 1.5
  restitution: 0.9
  tip_radius_m: 0.03
  latch: true
  substep_s: 1.0e-5

capture:
  duration_s: 10                      # ours, not the paper's t* = 29.02 s: the target tumbles at
                                      # 0.07 rad/s about all three axes, and over 29 s (2 rad) the
                                      # straight transfer line cut through its box (first touch on
                                      # another face at 14.2 s); in 10 s it stays clear
  task: pose
  optimize: true
  base: hold_attitude                 # ours: the base's attitude is held during the approach (the
                                      # paper gives no approach); free, it turned at 8e-3 (heavy:
                                      # 1.8e-2) rad/s when the latch closed
  gain_rho: 3.0                       # ours: 0.03 lowers the 7-DOF IEM by 42 % only; 3 by 51 % (position task)
  approach_speed_m_s: 0.05
  plan_rate_hz: 1

detumble:
  torque_limit_nm: [0.6, 0.6, 0.6]
  bezier_degree: 4
  w1: 1.0                             # the paper gives no weights
  w2: 1.0
  search_box:                         # ours (the paper gives none): alpha_s + [-0.25, 0.01], beta/gamma +-0.1. The target
    # spins towards the low side, so it stops there; a +-0.5 rad box finds the same optimum
    # but the paper's PSO then needs 15-40 % more iterations to converge (docs/detumble.md).
    final_euler_min_rad: [-0.3624, -0.7708, 0.2707]
    final_euler_max_rad: [-0.1024, -0.5708, 0.4707]
    duration_min_s: 0.1
    duration_max_s: 60
  pso: {particles: 10, iterations: 100, c1: 1.496, c2: 1.496, w_max: 0.7298, w_min: 0.4, seed: 1}
  stop_rate_rad_s: 1.0e-3
  hold_time_s: 2.0
  capture_state:                      # the paper's lower mass ratio case, t* = 29.02 s
    time_s: 29.02
    base_quaternion_wxyz: [0.9620, 0.0647, 0.2624, 0.0393]
    base_angular_velocity_rad_s: [2.000e-3, -0.033e-3, 5.234e-3]
    target_euler_zyx_rad: [-0.1124, -0.6708, 0.3707]
    target_euler_rates_rad_s: [-0.0786, -0.0270, 0.0325]

control:
  rate_hz: 100
  base: {kd_per_s: 4, kp_per_s2: 6}
  ee: {kd_per_s: 4, kp_per_s2: 6}

sim:
  dt_s: 0.001
  end_time_s: 40
  watchdog_s: 0.5
