#include "api/polygon_rules.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include "api/field_paths.h"
#include "api/scenario_json.h"
#include "core/ice_field.h"
#include "core/layout.h"
#include "core/polygon.h"

namespace icedem::api {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string vertex_path(const std::string& path, std::size_t k) {
  return path + "/" + std::to_string(k);
}

}  // namespace

bool check_polygon_shape(std::span<const Vec2> poly, const std::string& path,
                         const ErrorSink& report) {
  const std::size_t n = poly.size();
  const Aabb box = polygon_bounds(poly);
  const double extent = std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
  // Repeated vertices first: a closed ring (the first vertex repeated at the end, as
  // GeoJSON writes it) is the commonest mistake and deserves its own words.
  const double spacing = limits::kMinVertexSpacingRatio * extent;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t next = (k + 1) % n;
    if (norm(poly[next] - poly[k]) > spacing && extent > 0.0) continue;
    if (next == 0) {
      report({vertex_path(path, n - 1),
              "repeats vertex 0: list each vertex once, without closing the ring"});
    } else {
      report({vertex_path(path, next),
              "repeats vertex " + std::to_string(k) + " (consecutive vertices closer than " +
                  num(limits::kMinVertexSpacingRatio) + " of the polygon's extent)"});
    }
    return false;
  }
  const PolygonCheck c = check_convex_polygon(poly);
  switch (c.fault) {
    case PolygonFault::kNone:
      break;
    case PolygonFault::kClockwise:
      report({path, "runs clockwise; list the vertices counter-clockwise (reverse them)"});
      return false;
    case PolygonFault::kNotConvex:
      report({vertex_path(path, c.vertex),
              "the polygon is not convex here (it turns clockwise, or folds back, at this "
              "vertex); polygons must be convex"});
      return false;
    case PolygonFault::kSelfIntersecting:
      report({path, "is self-intersecting (its outline winds around more than once)"});
      return false;
    case PolygonFault::kZeroArea:
      report({path, "is degenerate: its vertices are collinear (zero area)"});
      return false;
    case PolygonFault::kRepeatedVertex:
      report({vertex_path(path, c.other), "repeats vertex " + std::to_string(c.vertex)});
      return false;
    case PolygonFault::kTooFewVertices:
    case PolygonFault::kTooManyVertices:
    case PolygonFault::kNotFinite:
      // Checked while reading; reaching here means a caller broke the REQUIRES.
      report({path, "is not a valid polygon"});
      return false;
  }
  const double area = polygon_area(poly);
  if (area < limits::kMinAreaRatio * extent * extent) {
    report({path, "is degenerate: its area, " + num(area) + " m^2, is below " +
                      num(limits::kMinAreaRatio) + " of the square of its extent (" + num(extent) +
                      " m)"});
    return false;
  }
  return true;
}

void check_floe_layout(const Scenario& s, const ErrorSink& report) {
  const auto& floes = s.ice.floes_m;
  if (floes.empty()) return;
  Result<Aabb> domain = explicit_floe_domain(s);
  if (!domain.ok()) {
    report({field_path(domain.status().field()), domain.status().message()});
    return;
  }
  const Aabb d = *domain;
  // Appended piece by piece: GCC 12 warns falsely of an overlap (-Wrestrict) for a
  // string literal + std::string chain here.
  std::string where = "[";
  where += num(d.lo.x);
  where += ", ";
  where += num(d.hi.x);
  where += "] x [";
  where += num(d.lo.y);
  where += ", ";
  where += num(d.hi.y);
  where += "] m";
  const std::string what =
      s.type == ScenarioType::kTowed
          ? "the basin ahead of the iceberg, between the walls"
          : "the ice field: ice.field_length_m x ice.field_width_m, upstream of the floater";
  std::vector<std::size_t> inside;  // indices of the floes inside, for the overlap search
  inside.reserve(floes.size());
  for (std::size_t k = 0; k < floes.size(); ++k) {
    const auto& f = floes[k];
    std::size_t bad = f.size();
    for (std::size_t v = 0; v < f.size() && bad == f.size(); ++v) {
      if (f[v].x < d.lo.x || f[v].x > d.hi.x || f[v].y < d.lo.y || f[v].y > d.hi.y) bad = v;
    }
    if (bad == f.size()) {
      inside.push_back(k);
    } else {
      report({field_path({FieldId::kIceFloesM, k, bad}),
              "lies outside the ice domain " + where + " (" + what + ")"});
    }
  }
  if (inside.size() < 2) return;
  // The floes outside were reported; the overlap search takes the others (all of them,
  // without a copy, in the usual case).
  std::vector<std::vector<Vec2>> some;
  const bool all = inside.size() == floes.size();
  if (!all) {
    some.reserve(inside.size());
    for (const std::size_t k : inside) some.push_back(floes[k]);
  }
  const std::span<const std::vector<Vec2>> placed =
      all ? std::span<const std::vector<Vec2>>(floes) : std::span<const std::vector<Vec2>>(some);
  const uint64_t budget =
      static_cast<uint64_t>(limits::kMaxOverlapCandidatesPerFloe) * placed.size();
  const FloeOverlapSearch found =
      find_overlapping_floes(placed, d.lo, d.hi, limits::kMaxReportedErrors + 1, budget);
  for (const FloeOverlap& o : found.overlaps) {
    report({field_path({FieldId::kIceFloesM, inside[o.later]}),
            "overlaps floe " + std::to_string(inside[o.earlier]) + " (common area " +
                num(o.area_m2) + " m^2; floes may share edges, but not more than " +
                num(kFloeOverlapTolerance) + " of the smaller floe's area)"});
  }
  if (found.over_budget) {
    report({field_path(FieldId::kIceFloesM),
            "the floes are too unequal in size, or too thin, to be checked for overlaps: "
            "more than " +
                std::to_string(limits::kMaxOverlapCandidatesPerFloe) +
                " candidate pairs per floe (use floes of similar size)"});
  }
}

}  // namespace icedem::api
