#pragma once
// The detumble problem of a scenario (docs/scenarios.md "detumble"), shared by grapple-analyze
// detumble (offline, from detumble.capture_state) and grapple-detumbler (from the capture event).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grapple/detumble/euler.hpp"
#include "grapple/detumble/problem.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::detumble {

// eulerZyxFromQuaternion: grapple/model/euler_zyx.hpp (via euler.hpp).
// Euler-angle rates from the inertial angular velocity: phi_dot = J_phi(phi)^-1 w_I
// (detumble.md §2). Throws DetumbleError at gimbal lock (|cos beta| < 1e-9).
Eigen::Vector3d eulerRatesFromAngularVelocity(const Eigen::Vector3d& phi_rad,
                                              const Eigen::Vector3d& w_I_rad_s);

// The problem at a capture attitude phi_s with Euler rates phi_dot_s: the scenario's torque
// limits, degree, weights, estimate inertia (Scenario.estimate.mass.I_kgm2) and search box. The
// box of the file is absolute and written for detumble.capture_state; when the capture attitude
// differs (a full mission: the target turned during the approach) the box moves with it, i.e.
// box + (phi_s - capture_state attitude); without a capture_state the box moves only if phi_s
// lies outside it, then it is centred on phi_s with its widths kept. The workspace hook is left
// empty (workspace.hpp fills it).
DetumbleProblem problemFromScenario(const scenario::Scenario& s, const Eigen::Vector3d& phi_s_rad,
                                    const Eigen::Vector3d& phi_dot_s_rad_s);

// The same at the scenario's own detumble.capture_state (offline). Throws DetumbleError naming
// the file and key when the scenario has none.
DetumbleProblem problemFromScenarioCaptureState(const scenario::Scenario& s);

// PSO settings of the scenario (eq. 50 defaults), duration bracket and seed.
PsoOptions optionsFromScenario(const scenario::Scenario& s);

}  // namespace grapple::detumble
