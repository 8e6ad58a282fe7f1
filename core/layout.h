// Where a run puts the ice at t = 0, for checking user-placed floes (ice.floes_m)
// before a job is accepted, without building the world.
//
// This mirrors the layout of core/run_moored.cc and core/run_towed.cc (docs/model.md §6.2,
// §6.3; docs/scenarios.md, "Ice field placement"); tests/api/polygon_rules_test.cc
// runs a floe placed against each corner of the domain to keep the two in step.
//
// Thread safety: pure function.
#pragma once

#include "core/polygon.h"
#include "core/scenario.h"
#include "core/status.h"

namespace icedem {

// The rectangle (world frame, m) explicit floes must lie in, boundary included:
//  moored: field_length_m x field_width_m, centred across the drift, its downstream
//    edge layout.upstream_gap_m upstream of the floater's upstream extent (the
//    floater's reference centroid is the origin; initial_offset_m does not move it);
//  towed: the basin ahead of the iceberg, from 5 m in front of it (its centre starts at
//    x = D/2 + 10 m) to basin_length_m, between the side walls at y = +-basin_width_m/2
//    (a floe inside cannot touch the iceberg or the walls).
// Errors: InvalidArgument on the floater's outline (floater_outline_field) when it is
// not a valid polygon, on kTowBasinLengthM when the basin leaves no room ahead of the
// iceberg; on kType for impact jobs (they take no explicit floes).
Result<Aabb> explicit_floe_domain(const Scenario& s);

// The field the floater's outline comes from, for its errors: floater.polygon_m when
// given, else floater.diameter_m (the circle's; with no polygon_m in the scenario, an
// error on it would name no field).
FieldId floater_outline_field(const FloaterSpec& fs);

}  // namespace icedem
