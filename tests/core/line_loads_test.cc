// Per-line mooring results (docs/mooring.md, "Per-line results"): the catenary's loads
// at a span against a bisection written here and against hand-computed limits, and
// the summary's `mooring.lines` and the `line_K_tension_n` channels of moored runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/catenary.h"
#include "core/run.h"
#include "support/moored_scenarios.h"

namespace icedem {
namespace {

// The Kulluk line (docs/model.md §6.3) and the spread's layout around it.
using test::kulluk_line;
constexpr double kPretensionN = 2.0e6;
constexpr double kFairleadRadiusM = 35.0;  // half the 70 m floater's diameter

// --- An independent solution of the elastic catenary (C_B = 0) --------------------
//
// The equations of docs/mooring.md in their plain forms, solved by nested bisection:
// for a horizontal tension H the height equation fixes V (the fairlead's height grows
// with V on both branches), and the span then grows with H. No Newton step, no start
// guess and none of core/catenary.cc's rewritten forms.
struct Shape {
  double x, z;
};
Shape plain_shape(const CatenaryLine& l, double H, double V) {
  const double w = l.weight_n_m, L = l.length_m, EA = l.ea_n;
  const auto asinh_ = [](double u) { return std::log(u + std::sqrt(1 + u * u)); };
  if (V >= w * L) {  // fully suspended
    const double Va = V - w * L;
    return {H / w * (asinh_(V / H) - asinh_(Va / H)) + H * L / EA,
            H / w * (std::sqrt(1 + (V / H) * (V / H)) - std::sqrt(1 + (Va / H) * (Va / H))) +
                (V * L - w * L * L / 2) / EA};
  }
  return {L - V / w + H / w * asinh_(V / H) + H * L / EA,
          H / w * (std::sqrt(1 + (V / H) * (V / H)) - 1) + V * V / (2 * EA * w)};
}

double bisect_v(const CatenaryLine& l, double H) {
  double lo = 0.0, hi = l.weight_n_m * l.length_m;
  while (plain_shape(l, H, hi).z < l.height_m) hi *= 2;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (plain_shape(l, H, mid).z < l.height_m ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Hand {
  double H, V;
};
// The fairlead tensions at span x (above the slack limit).
Hand bisect_span(const CatenaryLine& l, double span) {
  double lo = 0.0, hi = 1.0;
  while (plain_shape(l, hi, bisect_v(l, hi)).x < span) hi *= 2;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (plain_shape(l, mid, bisect_v(l, mid)).x < span ? lo : hi) = mid;
  }
  const double H = 0.5 * (lo + hi);
  return {H, bisect_v(l, H)};
}
// The span at which H equals the pretension: the spread's zero-offset span x0.
double hand_span0(const CatenaryLine& l, double H) {
  return plain_shape(l, H, bisect_v(l, H)).x;
}

// Relative agreement the nested bisection reaches (200 halvings: rounding-limited).
constexpr double kHandTol = 1e-8;

TEST(LineLoads, CatenaryAtFixedOffsetsMatchesAnIndependentBisection) {
  const CatenaryLine l = kulluk_line();
  const double x0 = hand_span0(l, kPretensionN);
  const double wl = l.weight_n_m * l.length_m;
  // From well slack to past the anchor's uplift (between +16.5 and +17 m).
  for (const double d : {-25.0, -5.0, 0.0, 2.0, 10.0, 16.0, 18.0, 25.0}) {
    const Hand hand = bisect_span(l, x0 + d);
    Result<CatenaryState> st = catenary_state(l, x0 + d);
    ASSERT_TRUE(st.ok()) << st.status().ToString();
    const double t_hand = std::hypot(hand.H, hand.V);
    EXPECT_NEAR(st->horizontal_n, hand.H, kHandTol * t_hand) << "d = " << d;
    EXPECT_NEAR(st->vertical_n, hand.V, kHandTol * t_hand) << "d = " << d;
    EXPECT_NEAR(fairlead_tension_n(*st), t_hand, kHandTol * t_hand) << "d = " << d;
    // C_B = 0: the anchor feels the whole horizontal tension; it is pulled up only once
    // the line has left the seabed (V > w L), by what the suspended weight does not carry.
    EXPECT_NEAR(st->anchor_horizontal_n, hand.H, kHandTol * t_hand) << "d = " << d;
    EXPECT_NEAR(st->anchor_vertical_n, std::max(hand.V - wl, 0.0), kHandTol * t_hand)
        << "d = " << d;
    EXPECT_EQ(st->anchor_vertical_n > 0.0, d >= 17.0) << "d = " << d;
  }
  // At zero offset the horizontal tension is the pretension.
  Result<CatenaryState> zero = catenary_state(l, x0);
  ASSERT_TRUE(zero.ok());
  EXPECT_NEAR(zero->horizontal_n, kPretensionN, 1e-7 * kPretensionN);
}

TEST(LineLoads, TautNearlyWeightlessLineIsAStretchedSpring) {
  // A line of negligible weight pulled past its length is straight: tension
  // EA (c / L - 1) along the chord c = sqrt(x^2 + h^2), the same at both ends.
  CatenaryLine l;
  l.length_m = 100.0;
  l.ea_n = 1e8;
  l.weight_n_m = 1e-3;  // w L = 0.1 N against a 1 MN tension
  l.height_m = 30.0;
  const double chord = 101.0, x = std::sqrt(chord * chord - 30.0 * 30.0);
  const double t = l.ea_n * (chord / l.length_m - 1.0);  // 1.0e6 N
  Result<CatenaryState> st = catenary_state(l, x);
  ASSERT_TRUE(st.ok()) << st.status().ToString();
  // The weight bends the chord by w L / T ~ 1e-7; 1e-6 of the tension leaves room.
  const double tol = 1e-6 * t;
  EXPECT_NEAR(fairlead_tension_n(*st), t, tol);
  EXPECT_NEAR(st->anchor_horizontal_n, t * x / chord, tol);
  EXPECT_NEAR(st->anchor_vertical_n, t * 30.0 / chord, tol);
  EXPECT_EQ(st->grounded_length_m, 0.0);
}

TEST(LineLoads, SlackLineHangsItsVerticalPartOnTheFairlead) {
  // Below the slack span the suspended part is vertical: h = V/w + V^2 / (2 EA w),
  // i.e. V = -EA + sqrt(EA^2 + 2 EA w h); no horizontal tension, no pull on the anchor.
  const CatenaryLine l = kulluk_line();
  const double ea = l.ea_n, w = l.weight_n_m, h = l.height_m;
  const double v = -ea + std::sqrt(ea * ea + 2 * ea * w * h);  // about w h = 64.4 kN
  Result<CatenaryState> st = catenary_state(l, catenary_slack_span(l) - 1.0);
  ASSERT_TRUE(st.ok()) << st.status().ToString();
  EXPECT_EQ(st->horizontal_n, 0.0);
  EXPECT_NEAR(st->vertical_n, v, 1e-6 * v);
  EXPECT_NEAR(fairlead_tension_n(*st), v, 1e-6 * v);
  EXPECT_EQ(st->anchor_horizontal_n, 0.0);
  EXPECT_EQ(st->anchor_vertical_n, 0.0);
}

// The run keeps only each line's largest span and solves the catenary there once
// (docs/mooring.md): that is exact only if every reported load grows with the span.
TEST(LineLoads, EveryReportedLoadGrowsWithTheSpan) {
  for (const double friction : {0.0, 0.5}) {
    CatenaryLine l = kulluk_line();
    l.seabed_friction = friction;
    const double x0 = hand_span0(l, kPretensionN);
    CatenaryState prev;
    bool first = true;
    int suspended = 0;
    for (double d = -35.0; d <= 40.0; d += 0.05) {
      Result<CatenaryState> st = catenary_state(l, x0 + d);
      ASSERT_TRUE(st.ok()) << "d = " << d << ": " << st.status().ToString();
      if (!first) {
        const double slack = 1e-12 * fairlead_tension_n(*st);
        EXPECT_GE(fairlead_tension_n(*st), fairlead_tension_n(prev) - slack) << "d = " << d;
        EXPECT_GE(st->anchor_horizontal_n, prev.anchor_horizontal_n - slack) << "d = " << d;
        EXPECT_GE(st->anchor_vertical_n, prev.anchor_vertical_n - slack) << "d = " << d;
      }
      suspended += st->anchor_vertical_n > 0.0;
      prev = *st;
      first = false;
    }
    EXPECT_GT(suspended, 100) << "the sweep must reach past the anchor's uplift";
  }
}

// --- Moored runs ---------------------------------------------------------------------

// The Kulluk spread in open water (no floes), short, every line's tension recorded.
Scenario open_water_kulluk(double duration_s) {
  Scenario s = test::open_water_moored(duration_s, 0.1);
  s.output.line_tensions = true;
  return s;
}

// Where line k of the Kulluk spread is at a floater offset: the fairlead-anchor span.
double kulluk_span(int k, Vec2 offset, double x0) {
  const double a = (15.0 + 30.0 * k) * std::numbers::pi / 180.0;
  const Vec2 u{std::cos(a), std::sin(a)};
  const Vec2 anchor = (kFairleadRadiusM + x0) * u;
  const Vec2 fairlead = offset + kFairleadRadiusM * u;
  return norm(anchor - fairlead);
}

TEST(LineLoads, HeldAtAnOffsetEveryCatenaryLineCarriesItsHandComputedTension) {
  Scenario s = open_water_kulluk(2.0);
  s.mooring.mode = MooringMode::kFixed;
  const Vec2 offset{3.0, -2.0};
  s.floater.initial_offset_m = offset;
  s.mooring.catenary.mbl_n = 1.2e7;
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const std::vector<LineSummary>& lines = r->summary.mooring->lines;
  ASSERT_EQ(lines.size(), 12u);
  const CatenaryLine l = kulluk_line();
  const double x0 = hand_span0(l, kPretensionN);
  const double wl = l.weight_n_m * l.length_m;
  const Series& series = r->series;
  ASSERT_EQ(series.channels.size(), 12u + 12u);
  ASSERT_GT(series.samples(), 5u);
  for (int k = 0; k < 12; ++k) {
    const Hand hand = bisect_span(l, kulluk_span(k, offset, x0));
    const double t = std::hypot(hand.H, hand.V);
    // The floater's centroid is its outline's, 1e-13 m from the offset at most.
    const double tol = 1e-6 * t;
    const LineSummary& ls = lines[static_cast<size_t>(k)];
    EXPECT_NEAR(ls.heading_deg, 15.0 + 30.0 * k, 1e-12) << "line " << k;
    EXPECT_NEAR(ls.max_tension_n, t, tol) << "line " << k;
    EXPECT_NEAR(ls.max_anchor_horizontal_n, hand.H, tol) << "line " << k;
    EXPECT_NEAR(ls.max_anchor_vertical_n, std::max(hand.V - wl, 0.0), tol) << "line " << k;
    ASSERT_TRUE(ls.safety_factor.has_value());
    EXPECT_NEAR(*ls.safety_factor, 1.2e7 / t, 1e-6 * 1.2e7 / t) << "line " << k;
    // Held still, every sample of the line's channel is the same tension.
    const int c = series.index_of("line_" + std::to_string(k + 1) + "_tension_n");
    ASSERT_GE(c, 0) << "line " << k;
    for (const double v : series.columns[static_cast<size_t>(c)]) {
      EXPECT_NEAR(v, t, tol) << "line " << k;
    }
  }
  // The line toward -x, +y (heading 135 degrees) is stretched the most by (3, -2):
  // about 3.5 m, far beyond the zero-offset tension.
  EXPECT_GT(lines[4].max_tension_n, 1.5 * kPretensionN);
}

TEST(LineLoads, HeldAtAnOffsetCurveLinesReadTheirCurves) {
  // Four linear lines at 0, 90, 180, 270 degrees (fairleads at 35 m, anchors 500 m
  // beyond), T(d) = T0 + k d. Held at (1.5, 0): the line at 0 degrees is shortened by
  // 1.5 m, the one at 180 stretched by 1.5 m, the cross lines by sqrt(500^2 + 1.5^2) - 500.
  Scenario s = open_water_kulluk(1.0);
  s.mooring.mode = MooringMode::kFixed;
  s.floater.initial_offset_m = {1.5, 0.0};
  const test::FourLinearLines four;
  const double k = four.k_n_m, t0 = four.pretension_n, D = four.span_m;
  s.mooring.lines = four.lines();
  s.mooring.lines[2].mbl_n = 2.0e7;
  Result<RunResult> run = run_scenario(s, nullptr);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  const std::vector<LineSummary>& lines = run->summary.mooring->lines;
  ASSERT_EQ(lines.size(), 4u);
  const double cross = std::sqrt(D * D + 1.5 * 1.5) - D;
  const double expected[4] = {t0 - 1.5 * k, t0 + cross * k, t0 + 1.5 * k, t0 + cross * k};
  for (size_t q = 0; q < 4; ++q) {
    const double tol = 1e-9 * t0;  // the offset to 1e-13 m times k, and rounding
    EXPECT_NEAR(lines[q].heading_deg, 90.0 * static_cast<double>(q), 1e-12);
    EXPECT_NEAR(lines[q].max_tension_n, expected[q], tol) << "line " << q;
    EXPECT_NEAR(lines[q].max_anchor_horizontal_n, expected[q], tol) << "line " << q;
    EXPECT_EQ(lines[q].max_anchor_vertical_n, 0.0) << "line " << q;
    EXPECT_EQ(lines[q].safety_factor.has_value(), q == 2) << "line " << q;
    const int c = run->series.index_of("line_" + std::to_string(q + 1) + "_tension_n");
    ASSERT_GE(c, 0);
    EXPECT_NEAR(run->series.columns[static_cast<size_t>(c)].back(), expected[q], tol);
  }
  EXPECT_NEAR(*lines[2].safety_factor, 2.0e7 / (t0 + 1.5 * k), 1e-9);
}

TEST(LineLoads, ReleaseFromTwoMetresPeaksAtTheCatenarysTensionAtTwoMetres) {
  // Released from (2, 0) in open water, the floater swings back through the spread
  // with 4% damping: the most stretched line is the most loaded at the release.
  Scenario s = open_water_kulluk(40.0);  // two natural periods (19 s)
  const Vec2 offset{2.0, 0.0};
  s.floater.initial_offset_m = offset;
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const CatenaryLine l = kulluk_line();
  const double x0 = hand_span0(l, kPretensionN);
  double expected = 0.0, largest = 0.0, largest_sample = 0.0;
  for (int k = 0; k < 12; ++k) {
    const Hand hand = bisect_span(l, kulluk_span(k, offset, x0));
    expected = std::max(expected, std::hypot(hand.H, hand.V));
    largest = std::max(largest, r->summary.mooring->lines[static_cast<size_t>(k)].max_tension_n);
    const int c = r->series.index_of("line_" + std::to_string(k + 1) + "_tension_n");
    ASSERT_GE(c, 0);
    const auto& col = r->series.columns[static_cast<size_t>(c)];
    largest_sample = std::max(largest_sample, *std::max_element(col.begin(), col.end()));
  }
  EXPECT_NEAR(largest, expected, 0.01 * expected);
  // The maxima include the released state itself; the samples (the first a step
  // after the release, measured -0.29%) follow the swing and cannot exceed them.
  EXPECT_LE(largest_sample, largest * (1.0 + 1e-12));
  EXPECT_NEAR(largest_sample, expected, 0.01 * expected);
  // The lines at 165 and 195 degrees, anchored upstream, carry it (2 cos 15 = 1.93 m).
  EXPECT_NEAR(r->summary.mooring->lines[5].max_tension_n, largest, 1e-9 * largest);
}

TEST(LineLoads, RecordingLineTensionsChangesNoOtherNumber) {
  Scenario on = open_water_kulluk(30.0);
  on.floater.initial_offset_m = {1.0, 0.5};
  Scenario off = on;
  off.output.line_tensions = false;
  Result<RunResult> a = run_scenario(on, nullptr), b = run_scenario(off, nullptr);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(b->series.channels.size(), 12u);
  ASSERT_EQ(a->series.channels.size(), 24u);
  for (size_t c = 0; c < 12; ++c) {
    EXPECT_EQ(a->series.channels[c], b->series.channels[c]);
    EXPECT_EQ(a->series.columns[c], b->series.columns[c]) << b->series.channels[c];
  }
  EXPECT_EQ(a->summary.mooring_load->max, b->summary.mooring_load->max);
  EXPECT_EQ(a->summary.mooring_load->std, b->summary.mooring_load->std);
  EXPECT_EQ(a->summary.offset->max_m, b->summary.offset->max_m);
  ASSERT_EQ(b->summary.mooring->lines.size(), 12u);
  for (size_t k = 0; k < 12; ++k) {
    EXPECT_EQ(a->summary.mooring->lines[k].max_tension_n,
              b->summary.mooring->lines[k].max_tension_n);
    EXPECT_FALSE(b->summary.mooring->lines[k].safety_factor.has_value());
  }
}

TEST(LineLoads, TheCostEstimateCountsTheLineChannels) {
  for (const bool explicit_lines : {false, true}) {
    Scenario s = open_water_kulluk(2.0);
    if (explicit_lines) {
      for (int q = 0; q < 3; ++q) {
        const double a = 2.0 * std::numbers::pi * q / 3.0;
        const Vec2 u{std::cos(a), std::sin(a)};
        s.mooring.lines.push_back({35.0 * u, 535.0 * u, {{-3.0, 1e6}, {3.0, 2e6}}, std::nullopt});
      }
    }
    Result<CostEstimate> e = estimate_cost(s);
    Result<RunResult> r = run_scenario(s, nullptr);
    ASSERT_TRUE(e.ok() && r.ok());
    EXPECT_EQ(e->series_channels, explicit_lines ? 12 + 3 : 12 + 12);
    EXPECT_EQ(e->series_channels, static_cast<int>(r->series.channels.size()));
  }
}

}  // namespace
}  // namespace icedem
