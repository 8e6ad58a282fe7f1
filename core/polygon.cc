// Convex polygon geometry (see polygon.h).
//
// Sums are taken relative to the first vertex (a fan of triangles from it) rather
// than relative to the coordinate origin: bodies sit up to ~1e5 m from the origin
// while being ~1..100 m across, and the textbook shoelace sum about the origin would
// lose most of its significant digits to cancellation.
#include "core/polygon.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <utility>

namespace icedem {

namespace {

// Twice the signed area and the first moment (times 6) about `o`, by a fan from `o`.
struct FanSums {
  double area2 = 0.0;  // 2 * signed area
  Vec2 moment6;        // 6 * integral of (r - o) dA
};

FanSums fan_sums(std::span<const Vec2> poly) {
  FanSums s;
  const std::size_t n = poly.size();
  if (n < 3) return s;
  const Vec2 o = poly[0];
  Vec2 prev = poly[1] - o;
  for (std::size_t i = 2; i < n; ++i) {
    const Vec2 cur = poly[i] - o;
    const double c = cross(prev, cur);
    s.area2 += c;
    s.moment6 += (prev + cur) * c;
    prev = cur;
  }
  return s;
}

Vec2 vertex_mean(std::span<const Vec2> poly) {
  if (poly.empty()) return {};
  const Vec2 o = poly[0];
  Vec2 sum;
  for (const Vec2 p : poly) sum += p - o;
  return o + sum / static_cast<double>(poly.size());
}

}  // namespace

double polygon_area(std::span<const Vec2> poly) {
  return 0.5 * fan_sums(poly).area2;
}

Vec2 polygon_centroid(std::span<const Vec2> poly) {
  const FanSums s = fan_sums(poly);
  // Degenerate (zero-area) input breaks the precondition; answer something finite.
  if (s.area2 == 0.0 || !std::isfinite(s.area2)) return vertex_mean(poly);
  return poly[0] + s.moment6 / (3.0 * s.area2);
}

double polygon_polar_moment(std::span<const Vec2> poly, Vec2 about) {
  const std::size_t n = poly.size();
  if (n < 3) return 0.0;
  // Polar moment about the first vertex o, by the fan of triangles (o, p_i, p_i+1):
  // for a triangle with one corner at the origin and the others at u, v,
  // J = cross(u, v) (u.u + u.v + v.v) / 12.
  const Vec2 o = poly[0];
  double j_o = 0.0;
  double area2 = 0.0;
  Vec2 moment6;
  Vec2 prev = poly[1] - o;
  for (std::size_t i = 2; i < n; ++i) {
    const Vec2 cur = poly[i] - o;
    const double c = cross(prev, cur);
    j_o += c * (dot(prev, prev) + dot(prev, cur) + dot(cur, cur));
    area2 += c;
    moment6 += (prev + cur) * c;
    prev = cur;
  }
  j_o /= 12.0;
  if (area2 == 0.0) return 0.0;
  const double area = 0.5 * area2;
  const Vec2 c_rel = moment6 / (3.0 * area2);  // centroid relative to o
  // Parallel axis theorem, twice: about the centroid, then about `about`. Going through
  // the centroid keeps precision when `about` is far from the polygon.
  const double j_c = j_o - area * norm_squared(c_rel);
  const Vec2 d = (about - o) - c_rel;
  return j_c + area * norm_squared(d);
}

Aabb polygon_bounds(std::span<const Vec2> poly) {
  if (poly.empty()) return {};
  Aabb box{poly[0], poly[0]};
  for (const Vec2 p : poly) {
    box.lo.x = std::min(box.lo.x, p.x);
    box.lo.y = std::min(box.lo.y, p.y);
    box.hi.x = std::max(box.hi.x, p.x);
    box.hi.y = std::max(box.hi.y, p.y);
  }
  return box;
}

double polygon_mean_caliper_diameter(std::span<const Vec2> poly) {
  if (poly.empty()) return 0.0;
  const Vec2 c = polygon_centroid(poly);
  double sum = 0.0;
  for (const Vec2 p : poly) sum += norm(p - c);
  return 2.0 * sum / static_cast<double>(poly.size());
}

PolygonCheck check_convex_polygon(std::span<const Vec2> poly) {
  const std::size_t n = poly.size();
  if (n < 3) return {PolygonFault::kTooFewVertices};
  if (n > static_cast<std::size_t>(kMaxPolygonVertices)) return {PolygonFault::kTooManyVertices};
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(poly[i].x) || !std::isfinite(poly[i].y)) {
      return {PolygonFault::kNotFinite, i};
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t i1 = (i + 1) % n;
    if (poly[i] == poly[i1]) return {PolygonFault::kRepeatedVertex, i, i1};
  }

  const Aabb box = polygon_bounds(poly);
  const double size = std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
  const double tol = kConvexityTolerance * size * size;

  const double area2 = fan_sums(poly).area2;
  if (area2 < -2.0 * tol) return {PolygonFault::kClockwise};
  if (area2 <= 2.0 * tol) return {PolygonFault::kZeroArea};

  // Every turn must be to the left or (within tolerance) straight on; the outline must
  // not fold back on itself; and it must go around once only (a pentagram turns left
  // at every vertex but winds twice).
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 prev = poly[(i + n - 1) % n];
    const Vec2 next = poly[(i + 1) % n];
    const Vec2 e_in = poly[i] - prev;
    const Vec2 e_out = next - poly[i];
    const double turn = cross(e_in, e_out);
    const double along = dot(e_in, e_out);
    if (turn < -tol || (turn <= tol && along < 0.0)) return {PolygonFault::kNotConvex, i};
    turning += std::atan2(turn, along);
  }
  if (turning > 3.0 * std::numbers::pi) return {PolygonFault::kSelfIntersecting};
  return {};
}

Status validate_convex_polygon(std::span<const Vec2> poly, FieldRef field) {
  // Vertex indices in messages are 0-based, like the JSON arrays they come from.
  const std::size_t n = poly.size();
  const PolygonCheck c = check_convex_polygon(poly);
  auto fail = [&](std::string message) {
    return Status::InvalidArgument(std::move(message), field);
  };
  switch (c.fault) {
    case PolygonFault::kNone:
      return Status::Ok();
    case PolygonFault::kTooFewVertices:
      return fail("polygon has " + std::to_string(n) + " vertices; at least 3 are required");
    case PolygonFault::kTooManyVertices:
      return fail("polygon has " + std::to_string(n) + " vertices; at most " +
                  std::to_string(kMaxPolygonVertices) + " are allowed");
    case PolygonFault::kNotFinite:
      return fail("vertex " + std::to_string(c.vertex) + " is not finite");
    case PolygonFault::kRepeatedVertex:
      return fail("vertices " + std::to_string(c.vertex) + " and " + std::to_string(c.other) +
                  " coincide");
    case PolygonFault::kClockwise:
      return fail("polygon is clockwise; vertices must be counter-clockwise");
    case PolygonFault::kZeroArea:
      return fail("polygon has zero area (its vertices are collinear)");
    case PolygonFault::kNotConvex:
      return fail("polygon is not convex at vertex " + std::to_string(c.vertex));
    case PolygonFault::kSelfIntersecting:
      return fail("polygon is self-intersecting (its outline winds around more than once)");
  }
  return fail("polygon is invalid");
}

std::vector<Vec2> regular_polygon(Vec2 center, double radius, int n, double phase) {
  std::vector<Vec2> poly;
  if (n <= 0) return poly;
  poly.reserve(static_cast<std::size_t>(n));
  const double step = 2.0 * std::numbers::pi / static_cast<double>(n);
  for (int k = 0; k < n; ++k) {
    const double t = phase + step * static_cast<double>(k);
    poly.push_back({center.x + radius * std::cos(t), center.y + radius * std::sin(t)});
  }
  return poly;
}

std::vector<Vec2> circle_polygon(Vec2 center, double diameter, int n) {
  if (n < 3) return {};
  // Area of a regular n-gon of circumradius R is (n / 2) R^2 sin(2 pi / n); equate
  // it to pi D^2 / 4.
  const double nd = static_cast<double>(n);
  const double two_pi = 2.0 * std::numbers::pi;
  const double radius = 0.5 * diameter * std::sqrt(two_pi / (nd * std::sin(two_pi / nd)));
  return regular_polygon(center, radius, n);
}

std::vector<Vec2> rectangle_polygon(Vec2 lo, Vec2 hi) {
  return {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
}

std::vector<Vec2> centred_on_centroid(std::span<const Vec2> poly) {
  const Vec2 c = polygon_centroid(poly);
  std::vector<Vec2> out;
  out.reserve(poly.size());
  for (const Vec2 p : poly) out.push_back(p - c);
  return out;
}

}  // namespace icedem
