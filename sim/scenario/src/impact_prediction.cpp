#include "grapple/scenario/impact_prediction.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace grapple::scenario {
namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

ImpactPrediction predictImpact(const Scenario& s, const Eigen::VectorXd& theta_rad,
                               const contact::ContactLaw& law, double approach_speed_m_s) {
  const model::Model& m = *s.robot.model;
  if (theta_rad.size() != m.nj()) {
    throw ScenarioError(s.file + ": expected " + std::to_string(m.nj()) + " joint angles, got " +
                        std::to_string(theta_rad.size()));
  }
  for (int j = 0; j < m.nj(); ++j) {
    if (!std::isfinite(theta_rad[j]) || theta_rad[j] < s.robot.lower_rad[j] ||
        theta_rad[j] > s.robot.upper_rad[j]) {
      throw ScenarioError(s.file + ": joint " + m.jointNames()[j] + " angle " +
                          num(theta_rad[j] * 180.0 / M_PI) + " deg is outside its limits [" +
                          num(s.robot.lower_rad[j] * 180.0 / M_PI) + ", " +
                          num(s.robot.upper_rad[j] * 180.0 / M_PI) + "] deg");
    }
  }
  model::State state = s.robot.initialState();
  state.theta_rad = theta_rad;
  model::Data data(m);

  const Target& t = s.target;
  const Eigen::Matrix3d R_IT = t.q_IT.toRotationMatrix();
  ImpactPrediction out;
  out.u_n_I = R_IT * t.u_n_T;
  out.r_tp_I = R_IT * t.p_TG_T_m;
  const Eigen::Matrix3d I_t_I = R_IT * t.truth.I_kgm2 * R_IT.transpose();

  out.m_e_kg = model::effectiveMass(m, data, state, s.robot.endEffector(), out.u_n_I);  // eq. 4
  out.iem_kg = model::integratedEffectiveMass(out.m_e_kg, t.truth.mass_kg, I_t_I, out.r_tp_I,
                                              out.u_n_I);  // eq. 14
  const Eigen::Vector3d v_tp_I = t.v_T_I_m_s + t.w_T_I_rad_s.cross(out.r_tp_I);
  out.v0_m_s = approach_speed_m_s - out.u_n_I.dot(v_tp_I);  // u_n . (v_e - v_tp), eq. 22
  if (!(out.v0_m_s > 0.0)) {
    throw ScenarioError(s.file + ": no impact: relative normal velocity v0 = " + num(out.v0_m_s) +
                        " m/s (approach speed " + num(approach_speed_m_s) + " m/s)");
  }
  if (!(std::isfinite(out.m_e_kg) && out.m_e_kg > 0.0 && std::isfinite(out.iem_kg) && out.iem_kg > 0.0)) {
    throw ScenarioError(s.file + ": effective mass is not finite at this configuration (m_e = " +
                        num(out.m_e_kg) + " kg)");
  }
  out.delta_max_m = contact::maxDeformation(law, out.iem_kg, out.v0_m_s);
  out.fmax_closed_form_n = contact::peakForceClosedForm(law, out.iem_kg, out.v0_m_s);
  out.fmax_exact_n = contact::peakForceExact(law, out.iem_kg, out.v0_m_s).force_n;
  return out;
}

}  // namespace grapple::scenario
