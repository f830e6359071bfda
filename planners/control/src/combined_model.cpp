#include "grapple/control/combined_model.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fmt/format.h>

namespace grapple::control {

void checkTargetMass(const TargetMassProperties& t, const char* where) {
  if (!(std::isfinite(t.mass_kg) && t.mass_kg > 0.0))
    throw ControlError(fmt::format("{}: target mass {} kg (must be finite and > 0)", where, t.mass_kg));
  const Eigen::Matrix3d& I = t.I_T_kgm2;
  if (!I.allFinite()) throw ControlError(fmt::format("{}: target inertia is not finite", where));
  const double scale = std::max(1e-300, I.cwiseAbs().maxCoeff());
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw ControlError(fmt::format("{}: target inertia is not symmetric", where));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = es.eigenvalues();
  if (!(ev.minCoeff() > 0.0))
    throw ControlError(fmt::format(
        "{}: target inertia is not positive definite (eigenvalues [{}, {}, {}] kg m^2)", where,
        ev(0), ev(1), ev(2)));
  const double tol = 1e-9 * ev.sum();
  if (ev(0) + ev(1) < ev(2) - tol)
    throw ControlError(fmt::format(
        "{}: target principal inertias [{}, {}, {}] violate the triangle inequality", where, ev(0),
        ev(1), ev(2)));
}

namespace {
void checkGrasp(const detumble::GraspGeometry& g, const char* where) {
  if (!g.p_T_I_m.allFinite() || !g.p_TE_T_m.allFinite() || !g.R_TE.allFinite())
    throw ControlError(fmt::format("{}: grasp geometry is not finite", where));
  if ((g.R_TE.transpose() * g.R_TE - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      g.R_TE.determinant() < 0.0)
    throw ControlError(fmt::format("{}: grasp.R_TE is not a rotation", where));
}
}  // namespace

Eigen::Isometry3d targetPoseInBody(const model::PointRef& ee, const detumble::GraspGeometry& g) {
  Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();
  const Eigen::Matrix3d R_ET = g.R_TE.transpose();
  X_BT.linear() = ee.R_BF * R_ET;
  X_BT.translation() = ee.p_body_m - ee.R_BF * (R_ET * g.p_TE_T_m);  // CoM at -p_TE from E
  return X_BT;
}

model::Model combinedModel(const model::Model& robot, const model::PointRef& ee,
                           const TargetMassProperties& target,
                           const detumble::GraspGeometry& grasp) {
  constexpr const char* where = "combinedModel";
  checkTargetMass(target, where);
  checkGrasp(grasp, where);
  if (ee.body < 0 || ee.body >= robot.bodyCount())
    throw ControlError(fmt::format("{}: end-effector body {} not in model '{}' ({} bodies)", where,
                                   ee.body, robot.name(), robot.bodyCount()));
  if (!ee.p_body_m.allFinite() || !ee.R_BF.allFinite())
    throw ControlError(fmt::format("{}: end-effector point is not finite", where));
  // Rebuild the robot body by body (same order, hence same coordinates), then attach the
  // target as a fixed link of the end-effector body.
  model::ModelBuilder b(robot.name() + "+target", robot.source());
  b.setBase(robot.body(0).name, robot.body(0).inertia);
  for (int i = 1; i < robot.bodyCount(); ++i) {
    const model::Body& body = robot.body(i);
    Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
    X_PJ.linear() = body.R_PJ;
    X_PJ.translation() = body.p_PJ_P;
    b.addRevolute(body.joint_name, robot.body(body.parent).name, X_PJ, body.axis_B, body.name,
                  body.inertia, robot.jointLowerLimits_rad()[i - 1],
                  robot.jointUpperLimits_rad()[i - 1], robot.jointEffortLimits_Nm()[i - 1]);
  }
  std::string link = "captured_target";
  while (true) {  // a name no body of the robot uses
    bool used = false;
    for (const model::Body& body : robot.bodies()) used = used || body.name == link;
    if (!used) break;
    link += "_";
  }
  model::Inertia in;
  in.mass_kg = target.mass_kg;
  in.I_c_kgm2 = target.I_T_kgm2;
  b.addFixed(link + "_grasp", robot.body(ee.body).name, targetPoseInBody(ee, grasp), link, in);
  return b.finalize();
}

}  // namespace grapple::control
