// Tests for core/clip.h: closed-form degenerate cases, and Boost.Geometry as the
// reference on random convex pairs.
#include "core/clip.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
// Boost.Geometry 1.74 by default snaps coordinates to an integer grid before
// intersecting ("rescaling", off by default in later versions), which alone moves the
// overlap area by ~1e-7 relative. The reference must be plain double precision.
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#include <boost/geometry.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "core/polygon.h"
#include "core/random.h"

namespace icedem {
namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint, false, false>;  // counter-clockwise, open
using BMulti = bg::model::multi_polygon<BPolygon>;

constexpr double kPi = std::numbers::pi;

using Poly = std::vector<Vec2>;

BPolygon ToBoost(const Poly& p) {
  BPolygon out;
  for (const Vec2 v : p) bg::append(out.outer(), BPoint(v.x, v.y));
  return out;
}

struct Reference {
  double area = 0.0;
  Vec2 centroid;
};

Reference BoostOverlap(const Poly& a, const Poly& b) {
  BMulti out;
  bg::intersection(ToBoost(a), ToBoost(b), out);
  Reference r;
  r.area = bg::area(out);
  if (r.area > 0.0) {
    BPoint c(0.0, 0.0);
    bg::centroid(out, c);
    r.centroid = {c.x(), c.y()};
  }
  return r;
}

// A second, independent reference: plain Sutherland-Hodgman in long double (64-bit
// mantissa on x86-64, 113 on aarch64), in absolute coordinates. About 2000 times more
// precise than double, it tells which of Boost and us is right when they differ.
long double ExtendedArea(const Poly& a, const Poly& b) {
  struct V {
    long double x, y;
  };
  std::vector<V> cur;
  for (const Vec2 v : a)
    cur.push_back({static_cast<long double>(v.x), static_cast<long double>(v.y)});
  for (std::size_t j = 0; j < b.size() && !cur.empty(); ++j) {
    const V o{static_cast<long double>(b[j].x), static_cast<long double>(b[j].y)};
    const Vec2 e = b[(j + 1) % b.size()];
    const V d{static_cast<long double>(e.x) - o.x, static_cast<long double>(e.y) - o.y};
    const auto side = [&](V p) { return d.x * (p.y - o.y) - d.y * (p.x - o.x); };
    std::vector<V> next;
    for (std::size_t k = 0; k < cur.size(); ++k) {
      const V p = cur[k];
      const V q = cur[(k + 1) % cur.size()];
      const long double sp = side(p);
      const long double sq = side(q);
      if (sp >= 0) next.push_back(p);
      if ((sp >= 0) != (sq >= 0)) {
        const long double t = sp / (sp - sq);
        next.push_back({p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t});
      }
    }
    cur = std::move(next);
  }
  long double area2 = 0;
  for (std::size_t k = 0; k + 2 < cur.size(); ++k) {
    const V p = cur[k + 1];
    const V q = cur[k + 2];
    area2 += (p.x - cur[0].x) * (q.y - cur[0].y) - (p.y - cur[0].y) * (q.x - cur[0].x);
  }
  return area2 / 2;
}

double SegmentDistance(Vec2 p, Vec2 s0, Vec2 s1) {
  const Vec2 d = s1 - s0;
  const double len2 = norm_squared(d);
  double t = len2 > 0.0 ? dot(p - s0, d) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return norm(p - (s0 + d * t));
}

double BoundaryDistance(Vec2 p, const Poly& poly) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    best = std::min(best, SegmentDistance(p, poly[i], poly[(i + 1) % poly.size()]));
  }
  return best;
}

double Size(const Poly& p) {
  const Aabb box = polygon_bounds(p);
  return std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
}

Poly Translated(const Poly& p, Vec2 t) {
  Poly out;
  for (const Vec2 v : p) out.push_back(v + t);
  return out;
}

// A random convex polygon: 3..16 sorted random angles on an ellipse of semi-axes
// `scale` and 0.3..1 times it, rotated, centred on `center`. Points on an ellipse are
// in strictly convex position; gaps under 0.01 rad are redrawn so no two vertices
// nearly coincide.
Poly RandomConvex(Rng& rng, Vec2 center, double scale, int min_n = 3, int max_n = 16) {
  for (;;) {
    const int n = min_n + static_cast<int>(rng.below(static_cast<uint64_t>(max_n - min_n + 1)));
    std::vector<double> t(static_cast<std::size_t>(n));
    for (double& x : t) x = rng.uniform(0.0, 2.0 * kPi);
    std::sort(t.begin(), t.end());
    bool ok = t.back() - t.front() < 2.0 * kPi - 0.01;
    for (std::size_t i = 1; i < t.size(); ++i) ok = ok && t[i] - t[i - 1] > 0.01;
    if (!ok) continue;
    const double rx = scale;
    const double ry = scale * rng.uniform(0.3, 1.0);
    const double phi = rng.uniform(0.0, 2.0 * kPi);
    const double cp = std::cos(phi);
    const double sp = std::sin(phi);
    Poly p;
    for (const double x : t)
      p.push_back(center + rotate({rx * std::cos(x), ry * std::sin(x)}, cp, sp));
    if (validate_convex_polygon(p).ok()) return p;
  }
}

// ----- closed-form cases ----------------------------------------------------------------

// Tolerance for exactly representable configurations: rounding of a few operations on
// coordinates of order 1.
constexpr double kTight = 1e-14;

TEST(Clip, PartialOverlapOfSquares) {
  const Poly a = rectangle_polygon({0, 0}, {2, 2});
  const Poly b = rectangle_polygon({1, 1}, {3, 3});
  const Overlap o = intersect_convex(a, b);
  EXPECT_NEAR(o.area, 1.0, kTight);
  EXPECT_NEAR(o.centroid.x, 1.5, kTight);
  EXPECT_NEAR(o.centroid.y, 1.5, kTight);
  ASSERT_EQ(o.crossings, 2);
  // Counter-clockwise round the overlap [1,2]^2: a's top edge runs into b's left edge at
  // (1, 2) (p1); b's bottom edge runs into a's right edge at (2, 1) (p2).
  EXPECT_NEAR(o.p1.x, 1.0, kTight);
  EXPECT_NEAR(o.p1.y, 2.0, kTight);
  EXPECT_NEAR(o.p2.x, 2.0, kTight);
  EXPECT_NEAR(o.p2.y, 1.0, kTight);
  // perp(p2 - p1) points from a towards b.
  EXPECT_GT(dot(perp(o.p2 - o.p1), Vec2{1, 1}), 0.0);

  // Swapping the arguments swaps the points.
  const Overlap r = intersect_convex(b, a);
  EXPECT_NEAR(r.area, 1.0, kTight);
  ASSERT_EQ(r.crossings, 2);
  EXPECT_NEAR(norm(r.p1 - o.p2), 0.0, kTight);
  EXPECT_NEAR(norm(r.p2 - o.p1), 0.0, kTight);
}

TEST(Clip, ChordAcrossABar) {
  // b is taller than a and cuts off its right half: the chord is b's left edge in a.
  const Poly a = rectangle_polygon({0, 0}, {2, 2});
  const Poly b = rectangle_polygon({1, -1}, {3, 3});
  const Overlap o = intersect_convex(a, b);
  EXPECT_NEAR(o.area, 2.0, kTight);
  EXPECT_NEAR(o.centroid.x, 1.5, kTight);
  EXPECT_NEAR(o.centroid.y, 1.0, kTight);
  ASSERT_EQ(o.crossings, 2);
  EXPECT_NEAR(norm(o.p1 - Vec2{1, 2}), 0.0, kTight);
  EXPECT_NEAR(norm(o.p2 - Vec2{1, 0}), 0.0, kTight);
}

TEST(Clip, DiamondPokingIntoSquare) {
  // A diamond centred at (4.5, 2), circumradius 1.5, whose left corner (3, 2) is in the
  // square [0,4]^2. Its edges cross x = 4 at y = 3 and y = 1.
  const Poly a = rectangle_polygon({0, 0}, {4, 4});
  const Poly b = {{6, 2}, {4.5, 3.5}, {3, 2}, {4.5, 0.5}};
  Overlap o;
  Vec2 out[8];
  const int n = intersect_convex_polygon(a, b, &o, out);
  EXPECT_EQ(n, 3);
  EXPECT_NEAR(o.area, 1.0, kTight);  // triangle (3,2), (4,1), (4,3)
  EXPECT_NEAR(o.centroid.x, 11.0 / 3.0, kTight);
  EXPECT_NEAR(o.centroid.y, 2.0, kTight);
  ASSERT_EQ(o.crossings, 2);
  EXPECT_NEAR(norm(o.p1 - Vec2{4, 3}), 0.0, kTight);
  EXPECT_NEAR(norm(o.p2 - Vec2{4, 1}), 0.0, kTight);
  EXPECT_NEAR(polygon_area(std::span<const Vec2>(out, static_cast<std::size_t>(n))), 1.0, kTight);
}

TEST(Clip, OutlinesCrossAtVertices) {
  // b's left edge line x = 1 passes exactly through the vertices (1, 0) and (1, 2) of
  // the diamond a, which is where the outlines cross: those vertices are the exit and
  // entry points themselves.
  const Poly a = {{1, 0}, {2, 1}, {1, 2}, {0, 1}};
  const Poly b = rectangle_polygon({1, -1}, {3, 3});
  for (const bool swap : {false, true}) {
    Overlap o;
    Vec2 out[8];
    const int n =
        swap ? intersect_convex_polygon(b, a, &o, out) : intersect_convex_polygon(a, b, &o, out);
    EXPECT_EQ(n, 3);
    EXPECT_NEAR(o.area, 1.0, kTight);
    EXPECT_NEAR(o.centroid.x, 4.0 / 3.0, kTight);
    EXPECT_NEAR(o.centroid.y, 1.0, kTight);
    ASSERT_EQ(o.crossings, 2);
    const Vec2 top{1, 2};
    const Vec2 bottom{1, 0};
    EXPECT_NEAR(norm(o.p1 - (swap ? bottom : top)), 0.0, kTight);
    EXPECT_NEAR(norm(o.p2 - (swap ? top : bottom)), 0.0, kTight);
  }
}

TEST(Clip, VertexOnAnEdgeWithinRounding) {
  // A triangle inside a rotated square, far from the origin, with its apex on an edge
  // of the square: the apex is on the edge line only to rounding, so it may land a hair
  // outside. The near-coincident exit and entry points are merged: no spurious pair of
  // crossings, and the area is the triangle's. Likewise a triangle outside touching the
  // edge with its tip gives no overlap.
  Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const double th = rng.uniform(0.0, 2.0 * kPi);
    const Vec2 far{rng.uniform(-1e5, 1e5), rng.uniform(-1e5, 1e5)};
    const Poly sq = regular_polygon(far, 10.0, 4, th);
    const Vec2 e0 = sq[1];
    const Vec2 e1 = sq[2];
    const Vec2 apex = e0 + (e1 - e0) * rng.uniform(0.2, 0.8);
    const Vec2 inward = (far - apex) / norm(far - apex);
    const Vec2 along = (e1 - e0) / norm(e1 - e0);
    const Poly inside = {apex, apex + inward * 5.0 + along * 2.0,
                         apex + inward * 5.0 - along * 2.0};
    ASSERT_TRUE(validate_convex_polygon(inside).ok());
    const double tri_area = polygon_area(inside);
    for (const bool swap : {false, true}) {
      const Overlap o = swap ? intersect_convex(inside, sq) : intersect_convex(sq, inside);
      EXPECT_NEAR(o.area, tri_area, 1e-9 * tri_area);
      EXPECT_EQ(o.crossings, 0) << i;
    }
    const Poly outside = {apex, apex - inward * 5.0 - along * 2.0,
                          apex - inward * 5.0 + along * 2.0};
    ASSERT_TRUE(validate_convex_polygon(outside).ok());
    for (const bool swap : {false, true}) {
      const Overlap o = swap ? intersect_convex(outside, sq) : intersect_convex(sq, outside);
      EXPECT_LE(o.area, 1e-9);  // ~ ulp(1e5) x 10 m at most
      EXPECT_EQ(o.crossings, 0) << i;
      EXPECT_FALSE(std::isnan(o.centroid.x) || std::isnan(o.centroid.y));
    }
  }
}

TEST(Clip, NoOverlap) {
  const Poly a = rectangle_polygon({0, 0}, {1, 1});
  // Boxes apart.
  Overlap o = intersect_convex(a, rectangle_polygon({2, 0}, {3, 1}));
  EXPECT_EQ(o.area, 0.0);
  EXPECT_EQ(o.crossings, 0);
  // Boxes overlap but the polygons do not: two triangles either side of a diagonal.
  const Poly t1 = {{0, 0}, {1, 0}, {0, 1}};
  const Poly t2 = {{1, 0.2}, {1, 1}, {0.2, 1}};
  o = intersect_convex(t1, t2);
  EXPECT_EQ(o.area, 0.0);
  EXPECT_EQ(o.crossings, 0);
  Vec2 out[6];
  EXPECT_EQ(intersect_convex_polygon(t1, t2, &o, out), 0);
}

TEST(Clip, TouchingEdges) {
  const Poly a = rectangle_polygon({0, 0}, {1, 1});
  for (const Poly& b : {rectangle_polygon({1, 0}, {2, 1}), rectangle_polygon({1, 0.5}, {2, 1.5}),
                        rectangle_polygon({-0.5, 1}, {0.5, 2})}) {
    for (const bool swap : {false, true}) {
      const Overlap o = swap ? intersect_convex(b, a) : intersect_convex(a, b);
      EXPECT_EQ(o.area, 0.0);
      EXPECT_EQ(o.crossings, 0);
      EXPECT_FALSE(std::isnan(o.centroid.x) || std::isnan(o.centroid.y));
    }
  }
  // Rotated and far from the origin: the touching is no longer exact in floating point,
  // so the area is only zero to rounding (relative to the size squared).
  const double c = std::cos(0.3);
  const double s = std::sin(0.3);
  const Vec2 far{7.3e4, -2.9e4};
  Poly ra;
  Poly rb;
  for (const Vec2 v : rectangle_polygon({0, 0}, {10, 10})) ra.push_back(far + rotate(v, c, s));
  for (const Vec2 v : rectangle_polygon({10, 0}, {20, 10})) rb.push_back(far + rotate(v, c, s));
  const Overlap o = intersect_convex(ra, rb);
  EXPECT_LE(o.area, 1e-9);  // 1e-11 relative to 10 m x 10 m, ~ ulp(7e4) x 10 m
  EXPECT_FALSE(std::isnan(o.area) || std::isnan(o.centroid.x) || std::isnan(o.p1.x));
}

TEST(Clip, SharedVertex) {
  const Poly a = rectangle_polygon({0, 0}, {1, 1});
  const Poly b = rectangle_polygon({1, 1}, {2, 2});
  EXPECT_EQ(intersect_convex(a, b).area, 0.0);
  EXPECT_EQ(intersect_convex(b, a).area, 0.0);
  // A vertex of b exactly on an edge of a, b outside.
  const Poly tip = {{0.5, 1}, {1.5, 2}, {-0.5, 2}};
  Overlap o = intersect_convex(a, tip);
  EXPECT_EQ(o.area, 0.0);
  EXPECT_EQ(o.crossings, 0);
  o = intersect_convex(tip, a);
  EXPECT_EQ(o.area, 0.0);
  EXPECT_EQ(o.crossings, 0);
}

TEST(Clip, CollinearOverlappingEdges) {
  const Poly a = rectangle_polygon({0, 0}, {2, 2});
  // Same bottom and top edge lines, half overlapping.
  for (const bool swap : {false, true}) {
    const Poly b = rectangle_polygon({1, 0}, {3, 2});
    const Overlap o = swap ? intersect_convex(b, a) : intersect_convex(a, b);
    EXPECT_NEAR(o.area, 2.0, kTight);
    EXPECT_NEAR(o.centroid.x, 1.5, kTight);
    EXPECT_NEAR(o.centroid.y, 1.0, kTight);
    EXPECT_EQ(o.crossings % 2, 0);
    if (o.crossings >= 2) {
      EXPECT_LE(BoundaryDistance(o.p1, a), kTight);
      EXPECT_LE(BoundaryDistance(o.p1, b), kTight);
      EXPECT_LE(BoundaryDistance(o.p2, a), kTight);
      EXPECT_LE(BoundaryDistance(o.p2, b), kTight);
    }
  }
  // Sharing only part of the bottom edge line.
  const Poly b = rectangle_polygon({1, 0}, {3, 1});
  const Overlap o = intersect_convex(a, b);
  EXPECT_NEAR(o.area, 1.0, kTight);
  EXPECT_NEAR(o.centroid.x, 1.5, kTight);
  EXPECT_NEAR(o.centroid.y, 0.5, kTight);
}

TEST(Clip, Containment) {
  const Poly big = regular_polygon({3, -2}, 10.0, 64);
  const Poly small = regular_polygon({4, -1}, 2.0, 7, 0.4);
  const double small_area = polygon_area(small);
  const Vec2 small_c = polygon_centroid(small);
  for (const bool swap : {false, true}) {
    const Overlap o = swap ? intersect_convex(small, big) : intersect_convex(big, small);
    EXPECT_NEAR(o.area, small_area, 1e-13 * small_area);
    EXPECT_NEAR(norm(o.centroid - small_c), 0.0, 1e-13 * 10.0);
    EXPECT_EQ(o.crossings, 0);
  }
  // Contained but sharing two edges (a corner of the big square).
  const Poly sq = rectangle_polygon({0, 0}, {2, 2});
  const Poly corner = rectangle_polygon({0, 0}, {1, 1});
  for (const bool swap : {false, true}) {
    const Overlap o = swap ? intersect_convex(corner, sq) : intersect_convex(sq, corner);
    EXPECT_NEAR(o.area, 1.0, kTight);
    EXPECT_NEAR(norm(o.centroid - Vec2{0.5, 0.5}), 0.0, kTight);
  }
}

TEST(Clip, IdenticalPolygons) {
  Rng rng(7);
  for (int i = 0; i < 50; ++i) {
    const Vec2 center{rng.uniform(-1e5, 1e5), rng.uniform(-1e5, 1e5)};
    const Poly p = RandomConvex(rng, center, rng.log_uniform(0.5, 50.0));
    const double area = polygon_area(p);
    const Overlap o = intersect_convex(p, p);
    EXPECT_NEAR(o.area, area, 1e-12 * area);
    EXPECT_NEAR(norm(o.centroid - polygon_centroid(p)), 0.0, 1e-12 * Size(p) + 1e-10);
    EXPECT_EQ(o.crossings, 0);
  }
}

TEST(Clip, TinyOverlapFarFromOrigin) {
  // Two 10 m squares at 1e5 m whose overlap is a 1e-7 m x 9.5 m sliver (~1e-6 m^2).
  const Vec2 lo{1.0e5, 5.0e4};
  const Poly a = rectangle_polygon(lo, lo + Vec2{10, 10});
  const Poly b = rectangle_polygon(lo + Vec2{10.0 - 1e-7, 0.5}, lo + Vec2{20, 10.5});
  // The exact overlap of the stored doubles (these subtractions are exact).
  const double w = a[1].x - b[0].x;
  const double h = a[2].y - b[0].y;
  const Overlap o = intersect_convex(a, b);
  EXPECT_NEAR(o.area, w * h, 1e-9 * w * h);
  EXPECT_NEAR(o.centroid.x, b[0].x + 0.5 * w, 1e-9 * 10.0);
  EXPECT_NEAR(o.centroid.y, b[0].y + 0.5 * h, 1e-9 * 10.0);
  EXPECT_EQ(o.crossings, 2);
}

TEST(Clip, RejectsBadSizesWithoutCrashing) {
  const Poly two = {{0, 0}, {1, 1}};
  const Poly sq = rectangle_polygon({0, 0}, {1, 1});
  EXPECT_EQ(intersect_convex(two, sq).area, 0.0);
  EXPECT_EQ(intersect_convex(sq, two).area, 0.0);
  const Poly too_many = regular_polygon({0, 0}, 1.0, kMaxPolygonVertices + 1);
  EXPECT_EQ(intersect_convex(too_many, sq).area, 0.0);
}

TEST(Clip, LargestPolygonsFitTheBuffers) {
  const Poly a = regular_polygon({0, 0}, 1.0, kMaxPolygonVertices);
  const Poly b = regular_polygon({0, 0}, 1.0, kMaxPolygonVertices, kPi / kMaxPolygonVertices);
  std::vector<Vec2> out(a.size() + b.size());
  Overlap o;
  const int n = intersect_convex_polygon(a, b, &o, out);
  EXPECT_EQ(n, 2 * kMaxPolygonVertices);
  EXPECT_EQ(o.crossings, 2 * kMaxPolygonVertices);
  const Reference ref = BoostOverlap(a, b);
  EXPECT_NEAR(o.area, ref.area, 1e-12 * ref.area);
}

// ----- against Boost.Geometry on random pairs ---------------------------------------------

struct Stats {
  int pairs = 0;
  int overlapping = 0;
  int partial = 0;
  double worst_area_rel = 0.0;      // |dA| / A_overlap
  double worst_area_rel_min = 0.0;  // |dA| / min(A_a, A_b)
  double worst_centroid_rel = 0.0;  // |dc| / max(size)
  double worst_crossing_rel = 0.0;  // distance of p1, p2 to either outline / max(size)
  double worst_ext_rel = 0.0;       // |A - A_long_double| / A_overlap
};

// Relative agreement required with Boost.Geometry. Both are double-precision
// computations of the same overlap; 1e-9 leaves room for the conditioning of thin
// slivers while catching any real error (a misplaced vertex is an O(1) error).
constexpr double kAgree = 1e-9;
constexpr double kExtAgree = 1e-11;

void CheckPair(const Poly& a, const Poly& b, Stats* st) {
  ++st->pairs;
  const Reference ref = BoostOverlap(a, b);
  Overlap o;
  std::vector<Vec2> out(a.size() + b.size());
  const int n = intersect_convex_polygon(a, b, &o, out);
  const double size = std::max(Size(a), Size(b));
  const double min_area = std::min(polygon_area(a), polygon_area(b));

  ASSERT_FALSE(std::isnan(o.area) || std::isnan(o.centroid.x) || std::isnan(o.centroid.y));
  const double da = std::abs(o.area - ref.area);
  st->worst_area_rel_min = std::max(st->worst_area_rel_min, da / min_area);
  // Slivers below 1e-6 of the smaller polygon are compared relative to that polygon's
  // area: their own area is known only to the rounding of the polygons' coordinates.
  const double area_scale = std::max(ref.area, 1e-6 * min_area);
  ASSERT_LE(da, kAgree * area_scale) << "area " << o.area << " vs " << ref.area;
  if (ref.area > 0.0) st->worst_area_rel = std::max(st->worst_area_rel, da / ref.area);
  if (std::numeric_limits<long double>::digits >= 64) {
    // Against the extended-precision reference we must do much better than against
    // Boost: 1e-11 of the overlap area (measured worst ~3e-13).
    const double ext = static_cast<double>(ExtendedArea(a, b));
    const double de = std::abs(o.area - ext);
    ASSERT_LE(de, kExtAgree * std::max(ext, 1e-6 * min_area)) << "area vs long double " << ext;
    if (ext > 0.0) st->worst_ext_rel = std::max(st->worst_ext_rel, de / ext);
  }
  if (ref.area <= 0.0) {
    EXPECT_EQ(o.crossings, 0);
    return;
  }
  ++st->overlapping;
  EXPECT_GE(n, 3);
  EXPECT_NEAR(polygon_area(std::span<const Vec2>(out.data(), static_cast<std::size_t>(n))), o.area,
              kAgree * area_scale);
  if (ref.area > 1e-6 * min_area) {
    const double dc = norm(o.centroid - ref.centroid);
    st->worst_centroid_rel = std::max(st->worst_centroid_rel, dc / size);
    ASSERT_LE(dc, kAgree * size) << "centroid";
  }
  EXPECT_EQ(o.crossings % 2, 0);
  if (ref.area < (1.0 - 1e-6) * min_area) {
    // Neither contains the other: the outlines must cross.
    ++st->partial;
    EXPECT_GE(o.crossings, 2);
  }
  if (o.crossings >= 2) {
    for (const Vec2 p : {o.p1, o.p2}) {
      const double d = std::max(BoundaryDistance(p, a), BoundaryDistance(p, b));
      st->worst_crossing_rel = std::max(st->worst_crossing_rel, d / size);
      EXPECT_LE(d, kAgree * size) << "crossing point off an outline";
    }
  }
  if (o.crossings == 2 && ref.area > 1e-6 * min_area) {
    // Swapping the arguments gives the same overlap and swaps p1 and p2.
    const Overlap r = intersect_convex(b, a);
    EXPECT_NEAR(r.area, o.area, kAgree * area_scale);
    ASSERT_EQ(r.crossings, 2);
    EXPECT_LE(norm(r.p1 - o.p2), kAgree * size);
    EXPECT_LE(norm(r.p2 - o.p1), kAgree * size);
  }
}

void Report(const char* name, const Stats& st) {
  std::printf(
      "[%s] %d pairs (%d overlapping, %d partial): worst |dA|/A %.3g, |dA|/min(Aa,Ab) %.3g, "
      "|dc|/size %.3g, crossing off outline/size %.3g; vs long double |dA|/A %.3g\n",
      name, st.pairs, st.overlapping, st.partial, st.worst_area_rel, st.worst_area_rel_min,
      st.worst_centroid_rel, st.worst_crossing_rel, st.worst_ext_rel);
}

TEST(ClipRandom, AgreesWithBoostGeometry) {
  Rng rng(20240611);
  Stats st;
  for (int i = 0; i < 20000; ++i) {
    const double sa = rng.log_uniform(0.5, 50.0);
    const double sb = sa * rng.log_uniform(0.3, 3.0);
    const Vec2 ca{rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3)};
    const double ang = rng.uniform(0.0, 2.0 * kPi);
    const double dist = rng.uniform(0.0, 0.9) * (sa + sb);
    const Vec2 cb = ca + Vec2{std::cos(ang), std::sin(ang)} * dist;
    const Poly a = RandomConvex(rng, ca, sa);
    const Poly b = RandomConvex(rng, cb, sb);
    CheckPair(a, b, &st);
    if (HasFatalFailure()) return;
  }
  Report("random 3..16-gons", st);
  EXPECT_GE(st.partial, 10000);  // the sample really exercises partial overlaps
}

TEST(ClipRandom, FloesAgainstStructure) {
  // 8-gon floes against a 64-gon circular structure, both argument orders.
  Rng rng(99);
  Stats st;
  const Poly structure = circle_polygon({250.0, -40.0}, 60.0, 64);
  for (int i = 0; i < 3000; ++i) {
    const double sf = rng.log_uniform(1.0, 20.0);
    const double ang = rng.uniform(0.0, 2.0 * kPi);
    const double dist = 30.0 + rng.uniform(-1.2, 1.0) * sf;
    const Poly floe =
        RandomConvex(rng, Vec2{250.0, -40.0} + Vec2{std::cos(ang), std::sin(ang)} * dist, sf, 8, 8);
    CheckPair(floe, structure, &st);
    CheckPair(structure, floe, &st);
    if (HasFatalFailure()) return;
  }
  Report("8-gon vs 64-gon", st);
}

TEST(ClipRandom, FarFromOriginMatchesNearOrigin) {
  // Coordinates on a 2^-20 m grid, so translating by multiples of 2^16 m is exact and
  // the far problem is exactly the near one moved: the answers must agree to the
  // rounding of the final coordinates (ulp(1e5) = 1.5e-11 m), and the near ones with
  // Boost.
  Rng rng(5);
  const Vec2 shift{65536.0, -65536.0 / 2.0};
  const auto quantise = [](Poly p) {
    for (Vec2& v : p)
      v = {std::ldexp(std::round(std::ldexp(v.x, 20)), -20),
           std::ldexp(std::round(std::ldexp(v.y, 20)), -20)};
    return p;
  };
  int compared = 0;
  for (int i = 0; i < 2000; ++i) {
    const double sa = rng.log_uniform(0.5, 50.0);
    const double sb = sa * rng.log_uniform(0.3, 3.0);
    const Vec2 ca{rng.uniform(-10, 10), rng.uniform(-10, 10)};
    const double ang = rng.uniform(0.0, 2.0 * kPi);
    const Vec2 cb = ca + Vec2{std::cos(ang), std::sin(ang)} * (rng.uniform(0.0, 1.0) * (sa + sb));
    const Poly a = quantise(RandomConvex(rng, ca, sa));
    const Poly b = quantise(RandomConvex(rng, cb, sb));
    if (!validate_convex_polygon(a).ok() || !validate_convex_polygon(b).ok()) continue;
    const Overlap near = intersect_convex(a, b);
    const Overlap far = intersect_convex(Translated(a, shift), Translated(b, shift));
    const double size = std::max(Size(a), Size(b));
    EXPECT_NEAR(far.area, near.area, 1e-13 * near.area);  // same local problem
    EXPECT_EQ(far.crossings, near.crossings);
    if (near.area > 0.0) {
      EXPECT_LE(norm(far.centroid - shift - near.centroid), 1e-10);  // ~ulps of 6.5e4
      const Reference ref = BoostOverlap(a, b);
      EXPECT_NEAR(far.area, ref.area, kAgree * std::max(ref.area, 1e-6 * size * size));
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
}

// ----- the engine's overloads (boxes, body frames) -------------------------------------

// A body as the engine keeps it: an outline about its own origin, and a pose.
struct FramedBody {
  Poly local;
  Poly world;
  Aabb box;
  PolygonFrame frame;
  std::vector<double> nx, ny, offset, inverse_length;  // one element of padding each
};

// World vertices computed the way World::place_body does it (p + rotate(l)).
FramedBody Frame(const Poly& local, Vec2 origin, double yaw) {
  FramedBody f;
  f.local = local;
  const double cs = std::cos(yaw), sn = std::sin(yaw);
  for (const Vec2 l : local) f.world.push_back(origin + rotate(l, cs, sn));
  f.box = polygon_bounds(f.world);
  const std::size_t n = local.size();
  for (auto* v : {&f.nx, &f.ny, &f.offset, &f.inverse_length}) v->assign(n + 1, 0.0);
  f.frame.origin = origin;
  f.frame.cos_yaw = cs;
  f.frame.sin_yaw = sn;
  for (const Vec2 l : local) f.frame.radius = std::max(f.frame.radius, norm(l));
  f.frame.max_inverse_length = polygon_frame_edges(local, f.nx.data(), f.ny.data(), f.offset.data(),
                                                   f.inverse_length.data());
  f.frame.corner_factor = polygon_corner_factor(local);
  f.frame.normal_x = f.nx.data();
  f.frame.normal_y = f.ny.data();
  f.frame.offset = f.offset.data();
  f.frame.inverse_length = f.inverse_length.data();
  return f;
}

bool SameBits(double x, double y) {
  return std::bit_cast<uint64_t>(x) == std::bit_cast<uint64_t>(y);
}

// The overloads promise the plain clipper's result bit for bit: they only skip work
// whose outcome is known.
void ExpectSameBits(const Overlap& want, const Overlap& got) {
  EXPECT_TRUE(SameBits(want.area, got.area)) << want.area << " vs " << got.area;
  EXPECT_TRUE(SameBits(want.centroid.x, got.centroid.x) &&
              SameBits(want.centroid.y, got.centroid.y));
  EXPECT_EQ(want.crossings, got.crossings);
  EXPECT_TRUE(SameBits(want.p1.x, got.p1.x) && SameBits(want.p1.y, got.p1.y));
  EXPECT_TRUE(SameBits(want.p2.x, got.p2.x) && SameBits(want.p2.y, got.p2.y));
}

// polygon_corner_factor against the interior angles from atan2: 2.02 over the least
// sin(theta / 2), and 0 when a corner is too sharp to tell (below the allowance of 1e-7).
TEST(ClipOverloads, CornerFactorIsTheSharpestCornersHalfAngle) {
  const auto expected = [](const Poly& p) {
    double least = 1.0;
    const std::size_t n = p.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 in = p[k] - p[(k + n - 1) % n], out = p[(k + 1) % n] - p[k];
      const double turn = std::atan2(cross(in, out), dot(in, out));
      least = std::min(least, std::sin(0.5 * (kPi - turn)));
    }
    return 2.02 / least;
  };
  const Poly square{{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}, {0.0, 2.0}};
  EXPECT_NEAR(polygon_corner_factor(square), 2.02 / std::sqrt(0.5), 1e-5);
  Rng rng(31);
  for (int i = 0; i < 1000; ++i) {
    const Poly p = RandomConvex(rng, {rng.uniform(-1e3, 1e3), 0.0}, rng.log_uniform(0.1, 100.0));
    const double want = expected(p);
    EXPECT_GE(polygon_corner_factor(p), want);  // never below: the allowance is added
    // The allowance of 1e-7 on sin(theta / 2) adds about 5e-8 want^2.
    EXPECT_NEAR(polygon_corner_factor(p), want, 1e-6 * want * want);
  }
  // A needle: its tip's half angle 1e-4 rad, then 1e-8 rad (below the allowance).
  for (const double half : {1e-4, 1e-8}) {
    const Poly needle{{0.0, 0.0}, {1.0, -std::tan(half)}, {1.0, std::tan(half)}};
    EXPECT_NEAR(polygon_corner_factor(needle), half > 1e-7 ? 2.02 / (std::sin(half) - 1e-7) : 0.0,
                1e-6 * polygon_corner_factor(needle));
  }
}

TEST(ClipOverloads, BoxesAndFramesGiveThePlainResultBitForBit) {
  Rng rng(77);
  int overlapping = 0, skipped_by_boxes = 0;
  for (int i = 0; i < 20000; ++i) {
    // Floe-like and structure-like outlines, poses from near the origin to 1e5 m out,
    // a few with very short edges (the frame test must then fall back).
    const bool structure = rng.below(8) == 0;
    const double sa = rng.log_uniform(0.5, 50.0);
    const double sb = sa * rng.log_uniform(0.3, 3.0);
    const Poly la = RandomConvex(rng, {0.0, 0.0}, sa, 3, 16);
    const Poly lb = structure ? circle_polygon({0.0, 0.0}, sb, 64)
                              : RandomConvex(rng, {rng.uniform(-0.1, 0.1) * sb, 0.0}, sb, 3, 16);
    const double far = rng.below(4) == 0 ? 1e5 : 1e3;
    const Vec2 ca{rng.uniform(-far, far), rng.uniform(-far, far)};
    const double ang = rng.uniform(0.0, 2.0 * kPi);
    const Vec2 cb = ca + Vec2{std::cos(ang), std::sin(ang)} * (rng.uniform(0.0, 1.1) * (sa + sb));
    const FramedBody a = Frame(la, ca, rng.uniform(-4.0 * kPi, 4.0 * kPi));
    const FramedBody b = Frame(lb, cb, rng.uniform(-4.0 * kPi, 4.0 * kPi));
    for (const bool swap : {false, true}) {
      const FramedBody& p = swap ? b : a;
      const FramedBody& q = swap ? a : b;
      const Overlap plain = intersect_convex(p.world, q.world);
      ExpectSameBits(plain, intersect_convex(p.world, q.world, p.box, q.box));
      ExpectSameBits(plain, intersect_convex(p.world, q.world, p.box, q.box, p.frame, q.frame));
      overlapping += plain.area > 0.0 ? 1 : 0;
      skipped_by_boxes += p.box.overlaps(q.box) ? 0 : 1;
      if (HasFailure()) return;
    }
  }
  EXPECT_GT(overlapping, 20000);  // most pairs overlap: the clipping itself is compared
  EXPECT_GT(skipped_by_boxes, 100);
}

TEST(ClipOverloads, TouchingAndNearlyTouchingFramedBodies) {
  // Squares side by side, the gap swept through zero in steps of an ulp or so: the
  // frame test's margins must never skip an edge line that cuts.
  const Poly square{{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}};
  for (const double x0 : {0.0, 3.0e4}) {
    for (int k = -40; k <= 40; ++k) {
      const double gap = k * 1e-12 * (1.0 + x0);
      const FramedBody a = Frame(square, {x0, 0.0}, 0.0);
      const FramedBody b = Frame(square, {x0 + 2.0 + gap, 0.3}, 1e-13 * k);
      const Overlap plain = intersect_convex(a.world, b.world);
      ExpectSameBits(plain, intersect_convex(a.world, b.world, a.box, b.box, a.frame, b.frame));
      ExpectSameBits(intersect_convex(b.world, a.world),
                     intersect_convex(b.world, a.world, b.box, a.box, b.frame, a.frame));
      if (HasFailure()) return;
    }
  }
}

// b, given by its outline lb about its origin and its yaw, placed so that its support
// along -u is `gap` beyond the support along u of a (whose origin is its centre), and
// with `face` moved sideways so that the two supporting vertices face each other (a
// negative gap is then an overlap).
FramedBody PlacedBeyond(const FramedBody& a, const Poly& lb, double yaw_b, Vec2 u, double gap,
                        bool face) {
  const Vec2 ca = a.frame.origin;
  const FramedBody b0 = Frame(lb, ca, yaw_b);
  const Vec2 w = perp(u);
  double a_max = -HUGE_VAL, b_min = HUGE_VAL, side = 0.0, b_side = 0.0;
  for (const Vec2 v : a.world) {
    if (dot(v - ca, u) > a_max) a_max = dot(v - ca, u), side = dot(v - ca, w);
  }
  for (const Vec2 v : b0.world) {
    if (dot(v - ca, u) < b_min) b_min = dot(v - ca, u), b_side = dot(v - ca, w);
  }
  const double sideways = face ? side - b_side : 0.0;
  return Frame(lb, ca + u * (a_max - b_min + gap) + w * sideways, yaw_b);
}

// The framed clipper against the plain one, both argument orders, with and without the
// hint that skips the separating-line test (it changes no bit either), and twice with a
// memory as World keeps one (the second call tries first the line that the first found,
// of either polygon); counts the outcomes.
void ExpectFramedSameBits(const FramedBody& a, const FramedBody& b, int* apart, int* touching) {
  for (const bool swap : {false, true}) {
    const FramedBody& p = swap ? b : a;
    const FramedBody& q = swap ? a : b;
    const Overlap plain = intersect_convex(p.world, q.world);
    ExpectSameBits(plain, intersect_convex(p.world, q.world, p.box, q.box, p.frame, q.frame));
    ExpectSameBits(plain, intersect_convex(p.world, q.world, p.box, q.box, p.frame, q.frame, true));
    uint8_t memory = 0;
    for (int call = 0; call < 2; ++call) {
      ExpectSameBits(plain, intersect_convex(p.world, q.world, p.box, q.box, p.frame, q.frame,
                                             false, &memory));
    }
    ++*(plain.area > 0.0 ? touching : apart);
  }
}

// Places b beyond a at random: a's centre uniform in [-far, far]^2, a direction, both
// yaws, and a gap of either sign of size * 10^U(min_decade, -1) (overlapping for a
// negative one), then expects the framed result to be the plain one bit for bit.
void ExpectRandomPlacementSameBits(Rng& rng, const Poly& la, const Poly& lb, double size,
                                   double far, double min_decade, int* apart, int* touching) {
  const Vec2 ca{rng.uniform(-far, far), rng.uniform(-far, far)};
  const double ang = rng.uniform(0.0, 2.0 * kPi);
  const Vec2 u{std::cos(ang), std::sin(ang)};
  const double yaw_a = rng.uniform(-4.0 * kPi, 4.0 * kPi);
  const double yaw_b = rng.uniform(-4.0 * kPi, 4.0 * kPi);
  const FramedBody a = Frame(la, ca, yaw_a);
  const double gap =
      (rng.below(2) == 0 ? 1.0 : -1.0) * size * std::pow(10.0, rng.uniform(min_decade, -1.0));
  const FramedBody b = PlacedBeyond(a, lb, yaw_b, u, gap, rng.below(2) == 0);
  ExpectFramedSameBits(a, b, apart, touching);
}

// A pair of outlines to place (in their own frames), the size their gap scales with and
// how far out a's centre may be.
struct Neighbours {
  Poly a, b;
  double size = 0.0, far = 0.0;
};
struct Outcomes {
  int apart = 0, touching = 0;
};

// 20000 trials of ExpectRandomPlacementSameBits on the pairs `draw(rng)` gives (nothing:
// the trial is skipped), gaps down to 10^min_decade of the size; stops at the first
// failure.
template <class Draw>
Outcomes PlaceNeighbours(uint64_t seed, double min_decade, Draw draw) {
  Rng rng(seed);
  Outcomes n;
  for (int i = 0; i < 20000; ++i) {
    const std::optional<Neighbours> p = draw(rng);
    if (!p) continue;
    ExpectRandomPlacementSameBits(rng, p->a, p->b, p->size, p->far, min_decade, &n.apart,
                                  &n.touching);
    if (::testing::Test::HasFailure()) break;
  }
  return n;
}

TEST(ClipOverloads, NeighboursALittleApartGiveThePlainResultBitForBit) {
  // The separating-line shortcut of the framed clipper: pairs placed a signed gap apart
  // along a random direction (the gap from 1e-14 of the size, within rounding, to a
  // tenth of it, and overlaps of the same depths), near the origin and 1e5 m out, both
  // argument orders: the framed result must be the plain one bit for bit, separated
  // (zero) or not.
  const Outcomes n = PlaceNeighbours(1515, -14.0, [](Rng& rng) -> std::optional<Neighbours> {
    const double sa = rng.log_uniform(0.5, 50.0);
    const double sb = sa * rng.log_uniform(0.3, 3.0);
    Poly la = RandomConvex(rng, {0.0, 0.0}, sa, 3, 16);
    Poly lb = rng.below(8) == 0 ? circle_polygon({0.0, 0.0}, sb, 64)
                                : RandomConvex(rng, {0.0, 0.0}, sb, 3, 16);
    const double far = rng.below(4) == 0 ? 1e5 : 1e3;
    return Neighbours{std::move(la), std::move(lb), std::max(sa, sb), far};
  });
  if (HasFailure()) return;
  // Both outcomes are well represented: half the gaps are positive, and half the
  // negative ones face a vertex of b to one of a.
  EXPECT_GT(n.apart, 20000);
  EXPECT_GT(n.touching, 8000);
}

// The framed clipper with a separating-edge memory, as World keeps one per pair: each
// value it may hold (none, every edge of q, "no edge of q", one past q's edges as
// another pair's memory would be), each followed by a second call with what the first
// left, with and without the contact hint: every result is the plain one bit for bit.
// Counts the pairs apart with boxes that meet (`boxed_apart`), those whose first call
// from an empty memory left one set (`set`) and, of those, to an edge of q (`edges`).
// An edge of p is remembered as 129 + its index (clip.h): those are tried too, with one
// past p's edges; `p_edges` counts the memories left at an edge of p.
void ExpectRememberedEdgeSameBits(const FramedBody& p, const FramedBody& q, int* boxed_apart,
                                  int* set, int* edges, int* p_edges) {
  const Overlap plain = intersect_convex(p.world, q.world);
  const int nq = static_cast<int>(q.world.size());
  const int np = static_cast<int>(p.world.size());
  std::vector<int> values{0, 255, nq + 1, 129 + np};
  for (int j = 1; j <= nq; ++j) values.push_back(j);
  for (int j = 0; j < np; ++j) values.push_back(129 + j);
  for (const bool hint : {false, true}) {
    for (const int value : values) {
      uint8_t memory = static_cast<uint8_t>(value);
      for (int call = 0; call < 2; ++call) {
        ExpectSameBits(plain, intersect_convex(p.world, q.world, p.box, q.box, p.frame, q.frame,
                                               hint, &memory));
        if (!hint && value == 0 && call == 0 && plain.area == 0.0 && p.box.overlaps(q.box)) {
          ++*boxed_apart;
          *set += memory != 0 ? 1 : 0;
          *edges += memory >= 1 && memory <= nq ? 1 : 0;
          *p_edges += memory >= 129 && memory < 129 + np ? 1 : 0;
        }
      }
    }
  }
}

// Two outlines about the origin for the memory tests: a of size 0.5 to 500 m, a sliver
// (flattened 10 to 1000 times) one time in four, and b 0.3 to 3 times its size, a
// 64-gon one time in eight.
struct TwoOutlines {
  Poly la, lb;
  double sa, sb;
};
TwoOutlines SliverOrPolygonBeside64Gon(Rng& rng) {
  const double sa = rng.log_uniform(0.5, 500.0);
  const double sb = sa * rng.log_uniform(0.3, 3.0);
  Poly la = RandomConvex(rng, {0.0, 0.0}, sa, 3, 16);
  if (rng.below(4) == 0) {
    // One factor for the whole outline: a factor per vertex (as this once drew) made
    // outlines that are not convex.
    const double squash = std::pow(10.0, rng.uniform(-3.0, -1.0));
    for (Vec2& v : la) v.y *= squash;
  }
  Poly lb = rng.below(8) == 0 ? circle_polygon({0.0, 0.0}, sb, 64)
                              : RandomConvex(rng, {0.0, 0.0}, sb, 3, 16);
  return {std::move(la), std::move(lb), sa, sb};
}

TEST(ClipOverloads, RememberedSeparatingEdgeGivesThePlainResultBitForBit) {
  // Neighbours a signed gap apart as in the tests above (slivers and 64-gons among
  // them), both argument orders, every memory value: a remembered line is only a line
  // to try first, so no value may change a bit.
  Rng rng(2115);
  int apart = 0, touching = 0, boxed_apart = 0, set = 0, edges = 0, p_edges = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto [la, lb, sa, sb] = SliverOrPolygonBeside64Gon(rng);
    const double far = rng.below(4) == 0 ? 1e5 : 1e3;
    const Vec2 ca{rng.uniform(-far, far), rng.uniform(-far, far)};
    const double ang = rng.uniform(0.0, 2.0 * kPi);
    const Vec2 u{std::cos(ang), std::sin(ang)};
    const FramedBody a = Frame(la, ca, rng.uniform(-4.0 * kPi, 4.0 * kPi));
    const double size = std::max(sa, sb);
    const double gap =
        (rng.below(2) == 0 ? 1.0 : -1.0) * size * std::pow(10.0, rng.uniform(-15.0, -1.0));
    const FramedBody b =
        PlacedBeyond(a, lb, rng.uniform(-4.0 * kPi, 4.0 * kPi), u, gap, rng.below(2) == 0);
    for (const bool swap : {false, true}) {
      const FramedBody& p = swap ? b : a;
      const FramedBody& q = swap ? a : b;
      ExpectRememberedEdgeSameBits(p, q, &boxed_apart, &set, &edges, &p_edges);
      ++*(intersect_convex(p.world, q.world).area > 0.0 ? &touching : &apart);
      if (HasFailure()) return;
    }
  }
  EXPECT_GT(apart, 2000);
  EXPECT_GT(touching, 1000);
  // Every pair apart whose boxes meet leaves its memory set, by the shortcut or by the
  // search after the clipping, to an edge of q, of p or to "no edge"; most to an edge of
  // q, many of the others to one of p. The rest are apart by less than the margins: the
  // gaps are log-uniform from 1e-15 to 0.1 of the size, the margins about 1e-10 of it,
  // so about 5 in 14 are not proved.
  EXPECT_EQ(set, boxed_apart);
  EXPECT_GT(edges, boxed_apart / 2);
  EXPECT_GT(p_edges, boxed_apart / 10);
  EXPECT_GT(edges + p_edges, boxed_apart * 6 / 10);
}

TEST(ClipOverloads, RememberedSeparatingEdgeAlongAPathThroughContact) {
  // One memory kept along a path, as World keeps it from step to step: b approaches a,
  // overlaps it, turns and leaves again in steps from 1e-12 of the size to a tenth, so
  // that the remembered line goes stale, is forgotten and found again. Every call gives
  // the plain result bit for bit.
  Rng rng(2116);
  int apart = 0, touching = 0;
  for (int path = 0; path < 200; ++path) {
    const double s = rng.log_uniform(1.0, 100.0);
    const Poly la = RandomConvex(rng, {0.0, 0.0}, s, 3, 12);
    const Poly lb = RandomConvex(rng, {0.0, 0.0}, s * rng.log_uniform(0.5, 2.0), 3, 12);
    const double far = rng.below(2) == 0 ? 1e5 : 1e2;
    const FramedBody a =
        Frame(la, {rng.uniform(-far, far), rng.uniform(-far, far)}, rng.uniform(-kPi, kPi));
    const double ang = rng.uniform(0.0, 2.0 * kPi);
    const Vec2 u{std::cos(ang), std::sin(ang)};
    const double yaw0 = rng.uniform(-kPi, kPi);
    const double step = s * std::pow(10.0, rng.uniform(-12.0, -1.0));
    uint8_t forward = 0, backward = 0;  // the memories of (a, b) and of (b, a)
    for (int k = -40; k <= 40; ++k) {
      // The gap goes from 20 steps to -20 steps and back.
      const double gap = step * (std::abs(k) - 20.0);
      const FramedBody b = PlacedBeyond(a, lb, yaw0 + 1e-3 * k, u, gap, path % 2 == 0);
      const Overlap plain = intersect_convex(a.world, b.world);
      const bool hint = plain.area > 0.0 && k % 3 == 0;  // a hint that is sometimes right
      ExpectSameBits(plain, intersect_convex(a.world, b.world, a.box, b.box, a.frame, b.frame, hint,
                                             &forward));
      ExpectSameBits(
          intersect_convex(b.world, a.world),
          intersect_convex(b.world, a.world, b.box, a.box, b.frame, a.frame, false, &backward));
      ++*(plain.area > 0.0 ? &touching : &apart);
      if (HasFailure()) return;
    }
  }
  EXPECT_GT(apart, 8000);
  EXPECT_GT(touching, 3000);
}

// The slack of a pair proved apart (SeparationSlack): p and q placed a gap apart, the
// slack of their first call, then moves of both frames whose sum |origin' - origin| +
// lever |R' - R| over both (the bound World keeps) is below the slack, the first two
// of them the worst (0.999 of the slack, all of it on the origins moving straight
// towards each other across the proving line, then all on q turning): each later call, with and
// without the hint, must give the plain result, which must be empty, and leave the memory as the
// first call left it. The slack must also be close to the gap it was measured on (within 1% when
// the gap is over 1e-4 of the size and the line's edge over 0.05 of it: the allowance for the
// rounding of a short edge's direction grows as 1 / its length; for a line of p, over 1e-4 of
// the size times q's widening), or the skip would rarely fire. Proofs by a line of either
// polygon are among them (memories 1 + j and 129 + j).
TEST(ClipOverloads, SeparationSlackKeepsAPairApartWhileItMovesLessThanTheSlack) {
  Rng rng(2117);
  int proved = 0, moves = 0, tight = 0, of_p_lines = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto [la, lb, sa, sb] = SliverOrPolygonBeside64Gon(rng);
    const uint64_t where = rng.below(3);
    const double far = where == 0 ? 0.5 * (sa + sb) : where == 1 ? 1e3 : 1e5;
    const Vec2 ca{rng.uniform(-far, far), rng.uniform(-far, far)};
    const double yaw_a = rng.uniform(-4.0 * kPi, 4.0 * kPi);
    const double yaw_b = rng.uniform(-4.0 * kPi, 4.0 * kPi);
    const double ang = rng.uniform(0.0, 2.0 * kPi);
    const double size = std::max(sa, sb);
    const double gap = size * std::pow(10.0, rng.uniform(-15.0, -1.0));
    const FramedBody a = Frame(la, ca, yaw_a);
    const FramedBody b =
        PlacedBeyond(a, lb, yaw_b, {std::cos(ang), std::sin(ang)}, gap, rng.below(2) == 0);
    for (const bool swap : {false, true}) {
      const FramedBody& p = swap ? b : a;
      const FramedBody& q = swap ? a : b;
      const double yaw_p = swap ? yaw_b : yaw_a, yaw_q = swap ? yaw_a : yaw_b;
      uint8_t memory = 0;
      SeparationSlack slack;
      intersect_convex(p.world, q.world, p.box, q.box, p.frame, q.frame, false, &memory, &slack);
      if (!(slack.slack_m > 0.0)) continue;
      ++proved;
      // The line of an edge of q (memory 1 + j) or of p (129 + j): `line` is the polygon
      // with the edge, `vertices` the other.
      const int nq = static_cast<int>(q.world.size());
      const int np = static_cast<int>(p.world.size());
      const bool of_p = memory >= 129;
      ASSERT_TRUE(of_p ? memory < 129 + np : memory >= 1 && memory <= nq) << int{memory};
      of_p_lines += of_p ? 1 : 0;
      const FramedBody& line = of_p ? p : q;
      const FramedBody& vertices = of_p ? q : p;
      const std::size_t edge = of_p ? memory - 129u : memory - 1u;
      const Vec2 q0 = line.world[edge], q1 = line.world[(edge + 1) % line.world.size()];
      // The proving line's inward unit normal, and how far the other's vertices are
      // outside it.
      const Vec2 inward = perp(q1 - q0) / norm(q1 - q0);
      double outside = HUGE_VAL;
      for (const Vec2 v : vertices.world) outside = std::min(outside, -dot(v - q0, inward));
      EXPECT_LE(slack.slack_m, outside) << i;
      // A proof by a line of p has its margin widened for q's corners and short edges.
      const double widen =
          of_p ? 1.0 + q.frame.corner_factor * (1.0 + size * q.frame.max_inverse_length) : 1.0;
      if (outside > 1e-4 * size * widen && norm(q1 - q0) > 0.05 * size) {
        EXPECT_GE(slack.slack_m, 0.99 * std::min(outside, p.frame.radius + q.frame.radius)) << i;
        ++tight;
      }
      for (int trial = 0; trial < 4; ++trial) {
        // The budget split between the two translations and the two turns: all of it on
        // the translations, then all on the turn of the line's polygon, then at random.
        double w[4] = {1.0, 1.0, 0.0, 0.0};
        if (trial == 1) {
          w[0] = w[1] = 0.0;
          w[of_p ? 2 : 3] = 1.0;  // the line's polygon turns
        }
        if (trial >= 2) {
          for (double& x : w) x = rng.uniform();
        }
        const double w_sum = w[0] + w[1] + w[2] + w[3];
        const double budget = (trial <= 1 ? 0.999 : rng.uniform(0.0, 0.999)) * slack.slack_m;
        const auto towards = [&](double sign) {
          if (trial <= 1 || rng.below(4) != 0) return inward * (of_p ? -sign : sign);
          const double t = rng.uniform(0.0, 2.0 * kPi);
          return Vec2{std::cos(t), std::sin(t)};
        };
        const auto turn = [&](double share) {
          const double chord = std::min(1.0, share * budget / slack.lever_m);
          return (rng.below(2) == 0 ? 2.0 : -2.0) * std::asin(0.5 * chord);
        };
        const FramedBody p2 =
            Frame(p.local, p.frame.origin + towards(1.0) * (w[0] / w_sum * budget),
                  yaw_p + turn(w[2] / w_sum));
        const FramedBody q2 =
            Frame(q.local, q.frame.origin + towards(-1.0) * (w[1] / w_sum * budget),
                  yaw_q + turn(w[3] / w_sum));
        // The move as World bounds it, from the frames as placed (clip.h's contract).
        const auto moved = [&](const FramedBody& from, const FramedBody& to) {
          return norm(to.frame.origin - from.frame.origin) +
                 slack.lever_m * std::hypot(to.frame.cos_yaw - from.frame.cos_yaw,
                                            to.frame.sin_yaw - from.frame.sin_yaw);
        };
        if (!((moved(p, p2) + moved(q, q2)) * (1.0 + 1e-9) < slack.slack_m)) continue;
        ++moves;
        const Overlap plain = intersect_convex(p2.world, q2.world);
        EXPECT_EQ(plain.area, 0.0) << i << " trial " << trial;
        for (const bool hint : {false, true}) {
          uint8_t later = memory;
          ExpectSameBits(plain, intersect_convex(p2.world, q2.world, p2.box, q2.box, p2.frame,
                                                 q2.frame, hint, &later));
          EXPECT_EQ(later, memory) << i << " trial " << trial << " hint " << hint;
        }
        if (HasFailure()) return;
      }
    }
  }
  EXPECT_GT(proved, 2000);
  EXPECT_GT(moves, 6000);
  EXPECT_GT(tight, 1000);
  EXPECT_GT(of_p_lines, 100) << "of " << proved;  // proofs by a line of p among them
}

// A corner of `p` cut off at a fraction t of its two edges: a short edge (t times the
// neighbouring edges' lengths) whose direction is known to few digits when t is small.
Poly CornerCut(const Poly& p, std::size_t k, double t) {
  const std::size_t n = p.size();
  const Vec2 prev = p[(k + n - 1) % n], v = p[k], next = p[(k + 1) % n];
  Poly q;
  for (std::size_t i = 0; i < n; ++i) {
    if (i != k) {
      q.push_back(p[i]);
      continue;
    }
    q.push_back(v + (prev - v) * t);
    q.push_back(v + (next - v) * t);
  }
  return q;
}

TEST(ClipOverloads, ThinLargeAndShortEdgedNeighboursGiveThePlainResultBitForBit) {
  // The separating-line shortcut again, on the outlines where its margins are tightest:
  // thin slivers (aspect down to 1e-3), large outlines (up to 5 km, a wall), corners cut
  // to edges 1e-7 of the size, and pairs placed about the origin (coordinates of either
  // sign, where a difference of coordinates is not exact) as well as 1e3 and 1e5 m out.
  // Gaps from within rounding to a tenth of the size, both signs, both argument orders,
  // with and without the hint. The result must be the plain clipper's bit for bit.
  const Outcomes n = PlaceNeighbours(4242, -15.0, [](Rng& rng) -> std::optional<Neighbours> {
    const double sa = rng.log_uniform(0.5, 5000.0);
    const double sb = sa * rng.log_uniform(0.1, 10.0);
    const auto shape = [&](double scale) {
      Poly p = RandomConvex(rng, {0.0, 0.0}, scale, 3, 16);
      const uint64_t kind = rng.below(4);
      if (kind == 1) {
        const double squash = std::pow(10.0, rng.uniform(-3.0, -1.0));
        for (Vec2& v : p) v.y *= squash;
      } else if (kind == 2) {
        p = CornerCut(p, rng.below(p.size()), std::pow(10.0, rng.uniform(-7.0, -3.0)));
      }
      return p;
    };
    Poly la = shape(sa);
    Poly lb = shape(sb);
    if (!validate_convex_polygon(la).ok() || !validate_convex_polygon(lb).ok()) return {};
    const uint64_t where = rng.below(3);
    const double far = where == 0 ? 0.5 * (sa + sb) : where == 1 ? 1e3 : 1e5;
    return Neighbours{std::move(la), std::move(lb), std::max(sa, sb), far};
  });
  if (HasFailure()) return;
  EXPECT_GT(n.apart, 15000);
  EXPECT_GT(n.touching, 6000);
}

}  // namespace
}  // namespace icedem
