// loadUrdf: urdfdom parses, ModelBuilder validates and merges. urdfdom reports its own errors
// through console_bridge, so they are captured and put into the ModelError message.
#include <console_bridge/console.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <grapple/model/model.hpp>
#include <mutex>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

namespace grapple::model {
namespace {

// Collects urdfdom's messages while parsing (console_bridge's handler is process-global).
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::mutex g_parse_mutex;

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

const char* typeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

Inertia inertiaOf(const urdf::Link& link, const std::string& path) {
  Inertia in;
  if (!link.inertial) return in;  // massless link (allowed for fixed frames)
  const urdf::Inertial& u = *link.inertial;
  if (!(u.mass > 0.0))
    throw ModelError(fmt::format("{}: link '{}': mass {} kg must be positive", path, link.name, u.mass));
  const Eigen::Isometry3d X = toIsometry(u.origin);
  Eigen::Matrix3d I;
  I << u.ixx, u.ixy, u.ixz, u.ixy, u.iyy, u.iyz, u.ixz, u.iyz, u.izz;
  in.mass_kg = u.mass;
  in.c_m = X.translation();
  in.I_c_kgm2 = X.linear() * I * X.linear().transpose();  // <inertial><origin rpy> rotates the axes
  return in;
}

void addSubtree(const urdf::ModelInterface& um, const urdf::Link& link, ModelBuilder& b,
                const std::string& path) {
  for (const urdf::JointSharedPtr& jp : link.child_joints) {
    const urdf::Joint& j = *jp;
    urdf::LinkConstSharedPtr child = um.getLink(j.child_link_name);
    if (!child) throw ModelError(fmt::format("{}: joint '{}': child link '{}' missing", path, j.name, j.child_link_name));
    const Eigen::Isometry3d X = toIsometry(j.parent_to_joint_origin_transform);
    const Inertia in = inertiaOf(*child, path);
    switch (j.type) {
      case urdf::Joint::FIXED:
        b.addFixed(j.name, link.name, X, child->name, in);
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        const double inf = std::numeric_limits<double>::infinity();
        double lo = -inf, hi = inf, effort = inf;
        if (j.limits) {
          if (j.type == urdf::Joint::REVOLUTE) {
            lo = j.limits->lower;
            hi = j.limits->upper;
          }
          if (j.limits->effort > 0.0) effort = j.limits->effort;
        }
        const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
        b.addRevolute(j.name, link.name, X, axis, child->name, in, lo, hi, effort);
        break;
      }
      default:
        throw ModelError(fmt::format("{}: joint '{}' has unsupported type '{}' (revolute, continuous, fixed only)",
                                     path, j.name, typeName(j.type)));
    }
    for (const urdf::CollisionSharedPtr& c : child->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::SPHERE) continue;
      const auto& s = static_cast<const urdf::Sphere&>(*c->geometry);
      b.addCollisionSphere(child->name, toIsometry(c->origin).translation(), s.radius);
    }
    addSubtree(um, *child, b, path);
  }
}

}  // namespace

Model loadUrdf(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(fmt::format("{}: cannot open URDF file (missing or unreadable)", path));
  std::stringstream ss;
  ss << in.rdbuf();
  urdf::ModelInterfaceSharedPtr um;
  std::string messages;
  {
    std::lock_guard<std::mutex> lock(g_parse_mutex);
    CaptureHandler handler;
    console_bridge::useOutputHandler(&handler);
    um = urdf::parseURDF(ss.str());
    console_bridge::restorePreviousOutputHandler();
    messages = handler.messages;
  }
  if (!um)
    throw ModelError(fmt::format("{}: malformed URDF or not a tree: {}", path,
                                 messages.empty() ? std::string("urdfdom gave no reason") : messages));
  urdf::LinkConstSharedPtr root = um->getRoot();
  if (!root) throw ModelError(fmt::format("{}: no root link", path));
  try {
    ModelBuilder b(um->getName(), path);
    b.setBase(root->name, inertiaOf(*root, path));
    for (const urdf::CollisionSharedPtr& c : root->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::SPHERE) continue;
      const auto& s = static_cast<const urdf::Sphere&>(*c->geometry);
      b.addCollisionSphere(root->name, toIsometry(c->origin).translation(), s.radius);
    }
    addSubtree(*um, *root, b, path);
    return b.finalize();
  } catch (const ModelError& e) {
    const std::string what = e.what();
    if (what.find(path) != std::string::npos) throw;  // already names the file
    throw ModelError(fmt::format("{}: {}", path, what));
  }
}

}  // namespace grapple::model
