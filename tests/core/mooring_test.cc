// Moored floater (core/mooring.h, docs/model.md §5.1) against theory: curve rules, Eq. 8 against
// a sum over the lines written out here, the yaw stiffness of a radial spread, the
// damping of Eq. 9, out-of-range reporting, and free decay in the real engine.
#include "core/mooring.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/catenary.h"
#include "core/polygon.h"
#include "core/world.h"
#include "support/moored_scenarios.h"
#include "support/world_bodies.h"

namespace icedem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMass = 2.8e7;      // Kulluk floater, kg (docs/model.md §6.3)
constexpr double kInertia = 1.64e9;  // kg m^2 (as published)
constexpr double kRadius = 35.0;     // fairlead radius: the 70 m waterline circle

using test::kulluk_line;

TensionCurve linear_curve(double t0, double k, double half_range) {
  return {{-half_range, half_range}, {t0 - k * half_range, t0 + k * half_range}};
}

// `count` radial lines with fairleads at kRadius and anchors at kRadius + span.
std::vector<MooringLine> radial_spread(int count, double span, const TensionCurve& curve,
                                       double first_deg = 15.0) {
  std::vector<MooringLine> lines;
  for (int k = 0; k < count; ++k) {
    const double a = (first_deg + 360.0 * k / count) * kPi / 180.0;
    const Vec2 u{std::cos(a), std::sin(a)};
    lines.push_back({kRadius * u, (kRadius + span) * u, curve});
  }
  return lines;
}

MooringParams params_for(std::vector<MooringLine> lines) {
  MooringParams p;
  p.lines = std::move(lines);
  p.mass_kg = kMass;
  p.yaw_inertia_kg_m2 = kInertia;
  return p;
}

Mooring make(MooringParams p) {
  Result<Mooring> m = Mooring::Create(std::move(p));
  EXPECT_TRUE(m.ok()) << m.status().ToString();
  return std::move(m).value();
}

// T(d) by a linear search over the segments, end values held outside.
double table(const TensionCurve& c, double d) {
  if (d <= c.offset_m.front()) return c.tension_n.front();
  for (size_t k = 1; k < c.offset_m.size(); ++k) {
    if (d <= c.offset_m[k]) {
      const double f = (d - c.offset_m[k - 1]) / (c.offset_m[k] - c.offset_m[k - 1]);
      return c.tension_n[k - 1] + f * (c.tension_n[k] - c.tension_n[k - 1]);
    }
  }
  return c.tension_n.back();
}

// Eq. 8 summed line by line from the geometry, with the reference at the origin.
Wrench independent_sum(const std::vector<MooringLine>& lines, const Pose& pose, double scale) {
  Wrench w;
  for (const MooringLine& l : lines) {
    const double d0 = std::hypot(l.anchor_m.x - l.fairlead_m.x, l.anchor_m.y - l.fairlead_m.y);
    const double rx = std::cos(pose.yaw) * l.fairlead_m.x - std::sin(pose.yaw) * l.fairlead_m.y;
    const double ry = std::sin(pose.yaw) * l.fairlead_m.x + std::cos(pose.yaw) * l.fairlead_m.y;
    const double vx = l.anchor_m.x - (pose.position.x + rx);
    const double vy = l.anchor_m.y - (pose.position.y + ry);
    const double dist = std::hypot(vx, vy);
    const double t = table(l.curve, scale * (dist - d0));
    const double fx = t * vx / dist, fy = t * vy / dist;
    w.force.x += fx;
    w.force.y += fy;
    w.moment += rx * fy - ry * fx;
  }
  return w;
}

// --- Curves ---------------------------------------------------------------------------

TEST(MooringCurve, ValidationNamesTheFieldAndThePoint) {
  const FieldRef field{FieldId::kMooringLineCurve, 3};
  const auto check = [&](const TensionCurve& c, const std::string& needle) {
    const Status s = c.validate(field);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << needle;
    EXPECT_EQ(s.field(), field);
    EXPECT_NE(s.message().find(needle), std::string::npos) << s.message();
  };
  check({{0.0}, {1.0}}, "at least 2");
  check({{-1.0, 1.0}, {1.0}}, "as many tensions");
  check({{-1.0, 1.0, 1.0}, {1.0, 2.0, 3.0}}, "strictly increasing");
  check({{-1.0, 2.0, 1.0}, {1.0, 2.0, 3.0}}, "strictly increasing");
  check({{-1.0, 0.0, 1.0}, {1.0, 3.0, 2.0}}, "must not decrease");
  check({{-1.0, std::nan(""), 1.0}, {1.0, 2.0, 3.0}}, "not finite");
  check({{-1.0, 1.0}, {1.0, HUGE_VAL}}, "not finite");
  check({{-1.0, 1.0}, {-1.0, 2.0}}, "cannot push");
  check({{1.0, 2.0}, {1.0, 2.0}}, "include 0");
  EXPECT_TRUE(TensionCurve({{0.0, 1.0}, {1.0, 1.0}}).validate(field).ok());  // flat is fine
}

TEST(MooringCurve, InterpolatesAndAppliesThePolicyOutsideItsRange) {
  const TensionCurve c{{-1.0, 0.0, 2.0}, {0.5e6, 1.0e6, 3.0e6}};
  ASSERT_TRUE(c.validate().ok());
  for (OutOfRangePolicy p : {OutOfRangePolicy::kError, OutOfRangePolicy::kExtrapolate}) {
    EXPECT_DOUBLE_EQ(c.tension(-1.0, p), 0.5e6);
    EXPECT_DOUBLE_EQ(c.tension(-0.5, p), 0.75e6);
    EXPECT_DOUBLE_EQ(c.tension(0.0, p), 1.0e6);
    EXPECT_DOUBLE_EQ(c.tension(1.5, p), 2.5e6);
    EXPECT_DOUBLE_EQ(c.tension(2.0, p), 3.0e6);
  }
  // Error policy: the end values. Extrapolation: the end segments' lines, never < 0.
  EXPECT_DOUBLE_EQ(c.tension(5.0, OutOfRangePolicy::kError), 3.0e6);
  EXPECT_DOUBLE_EQ(c.tension(-1.5, OutOfRangePolicy::kError), 0.5e6);
  EXPECT_DOUBLE_EQ(c.tension(5.0, OutOfRangePolicy::kExtrapolate), 6.0e6);    // slope 1e6/m
  EXPECT_DOUBLE_EQ(c.tension(-1.5, OutOfRangePolicy::kExtrapolate), 0.25e6);  // slope 0.5e6/m
  EXPECT_DOUBLE_EQ(c.tension(-4.0, OutOfRangePolicy::kExtrapolate), 0.0);     // slack, not -1e6
}

TEST(Mooring, CreateRejectsBadParameters) {
  const auto lines = radial_spread(4, 650.0, linear_curve(2e6, 5e5, 3.0));
  // The field Create's error names for the valid parameters with `edit` applied.
  const auto field_after = [&lines](void (*edit)(MooringParams&),
                                    MooringLineSource source = MooringLineSource::kExplicit) {
    MooringParams p = params_for(lines);
    edit(p);
    return Mooring::Create(std::move(p), source).status().field();
  };
  EXPECT_TRUE(Mooring::Create(params_for(lines)).ok());
  const auto decreasing_curve = [](MooringParams& p) { p.lines[2].curve.tension_n[1] = 1.0; };
  const auto anchor_at_fairlead = [](MooringParams& p) {
    p.lines[1].anchor_m = p.lines[1].fairlead_m;
  };
  const auto no_lines = [](MooringParams& p) { p.lines.clear(); };
  struct Spoilt {
    void (*edit)(MooringParams&);
    FieldRef field;
  };
  const Spoilt explicit_lines[] = {
      {[](MooringParams& p) { p.stiffness_scale = 0.0; },
       FieldRef(FieldId::kMooringStiffnessScale)},
      {[](MooringParams& p) { p.damping_ratio = 1.0; }, FieldRef(FieldId::kMooringDampingRatio)},
      {[](MooringParams& p) { p.kx_n_m = -1.0; }, FieldRef(FieldId::kMooringKxNM)},
      {decreasing_curve, FieldRef{FieldId::kMooringLineCurve, 2}},
      {anchor_at_fairlead, FieldRef{FieldId::kMooringLineAnchorM, 1}},
      {no_lines, FieldRef(FieldId::kMooringLines)},
      // The floater's mass and inertia are the floater's fields, not the mooring's.
      {[](MooringParams& p) { p.mass_kg = 0.0; }, FieldRef(FieldId::kFloaterMassKg)},
      {[](MooringParams& p) { p.yaw_inertia_kg_m2 = -1.0; },
       FieldRef(FieldId::kFloaterYawInertiaKgM2)},
  };
  for (std::size_t k = 0; k < std::size(explicit_lines); ++k) {
    EXPECT_EQ(field_after(explicit_lines[k].edit), explicit_lines[k].field) << "case " << k;
  }
  // The reference position is no scenario field: the error names none.
  MooringParams p = params_for(lines);
  p.reference_position_m = {std::nan(""), 0.0};
  const Status ref = Mooring::Create(p).status();
  EXPECT_EQ(ref.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(ref.field().empty()) << ref.field();
  // A catenary spread's lines are not in the scenario: their errors name the catenary
  // (and an empty spread its line count), whatever the line.
  EXPECT_EQ(field_after(decreasing_curve, MooringLineSource::kCatenarySpread),
            FieldRef(FieldId::kMooringCatenary));
  EXPECT_EQ(field_after(anchor_at_fairlead, MooringLineSource::kCatenarySpread),
            FieldRef(FieldId::kMooringCatenary));
  EXPECT_EQ(field_after(no_lines, MooringLineSource::kCatenarySpread),
            FieldRef(FieldId::kMooringCatenaryCount));
}

// --- Statics ----------------------------------------------------------------------------

TEST(Mooring, RestoringForceEqualsTheSumOverTheLines) {
  Result<std::vector<MooringLine>> lines = catenary_spread(12, kRadius, 15.0, kulluk_line(), 2e6);
  ASSERT_TRUE(lines.ok()) << lines.status().ToString();
  for (double scale : {1.0, 0.05}) {
    MooringParams p = params_for(*lines);
    p.stiffness_scale = scale;
    const Mooring m = make(p);
    EXPECT_NEAR(norm(m.restoring({}).force), 0.0, 1e-6);  // balanced at the reference
    int checked = 0;
    for (double t = -5.0; t <= 5.0 + 1e-9; t += 0.25) {
      const Vec2 offsets[] = {{t, 0.0},
                              {0.0, t},
                              {t / std::sqrt(2.0), t / std::sqrt(2.0)},
                              {t / std::sqrt(2.0), -t / std::sqrt(2.0)}};
      for (const Vec2 o : offsets) {
        for (double yaw : {0.0, 0.01}) {
          const Pose pose{o, yaw};
          const Wrench got = m.restoring(pose);
          const Wrench want = independent_sum(*lines, pose, scale);
          // 1e-8 of one line's pretension (2e6 N): rounding only.
          ASSERT_NEAR(got.force.x, want.force.x, 2e-2) << t << " " << yaw;
          ASSERT_NEAR(got.force.y, want.force.y, 2e-2) << t << " " << yaw;
          ASSERT_NEAR(got.moment, want.moment, 2e-2 * kRadius) << t << " " << yaw;
          ++checked;
        }
      }
    }
    EXPECT_EQ(checked, 41 * 4 * 2);
    // A 5 m surge is resisted: the force points back, with magnitude near K_x * 5 m.
    const Wrench w = m.restoring({{5.0, 0.0}, 0.0});
    EXPECT_LT(w.force.x, 0.0);
    EXPECT_NEAR(w.force.y, 0.0, 1e-6);
    EXPECT_NEAR(w.moment, 0.0, 1e-3);
  }
}

// Yaw stiffness of radial lines. A line at heading 0 has its fairlead at r_f (cos q,
// sin q) after a yaw q and its anchor at (R_a, 0), R_a = r_f + D. The moment of the
// tension H along u = (R_a - r_f cos q, -r_f sin q) / D' about the centroid is
//   M = r x H u = H [r_f cos q (-r_f sin q) - r_f sin q (R_a - r_f cos q)] / D'
//     = -H r_f R_a sin q / D'.
// D'^2 = R_a^2 + r_f^2 - 2 R_a r_f cos q changes only at second order in q, so H does
// not change at first order and dM/dq at q = 0 is -H r_f R_a / D per line:
//   K_rot = sum_i H_i r_f R_a / D.
TEST(Mooring, YawStiffnessOfRadialLinesIsHRfRaOverD) {
  Result<CatenaryCurve> curve = catenary_curve(kulluk_line(), 2e6);
  Result<std::vector<MooringLine>> lines = catenary_spread(12, kRadius, 15.0, kulluk_line(), 2e6);
  ASSERT_TRUE(curve.ok() && lines.ok());
  const Mooring m = make(params_for(*lines));
  const double D = curve->span0_m, Ra = kRadius + D;
  const double expected = 12 * 2e6 * kRadius * Ra / D;
  EXPECT_NEAR(m.line_stiffness().krot_nm_rad, expected, 0.01 * expected);  // 1%
  // Also with a stiff linear curve: the tension slope must not enter (second order).
  const Mooring lin = make(params_for(radial_spread(12, 500.0, linear_curve(1e6, 1e7, 0.1))));
  const double lin_expected = 12 * 1e6 * kRadius * (kRadius + 500.0) / 500.0;
  EXPECT_NEAR(lin.line_stiffness().krot_nm_rad, lin_expected, 0.01 * lin_expected);
}

// --- Stiffness and damping --------------------------------------------------------------

// For a linear curve T = T0 + k d, a line at heading a adds k cos^2 a (stretch) and
// (T0 / D) sin^2 a (the line turning) to K_x; 12 evenly spread lines have
// sum cos^2 = sum sin^2 = 6, so K_x = K_y = 6 k + 6 T0 / D.
TEST(Mooring, DerivedStiffnessIsTheSlopeOfTheRestoringForce) {
  const double t0 = 2e6, k = 5e5, D = 650.0;
  for (double scale : {1.0, 0.05}) {
    MooringParams p = params_for(radial_spread(12, D, linear_curve(t0, k, 3.0)));
    p.stiffness_scale = scale;
    const Mooring m = make(p);
    const double expected = 6 * scale * k + 6 * t0 / D;
    EXPECT_NEAR(m.line_stiffness().kx_n_m, expected, 1e-6 * expected);
    EXPECT_NEAR(m.line_stiffness().ky_n_m, expected, 1e-6 * expected);
    // Slope of the restoring force over +-0.5 m (a different step from the Mooring's).
    const double slope_x =
        -(m.restoring({{0.5, 0}, 0}).force.x - m.restoring({{-0.5, 0}, 0}).force.x) / 1.0;
    const double slope_y =
        -(m.restoring({{0, 0.5}, 0}).force.y - m.restoring({{0, -0.5}, 0}).force.y) / 1.0;
    EXPECT_NEAR(m.line_stiffness().kx_n_m, slope_x, 1e-4 * expected);  // geometric curvature
    EXPECT_NEAR(m.line_stiffness().ky_n_m, slope_y, 1e-4 * expected);
    EXPECT_EQ(m.stiffness().kx_n_m, m.line_stiffness().kx_n_m);  // nothing given: derived
  }
  // Catenary curve: the slope over +-0.25 m (inside the 0.5 m knots around 0, where
  // the tabulated curve is piecewise linear) equals the derived K_x.
  Result<std::vector<MooringLine>> lines = catenary_spread(12, kRadius, 15.0, kulluk_line(), 2e6);
  ASSERT_TRUE(lines.ok());
  const Mooring m = make(params_for(*lines));
  const double slope =
      -(m.restoring({{0.25, 0}, 0}).force.x - m.restoring({{-0.25, 0}, 0}).force.x) / 0.5;
  EXPECT_NEAR(m.line_stiffness().kx_n_m, slope, 1e-4 * slope);
}

TEST(Mooring, DampingIsMinusTwoZetaSqrtKmTimesVelocity) {
  const auto lines = radial_spread(12, 650.0, linear_curve(2e6, 5e5, 3.0));
  const Twist twist{{0.3, -0.2}, 0.01};
  // Derived stiffnesses.
  MooringParams p = params_for(lines);
  const Mooring m = make(p);
  const MooringStiffness k = m.line_stiffness();
  Wrench d = m.damping(twist);
  EXPECT_NEAR(d.force.x, -2 * 0.04 * std::sqrt(k.kx_n_m * kMass) * 0.3, 1e-9 * std::abs(d.force.x));
  EXPECT_NEAR(d.force.y, -2 * 0.04 * std::sqrt(k.ky_n_m * kMass) * -0.2,
              1e-9 * std::abs(d.force.y));
  EXPECT_NEAR(d.moment, -2 * 0.04 * std::sqrt(k.krot_nm_rad * kInertia) * 0.01,
              1e-9 * std::abs(d.moment));
  // User-given stiffnesses override the derived ones for the damping (and period) only.
  p.kx_n_m = 3.13e6;
  p.ky_n_m = 1.0e6;
  p.krot_nm_rad = 6.35e8;
  p.damping_ratio = 0.1;
  Mooring u = make(p);
  EXPECT_DOUBLE_EQ(u.stiffness().kx_n_m, 3.13e6);
  EXPECT_DOUBLE_EQ(u.stiffness().ky_n_m, 1.0e6);
  EXPECT_DOUBLE_EQ(u.stiffness().krot_nm_rad, 6.35e8);
  EXPECT_DOUBLE_EQ(u.line_stiffness().kx_n_m, k.kx_n_m);
  d = u.damping(twist);
  EXPECT_NEAR(d.force.x, -2 * 0.1 * std::sqrt(3.13e6 * kMass) * 0.3, 1e-6);
  EXPECT_NEAR(d.force.y, -2 * 0.1 * std::sqrt(1.0e6 * kMass) * -0.2, 1e-6);
  EXPECT_NEAR(d.moment, -2 * 0.1 * std::sqrt(6.35e8 * kInertia) * 0.01, 1e-6);
  EXPECT_NEAR(u.natural_period_s(kMass), 2 * kPi * std::sqrt(kMass / 3.13e6), 1e-12);
  // evaluate() = restoring + damping, and records the tensions.
  const Pose pose{{1.0, 0.5}, 0.002};
  const Wrench e = u.evaluate(0.0, pose, twist);
  const Wrench r = u.restoring(pose);
  EXPECT_DOUBLE_EQ(e.force.x, r.force.x + d.force.x);
  EXPECT_DOUBLE_EQ(e.force.y, r.force.y + d.force.y);
  EXPECT_DOUBLE_EQ(e.moment, r.moment + d.moment);
  ASSERT_EQ(u.tensions_n().size(), 12u);
  for (size_t i = 0; i < 12; ++i) {
    EXPECT_NEAR(u.tensions_n()[i], 2e6 + 5e5 * u.offsets_m()[i], 1e-6);
  }
}

// --- Out of range -----------------------------------------------------------------------

TEST(Mooring, ErrorPolicyRecordsTheFirstViolationAndHoldsTheEndValue) {
  // One line along +x, 100 m long, curve over [-1, 1] m.
  const TensionCurve c{{-1.0, 0.0, 1.0}, {0.5e6, 1.0e6, 2.0e6}};
  MooringParams p = params_for({MooringLine{{10.0, 0.0}, {110.0, 0.0}, c}});
  Mooring m = make(p);
  EXPECT_FALSE(m.range_error().has_value());
  EXPECT_TRUE(m.range_status().ok());
  Wrench w = m.evaluate(1.0, {{0.5, 0.0}, 0.0}, {});  // d = -0.5: inside
  EXPECT_NEAR(w.force.x, 0.75e6, 1e-6);
  EXPECT_EQ(m.range_violations(), 0);
  w = m.evaluate(2.5, {{3.0, 0.0}, 0.0}, {});  // d = -3: outside
  EXPECT_NEAR(w.force.x, 0.5e6, 1e-6);         // held at the end value, finite
  ASSERT_TRUE(m.first_range_violation().has_value());
  EXPECT_EQ(m.first_range_violation()->line, 0);
  EXPECT_NEAR(m.first_range_violation()->offset_m, -3.0, 1e-12);
  EXPECT_EQ(m.first_range_violation()->min_m, -1.0);
  EXPECT_EQ(m.first_range_violation()->max_m, 1.0);
  EXPECT_EQ(m.first_range_violation()->time_s, 2.5);
  w = m.evaluate(3.0, {{-2.0, 0.0}, 0.0}, {});  // d = +2: outside again
  EXPECT_NEAR(w.force.x, 2.0e6, 1e-6);
  EXPECT_EQ(m.range_violations(), 2);
  EXPECT_NEAR(m.first_range_violation()->offset_m, -3.0, 1e-12);  // still the first
  const std::optional<std::string> msg = m.range_error();
  ASSERT_TRUE(msg.has_value());
  EXPECT_NE(msg->find("line 0"), std::string::npos) << *msg;
  EXPECT_NE(msg->find("offset -3 m"), std::string::npos) << *msg;
  EXPECT_NE(msg->find("[-1, 1]"), std::string::npos) << *msg;
  EXPECT_NE(msg->find("2 line evaluation"), std::string::npos) << *msg;
  const Status s = m.range_status();
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_EQ(s.field(), (FieldRef{FieldId::kMooringLineCurve, 0}));
  m.clear_range_violations();
  EXPECT_EQ(m.range_violations(), 0);
  EXPECT_FALSE(m.range_error().has_value());

  // The stiffness scale widens the range: T(0.05 d) covers d in [-20, 20].
  p.stiffness_scale = 0.05;
  Mooring soft = make(p);
  soft.evaluate(0.0, {{-15.0, 0.0}, 0.0}, {});
  EXPECT_EQ(soft.range_violations(), 0);
  EXPECT_NEAR(soft.tensions_n()[0], 1.75e6, 1e-6);  // T(0.75)
  soft.evaluate(0.0, {{-25.0, 0.0}, 0.0}, {});
  EXPECT_EQ(soft.range_violations(), 1);
  EXPECT_EQ(soft.first_range_violation()->max_m, 20.0);
}

TEST(Mooring, ExtrapolatePolicyExtendsTheEndSegments) {
  const TensionCurve c{{-1.0, 0.0, 1.0}, {0.5e6, 1.0e6, 2.0e6}};
  MooringParams p = params_for({MooringLine{{10.0, 0.0}, {110.0, 0.0}, c}});
  p.out_of_range = OutOfRangePolicy::kExtrapolate;
  Mooring m = make(p);
  EXPECT_NEAR(m.evaluate(0.0, {{-3.0, 0.0}, 0.0}, {}).force.x, 4.0e6, 1e-6);  // d = 3
  EXPECT_NEAR(m.evaluate(0.0, {{1.5, 0.0}, 0.0}, {}).force.x, 0.25e6, 1e-6);  // d = -1.5
  EXPECT_NEAR(m.evaluate(0.0, {{5.0, 0.0}, 0.0}, {}).force.x, 0.0, 1e-6);     // slack
  EXPECT_EQ(m.range_violations(), 0);
  EXPECT_FALSE(m.range_error().has_value());
}

// --- Free decay in the engine -----------------------------------------------------------

struct Decay {
  double period_s = 0.0;
  std::vector<double> peaks;  // successive positive peaks of x, m
};

// The Kulluk floater (70 m circle, 2.8e7 kg, 1.64e9 kg m^2) released from rest at
// x = 2 m in still water, no floes, drag off, dt = T_n / 200.
Decay free_decay(Mooring& mooring, double periods) {
  WorldParams wp;
  wp.water.drag = false;
  World world(wp);
  const BodyId id =
      *world.add_structure(test::disc_structure({0.0, 0.0}, 70.0, kMass, kInertia, Motion::kFree));
  EXPECT_TRUE(world.set_external_load(id, &mooring).ok());
  world.set_state(id, {{2.0, 0.0}, 0.0}, {});
  const double tn = mooring.natural_period_s(kMass);
  EXPECT_TRUE(world.set_time_step(tn / 200.0, 0.1, false).ok());
  std::vector<double> t{0.0}, x{2.0};
  while (world.time() < periods * tn) {
    world.step();
    t.push_back(world.time());
    x.push_back(world.pose(id).position.x);
    EXPECT_NEAR(world.pose(id).position.y, 0.0, 1e-9);  // the spread is symmetric about x
  }
  Decay out;
  std::vector<double> crossings;  // downward zero crossings
  for (size_t i = 1; i + 1 < x.size(); ++i) {
    if (x[i - 1] > 0.0 && x[i] <= 0.0) {
      crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * x[i - 1] / (x[i - 1] - x[i]));
    }
    if (x[i] > 0.0 && x[i] >= x[i - 1] && x[i] > x[i + 1]) {
      // Vertex of the parabola through the three samples.
      const double a = x[i - 1], b = x[i], c = x[i + 1];
      const double delta = 0.5 * (a - c) / (a - 2 * b + c);
      out.peaks.push_back(b - 0.25 * (a - c) * delta);
    }
  }
  if (crossings.size() >= 2) {
    out.period_s =
        (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  }
  // The start (x = 2 m at rest) counts as the first peak.
  if (!out.peaks.empty() && out.peaks.front() < 1.999) out.peaks.insert(out.peaks.begin(), 2.0);
  return out;
}

TEST(MooringFreeDecay, LinearSpreadHasTheNaturalPeriodAndTheDampingRatio) {
  const double t0 = 2e6, k = 5e5, zeta = 0.04;
  Mooring m = make(params_for(radial_spread(12, 650.0, linear_curve(t0, k, 3.0))));
  const double kx = m.stiffness().kx_n_m;
  EXPECT_NEAR(kx, 6 * k + 6 * t0 / 650.0, 1e-6 * kx);
  const double tn = 2 * kPi * std::sqrt(kMass / kx);
  EXPECT_NEAR(m.natural_period_s(kMass), tn, 1e-12 * tn);
  const Decay d = free_decay(m, 8.0);
  ASSERT_GE(d.peaks.size(), 6u);
  EXPECT_NEAR(d.period_s, tn, 0.01 * tn);  // 1% (the damped period is 0.08% longer)
  const double expected = std::exp(-2 * kPi * zeta / std::sqrt(1 - zeta * zeta));
  double worst = 0.0;
  for (size_t i = 0; i + 1 < d.peaks.size(); ++i) {
    const double ratio = d.peaks[i + 1] / d.peaks[i];
    EXPECT_NEAR(ratio, expected, 0.02 * expected) << "peak " << i;  // 2%
    worst = std::max(worst, std::abs(ratio / expected - 1));
  }
  EXPECT_EQ(m.range_violations(), 0);
  std::printf(
      "[free decay, linear] T_n = %.4f s, measured %.4f s (%+.3f%%); peak ratio "
      "expected %.5f, worst error %.3f%% over %zu ratios\n",
      tn, d.period_s, 100 * (d.period_s / tn - 1), expected, 100 * worst, d.peaks.size() - 1);
}

TEST(MooringFreeDecay, KullukCatenarySpread) {
  Result<std::vector<MooringLine>> lines = catenary_spread(12, kRadius, 15.0, kulluk_line(), 2e6);
  ASSERT_TRUE(lines.ok());
  Mooring m = make(params_for(*lines));
  const double tn = m.natural_period_s(kMass);
  const Decay d = free_decay(m, 8.0);
  ASSERT_GE(d.peaks.size(), 6u);
  const double expected = std::exp(-2 * kPi * 0.04 / std::sqrt(1 - 0.04 * 0.04));
  std::printf("[free decay, catenary] T_n = %.4f s, measured %.4f s (%+.3f%%); peak ratios", tn,
              d.period_s, 100 * (d.period_s / tn - 1));
  double worst = 0.0;
  for (size_t i = 0; i + 1 < d.peaks.size(); ++i) {
    const double ratio = d.peaks[i + 1] / d.peaks[i];
    std::printf(" %.5f", ratio);
    worst = std::max(worst, std::abs(ratio / expected - 1));
  }
  std::printf(" (expected %.5f, worst %.3f%%)\n", expected, 100 * worst);
  // The catenary stiffens as the lines stretch and softens as they slacken; at 2 m
  // amplitude the spread is still close to linear (see docs/mooring.md for the numbers).
  EXPECT_NEAR(d.period_s, tn, 0.02 * tn);
  EXPECT_LT(worst, 0.05);
  EXPECT_EQ(m.range_violations(), 0);
}

// --- The Kulluk reference (docs/model.md §6.3) -----------------------------------------------

TEST(Mooring, KullukSpreadStiffness) {
  Result<CatenaryCurve> curve = catenary_curve(kulluk_line(), 2e6);
  Result<std::vector<MooringLine>> lines = catenary_spread(12, kRadius, 15.0, kulluk_line(), 2e6);
  ASSERT_TRUE(curve.ok() && lines.ok());
  const Mooring m = make(params_for(*lines));
  const MooringStiffness k = m.line_stiffness();
  // Independent estimate: 6 k_line + 6 H / D with k_line the tabulated secant at 0.
  const auto& t = curve->curve.tension_n;
  const auto& o = curve->curve.offset_m;
  size_t z = 0;
  while (o[z] != 0.0) ++z;
  const double k_line = (t[z + 1] - t[z - 1]) / (o[z + 1] - o[z - 1]);
  const double kx_expected = 6 * k_line + 6 * 2e6 / curve->span0_m;
  EXPECT_NEAR(k.kx_n_m, kx_expected, 1e-4 * kx_expected);
  EXPECT_NEAR(k.ky_n_m, k.kx_n_m, 1e-6 * k.kx_n_m);  // 12 even lines: isotropic
  const double tn = m.natural_period_s(kMass);
  std::printf(
      "[kulluk] per-line k = %.5g N/m, x0 = %.4f m; K_x = %.5g N/m (paper 3.13e6: "
      "%+.2f%%), K_y = %.5g N/m, K_rot = %.5g N m/rad (paper 6.35e8), T_n = %.3f s "
      "(paper's K_x gives %.3f s)\n",
      k_line, curve->span0_m, k.kx_n_m, 100 * (k.kx_n_m / 3.13e6 - 1), k.ky_n_m, k.krot_nm_rad, tn,
      2 * kPi * std::sqrt(kMass / 3.13e6));
  // The lines give a K_x within 5% of the published 3.13e6 N/m.
  EXPECT_NEAR(k.kx_n_m, 3.13e6, 0.05 * 3.13e6);

  // The paper's "5%" case, T(0.05 d): the slope part scales, the pretension part
  // 6 H / D (lines turning) and the yaw stiffness of radial lines do not.
  MooringParams p = params_for(*lines);
  p.stiffness_scale = 0.05;
  const Mooring soft = make(p);
  const double soft_expected = 0.05 * 6 * k_line + 6 * 2e6 / curve->span0_m;
  EXPECT_NEAR(soft.line_stiffness().kx_n_m, soft_expected, 1e-4 * soft_expected);
  EXPECT_NEAR(soft.line_stiffness().krot_nm_rad, k.krot_nm_rad, 1e-3 * k.krot_nm_rad);
  std::printf(
      "[kulluk, scale 0.05] K_x = %.5g N/m (%.2f%% of the default), K_rot = %.5g N m/rad, "
      "T_n = %.2f s\n",
      soft.line_stiffness().kx_n_m, 100 * soft.line_stiffness().kx_n_m / k.kx_n_m,
      soft.line_stiffness().krot_nm_rad, soft.natural_period_s(kMass));
}

}  // namespace
}  // namespace icedem
