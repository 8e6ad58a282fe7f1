// The three scenario types end to end through run_scenario() (docs/model.md §5, §6).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/parallel.h"
#include "core/run.h"
#include "core/threads/thread_pool.h"
#include "core/world.h"
#include "support/moored_scenarios.h"

namespace icedem {
namespace {

using test::column;

// A moored floater with four linear lines at 0, 90, 180 and 270 degrees: the two
// lines along x give 2 k, and the two across give their pretension's geometric
// stiffness T0 / D each (their direction turns as the floater moves).
Scenario open_water_decay() {
  Scenario s = test::open_water_moored(200.0, 0.05);
  s.floater.initial_offset_m = {2.0, 0.0};
  s.mooring.lines = test::FourLinearLines{}.lines();
  s.mooring.kx_n_m.reset();
  s.mooring.ky_n_m.reset();
  s.mooring.krot_nm_rad.reset();
  s.numerics.time_step_s = 0.05;
  return s;
}

TEST(ScenarioMoored, FreeDecayInOpenWaterHasTheNaturalPeriodAndDamping) {
  const Scenario s = open_water_decay();
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const auto& t = column(r->series, "t_s");
  const auto& x = column(r->series, "offset_x_m");
  // Positive peaks (local maxima above zero) of the sampled offset, refined by a
  // parabola through the three samples around each.
  std::vector<double> peak_t, peak_x;
  for (size_t k = 1; k + 1 < x.size(); ++k) {
    if (x[k] > 0.0 && x[k] >= x[k - 1] && x[k] > x[k + 1]) {
      const double a = 0.5 * (x[k - 1] + x[k + 1]) - x[k], b = 0.5 * (x[k + 1] - x[k - 1]);
      const double shift = -b / (2 * a);
      peak_t.push_back(t[k] + shift * (t[k + 1] - t[k]));
      peak_x.push_back(x[k] - b * b / (4 * a));
    }
  }
  ASSERT_GE(peak_t.size(), 5u);
  const double kx = r->summary.mooring->kx_n_m, m = s.floater.mass_kg;
  const double period = 2 * std::numbers::pi * std::sqrt(m / kx);
  EXPECT_NEAR(r->summary.mooring->natural_period_s, period, 1e-9 * period);
  const double measured_period =
      (peak_t.back() - peak_t.front()) / static_cast<double>(peak_t.size() - 1);
  // The damped period differs from 2 pi sqrt(m / K) by 1 / sqrt(1 - zeta^2) = 1.0008.
  EXPECT_NEAR(measured_period, period, 0.01 * period);
  const double zeta = s.mooring.damping_ratio;
  const double expected_ratio = std::exp(-2 * std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
  for (size_t k = 1; k < 4; ++k) {
    EXPECT_NEAR(peak_x[k] / peak_x[k - 1], expected_ratio, 0.02 * expected_ratio) << "peak " << k;
  }
  // Four lines of stiffness k, two along x: K_x = 2 k + 2 T0 / (D + 0) from the
  // pretension of the cross lines (their direction turns with the offset).
  const test::FourLinearLines four;
  EXPECT_NEAR(kx, 2 * four.k_n_m + 2 * four.pretension_n / four.span_m, 0.005 * kx);
}

TEST(ScenarioMoored, FixedModeMooringLoadEqualsIceLoadAtEveryStep) {
  Scenario s = test::small_field_moored(300.0, 120.0);
  s.mooring.mode = MooringMode::kFixed;
  s.ice.concentration = 0.6;
  s.ice.mean_floe_size_m = 40.0;
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const auto& ice = column(r->series, "ice_global_n");
  const auto& moor = column(r->series, "mooring_global_n");
  const auto& ice_x = column(r->series, "ice_fx_n");
  const auto& moor_x = column(r->series, "mooring_fx_n");
  double peak = 0.0;
  for (size_t k = 0; k < ice.size(); ++k) {
    ASSERT_EQ(ice[k], moor[k]) << "sample " << k;
    ASSERT_EQ(ice_x[k], moor_x[k]) << "sample " << k;
    peak = std::max(peak, ice[k]);
  }
  EXPECT_GT(peak, 0.0);  // the ice reached the floater
  // Over every step, not only the samples.
  EXPECT_EQ(r->summary.ice_load->max, r->summary.mooring_load->max);
  EXPECT_EQ(r->summary.ice_load->mean, r->summary.mooring_load->mean);
  EXPECT_LT(r->summary.offset->max_m, 1e-9);  // held fixed (centroid rounding only)
}

TEST(ScenarioMoored, ShortKullukRunHasLoadsAndOffsetsAndRepeatsExactly) {
  // The Kulluk defaults, at 50%, on a reduced field and duration.
  Scenario s = test::small_field_moored(400.0, 150.0);
  s.output.frames = 2;
  Result<RunResult> a = run_scenario(s, nullptr);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_GT(a->summary.ice_load->max, 0.0);
  EXPECT_GT(a->summary.mooring_load->max, 0.0);
  EXPECT_GT(a->summary.offset->max_m, 0.0);
  EXPECT_GT(a->summary.ice_field->floes, 30);
  EXPECT_EQ(a->frames.size(), 2u);
  Result<RunResult> b = run_scenario(s, nullptr);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->summary.ice_load->max, b->summary.ice_load->max);
  EXPECT_EQ(a->summary.mooring_load->p99, b->summary.mooring_load->p99);
  EXPECT_EQ(a->summary.offset->max_x_m, b->summary.offset->max_x_m);
  ASSERT_EQ(a->series.samples(), b->series.samples());
  for (size_t c = 0; c < a->series.columns.size(); ++c) {
    EXPECT_EQ(a->series.columns[c], b->series.columns[c]) << a->series.channels[c];
  }
}

// A ThreadPool of two that counts the pieces of work handed to it: a world of fewer
// than World::kMinThreadedBodies bodies steps on the calling thread whatever runner it
// has, so a test of the threaded path must see that the run did spread.
class CountingPool final : public TaskRunner {
 public:
  size_t concurrency() const override { return pool_.concurrency(); }
  void run(size_t tasks, TaskFunction f) override {
    ++runs;
    pool_.run(tasks, f);
  }
  int runs = 0;

 private:
  ThreadPool pool_{2};
};

// numerics.threads changes how a run is computed, never what: a moored run in ice on
// two threads has the one-thread run's summary and series, bit for bit. The field is
// large enough (about 14,800 floes of 15 m) for the step to spread, and short (4 s,
// the ice starting 1 m from the floater) so that it still meets the floater.
// Many small floes (15 m, 80%) on a square field of `side_m`, the ice starting 1 m from
// the floater so that it meets the floater within a few seconds.
Scenario many_small_floes_moored(double side_m, double duration_s) {
  Scenario s = test::small_field_moored(side_m, duration_s);
  s.ice.concentration = 0.8;
  s.ice.mean_floe_size_m = 15.0;
  s.layout.upstream_gap_m = 1.0;
  return s;
}

// A scenario run on a pool of one thread and on a CountingPool of two.
struct OneAndTwoThreads {
  Result<RunResult> one, two;
  int two_runs = 0;  // pieces of work handed to the pool of two
};
OneAndTwoThreads run_on_one_and_two_threads(const Scenario& s) {
  ThreadPool one(1);
  CountingPool two;
  OneAndTwoThreads r{run_scenario(s, nullptr, &one), run_scenario(s, nullptr, &two)};
  r.two_runs = two.runs;
  return r;
}

TEST(ScenarioMoored, TwoThreadsGiveTheOneThreadSummaryAndSeries) {
  const OneAndTwoThreads r = run_on_one_and_two_threads(many_small_floes_moored(1500.0, 4.0));
  const Result<RunResult>& a = r.one;
  const Result<RunResult>& b = r.two;
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_GE(a->summary.ice_field->floes, static_cast<int>(World::kMinThreadedBodies));
  EXPECT_GT(r.two_runs, static_cast<int>(a->summary.numerics.steps));  // it did spread
  EXPECT_GT(a->summary.ice_load->max, 0.0);                            // the floater met the ice
  EXPECT_EQ(a->summary.ice_load->max, b->summary.ice_load->max);
  EXPECT_EQ(a->summary.ice_load->mean, b->summary.ice_load->mean);
  EXPECT_EQ(a->summary.mooring_load->p99, b->summary.mooring_load->p99);
  EXPECT_EQ(a->summary.offset->max_m, b->summary.offset->max_m);
  EXPECT_EQ(a->summary.numerics.max_pressure_pa, b->summary.numerics.max_pressure_pa);
  EXPECT_EQ(a->summary.numerics.invalid_contacts, b->summary.numerics.invalid_contacts);
  ASSERT_EQ(a->series.samples(), b->series.samples());
  for (size_t c = 0; c < a->series.columns.size(); ++c) {
    EXPECT_EQ(a->series.columns[c], b->series.columns[c]) << a->series.channels[c];
  }
}

// A run that may step on two threads lays its floes out in spatial order (ranked in the
// generator's, core/run.cc ranks_floes), or numbers them so (numerics.spatial_order),
// and spreads from the spatial order's bound: a field of about 2,000 floes, below the
// 3,000 bodies from which the generator's numbering would spread, but with more
// candidate pairs a step than that bound, spreads over two threads either way; and two
// threads give the one-thread run's series and frames bit for bit (the one-thread run
// adding its floes in the generator's order, the two-thread run in spatial order).
TEST(ScenarioMoored, AFieldLaidOutInSpatialOrderSpreadsFromFewerBodies) {
  Scenario s = many_small_floes_moored(600.0, 2.0);
  s.output.frames = 3;
  for (const bool spatial : {false, true}) {
    s.numerics.spatial_order = spatial;
    const OneAndTwoThreads r = run_on_one_and_two_threads(s);
    const Result<RunResult>& a = r.one;
    const Result<RunResult>& b = r.two;
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    ASSERT_TRUE(b.ok()) << b.status().ToString();
    const int floes = a->summary.ice_field->floes;
    EXPECT_LT(floes + 1, static_cast<int>(World::kMinThreadedBodies));  // with the floater
    EXPECT_GT(r.two_runs, static_cast<int>(a->summary.numerics.steps));
    ASSERT_EQ(a->series.samples(), b->series.samples());
    for (size_t c = 0; c < a->series.columns.size(); ++c) {
      EXPECT_EQ(a->series.columns[c], b->series.columns[c]) << a->series.channels[c] << spatial;
    }
    ASSERT_EQ(a->frames.size(), b->frames.size());
    ASSERT_GE(a->frames.size(), 2u);
    for (size_t f = 0; f < a->frames.size(); ++f) {
      EXPECT_EQ(a->frames[f].floes, b->frames[f].floes) << "frame " << f << " " << spatial;
      EXPECT_EQ(a->frames[f].structures, b->frames[f].structures) << "frame " << f;
    }
  }
}

TEST(ScenarioMoored, DrivenModeMovesTheFloaterAtItsPrescribedVelocity) {
  const Scenario s = test::driven_open_water(100.0, 0.5);
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const double t = column(r->series, "t_s").back();
  const Vec2 v = s.floater.drive_velocity_m_s;
  EXPECT_NEAR(column(r->series, "offset_x_m").back(), v.x * t, 1e-9 * t);
  EXPECT_NEAR(column(r->series, "offset_y_m").back(), v.y * t, 1e-9 * t);
}

// Open water, carriage at a constant speed: at steady state the tow force balances the
// iceberg's drag 0.5 C_f rho_w h D V^2 (Eq. 19).
TEST(ScenarioTowed, SteadyTowForceEqualsDragInOpenWater) {
  Scenario s;
  s.type = ScenarioType::kTowed;
  s.water.current_m_s = {0.0, 0.0};  // the basin's still water
  s.ice.concentration = 0.0;
  s.tow.speed_schedule = {{0.0, 0.0}, {200.0, 0.7}};
  s.duration_s = 1500.0;
  s.output.interval_s = 1.0;
  s.output.frames = 0;
  s.tow.basin_length_m = 2000.0;
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const Series& se = r->series;
  const auto& t = se.columns[static_cast<size_t>(se.index_of("t_s"))];
  const auto& tow = se.columns[static_cast<size_t>(se.index_of("tow_force_n"))];
  // Mean over the last 300 s (the legs' residual oscillation averages out).
  double sum = 0.0;
  int n = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= 1200.0) {
      sum += tow[k];
      ++n;
    }
  }
  ASSERT_GT(n, 100);
  const double drag = 0.5 * 0.37 * kWaterDensity * 26.0 * 76.0 * 0.7 * 0.7;
  EXPECT_NEAR(sum / n, drag, 0.01 * drag);
  EXPECT_GT(r->summary.tow_load->max, 0.0);
  // The carriage follows the integral of its schedule: 0.7 (t - 100) after the ramp.
  const auto& cx = se.columns[static_cast<size_t>(se.index_of("carriage_x_m"))];
  const double travelled = cx.back() - cx.front();
  const double expected = 0.7 * (t.back() - 100.0) - 0.5 * (0.7 / 200.0) * t.front() * t.front();
  EXPECT_NEAR(travelled, expected, 1e-9 * expected);
}

// An impact job of `count` impacts with the preset's other defaults.
Scenario impact_scenario(int count) {
  Scenario s;
  s.type = ScenarioType::kImpact;
  s.impact.count = count;
  return s;
}

// The fitted coefficient a of F = a E_k^0.532 of a run of `s` (0 when it fails).
double impact_fit(const Scenario& s) {
  Result<RunResult> r = run_scenario(s, nullptr);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? r->summary.impact->coefficient : 0.0;
}

// How the impact fit grows with the contact modulus E follows from the contact's
// geometry (docs/model.md §2; the pressure cap off to see the bare law). Edge-on, the
// overlap area is L d for an indentation d: a linear spring k = E h L / l, whose peak
// force sqrt(2 k E_k) grows as E^(1/2), x sqrt(10) per decade; the damping term scales
// with it (fixed zeta and L / l). At a corner the area is ~ d^2: the energy is ~ E d^3
// and the peak ~ E^(1/3) E_k^(2/3), x 10^(1/3) per decade. The paper's fit grows x2.2
// per decade (docs/model.md §6.1): the corner's law, not the flat edge's.
TEST(ScenarioImpact, GrowthWithTheModulusFollowsTheContactGeometry) {
  auto fit = [](ImpactOrientation o, double modulus_pa) {
    Scenario s = impact_scenario(200);
    s.impact.orientation = o;
    s.contact.pressure_cap = false;
    s.contact.elastic_modulus_pa = modulus_pa;
    return impact_fit(s);
  };
  // Deep overlaps at 1 MPa shorten l (the floe's centroid nears the overlap) and
  // damping weighs a little less at higher E in the corner's nonlinear contact: a few
  // per cent either way (measured 3.11-3.16 and 2.13-2.18).
  constexpr double kGrowthTolerance = 0.03;
  for (double e : {1e6, 1e7}) {
    const double edge = fit(ImpactOrientation::kEdge, 10.0 * e) / fit(ImpactOrientation::kEdge, e);
    EXPECT_NEAR(edge, std::sqrt(10.0), kGrowthTolerance * std::sqrt(10.0)) << e;
    const double corner =
        fit(ImpactOrientation::kRandom, 10.0 * e) / fit(ImpactOrientation::kRandom, e);
    EXPECT_NEAR(corner, std::cbrt(10.0), kGrowthTolerance * std::cbrt(10.0)) << e;
  }
}

// With no water the floe flies at its speed until it touches (docs/model.md §6.1): the
// start gap only sets where the first contact falls within a step, a discretisation
// effect of a few per cent at most (measured: 51.8, 50.04, 49.98, 49.99 for gaps of
// 0, 0.001, 0.01 and 0.1 floe sizes, the 0 case starting exactly at a step).
TEST(ScenarioImpact, TheStartGapOnlyShiftsTheFirstContactWithinAStep) {
  auto fit = [](double gap) {
    Scenario s = impact_scenario(100);
    s.impact.start_gap_fraction = gap;
    return impact_fit(s);
  };
  constexpr double kPhaseTolerance = 0.05;
  const double reference = fit(1e-3);
  for (double gap : {0.0, 0.01, 0.1}) {
    EXPECT_NEAR(fit(gap), reference, kPhaseTolerance * reference) << gap;
  }
}

// Held at its speed (impact.drive "current", docs/model.md §6.1) a floe drifts in a
// current of its own speed: no force acts before it touches (u = V_w - v = 0), so it
// meets the wall exactly as a free floe does, and through the compression the drag
// F_d = rho_w (0.5 C_f h D + C_s A) u^2, u in [0, v], pushes it further in. For a linear
// spring pushed by a constant F0 the peak is F0 + sqrt(F0^2 + 2 k E_k) < 2 F0 + the free
// peak, so each peak rises by at least 0 and at most 2 F_d(v). The energies are kept to
// 1e-2 GJ (field floes): above that, at 1 MPa, a push of several MN on a thin floe a
// kilometre across drives the overlap deep, where l shrinks and the spring is no longer
// linear (docs/validation.md, "Why the paper targets are missed").
TEST(ScenarioImpact, AHeldSpeedAddsAtMostTwiceTheCurrentsPush) {
  Scenario free_flight = impact_scenario(100);
  free_flight.impact.max_energy_gj = 1e-2;
  Scenario held = free_flight;
  held.impact.drive = ImpactDrive::kCurrent;
  Result<RunResult> a = run_scenario(free_flight, nullptr);
  Result<RunResult> b = run_scenario(held, nullptr);
  ASSERT_TRUE(a.ok() && b.ok());
  const auto& fa = a->summary.impact->impacts;
  const auto& fb = b->summary.impact->impacts;
  ASSERT_EQ(fa.size(), fb.size());
  const WaterParams w = held.water;  // the water the held floes drift in
  int raised = 0;
  for (size_t k = 0; k < fa.size(); ++k) {
    ASSERT_EQ(fa[k].kinetic_energy_gj, fb[k].kinetic_energy_gj);  // the same floe
    const double v = fa[k].impact_speed_m_s, h = fa[k].thickness_m, d = fa[k].size_m;
    const double mass = 2e9 * fa[k].kinetic_energy_gj / (v * v);
    const double area = mass / (held.ice.density_kg_m3 * h);
    const double push_mn =
        1e-6 * w.density_kg_m3 * (0.5 * w.form_drag * h * d + w.skin_drag * area) * v * v;
    const double rise = fb[k].peak_force_mn - fa[k].peak_force_mn;
    constexpr double kRounding = 1e-9;  // relative, of the peak
    EXPECT_GE(rise, -kRounding * fa[k].peak_force_mn) << k;
    EXPECT_LE(rise, 2.0 * push_mn + kRounding * fa[k].peak_force_mn) << k;
    raised += rise > 0.0;
  }
  EXPECT_GT(raised, 0);  // the current does push
}

// A corner meets the wall with a growing contact (overlap area ~ indentation^2), a
// flat edge with its whole length at once (area ~ indentation): for the same energy
// the edge is the stiffer contact and peaks higher. Mixed headings draw each impact
// one way or the other, so their fit lies between the two.
TEST(ScenarioImpact, MixedOrientationLiesBetweenRandomAndEdgeOn) {
  auto fit = [](ImpactOrientation o) {
    Scenario s = impact_scenario(200);
    s.impact.orientation = o;
    return impact_fit(s);
  };
  const double random = fit(ImpactOrientation::kRandom);
  const double mixed = fit(ImpactOrientation::kMixed);
  const double edge = fit(ImpactOrientation::kEdge);
  EXPECT_LT(random, mixed);
  EXPECT_LT(mixed, edge);
  // In log space about half way: the geometric mean of the two, within a factor 1.5.
  EXPECT_NEAR(std::log(mixed), 0.5 * (std::log(random) + std::log(edge)), std::log(1.5));
}

TEST(ScenarioImpact, RecordsEveryImpactAndFitsTheCoefficient) {
  Scenario s;
  s.type = ScenarioType::kImpact;
  s.impact.count = 40;
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const ImpactSummary& im = *r->summary.impact;
  ASSERT_EQ(im.impacts.size(), 40u);
  double log_sum = 0.0, e_min = HUGE_VAL, e_max = 0.0;
  for (const ImpactRecord& rec : im.impacts) {
    EXPECT_GT(rec.peak_force_mn, 0.0);
    EXPECT_GE(rec.rebound_speed_m_s, 0.0);
    EXPECT_LT(rec.rebound_speed_m_s, rec.impact_speed_m_s);  // the contact dissipates
    log_sum += std::log(rec.peak_force_mn) - 0.532 * std::log(rec.kinetic_energy_gj);
    e_min = std::min(e_min, rec.kinetic_energy_gj);
    e_max = std::max(e_max, rec.kinetic_energy_gj);
  }
  // The least-squares fit in log space with the exponent held is the geometric mean.
  EXPECT_NEAR(im.coefficient, std::exp(log_sum / 40.0), 1e-9 * im.coefficient);
  EXPECT_EQ(im.exponent, 0.532);
  EXPECT_LT(e_min, 1e-6);  // energies spread over many decades
  EXPECT_GT(e_max, 1e-3);
}

// The pressure cap in impact runs: capped contact-steps are summed over every step of
// every impact. A run whose count is 0 is the uncapped run bit for bit; where the count
// is positive some impact's peak differs from the uncapped one. At 1 MPa the cap never
// binds; at 100 MPa it does (docs/model.md §2.7).
TEST(ScenarioImpact, CappedContactsAreCountedOverEveryImpact) {
  for (const double modulus : {1e6, 1e8}) {
    Scenario s;
    s.type = ScenarioType::kImpact;
    s.impact.count = 200;
    s.contact.elastic_modulus_pa = modulus;
    Result<RunResult> capped = run_scenario(s, nullptr);
    s.contact.pressure_cap = false;
    Result<RunResult> free = run_scenario(s, nullptr);
    ASSERT_TRUE(capped.ok() && free.ok());
    EXPECT_EQ(free->summary.numerics.capped_contacts, 0);
    EXPECT_GT(capped->summary.numerics.max_pressure_pa, 0.0);
    int differing = 0;
    const auto& a = capped->summary.impact->impacts;
    const auto& b = free->summary.impact->impacts;
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) differing += a[k].peak_force_mn != b[k].peak_force_mn;
    const int64_t count = capped->summary.numerics.capped_contacts;
    EXPECT_EQ(count > 0, differing > 0)
        << "E " << modulus << ": " << count << " capped, " << differing << " peaks differ";
    EXPECT_EQ(count > 0, modulus > 1e7) << "E " << modulus;
  }
}

}  // namespace
}  // namespace icedem
