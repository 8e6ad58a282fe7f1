// Quasi-static elastic catenary (core/catenary.h) against theory: the catenary
// equations written out again here, hand-computed shapes, the closed-form stiffness of
// a line resting on the seabed, and the Kulluk line of docs/model.md §6.3.
#include "core/catenary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "support/moored_scenarios.h"

namespace icedem {
namespace {

// The Kulluk line (docs/model.md §6.3): depth 32 m, 650 m, EA 5.0e5 kN, 205 kg/m wet.
CatenaryLine kulluk() {
  return test::kulluk_line();
}

// Residuals of the two catenary equations of Jonkman (2007), NREL/TP-500-41958,
// appendix, written independently of core/catenary.cc (plain forms, no rewriting for
// cancellation), relative to the span and to the height.
struct Residual {
  double x, z;
};
Residual residual(const CatenaryLine& l, double H, double V, double span) {
  const double w = l.weight_n_m, L = l.length_m, EA = l.ea_n, h = l.height_m;
  double x, z;
  if (V >= w * L) {
    const double Va = V - w * L;
    x = H / w *
            (std::log(V / H + std::sqrt(1 + (V / H) * (V / H))) -
             std::log(Va / H + std::sqrt(1 + (Va / H) * (Va / H)))) +
        H * L / EA;
    z = H / w * (std::sqrt(1 + (V / H) * (V / H)) - std::sqrt(1 + (Va / H) * (Va / H))) +
        (V * L - w * L * L / 2) / EA;
  } else {
    const double LB = L - V / w;
    x = LB + H / w * std::log(V / H + std::sqrt(1 + (V / H) * (V / H))) + H * L / EA;
    const double cb = l.seabed_friction;
    if (cb > 0) {
      const double g = LB - H / (cb * w);
      x += cb * w / (2 * EA) * (-LB * LB + g * std::max(g, 0.0));
    }
    z = H / w * (std::sqrt(1 + (V / H) * (V / H)) - 1) + V * V / (2 * EA * w);
  }
  return {(x - span) / span, (z - h) / h};
}

// Closed-form zero-offset stiffness of a line resting on the seabed (C_B = 0).
//
// Inextensible part: with a = H/w the catenary parameter, the suspended length s that
// leaves the seabed tangentially and reaches height h obeys h = a (cosh(x_s/a) - 1),
// i.e. h = a (sqrt(1 + (s/a)^2) - 1), so s = sqrt(h^2 + 2 a h) and 1 + (s/a)^2 =
// ((a + h)/a)^2. The span is x = (L - s) + a asinh(s/a). Differentiating, with
// ds/da = h/s:
//   dx/da = -h/s + asinh(s/a) + a (h/s - s/a) / (a sqrt(1 + (s/a)^2))
//         = asinh(s/a) - h/s + a h / ((a + h) s) - s / (a + h)
//         = asinh(s/a) - (h^2 + s^2) / ((a + h) s)       [h^2 + s^2 = 2 h (a + h)]
//         = asinh(s/a) - 2 h / s,
// so k_cat = dH/dx = w / (asinh(s/a) - 2 h / s).
// Elastic part: the stretch H L / EA adds a spring k_el = EA / L in series:
//   1/k = 1/k_cat + L/EA.
// (It neglects the V^2 / (2 EA w) lift of the height equation and the stretch of the
// suspended part beyond H L / EA: both are of order V / EA, below 0.1% for the Kulluk
// line, which leaves the 1% tolerance for the series approximation itself.)
double closed_form_stiffness(const CatenaryLine& l, double H) {
  const double w = l.weight_n_m, h = l.height_m;
  const double a = H / w, s = std::sqrt(h * h + 2 * a * h);
  const double k_cat = w / (std::asinh(s / a) - 2 * h / s);
  return 1.0 / (1.0 / k_cat + l.length_m / l.ea_n);
}

TEST(Catenary, HandComputedSeabedContact) {
  // Inextensible (EA = 1e15 N) line, w = 1000 N/m, h = 50 m, L = 300 m, H = 100 kN:
  // a = 100 m, s = sqrt(50^2 + 2 * 100 * 50) = 50 sqrt(5) = 111.80340 m,
  // s/a = sqrt(5)/2 and asinh(sqrt(5)/2) = ln(sqrt(5)/2 + 3/2) = ln(phi^2) = 2 ln(phi),
  // x = 300 - 50 sqrt(5) + 200 ln(phi) = 300 - 111.80340 + 96.24237 = 284.43897 m,
  // V = w s = 111803.40 N, on the seabed L_B = 188.19660 m.
  CatenaryLine l{300.0, 1e15, 1000.0, 50.0, 0.0};
  const double phi = (1 + std::sqrt(5.0)) / 2;
  const double x = 300 - 50 * std::sqrt(5.0) + 200 * std::log(phi);
  EXPECT_NEAR(x, 284.43897, 1e-5);  // the hand value above
  Result<CatenaryState> s = solve_catenary(l, x);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  // 1e-6 relative: far above the solver's 1e-11 residual times the condition dH/dx * x/H.
  EXPECT_NEAR(s->horizontal_n, 1e5, 1e-6 * 1e5);
  EXPECT_NEAR(s->vertical_n, 50000 * std::sqrt(5.0), 1e-6 * 1e5);
  EXPECT_NEAR(s->grounded_length_m, 300 - 50 * std::sqrt(5.0), 1e-6);
  EXPECT_DOUBLE_EQ(s->anchor_vertical_n, 0.0);
  EXPECT_NEAR(s->anchor_horizontal_n, 1e5, 1e-6 * 1e5);  // no friction: H reaches the anchor

  // The inverse: the span at H = 100 kN.
  Result<CatenaryState> t = catenary_at_tension(l, 1e5);
  ASSERT_TRUE(t.ok());
  EXPECT_NEAR(t->span_m, x, 1e-9 * x);
}

TEST(Catenary, HandComputedFullySuspendedLine) {
  // Inextensible, w = 1000 N/m, L = 100 m, fairlead H = 50 kN, V = 150 kN: then
  // V/H = 3 and (V - wL)/H = 1, so
  //   x = 50 (asinh 3 - asinh 1) = 50 (1.8184465 - 0.8813736) = 46.853645 m,
  //   h = 50 (sqrt 10 - sqrt 2) = 50 (3.1622777 - 1.4142136) = 87.403206 m,
  // and the anchor is pulled up by V - wL = 50 kN.
  CatenaryLine l{100.0, 1e15, 1000.0, 87.403206, 0.0};
  Result<CatenaryState> s = solve_catenary(l, 46.853645);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  // 1e-5 relative: the hand values carry 8 digits.
  EXPECT_NEAR(s->horizontal_n, 5e4, 1e-5 * 5e4);
  EXPECT_NEAR(s->vertical_n, 1.5e5, 1e-5 * 1.5e5);
  EXPECT_NEAR(s->anchor_vertical_n, 5e4, 1e-5 * 1.5e5);
  EXPECT_DOUBLE_EQ(s->grounded_length_m, 0.0);
  const Residual r = residual(l, s->horizontal_n, s->vertical_n, 46.853645);
  EXPECT_LT(std::abs(r.x), 1e-6);
  EXPECT_LT(std::abs(r.z), 1e-6);
}

TEST(Catenary, TautLineApproachesAStretchedStraightLine) {
  // A light line (w L = 100 N) stretched to 104.403 m between points 100 m apart and
  // 30 m high: strain 0.0440307, tension EA * strain = 44030.7 N along the chord, so
  // H = T * 100 / 104.403 and V = T * 30 / 104.403 + w L / 2 (the fairlead carries half
  // the weight). Sag changes H by O((w L / T)^2) ~ 1e-5: tolerance 1e-4 relative.
  CatenaryLine l{100.0, 1e6, 1.0, 30.0, 0.0};
  const double chord = std::sqrt(100.0 * 100.0 + 30.0 * 30.0);
  const double T = 1e6 * (chord / 100.0 - 1);
  Result<CatenaryState> s = solve_catenary(l, 100.0);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_NEAR(s->horizontal_n, T * 100 / chord, 1e-4 * T);
  EXPECT_NEAR(s->vertical_n, T * 30 / chord + 50.0, 1e-4 * T);
  EXPECT_GT(s->anchor_vertical_n, 0.0);
  const Residual r = residual(l, s->horizontal_n, s->vertical_n, 100.0);
  EXPECT_LT(std::abs(r.x), 1e-6);
  EXPECT_LT(std::abs(r.z), 1e-6);
}

// Spans from just above slack to well into the taut range, for several lines: the solver
// converges, satisfies the equations and agrees with the inverse (span at tension).
TEST(Catenary, SolverConvergesFromSlackToTaut) {
  const CatenaryLine lines[] = {
      kulluk(),
      {1000.0, 1e9, 1000.0, 100.0, 0.0},
      {300.0, 3e9, 1000.0, 50.0, 0.0},
      {650.0, 5e8, 2011.0, 32.0, 0.5},  // seabed friction
      {120.0, 2e8, 500.0, 100.0, 0.0},  // deep water, short: mostly suspended
  };
  int solved = 0;
  for (const CatenaryLine& l : lines) {
    const double slack = catenary_slack_span(l);
    const double taut = std::sqrt(l.length_m * l.length_m - l.height_m * l.height_m);
    for (int k = 0; k <= 400; ++k) {
      // From 1 mm above slack to 3% beyond the straight-line span.
      const double x = slack + 1e-3 + (1.03 * taut - slack) * k / 400.0;
      Result<CatenaryState> s = solve_catenary(l, x);
      ASSERT_TRUE(s.ok()) << "L " << l.length_m << " x " << x << ": " << s.status().ToString();
      const Residual r = residual(l, s->horizontal_n, s->vertical_n, x);
      // Relative residuals below 1e-6 (the solver aims at 1e-11).
      ASSERT_LT(std::abs(r.x), 1e-6) << "L " << l.length_m << " x " << x;
      ASSERT_LT(std::abs(r.z), 1e-6) << "L " << l.length_m << " x " << x;
      ASSERT_LT(s->iterations, 100) << "fell back to bisection at x " << x;
      Result<CatenaryState> back = catenary_at_tension(l, s->horizontal_n);
      ASSERT_TRUE(back.ok());
      ASSERT_NEAR(back->span_m, x, 1e-8 * x);
      ++solved;
    }
  }
  EXPECT_EQ(solved, 5 * 401);
}

TEST(Catenary, CurvePointsSatisfyTheCatenaryEquations) {
  for (bool uplift : {false, true}) {
    CatenaryCurveOptions o;
    o.allow_anchor_uplift = uplift;
    o.min_offset_m = -35.0;  // reaches the slack limit (about -31.9 m)
    Result<CatenaryCurve> c = catenary_curve(kulluk(), 2.0e6, o);
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    ASSERT_EQ(c->states.size(), c->curve.offset_m.size());
    double worst = 0.0;
    int slack_points = 0;
    for (size_t k = 0; k < c->states.size(); ++k) {
      const CatenaryState& s = c->states[k];
      const double d = c->curve.offset_m[k];
      EXPECT_DOUBLE_EQ(s.span_m, c->span0_m + d);
      EXPECT_DOUBLE_EQ(c->curve.tension_n[k], s.horizontal_n);
      if (s.horizontal_n == 0.0) {
        EXPECT_LE(s.span_m, catenary_slack_span(kulluk()));
        ++slack_points;
        continue;
      }
      const Residual r = residual(kulluk(), s.horizontal_n, s.vertical_n, s.span_m);
      worst = std::max({worst, std::abs(r.x), std::abs(r.z)});
    }
    EXPECT_LT(worst, 1e-6);      // relative residual at every tabulated point
    EXPECT_EQ(slack_points, 7);  // -35 .. -32 m in 0.5 m steps
    EXPECT_DOUBLE_EQ(c->curve.offset_m.front(), -35.0);
    if (uplift) {
      EXPECT_DOUBLE_EQ(c->curve.offset_m.back(), 30.0);
      EXPECT_GT(c->states.back().anchor_vertical_n, 0.0);
    } else {
      // Stops at the last offset with line on the seabed.
      EXPECT_LT(c->curve.offset_m.back(), 30.0);
      EXPECT_GT(c->states.back().grounded_length_m, 0.0);
      Result<CatenaryState> next = solve_catenary(kulluk(), c->states.back().span_m + 0.5);
      ASSERT_TRUE(next.ok());
      EXPECT_GT(next->vertical_n, kulluk().weight_n_m * kulluk().length_m);
    }
    std::printf(
        "[kulluk curve%s] x0 = %.4f m, %zu points over [%.1f, %.1f] m, residual %.2e, "
        "H(end) = %.4g N\n",
        uplift ? ", uplift allowed" : "", c->span0_m, c->states.size(), c->curve.offset_m.front(),
        c->curve.offset_m.back(), worst, c->curve.tension_n.back());
  }
}

TEST(Catenary, ZeroOffsetStiffnessMatchesTheClosedForm) {
  const CatenaryLine cases[] = {
      kulluk(), {300.0, 3e9, 1000.0, 50.0, 0.0}, {1000.0, 1e9, 1000.0, 100.0, 0.0}};
  const double pretensions[] = {2.0e6, 1.0e5, 2.0e5};
  for (int i = 0; i < 3; ++i) {
    const CatenaryLine& l = cases[i];
    Result<CatenaryCurve> c = catenary_curve(l, pretensions[i]);
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    // Solver stiffness: central difference over +-1 cm (second-order, the curvature of
    // H(x) over 1 cm is far below 1e-4 relative).
    const double dx = 0.01;
    Result<CatenaryState> up = solve_catenary(l, c->span0_m + dx);
    Result<CatenaryState> dn = solve_catenary(l, c->span0_m - dx);
    ASSERT_TRUE(up.ok() && dn.ok());
    const double k = (up->horizontal_n - dn->horizontal_n) / (2 * dx);
    const double k_closed = closed_form_stiffness(l, pretensions[i]);
    // 1% (the approximation's order-V/EA terms are below 0.3% here; a wrong sign of
    // the L/EA term or a missing elastic spring would be off by 30-200%).
    EXPECT_NEAR(k, k_closed, 0.01 * k_closed) << "case " << i;
    // The tabulated curve's secant over the 0.5 m knots either side of 0 (what the
    // Mooring sees) stays within 1% of the tangent.
    const auto& t = c->curve.tension_n;
    const auto& d = c->curve.offset_m;
    const size_t z = static_cast<size_t>(std::find(d.begin(), d.end(), 0.0) - d.begin());
    ASSERT_LT(z + 1, d.size());
    ASSERT_GT(z, 0u);
    const double secant = (t[z + 1] - t[z - 1]) / (d[z + 1] - d[z - 1]);
    EXPECT_NEAR(secant, k, 0.01 * k) << "case " << i;
    std::printf(
        "[stiffness case %d] dH/dx = %.6g N/m, closed form %.6g N/m (%+.3f%%), "
        "curve secant %.6g N/m (%+.3f%%)\n",
        i, k, k_closed, 100 * (k_closed / k - 1), secant, 100 * (secant / k - 1));
  }
}

TEST(Catenary, SeabedFrictionShortensTheSpanByTheFrictionTerm) {
  // With friction, at the same fairlead tension the grounded part is less stretched:
  // the span changes by (C_B w / (2 EA)) (-L_B^2 + g max(g, 0)), g = L_B - H / (C_B w),
  // and the anchor sees H - C_B w L_B (or 0 when friction takes it all).
  CatenaryLine l = kulluk();
  l.ea_n = 5.0e7;  // soft, so the term is large enough to see (cm)
  Result<CatenaryState> bare = catenary_at_tension(l, 5e5);
  for (double cb : {0.1, 1.0}) {
    l.seabed_friction = cb;
    Result<CatenaryState> fr = catenary_at_tension(l, 5e5);
    ASSERT_TRUE(bare.ok() && fr.ok());
    EXPECT_NEAR(fr->vertical_n, bare->vertical_n, 1e-6 * bare->vertical_n);  // height unaffected
    const double LB = bare->grounded_length_m, w = l.weight_n_m;
    const double g = LB - 5e5 / (cb * w);
    const double term = cb * w / (2 * l.ea_n) * (-LB * LB + g * std::max(g, 0.0));
    EXPECT_LT(term, -1e-3);
    EXPECT_NEAR(fr->span_m - bare->span_m, term, 1e-6);
    EXPECT_NEAR(fr->anchor_horizontal_n, std::max(5e5 - cb * w * LB, 0.0), 1e-6);
    // The solver inverts the friction branch too.
    Result<CatenaryState> s = solve_catenary(l, fr->span_m);
    ASSERT_TRUE(s.ok());
    EXPECT_NEAR(s->horizontal_n, 5e5, 1e-6 * 5e5);
  }
}

TEST(Catenary, RejectsBadInputs) {
  CatenaryLine l = kulluk();
  l.length_m = 30.0;  // shorter than the depth
  EXPECT_EQ(validate_catenary_line(l).field(), FieldRef(FieldId::kMooringCatenaryLengthM));
  l = kulluk();
  l.ea_n = -1.0;
  EXPECT_EQ(validate_catenary_line(l).field(), FieldRef(FieldId::kMooringCatenaryEaN));
  l = kulluk();
  l.weight_n_m = 0.0;
  EXPECT_EQ(validate_catenary_line(l).field(), FieldRef(FieldId::kMooringCatenaryWetWeightNM));
  l = kulluk();
  l.seabed_friction = -0.1;
  EXPECT_EQ(validate_catenary_line(l).field(), FieldRef(FieldId::kMooringCatenarySeabedFriction));
  l = kulluk();
  l.height_m = std::nan("");
  EXPECT_EQ(validate_catenary_line(l).field(), FieldRef(FieldId::kMooringCatenaryWaterDepthM));

  // Below the slack span there is no tension to solve for.
  const double slack = catenary_slack_span(kulluk());
  EXPECT_NEAR(slack, 650.0 - 32.0, 0.01);  // V/w is h less a 2 mm stretch
  Result<CatenaryState> s = solve_catenary(kulluk(), slack - 1.0);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kOutOfRange);

  EXPECT_FALSE(catenary_curve(kulluk(), -5.0).ok());
  // A pretension that lifts the whole line needs allow_anchor_uplift.
  Result<CatenaryCurve> high = catenary_curve(kulluk(), 2.0e7);
  ASSERT_FALSE(high.ok());
  EXPECT_EQ(high.status().field(), FieldRef(FieldId::kMooringCatenaryPretensionN));
  CatenaryCurveOptions o;
  o.allow_anchor_uplift = true;
  EXPECT_TRUE(catenary_curve(kulluk(), 2.0e7, o).ok());
  EXPECT_EQ(catenary_spread(0, 35.0, 15.0, kulluk(), 2e6).status().field(),
            FieldRef(FieldId::kMooringCatenaryCount));
  EXPECT_EQ(catenary_spread(12, 35.0, std::nan(""), kulluk(), 2e6).status().field(),
            FieldRef(FieldId::kMooringCatenaryFirstHeadingDeg));
  // The fairlead radius is no catenary field: it follows from the floater's outline,
  // and its error names the field the caller says it came from.
  EXPECT_EQ(catenary_spread(12, -1.0, 15.0, kulluk(), 2e6).status().field(),
            FieldRef(FieldId::kFloaterDiameterM));
  EXPECT_EQ(catenary_spread(12, -1.0, 15.0, kulluk(), 2e6, {}, FieldId::kFloaterPolygonM)
                .status()
                .field(),
            FieldRef(FieldId::kFloaterPolygonM));
  // A pretension the spread cannot use names the pretension through the spread too.
  EXPECT_EQ(catenary_spread(12, 35.0, 15.0, kulluk(), 2.0e7).status().field(),
            FieldRef(FieldId::kMooringCatenaryPretensionN));
}

TEST(Catenary, SpreadPlacesLinesOnTheirHeadings) {
  Result<CatenaryCurve> c = catenary_curve(kulluk(), 2.0e6);
  Result<std::vector<MooringLine>> lines = catenary_spread(12, 35.0, 15.0, kulluk(), 2.0e6);
  ASSERT_TRUE(c.ok() && lines.ok());
  ASSERT_EQ(lines->size(), 12u);
  for (int k = 0; k < 12; ++k) {
    const MooringLine& line = (*lines)[static_cast<size_t>(k)];
    const double a = (15.0 + 30.0 * k) * std::numbers::pi / 180.0;
    EXPECT_NEAR(line.fairlead_m.x, 35.0 * std::cos(a), 1e-12);
    EXPECT_NEAR(line.fairlead_m.y, 35.0 * std::sin(a), 1e-12);
    EXPECT_NEAR(norm(line.anchor_m), 35.0 + c->span0_m, 1e-9);
    EXPECT_NEAR(cross(line.fairlead_m, line.anchor_m), 0.0, 1e-6);  // radial
    EXPECT_NEAR(norm(line.anchor_m - line.fairlead_m), c->span0_m, 1e-9);
    EXPECT_EQ(line.curve.tension_n, c->curve.tension_n);
  }
}

}  // namespace
}  // namespace icedem
