#pragma once
// Types shared by the control laws of grapple_control: the error for bad input, PD gains and the
// status of one control call (style.md 6: bad input throws, a numerical fault is a status).
#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "grapple/model/model.hpp"

namespace grapple::control {

// Bad user input (a NaN in the state, wrong sizes, a non-positive-definite inertia, negative
// gains); the message names the function, the field and the value.
class ControlError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A PD pair: a = a_d + kd (v_d - v) + kp e (eq. 42-43).
struct Gains {
  double kd_per_s = 4.0;
  double kp_per_s2 = 5.0;
};

enum class ControlStatus {
  kOk,
  kSingularInertia,   // H (or a principal block of it) is not positive definite
  kSingularJacobian,  // J_m J_m^T (or the base-translation block D11, eq. 40) is singular
};

const char* toString(ControlStatus status);

// Throws ControlError (naming where and the model) if the state's joint vectors do not have
// model.nj() entries, a value is not finite, or the base quaternion is not unit (1e-6).
void checkState(const model::Model& model, const model::State& state, const char* where);

// Throws ControlError unless both gains are finite and >= 0.
void checkGains(const Gains& gains, const char* where, const char* name);

// Vector part of the quaternion error {d_eta, d_eps} = q_d (x) q^-1 (eq. 44), in I for
// I-referenced quaternions (q_IB, q_IE). The sign of d_eta is folded in (d_eps of the shorter
// rotation), so a q and -q give the same command; for small errors d_eps ~ half the rotation
// vector that turns the current attitude onto the desired one.
Eigen::Vector3d quaternionErrorVector(const Eigen::Quaterniond& q_d, const Eigen::Quaterniond& q);

}  // namespace grapple::control
