// Convex polygons: the shape of every body (docs/model.md §1).
//
// A polygon is a sequence of vertices, counter-clockwise, without repeating the
// first vertex at the end. Functions here take std::span so that they work both on
// std::vector storage and on the engine's contiguous vertex arrays without copying.
//
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/status.h"
#include "core/vec2.h"

namespace icedem {

// Largest vertex count accepted for one body. A circle structure is a 64-gon by
// default; the overlap of two polygons has at most the sum of their vertex counts.
inline constexpr int kMaxPolygonVertices = 128;

// Relative tolerance on cross products when deciding convexity: a vertex whose turn
// is smaller than this times the square of the polygon's size counts as collinear,
// which validation accepts (it costs nothing in the contact kernel).
inline constexpr double kConvexityTolerance = 1e-12;

// Axis-aligned bounding box.
struct Aabb {
  Vec2 lo;
  Vec2 hi;
  bool overlaps(const Aabb& o) const {
    return lo.x <= o.hi.x && o.lo.x <= hi.x && lo.y <= o.hi.y && o.lo.y <= hi.y;
  }
};

// Signed area (> 0 for counter-clockwise), m^2.
double polygon_area(std::span<const Vec2> poly);

// Area centroid. REQUIRES: non-zero area.
Vec2 polygon_centroid(std::span<const Vec2> poly);

// Polar second moment of area about `about`, integral of |r - about|^2 dA, m^4.
// Multiplied by areal density (kg/m^2) it is the yaw inertia.
double polygon_polar_moment(std::span<const Vec2> poly, Vec2 about);

Aabb polygon_bounds(std::span<const Vec2> poly);

// Twice the mean centroid-to-vertex distance: the floe size D of docs/model.md §3.5 and §4.
double polygon_mean_caliper_diameter(std::span<const Vec2> poly);

// What is wrong with a polygon, for callers that locate the fault themselves (api/
// turns `vertex` into a JSON Pointer to it). kNone: valid.
enum class PolygonFault {
  kNone,
  kTooFewVertices,    // fewer than 3
  kTooManyVertices,   // more than kMaxPolygonVertices
  kNotFinite,         // `vertex` has a NaN or infinite coordinate
  kRepeatedVertex,    // `vertex` equals the next one, `other` (the first, for the last)
  kClockwise,         // negative area beyond the tolerance
  kZeroArea,          // |area| within the tolerance (collinear vertices)
  kNotConvex,         // turns right (or folds back) at `vertex`
  kSelfIntersecting,  // every turn is left but the outline winds more than once
};
struct PolygonCheck {
  PolygonFault fault = PolygonFault::kNone;
  std::size_t vertex = 0;  // 0-based, where the fault names one
  std::size_t other = 0;   // kRepeatedVertex: the vertex it repeats
  bool ok() const { return fault == PolygonFault::kNone; }
};

// The first fault of `poly` in the order of the enum, with the tolerance of
// kConvexityTolerance. validate_convex_polygon is this, worded.
PolygonCheck check_convex_polygon(std::span<const Vec2> poly);

// OK when the polygon has 3..kMaxPolygonVertices finite vertices, no two consecutive
// vertices equal, strictly positive area, and is convex and counter-clockwise.
// `field` is copied into the returned Status to locate the polygon in the input.
Status validate_convex_polygon(std::span<const Vec2> poly, FieldRef field = {});

// Regular n-gon of circumradius `radius` centred on `center`, first vertex at angle
// `phase` (rad), counter-clockwise. REQUIRES: n >= 3, radius > 0.
std::vector<Vec2> regular_polygon(Vec2 center, double radius, int n, double phase = 0.0);

// Regular n-gon with the same area as a circle of `diameter` (so that a circular
// structure keeps its waterline area). REQUIRES: n >= 3, diameter > 0.
std::vector<Vec2> circle_polygon(Vec2 center, double diameter, int n = 64);

// Axis-aligned rectangle, counter-clockwise from the lower-left corner.
std::vector<Vec2> rectangle_polygon(Vec2 lo, Vec2 hi);

// The polygon translated so that its area centroid is at the origin.
std::vector<Vec2> centred_on_centroid(std::span<const Vec2> poly);

}  // namespace icedem
