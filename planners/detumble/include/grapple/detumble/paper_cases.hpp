#pragma once
// The capture-instant states and estimated inertias of detumble.md §5 (Wang et al. 2018), for
// tests, benchmarks and `grapple-analyze detumble --case` without a scenario file.
#include <string_view>

#include "grapple/detumble/problem.hpp"

namespace grapple::detumble {

// name: "20" (20 % estimate offset), "50" (50 %) or "heavy" (lower mass ratio; the spec gives
// no offset for it, so the estimate is the true inertia diag(18.45, 30.18, 32.84)).
// Torque limit 0.6 N m per axis, degree 4, weights (1, 0); search box phi_s +- 0.5 rad,
// inner offsets +- 0.1 rad (our choice: the paper does not give its box).
// Throws DetumbleError for an unknown name.
DetumbleProblem paperCase(std::string_view name);

}  // namespace grapple::detumble
