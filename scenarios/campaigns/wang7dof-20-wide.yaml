# The dispersions of issue 17's acceptance campaign on the first Wang mission: the estimate's
# inertia offset 0-50 % (the paper's case is 20 %), the target's Euler rates +-20 % around the
# paper's (-0.06, 0, 0) rad/s (its spin about z; the other two rates are 0 in the paper and stay
# 0), the approach speed 0.03-0.08 m/s (the scenario's 0.05), the contact's restitution
# 0.5-0.95 (0.9). OUR CHOICES: the ranges are the issue's, uniform each. The pass bounds are
# issue 10's (STABILIZED, true target torque within the 0.6 N m limit + 5 %, base settled below
# 1e-3 rad/s, tracking within 2e-3 m and 1e-3) plus the measured peak force within 10 % of the
# plan's prediction. docs/campaigns.md has its results.
name: wang7dof-20-wide
scenario: ../wang7dof-20.yaml
runs: 200
seed: 17
dispersions:
  estimate.offset: {uniform: [0.0, 0.5]}
  target.euler_rates_rad_s[0]: {uniform: [-0.072, -0.048]}
  capture.approach_speed_m_s: {uniform: [0.03, 0.08]}
  contact.restitution: {uniform: [0.5, 0.95]}
pass:
  outcome: STABILIZED
  max_abs_ee_torque_nm: {max: 0.63}
  max_base_rate_settled_rad_s: {max: 1.0e-3}
  max_ee_pos_err_m: {max: 2.0e-3}
  max_ee_att_err: {max: 1.0e-3}
  fmax_error: {min: -0.1, max: 0.1}
