#include "grapple/detumble/paper_cases.hpp"

#include <string>

namespace grapple::detumble {

DetumbleProblem paperCase(std::string_view name) {
  DetumbleProblem p;
  if (name == "20" || name == "50") {
    p.phi_start_rad = Eigen::Vector3d(0.1554, 0.0, 0.0);
    p.phi_dot_start_rad_s = Eigen::Vector3d(-0.06, 0.0, 0.0);  // alpha (z): a pure z spin
    p.inertia_B_kgm2 = name == "20" ? Eigen::Vector3d(10.08, 14.616, 15.408).asDiagonal()
                                    : Eigen::Vector3d(12.60, 18.27, 19.26).asDiagonal();
  } else if (name == "heavy") {
    p.phi_start_rad = Eigen::Vector3d(-0.1124, -0.6708, 0.3707);
    p.phi_dot_start_rad_s = Eigen::Vector3d(-0.0786, -0.0270, 0.0325);
    p.inertia_B_kgm2 = Eigen::Vector3d(18.45, 30.18, 32.84).asDiagonal();
  } else {
    throw DetumbleError("detumble: unknown case '" + std::string(name) +
                        "' (expected 20, 50 or heavy)");
  }
  p.torque_limit_Nm = Eigen::Vector3d::Constant(0.6);
  p.phi_f_lower_rad = p.phi_start_rad.array() - 0.5;
  p.phi_f_upper_rad = p.phi_start_rad.array() + 0.5;
  p.inner_offset_max_rad = Eigen::Vector3d::Constant(0.1);
  p.weight_time = 1.0;
  p.weight_effort = 0.0;
  p.degree = 4;
  return p;
}

}  // namespace grapple::detumble
