#pragma once
// Continuous single-point frictionless contact law (capture.md §3, paper eq. 15-23).
//
//   F = K d^a + lambda d^a d_dot                    (eq. 15)
//   lambda = f(c_r) K / v0                          (eq. 22)
//
// d is the penetration [m], d_dot its rate [m/s] (positive while compressing), K the stiffness
// [N/m^a], a the exponent [-], c_r the coefficient of restitution [-] and v0 > 0 the relative
// normal velocity at first touch [m/s]. Everything here is a pure function of its arguments.

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

namespace grapple::contact {

// Bad user input to this component (unknown model name, K <= 0, c_r outside (0, 1], ...).
class ContactError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The eight hysteresis damping models of capture.md §3; each fixes f(c_r) in lambda = f K / v0.
enum class DampingModel {
  kHuntCrossley,
  kHerbertMcWhannell,
  kLankaraniNikravesh,
  kLeeWang,
  kFlores,
  kGonthier,
  kZhiyingQishao,
  kHuGuo,
};

inline constexpr std::array<DampingModel, 8> kAllDampingModels = {
    DampingModel::kHuntCrossley,   DampingModel::kHerbertMcWhannell,
    DampingModel::kLankaraniNikravesh, DampingModel::kLeeWang,
    DampingModel::kFlores,         DampingModel::kGonthier,
    DampingModel::kZhiyingQishao,  DampingModel::kHuGuo,
};

// Scenario/CLI name of a model: "hunt-crossley", "herbert-mcwhannell", "lankarani-nikravesh",
// "lee-wang", "flores", "gonthier", "zhiying-qishao", "hu-guo".
std::string_view dampingModelName(DampingModel model);

// Inverse of dampingModelName; throws ContactError listing the valid names.
DampingModel dampingModelFromName(std::string_view name);

// The valid names, comma separated (for error messages and --help).
std::string dampingModelNames();

// f(c_r) of the table in capture.md §3. Throws ContactError unless 0 < c_r <= 1.
// Every model gives f(1) = 0 (elastic Hertz contact).
double dampingFactor(DampingModel model, double c_r);

// The parameters of eq. 15 and 22 that do not depend on the impact.
struct ContactLaw {
  DampingModel model = DampingModel::kHerbertMcWhannell;
  double stiffness = 1e9;   // K [N/m^a]
  double exponent = 1.5;    // a [-]
  double restitution = 0.9; // c_r [-], in (0, 1]
};

// Throws ContactError unless K > 0, a > 0 and 0 < c_r <= 1 (all finite).
void validate(const ContactLaw& law);

// lambda = f(c_r) K / v0 (eq. 22) [N s/m^(a+1)]. Throws ContactError unless v0 > 0.
double hysteresisDamping(const ContactLaw& law, double v0_m_s);

// Eq. 15 with the damping lambda of an impact. Returns 0 for d <= 0 (no contact). The law
// turns attractive when d_dot < -K/lambda (fast separation); a contact cannot pull, so the
// force is clamped at zero there. In the reduced one-body model (eq. 16) this never happens:
// d_dot = -K/lambda is invariant, so trajectories starting at d_dot = v0 never cross it. It
// matters when d_dot comes from a multibody plant.
double contactForce(const ContactLaw& law, double lambda, double d_m, double d_dot_m_s);

// Deformation as a function of its rate on the compression branch of eq. 16, the first
// integral of eq. 19, for d_dot in [0, v0] [m]. Evaluated in a cancellation-free form, so
// it stays accurate when c_r -> 1 (f -> 0) and reduces to Hertz's elastic law at f = 0.
// Throws ContactError unless M_ie > 0, v0 > 0 and 0 <= d_dot <= v0.
double deformationAtRate(const ContactLaw& law, double m_ie_kg, double v0_m_s,
                         double d_dot_m_s);

// Maximum deformation d_max = d(d_dot = 0) (eq. 20) [m].
double maxDeformation(const ContactLaw& law, double m_ie_kg, double v0_m_s);

// The paper's closed-form peak force F'_max = K d_max^a (eq. 23) [N]: the force at maximum
// deformation, which is below the true peak (1 % at c_r = 0.9, much more at low c_r).
double peakForceClosedForm(const ContactLaw& law, double m_ie_kg, double v0_m_s);

struct PeakForce {
  double force_n = 0.0;         // maximum of F over the compression phase [N]
  double d_dot_m_s = 0.0;       // penetration rate at the peak [m/s]
  double deformation_m = 0.0;   // penetration at the peak [m]
};

// Exact maximum of the reduced model's force: max over d_dot in [0, v0] of
// K d(d_dot)^a (1 + f d_dot / v0), by golden-section search to full double precision.
// The function is unimodal on [0, v0] (its stationarity condition f h(x) = a x / (a+1), with
// h decreasing, has one root), zero at d_dot = v0, and its maximum is interior for f > 0.
PeakForce peakForceExact(const ContactLaw& law, double m_ie_kg, double v0_m_s);

}  // namespace grapple::contact
