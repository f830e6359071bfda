#include "grapple/detumble/euler.hpp"

namespace grapple::detumble {

Eigen::Vector3d eulerTorque(const Eigen::Matrix3d& inertia_B_kgm2, const Eigen::Vector3d& w_B,
                            const Eigen::Vector3d& w_dot_B) {
  const Eigen::Vector3d h_B = inertia_B_kgm2 * w_B;
  return inertia_B_kgm2 * w_dot_B + w_B.cross(h_B);
}

}  // namespace grapple::detumble
