// The towed structure in an ice basin (docs/model.md §5.2, §6.2).
//
// Layout: the basin runs along +x from x = 0 with side walls at y = +-W/2 (its ends
// are open: floes pushed out of them leave the run). The iceberg starts at rest near
// x = 0 with the legs just taut; the ice field fills the basin ahead of it, at rest
// (V_w = 0). The carriage starts at the legs' unstretched reach and follows the speed
// schedule.
#include <cmath>
#include <numbers>

#include "core/polygon.h"
#include "core/run_internal.h"
#include "core/spatial_order.h"
#include "core/tow.h"

namespace icedem::internal {

double towed_iceberg_mass_kg(const Scenario& s) {
  const double radius = 0.5 * s.tow.iceberg_diameter_m;
  const double area = std::numbers::pi * radius * radius;
  return s.tow.iceberg_density_kg_m3 * area * s.tow.iceberg_thickness_m;
}

// The legs' own dynamics (k_tow on the iceberg's mass) bound the step.
double towed_time_step_cap(const Scenario& s) {
  const double leg_period = 2.0 * std::numbers::pi *
                            std::sqrt(towed_iceberg_mass_kg(s) / (2.0 * s.tow.line_stiffness_n_m));
  return leg_period / 50.0;
}

Result<RunResult> run_towed(const Scenario& s, RunObserver* observer, TaskRunner* tasks) {
  // Before any work: a series the run could not index is refused at once.
  Result<size_t> rows = series_rows(s);
  if (!rows.ok()) return rows.status();
  const TowSpec& tw = s.tow;
  const double radius = 0.5 * tw.iceberg_diameter_m;
  const double half_width = 0.5 * tw.basin_width_m;
  const double wall = 20.0;
  const Vec2 start{radius + 10.0, 0.0};

  World world(world_params(s));
  give_threads(&world, s, tasks);
  StructureSpec berg;
  berg.outline = circle_polygon(start, tw.iceberg_diameter_m);
  berg.mass_kg = towed_iceberg_mass_kg(s);
  berg.yaw_inertia_kg_m2 = 0.5 * berg.mass_kg * radius * radius;  // a uniform disc
  berg.motion = Motion::kFree;
  berg.drag = {s.water.drag, tw.form_drag, tw.iceberg_thickness_m, tw.iceberg_diameter_m};
  Result<BodyId> berg_id = world.add_structure(berg);
  if (!berg_id.ok()) return berg_id.status();
  const BodyId b = *berg_id;
  const double basin_end = tw.basin_length_m;
  if (!world.add_wall({-wall - radius, half_width}, {basin_end + wall, half_width + wall}).ok() ||
      !world.add_wall({-wall - radius, -half_width - wall}, {basin_end + wall, -half_width}).ok()) {
    return Status::Internal("cannot build the basin walls");
  }

  // Legs: attached at the iceberg's sides, each at leg_angle from the lateral axis,
  // splaying outward toward the carriage.
  const double angle = tw.leg_angle_deg * std::numbers::pi / 180.0;
  const Vec2 reach{tw.line_length_m * std::sin(angle), tw.line_length_m * std::cos(angle)};
  const double carriage_x0 = start.x + reach.x;
  std::array<TowLeg, 2> legs = {
      TowLeg{{0.0, radius}, {0.0, radius + reach.y}, tw.line_stiffness_n_m, tw.line_length_m},
      TowLeg{{0.0, -radius}, {0.0, -radius - reach.y}, tw.line_stiffness_n_m, tw.line_length_m}};
  Result<Tow> tow = Tow::Create(tw.speed_schedule, carriage_x0, legs);
  if (!tow.ok()) return tow.status();
  if (Status st = world.set_external_load(b, &*tow); !st.ok()) return st;

  // The ice: the basin ahead of the iceberg.
  const Vec2 field_lo{start.x + radius + 5.0, -half_width};
  const Vec2 field_hi{basin_end, half_width};
  RunResult result;
  if (field_hi.x <= field_lo.x) {
    return Status::InvalidArgument("the basin is too short for the iceberg",
                                   FieldId::kTowBasinLengthM);
  }
  Result<IceField> field = make_field(s, field_lo, field_hi, observer);
  if (!field.ok()) return field.status();
  if (orders_floes_spatially(s)) sort_floes_spatially(&field->floes);
  Status added = add_floes(&world, field->floes, s.ice.thickness_m, s.ice.density_kg_m3,
                           s.added_mass, {0.0, 0.0}, observer, ranks_floes(s, tasks));
  if (!added.ok()) return added;
  result.summary.ice_field = field_summary(field->report);
  result.summary.ice_field->floes = static_cast<int>(world.floe_count());

  StructureRun run;
  run.message = "towing";
  run.channels = {"ice_fx_n",     "ice_fy_n",     "ice_mz_nm",     "ice_global_n",
                  "mooring_fx_n", "mooring_fy_n", "mooring_mz_nm", "mooring_global_n",
                  "offset_x_m",   "offset_y_m",   "yaw_rad",       "tow_force_n",
                  "carriage_x_m"};
  // The loads and pose the world reports now (time t).
  run.read = [&](double t, StructureState* state, std::vector<double>* row) -> Status {
    const Wrench ice = world.contact_load(b);
    const Wrench line = world.external_load(b);
    const Pose pose = world.pose(b);
    const Vec2 d = pose.position - start;
    const double tow_global = norm(line.force);
    *state = {ice, tow_global, d, pose.yaw};
    // The towing system's load: the force the iceberg exerts on the legs.
    *row = {ice.force.x,
            ice.force.y,
            ice.moment,
            norm(ice.force),
            -line.force.x,
            -line.force.y,
            -line.moment,
            tow_global,
            d.x,
            d.y,
            pose.yaw,
            tow_global,
            tow->carriage_x(t)};
    return Status::Ok();
  };
  run.frame_lines = [&](double t) {
    std::vector<std::pair<Vec2, Vec2>> lines;
    const Pose p = world.pose(b);
    const double cs = std::cos(p.yaw), sn = std::sin(p.yaw);
    for (const TowLeg& leg : tow->legs()) {
      lines.push_back({p.position + rotate(leg.body_point_m, cs, sn),
                       Vec2{tow->carriage_x(t), 0.0} + leg.carriage_point_m});
    }
    return lines;
  };
  // Every 200 steps only, not after the last: the towed summaries' outflow count has
  // always been taken so (docs/validation.md).
  run.tidy_after_last_step = false;
  run.tidy = [&]() -> Result<int> {
    return remove_outflow(&world, {1.0, 0.0}, basin_end + 200.0, radius + 200.0);
  };
  LoadStatistics tow_load;
  if (Status st = run_structure(s, *rows, towed_time_step_cap(s), &world, run, observer, &result,
                                &tow_load);
      !st.ok()) {
    return st;
  }
  result.summary.tow_load = tow_load;
  return result;
}

}  // namespace icedem::internal
