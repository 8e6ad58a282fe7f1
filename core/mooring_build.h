// The moored floater's outline and mooring, built from a Scenario (docs/model.md §5.1):
// the functions the moored run uses (core/run_moored.cc), public so that every other
// user of a scenario's mooring (the cost estimate, the validation's static offset curve)
// builds it through the same code and cannot drift from the run: the catenary spread or
// the scenario's own curves, the stiffness scale, the damping and its stiffness
// overrides (kx_n_m, ky_n_m, krot_nm_rad) and the out-of-range policy.
#pragma once

#include <vector>

#include "core/mooring.h"
#include "core/scenario.h"
#include "core/status.h"
#include "core/vec2.h"

namespace icedem {

// The floater's body-frame outline (centroid at the origin): the circle polygon of
// `diameter_m`, or `polygon_m` centred on its centroid; refused (naming the field) when
// not convex.
Result<std::vector<Vec2>> floater_body(const FloaterSpec& fs);

// The radius of the fairlead circle of a catenary spread: half the diameter of a
// circular floater, half the mean caliper diameter of a polygon.
double fairlead_radius_m(const FloaterSpec& fs, const std::vector<Vec2>& body);

// The mooring of the scenario with its catenary fairleads at `fairlead_radius`, m.
Result<Mooring> make_mooring(const Scenario& s, double fairlead_radius);

// floater_body(), fairlead_radius_m() and make_mooring() in one: the mooring exactly as
// the moored run builds it.
Result<Mooring> build_mooring(const Scenario& s);

}  // namespace icedem
