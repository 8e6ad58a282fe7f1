#include "core/run.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/polygon.h"
#include "core/run_internal.h"
#include "core/spatial_order.h"

namespace icedem {

int Series::index_of(const std::string& channel) const {
  for (size_t k = 0; k < channels.size(); ++k) {
    if (channels[k] == channel) return static_cast<int>(k);
  }
  return -1;
}

Result<RunResult> run_scenario(const Scenario& scenario, RunObserver* observer, TaskRunner* tasks) {
  switch (scenario.type) {
    case ScenarioType::kMoored:
      return internal::run_moored(scenario, observer, tasks);
    case ScenarioType::kTowed:
      return internal::run_towed(scenario, observer, tasks);
    case ScenarioType::kImpact:
      return internal::run_impact(scenario, observer);
  }
  return Status::Internal("unknown scenario type");
}

namespace internal {

bool orders_floes_spatially(const Scenario& s) {
  return s.numerics.spatial_order && s.ice.floes_m.empty();
}

bool ranks_floes(const Scenario& s, const TaskRunner* tasks) {
  return !orders_floes_spatially(s) && tasks != nullptr && tasks->capacity() > 1;
}

void give_threads(World* world, const Scenario& s, TaskRunner* tasks) {
  if (orders_floes_spatially(s) || ranks_floes(s, tasks)) {
    world->set_task_runner(tasks, 0, World::kMinThreadedCandidatesSpatialOrder);
  } else {
    world->set_task_runner(tasks);
  }
}

WorldParams world_params(const Scenario& s) {
  WorldParams p;
  p.contact = s.contact;
  p.water = s.water;
  p.water.field_concentration = s.ice.concentration;
  return p;
}

Status add_floes(World* world, const std::vector<std::vector<Vec2>>& floes, double thickness_m,
                 double density_kg_m3, double added_mass, Vec2 velocity, RunObserver* observer,
                 bool ranked) {
  std::vector<size_t> order;
  if (ranked) order = spatial_order(floes);
  for (size_t n = 0; n < floes.size(); ++n) {
    if (n % 4096 == 4095 && !report_progress(observer, 0.0, "setting up the floes")) {
      return Status::Cancelled("the run was cancelled");
    }
    const size_t k = ranked ? order[n] : n;
    FloeSpec f;
    f.outline = floes[k];
    f.thickness_m = thickness_m;
    f.density_kg_m3 = density_kg_m3;
    f.added_mass = added_mass;
    f.twist.velocity = velocity;
    Result<BodyId> id = world->add_floe(f);
    if (!id.ok()) {
      return Status::InvalidArgument(id.status().message(), FieldRef{FieldId::kIceFloesM, k});
    }
  }
  if (ranked) {
    std::vector<uint32_t> ranks(order.begin(), order.end());
    if (Status s = world->set_floe_ranks(ranks); !s.ok()) return s;
  }
  return Status::Ok();
}

namespace {

Result<IceField> build_field(const Scenario& s, Vec2 lo, Vec2 hi, RunObserver* observer) {
  if (!s.ice.floes_m.empty()) return explicit_ice_field(s.ice.floes_m, lo, hi);
  IceFieldSpec spec;
  spec.lo = lo;
  spec.hi = hi;
  spec.concentration = s.ice.concentration;
  spec.mean_floe_size_m = s.ice.mean_floe_size_m;
  spec.tessellations = s.ice.tessellations;
  spec.seed = s.seed;
  spec.keep_going = [observer] {
    return report_progress(observer, 0.0, "generating the ice field");
  };
  return generate_ice_field(spec);
}

}  // namespace

Result<IceField> make_field(const Scenario& s, Vec2 lo, Vec2 hi, RunObserver* observer) {
  Result<IceField> field = build_field(s, lo, hi, observer);
  if (field.ok() || s.type != ScenarioType::kTowed) return field;
  // A towed run's domain is the basin ahead of the iceberg, and a towed scenario has no
  // ice.field_length_m or field_width_m: a bad extent is the basin's.
  const FieldId f = field.status().field().field;
  if (f != FieldId::kIceFieldLengthM && f != FieldId::kIceFieldWidthM) return field;
  return Status(
      field.status().code(), field.status().message(),
      f == FieldId::kIceFieldLengthM ? FieldId::kTowBasinLengthM : FieldId::kTowBasinWidthM);
}

IceFieldSummary field_summary(const IceFieldReport& r) {
  IceFieldSummary out;
  out.floes = r.floes;
  out.generators = r.generators;
  out.concentration = r.concentration_before_exclusion;
  out.mean_floe_size_m = r.mean_floe_size_m;
  out.min_floe_size_m = r.min_floe_size_m;
  out.max_floe_size_m = r.max_floe_size_m;
  out.removed_floes = r.removed_floes;
  for (size_t k = 0; k < r.histogram.counts.size(); ++k) {
    out.size_histogram.push_back(
        {r.histogram.edges_m[k], r.histogram.edges_m[k + 1], r.histogram.counts[k]});
  }
  return out;
}

Status choose_time_step(const Scenario& s, World* world, double dt_cap) {
  if (s.numerics.time_step_s) {
    return world->set_time_step(*s.numerics.time_step_s, s.numerics.time_step_factor,
                                s.numerics.force_time_step);
  }
  const double dt =
      automatic_time_step(world->stable_time_step(s.numerics.time_step_factor), dt_cap);
  return world->set_time_step(dt, s.numerics.time_step_factor, false);
}

Status start_world(World* world, RunObserver* observer) {
  const double none = 0.0;
  if (!world->prepare(keep_going_within_step(observer, &none, "starting the run")) ||
      !report_progress(observer, 0.0, "starting the run")) {
    return Status::Cancelled("the run was cancelled");
  }
  return Status::Ok();
}

World::KeepGoing keep_going_within_step(RunObserver* observer, const double* fraction,
                                        const char* message) {
  if (observer == nullptr) return {};
  return [observer, fraction, message] { return report_progress(observer, *fraction, message); };
}

double automatic_time_step(double stable_dt, double dt_cap) {
  return stable_dt <= 0.0 || stable_dt > dt_cap ? dt_cap : stable_dt;
}

double series_sample_count(double duration_s, double interval_s) {
  const double q = duration_s / interval_s;
  double last = std::floor(q);
  // A quotient a hair below its integer is that integer (a few ulps of q, or 1e-9 of an
  // interval): at most one row more, and none for a huge q (inf - inf is NaN: no).
  const double slack = std::max(1e-9, 8.0 * std::numeric_limits<double>::epsilon() * q);
  if (last + 1.0 - q <= slack) last += 1.0;
  return last + 1.0;
}

Result<size_t> series_rows(const Scenario& s) {
  const double n = series_sample_count(s.duration_s, s.output.interval_s);
  if (!(n <= kMaxSeriesSamples)) {
    return Status::InvalidArgument(
        "the series would have more than 2^53 rows (duration_s / interval_s): raise the interval",
        FieldId::kOutputIntervalS);
  }
  return static_cast<size_t>(n);
}

Recorder::Recorder(const std::vector<std::string>& channels, double interval_s, size_t samples,
                   int frames, double duration_s)
    : interval_(interval_s), samples_(samples) {
  series_.channels = {"t_s"};
  series_.channels.insert(series_.channels.end(), channels.begin(), channels.end());
  series_.columns.assign(series_.channels.size(), {});
  for (int k = 0; k < frames; ++k) {
    frame_times_.push_back(frames == 1 ? 0.0 : duration_s * k / (frames - 1));
  }
}

void Recorder::write_row(double t_k, double w, const std::vector<double>& values) {
  series_.columns[0].push_back(t_k);
  for (size_t c = 0; c < values.size() && c + 1 < series_.columns.size(); ++c) {
    // a + w (b - a) rather than (1 - w) a + w b: a channel that did not change between
    // the steps (a zero load, a fixed floater) keeps its exact value. w = 1 is the new
    // state's own bits.
    const double b = values[c];
    series_.columns[c + 1].push_back(w == 1.0 ? b : previous_[c] + w * (b - previous_[c]));
  }
}

void Recorder::offer(double t, const std::vector<double>& values) {
  for (; next_ < samples_; ++next_) {
    // From the index, never by adding the interval: a sum drifts, and the k-th row
    // must be at k * interval.
    const double t_k = static_cast<double>(next_) * interval_;
    if (t_k > t) break;
    // The first state (t = 0) is written as it is; later rows lie in (previous t, t].
    const double w =
        have_previous_ && t > previous_t_ ? (t_k - previous_t_) / (t - previous_t_) : 1.0;
    write_row(t_k, w, values);
  }
  previous_ = values;
  previous_t_ = t;
  have_previous_ = true;
}

void Recorder::finish() {
  for (; next_ < samples_ && have_previous_; ++next_) {
    write_row(static_cast<double>(next_) * interval_, 1.0, previous_);
  }
}

bool Recorder::frame_due(double t) const {
  return next_frame_ < frame_times_.size() && t + 1e-9 >= frame_times_[next_frame_];
}

void Recorder::add_frame(Frame frame) {
  frames_.push_back(std::move(frame));
  while (next_frame_ < frame_times_.size() &&
         frame_times_[next_frame_] <= frames_.back().t_s + 1e-9) {
    ++next_frame_;
  }
}

Frame snapshot(const World& world, double t, std::vector<std::pair<Vec2, Vec2>> lines) {
  Frame f;
  f.t_s = t;
  for (BodyId b = 0; b < world.first_floe(); ++b) {
    const auto outline = world.outline(b);
    f.structures.emplace_back(outline.begin(), outline.end());
  }
  // The floes in their ranks' order (the field's own, when the World lays them out in
  // another).
  f.floes.resize(world.floe_count());
  for (BodyId b = world.first_floe(); b < world.body_count(); ++b) {
    const auto outline = world.outline(b);
    f.floes[world.floe_rank(b)].assign(outline.begin(), outline.end());
  }
  f.lines = std::move(lines);
  return f;
}

int remove_outflow(World* world, Vec2 direction, double limit, double back_limit) {
  std::vector<uint8_t> remove(world->floe_count(), 0);
  bool any = false;
  for (size_t k = 0; k < remove.size(); ++k) {
    const double along =
        dot(world->pose(static_cast<BodyId>(world->first_floe() + k)).position, direction);
    if (along > limit || along < -back_limit) {
      remove[k] = 1;
      any = true;
    }
  }
  return any ? world->remove_floes(remove) : 0;
}

void record_step(const World& world, Vec2 d, double yaw, OffsetSummary* offset,
                 NumericsSummary* num) {
  offset->max_m = std::max(offset->max_m, norm(d));
  offset->max_x_m = std::max(offset->max_x_m, d.x);
  offset->min_x_m = std::min(offset->min_x_m, d.x);
  offset->max_y_m = std::max(offset->max_y_m, d.y);
  offset->min_y_m = std::min(offset->min_y_m, d.y);
  offset->max_abs_yaw_rad = std::max(offset->max_abs_yaw_rad, std::abs(yaw));
  num->floe_steps += static_cast<double>(world.floe_count());
  num->invalid_contacts += world.stats().invalid_contacts;
  num->capped_contacts += world.stats().capped_contacts;
  num->max_pressure_pa = std::max(num->max_pressure_pa, world.stats().max_pressure_pa);
}

bool report_progress(RunObserver* observer, double fraction, const std::string& message) {
  return observer == nullptr || observer->on_progress(std::clamp(fraction, 0.0, 1.0), message);
}

}  // namespace internal
}  // namespace icedem

namespace icedem {

namespace {

// The memory model of estimate_cost(), bytes. Fitted so that the estimate bounds the
// peak RSS measured with /usr/bin/time -v (docs/performance.md, "Cost estimate").
constexpr double kBaseBytes = 24e6;  // the process, its libraries, a small run's working set
// Field generation per generated floe: the Voronoi diagram (cells, half-edges,
// vertices), the cells of two tessellations alive at once, generators, the field.
constexpr double kGenerationBytesPerFloe = 1500.0;
// A body in the world: the per-body arrays, local and world vertices, broad phase
// and contact records, the field's copy of its outline kept alongside.
constexpr double kBodyBytesPerFloe = 900.0;
constexpr double kBodyBytesPerVertex = 48.0;
// An explicit floe's vertex also lives in the request's JSON and in the Scenario.
constexpr double kExplicitBytesPerVertex = 160.0;
// A series value: the column (vector growth doubles it), the stored or CSV copy.
constexpr double kSeriesBytesPerValue = 48.0;
// A floe in one frame: its outline (16 B a vertex + vector) and its SVG polygon
// (about 20 characters a vertex + the element), both alive while frames are stored.
constexpr double kFrameBytesPerVertex = 16.0 + 22.0;
constexpr double kFrameBytesPerFloe = 48.0 + 120.0;
constexpr double kFrameBytesFixed = 4096.0;
// A Voronoi floe has about 6 vertices; boundary cells and merging give 7 at most on
// average.
constexpr double kGeneratedVertices = 7.0;
// Channels of the series (core/run_*.cc).
constexpr int kMooredChannels = 12, kTowedChannels = 14, kImpactChannels = 7;

Status cannot(const std::string& why, FieldRef field) {
  return Status::InvalidArgument("cannot estimate the cost: " + why, field);
}

}  // namespace

// Floes: explicit ones by count and real areas; a generated field from its area, the
// concentration and the floe size (a Voronoi floe of size D has an area of about
// D^2 / 1.85). The lightest floe fixes the automatic step: the explicit one, or for a
// generated field a cell a fraction 0.5 / ln(n) of the mean area (the smallest of n
// Voronoi cells shrinks with n; measured 0.16 of the mean at 7,500 floes and 0.067 at
// 333,000, so this bounds the step count from above).
Result<CostEstimate> estimate_cost(const Scenario& s) {
  CostEstimate e;
  const double factor = s.numerics.time_step_factor;
  const double modulus = s.contact.elastic_modulus_pa;
  const double h = s.ice.thickness_m;
  const double areal_mass = s.ice.density_kg_m3 * h * (1.0 + s.added_mass);
  double generated = 0.0;  // floes to generate
  double vertices = 0.0;   // of all floes
  double explicit_vertices = 0.0;
  double dt = 0.0;
  if (s.type == ScenarioType::kImpact) {
    // One floe at a time, cut from a 1 km field of 50 m floes (run_impact.cc).
    generated = 0.9 * 1000.0 * 1000.0 / (50.0 * 50.0 / 1.85);
    e.floes = 1.0;
    // Automatic: an impact lasts a few hundred steps; a user's step may take each to
    // the guard.
    const double per_impact = s.numerics.time_step_s ? internal::kMaxStepsPerImpact : 300.0;
    e.steps = static_cast<double>(s.impact.count) * per_impact;
    e.time_step_s = s.numerics.time_step_s.value_or(0.0);
    e.series_channels = kImpactChannels;
    e.series_samples = s.impact.count;
    vertices = kGeneratedVertices;
  } else {
    double field_area = 0.0, dt_cap = 0.0;
    FieldId size_field = FieldId::kIceFieldLengthM;
    if (s.type == ScenarioType::kTowed) {
      // The basin ahead of the iceberg (run_towed.cc).
      field_area = std::max(0.0, s.tow.basin_length_m - s.tow.iceberg_diameter_m - 15.0) *
                   s.tow.basin_width_m;
      dt_cap = internal::towed_time_step_cap(s);
      size_field = FieldId::kTowBasinLengthM;
      e.series_channels = kTowedChannels;
    } else {
      field_area = s.ice.field_length_m * s.ice.field_width_m;
      Result<double> cap = internal::moored_time_step_cap(s);
      if (!cap.ok()) return cap.status();
      dt_cap = *cap;
      e.series_channels = kMooredChannels;
      if (s.output.line_tensions) {  // one line_K_tension_n channel per line
        e.series_channels += s.mooring.lines.empty() ? s.mooring.catenary.count
                                                     : static_cast<int>(s.mooring.lines.size());
      }
    }
    double lightest_area = 0.0;
    if (!s.ice.floes_m.empty()) {
      e.floes = static_cast<double>(s.ice.floes_m.size());
      lightest_area = std::numeric_limits<double>::infinity();
      for (const auto& floe : s.ice.floes_m) {
        lightest_area = std::min(lightest_area, std::abs(polygon_area(floe)));
        explicit_vertices += static_cast<double>(floe.size());
      }
      vertices = explicit_vertices;
      if (!(lightest_area > 0.0) || !std::isfinite(lightest_area)) {
        return cannot("an explicit floe has no area", FieldId::kIceFloesM);
      }
    } else if (s.ice.concentration > 0.0) {
      const double size = s.ice.mean_floe_size_m;
      const double mean_area = size * size / 1.85;
      generated = std::max(1.0, s.ice.concentration * field_area / mean_area);
      e.floes = generated;
      lightest_area = mean_area * std::min(0.25, 0.5 / std::log(std::max(generated, 2.0)));
      vertices = generated * kGeneratedVertices;
    }
    if (!std::isfinite(e.floes)) return cannot("the number of floes is not finite", size_field);
    if (s.numerics.time_step_s) {
      dt = *s.numerics.time_step_s;
    } else {
      const double stable =
          e.floes > 0.0 ? contact_time_step(factor, areal_mass * lightest_area, modulus, h) : 0.0;
      dt = internal::automatic_time_step(stable, dt_cap);
    }
    if (!(dt > 0.0) || !std::isfinite(dt)) {
      return cannot("no positive time step (a floe of zero area, or a massless structure)",
                    FieldId::kNumericsTimeStepS);
    }
    e.time_step_s = dt;
    e.steps = std::ceil(s.duration_s / dt - 1e-9);
    // A row at t = 0 and one every interval after it, however long the step
    // (Recorder: interpolated between steps).
    e.series_samples = internal::series_sample_count(s.duration_s, s.output.interval_s);
    if (!std::isfinite(e.series_samples)) {
      return cannot("the series would have no finite number of rows", FieldId::kOutputIntervalS);
    }
    e.frames = static_cast<int>(std::min<double>(s.output.frames, e.steps + 1.0));
  }
  e.floe_steps = s.type == ScenarioType::kImpact ? e.steps : e.floes * e.steps;
  e.series_bytes = 8.0 * e.series_channels * e.series_samples;
  const double frame_floes = s.type == ScenarioType::kImpact ? 0.0 : e.floes;
  const double frame_vertices = s.type == ScenarioType::kImpact ? 0.0 : vertices;
  const double svg_per_frame = 20.0 * frame_vertices + 120.0 * frame_floes + kFrameBytesFixed;
  e.frame_bytes = e.frames * svg_per_frame;
  e.memory_bytes = kBaseBytes + kGenerationBytesPerFloe * generated +
                   (kBodyBytesPerFloe * e.floes + kBodyBytesPerVertex * vertices) +
                   kExplicitBytesPerVertex * explicit_vertices +
                   kSeriesBytesPerValue * e.series_channels * e.series_samples +
                   e.frames * (kFrameBytesPerVertex * frame_vertices +
                               kFrameBytesPerFloe * frame_floes + kFrameBytesFixed);
  for (const double v : {e.steps, e.floe_steps, e.series_samples, e.memory_bytes}) {
    if (!std::isfinite(v) || v < 0.0) return cannot("a figure is not finite", FieldId::kDurationS);
  }
  return e;
}

}  // namespace icedem
