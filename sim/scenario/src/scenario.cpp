#include "grapple/scenario/scenario.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "yaml_reader.hpp"

namespace grapple::scenario {
namespace {

using detail::fail;
using detail::MapReader;
namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180.0;
constexpr double kUnitTolerance = 1e-3;  // quaternions and normals are given to ~4 digits

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Quaternion [w, x, y, z], |q| within kUnitTolerance of 1, then normalized.
Eigen::Quaterniond readQuaternion(MapReader& m, const std::string& key) {
  const Eigen::VectorXd q = m.vector(key, 4, std::nullopt);
  const double n = q.norm();
  if (std::abs(n - 1.0) > kUnitTolerance) {
    fail(m.file(), m.markOf(key), m.path(key),
         "quaternion is not unit (norm " + num(n) + ", tolerance " + num(kUnitTolerance) + ")",
         m.node(key));
  }
  return Eigen::Quaterniond(q[0] / n, q[1] / n, q[2] / n, q[3] / n);
}

Eigen::Vector3d readUnitVector(MapReader& m, const std::string& key) {
  const Eigen::Vector3d u = m.vector3(key, std::nullopt);
  const double n = u.norm();
  if (std::abs(n - 1.0) > kUnitTolerance) {
    fail(m.file(), m.markOf(key), m.path(key), "must be a unit vector (norm " + num(n) + ")", m.node(key));
  }
  return u / n;
}

struct Orientation {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  std::optional<Eigen::Vector3d> euler_zyx_rad;  // set when given as Euler angles
};

// One of `<prefix>quaternion_wxyz`, `<prefix>euler_zyx_rad`, `<prefix>euler_zyx_deg`; identity if none.
Orientation readOrientation(MapReader& m, const std::string& prefix = "") {
  const std::string kq = prefix + "quaternion_wxyz", kr = prefix + "euler_zyx_rad",
                    kd = prefix + "euler_zyx_deg";
  const int given = int(m.has(kq)) + int(m.has(kr)) + int(m.has(kd));
  if (given > 1) {
    fail(m.file(), m.mark(), m.path(kq), "give at most one of " + kq + ", " + kr + ", " + kd);
  }
  Orientation o;
  if (m.has(kq)) o.q = readQuaternion(m, kq);
  if (m.has(kr)) o.euler_zyx_rad = m.vector3(kr, std::nullopt);
  if (m.has(kd)) o.euler_zyx_rad = Eigen::Vector3d(m.vector3(kd, std::nullopt) * kDeg);
  if (o.euler_zyx_rad) o.q = quaternionFromEulerZyx(*o.euler_zyx_rad);
  return o;
}

// Inertia about the CoM: 3 numbers (diagonal) or 3 rows of 3; symmetric, positive definite and
// physically realizable (principal moments satisfy the triangle inequality).
Eigen::Matrix3d readInertia(MapReader& m, const std::string& key) {
  const YAML::Node v = m.node(key);
  const std::string path = m.path(key);
  const YAML::Mark mark = m.markOf(key);
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  if (v.IsSequence() && v.size() == 3 && v[0].IsScalar()) {
    for (int i = 0; i < 3; ++i) {
      I(i, i) = detail::scalarNumber(m.file(), v[i], path + "[" + std::to_string(i) + "]");
    }
  } else if (v.IsSequence() && v.size() == 3 && v[0].IsSequence()) {
    for (int r = 0; r < 3; ++r) {
      if (!v[r].IsSequence() || v[r].size() != 3) {
        fail(m.file(), mark, path + "[" + std::to_string(r) + "]", "expected a row of 3 numbers", v[r]);
      }
      for (int c = 0; c < 3; ++c) {
        I(r, c) = detail::scalarNumber(m.file(), v[r][c],
                                       path + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
      }
    }
  } else {
    fail(m.file(), mark, path, "expected 3 numbers (diagonal) or 3 rows of 3 numbers", v);
  }
  const double scale = I.cwiseAbs().maxCoeff();
  if (!((I - I.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) {
    fail(m.file(), mark, path, "inertia must be symmetric", v);
  }
  const Eigen::Vector3d lam = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  if (!(lam.minCoeff() > 0.0)) {
    fail(m.file(), mark, path,
         "inertia is not positive definite (eigenvalues " + num(lam[0]) + ", " + num(lam[1]) + ", " +
             num(lam[2]) + ")", v);
  }
  if (lam[2] > (lam[0] + lam[1]) * (1.0 + 1e-9)) {
    fail(m.file(), mark, path,
         "principal moments violate the triangle inequality (" + num(lam[0]) + " + " + num(lam[1]) +
             " < " + num(lam[2]) + ")", v);
  }
  return I;
}

fs::path folderOf(const std::string& file) {
  const fs::path p(file);
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

Robot readRobot(MapReader m, const std::string& file) {
  Robot r;
  const std::string urdf = m.string("urdf", std::nullopt);
  fs::path p(urdf);
  if (p.is_relative()) p = folderOf(file) / p;
  r.urdf_path = p.lexically_normal().string();
  if (!fs::is_regular_file(p)) {
    fail(file, m.markOf("urdf"), m.path("urdf"), "URDF file not found: " + r.urdf_path, m.node("urdf"));
  }
  try {
    r.model = std::make_shared<const model::Model>(model::loadUrdf(r.urdf_path));
  } catch (const model::ModelError& e) {
    fail(file, m.markOf("urdf"), m.path("urdf"), std::string("bad URDF: ") + e.what(), m.node("urdf"));
  }
  const model::Model& mdl = *r.model;
  const int nj = mdl.nj();

  r.end_effector_link = m.string("end_effector_link", std::nullopt);
  if (!mdl.hasLink(r.end_effector_link)) {
    fail(file, m.markOf("end_effector_link"), m.path("end_effector_link"),
         "no such link in " + r.urdf_path, m.node("end_effector_link"));
  }
  r.p_tip_E_m = m.vector3("tip_offset_m", Eigen::Vector3d::Zero());

  r.lower_rad = mdl.jointLowerLimits_rad();
  r.upper_rad = mdl.jointUpperLimits_rad();
  if (m.has("joint_lower_limits_deg")) r.lower_rad = m.vector("joint_lower_limits_deg", nj, std::nullopt) * kDeg;
  if (m.has("joint_upper_limits_deg")) r.upper_rad = m.vector("joint_upper_limits_deg", nj, std::nullopt) * kDeg;
  for (int j = 0; j < nj; ++j) {
    if (!(r.lower_rad[j] < r.upper_rad[j])) {
      fail(file, m.markOf("joint_lower_limits_deg"), m.path("joint_lower_limits_deg"),
           "lower limit of joint " + mdl.jointNames()[j] + " is not below its upper limit");
    }
  }
  const YAML::Node joints = m.node("initial_joints_deg");
  if (!joints.IsSequence() || static_cast<int>(joints.size()) != nj) {
    fail(file, m.markOf("initial_joints_deg"), m.path("initial_joints_deg"),
         "expected " + std::to_string(nj) + " joint angles (the robot's joints: " +
             [&] { std::string s; for (const auto& n : mdl.jointNames()) s += (s.empty() ? "" : ", ") + n; return s; }() +
             "), got " + (joints.IsSequence() ? std::to_string(joints.size()) : std::string("no list")),
         joints);
  }
  r.theta0_rad = m.vector("initial_joints_deg", nj, std::nullopt) * kDeg;
  for (int j = 0; j < nj; ++j) {
    const double t = r.theta0_rad[j];
    if (t < r.lower_rad[j] - 1e-12 || t > r.upper_rad[j] + 1e-12) {
      fail(file, joints[j].Mark().is_null() ? m.markOf("initial_joints_deg") : joints[j].Mark(),
           m.path("initial_joints_deg") + "[" + std::to_string(j) + "]",
           "joint " + mdl.jointNames()[j] + " outside its limits [" + num(r.lower_rad[j] / kDeg) + ", " +
               num(r.upper_rad[j] / kDeg) + "] deg",
           joints[j]);
    }
  }

  MapReader base = m.map("base");
  r.p_B_I_m = base.vector3("position_m", Eigen::Vector3d::Zero());
  r.q_IB = readOrientation(base).q;
  r.v_B_I_m_s = base.vector3("velocity_m_s", Eigen::Vector3d::Zero());
  r.w_B_I_rad_s = base.vector3("angular_velocity_rad_s", Eigen::Vector3d::Zero());
  base.finish();
  m.finish();
  return r;
}

Target readTarget(MapReader m) {
  Target t;
  t.truth.mass_kg = m.number("mass_kg", std::nullopt, detail::positive());
  t.truth.I_kgm2 = readInertia(m, "inertia_kgm2");

  MapReader shape = m.map("shape");
  const bool box = shape.has("box_size_m"), sphere = shape.has("sphere_radius_m");
  if (box == sphere) {
    fail(m.file(), m.markOf("shape"), m.path("shape"), "give exactly one of box_size_m, sphere_radius_m");
  }
  if (box) {
    t.shape.kind = ShapeKind::kBox;
    t.shape.box_size_m = shape.vector3("box_size_m", std::nullopt, detail::positive());
  } else {
    t.shape.kind = ShapeKind::kSphere;
    t.shape.sphere_radius_m = shape.number("sphere_radius_m", std::nullopt, detail::positive());
  }
  shape.finish();

  t.p_T_I_m = m.vector3("position_m", std::nullopt);
  const Orientation o = readOrientation(m);
  t.q_IT = o.q;
  t.v_T_I_m_s = m.vector3("velocity_m_s", Eigen::Vector3d::Zero());
  const int rates = int(m.has("angular_velocity_rad_s")) + int(m.has("angular_velocity_deg_s")) +
                    int(m.has("euler_rates_rad_s"));
  if (rates > 1) {
    fail(m.file(), m.mark(), m.path("angular_velocity_rad_s"),
         "give at most one of angular_velocity_rad_s, angular_velocity_deg_s, euler_rates_rad_s");
  }
  if (m.has("angular_velocity_rad_s")) t.w_T_I_rad_s = m.vector3("angular_velocity_rad_s", std::nullopt);
  if (m.has("angular_velocity_deg_s")) t.w_T_I_rad_s = m.vector3("angular_velocity_deg_s", std::nullopt) * kDeg;
  if (m.has("euler_rates_rad_s")) {
    if (!o.euler_zyx_rad) {
      fail(m.file(), m.markOf("euler_rates_rad_s"), m.path("euler_rates_rad_s"),
           "Euler rates need the attitude as euler_zyx_rad or euler_zyx_deg");
    }
    t.w_T_I_rad_s = angularVelocityFromEulerRates(*o.euler_zyx_rad, m.vector3("euler_rates_rad_s", std::nullopt));
  }

  MapReader grasp = m.map("grasp");
  t.p_TG_T_m = grasp.vector3("point_m", std::nullopt);
  t.u_n_T = readUnitVector(grasp, "normal");
  t.q_TG = readOrientation(grasp).q;
  grasp.finish();
  m.finish();
  return t;
}

Estimate readEstimate(MapReader m, const Target& target) {
  Estimate e;
  const bool offset = m.has("offset");
  const bool explicit_mass = m.has("mass_kg") || m.has("inertia_kgm2");
  if (offset && explicit_mass) {
    fail(m.file(), m.markOf("offset"), m.path("offset"), "give either offset or mass_kg + inertia_kgm2, not both");
  }
  if (explicit_mass) {
    e.mass.mass_kg = m.number("mass_kg", std::nullopt, detail::positive());
    e.mass.I_kgm2 = readInertia(m, "inertia_kgm2");
  } else {
    const double k = m.number("offset", 0.0, detail::inRange(-1.0, 10.0, true, false));
    if (offset) e.offset = k;
    e.mass.mass_kg = (1.0 + k) * target.truth.mass_kg;
    e.mass.I_kgm2 = (1.0 + k) * target.truth.I_kgm2;
  }
  m.finish();
  return e;
}

Contact readContact(MapReader m) {
  Contact c;
  const std::string name = m.string("model", std::string(contact::dampingModelName(c.law.model)));
  try {
    c.law.model = contact::dampingModelFromName(name);
  } catch (const contact::ContactError&) {
    fail(m.file(), m.markOf("model"), m.path("model"), "unknown contact model; valid: " + contact::dampingModelNames(),
         m.node("model"));
  }
  c.law.stiffness = m.number("stiffness_n_per_m_pow_a", c.law.stiffness, detail::positive());
  c.law.exponent = m.number("exponent", c.law.exponent, detail::inRange(0.0, 5.0, true, false));
  c.law.restitution = m.number("restitution", c.law.restitution, detail::inRange(0.0, 1.0, true, false));
  c.tip_radius_m = m.number("tip_radius_m", c.tip_radius_m, detail::positive());
  c.latch = m.boolean("latch", c.latch);
  c.substep_s = m.number("substep_s", c.substep_s, detail::positive());
  m.finish();
  return c;
}

Capture readCapture(MapReader m) {
  Capture c;
  c.duration_s = m.number("duration_s", c.duration_s, detail::positive());
  const auto readTask = [&](const char* key, TaskKind fallback) {
    if (!m.has(key)) return fallback;
    const std::string task = m.string(key, "");
    if (task == "position") return TaskKind::kPosition;
    if (task == "pose") return TaskKind::kPose;
    fail(m.file(), m.markOf(key), m.path(key), "must be position or pose", m.node(key));
  };
  c.task = readTask("task", TaskKind::kPosition);
  if (m.has("baseline_task")) c.baseline_task = readTask("baseline_task", c.task);
  c.optimize = m.boolean("optimize", c.optimize);
  const std::string base = m.string("base", "free");
  if (base == "free") {
    c.base_attitude_held = false;
  } else if (base == "hold_attitude") {
    c.base_attitude_held = true;
  } else {
    fail(m.file(), m.markOf("base"), m.path("base"), "must be free or hold_attitude", m.node("base"));
  }
  c.gain_rho = m.number("gain_rho", c.gain_rho, detail::nonNegative());
  c.approach_speed_given = m.has("approach_speed_m_s");
  c.approach_speed_m_s = m.number("approach_speed_m_s", c.approach_speed_m_s, detail::positive());
  if (m.has("max_contact_force_n")) c.max_contact_force_n = m.number("max_contact_force_n", std::nullopt, detail::positive());
  c.plan_rate_hz = m.number("plan_rate_hz", c.plan_rate_hz, detail::positive());
  c.sample_rate_hz = m.number("sample_rate_hz", c.sample_rate_hz, detail::positive());
  c.replan_ee_error_m = m.number("replan_ee_error_m", c.replan_ee_error_m, detail::positive());
  c.replan_target_error_m = m.number("replan_target_error_m", c.replan_target_error_m, detail::positive());
  m.finish();
  return c;
}

Detumble readDetumble(MapReader m) {
  Detumble d;
  if (m.has("torque_limit_nm")) {
    const YAML::Node v = m.node("torque_limit_nm");
    if (v.IsScalar()) {
      d.torque_limit_nm.setConstant(m.number("torque_limit_nm", std::nullopt, detail::positive()));
    } else {
      d.torque_limit_nm = m.vector3("torque_limit_nm", std::nullopt, detail::positive());
    }
  }
  d.bezier_degree = m.integer("bezier_degree", d.bezier_degree, 4, 12);
  d.w1 = m.number("w1", d.w1, detail::nonNegative());
  d.w2 = m.number("w2", d.w2, detail::nonNegative());
  if (!(d.w1 + d.w2 > 0.0)) fail(m.file(), m.markOf("w1"), m.path("w1"), "w1 and w2 cannot both be zero");

  MapReader box = m.map("search_box");
  d.final_euler_min_rad = box.vector3("final_euler_min_rad", d.final_euler_min_rad);
  d.final_euler_max_rad = box.vector3("final_euler_max_rad", d.final_euler_max_rad);
  for (int i = 0; i < 3; ++i) {
    if (!(d.final_euler_min_rad[i] < d.final_euler_max_rad[i])) {
      fail(m.file(), box.markOf("final_euler_max_rad"), box.path("final_euler_max_rad"),
           "must exceed final_euler_min_rad in every component");
    }
  }
  d.duration_min_s = box.number("duration_min_s", d.duration_min_s, detail::positive());
  d.duration_max_s = box.number("duration_max_s", d.duration_max_s, detail::positive());
  if (!(d.duration_min_s < d.duration_max_s)) {
    fail(m.file(), box.markOf("duration_max_s"), box.path("duration_max_s"), "must exceed duration_min_s");
  }
  box.finish();

  MapReader pso = m.map("pso");
  d.pso.particles = pso.integer("particles", d.pso.particles, 1, 100000);
  d.pso.iterations = pso.integer("iterations", d.pso.iterations, 1, 1000000);
  d.pso.c1 = pso.number("c1", d.pso.c1, detail::nonNegative());
  d.pso.c2 = pso.number("c2", d.pso.c2, detail::nonNegative());
  d.pso.w_max = pso.number("w_max", d.pso.w_max, detail::inRange(0.0, 2.0, false, false));
  d.pso.w_min = pso.number("w_min", d.pso.w_min, detail::inRange(0.0, 2.0, false, false));
  if (d.pso.w_min > d.pso.w_max) fail(m.file(), pso.markOf("w_min"), pso.path("w_min"), "must not exceed w_max");
  d.pso.seed = pso.unsignedInteger("seed", d.pso.seed);
  d.pso.warm_start = pso.boolean("warm_start", d.pso.warm_start);
  pso.finish();

  d.stop_rate_rad_s = m.number("stop_rate_rad_s", d.stop_rate_rad_s, detail::positive());
  d.hold_time_s = m.number("hold_time_s", d.hold_time_s, detail::nonNegative());

  if (m.has("capture_state")) {
    MapReader cs = m.map("capture_state");
    CaptureState s;
    s.time_s = cs.number("time_s", std::nullopt, detail::nonNegative());
    s.q_IB = readQuaternion(cs, "base_quaternion_wxyz");
    s.w_B_I_rad_s = cs.vector3("base_angular_velocity_rad_s", std::nullopt);
    s.euler_zyx_rad = cs.vector3("target_euler_zyx_rad", std::nullopt);
    s.euler_rates_rad_s = cs.vector3("target_euler_rates_rad_s", std::nullopt);
    cs.finish();
    d.capture_state = s;
  }
  m.finish();
  return d;
}

Gains readGains(MapReader m) {
  Gains g;
  g.kd_per_s = m.number("kd_per_s", g.kd_per_s, detail::positive());
  g.kp_per_s2 = m.number("kp_per_s2", g.kp_per_s2, detail::positive());
  m.finish();
  return g;
}

Control readControl(MapReader m) {
  Control c;
  c.rate_hz = m.number("rate_hz", c.rate_hz, detail::positive());
  c.base = readGains(m.map("base"));
  c.ee = readGains(m.map("ee"));
  c.limit_margin_rad = m.number("limit_margin_deg", c.limit_margin_rad * 180.0 / M_PI, detail::nonNegative()) * M_PI / 180.0;
  c.limit_gain_per_s2 = m.number("limit_gain_per_s2", c.limit_gain_per_s2, detail::nonNegative());
  m.finish();
  return c;
}

Sim readSim(MapReader m, const Capture& capture) {
  Sim s;
  s.dt_s = m.number("dt_s", s.dt_s, detail::positive());
  s.end_time_s = m.number("end_time_s", capture.duration_s + 60.0, detail::positive());
  s.watchdog_s = m.number("watchdog_s", s.watchdog_s, detail::positive());
  m.finish();
  return s;
}

Scenario load(const YAML::Node& root, const std::string& file) {
  MapReader m(file, root, "", YAML::Mark());
  if (!root.IsMap()) fail(file, root.Mark(), "<root>", "a scenario is a YAML mapping", root);
  Scenario s;
  s.file = file;
  s.name = m.string("name", fs::path(file).stem().string());
  s.description = m.string("description", "");
  if (!m.has("robot")) fail(file, m.mark(), "robot", "missing required section");
  if (!m.has("target")) fail(file, m.mark(), "target", "missing required section");
  s.robot = readRobot(m.map("robot"), file);
  s.target = readTarget(m.map("target"));
  s.estimate = readEstimate(m.map("estimate"), s.target);
  s.contact = readContact(m.map("contact"));
  s.capture = readCapture(m.map("capture"));
  s.has_detumble = m.has("detumble");
  s.detumble = readDetumble(m.map("detumble"));
  s.control = readControl(m.map("control"));
  s.sim = readSim(m.map("sim"), s.capture);
  // Cross-section checks.
  if (s.contact.substep_s > s.sim.dt_s) {
    fail(file, m.markOf("contact"), "contact.substep_s",
         "must not exceed sim.dt_s = " + num(s.sim.dt_s) + " (value: " + num(s.contact.substep_s) + ")");
  }
  if (1.0 / s.control.rate_hz < s.sim.dt_s * (1.0 - 1e-9)) {
    fail(file, m.markOf("control"), "control.rate_hz",
         "control period is shorter than sim.dt_s = " + num(s.sim.dt_s) + " (value: " + num(s.control.rate_hz) + ")");
  }
  m.finish();
  return s;
}

}  // namespace

model::State Robot::initialState() const {
  model::State s = model->zeroState();
  s.p_B_I = p_B_I_m;
  s.q_IB = q_IB;
  s.v_B_I = v_B_I_m_s;
  s.w_B_I = w_B_I_rad_s;
  s.theta_rad = theta0_rad;
  return s;
}

model::PointRef Robot::endEffector() const { return model->point(end_effector_link, p_tip_E_m); }

TipSphere tipSphere(const Scenario& s) {
  TipSphere t;
  t.centre = s.robot.endEffector();
  t.radius_m = s.contact.tip_radius_m;
  for (const model::CollisionSphere& cs : s.robot.model->collisionSpheres()) {
    if (cs.link == s.robot.end_effector_link) {
      t.centre.body = cs.body;
      t.centre.p_body_m = cs.p_body_m;
      t.radius_m = cs.radius_m;
      break;
    }
  }
  return t;
}

Scenario loadScenarioFromString(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail(file, e.mark, "<yaml>", "YAML syntax error: " + e.msg);
  }
  return load(root, file);
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return loadScenarioFromString(ss.str(), path);
}

}  // namespace grapple::scenario
