#pragma once
// Internal: the sampled torque constraint of one problem, with every table allocated once so
// that evaluating a design (setDesign + search) allocates nothing.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "grapple/detumble/bezier_path.hpp"
#include "grapple/detumble/problem.hpp"

namespace grapple::detumble::detail {

class Evaluator {
 public:
  Evaluator(const DetumbleProblem& problem, const PsoOptions& options);

  int designSize() const { return 3 * (m_ - 3); }
  // Design x = [phi_f; offsets of P_2..P_(m-3)] (3 (m-3) numbers); fills A_ and the F tables.
  void setDesign(const double* x);
  // Control points A_j + T B_j of the current design.
  void controlPoints(double duration_s, ControlPoints& out) const;
  // Shortest admissible T of the current design (see detumble.hpp); effort at that T.
  // cost_cutoff: when the trig terms do not depend on T, the sweep stops as soon as a lower
  // bound of Gamma (costLowerBound at the sweep's current T, which only grows) reaches it, and
  // search returns false with *abandoned set: the design cannot beat the cutoff.
  bool search(double& duration_s, double& effort, int& iterations,
              double cost_cutoff = std::numeric_limits<double>::infinity(),
              bool* abandoned = nullptr);
  // Lower bound of Gamma = w1 T' + w2 E(T') over every T' >= T: E >= |h_0|^2 / T' by
  // Cauchy-Schwarz, since int |tau| dt >= |h_0| (the inertial momentum h_0 is removed and
  // |tau_I| = |tau_B|); times 0.98 for the sampled (Simpson) effort the search reports.
  double costLowerBound(double duration_s) const;
  // Effort int_0^T tau^T tau dt of the current design at a given T (Simpson on the samples).
  double effortAt(double duration_s);

 private:
  void trigAt(double duration_s);
  // Trig at T from the reference arrays by the angle-addition formulas (small shifts only).
  void trigShift(double duration_s);
  // trigShift when the angles moved by at most 0.05 rad since the reference, else trigAt and
  // a new reference.
  void trigFor(double duration_s);
  // True when every sampled constraint holds on the window of T, trig evaluated at T.
  bool admissibleAt(double duration_s);
  // Fills c0_, c1_, c2_ (torque = c0 + c1 x + c2 x^2, x = 1/T) from the current trig tables.
  void coefficients();
  double effortFromCoefficients(double x) const;

  int m_;
  int n_;   // intervals; samples s_k = k / n_, k = 0..n_
  int ns_;  // n_ + 1
  Eigen::Matrix3d I_;
  Eigen::Vector3d limit_;
  double T_min_, T_max_, T_hint_;
  double w1_, w2_, h0_sq_;  // weights of eq. 23 and |I w_B(0)|^2
  Eigen::Vector3d phi_s_, w_s_;                       // start Euler angles and Euler rates
  double shrink_;                                     // 1 / (1 + duration_margin)
  Eigen::Matrix<double, kMaxDegree + 1, 5> elevate_;  // quartic -> degree m (e_ji)
  Eigen::Matrix<double, 3, kMaxDegree + 1> A_, B_;    // control points A_j + T B_j
  // Structure of arrays, index [c * ns_ + k] (component c, sample k), so that the per-sample
  // loops vectorize: basis tables [j * ns_ + k]; G = sum_j basis B_j, F = sum_j basis A_j.
  std::vector<double> basis0_, basis1_, basis2_;
  std::vector<double> G0_, G1_, G2_, F0_, F1_, F2_;
  std::vector<double> S0_, S1_, S2_, H0_, H1_, H2_;  // setDesign's phi_s part and phi_f weights
  std::vector<double> sb_, cb_, sg_, cg_;
  std::vector<double> sb_ref_, cb_ref_, sg_ref_, cg_ref_;  // trig at T_ref_
  std::vector<double> angle_b_, angle_g_;  // beta, gamma at the samples (or minus the start)
  double sb0_ = 0.0, cb0_ = 1.0, sg0_ = 0.0, cg0_ = 1.0;     // sin, cos of beta_s, gamma_s
  double T_ref_ = -1e300;
  double G_max_ = 0.0;  // max |G0| of beta and gamma: angle change per second of T
  int binding_ = -1;  // index of the constraint that last lowered x (ordering hint only)
  std::vector<double> c0_, c1_, c2_;  // torque = c0 + c1 x + c2 x^2
  std::vector<std::int64_t> ok_;       // search's fast-test flags, one axis at a time
  std::vector<double> simpson_;        // composite Simpson weights 1 4 2 4 ... 4 1
  mutable std::vector<double> scratch_;  // effortFromCoefficients' per-sample terms
  bool trig_depends_on_T_;
  bool diagonal_ = false;  // inertia with zero off-diagonal entries: the shorter kernel
};

}  // namespace grapple::detumble::detail
