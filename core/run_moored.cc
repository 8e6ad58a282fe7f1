// The moored floater in drifting ice (docs/model.md §5.1, §6.3).
//
// Layout: the floater's reference centroid is the origin; the drift is along +x. The
// ice field (field_length x field_width) lies upstream, its downstream edge
// upstream_gap_m clear of the floater, floes moving with the current. No walls: the
// open water around the floater is wide enough (normalised width > 50) that they would
// not confine the ice. Floes that pass outflow_distance_m beyond the floater leave.
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "core/catenary.h"
#include "core/layout.h"
#include "core/mooring.h"
#include "core/mooring_build.h"
#include "core/polygon.h"
#include "core/run_internal.h"
#include "core/spatial_order.h"

// The floater and its mooring as the run builds them (core/mooring_build.h): public, so
// that the validation's static offset curve is built by the same code.
namespace icedem {

namespace {

Result<std::vector<MooringLine>> mooring_lines(const Scenario& s, double fairlead_radius) {
  const MooringSpec& m = s.mooring;
  if (m.lines.empty()) {
    return catenary_spread(m.catenary.count, fairlead_radius, m.catenary.first_heading_deg,
                           catenary_line(m.catenary), m.catenary.pretension_n, {},
                           floater_outline_field(s.floater));
  }
  std::vector<MooringLine> lines;
  for (const MooringLineSpec& spec : m.lines) {
    MooringLine line;
    line.fairlead_m = spec.fairlead_m;
    line.anchor_m = spec.anchor_m;
    for (const Vec2& p : spec.curve) {
      line.curve.offset_m.push_back(p.x);
      line.curve.tension_n.push_back(p.y);
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace

}  // namespace icedem

namespace icedem::internal {

namespace {

// A heading in degrees, brought into [0, 360).
double heading_0_360(double deg) {
  double h = std::fmod(deg, 360.0);
  if (h < 0.0) h += 360.0;
  return h >= 360.0 ? 0.0 : h;
}

// Per-line results (docs/mooring.md, "Per-line results"): the fairlead tension of every
// line over time and each line's extremes. A catenary line's loads come from the
// elastic catenary at the span its curve is read at (x0 + s d, s the stiffness scale);
// a curve line's tension is its curve's value, all horizontal, with no vertical pull
// on the anchor. Reads the floater's pose only: nothing here feeds back into the run.
class LineMonitor {
 public:
  static Result<LineMonitor> Create(const Scenario& s, const Mooring& mooring) {
    LineMonitor lm;
    lm.mooring_ = &mooring;
    const size_t n = mooring.params().lines.size();
    lm.scale_ = mooring.params().stiffness_scale;
    lm.tension_.assign(n, 0.0);
    lm.offset_.assign(n, 0.0);
    lm.max_.assign(n, -std::numeric_limits<double>::infinity());
    const MooringSpec& m = s.mooring;
    if (m.lines.empty()) {
      const CatenarySpec& c = m.catenary;
      const CatenaryLine line = catenary_line(c);
      // The span at zero offset, as catenary_curve() finds it.
      Result<CatenaryState> zero = catenary_at_tension(line, c.pretension_n);
      if (!zero.ok())
        return Status(zero.status().code(), zero.status().message(), FieldId::kMooringCatenary);
      lm.catenary_ = line;
      lm.span0_m_ = zero->span_m;
      for (size_t k = 0; k < n; ++k) {
        // The heading catenary_spread() laid the line out at.
        lm.heading_deg_.push_back(
            heading_0_360(c.first_heading_deg + 360.0 * static_cast<double>(k) / c.count));
        lm.mbl_n_.push_back(c.mbl_n);
      }
    } else {
      const Vec2 ref = mooring.params().reference_position_m;
      for (size_t k = 0; k < n; ++k) {
        const MooringLine& line = mooring.params().lines[k];
        const Vec2 u = line.anchor_m - (ref + line.fairlead_m);
        lm.heading_deg_.push_back(heading_0_360(std::atan2(u.y, u.x) * 180.0 / std::numbers::pi));
        lm.mbl_n_.push_back(k < m.lines.size() ? m.lines[k].mbl_n : std::nullopt);
      }
    }
    return lm;
  }

  // The lines at `pose`: updates the extremes and, when `fairlead_n` is given, fills it
  // with every line's fairlead tension (one entry per line).
  Status observe(const Pose& pose, std::vector<double>* fairlead_n) {
    mooring_->line_state(pose, tension_, offset_);
    for (size_t k = 0; k < tension_.size(); ++k) {
      // A catenary line's loads all grow with its span, a curve line's with its
      // tension: the largest of either over the run gives every maximum at once.
      max_[k] = std::max(max_[k], catenary_ ? scale_ * offset_[k] : tension_[k]);
    }
    if (fairlead_n == nullptr) return Status::Ok();
    fairlead_n->resize(tension_.size());
    for (size_t k = 0; k < tension_.size(); ++k) {
      if (!catenary_) {
        (*fairlead_n)[k] = tension_[k];
        continue;
      }
      Result<CatenaryState> st = state(scale_ * offset_[k]);
      if (!st.ok()) return st.status();
      (*fairlead_n)[k] = fairlead_tension_n(*st);
    }
    return Status::Ok();
  }

  // REQUIRES: observe() was called at least once.
  Result<std::vector<LineSummary>> summarize() const {
    std::vector<LineSummary> out;
    for (size_t k = 0; k < max_.size(); ++k) {
      LineSummary ls;
      ls.heading_deg = heading_deg_[k];
      if (catenary_) {
        Result<CatenaryState> st = state(max_[k]);
        if (!st.ok()) return st.status();
        ls.max_tension_n = fairlead_tension_n(*st);
        ls.max_anchor_horizontal_n = st->anchor_horizontal_n;
        ls.max_anchor_vertical_n = st->anchor_vertical_n;
      } else {
        ls.max_tension_n = max_[k];
        ls.max_anchor_horizontal_n = max_[k];
        ls.max_anchor_vertical_n = 0.0;
      }
      if (mbl_n_[k] && ls.max_tension_n > 0.0) ls.safety_factor = *mbl_n_[k] / ls.max_tension_n;
      out.push_back(ls);
    }
    return out;
  }

 private:
  Result<CatenaryState> state(double scaled_offset_m) const {
    Result<CatenaryState> st = catenary_state(*catenary_, span0_m_ + scaled_offset_m);
    if (!st.ok()) {
      return Status(st.status().code(), "line loads: " + st.status().message(),
                    FieldId::kMooringCatenary);
    }
    return st;
  }

  const Mooring* mooring_ = nullptr;
  double scale_ = 1.0;
  std::optional<CatenaryLine> catenary_;  // set for a catenary spread
  double span0_m_ = 0.0;
  std::vector<double> heading_deg_;
  std::vector<std::optional<double>> mbl_n_;
  std::vector<double> tension_, offset_;
  // Per line: the largest scaled offset s d (catenary) or curve tension (N) so far.
  std::vector<double> max_;
};

}  // namespace

}  // namespace icedem::internal

namespace icedem {

Result<std::vector<Vec2>> floater_body(const FloaterSpec& fs) {
  std::vector<Vec2> body = fs.polygon_m.empty()
                               ? circle_polygon({0.0, 0.0}, fs.diameter_m, fs.vertices)
                               : centred_on_centroid(fs.polygon_m);
  if (Status st = validate_convex_polygon(body, floater_outline_field(fs)); !st.ok()) return st;
  return body;
}

double fairlead_radius_m(const FloaterSpec& fs, const std::vector<Vec2>& body) {
  return fs.polygon_m.empty() ? 0.5 * fs.diameter_m : 0.5 * polygon_mean_caliper_diameter(body);
}

Result<Mooring> make_mooring(const Scenario& s, double fairlead_radius) {
  const FloaterSpec& fs = s.floater;
  Result<std::vector<MooringLine>> lines = mooring_lines(s, fairlead_radius);
  if (!lines.ok()) return lines.status();
  MooringParams mp;
  mp.lines = std::move(*lines);
  mp.out_of_range = s.mooring.out_of_range == CurveRangePolicy::kExtrapolate
                        ? OutOfRangePolicy::kExtrapolate
                        : OutOfRangePolicy::kError;
  mp.stiffness_scale = s.mooring.stiffness_scale;
  mp.damping_ratio = s.mooring.damping_ratio;
  mp.mass_kg = fs.mass_kg;
  mp.yaw_inertia_kg_m2 = fs.yaw_inertia_kg_m2;
  mp.kx_n_m = s.mooring.kx_n_m;
  mp.ky_n_m = s.mooring.ky_n_m;
  mp.krot_nm_rad = s.mooring.krot_nm_rad;
  return Mooring::Create(std::move(mp), s.mooring.lines.empty() ? MooringLineSource::kCatenarySpread
                                                                : MooringLineSource::kExplicit);
}

Result<Mooring> build_mooring(const Scenario& s) {
  Result<std::vector<Vec2>> body = floater_body(s.floater);
  if (!body.ok()) return body.status();
  return make_mooring(s, fairlead_radius_m(s.floater, *body));
}

}  // namespace icedem

namespace icedem::internal {

namespace {

double natural_period_s(double mass_kg, double kx_n_m) {
  return kx_n_m > 0.0 ? 2.0 * std::numbers::pi * std::sqrt(mass_kg / kx_n_m) : 0.0;
}

// The floater's own oscillation bounds the step (50 steps a period at least).
double period_cap_s(double natural_period) {
  return natural_period > 0.0 ? natural_period / 50.0 : 1.0;
}

}  // namespace

Result<double> moored_time_step_cap(const Scenario& s) {
  Result<Mooring> mooring = build_mooring(s);
  if (!mooring.ok()) return mooring.status();
  return period_cap_s(natural_period_s(s.floater.mass_kg, mooring->line_stiffness().kx_n_m));
}

Result<RunResult> run_moored(const Scenario& s, RunObserver* observer, TaskRunner* tasks) {
  // Before any work: a series the run could not index is refused at once.
  Result<size_t> rows = series_rows(s);
  if (!rows.ok()) return rows.status();
  const FloaterSpec& fs = s.floater;
  Result<std::vector<Vec2>> body_or = floater_body(fs);
  if (!body_or.ok()) return body_or.status();
  const std::vector<Vec2>& body = *body_or;
  double upstream_extent = 0.0, radius = 0.0;
  for (const Vec2& v : body) {
    upstream_extent = std::max(upstream_extent, -v.x);
    radius = std::max(radius, norm(v));
  }
  // Mooring (built in fixed mode too: its stiffness is always reported).
  Result<Mooring> mooring = make_mooring(s, fairlead_radius_m(fs, body));
  if (!mooring.ok()) return mooring.status();
  const bool moored = s.mooring.mode == MooringMode::kMoored;

  World world(world_params(s));
  give_threads(&world, s, tasks);
  StructureSpec floater;
  for (const Vec2& v : body) floater.outline.push_back(v + fs.initial_offset_m);
  floater.mass_kg = fs.mass_kg;
  floater.yaw_inertia_kg_m2 = fs.yaw_inertia_kg_m2;
  const bool driven = s.mooring.mode == MooringMode::kDriven;
  floater.motion = moored ? Motion::kFree : driven ? Motion::kDriven : Motion::kFixed;
  if (driven) floater.twist.velocity = fs.drive_velocity_m_s;
  floater.drag = fs.drag;
  Result<BodyId> floater_id = world.add_structure(floater);
  if (!floater_id.ok()) return floater_id.status();
  const BodyId f = *floater_id;
  if (moored) {
    if (Status st = world.set_external_load(f, &*mooring); !st.ok()) return st;
  }

  RunResult result;
  // The ice field upstream.
  const double field_hi_x = -upstream_extent - s.layout.upstream_gap_m;
  const Vec2 field_lo{field_hi_x - s.ice.field_length_m, -0.5 * s.ice.field_width_m};
  const Vec2 field_hi{field_hi_x, 0.5 * s.ice.field_width_m};
  Result<IceField> field = make_field(s, field_lo, field_hi, observer);
  if (!field.ok()) return field.status();
  const std::vector<std::vector<Vec2>> obstacles = {floater.outline};
  exclude_overlapping(&*field, obstacles);
  if (orders_floes_spatially(s)) sort_floes_spatially(&field->floes);
  if (Status st = add_floes(&world, field->floes, s.ice.thickness_m, s.ice.density_kg_m3,
                            s.added_mass, s.water.current_m_s, observer, ranks_floes(s, tasks));
      !st.ok()) {
    return st;
  }
  result.summary.ice_field = field_summary(field->report);

  MooringSummary ms;
  const MooringStiffness& lk = mooring->line_stiffness();
  const MooringStiffness& dk = mooring->stiffness();
  ms.kx_n_m = lk.kx_n_m;
  ms.ky_n_m = lk.ky_n_m;
  ms.krot_nm_rad = lk.krot_nm_rad;
  ms.natural_period_s = natural_period_s(fs.mass_kg, lk.kx_n_m);
  ms.damping_kx_n_m = dk.kx_n_m;
  ms.damping_ky_n_m = dk.ky_n_m;
  ms.damping_krot_nm_rad = dk.krot_nm_rad;
  result.summary.mooring = ms;

  Result<LineMonitor> lines = LineMonitor::Create(s, *mooring);
  if (!lines.ok()) return lines.status();
  StructureRun run;
  run.message = "moored floater";
  run.channels = {"ice_fx_n",     "ice_fy_n",     "ice_mz_nm",     "ice_global_n",
                  "mooring_fx_n", "mooring_fy_n", "mooring_mz_nm", "mooring_global_n",
                  "offset_x_m",   "offset_y_m",   "yaw_rad"};
  const bool line_series = s.output.line_tensions;
  const size_t line_count = mooring->params().lines.size();
  if (line_series) {
    for (size_t k = 1; k <= line_count; ++k)
      run.channels.push_back("line_" + std::to_string(k) + "_tension_n");
  }
  std::vector<double> line_tension;
  // The loads and pose the world reports now, and each line's loads at that pose (its
  // maxima, and its series channels).
  run.read = [&](double, StructureState* state, std::vector<double>* row) -> Status {
    const Wrench ice = world.contact_load(f);
    // The mooring's load: what the floater exerts on its mooring (the reaction of the
    // restoring force); held fixed or driven, the support carries the ice load.
    const Wrench moor =
        moored ? Wrench{-world.external_load(f).force, -world.external_load(f).moment} : ice;
    const Pose pose = world.pose(f);
    *state = {ice, norm(moor.force), pose.position, pose.yaw};
    *row = {ice.force.x,     ice.force.y,     ice.moment,  norm(ice.force),
            moor.force.x,    moor.force.y,    moor.moment, norm(moor.force),
            pose.position.x, pose.position.y, pose.yaw};
    if (Status st = lines->observe(pose, line_series ? &line_tension : nullptr); !st.ok()) {
      return st;
    }
    if (line_series) row->insert(row->end(), line_tension.begin(), line_tension.end());
    return Status::Ok();
  };
  run.frame_lines = [&](double) {
    std::vector<std::pair<Vec2, Vec2>> out;
    const Pose p = world.pose(f);
    const double cs = std::cos(p.yaw), sn = std::sin(p.yaw);
    for (const MooringLine& line : mooring->params().lines) {
      out.push_back({p.position + rotate(line.fairlead_m, cs, sn), line.anchor_m});
    }
    return out;
  };
  const double ice_extent = s.ice.field_length_m + s.layout.upstream_gap_m + radius;
  // After the last step too: a line's curve range left in the last steps is reported.
  run.tidy_after_last_step = true;
  run.tidy = [&]() -> Result<int> {
    if (moored && mooring->range_violations() > 0) return mooring->range_status();
    return remove_outflow(&world, {1.0, 0.0}, radius + s.layout.outflow_distance_m,
                          ice_extent + 500.0);
  };
  LoadStatistics mooring_load;
  if (Status st = run_structure(s, *rows, period_cap_s(ms.natural_period_s), &world, run, observer,
                                &result, &mooring_load);
      !st.ok()) {
    return st;
  }
  result.summary.mooring_load = mooring_load;
  Result<std::vector<LineSummary>> line_summary = lines->summarize();
  if (!line_summary.ok()) return line_summary.status();
  result.summary.mooring->lines = std::move(*line_summary);
  return result;
}

}  // namespace icedem::internal

namespace icedem {

CatenaryLine catenary_line(const CatenarySpec& spec) {
  return {.length_m = spec.length_m,
          .ea_n = spec.ea_n,
          .weight_n_m = spec.wet_weight_n_m,
          .height_m = spec.water_depth_m,
          .seabed_friction = spec.seabed_friction};
}

}  // namespace icedem
