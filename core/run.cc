#include "core/run.h"

#include <algorithm>
#include <cmath>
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
    case ScenarioType::kMoored: return internal::run_moored(scenario, observer);
    case ScenarioType::kTowed: return internal::run_towed(scenario, observer);
    case ScenarioType::kImpact: return internal::run_impact(scenario, observer);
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
                 double density_kg_m3, double added_mass, Vec2 velocity) {
  for (size_t k = 0; k < floes.size(); ++k) {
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

Result<IceField> make_field(const Scenario& s, Vec2 lo, Vec2 hi) {
  if (!s.ice.floes_m.empty()) return explicit_ice_field(s.ice.floes_m, lo, hi);
  IceFieldSpec spec;
  spec.lo = lo;
  spec.hi = hi;
  spec.concentration = s.ice.concentration;
  spec.mean_floe_size_m = s.ice.mean_floe_size_m;
  spec.tessellations = s.ice.tessellations;
  spec.seed = s.seed;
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
    out.histogram.push_back({r.histogram.edges_m[k], r.histogram.edges_m[k + 1],
                             r.histogram.counts[k]});
  }
  return out;
}

Status choose_time_step(const Scenario& s, World* world, double dt_cap) {
  if (s.numerics.time_step_s) {
    return world->set_time_step(*s.numerics.time_step_s, s.numerics.time_step_factor,
                                s.numerics.force_time_step);
  }
  double dt = world->stable_time_step(s.numerics.time_step_factor);
  if (dt <= 0.0 || dt > dt_cap) dt = dt_cap;
  return world->set_time_step(dt, s.numerics.time_step_factor, false);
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
  next_sample_ += interval_;
  while (next_sample_ <= t) next_sample_ += interval_;
}

bool Recorder::frame_due(double t) const {
  return next_frame_ < frame_times_.size() && t + 1e-9 >= frame_times_[next_frame_];
}

void Recorder::add_frame(Frame frame) {
  frames_.push_back(std::move(frame));
  while (next_frame_ < frame_times_.size() && frame_times_[next_frame_] <= frames_.back().t_s + 1e-9) {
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
    const double along = dot(world->pose(static_cast<BodyId>(world->first_floe() + k)).position,
                             direction);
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

// A rough count of floe-steps: floes from the field's area, concentration and floe
// size (a Voronoi floe of size D has an area of about D^2 / 1.85), steps from the
// duration and the automatic time step of a floe a quarter of the mean area.
Result<double> estimate_cost(const Scenario& s) {
  if (s.type == ScenarioType::kImpact) return static_cast<double>(s.impact.count) * 300.0;
  const double field_area = s.type == ScenarioType::kTowed
                                ? s.tow.basin_length_m * s.tow.basin_width_m
                                : s.ice.field_length_m * s.ice.field_width_m;
  const double size = s.ice.mean_floe_size_m;
  const double floe_area = size * size / 1.85;
  double floes = s.ice.floes_m.empty() ? s.ice.concentration * field_area / floe_area
                                       : static_cast<double>(s.ice.floes_m.size());
  floes = std::max(floes, 1.0);
  double dt = 0.0;
  if (s.numerics.time_step_s) {
    dt = *s.numerics.time_step_s;
  } else {
    const double light = s.ice.density_kg_m3 * 0.25 * floe_area * s.ice.thickness_m *
                         (1.0 + s.added_mass);
    dt = s.numerics.time_step_factor * std::numbers::pi *
         std::sqrt(light / (s.contact.elastic_modulus_pa * s.ice.thickness_m));
  }
  if (!(dt > 0.0)) return Status::InvalidArgument("no time step", "/numerics/time_step_s");
  return floes * s.duration_s / dt;
}

}  // namespace icedem
