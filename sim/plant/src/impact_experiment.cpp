#include "grapple/plant/impact_experiment.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "grapple/plant/plant.hpp"

namespace grapple::plant {

scenario::ImpactPrediction setUpImpact(Plant& plant, const Eigen::VectorXd& theta_rad, double speed, double gap_m,
                                       double* ee_speed_error_m_s) {
  const scenario::Scenario& s = plant.scenario();
  // The model's prediction (also validates theta and v0).
  const scenario::ImpactPrediction pred = scenario::predictImpact(s, theta_rad, plant.law(), speed);
  const model::Model& m = plant.model();
  model::Data d(m);
  // Joint rates: the linear rows of J_f (zero momentum, eq. 29) give the tip velocity v u_n.
  model::State st = s.robot.initialState();
  st.theta_rad = theta_rad;
  st.theta_dot_rad_s.setZero();
  st.v_B_I.setZero();
  st.w_B_I.setZero();
  Eigen::MatrixXd J_f(6, m.nj());
  model::Vector6d drift;
  const model::PointRef ee = s.robot.endEffector();
  model::generalizedJacobian(m, d, st, ee, J_f, drift);
  const Eigen::MatrixXd J_v = J_f.topRows<3>();
  const Eigen::Vector3d v_des = speed * pred.u_n_I;
  st.theta_dot_rad_s = J_v.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(v_des);
  const double err = (J_v * st.theta_dot_rad_s - v_des).norm();
  if (ee_speed_error_m_s) *ee_speed_error_m_s = err;
  if (!(err < 1e-6 * speed)) {
    throw PlantError("impact experiment: J_f cannot move the end-effector along u_n at this configuration (error " +
                     std::to_string(err) + " m/s)");
  }
  const model::Vector6d base = model::baseTwistFromMomentum(m, d, st, model::Momentum{});
  st.v_B_I = base.head<3>();
  st.w_B_I = base.tail<3>();
  plant.setRobotState(st);
  // Target at its initial attitude and rates, grasp point gap_m ahead of the tip sphere.
  model::forwardKinematics(m, d, st);
  const Eigen::Vector3d p_tip = model::pointPose(m, d, ee).translation();
  const scenario::Target& t = s.target;
  const Eigen::Vector3d p_G = p_tip + (plant.tipRadius_m() + gap_m) * pred.u_n_I;
  plant.setTargetState(p_G - pred.r_tp_I, t.q_IT, t.v_T_I_m_s, t.w_T_I_rad_s);
  return pred;
}

ImpactExperimentResult runImpactExperiment(const scenario::Scenario& scenario_in, const Eigen::VectorXd& theta_rad,
                                           const contact::ContactLaw& law, double speed,
                                           const ImpactExperimentOptions& o) {
  contact::validate(law);
  scenario::Scenario s = scenario_in;
  s.contact.law = law;
  s.contact.latch = false;
  PlantOptions po;
  po.substep_s = o.substep_s;
  po.latch = false;
  Plant plant(s, po);
  ImpactExperimentResult r;
  const scenario::ImpactPrediction pred = setUpImpact(plant, theta_rad, speed, o.gap_m, &r.ee_speed_error_m_s);

  const double dt = plant.dt_s();
  while (plant.time_s() < o.max_time_s) {
    if (!plant.step(dt)) throw PlantError("impact experiment: " + plant.fault());
    const auto& eps = plant.episodes();
    if (!eps.empty() && !eps.front().active) break;
  }
  const auto& eps = plant.episodes();
  if (!eps.empty()) {
    const ContactEpisode& e = eps.front();
    r.separated = !e.active;
    r.fmax_n = e.peak_force_n;
    r.contact_duration_s = e.duration_s;
    r.impulse_n_s = e.impulse_n_s;
    r.v0_m_s = e.onset_velocity_m_s;
    r.exit_rate_m_s = e.exit_rate_m_s;
  }
  r.iem_kg = pred.iem_kg;
  r.v0_model_m_s = pred.v0_m_s;
  r.fmax_model_exact_n = pred.fmax_exact_n;
  r.fmax_model_closed_form_n = pred.fmax_closed_form_n;
  r.substeps = plant.contactSubsteps();
  r.substep_s = plant.substep_s();
  r.tip_radius_m = plant.tipRadius_m();
  return r;
}

}  // namespace grapple::plant
