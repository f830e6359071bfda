# A Monte Carlo campaign on the first Wang mission (docs/campaigns.md): what is not known
# exactly, dispersed. OUR CHOICES throughout (neither paper has a campaign): the estimate's
# inertia offset 10-30 % (the paper's case is 20 %), the target's spin rate about its own z
# +-10 % around the paper's -0.06 rad/s, the approach speed 0.04-0.06 m/s and the contact's
# restitution among three values. The pass bounds are issue 10's: STABILIZED, the true target
# torque within the 0.6 N m limit (+5 %), the base settled below 1e-3 rad/s, the end-effector
# tracking within 2e-3 m and 1e-3.
name: wang7dof-20-dispersed
scenario: ../wang7dof-20.yaml
runs: 100
seed: 20261222
dispersions:
  estimate.offset: {uniform: [0.1, 0.3]}
  target.euler_rates_rad_s[0]: {normal: {mean: -0.06, sd: 0.003, min: -0.066, max: -0.054}}
  capture.approach_speed_m_s: {uniform: [0.04, 0.06]}
  contact.restitution: {values: [0.8, 0.9, 1.0]}
pass:
  outcome: STABILIZED
  max_abs_ee_torque_nm: {max: 0.63}
  max_base_rate_settled_rad_s: {max: 1.0e-3}
  max_ee_pos_err_m: {max: 2.0e-3}
  max_ee_att_err: {max: 1.0e-3}
