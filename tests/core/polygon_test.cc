// Tests for core/polygon.h: closed forms for area, centroid and polar moment, and the
// validation messages; and core/vec2.h's cos_sin.
#include "core/polygon.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

namespace icedem {
namespace {

constexpr double kPi = std::numbers::pi;

// Relative tolerance for quantities computed by a handful of floating-point operations
// on exactly representable inputs: a few hundred ulps.
constexpr double kRel = 1e-13;

void ExpectRel(double actual, double expected, double rel, const char* what) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << what;
}

void ExpectVecNear(Vec2 actual, Vec2 expected, double abs_tol) {
  EXPECT_NEAR(actual.x, expected.x, abs_tol);
  EXPECT_NEAR(actual.y, expected.y, abs_tol);
}

TEST(Polygon, SquareAreaCentroidPolarMoment) {
  const double s = 2.0;
  const std::vector<Vec2> sq = rectangle_polygon({3.0, 4.0}, {3.0 + s, 4.0 + s});
  ASSERT_EQ(sq.size(), 4u);
  ExpectRel(polygon_area(sq), s * s, kRel, "area");
  ExpectVecNear(polygon_centroid(sq), {4.0, 5.0}, 1e-14 * 5.0);  // ulps of the coordinates
  // Square about its centroid: J = s^4 / 6.
  const double j_c = s * s * s * s / 6.0;
  ExpectRel(polygon_polar_moment(sq, {4.0, 5.0}), j_c, kRel, "J about centroid");
  // Parallel axis theorem about the origin: J_c + A |c|^2.
  ExpectRel(polygon_polar_moment(sq, {0.0, 0.0}), j_c + s * s * (16.0 + 25.0), kRel,
            "J about origin");
}

TEST(Polygon, RectangleFarFromOrigin) {
  // 3 m x 1 m at 1e5 m: the sums relative to the first vertex must not lose digits.
  const Vec2 lo{1.0e5, -2.0e4};
  const double w = 3.0;
  const double h = 1.0;
  const std::vector<Vec2> r = rectangle_polygon(lo, {lo.x + w, lo.y + h});
  ExpectRel(polygon_area(r), w * h, kRel, "area");
  // Absolute tolerance: a few ulps of 1e5 (ulp = 1.5e-11).
  ExpectVecNear(polygon_centroid(r), {lo.x + 1.5, lo.y + 0.5}, 1e-10);
  // J_c = A (w^2 + h^2) / 12.
  const double j_c = w * h * (w * w + h * h) / 12.0;
  ExpectRel(polygon_polar_moment(r, {lo.x + 1.5, lo.y + 0.5}), j_c, 1e-12, "J_c");
  ExpectRel(polygon_polar_moment(r, {lo.x + 1.5 + 10.0, lo.y + 0.5}), j_c + w * h * 100.0, 1e-12,
            "J about a point 10 m away");
}

TEST(Polygon, RightTriangle) {
  const double b = 4.0;
  const double h = 3.0;
  const std::vector<Vec2> t = {{1.0, 1.0}, {1.0 + b, 1.0}, {1.0, 1.0 + h}};
  const double area = 0.5 * b * h;
  ExpectRel(polygon_area(t), area, kRel, "area");
  ExpectVecNear(polygon_centroid(t), {1.0 + b / 3.0, 1.0 + h / 3.0}, 1e-14);
  // Right triangle about its centroid: J = A (b^2 + h^2) / 18.
  ExpectRel(polygon_polar_moment(t, polygon_centroid(t)), area * (b * b + h * h) / 18.0, kRel,
            "J_c");
}

TEST(Polygon, GeneralTriangle) {
  const Vec2 p0{0.0, 0.0};
  const Vec2 p1{5.0, 1.0};
  const Vec2 p2{2.0, 4.0};
  const std::vector<Vec2> t = {p0, p1, p2};
  const double area = 0.5 * cross(p1 - p0, p2 - p0);  // 9
  ExpectRel(polygon_area(t), area, kRel, "area");
  const Vec2 c = (p0 + p1 + p2) / 3.0;
  ExpectVecNear(polygon_centroid(t), c, 1e-14);
  // Triangle about its centroid: J = A (l1^2 + l2^2 + l3^2) / 36.
  const double l2 = norm_squared(p1 - p0) + norm_squared(p2 - p1) + norm_squared(p0 - p2);
  ExpectRel(polygon_polar_moment(t, c), area * l2 / 36.0, kRel, "J_c");
  // The result does not depend on which vertex comes first.
  const std::vector<Vec2> rotated = {p1, p2, p0};
  ExpectRel(polygon_polar_moment(rotated, c), area * l2 / 36.0, kRel, "J_c rotated");
}

TEST(Polygon, ClockwiseAreaIsNegative) {
  const std::vector<Vec2> cw = {{0.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}, {1.0, 0.0}};
  EXPECT_DOUBLE_EQ(polygon_area(cw), -1.0);
}

TEST(Polygon, RegularPolygonClosedForms) {
  for (int n : {3, 5, 8, 64, 128}) {
    const double r = 2.5;
    const Vec2 c{-7.0, 11.0};
    const std::vector<Vec2> p = regular_polygon(c, r, n, 0.3);
    ASSERT_EQ(p.size(), static_cast<std::size_t>(n));
    const double th = 2.0 * kPi / n;
    ExpectRel(polygon_area(p), 0.5 * n * r * r * std::sin(th), 1e-12, "area");
    ExpectVecNear(polygon_centroid(p), c, 1e-12);
    // Sum over the n triangles (c, v_i, v_i+1): R^4 sin(th) (2 + cos(th)) / 12 each.
    ExpectRel(polygon_polar_moment(p, c),
              n * r * r * r * r * std::sin(th) * (2.0 + std::cos(th)) / 12.0, 1e-12, "J");
    // Every vertex is at distance r from the centroid.
    ExpectRel(polygon_mean_caliper_diameter(p), 2.0 * r, 1e-12, "caliper");
    EXPECT_NEAR(norm(p[0] - c - Vec2{r * std::cos(0.3), r * std::sin(0.3)}), 0.0, 1e-14);
    EXPECT_TRUE(validate_convex_polygon(p).ok()) << n;
  }
}

TEST(Polygon, CirclePolygonKeepsTheCircleArea) {
  for (int n : {3, 4, 8, 64, 128}) {
    const double d = 12.0;
    const std::vector<Vec2> p = circle_polygon({100.0, -50.0}, d, n);
    ASSERT_EQ(p.size(), static_cast<std::size_t>(n));
    // pi D^2 / 4 to rounding (the radius goes through sqrt and sin).
    ExpectRel(polygon_area(p), kPi * d * d / 4.0, 1e-12, "area");
    ExpectVecNear(polygon_centroid(p), {100.0, -50.0}, 1e-11);
  }
  // Default is a 64-gon.
  EXPECT_EQ(circle_polygon({0.0, 0.0}, 1.0).size(), 64u);
}

TEST(Polygon, MeanCaliperDiameterOfSquare) {
  const double s = 3.0;
  const std::vector<Vec2> sq = rectangle_polygon({10.0, 20.0}, {10.0 + s, 20.0 + s});
  // Each vertex is s / sqrt(2) from the centroid.
  ExpectRel(polygon_mean_caliper_diameter(sq), std::sqrt(2.0) * s, kRel, "caliper");
}

TEST(Polygon, BoundsAndRectangle) {
  const std::vector<Vec2> r = rectangle_polygon({-1.0, 2.0}, {3.0, 5.0});
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0], (Vec2{-1.0, 2.0}));
  EXPECT_EQ(r[1], (Vec2{3.0, 2.0}));
  EXPECT_EQ(r[2], (Vec2{3.0, 5.0}));
  EXPECT_EQ(r[3], (Vec2{-1.0, 5.0}));
  EXPECT_GT(polygon_area(r), 0.0);  // counter-clockwise
  const Aabb box = polygon_bounds(regular_polygon({1.0, 1.0}, 2.0, 4));
  EXPECT_NEAR(box.lo.x, -1.0, 1e-15);
  EXPECT_NEAR(box.hi.x, 3.0, 1e-15);
  EXPECT_NEAR(box.lo.y, -1.0, 1e-15);
  EXPECT_NEAR(box.hi.y, 3.0, 1e-15);
}

TEST(Polygon, CentredOnCentroid) {
  const std::vector<Vec2> t = {{1.0e4, 1.0e4}, {1.0e4 + 6.0, 1.0e4}, {1.0e4, 1.0e4 + 3.0}};
  const std::vector<Vec2> c = centred_on_centroid(t);
  ASSERT_EQ(c.size(), 3u);
  ExpectVecNear(polygon_centroid(c), {0.0, 0.0}, 1e-11);  // ulps of 1e4
  ExpectVecNear(c[0], {-2.0, -1.0}, 1e-11);
  ExpectRel(polygon_area(c), 9.0, kRel, "area");
}

// ----- validation ---------------------------------------------------------------------

std::string Message(const std::vector<Vec2>& p) {
  const Status s = validate_convex_polygon(p);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  return s.message();
}

TEST(PolygonValidation, AcceptsConvexCounterClockwise) {
  EXPECT_TRUE(validate_convex_polygon(rectangle_polygon({0.0, 0.0}, {2.0, 1.0})).ok());
  EXPECT_TRUE(validate_convex_polygon(circle_polygon({5.0e4, 5.0e4}, 30.0, 128)).ok());
  EXPECT_TRUE(validate_convex_polygon(std::vector<Vec2>{{0, 0}, {1, 0}, {0, 1}}).ok());
}

TEST(PolygonValidation, AcceptsCollinearVertices) {
  // A midpoint on the bottom edge: a straight angle, accepted.
  EXPECT_TRUE(
      validate_convex_polygon(std::vector<Vec2>{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}).ok());
  // Slightly reflex, within kConvexityTolerance of the square of the size.
  EXPECT_TRUE(
      validate_convex_polygon(std::vector<Vec2>{{0, 0}, {1, 1e-14}, {2, 0}, {2, 2}, {0, 2}}).ok());
}

TEST(PolygonValidation, TooFewVertices) {
  EXPECT_EQ(Message({{0, 0}, {1, 0}}), "polygon has 2 vertices; at least 3 are required");
  EXPECT_EQ(Message({}), "polygon has 0 vertices; at least 3 are required");
}

TEST(PolygonValidation, TooManyVertices) {
  EXPECT_EQ(Message(regular_polygon({0, 0}, 1.0, kMaxPolygonVertices + 1)),
            "polygon has 129 vertices; at most 128 are allowed");
}

TEST(PolygonValidation, NonFiniteVertex) {
  std::vector<Vec2> p = regular_polygon({0, 0}, 1.0, 6);
  p[2].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Message(p), "vertex 2 is not finite");
  p[2].y = 0.0;
  p[4].x = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Message(p), "vertex 4 is not finite");
}

TEST(PolygonValidation, CoincidentVertices) {
  std::vector<Vec2> p = regular_polygon({0, 0}, 1.0, 6);
  p.insert(p.begin() + 4, p[3]);
  EXPECT_EQ(Message(p), "vertices 3 and 4 coincide");
  // The closing edge too: the first vertex repeated at the end.
  std::vector<Vec2> closed = rectangle_polygon({0, 0}, {1, 1});
  closed.push_back(closed[0]);
  EXPECT_EQ(Message(closed), "vertices 4 and 0 coincide");
}

TEST(PolygonValidation, Clockwise) {
  EXPECT_EQ(Message({{0, 0}, {0, 1}, {1, 1}, {1, 0}}),
            "polygon is clockwise; vertices must be counter-clockwise");
}

TEST(PolygonValidation, ZeroArea) {
  EXPECT_EQ(Message({{0, 0}, {1, 0}, {2, 0}}),
            "polygon has zero area (its vertices are collinear)");
}

TEST(PolygonValidation, NotConvex) {
  std::vector<Vec2> p = regular_polygon({0, 0}, 1.0, 8);
  p[5] = p[5] * 0.5;  // pushed in: a reflex vertex
  EXPECT_EQ(Message(p), "polygon is not convex at vertex 5");
}

TEST(PolygonValidation, FoldBackIsNotConvex) {
  // Straight on in the cross product but reversing: a spike at vertex 1.
  EXPECT_EQ(Message({{0, 0}, {3, 0}, {2, 0}, {2, 2}, {0, 2}}), "polygon is not convex at vertex 1");
}

TEST(PolygonValidation, PentagramIsSelfIntersecting) {
  const std::vector<Vec2> pent = regular_polygon({0, 0}, 1.0, 5);
  const std::vector<Vec2> star = {pent[0], pent[2], pent[4], pent[1], pent[3]};
  EXPECT_EQ(Message(star),
            "polygon is self-intersecting (its outline winds around more than once)");
}

TEST(PolygonValidation, FieldIsCopied) {
  const Status s =
      validate_convex_polygon(std::vector<Vec2>{{0, 0}, {1, 0}}, FieldRef{FieldId::kIceFloesM, 3});
  EXPECT_EQ(s.field(), (FieldRef{FieldId::kIceFloesM, 3}));
  EXPECT_EQ(s.ToString(), "kIceFloesM[3]: polygon has 2 vertices; at least 3 are required");
}

TEST(Polygon, CheckConvexPolygonNamesTheFaultAndTheVertex) {
  EXPECT_TRUE(check_convex_polygon(rectangle_polygon({0, 0}, {2, 1})).ok());
  const PolygonCheck arrow =
      check_convex_polygon(std::vector<Vec2>{{0, 0}, {20, 0}, {20, 20}, {10, 5}, {0, 20}});
  EXPECT_EQ(arrow.fault, PolygonFault::kNotConvex);
  EXPECT_EQ(arrow.vertex, 3u);
  const PolygonCheck twice =
      check_convex_polygon(std::vector<Vec2>{{0, 0}, {1, 0}, {1, 0}, {0, 1}});
  EXPECT_EQ(twice.fault, PolygonFault::kRepeatedVertex);
  EXPECT_EQ(twice.vertex, 1u);
  EXPECT_EQ(twice.other, 2u);
  EXPECT_EQ(check_convex_polygon(std::vector<Vec2>{{0, 0}, {0, 1}, {1, 0}}).fault,
            PolygonFault::kClockwise);
  EXPECT_EQ(check_convex_polygon(std::vector<Vec2>{{0, 0}, {1, 0}, {2, 0}}).fault,
            PolygonFault::kZeroArea);
  const PolygonCheck nan = check_convex_polygon(
      std::vector<Vec2>{{0, 0}, {1, std::numeric_limits<double>::quiet_NaN()}, {0, 1}});
  EXPECT_EQ(nan.fault, PolygonFault::kNotFinite);
  EXPECT_EQ(nan.vertex, 1u);
}

// cos_sin is the library's cos and sin to the bit: at +0 and -0 (its shortcut: the sign
// of the sine kept) and at angles about them (the smallest subnormal, a body's turn of a
// step, whole turns).
TEST(CosSin, TheLibrarysBitsAtZeroAndAboutIt) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  for (const double a : {0.0, -0.0, tiny, -tiny, 1e-300, -1e-12, 3e-7, 0.5, -2.0, kPi, 1e5}) {
    const CosSin cs = cos_sin(a);
    EXPECT_EQ(std::bit_cast<uint64_t>(cs.cos), std::bit_cast<uint64_t>(std::cos(a))) << a;
    EXPECT_EQ(std::bit_cast<uint64_t>(cs.sin), std::bit_cast<uint64_t>(std::sin(a))) << a;
  }
  EXPECT_TRUE(std::signbit(cos_sin(-0.0).sin));
  EXPECT_FALSE(std::signbit(cos_sin(0.0).sin));
}

}  // namespace
}  // namespace icedem
