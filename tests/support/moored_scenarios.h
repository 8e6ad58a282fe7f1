// Set-ups shared by the core suites that run moored scenarios: the Kulluk catenary
// line, four linear mooring lines whose stiffness is known by hand, the small moored
// scenarios the tests start from, and a series column by name. Each test states what it
// changes on top of these; the expectations stay in the tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/catenary.h"
#include "core/run.h"

namespace icedem::test {

// A channel of `s` by name; a missing channel fails the test (and reads column 0).
inline const std::vector<double>& column(const Series& s, const char* channel) {
  const int c = s.index_of(channel);
  EXPECT_GE(c, 0) << channel;
  return s.columns[static_cast<size_t>(std::max(c, 0))];
}

// The Kulluk line of docs/model.md §6.3 as the moored preset has it (depth 32 m, 650 m,
// EA 5.0e5 kN, 205 kg/m wet = 2011 N/m, no seabed friction), written out rather than
// taken from CatenaryLine's defaults, so that a changed default shows in the tests.
inline CatenaryLine kulluk_line() {
  CatenaryLine l;
  l.length_m = 650.0;
  l.ea_n = 5.0e8;
  l.weight_n_m = 2011.0;
  l.height_m = 32.0;
  l.seabed_friction = 0.0;
  return l;
}

// Four lines at 0, 90, 180 and 270 degrees, fairleads on a circle of radius r and
// anchors a span D beyond them, each with the linear curve T(d) = T0 + k d over
// d in [-3, 3] m. At a small offset x along a line the two lines along it give 2 k x
// and the two across, tilted by x / D, give 2 T0 x / D: K = 2 k + 2 T0 / D.
struct FourLinearLines {
  double k_n_m = 1.5e6;             // k, the curve's slope
  double pretension_n = 5.0e6;      // T0, the tension at zero offset
  double span_m = 500.0;            // D, fairlead to anchor at zero offset
  double fairlead_radius_m = 35.0;  // r: the 70 m floater's waterline

  std::vector<MooringLineSpec> lines() const {
    const double k = k_n_m, t0 = pretension_n, D = span_m, r = fairlead_radius_m;
    std::vector<MooringLineSpec> out;
    for (int q = 0; q < 4; ++q) {
      const double a = q * std::numbers::pi / 2;
      const Vec2 u{std::cos(a), std::sin(a)};
      out.push_back(
          {r * u, (r + D) * u, {{-3.0, t0 - 3.0 * k}, {3.0, t0 + 3.0 * k}}, std::nullopt});
    }
    return out;
  }
};

// The moored defaults (the Kulluk floater on its catenary spread) in open water, a row
// every `interval_s`, no frames.
inline Scenario open_water_moored(double duration_s, double interval_s) {
  Scenario s;
  s.type = ScenarioType::kMoored;
  s.ice.concentration = 0.0;
  s.duration_s = duration_s;
  s.output.interval_s = interval_s;
  s.output.frames = 0;
  return s;
}

// The floater driven at (1.5, -0.5) m/s through open water: its offsets are linear in
// time.
inline Scenario driven_open_water(double duration_s, double interval_s) {
  Scenario s = open_water_moored(duration_s, interval_s);
  s.mooring.mode = MooringMode::kDriven;
  s.floater.drive_velocity_m_s = {1.5, -0.5};
  return s;
}

// The moored defaults (50%, 50 m floes) on a reduced square field, no frames: ice
// reaches the floater within the run.
inline Scenario small_field_moored(double side_m, double duration_s) {
  Scenario s;
  s.type = ScenarioType::kMoored;
  s.ice.field_length_m = side_m;
  s.ice.field_width_m = side_m;
  s.duration_s = duration_s;
  s.output.frames = 0;
  return s;
}

}  // namespace icedem::test
