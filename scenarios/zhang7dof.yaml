# Zhang, "Configuration Optimization for Free-Floating Space Robot Capturing Tumbling Target",
# Aerospace 9(2):69, 2022, Section 5.2 (capture.md §6): the 7-DOF robot (OUR RECONSTRUCTION of
# its layout, robots/zhang7dof.urdf), trajectory case of Table 7 with the null-space IEM
# optimization on, position task. From the paper: robot lengths and masses, target mass,
# inertia, pose, rates and contact point, contact law, approach speed, initial configuration,
# task time. OURS: the robot's layout (reconstructed), the target's position (below), its
# shape, the grasp orientation, the gain, the estimate offset, the detumble phase, rates and
# sim settings. Schema: docs/scenarios.md.
name: zhang7dof
description: 7-DOF capture of a tumbling 200 kg target, IEM optimization on, position task (capture.md §6)

robot:
  urdf: robots/zhang7dof.urdf
  end_effector_link: ee
  tip_offset_m: [0, 0, 0]
  initial_joints_deg: [0, 90, 90, -90, 90, 90, 0]  # Table 7 initial configuration
  base:                               # base CoM at the origin, at rest
    position_m: [0, 0, 0]
    quaternion_wxyz: [1, 0, 0, 0]
    velocity_m_s: [0, 0, 0]
    angular_velocity_rad_s: [0, 0, 0]

target:
  mass_kg: 200
  inertia_kgm2: [100, 100, 100]
  # Ours (the paper models no geometry, only the contact point): the grasp point on the -x face
  # of a 0.5 x 0.34 x 0.24 m body. The end-effector starts 0.56 m from the target's CoM, so a
  # 0.5 m cube's corners (0.43 m out) sweep through the straight-line path: it hit at 94 s.
  shape:
    box_size_m: [0.5, 0.34, 0.24]
  # OURS, not capture.md §6's (2.3, -0.8, 2) m: with the reconstructed layout the paper's own
  # Table 7 final configurations put the end-effector near (2.08, 0.89, 0.44) m, 2.1-2.3 m from
  # that capture point (the layout is only IEM-equivalent to the paper's: the IEM cannot see a
  # reflection or turn of the whole arm). Here the capture point (the target turns 359.7 deg in
  # 157 s) is where the paper's baseline final configuration puts the end-effector at the start
  # base pose, (2.085, 0.890, 0.440) m; docs/capture.md.
  position_m: [2.335, 0.74, 0.34]
  euler_zyx_deg: [0, 0, 0]
  velocity_m_s: [0, 0, 0]
  angular_velocity_deg_s: [1, -0.5, 2]
  grasp:
    point_m: [-0.25, 0.15, 0.1]       # r_tp
    normal: [1, 0, 0]                 # u_n = target x, into the target
    # Ours: the end-effector's initial attitude (the paper's baseline and pose-task final
    # configurations keep it), so the pose task holds the tool attitude (0.27 deg off at the end).
    quaternion_wxyz: [0, 0.7071067811865476, 0.7071067811865476, 0]

estimate:
  offset: 0.2                         # ours (the paper's capture study knows the target; Wang's
                                      # first case): the planners and the controller see 240 kg,
                                      # 120 E. grapple-analyze capture --true-target plans as the paper

contact:
  model: herbert-mcwhannell
  stiffness_n_per_m_pow_a: 1.0e9
  exponent: 1.5
  restitution: 0.9
  tip_radius_m: 0.03                  # the ee collision sphere of robots/zhang7dof.urdf
  latch: true
  substep_s: 1.0e-5

capture:
  duration_s: 157                     # Table 7's task time
  task: position
  baseline_task: pose                 # Table 7 measures both tasks against the pose-task pseudo-inverse
  optimize: true
  gain_rho: 0.02                      # ours: closest to the paper's final configuration (0.01-0.05 all lower the IEM by 84.3-84.6 %)
  approach_speed_m_s: 0.2
  plan_rate_hz: 1
  sample_rate_hz: 2                   # ours: a slow 157 s approach

# Wang's detumbling on Zhang's robot and target (neither paper has this chain): all OURS.
detumble:
  torque_limit_nm: [2.0, 2.0, 2.0]    # ours: |L| = 100 kg m^2 x 0.04 rad/s = 4 N m s to remove
  bezier_degree: 4
  w1: 1.0
  w2: 1.0
  search_box:                         # ours: +-0.2 rad about the attitude at the latch
    final_euler_min_rad: [-0.2, -0.2, -0.2]
    final_euler_max_rad: [0.2, 0.2, 0.2]
    duration_min_s: 0.1
    duration_max_s: 60
  pso: {particles: 10, iterations: 100, c1: 1.496, c2: 1.496, w_max: 0.7298, w_min: 0.4, seed: 1}
  stop_rate_rad_s: 1.0e-3
  hold_time_s: 2.0

control:
  rate_hz: 100
  base: {kd_per_s: 6, kp_per_s2: 10}  # ours (Wang: 4 / 5): the base settles below 1e-3 rad/s 0.5 s after the latch of a 10x heavier target
  ee: {kd_per_s: 4, kp_per_s2: 5}     # Wang's

sim:
  dt_s: 0.001
  end_time_s: 200
  watchdog_s: 0.5
