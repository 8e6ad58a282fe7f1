// The series of a run (docs/model.md §7, "Outputs"; docs/api.md, "Series"): a row at
// t = 0 and one every output.interval_s after it, at exactly k * interval, linearly
// interpolated between the two steps around it whether the step is shorter or longer
// than the interval; the summary's statistics over every step, not the rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/run.h"
#include "support/moored_scenarios.h"

namespace icedem {
namespace {

using test::column;

// The Kulluk defaults in open water, released from a 2 m offset in x: the automatic
// step is 1/50 of the natural period on the lines (19 s), about 0.38 s.
Scenario kulluk_free_decay(double interval_s) {
  Scenario s = test::open_water_moored(200.0, interval_s);
  s.floater.initial_offset_m = {2.0, 0.0};
  return s;
}

// The Kulluk defaults at 50% on a reduced field: the lightest floe bounds the step
// (about 0.13 s) and contacts give short load peaks.
Scenario small_ice_run(double interval_s) {
  Scenario s = test::small_field_moored(400.0, 150.0);
  s.output.interval_s = interval_s;
  return s;
}

// Row k at k * interval exactly (the same double, computed from the index), rows
// 0 .. floor(duration / interval), and as many as the cost estimate says.
void expect_rows_at_k_times_interval(const Scenario& s, const RunResult& r) {
  const std::vector<double>& t = column(r.series, "t_s");
  const auto rows = static_cast<size_t>(std::floor(s.duration_s / s.output.interval_s + 1e-6)) + 1;
  ASSERT_EQ(t.size(), rows);
  for (const auto& c : r.series.columns) ASSERT_EQ(c.size(), rows);
  for (size_t k = 0; k < rows; ++k) {
    ASSERT_EQ(t[k], static_cast<double>(k) * s.output.interval_s) << "row " << k;
  }
  Result<CostEstimate> e = estimate_cost(s);
  ASSERT_TRUE(e.ok()) << e.status().ToString();
  EXPECT_EQ(e->series_samples, static_cast<double>(rows));
}

TEST(Sampling, StepShorterThanTheIntervalGivesARowEveryInterval) {
  const Scenario s = small_ice_run(0.5);
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_LT(r->summary.numerics.time_step_s, 0.5 / 2);  // the case this test is about
  expect_rows_at_k_times_interval(s, *r);
}

TEST(Sampling, StepLongerThanTheIntervalStillGivesARowEveryInterval) {
  const Scenario s = kulluk_free_decay(0.1);
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_GT(r->summary.numerics.time_step_s, 3 * 0.1);  // ~0.38 s: several rows a step
  expect_rows_at_k_times_interval(s, *r);               // 2001 rows, not 527
}

TEST(Sampling, TowedRunsHaveTheSameRows) {
  Scenario s;
  s.type = ScenarioType::kTowed;
  s.duration_s = 6.0;
  s.output.interval_s = 0.25;
  s.output.frames = 0;
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  expect_rows_at_k_times_interval(s, *r);
  // Row 0 is the start: the iceberg (diameter 76 m) 10 m clear of x = 0, the carriage
  // at the legs' unstretched reach 400 sin(84.6 deg) ahead, the legs just taut.
  const std::vector<double>& t = column(r->series, "t_s");
  const std::vector<double>& cx = column(r->series, "carriage_x_m");
  const double x0 = 38.0 + 10.0 + 400.0 * std::sin(84.6 * std::numbers::pi / 180.0);
  EXPECT_NEAR(cx[0], x0, 1e-9 * x0);
  EXPECT_NEAR(column(r->series, "tow_force_n")[0], 0.0, 1e-3);
  // On the ramp (0.7 m/s over 120 s) the carriage is at x0 + a t^2 / 2; a chord between
  // two steps lies above that parabola by at most a dt^2 / 8.
  const double a = 0.7 / 120.0, dt = r->summary.numerics.time_step_s;
  for (size_t k = 0; k < t.size(); ++k) {
    const double exact = x0 + 0.5 * a * t[k] * t[k];
    EXPECT_GE(cx[k], exact - 1e-9 * x0) << k;
    EXPECT_LE(cx[k], exact + a * dt * dt / 8.0 + 1e-9 * x0) << k;
  }
}

// 0.3 / 0.1 is 2.9999999999999996 in doubles: t = 0.3 was asked for and is there, even
// though 3 * 0.1 is a hair past the duration (the step, 0.38 s, goes beyond it).
TEST(Sampling, AnIntervalThatDividesTheDurationGivesItsLastRow) {
  Scenario s = kulluk_free_decay(0.1);
  s.duration_s = 0.3;
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const std::vector<double>& t = column(r->series, "t_s");
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[3], 3 * 0.1);
  Result<CostEstimate> e = estimate_cost(s);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->series_samples, 4.0);
}

// Row 0 is the initial configuration with the loads of its forces, not zeros: four
// linear lines (stiffness k along the line, pretension T0, horizontal span D), the
// floater 2 m off in x. The lines along x give 2 k x; the two across tilt by x / D and
// give 2 T0 x / D. The mooring carries the reaction: +(2 k + 2 T0 / D) x.
TEST(Sampling, TheFirstRowIsTheInitialStateWithItsLoads) {
  Scenario s = test::open_water_moored(10.0, 0.5);
  const test::FourLinearLines four;
  const double x0 = 2.0, k = four.k_n_m, t0 = four.pretension_n, D = four.span_m;
  s.floater.initial_offset_m = {x0, 0.0};
  s.mooring.lines = four.lines();
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const Series& se = r->series;
  ASSERT_GT(se.samples(), 1u);
  EXPECT_EQ(column(se, "t_s")[0], 0.0);
  EXPECT_NEAR(column(se, "offset_x_m")[0], x0, 1e-12);
  EXPECT_NEAR(column(se, "offset_y_m")[0], 0.0, 1e-12);
  const double expected_fx = (2 * k + 2 * t0 / D) * x0;  // 6.04e6 N
  // The geometric term is linear in x only to (x / D)^2 (1.6e-5 relative).
  EXPECT_NEAR(column(se, "mooring_fx_n")[0], expected_fx, 1e-4 * expected_fx);
  EXPECT_NEAR(column(se, "mooring_global_n")[0], expected_fx, 1e-4 * expected_fx);
  EXPECT_EQ(column(se, "ice_global_n")[0], 0.0);  // open water
  // The first step has already moved the floater back: its load is below row 0's.
  EXPECT_LT(r->summary.mooring_load->max, column(se, "mooring_global_n")[0]);
}

// Rows between steps against a hand interpolation of the two neighbouring steps. The
// steps' states come from the same run sampled every step (interval = dt: row n is
// step n, to the rounding of the accumulated time); the run itself is the same, so is
// its summary, bit for bit.
TEST(Sampling, RowsBetweenStepsInterpolateTheTwoNeighbouringSteps) {
  const Scenario coarse = kulluk_free_decay(0.1);
  Result<RunResult> a = run_scenario(coarse, nullptr);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  const double dt = a->summary.numerics.time_step_s;
  Scenario every_step = kulluk_free_decay(dt);
  every_step.duration_s = coarse.duration_s + 2 * dt;  // the step after the last row too
  Result<RunResult> b = run_scenario(every_step, nullptr);
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ(b->summary.numerics.time_step_s, dt);
  const std::vector<double>& t = column(a->series, "t_s");
  const std::vector<double>& step_t = column(b->series, "t_s");
  for (const char* channel : {"offset_x_m", "mooring_fx_n", "mooring_global_n"}) {
    const std::vector<double>& v = column(a->series, channel);
    const std::vector<double>& step_v = column(b->series, channel);
    const double scale = *std::max_element(step_v.begin(), step_v.end());
    // Time rounding (accumulated steps vs k * dt, ~1e-13 s) times the slope.
    const double tol = 1e-9 * scale;
    int between = 0;
    for (size_t k = 0; k < t.size(); ++k) {
      const auto n = static_cast<size_t>(std::floor(t[k] / dt));
      ASSERT_LT(n + 1, step_v.size());
      const double w = (t[k] - step_t[n]) / dt;
      const double expected = (1.0 - w) * step_v[n] + w * step_v[n + 1];
      ASSERT_NEAR(v[k], expected, tol) << channel << " row " << k << " t " << t[k];
      if (w > 0.1 && w < 0.9) ++between;
    }
    // Most rows lie well inside a step, where interpolation differs from either step.
    EXPECT_GT(between, static_cast<int>(t.size()) / 2) << channel;
  }
}

// A channel linear in time stays on its line between steps: a driven floater at a
// constant velocity, sampled four times a step.
TEST(Sampling, ALinearChannelStaysOnItsLineBetweenSteps) {
  const Scenario s = test::driven_open_water(20.0, 0.1);
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_GT(r->summary.numerics.time_step_s, 3 * s.output.interval_s);
  const std::vector<double>& t = column(r->series, "t_s");
  const std::vector<double>& x = column(r->series, "offset_x_m");
  const std::vector<double>& y = column(r->series, "offset_y_m");
  ASSERT_EQ(t.size(), 201u);
  for (size_t k = 0; k < t.size(); ++k) {
    // The nearest step would be up to 1.5 x 0.19 = 0.29 m off.
    ASSERT_NEAR(x[k], 1.5 * t[k], 1e-9) << k;
    ASSERT_NEAR(y[k], -0.5 * t[k], 1e-9) << k;
  }
}

// The summary's statistics are over every step: sampled coarsely the rows miss the
// short contact peaks the summary holds; sampled every step they give its figures.
TEST(Sampling, SummaryStatisticsAreOverEveryStepNotTheRows) {
  const Scenario coarse = small_ice_run(5.0);
  Result<RunResult> a = run_scenario(coarse, nullptr);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  const double dt = a->summary.numerics.time_step_s;
  Result<RunResult> b = run_scenario(small_ice_run(dt), nullptr);
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  // The sampling does not touch the run.
  EXPECT_EQ(a->summary.ice_load->max, b->summary.ice_load->max);
  EXPECT_EQ(a->summary.ice_load->mean, b->summary.ice_load->mean);
  EXPECT_EQ(a->summary.mooring_load->p99, b->summary.mooring_load->p99);
  EXPECT_EQ(a->summary.offset->max_x_m, b->summary.offset->max_x_m);
  const std::vector<double>& coarse_ice = column(a->series, "ice_global_n");
  const std::vector<double>& step_ice = column(b->series, "ice_global_n");
  const double max = a->summary.ice_load->max;
  ASSERT_GT(max, 0.0);
  EXPECT_LT(*std::max_element(coarse_ice.begin(), coarse_ice.end()), max);
  // Rows 1 .. N of the every-step series are the steps (row 0, the initial state, is
  // not a step and not in the statistics).
  const auto steps = static_cast<size_t>(b->summary.numerics.steps);
  ASSERT_GE(step_ice.size(), steps);
  double step_max = 0.0, step_sum = 0.0;
  for (size_t n = 1; n < step_ice.size() && n <= steps; ++n) {
    step_max = std::max(step_max, step_ice[n]);
    step_sum += step_ice[n];
  }
  EXPECT_NEAR(step_max, max, 1e-9 * max);
  // The last step may lie past the duration's last row (steps = ceil(duration / dt)):
  // leaving it out moves the mean by at most max / steps.
  const size_t rows = std::min(step_ice.size() - 1, steps);
  EXPECT_NEAR(step_sum / static_cast<double>(rows), a->summary.ice_load->mean,
              static_cast<double>(steps - rows) * max / static_cast<double>(steps) + 1e-9 * max);
}

// The core refuses a series it could not index (more than 2^53 rows) instead of
// spinning or exhausting memory; the estimate counts the rows asked for, so the
// service's series limit refuses what is merely large.
TEST(Sampling, AVanishingIntervalIsRefusedNamingTheField) {
  for (const double interval : {1e-20, 5e-324}) {
    Scenario s = small_ice_run(interval);
    s.duration_s = 20.0;
    Result<RunResult> r = run_scenario(s, nullptr);
    ASSERT_FALSE(r.ok()) << interval;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(r.status().field(), FieldRef(FieldId::kOutputIntervalS));
  }
  Scenario s = small_ice_run(1e-12);
  s.duration_s = 20.0;
  Result<CostEstimate> e = estimate_cost(s);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->series_samples, 2e13 + 1.0);  // rows 0 .. 2e13
  s.output.interval_s = 5e-324;
  e = estimate_cost(s);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.status().field(), FieldRef(FieldId::kOutputIntervalS));
}

}  // namespace
}  // namespace icedem
