#include "core/layout.h"

#include <algorithm>
#include <vector>

namespace icedem {

Result<Aabb> explicit_floe_domain(const Scenario& s) {
  switch (s.type) {
    case ScenarioType::kMoored: {
      const FloaterSpec& fs = s.floater;
      const std::vector<Vec2> body = fs.polygon_m.empty()
                                         ? circle_polygon({0.0, 0.0}, fs.diameter_m, fs.vertices)
                                         : centred_on_centroid(fs.polygon_m);
      if (Status st = validate_convex_polygon(body, floater_outline_field(fs)); !st.ok()) {
        return st;
      }
      double upstream_extent = 0.0;
      for (const Vec2& v : body) upstream_extent = std::max(upstream_extent, -v.x);
      const double hi_x = -upstream_extent - s.layout.upstream_gap_m;
      return Aabb{{hi_x - s.ice.field_length_m, -0.5 * s.ice.field_width_m},
                  {hi_x, 0.5 * s.ice.field_width_m}};
    }
    case ScenarioType::kTowed: {
      const double radius = 0.5 * s.tow.iceberg_diameter_m;
      const double start_x = radius + 10.0;
      const Aabb box{{start_x + radius + 5.0, -0.5 * s.tow.basin_width_m},
                     {s.tow.basin_length_m, 0.5 * s.tow.basin_width_m}};
      if (box.hi.x <= box.lo.x) {
        return Status::InvalidArgument("the basin is too short for the iceberg",
                                       FieldId::kTowBasinLengthM);
      }
      return box;
    }
    case ScenarioType::kImpact:
      break;
  }
  return Status::InvalidArgument("impact jobs take no explicit floes", FieldId::kType);
}

FieldId floater_outline_field(const FloaterSpec& fs) {
  return fs.polygon_m.empty() ? FieldId::kFloaterDiameterM : FieldId::kFloaterPolygonM;
}

}  // namespace icedem
