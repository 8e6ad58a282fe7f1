// The signal analysis and the comparisons of `icedem validate`: pure functions of a
// run's numbers, unit-tested against hand calculations (tests/validation/).
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/scenario.h"

namespace icedem::validation {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// "%.*g" of v ("n/a" when not finite).
std::string fmt(double v, int digits = 3);
// "%.*f" of v ("n/a" when not finite).
std::string fixed(double v, int decimals);

// The median of v (the mean of the middle two for an even count); NaN when empty.
double median(std::vector<double> v);

// a[i + 1] / a[i]: the growth of a from one entry to the next (one decade of E for the
// impact fits).
std::vector<double> growth_ratios(const std::vector<double>& a);

// The damping ratio whose logarithmic decrement (per period) is `decrement`:
// zeta = delta / sqrt(4 pi^2 + delta^2).
double damping_ratio_from_decrement(double decrement);

struct Decay {
  std::vector<double> peak_t, peak_x;
  double period_s = kNaN, damping_ratio = kNaN;
};

// Successive positive peaks of x(t) (parabolic refinement), the mean period between
// them and the damping ratio from the logarithmic decrement (NaN with fewer than three
// peaks). Peaks below `peak_floor` times the first are left out (noise of a decayed
// signal): the first such peak ends the search.
Decay analyse_decay(const std::vector<double>& t, const std::vector<double>& x, double peak_floor);

// The static offset curve of a scenario's mooring: the restoring force in x (positive:
// toward equilibrium) at offsets 0, step, ..., (points - 1) step in x, yaw 0. The
// mooring is built by core's build_mooring(), as the moored run builds it.
struct OffsetCurve {
  std::vector<double> offset_m, force_n;
  double kx_lines_n_m = kNaN;  // the lines' stiffness at zero offset
  std::string error;           // building the mooring failed
};
OffsetCurve static_offset_curve(const Scenario& s, double step_m, int points);

// Two kinds of comparison, kept apart on purpose (the report's introduction says so):
// a Check is about the model's correctness (the free decay against its own mooring,
// trends that must hold whatever the level); one that fails makes the command exit 1.
// A Target is a level against the paper's published numbers; it is reported met or
// missed with the factor still to go and does not change the exit code, because the
// levels are an open question of the model (issue: loads at the paper's level) and a
// check that fails on every run tells nothing. Neither kind is ever widened to pass.
struct Check {
  std::string name;
  double value = kNaN;
  std::string target;
  bool passed = false;
};

struct Target {
  std::string name;
  double value = kNaN;
  double lo = kNaN, hi = kNaN;  // the band, in the unit of value
  std::string unit;             // of value and the band ("" when dimensionless)
  std::string band_text;        // the band as the report shows it
  // The remaining factor: the band's centre over our value (above 1: we are below the
  // paper by that factor; below 1: above it by its inverse). NaN when the run failed.
  double factor() const { return 0.5 * (lo + hi) / value; }
  bool met() const { return std::isfinite(value) && value >= lo && value <= hi; }
};

// "met", or "**missed**, x1.51 below the paper" (the factor to go, always >= 1 as
// printed), or "**missed** (no value)".
std::string target_verdict(const Target& t);

}  // namespace icedem::validation
