// Isolated floe impacts on a wall: the contact calibration of docs/model.md §6.1.
//
// Floes are cut from one Voronoi field; impact k takes floe k (cycling), draws a
// kinetic energy, a thickness and a speed log-uniformly, scales the floe to the size
// whose mass carries that energy at that speed (clamped to the size range), turns it
// (its longest edge to the wall, or at random), and drives it at speed v along +x into
// an immovable wall, with no water and no added mass (or, `impact.drive` "current",
// drifting in a current of speed v that keeps pushing through the contact). The floe
// starts just clear of the wall; the impact ends when it has left the wall (held by the
// current: or when, once stopped, it moves wallwards again). Recorded: kinetic energy 0.5 m v^2
// (GJ), the peak normal force on the wall (MN), impact and rebound speed. The coefficient a of F =
// a E^0.532 is fitted by least squares in log space with the exponent held: a closed form,
// the exponential of the mean of ln F - 0.532 ln E (no matrix: docs/architecture.md, "Libraries").
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/polygon.h"
#include "core/random.h"
#include "core/run_internal.h"

namespace icedem::internal {

namespace {
constexpr double kTimcoExponent = 0.532;
}  // namespace

Result<RunResult> run_impact(const Scenario& s, RunObserver* observer) {
  const ImpactSpec& im = s.impact;
  // The parent field: enough floes of ~50 m to cut from; their shapes are what matters.
  IceFieldSpec spec;
  spec.lo = {0.0, 0.0};
  spec.hi = {1000.0, 1000.0};
  spec.concentration = 0.9;
  spec.mean_floe_size_m = 50.0;
  spec.tessellations = s.ice.tessellations;
  spec.seed = s.seed;
  spec.keep_going = [observer] {
    return report_progress(observer, 0.0, "generating the floe shapes");
  };
  Result<IceField> parent = generate_ice_field(spec);
  if (!parent.ok()) return parent.status();
  if (parent->floes.empty()) return Status::Internal("the parent field has no floes");

  Rng rng(s.seed ^ 0x696d70616374ULL);  // "impact": a stream apart from the field's
  WorldParams params;
  params.contact = s.contact;
  const bool held = im.drive == ImpactDrive::kCurrent;
  if (held) {
    // A lone floe in open water: the water of docs/model.md §4 with no sheltering; the current is
    // set to each floe's speed below.
    params.water = s.water;
    params.water.drag = true;
    params.water.field_concentration = 0.0;
  } else {
    params.water.drag = false;  // docs/model.md §6.1: no drag and no added mass
  }

  RunResult result;
  ImpactSummary summary;
  double log_sum = 0.0;
  for (int k = 0; k < im.count; ++k) {
    const double energy_j = 1e9 * rng.log_uniform(im.min_energy_gj, im.max_energy_gj);
    const double thickness = rng.log_uniform(im.min_thickness_m, im.max_thickness_m);
    const double speed = rng.log_uniform(im.min_speed_m_s, im.max_speed_m_s);
    double heading = rng.uniform(0.0, 2.0 * std::numbers::pi);

    // Shape: the parent floe, centred, rotated, scaled to the drawn size.
    const auto& source = parent->floes[static_cast<size_t>(k) % parent->floes.size()];
    const std::vector<Vec2> centred = centred_on_centroid(source);
    // The size whose mass carries the drawn energy at the drawn speed: area scales with
    // the square of the size for a given shape.
    const double unit_size = polygon_mean_caliper_diameter(centred);
    const double unit_area = polygon_area(centred);
    const double mass_needed = 2.0 * energy_j / (speed * speed);
    const double area_needed = mass_needed / (s.ice.density_kg_m3 * thickness);
    const double size =
        std::clamp(unit_size * std::sqrt(area_needed / unit_area), im.min_size_m, im.max_size_m);
    // Mixed: one more draw, only in that mode, so the other modes keep their streams.
    const bool edge_on =
        im.orientation == ImpactOrientation::kEdge ||
        (im.orientation == ImpactOrientation::kMixed && rng.uniform(0.0, 1.0) < 0.5);
    if (edge_on) {
      // Turn the floe so that its longest edge faces the wall (outward normal along +x).
      size_t best = 0;
      double best_len = 0.0;
      for (size_t e = 0; e < centred.size(); ++e) {
        const double len = norm(centred[(e + 1) % centred.size()] - centred[e]);
        if (len > best_len) best_len = len, best = e;
      }
      const Vec2 edge = centred[(best + 1) % centred.size()] - centred[best];
      const Vec2 outward{edge.y, -edge.x};  // counter-clockwise outline: right of the edge
      heading = -std::atan2(outward.y, outward.x);
    }
    const double scale = size / unit_size;
    const double cs = std::cos(heading), sn = std::sin(heading);
    std::vector<Vec2> outline;
    double max_x = -HUGE_VAL;
    for (const Vec2& v : centred) {
      outline.push_back(rotate(v * scale, cs, sn));
      max_x = std::max(max_x, outline.back().x);
    }
    const double gap = im.start_gap_fraction * size;  // clear of the wall at x = 0
    for (Vec2& v : outline) v.x -= max_x + gap;

    if (held) params.water.current_m_s = {speed, 0.0};
    World world(params);
    const double wall_extent = 10.0 * size;
    if (!world.add_wall({0.0, -wall_extent}, {wall_extent, wall_extent}).ok()) {
      return Status::Internal("cannot build the wall");
    }
    FloeSpec f;
    f.outline = outline;
    f.thickness_m = thickness;
    f.density_kg_m3 = s.ice.density_kg_m3;
    f.added_mass = 0.0;
    f.twist.velocity = {speed, 0.0};
    Result<BodyId> floe = world.add_floe(f);
    if (!floe.ok()) return floe.status();
    Status st = s.numerics.time_step_s
                    ? world.set_time_step(*s.numerics.time_step_s, s.numerics.time_step_factor,
                                          s.numerics.force_time_step)
                    : world.set_time_step(world.stable_time_step(s.numerics.time_step_factor),
                                          s.numerics.time_step_factor, false);
    if (!st.ok()) return st;

    double peak = 0.0;
    bool touched = false;
    bool rebounding = false;  // held: the floe has been stopped by the wall once
    int n = 0;
    NumericsSummary& num = result.summary.numerics;
    for (; n < kMaxStepsPerImpact; ++n) {
      world.step();
      const StepStats& stats = world.stats();
      peak = std::max(peak, norm(world.contact_load(0).force));
      // Summed over every step of every impact, as a moored run sums its steps.
      num.invalid_contacts += stats.invalid_contacts;
      num.capped_contacts += stats.capped_contacts;
      num.max_pressure_pa = std::max(num.max_pressure_pa, stats.max_pressure_pa);
      touched |= stats.contacts > 0;
      if (touched && stats.contacts == 0) break;
      if (held && touched) {
        // Pushed by the current, a floe may come to rest against the wall and never
        // leave it; once it has been stopped and moves wallwards again, the impact is
        // over (what follows is the current pressing a floe at rest).
        const double vx = world.twist(*floe).velocity.x;
        if (rebounding && vx > 0.0) break;
        rebounding |= vx <= 0.0;
      }
    }
    num.steps += n + 1;
    num.floe_steps += n + 1;
    if (!touched || n == kMaxStepsPerImpact) {
      return Status::Internal("impact " + std::to_string(k) + " did not complete");
    }
    const double mass = world.mass(*floe);
    ImpactRecord rec;
    rec.kinetic_energy_gj = 0.5 * mass * speed * speed * 1e-9;
    rec.peak_force_mn = peak * 1e-6;
    rec.impact_speed_m_s = speed;
    rec.rebound_speed_m_s = std::max(0.0, -world.twist(*floe).velocity.x);
    rec.size_m = size;
    rec.thickness_m = thickness;
    summary.impacts.push_back(rec);
    log_sum += std::log(rec.peak_force_mn) - kTimcoExponent * std::log(rec.kinetic_energy_gj);
    result.summary.numerics.time_step_s = world.time_step();  // the last impact's
    // Every impact: one may take up to kMaxStepsPerImpact steps.
    if (!report_progress(observer, static_cast<double>(k + 1) / im.count, "impacts")) {
      return Status::Cancelled("the run was cancelled");
    }
  }
  summary.exponent = kTimcoExponent;
  summary.coefficient = std::exp(log_sum / static_cast<double>(summary.impacts.size()));

  // The impacts as a table: one row per impact.
  Series& series = result.series;
  series.channels = {"impact",           "kinetic_energy_gj", "peak_force_mn",
                     "impact_speed_m_s", "rebound_speed_m_s", "size_m",
                     "thickness_m"};
  series.columns.assign(series.channels.size(), {});
  for (size_t k = 0; k < summary.impacts.size(); ++k) {
    const ImpactRecord& r = summary.impacts[k];
    const double row[] = {static_cast<double>(k), r.kinetic_energy_gj, r.peak_force_mn,
                          r.impact_speed_m_s,     r.rebound_speed_m_s, r.size_m,
                          r.thickness_m};
    for (size_t c = 0; c < series.channels.size(); ++c) series.columns[c].push_back(row[c]);
  }
  result.summary.impact = std::move(summary);
  return result;
}

}  // namespace icedem::internal
