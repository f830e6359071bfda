# 7-DOF robot of detumble.md §5 (the paper's Table 1), second case: 50 % estimate offset.
# From the paper: target true and estimated mass properties, grasp point, the capture-instant
# states (capture_state), torque limit 0.6 N m, PSO settings (eq. 50), gains Kd = 6, Kp = 10.
# OUR CHOICE, not the paper's (it gives no approach): initial joints and base state, target
# initial state (its capture-instant attitude and rates, placed 0.3 m ahead of the initial
# end-effector along the contact normal), target shape, grasp orientation and normal, contact
# law, capture task timing, weights w1 w2, search box, stop threshold, rates and sim settings.
# Schema: docs/scenarios.md.
name: wang7dof-50
description: 7-DOF capture and detumble of a 20 kg target, estimate offset 50 % (detumble.md §5)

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
  mass_kg: 20
  inertia_kgm2: [8.4, 12.18, 12.84]
  shape:                              # ours: the grasp point lies on the top (+z) face
    box_size_m: [1.0, 0.8, 0.855]
  position_m: [1.2458, -1.1994, -2.9328]  # ours: grasp point 0.3 m below the initial ee
  euler_zyx_rad: [0.1554, 0, 0]       # the paper's capture-instant attitude
  euler_rates_rad_s: [-0.06, 0, 0]    # and rates
  velocity_m_s: [0, 0, 0]
  grasp:
    point_m: [-0.35, 0, 0.4275]       # rho_tg (paper)
    normal: [0, 0, -1]                # ours: approach from above the top face
    quaternion_wxyz: [0, 1, 0, 0]     # ours: G = T turned 180 deg about x, so the tool axis z_G = -z_T

estimate:
  offset: 0.5                         # 30 kg, diag(12.60, 18.27, 19.26) (paper)

contact:
  model: herbert-mcwhannell
  stiffness_n_per_m_pow_a: 1.0e9
  exponent: 1.5
  restitution: 0.9
  tip_radius_m: 0.03
  latch: true
  substep_s: 1.0e-5

capture:
  duration_s: 23.6                    # ours: the paper's capture instant t*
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
  search_box:                         # ours (the paper gives none): alpha_s + [-0.1, 0.01], beta/gamma +-0.05. The target
    # spins towards negative alpha, so it stops there; a +-0.5 rad box finds the same optimum
    # but the paper's PSO then needs 15-40 % more iterations to converge (docs/detumble.md).
    final_euler_min_rad: [0.0554, -0.05, -0.05]
    final_euler_max_rad: [0.1654, 0.05, 0.05]
    duration_min_s: 0.1
    duration_max_s: 60
  pso: {particles: 10, iterations: 100, c1: 1.496, c2: 1.496, w_max: 0.7298, w_min: 0.4, seed: 1}
  stop_rate_rad_s: 1.0e-3
  hold_time_s: 2.0
  capture_state:                      # the paper's first case, t* = 23.60 s (the paper gives
                                      # these for the first case only; assumed the same here)
    time_s: 23.60
    base_quaternion_wxyz: [0.9547, -0.0979, 0.2807, 0.0104]
    base_angular_velocity_rad_s: [3.883e-3, -6.085e-3, 1.467e-3]
    target_euler_zyx_rad: [0.1554, 0, 0]
    target_euler_rates_rad_s: [-0.06, 0, 0]

control:
  rate_hz: 100
  base: {kd_per_s: 6, kp_per_s2: 10}
  ee: {kd_per_s: 6, kp_per_s2: 10}

sim:
  dt_s: 0.001
  end_time_s: 90
  watchdog_s: 0.5
