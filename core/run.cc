#include "core/run.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/polygon.h"
#include "core/run_internal.h"

namespace icedem {

int Series::index_of(const std::string& channel) const {
  for (size_t k = 0; k < channels.size(); ++k) {
    if (channels[k] == channel) return static_cast<int>(k);
  }
  return -1;
}

Result<RunResult> run_scenario(const Scenario& scenario, RunObserver* observer) {
  switch (scenario.type) {
    case ScenarioType::kMoored:
      return internal::run_moored(scenario, observer);
    case ScenarioType::kTowed:
      return internal::run_towed(scenario, observer);
    case ScenarioType::kImpact:
      return internal::run_impact(scenario, observer);
  }
  return Status::Internal("unknown scenario type");
}

namespace internal {

WorldParams world_params(const Scenario& s) {
  WorldParams p;
  p.contact = s.contact;
  p.water = s.water;
  p.water.field_concentration = s.ice.concentration;
  return p;
}

Status add_floes(World* world, const std::vector<std::vector<Vec2>>& floes, double thickness_m,
                 double density_kg_m3, double added_mass, Vec2 velocity, RunObserver* observer) {
  for (size_t k = 0; k < floes.size(); ++k) {
    if (k % 4096 == 4095 && !report_progress(observer, 0.0, "setting up the floes")) {
      return Status::Cancelled("the run was cancelled");
    }
    FloeSpec f;
    f.outline = floes[k];
    f.thickness_m = thickness_m;
    f.density_kg_m3 = density_kg_m3;
    f.added_mass = added_mass;
    f.twist.velocity = velocity;
    Result<BodyId> id = world->add_floe(f);
    if (!id.ok()) {
      return Status::InvalidArgument(id.status().message(), "/ice/floes_m/" + std::to_string(k));
    }
  }
  return Status::Ok();
}

Result<IceField> make_field(const Scenario& s, Vec2 lo, Vec2 hi, RunObserver* observer) {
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
    out.histogram.push_back(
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

double automatic_time_step(double stable_dt, double dt_cap) {
  return stable_dt <= 0.0 || stable_dt > dt_cap ? dt_cap : stable_dt;
}

Recorder::Recorder(std::vector<std::string> channels, double interval_s, int frames,
                   double duration_s)
    : interval_(interval_s) {
  series_.channels = std::move(channels);
  series_.columns.assign(series_.channels.size(), {});
  for (int k = 0; k < frames; ++k) {
    frame_times_.push_back(frames == 1 ? 0.0 : duration_s * k / (frames - 1));
  }
}

void Recorder::offer(double t, const std::vector<double>& values) {
  // Half a step's rounding must not skip a sample: compare with a small slack.
  if (t + 1e-9 * interval_ < next_sample_) return;
  for (size_t c = 0; c < values.size() && c < series_.columns.size(); ++c) {
    series_.columns[c].push_back(values[c]);
  }
  // The next due time is computed from its index, never by adding the interval in a
  // loop: an interval below the resolution of t (1e-20 s at t = 1 s) would not move
  // the sum, and the loop would spin for ever. When the index or the time it gives
  // cannot get past t, the next step is due (a sample every step, at most).
  next_index_ = std::max(next_index_ + 1.0, std::floor(t / interval_) + 1.0);
  const double next = next_index_ * interval_;
  next_sample_ = std::isfinite(next) && next > t
                     ? next
                     : std::nextafter(t, std::numeric_limits<double>::infinity());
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
  for (BodyId b = 0; b < world.body_count(); ++b) {
    const auto outline = world.outline(b);
    std::vector<Vec2> poly(outline.begin(), outline.end());
    (world.kind(b) == BodyKind::kFloe ? f.floes : f.structures).push_back(std::move(poly));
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

Status cannot(const std::string& why, const std::string& path) {
  return Status::InvalidArgument("cannot estimate the cost: " + why, path);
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
    const char* size_path = "/ice/field_length_m";
    if (s.type == ScenarioType::kTowed) {
      // The basin ahead of the iceberg (run_towed.cc).
      field_area = std::max(0.0, s.tow.basin_length_m - s.tow.iceberg_diameter_m - 15.0) *
                   s.tow.basin_width_m;
      dt_cap = internal::towed_time_step_cap(s);
      size_path = "/tow/basin_length_m";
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
        return cannot("an explicit floe has no area", "/ice/floes_m");
      }
    } else if (s.ice.concentration > 0.0) {
      const double size = s.ice.mean_floe_size_m;
      const double mean_area = size * size / 1.85;
      generated = std::max(1.0, s.ice.concentration * field_area / mean_area);
      e.floes = generated;
      lightest_area = mean_area * std::min(0.25, 0.5 / std::log(std::max(generated, 2.0)));
      vertices = generated * kGeneratedVertices;
    }
    if (!std::isfinite(e.floes)) return cannot("the number of floes is not finite", size_path);
    if (s.numerics.time_step_s) {
      dt = *s.numerics.time_step_s;
    } else {
      const double stable =
          e.floes > 0.0 ? contact_time_step(factor, areal_mass * lightest_area, modulus, h) : 0.0;
      dt = internal::automatic_time_step(stable, dt_cap);
    }
    if (!(dt > 0.0) || !std::isfinite(dt)) {
      return cannot("no positive time step (a floe of zero area, or a massless structure)",
                    "/numerics/time_step_s");
    }
    e.time_step_s = dt;
    e.steps = std::ceil(s.duration_s / dt - 1e-9);
    // A sample at most every step (core/run.cc, Recorder::offer), one per interval.
    e.series_samples = std::min(e.steps, std::floor(s.duration_s / s.output.interval_s) + 1.0);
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
    if (!std::isfinite(v) || v < 0.0) return cannot("a figure is not finite", "/duration_s");
  }
  return e;
}

}  // namespace icedem
