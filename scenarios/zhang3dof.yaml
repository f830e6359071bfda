# Zhang, "Configuration Optimization for Free-Floating Space Robot Capturing Tumbling Target",
# Aerospace 9(2):69, 2022, Section 5.1 (capture.md §5): planar 3-DOF robot, trajectory case of
# Table 4 with the null-space IEM optimization on. Schema: docs/scenarios.md.
name: zhang3dof
description: Planar 3-DOF capture of a spinning 200 kg target, IEM optimization on (capture.md §5)

robot:
  urdf: robots/zhang3dof.urdf
  end_effector_link: ee             # tip of link 3
  tip_offset_m: [0, 0, 0]
  initial_joints_deg: [0, 150, -100]  # Table 4 initial configuration
  base:                             # base CoM at the origin, at rest
    position_m: [0, 0, 0]
    quaternion_wxyz: [1, 0, 0, 0]
    velocity_m_s: [0, 0, 0]
    angular_velocity_rad_s: [0, 0, 0]

target:
  mass_kg: 200
  inertia_kgm2: [100, 100, 100]
  # Contact geometry (ours: the paper gives none): the grasp point lies on the -x face.
  shape:
    box_size_m: [0.5, 0.5, 0.5]
  position_m: [2.75, 1.45, 0]
  euler_zyx_deg: [0, 0, 0]
  velocity_m_s: [0, 0, 0]
  angular_velocity_deg_s: [0, 0, 2]  # one turn in 180 s
  grasp:
    point_m: [-0.25, 0.15, 0]        # r_tp; capture point [2.5, 1.6, 0] m at the initial attitude
    normal: [1, 0, 0]                # u_n: approach direction, into the target (target x axis)
    quaternion_wxyz: [1, 0, 0, 0]

estimate:
  offset: 0.0                        # the paper's capture study uses the true target

contact:
  model: herbert-mcwhannell
  stiffness_n_per_m_pow_a: 1.0e9
  exponent: 1.5
  restitution: 0.9
  tip_radius_m: 0.03                 # the ee collision sphere of robots/zhang3dof.urdf
  latch: true
  substep_s: 1.0e-5                  # an impact lasts about 1.3 ms here

capture:
  duration_s: 180                    # the target turns exactly once
  task: position                     # planar: 2-D position task, one redundant DOF
  optimize: true
  gain_rho: 0.03                     # capture.md §5: 0.02-0.05 reach M_ie ~ 1.24 kg
  approach_speed_m_s: 0.2
  plan_rate_hz: 1
  sample_rate_hz: 2                  # ours: a slow 180 s approach; 2 Hz keeps the plan near 36 kB

control:
  rate_hz: 100

sim:
  dt_s: 0.001
  end_time_s: 190
  watchdog_s: 0.5
