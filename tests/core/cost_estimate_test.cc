// estimate_cost() (core/run.h) against the runs it estimates and against hostile
// scenarios (a frames bomb, explicit floes, a vanishing sampling interval, a
// feather-light iceberg), and cancellation of a run in every phase.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/ice_field.h"
#include "core/random.h"
#include "core/run.h"

namespace icedem {
namespace {

Scenario small_moored() {
  Scenario s;  // the Kulluk defaults on a reduced field
  s.ice.field_length_m = 300.0;
  s.ice.field_width_m = 300.0;
  s.duration_s = 20.0;
  s.output.frames = 2;
  return s;
}

// A square floe of side `side` with its lower-left corner at (x, y).
std::vector<Vec2> square(double x, double y, double side) {
  return {{x, y}, {x + side, y}, {x + side, y + side}, {x, y + side}};
}

TEST(CostEstimate, BoundsTheStepsAndFloesOfTheRunsItEstimates) {
  Scenario towed;
  towed.type = ScenarioType::kTowed;
  towed.duration_s = 5.0;
  towed.output.frames = 2;
  for (const Scenario& s : {small_moored(), towed}) {
    Result<CostEstimate> e = estimate_cost(s);
    ASSERT_TRUE(e.ok()) << e.status().ToString();
    Result<RunResult> r = run_scenario(s, nullptr);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    const NumericsSummary& n = r->summary.numerics;
    EXPECT_LE(e->time_step_s, n.time_step_s);
    EXPECT_GE(e->steps, static_cast<double>(n.steps));
    EXPECT_GE(e->floe_steps, n.floe_steps);
    EXPECT_EQ(e->series_samples, static_cast<double>(r->series.samples()));
    EXPECT_EQ(e->series_channels, static_cast<int>(r->series.channels.size()));
    EXPECT_EQ(e->frames, static_cast<int>(r->frames.size()));
    EXPECT_NEAR(e->floes, r->summary.ice_field->floes, 0.3 * e->floes);
    EXPECT_GT(e->memory_bytes, e->series_bytes + e->frame_bytes);
  }
}

// Explicit floes are costed by their count and real areas, not by
// mean_floe_size_m: many tiny floes give a tiny step and many floe-steps.
TEST(CostEstimate, ExplicitFloesCountWithTheirRealAreas) {
  Scenario s = small_moored();
  s.ice.mean_floe_size_m = 100.0;  // ignored with explicit floes
  for (int k = 0; k < 50; ++k) s.ice.floes_m.push_back(square(-300.0 + 5.0 * k, 0.0, 4.0));
  Result<CostEstimate> big = estimate_cost(s);
  ASSERT_TRUE(big.ok()) << big.status().ToString();
  EXPECT_EQ(big->floes, 50.0);
  s.ice.floes_m.push_back(square(-300.0, 50.0, 0.01));  // one 1 cm floe
  Result<CostEstimate> tiny = estimate_cost(s);
  ASSERT_TRUE(tiny.ok());
  EXPECT_EQ(tiny->floes, 51.0);
  // The step scales with the square root of the lightest floe's area: 4 m -> 1 cm.
  EXPECT_NEAR(tiny->time_step_s, big->time_step_s * 0.01 / 4.0, 1e-6 * big->time_step_s);
  EXPECT_GT(tiny->floe_steps, 300.0 * big->floe_steps);
  // And the estimate is the run's step exactly (the same rule, the same lightest floe).
  s.duration_s = 0.05;
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(tiny->time_step_s, r->summary.numerics.time_step_s);
}

TEST(CostEstimate, AFeatherweightIcebergMakesTheStepTiny) {
  Scenario s;
  s.type = ScenarioType::kTowed;
  Result<CostEstimate> normal = estimate_cost(s);
  ASSERT_TRUE(normal.ok());
  s.tow.iceberg_density_kg_m3 = 1e-12;
  Result<CostEstimate> light = estimate_cost(s);
  ASSERT_TRUE(light.ok());
  EXPECT_LT(light->time_step_s, 1e-6 * normal->time_step_s);
  EXPECT_GT(light->floe_steps, 1e6 * normal->floe_steps);
}

TEST(CostEstimate, TheFieldSizeAndTheFramesAndTheSeriesCountInMemory) {
  Scenario s = small_moored();
  Result<CostEstimate> base = estimate_cost(s);
  ASSERT_TRUE(base.ok());
  Scenario huge = s;
  huge.ice.field_length_m = 1e7;
  Result<CostEstimate> h = estimate_cost(huge);
  ASSERT_TRUE(h.ok());
  EXPECT_GT(h->floes, 3e4 * base->floes);
  EXPECT_GT(h->memory_bytes, 1e9);
  // 1000 frames of a 6000 m field of 10 m floes (5.4 GB and bad_alloc).
  Scenario frames = s;
  frames.ice.concentration = 0.9;
  frames.ice.mean_floe_size_m = 10.0;
  frames.ice.field_length_m = 6000.0;
  frames.output.interval_s = 1.0;
  frames.output.frames = 1000;
  Result<CostEstimate> f = estimate_cost(frames);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->frames, 1000);
  EXPECT_GT(f->frame_bytes, 5e9);
  EXPECT_GT(f->memory_bytes, 5.4e9);
  // A long run's series: a row at t = 0 and one per interval, however long the step.
  Scenario longer = s;
  longer.duration_s = 1e6;
  Result<CostEstimate> l = estimate_cost(longer);
  ASSERT_TRUE(l.ok());
  EXPECT_EQ(l->series_samples, 1e6 / 0.5 + 1.0);
  EXPECT_DOUBLE_EQ(l->series_bytes, 8.0 * 12 * l->series_samples);
  // An interval far below the step still asks for a row every interval (interpolated):
  // 2e21 rows, which the service's series limit refuses.
  Scenario dense = s;
  dense.output.interval_s = 1e-20;
  Result<CostEstimate> d = estimate_cost(dense);
  ASSERT_TRUE(d.ok());
  EXPECT_GT(d->series_samples, 1e3 * d->steps);
  EXPECT_DOUBLE_EQ(d->series_samples, 20.0 / 1e-20);
}

TEST(CostEstimate, FailsWhenNoStepCanBeFound) {
  Scenario s = small_moored();
  s.ice.floes_m.push_back({{-100.0, 0.0}, {-90.0, 0.0}, {-80.0, 0.0}});  // zero area
  Result<CostEstimate> e = estimate_cost(s);
  EXPECT_FALSE(e.ok());
  EXPECT_EQ(e.status().code(), StatusCode::kInvalidArgument);
}

// An interval far below the step's resolution used to spin the sampling loop for
// ever; now a series beyond 2^53 rows is refused before any work (tests/core/
// sampling_test.cc checks the rows themselves).
TEST(CostEstimate, AVanishingSamplingIntervalIsRefusedBeforeAnyWork) {
  for (const double interval : {1e-20, 5e-324}) {
    Scenario s = small_moored();
    s.output.interval_s = interval;
    Result<RunResult> r = run_scenario(s, nullptr);
    ASSERT_FALSE(r.ok()) << interval;
    EXPECT_EQ(r.status().field(), FieldRef(FieldId::kOutputIntervalS)) << interval;
  }
}

TEST(CostEstimate, SamplingTakesOneRowPerInterval) {
  Scenario s = small_moored();
  s.output.interval_s = 0.5;
  Result<RunResult> r = run_scenario(s, nullptr);
  ASSERT_TRUE(r.ok());
  const auto& t = r->series.columns[0];
  ASSERT_EQ(t.size(), 41u);  // 0, 0.5, .. 20 s
  for (size_t k = 0; k < t.size(); ++k) EXPECT_EQ(t[k], 0.5 * static_cast<double>(k)) << k;
}

// Says stop on the n-th call; counts the calls.
class StopAfter : public RunObserver {
 public:
  explicit StopAfter(int n) : n_(n) {}
  bool on_progress(double, const std::string& message) override {
    messages += message + ";";
    if (!skip.empty() && message.find(skip) != std::string::npos) return true;  // not counted
    return ++calls < n_;
  }
  std::string skip;  // calls whose message contains this are not counted
  int calls = 0;
  std::string messages;

 private:
  int n_;
};

TEST(Cancellation, FieldGenerationPollsItsCallbackAndStops) {
  IceFieldSpec spec;
  spec.lo = {0.0, 0.0};
  spec.hi = {4000.0, 1000.0};
  spec.mean_floe_size_m = 10.0;  // ~ 30,000 cells per tessellation
  int calls = 0;
  spec.keep_going = [&] { return ++calls < 4; };
  Result<IceField> f = generate_ice_field(spec);
  EXPECT_EQ(f.status().code(), StatusCode::kCancelled);
  EXPECT_EQ(calls, 4);  // asked again and again, stopped at the first "no"
  int total = 0;
  spec.keep_going = [&] { return ++total > 0; };
  ASSERT_TRUE(generate_ice_field(spec).ok());
  EXPECT_GT(total, 10);  // polled every few thousand cells, not once per trial
}

// The construction of one Voronoi diagram (~0.5-1 s at 1e5+ sites) is polled too, from
// inside Boost's sweep: a diagram of n sites has at least n - 1 edges, so at least
// (n - 1) / 4096 polls come on top of the two around it and the n / 1024 over its cells.
TEST(Cancellation, TheDiagramConstructionItselfIsPolled) {
  const std::size_t n = 50'000;
  Rng rng(3);
  std::vector<Vec2> generators(n);
  for (Vec2& g : generators) g = {rng.uniform(0.0, 5000.0), rng.uniform(0.0, 1000.0)};
  std::size_t calls = 0;
  const auto cells =
      clipped_voronoi_cells(generators, {0.0, 0.0}, {5000.0, 1000.0}, [&] { return ++calls > 0; });
  ASSERT_EQ(cells.size(), n);
  EXPECT_GE(calls, 2 + n / 1024 + (n - 1) / 4096);
  // A "no" at the first poll inside the sweep ends it there: nothing comes back.
  std::size_t asked = 0;
  EXPECT_TRUE(clipped_voronoi_cells(generators, {0.0, 0.0}, {5000.0, 1000.0}, [&] {
                return ++asked < 2;
              }).empty());
  EXPECT_EQ(asked, 2u);
  // Without a callback the cells are those of the polled build, bit for bit.
  const auto plain = clipped_voronoi_cells(generators, {0.0, 0.0}, {5000.0, 1000.0});
  ASSERT_EQ(plain.size(), cells.size());
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_EQ(plain[k].size(), cells[k].size());
    for (std::size_t v = 0; v < plain[k].size(); ++v) {
      ASSERT_EQ(plain[k][v].x, cells[k][v].x);
      ASSERT_EQ(plain[k][v].y, cells[k][v].y);
    }
  }
}

// One step of a dense pack of a quarter of a million floes takes about a second, so a
// run is asked inside its steps too (between batches of contact candidates), with the
// fraction done before the step. Answering "no" to the second such question within
// the first step ends the run there: both questions carry fraction 0, which a poll
// between steps (it reports (n + 1) / steps) never does.
TEST(Cancellation, ARunIsAskedFromInsideADenseStep) {
  class Recorder : public RunObserver {
   public:
    bool on_progress(double fraction, const std::string& message) override {
      if (message != "moored floater") return true;
      fractions.push_back(fraction);
      return fractions.size() < 2;
    }
    std::vector<double> fractions;
  } observer;
  Scenario s = small_moored();
  s.ice.concentration = 0.9;
  s.ice.mean_floe_size_m = 5.0;
  s.ice.field_length_m = 1600.0;
  s.ice.field_width_m = 200.0;
  s.duration_s = 10.0;
  Result<RunResult> r = run_scenario(s, &observer);
  EXPECT_EQ(r.status().code(), StatusCode::kCancelled) << r.status().ToString();
  ASSERT_EQ(observer.fractions.size(), 2u);
  EXPECT_EQ(observer.fractions[0], 0.0);
  EXPECT_EQ(observer.fractions[1], 0.0);
}

// The moored and the towed run share one step loop (core/run_loop.cc): each ends on a
// report of the whole run under its own message, whether or not the last step falls
// on a poll by work done.
TEST(Progress, StructureRunsEndOnAReportOfTheWholeRun) {
  class LastReport : public RunObserver {
   public:
    bool on_progress(double fraction, const std::string& message) override {
      last_fraction = fraction;
      last_message = message;
      return true;
    }
    double last_fraction = -1.0;
    std::string last_message;
  };
  const std::pair<ScenarioType, const char*> runs[] = {{ScenarioType::kMoored, "moored floater"},
                                                       {ScenarioType::kTowed, "towing"}};
  for (const auto& [type, message] : runs) {
    Scenario s = small_moored();
    s.type = type;
    s.duration_s = 2.0;
    LastReport observer;
    Result<RunResult> r = run_scenario(s, &observer);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    // Too short for any poll by work done (20000 floe-steps or 200 steps,
    // core/run_internal.h): the last report can only be the one after the last step.
    EXPECT_LT(r->summary.numerics.steps, 200) << message;
    EXPECT_LT(r->summary.numerics.floe_steps, 20000.0) << message;
    EXPECT_EQ(observer.last_fraction, 1.0) << message;
    EXPECT_EQ(observer.last_message, message);
  }
}

TEST(Cancellation, ARunStopsDuringFieldGenerationAndDuringSteps) {
  Scenario s = small_moored();
  s.ice.field_length_m = 3000.0;
  s.ice.mean_floe_size_m = 10.0;
  StopAfter first(1);
  Result<RunResult> r = run_scenario(s, &first);
  EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
  EXPECT_EQ(first.calls, 1);
  EXPECT_NE(first.messages.find("generating"), std::string::npos) << first.messages;
  for (ScenarioType type : {ScenarioType::kMoored, ScenarioType::kTowed, ScenarioType::kImpact}) {
    Scenario t = small_moored();
    t.type = type;
    t.duration_s = 200.0;
    // Stops at the third call of the stepping phase.
    StopAfter later(3);
    later.skip = "generating";
    Result<RunResult> q = run_scenario(t, &later);
    EXPECT_EQ(q.status().code(), StatusCode::kCancelled)
        << static_cast<int>(type) << " " << q.status().ToString() << " " << later.messages;
    EXPECT_EQ(later.calls, 3);
  }
}

}  // namespace
}  // namespace icedem
