// Quasi-static elastic catenary with seabed contact: the tension-offset curve of one
// mooring line of uniform properties (docs/model.md §6.3).
//
// The formulation is the one of J. Jonkman, "Dynamics Modeling and Loads Analysis of
// an Offshore Floating Wind Turbine", NREL/TP-500-41958 (2007), appendix (the
// quasi-static mooring line model), also used by MAP++ and MoorPy. In the vertical
// plane of the line, with the anchor on the seabed at the origin and the fairlead at
// horizontal span x and height h above it, H and V the horizontal and vertical
// tension at the fairlead, L the unstretched length, EA the axial rigidity, w the wet
// weight per length and C_B the seabed friction coefficient:
//
// Fully suspended (V >= w L, the anchor is pulled up or just tangent):
//   x = (H/w) [asinh(V/H) - asinh((V - wL)/H)] + H L / EA
//   h = (H/w) [sqrt(1 + (V/H)^2) - sqrt(1 + ((V - wL)/H)^2)] + (V L - w L^2 / 2) / EA
//
// Resting on the seabed over L_B = L - V/w (V < w L):
//   x = L_B + (H/w) asinh(V/H) + H L / EA
//         + (C_B w / (2 EA)) [-L_B^2 + (L_B - H/(C_B w)) max(L_B - H/(C_B w), 0)]
//   h = (H/w) [sqrt(1 + (V/H)^2) - 1] + V^2 / (2 EA w)
//
// (the C_B term is 0 for C_B = 0). Both branches agree at V = w L. A "taut" line is
// the fully suspended branch far from its catenary shape (x^2 + h^2 > L^2): the same
// equations, dominated by the H L / EA and V L / EA stretch.
//
// Thread safety: pure functions.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/mooring.h"
#include "core/status.h"

namespace icedem {

// Properties of one line. Defaults: the Kulluk line of docs/model.md §6.3.
struct CatenaryLine {
  double length_m = 650.0;       // L, unstretched length, m, > height_m
  double ea_n = 5.0e8;           // EA, axial rigidity, N, > 0
  double weight_n_m = 2011.0;    // w, wet weight per unit length, N/m, > 0 (205 kg/m * 9.81)
  double height_m = 32.0;        // h, fairlead height above the seabed (anchor on it), m, > 0
  double seabed_friction = 0.0;  // C_B, seabed friction coefficient, >= 0
};

// OK when every field is finite and in its range. Errors name the field of
// Scenario::mooring.catenary the offending value comes from (FieldId::kMooringCatenary*:
// a CatenaryLine is always built from it, core/run_internal.h catenary_line()).
Status validate_catenary_line(const CatenaryLine& line);

// The line's static shape for a given span.
struct CatenaryState {
  double span_m = 0.0;               // x, horizontal fairlead-anchor distance, m (the
                                     // requested span for solve_catenary())
  double horizontal_n = 0.0;         // H, horizontal tension at the fairlead, N
  double vertical_n = 0.0;           // V, vertical tension at the fairlead, N
  double grounded_length_m = 0.0;    // L_B, unstretched length on the seabed, m (0 if suspended)
  double anchor_horizontal_n = 0.0;  // horizontal tension at the anchor, N
  double anchor_vertical_n = 0.0;    // upward pull on the anchor, N (0 when it rests on the seabed)
  int iterations = 0;                // Newton iterations used by the solver
};

// The span below which the line hangs slack (H -> 0: the suspended part is vertical and
// the rest lies on the seabed), m. REQUIRES: validate_catenary_line() is OK.
double catenary_slack_span(const CatenaryLine& line);

// Solves the two equations for (H, V) at span x: Newton with the Peyrot & Goulois
// (1979) start that MAP++ uses, a positivity guard and a backtracking line search, and
// a bracketed one-dimensional search on H as a fallback. Residuals below 1e-11 of
// max(L, x). OutOfRange when x <= catenary_slack_span() (no tension) or the solve fails.
Result<CatenaryState> solve_catenary(const CatenaryLine& line, double span_m);

// The shape that has horizontal fairlead tension H (> 0): V from the height equation
// (one monotone equation, bracketed Newton), then x explicitly.
Result<CatenaryState> catenary_at_tension(const CatenaryLine& line, double horizontal_n);

// The shape at span x whatever the span: solve_catenary() above the slack limit; at or
// below it the slack shape (H = 0, the suspended part hanging vertically with
// V = w (L - catenary_slack_span()), no pull on the anchor). Errors only when the solver
// fails or x is not finite.
Result<CatenaryState> catenary_state(const CatenaryLine& line, double span_m);

// The line's tension at the fairlead, sqrt(H^2 + V^2), N (the tension a breaking load
// is compared with: the largest along a line with no current loads is at the fairlead).
inline double fairlead_tension_n(const CatenaryState& s) {
  return std::hypot(s.horizontal_n, s.vertical_n);
}

// Tabulation of a tension-offset curve.
struct CatenaryCurveOptions {
  double min_offset_m = -30.0;  // most negative offset tabulated, m, <= 0
  double max_offset_m = 30.0;   // most positive offset tabulated at most, m, >= 0
  double step_m = 0.5;          // spacing, m, > 0; offsets are k * step_m (0 is a point)
  // false: stop at the last offset at which part of the line still rests on the seabed
  // (beyond it the anchor is pulled up and the line turns taut: a drag anchor's design
  // limit). true: tabulate up to max_offset_m through the fully suspended, taut range.
  bool allow_anchor_uplift = false;
};

struct CatenaryCurve {
  TensionCurve curve;                 // H against offset d (d = span - span0)
  double span0_m = 0.0;               // x0: the span with H(x0) = pretension
  std::vector<CatenaryState> states;  // the shape at each tabulated point; where the
                                      // span is below the slack limit, H = 0
};

// The curve of H against horizontal offset d around the span x0 at which H equals
// `pretension_n` (> 0). Offsets that make the line slack (span <= catenary_slack_span())
// tabulate H = 0. Errors name the catenary's fields (kMooringCatenaryPretensionN,
// kMooringCatenaryLengthM, ...), or none for the options and the solver.
Result<CatenaryCurve> catenary_curve(const CatenaryLine& line, double pretension_n,
                                     const CatenaryCurveOptions& options = {});

// A spread of `count` identical lines: fairleads on the circle of `fairlead_radius_m`
// about the body-frame origin at headings first_heading_deg + k * 360 / count, anchors
// at radius fairlead_radius_m + x0 along the same heading (world frame, the floater's
// reference centroid at the origin), each with catenary_curve(line, pretension_n).
// Errors name the catenary's fields, the whole spread (kMooringCatenary) for a curve that
// cannot be tabulated, and `fairlead_radius_field` for the radius: it is no field of the
// catenary but follows from the floater's outline (its diameter, or its polygon).
Result<std::vector<MooringLine>> catenary_spread(
    int count, double fairlead_radius_m, double first_heading_deg, const CatenaryLine& line,
    double pretension_n, const CatenaryCurveOptions& options = {},
    FieldId fairlead_radius_field = FieldId::kFloaterDiameterM);

}  // namespace icedem
