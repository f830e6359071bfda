#include "grapple/model/euler_zyx.hpp"

#include <algorithm>
#include <cmath>

namespace grapple::model {

Eigen::Quaterniond quaternionFromEulerZyx(const Eigen::Vector3d& e) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(e[0], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(e[1], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(e[2], Eigen::Vector3d::UnitX());
  return q.normalized();
}

Eigen::Vector3d eulerZyxFromQuaternion(const Eigen::Quaterniond& q_IT) {
  const Eigen::Matrix3d R = q_IT.normalized().toRotationMatrix();
  // R = Rz(a) Ry(b) Rx(g): R(2,0) = -sin b, R(1,0)/R(0,0) = tan a, R(2,1)/R(2,2) = tan g.
  const double sb = std::max(-1.0, std::min(1.0, -R(2, 0)));
  return {std::atan2(R(1, 0), R(0, 0)), std::asin(sb), std::atan2(R(2, 1), R(2, 2))};
}

Eigen::Matrix3d rotationZyx(const Eigen::Vector3d& phi_rad) {
  const double ca = std::cos(phi_rad.x()), sa = std::sin(phi_rad.x());
  const double cb = std::cos(phi_rad.y()), sb = std::sin(phi_rad.y());
  const double cg = std::cos(phi_rad.z()), sg = std::sin(phi_rad.z());
  Eigen::Matrix3d R;
  R << ca * cb, ca * sb * sg - sa * cg, ca * sb * cg + sa * sg,  //
      sa * cb, sa * sb * sg + ca * cg, sa * sb * cg - ca * sg,   //
      -sb, cb * sg, cb * cg;
  return R;
}

Eigen::Matrix3d eulerRateToInertial(const Eigen::Vector3d& phi_rad) {
  const double ca = std::cos(phi_rad.x()), sa = std::sin(phi_rad.x());
  const double cb = std::cos(phi_rad.y()), sb = std::sin(phi_rad.y());
  Eigen::Matrix3d J;
  J << 0.0, -sa, ca * cb,  //
      0.0, ca, sa * cb,    //
      1.0, 0.0, -sb;
  return J;
}

Eigen::Matrix3d eulerRateToInertialDot(const Eigen::Vector3d& phi_rad, const Eigen::Vector3d& phi_dot_rad_s) {
  const double ca = std::cos(phi_rad.x()), sa = std::sin(phi_rad.x());
  const double cb = std::cos(phi_rad.y()), sb = std::sin(phi_rad.y());
  const double ad = phi_dot_rad_s.x(), bd = phi_dot_rad_s.y();
  Eigen::Matrix3d Jd;
  Jd << 0.0, -ca * ad, -sa * cb * ad - ca * sb * bd,  //
      0.0, -sa * ad, ca * cb * ad - sa * sb * bd,     //
      0.0, 0.0, -cb * bd;
  return Jd;
}

Eigen::Vector3d angularVelocityFromEulerRates(const Eigen::Vector3d& phi_rad, const Eigen::Vector3d& phi_dot_rad_s) {
  return eulerRateToInertial(phi_rad) * phi_dot_rad_s;
}

Eigen::Vector3d bodyRateFromEulerRates(const Eigen::Vector3d& phi, const Eigen::Vector3d& r) {
  const double sb = std::sin(phi.y()), cb = std::cos(phi.y());
  const double sg = std::sin(phi.z()), cg = std::cos(phi.z());
  return {r.z() - sb * r.x(), cg * r.y() + sg * cb * r.x(), -sg * r.y() + cg * cb * r.x()};
}

}  // namespace grapple::model
