// Model accessors and ModelBuilder: validation, fixed-link merging, freezing.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <fmt/format.h>
#include <grapple/model/model.hpp>

namespace grapple::model {
namespace {

std::string vec(const Eigen::Vector3d& v) { return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z()); }

Eigen::Matrix3d parallelAxis(const Eigen::Vector3d& d) {
  return d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose();
}

// Mass properties of one link: mass >= 0; a massive link needs a symmetric positive-definite
// inertia that satisfies the triangle inequality (physically realizable).
void checkInertia(const Inertia& in, const std::string& link) {
  if (!std::isfinite(in.mass_kg) || in.mass_kg < 0.0)
    throw ModelError(fmt::format("link '{}': mass {} kg is negative or not finite", link, in.mass_kg));
  if (!in.c_m.allFinite() || !in.I_c_kgm2.allFinite())
    throw ModelError(fmt::format("link '{}': inertia or CoM not finite", link));
  const Eigen::Matrix3d& I = in.I_c_kgm2;
  const double scale = std::max(1e-300, I.cwiseAbs().maxCoeff());
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw ModelError(fmt::format("link '{}': inertia is not symmetric", link));
  if (in.mass_kg == 0.0) {
    if (I.cwiseAbs().maxCoeff() != 0.0)
      throw ModelError(fmt::format("link '{}': zero mass with non-zero inertia", link));
    return;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = es.eigenvalues();
  if (!(ev.minCoeff() > 0.0))
    throw ModelError(fmt::format(
        "link '{}': inertia is not positive definite (eigenvalues {}, ixx {} iyy {} izz {} "
        "ixy {} ixz {} iyz {})",
        link, vec(ev), I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
  const double tol = 1e-9 * ev.sum();
  if (ev(0) + ev(1) < ev(2) - tol || ev(0) + ev(2) < ev(1) - tol || ev(1) + ev(2) < ev(0) - tol)
    throw ModelError(fmt::format(
        "link '{}': principal inertias {} violate the triangle inequality", link, vec(ev)));
}

void checkRotation(const Eigen::Matrix3d& R, const std::string& what) {
  if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      R.determinant() < 0.0)
    throw ModelError(fmt::format("{}: origin rotation is not a rotation", what));
}

}  // namespace

// ---------------------------------------------------------------- Model

int Model::jointIndex(const std::string& joint_name) const {
  for (std::size_t k = 0; k < joint_names_.size(); ++k)
    if (joint_names_[k] == joint_name) return static_cast<int>(k);
  throw ModelError(fmt::format("model '{}' ({}): no moving joint named '{}'", name_, source_, joint_name));
}

bool Model::hasLink(const std::string& link_name) const {
  for (const Frame& f : frames_)
    if (f.link == link_name) return true;
  return false;
}

int Model::bodyIndex(const std::string& link_name) const {
  for (const Frame& f : frames_)
    if (f.link == link_name) return f.body;
  throw ModelError(fmt::format("model '{}' ({}): no link named '{}'", name_, source_, link_name));
}

PointRef Model::point(const std::string& link_name, const Eigen::Vector3d& offset_m) const {
  for (const Frame& f : frames_) {
    if (f.link != link_name) continue;
    PointRef p;
    p.body = f.body;
    p.p_body_m = f.p_BL_B + f.R_BL * offset_m;
    p.R_BF = f.R_BL;
    return p;
  }
  throw ModelError(fmt::format("model '{}' ({}): no link named '{}'", name_, source_, link_name));
}

State Model::zeroState() const {
  State s;
  s.theta_rad = Eigen::VectorXd::Zero(nj());
  s.theta_dot_rad_s = Eigen::VectorXd::Zero(nj());
  return s;
}

void Model::checkState(const State& s) const {
  if (s.theta_rad.size() != nj() || s.theta_dot_rad_s.size() != nj())
    throw ModelError(fmt::format("model '{}': state has {} joint angles and {} rates, model has {} joints",
                                 name_, s.theta_rad.size(), s.theta_dot_rad_s.size(), nj()));
  if (!s.p_B_I.allFinite() || !s.q_IB.coeffs().allFinite() || !s.v_B_I.allFinite() ||
      !s.w_B_I.allFinite() || !s.theta_rad.allFinite() || !s.theta_dot_rad_s.allFinite())
    throw ModelError(fmt::format("model '{}': state has non-finite values", name_));
  if (std::abs(s.q_IB.norm() - 1.0) > 1e-6)
    throw ModelError(fmt::format("model '{}': base quaternion norm {} is not 1", name_, s.q_IB.norm()));
}

// ---------------------------------------------------------------- ModelBuilder

ModelBuilder::ModelBuilder(std::string model_name, std::string source) {
  m_.name_ = std::move(model_name);
  m_.source_ = std::move(source);
}

void ModelBuilder::requireOpen(const char* what) const {
  if (finalized_) throw ModelError(fmt::format("ModelBuilder::{}: model already finalized", what));
  if (!has_base_ && std::string(what) != "setBase")
    throw ModelError(fmt::format("ModelBuilder::{}: setBase must come first", what));
}

void ModelBuilder::checkNewLink(const std::string& link) const {
  if (link.empty()) throw ModelError("empty link name");
  for (const Model::Frame& f : m_.frames_)
    if (f.link == link) throw ModelError(fmt::format("link '{}' defined twice (not a tree)", link));
}

const Model::Frame& ModelBuilder::frameOf(const std::string& link, const std::string& ctx) const {
  for (const Model::Frame& f : m_.frames_)
    if (f.link == link) return f;
  throw ModelError(fmt::format("{}: parent link '{}' does not exist", ctx, link));
}

int ModelBuilder::setBase(const std::string& link_name, const Inertia& inertia) {
  if (has_base_) throw ModelError(fmt::format("base set twice ('{}')", link_name));
  requireOpen("setBase");
  checkNewLink(link_name);
  checkInertia(inertia, link_name);
  Body b;
  b.name = link_name;
  b.inertia = inertia;
  m_.bodies_.push_back(b);
  m_.frames_.push_back({link_name, 0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()});
  has_base_ = true;
  return 0;
}

int ModelBuilder::addRevolute(const std::string& joint_name, const std::string& parent_link,
                              const Eigen::Isometry3d& X_PJ, const Eigen::Vector3d& axis,
                              const std::string& child_link, const Inertia& inertia,
                              double lower_rad, double upper_rad, double effort_Nm) {
  requireOpen("addRevolute");
  const std::string ctx = fmt::format("joint '{}'", joint_name);
  for (const std::string& j : joint_names_all_)
    if (j == joint_name) throw ModelError(fmt::format("{} defined twice", ctx));
  checkNewLink(child_link);
  const Model::Frame& pf = frameOf(parent_link, ctx);
  checkRotation(X_PJ.linear(), ctx);
  if (!X_PJ.translation().allFinite()) throw ModelError(fmt::format("{}: origin not finite", ctx));
  if (!axis.allFinite() || axis.norm() < 1e-12)
    throw ModelError(fmt::format("{}: zero axis {}", ctx, vec(axis)));
  if (std::isnan(lower_rad) || std::isnan(upper_rad) || lower_rad > upper_rad)
    throw ModelError(fmt::format("{}: limits lower {} > upper {}", ctx, lower_rad, upper_rad));
  if (std::isnan(effort_Nm) || effort_Nm < 0.0)
    throw ModelError(fmt::format("{}: negative effort limit {}", ctx, effort_Nm));
  checkInertia(inertia, child_link);
  Body b;
  b.name = child_link;
  b.parent = pf.body;
  b.joint_name = joint_name;
  b.R_PJ = pf.R_BL * X_PJ.linear();
  b.p_PJ_P = pf.p_BL_B + pf.R_BL * X_PJ.translation();
  b.axis_B = axis.normalized();
  b.inertia = inertia;
  const int idx = static_cast<int>(m_.bodies_.size());
  m_.bodies_.push_back(b);
  m_.frames_.push_back({child_link, idx, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()});
  joint_names_all_.push_back(joint_name);
  lower_.push_back(lower_rad);
  upper_.push_back(upper_rad);
  effort_.push_back(effort_Nm == 0.0 ? std::numeric_limits<double>::infinity() : effort_Nm);
  return idx;
}

void ModelBuilder::addFixed(const std::string& joint_name, const std::string& parent_link,
                            const Eigen::Isometry3d& X_PL, const std::string& child_link,
                            const Inertia& inertia) {
  requireOpen("addFixed");
  const std::string ctx = fmt::format("fixed joint '{}'", joint_name);
  checkNewLink(child_link);
  const Model::Frame& pf = frameOf(parent_link, ctx);
  checkRotation(X_PL.linear(), ctx);
  if (!X_PL.translation().allFinite()) throw ModelError(fmt::format("{}: origin not finite", ctx));
  checkInertia(inertia, child_link);
  Model::Frame f{child_link, pf.body, pf.R_BL * X_PL.linear(), pf.p_BL_B + pf.R_BL * X_PL.translation()};
  if (inertia.mass_kg > 0.0) {  // lump into the body (parallel-axis theorem)
    Inertia& bi = m_.bodies_[static_cast<std::size_t>(f.body)].inertia;
    const double m1 = bi.mass_kg, m2 = inertia.mass_kg, m = m1 + m2;
    const Eigen::Vector3d c2 = f.p_BL_B + f.R_BL * inertia.c_m;
    const Eigen::Vector3d c = (m1 * bi.c_m + m2 * c2) / m;
    const Eigen::Matrix3d I2 = f.R_BL * inertia.I_c_kgm2 * f.R_BL.transpose();
    bi.I_c_kgm2 = bi.I_c_kgm2 + m1 * parallelAxis(bi.c_m - c) + I2 + m2 * parallelAxis(c2 - c);
    bi.c_m = c;
    bi.mass_kg = m;
  }
  m_.frames_.push_back(f);
}

void ModelBuilder::addCollisionSphere(const std::string& link_name, const Eigen::Vector3d& center_link_m,
                                      double radius_m) {
  requireOpen("addCollisionSphere");
  const Model::Frame& f = frameOf(link_name, fmt::format("collision sphere of '{}'", link_name));
  if (!(radius_m > 0.0) || !std::isfinite(radius_m) || !center_link_m.allFinite())
    throw ModelError(fmt::format("link '{}': collision sphere radius {} must be positive", link_name, radius_m));
  m_.spheres_.push_back({link_name, f.body, f.p_BL_B + f.R_BL * center_link_m, radius_m});
}

Model ModelBuilder::finalize() {
  requireOpen("finalize");
  double total = 0.0;
  for (const Body& b : m_.bodies_) {
    if (!(b.inertia.mass_kg > 0.0))
      throw ModelError(fmt::format("model '{}' ({}): moving link '{}' has no mass (give it an <inertial>)",
                                   m_.name_, m_.source_, b.name));
    checkInertia(b.inertia, b.name);
    total += b.inertia.mass_kg;
  }
  m_.total_mass_ = total;
  const int nj = static_cast<int>(joint_names_all_.size());
  m_.joint_names_ = joint_names_all_;
  m_.lower_ = Eigen::Map<const Eigen::VectorXd>(lower_.data(), nj);
  m_.upper_ = Eigen::Map<const Eigen::VectorXd>(upper_.data(), nj);
  m_.effort_ = Eigen::Map<const Eigen::VectorXd>(effort_.data(), nj);
  finalized_ = true;
  return m_;
}

}  // namespace grapple::model
