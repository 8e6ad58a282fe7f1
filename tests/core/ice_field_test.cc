// Tests for core/ice_field.h: the generated field meets docs/model.md §3 (concentration,
// mean floe size, valid non-overlapping floes inside the domain, determinism, the
// effect of relaxation), the clipped Voronoi cells are Voronoi cells, and exclusion
// and explicit fields behave as documented.
#include "core/ice_field.h"

#include <gtest/gtest.h>

// Boost.Geometry as an independent reference for the overlap of floes and obstacles
// (plain double precision; see clip_test.cc for why robustness rescaling is off).
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#include <algorithm>
#include <boost/geometry.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/broadphase.h"
#include "core/clip.h"
#include "core/polygon.h"
#include "core/random.h"
#include "core/run_internal.h"

namespace icedem {
namespace {

using Poly = std::vector<Vec2>;

constexpr Vec2 kLo{0.0, 0.0};
constexpr Vec2 kHi{1560.0, 1180.0};  // the Kulluk reference field, m

IceFieldSpec Spec(double c, double size, int tessellations = 2, uint64_t seed = 1) {
  IceFieldSpec s;
  s.lo = kLo;
  s.hi = kHi;
  s.concentration = c;
  s.mean_floe_size_m = size;
  s.tessellations = tessellations;
  s.seed = seed;
  return s;
}

// Every floe valid, inside the domain, and no two overlapping (overlap area below
// 1e-9 of the smaller floe's area), the candidate pairs coming from the engine's
// broad phase (independent of the grid inside ice_field.cc).
void ExpectValidField(const IceField& f) {
  ASSERT_EQ(f.report.floes, static_cast<int>(f.floes.size()));
  std::vector<Aabb> boxes;
  for (std::size_t k = 0; k < f.floes.size(); ++k) {
    const Poly& p = f.floes[k];
    ASSERT_TRUE(validate_convex_polygon(p).ok())
        << "floe " << k << ": " << validate_convex_polygon(p).message();
    for (const Vec2 v : p) {
      ASSERT_GE(v.x, f.lo.x) << "floe " << k;
      ASSERT_LE(v.x, f.hi.x) << "floe " << k;
      ASSERT_GE(v.y, f.lo.y) << "floe " << k;
      ASSERT_LE(v.y, f.hi.y) << "floe " << k;
    }
    boxes.push_back(polygon_bounds(p));
  }
  const std::vector<uint8_t> is_large(boxes.size(), 0);
  std::vector<BodyPair> pairs;
  BroadPhase bp;
  bp.find_pairs(boxes, is_large, &pairs);
  for (const BodyPair& pr : pairs) {
    const Poly& a = f.floes[pr.first];
    const Poly& b = f.floes[pr.second];
    const double limit = 1e-9 * std::min(polygon_area(a), polygon_area(b));
    ASSERT_LE(intersect_convex(a, b).area, limit) << "floes " << pr.first << ", " << pr.second;
  }
}

double CoefficientOfVariationOfArea(const IceField& f) {
  double sum = 0.0;
  double sum2 = 0.0;
  for (const Poly& p : f.floes) {
    const double a = polygon_area(p);
    sum += a;
    sum2 += a * a;
  }
  const double n = static_cast<double>(f.floes.size());
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean)) / mean;
}

// --- Concentration and size over the 3 x 3 grid of the case study's ranges (docs/model.md §6.3).

struct Case {
  double c;
  double size_m;
};

class IceFieldGrid : public testing::TestWithParam<Case> {};

TEST_P(IceFieldGrid, MeetsConcentrationAndSize) {
  const Case k = GetParam();
  const Result<IceField> r = generate_ice_field(Spec(k.c, k.size_m));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const IceField& f = *r;
  const IceFieldReport& rep = f.report;
  const double size_error = rep.mean_floe_size_m / k.size_m - 1.0;
  std::printf(
      "  c=%.1f D=%2.0f m: achieved c=%.9f, mean size %.3f m (error %+.2f%%), "
      "generators %d, floes %d, sizes %.1f..%.1f m\n",
      k.c, k.size_m, rep.concentration, rep.mean_floe_size_m, 100.0 * size_error, rep.generators,
      rep.floes, rep.min_floe_size_m, rep.max_floe_size_m);
  // Tolerances: concentration within 0.005 of the target, mean size within 2%
  // (docs/model.md §3.5).
  EXPECT_NEAR(rep.concentration, k.c, 0.005);
  EXPECT_LE(std::abs(size_error), 0.02);
  EXPECT_EQ(rep.concentration_before_exclusion, rep.concentration);
  EXPECT_EQ(rep.removed_floes, 0);
  EXPECT_GT(rep.generators, 0);
  // Each generator gives one floe unless two snap to the same grid point (improbable).
  EXPECT_EQ(rep.floes, rep.generators);

  // The report agrees with the floes it describes (recomputed here independently).
  double area = 0.0;
  double size_sum = 0.0;
  for (const Poly& p : f.floes) {
    area += polygon_area(p);
    size_sum += polygon_mean_caliper_diameter(p);
  }
  EXPECT_NEAR(rep.concentration, area / (1560.0 * 1180.0), 1e-12);
  EXPECT_NEAR(rep.mean_floe_size_m, size_sum / static_cast<double>(f.floes.size()),
              1e-9 * k.size_m);
  ASSERT_EQ(rep.histogram.counts.size(), static_cast<std::size_t>(kFloeSizeHistogramBins));
  ASSERT_EQ(rep.histogram.edges_m.size(), rep.histogram.counts.size() + 1);
  int total = 0;
  for (const int n : rep.histogram.counts) total += n;
  EXPECT_EQ(total, rep.floes);
  EXPECT_EQ(rep.histogram.edges_m.front(), rep.min_floe_size_m);
  EXPECT_EQ(rep.histogram.edges_m.back(), rep.max_floe_size_m);

  ExpectValidField(f);
}

INSTANTIATE_TEST_SUITE_P(IceField, IceFieldGrid,
                         testing::Values(Case{0.2, 30}, Case{0.2, 50}, Case{0.2, 80}, Case{0.5, 30},
                                         Case{0.5, 50}, Case{0.5, 80}, Case{0.9, 30}, Case{0.9, 50},
                                         Case{0.9, 80}),
                         [](const testing::TestParamInfo<Case>& p) {
                           return "c" +
                                  std::to_string(static_cast<int>(std::lround(p.param.c * 10))) +
                                  "_D" + std::to_string(static_cast<int>(p.param.size_m));
                         });

// --- Determinism.

TEST(IceField, SameSeedSameFieldBitForBit) {
  const Result<IceField> a = generate_ice_field(Spec(0.6, 40, 2, 7));
  const Result<IceField> b = generate_ice_field(Spec(0.6, 40, 2, 7));
  const Result<IceField> other = generate_ice_field(Spec(0.6, 40, 2, 8));
  ASSERT_TRUE(a.ok() && b.ok() && other.ok());
  // operator== on Vec2 compares the doubles exactly.
  EXPECT_TRUE(a->floes == b->floes);
  EXPECT_EQ(a->report.generators, b->report.generators);
  EXPECT_EQ(a->report.mean_floe_size_m, b->report.mean_floe_size_m);
  EXPECT_FALSE(a->floes == other->floes);
  EXPECT_NE(a->floes.front(), other->floes.front());
}

// --- Partial CVT: relaxation makes the floes more uniform.

TEST(IceField, RelaxationReducesAreaVariation) {
  double cv[3];
  const int tessellations[3] = {1, 2, 10};
  for (int k = 0; k < 3; ++k) {
    const Result<IceField> r = generate_ice_field(Spec(0.5, 50, tessellations[k]));
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    cv[k] = CoefficientOfVariationOfArea(*r);
    std::printf("  tessellations %2d: CV of floe area %.3f (%d floes, mean size %.2f m)\n",
                tessellations[k], cv[k], r->report.floes, r->report.mean_floe_size_m);
  }
  // A Poisson-Voronoi tessellation has an area CV of about 0.53 (more here: the cells
  // cut by the domain edge are small); one relaxation lowers it and ten much more.
  // Measured 0.577, 0.431, 0.197; required: each at least 10% below the previous.
  EXPECT_GT(cv[0], 0.45);
  EXPECT_LT(cv[1], 0.9 * cv[0]);
  EXPECT_LT(cv[2], 0.9 * cv[1]);
}

// --- The tessellation itself.

TEST(IceField, ClippedVoronoiCellsAreVoronoiCells) {
  Rng rng(11);
  const Vec2 lo{2000.0, -700.0};
  const Vec2 hi{2300.0, -500.0};
  std::vector<Vec2> g(300);
  for (Vec2& p : g) p = {rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y)};
  g.push_back(g[17]);  // a duplicate: no cell of its own
  g.push_back(lo);     // on a corner
  const auto cells = clipped_voronoi_cells(g, lo, hi);
  ASSERT_EQ(cells.size(), g.size());
  EXPECT_TRUE(cells[300].empty());
  double area = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i == 300) continue;
    ASSERT_TRUE(validate_convex_polygon(cells[i]).ok()) << "cell " << i;
    area += polygon_area(cells[i]);
    // Every vertex is at least as near its own generator as any other (to 1e-9 m; the
    // generators are snapped by ~3e-7 m, so compare with a 1e-6 m margin), and inside.
    for (const Vec2 v : cells[i]) {
      EXPECT_GE(v.x, lo.x);
      EXPECT_LE(v.x, hi.x);
      EXPECT_GE(v.y, lo.y);
      EXPECT_LE(v.y, hi.y);
      const double own = norm(v - g[i]);
      for (std::size_t j = 0; j < g.size(); ++j) {
        ASSERT_GE(norm(v - g[j]), own - 1e-6) << "cell " << i << " vertex nearer " << j;
      }
    }
  }
  // The cells tile the domain (relative 1e-12).
  EXPECT_NEAR(area, 300.0 * 200.0, 1e-12 * 300.0 * 200.0);

  const auto one = clipped_voronoi_cells(std::vector<Vec2>{{2100.0, -600.0}}, lo, hi);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(polygon_area(one[0]), 300.0 * 200.0, 1e-9);
  EXPECT_EQ(one[0].size(), 4u);
}

TEST(IceField, ClippedVoronoiCellsAreCleanWhereBisectorsHitCorners) {
  // Generators mirrored about the square domain's diagonal: their bisector is the
  // diagonal, through two corners, where clipping in floating point leaves vertices
  // within rounding of each other or of a straight line. Without the clean-up those
  // cells fail validation in most of these configurations; with it every cell is valid
  // and no two consecutive vertices are within 1e-9 of the domain size.
  Rng rng(5);
  int cells_checked = 0;
  for (int t = 0; t < 300; ++t) {
    const Vec2 lo{rng.uniform(-1e4, 1e4), rng.uniform(-1e4, 1e4)};
    const double side = rng.uniform(10.0, 1000.0);
    const Vec2 hi = lo + Vec2{side, side};
    std::vector<Vec2> g;
    for (int k = 0; k < 3; ++k) {
      const double a = rng.uniform(0.0, side);
      const double b = rng.uniform(0.0, side);
      g.push_back(lo + Vec2{a, b});
      g.push_back(lo + Vec2{b, a});
    }
    const auto cells = clipped_voronoi_cells(g, lo, hi);
    double area = 0.0;
    for (const Poly& c : cells) {
      if (c.empty()) continue;
      ++cells_checked;
      ASSERT_TRUE(validate_convex_polygon(c).ok())
          << "configuration " << t << ": " << validate_convex_polygon(c).message();
      for (std::size_t i = 0; i < c.size(); ++i) {
        ASSERT_GT(norm(c[i] - c[(i + 1) % c.size()]), 1e-9 * side) << "configuration " << t;
      }
      area += polygon_area(c);
    }
    EXPECT_NEAR(area, side * side, 1e-9 * side * side) << "configuration " << t;
  }
  EXPECT_GT(cells_checked, 1500);
}

// --- Exclusion.

TEST(IceField, ExcludeOverlappingRemovesExactlyTheOverlappingFloes) {
  namespace bg = boost::geometry;
  using BPoint = bg::model::d2::point_xy<double>;
  using BPolygon = bg::model::polygon<BPoint, false, false>;  // counter-clockwise, open
  const auto to_boost = [](const Poly& p) {
    BPolygon out;
    for (const Vec2 v : p) bg::append(out.outer(), BPoint(v.x, v.y));
    return out;
  };
  const auto overlaps = [&](const Poly& a, const Poly& b) {
    bg::model::multi_polygon<BPolygon> out;
    bg::intersection(to_boost(a), to_boost(b), out);
    return bg::area(out) > 0.0;
  };

  Result<IceField> r = generate_ice_field(Spec(0.7, 40));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  IceField f = std::move(r).value();
  const IceFieldReport before = f.report;
  const Poly circle = circle_polygon({780.0, 590.0}, 70.0);

  std::vector<Poly> expected;
  int expected_removed = 0;
  for (const Poly& p : f.floes) {
    if (overlaps(p, circle)) {
      ++expected_removed;
    } else {
      expected.push_back(p);
    }
  }
  // A 70 m circle in a field of 40 m floes touches several (and not all) of them.
  ASSERT_GE(expected_removed, 4);
  const std::vector<Poly> obstacles{circle};
  EXPECT_EQ(exclude_overlapping(&f, obstacles), expected_removed);
  EXPECT_TRUE(f.floes == expected);
  EXPECT_EQ(f.report.removed_floes, expected_removed);
  EXPECT_EQ(f.report.floes, before.floes - expected_removed);
  EXPECT_EQ(f.report.generators, before.generators);
  EXPECT_EQ(f.report.concentration_before_exclusion, before.concentration);
  EXPECT_LT(f.report.concentration, before.concentration);
  const IceFieldReport fresh = describe_field(f.floes, f.lo, f.hi);
  EXPECT_EQ(f.report.concentration, fresh.concentration);
  EXPECT_EQ(f.report.mean_floe_size_m, fresh.mean_floe_size_m);
  std::printf("  70 m circle removed %d of %d floes\n", expected_removed, before.floes);

  // A second call (a wall along the lower edge) adds to the count; the circle again
  // removes nothing more.
  const std::vector<Poly> wall{rectangle_polygon({-10.0, -10.0}, {1570.0, 5.0}), circle};
  int wall_expected = 0;
  for (const Poly& p : f.floes) wall_expected += overlaps(p, wall[0]) ? 1 : 0;
  ASSERT_GT(wall_expected, 0);
  EXPECT_EQ(exclude_overlapping(&f, wall), wall_expected);
  EXPECT_EQ(f.report.removed_floes, expected_removed + wall_expected);
  EXPECT_EQ(f.report.concentration_before_exclusion, before.concentration);
}

// --- Explicit fields.

// A lattice of squares of side 8 m with 2 m gaps, inside [0, 10 nx] x [0, 10 ny].
std::vector<Poly> SquareLattice(int nx, int ny) {
  std::vector<Poly> floes;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Vec2 lo{10.0 * i + 1.0, 10.0 * j + 1.0};
      floes.push_back(rectangle_polygon(lo, lo + Vec2{8.0, 8.0}));
    }
  }
  return floes;
}

TEST(IceField, ExplicitFieldAcceptsAValidSet) {
  std::vector<Poly> floes = SquareLattice(5, 4);
  floes.push_back(rectangle_polygon({0.0, 0.0}, {0.5, 0.5}));  // touches the domain corner
  // Touching another floe along an edge is not an overlap.
  floes[0] = rectangle_polygon({1.0, 1.0}, {9.0, 9.0});
  floes.push_back(rectangle_polygon({9.0, 1.0}, {11.0, 2.0}));
  const Result<IceField> r = explicit_ice_field(floes, {0.0, 0.0}, {50.0, 40.0});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->floes == floes);
  EXPECT_EQ(r->report.floes, 22);
  EXPECT_EQ(r->report.generators, 0);
  EXPECT_NEAR(r->report.concentration, (20 * 64.0 + 0.25 + 2.0) / 2000.0, 1e-12);
  // Sizes: a square of side s measures 2 * s / sqrt(2) = sqrt(2) s.
  EXPECT_NEAR(r->report.max_floe_size_m, 8.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r->report.min_floe_size_m, 0.5 * std::sqrt(2.0), 1e-12);
  ASSERT_EQ(r->report.histogram.counts.size(), static_cast<std::size_t>(kFloeSizeHistogramBins));
  EXPECT_EQ(r->report.histogram.counts.back(), 20);  // the max lands in the last bin
  EXPECT_EQ(r->report.histogram.counts.front(), 1);
}

// explicit_ice_field's refusal of `floes`: it must name floe `index` and say `says`. Its
// code, for the callers that check it.
StatusCode expect_floe_refused(const std::vector<Poly>& floes, Vec2 lo, Vec2 hi, std::size_t index,
                               const std::string& says) {
  const Result<IceField> r = explicit_ice_field(floes, lo, hi);
  if (r.ok()) {
    ADD_FAILURE() << "accepted; floe " << index << " should have been refused (" << says << ")";
    return StatusCode::kOk;
  }
  EXPECT_EQ(r.status().field(), (FieldRef{FieldId::kIceFloesM, index}));
  EXPECT_NE(r.status().message().find(says), std::string::npos) << r.status().message();
  return r.status().code();
}

TEST(IceField, ExplicitFieldRejectsBadFloesWithTheirPath) {
  const Vec2 lo{0.0, 0.0};
  const Vec2 hi{50.0, 40.0};
  {  // Floe 7 moved onto floes 2 (x 21..29) and 3 (x 31..39): the error is on the later
    // index and names the first offending pair in (later, earlier) index order.
    std::vector<Poly> floes = SquareLattice(5, 4);
    floes[7] = rectangle_polygon({28.0, 1.0}, {38.0, 9.0});
    EXPECT_EQ(expect_floe_refused(floes, lo, hi, 7, "floe 7 overlaps floe 2"),
              StatusCode::kInvalidArgument);
  }
  {  // A floe inside another (containment).
    std::vector<Poly> floes = SquareLattice(5, 4);
    floes.push_back(rectangle_polygon({12.0, 12.0}, {13.0, 13.0}));
    expect_floe_refused(floes, lo, hi, 20, "overlaps floe 6");
  }
  {  // Outside the domain.
    std::vector<Poly> floes = SquareLattice(5, 4);
    floes[12] = rectangle_polygon({45.0, 20.0}, {51.0, 25.0});
    expect_floe_refused(floes, lo, hi, 12, "inside");
  }
  {  // Invalid polygon (clockwise).
    std::vector<Poly> floes = SquareLattice(5, 4);
    std::reverse(floes[5].begin(), floes[5].end());
    expect_floe_refused(floes, lo, hi, 5, "clockwise");
  }
  {  // Bad domain.
    // The domain's extents are the ice field's length (x) and width (y).
    const Result<IceField> r = explicit_ice_field({}, hi, lo);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().field(), FieldRef(FieldId::kIceFieldLengthM));
    const Result<IceField> narrow = explicit_ice_field({}, lo, {hi.x, lo.y});
    ASSERT_FALSE(narrow.ok());
    EXPECT_EQ(narrow.status().field(), FieldRef(FieldId::kIceFieldWidthM));
  }
}

TEST(IceField, ExplicitFieldScalesToManyFloes) {
  // 40,000 floes (a naive all-pairs check would do 8e8 tests), then the same with one
  // overlapping floe appended at the end.
  std::vector<Poly> floes = SquareLattice(200, 200);
  const Result<IceField> ok = explicit_ice_field(floes, {0.0, 0.0}, {2000.0, 2000.0});
  ASSERT_TRUE(ok.ok()) << ok.status().ToString();
  EXPECT_EQ(ok->report.floes, 40000);
  floes.push_back(rectangle_polygon({1990.5, 1990.5}, {1999.5, 1999.5}));
  expect_floe_refused(floes, {0.0, 0.0}, {2000.0, 2000.0}, 40000, "overlaps floe 39999");
  // One very large floe among small ones must not make the check quadratic or wrong.
  std::vector<Poly> mixed = SquareLattice(100, 100);
  mixed.push_back(rectangle_polygon({1001.0, 1.0}, {1999.0, 999.0}));
  EXPECT_TRUE(explicit_ice_field(mixed, {0.0, 0.0}, {2000.0, 1000.0}).ok());
  mixed.push_back(rectangle_polygon({1500.0, 500.0}, {1501.0, 501.0}));
  expect_floe_refused(mixed, {0.0, 0.0}, {2000.0, 1000.0}, 10001, "overlaps floe 10000");
}

// --- Open water and bad input.

TEST(IceField, ZeroConcentrationGivesAnEmptyField) {
  const Result<IceField> r = generate_ice_field(Spec(0.0, 50));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->floes.empty());
  EXPECT_EQ(r->report.floes, 0);
  EXPECT_EQ(r->report.generators, 0);
  EXPECT_EQ(r->report.concentration, 0.0);
  EXPECT_EQ(r->report.mean_floe_size_m, 0.0);
  EXPECT_TRUE(r->report.histogram.edges_m.empty());
  EXPECT_TRUE(r->report.histogram.counts.empty());
  EXPECT_EQ(r->lo, kLo);
  EXPECT_EQ(r->hi, kHi);
}

void ExpectInvalid(const IceFieldSpec& spec, FieldRef field) {
  const Result<IceField> r = generate_ice_field(spec);
  ASSERT_FALSE(r.ok()) << "expected an error on " << field;
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().ToString();
  EXPECT_EQ(r.status().field(), field) << r.status().ToString();
  EXPECT_FALSE(r.status().message().empty());
}

TEST(IceField, BadInputsNameTheirField) {
  ExpectInvalid(Spec(-0.1, 50), FieldId::kIceConcentration);
  ExpectInvalid(Spec(1.0, 50), FieldId::kIceConcentration);
  ExpectInvalid(Spec(std::nan(""), 50), FieldId::kIceConcentration);
  ExpectInvalid(Spec(0.5, 0.0), FieldId::kIceMeanFloeSizeM);
  ExpectInvalid(Spec(0.5, -3.0), FieldId::kIceMeanFloeSizeM);
  ExpectInvalid(Spec(0.5, 50, 0), FieldId::kIceTessellations);
  ExpectInvalid(Spec(0.5, 50, kMaxTessellations + 1), FieldId::kIceTessellations);
  // Larger than the domain: one floe filling the domain at c = 0.5 measures
  // sqrt(0.5) * 1957.4 m = 1384 m; also refused in open water (larger than the domain
  // itself, 1957 m).
  ExpectInvalid(Spec(0.5, 1500.0), FieldId::kIceMeanFloeSizeM);
  ExpectInvalid(Spec(0.0, 2500.0), FieldId::kIceMeanFloeSizeM);
  // A request needing more floes than supported.
  ExpectInvalid(Spec(0.5, 0.1), FieldId::kIceMeanFloeSizeM);
  IceFieldSpec s = Spec(0.5, 50);
  s.size_tolerance = 0.0;
  ExpectInvalid(s, {});  // no scenario field: the caller's own tolerance
  s = Spec(0.5, 50);
  s.hi = {0.0, 1180.0};
  ExpectInvalid(s, FieldId::kIceFieldLengthM);
  s = Spec(0.5, 50);
  s.hi.y = std::nan("");
  ExpectInvalid(s, FieldId::kIceFieldWidthM);
}

TEST(IceField, UnreachableSizeIsAClearError) {
  // A 100 x 100 m domain at c = 0.5 with 75 m floes: one generator gives one 100 m
  // floe, two give 91.5 m and three 61.1 m (seed 1): no generator count meets 75 m
  // within 1%, and the search must say so rather than return a field outside the
  // tolerance. A 50% tolerance makes the same request succeed.
  IceFieldSpec s = Spec(0.5, 75.0);
  s.hi = {100.0, 100.0};
  s.size_tolerance = 0.01;
  const Result<IceField> r = generate_ice_field(s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status().field(), FieldRef(FieldId::kIceMeanFloeSizeM));
  EXPECT_NE(r.status().message().find("cannot reach"), std::string::npos) << r.status().message();
  std::printf("  %s\n", r.status().ToString().c_str());
  s.size_tolerance = 0.5;
  const Result<IceField> wide = generate_ice_field(s);
  ASSERT_TRUE(wide.ok()) << wide.status().ToString();
  EXPECT_LE(std::abs(wide->report.mean_floe_size_m / 75.0 - 1.0), 0.5);
}

TEST(IceField, HistogramOfEqualFloesIsOneBin) {
  const std::vector<Poly> floes = SquareLattice(3, 3);
  const IceFieldReport r = describe_field(floes, {0.0, 0.0}, {30.0, 30.0});
  EXPECT_EQ(r.floes, 9);
  ASSERT_EQ(r.histogram.counts.size(), 1u);
  EXPECT_EQ(r.histogram.counts[0], 9);
  ASSERT_EQ(r.histogram.edges_m.size(), 2u);
  EXPECT_EQ(r.histogram.edges_m[0], r.histogram.edges_m[1]);
  EXPECT_NEAR(r.concentration, 9 * 64.0 / 900.0, 1e-12);
}

TEST(IceField, FindOverlappingFloesReportsEveryPairSortedAndStopsWhenTold) {
  // Squares in a row, 0-1 and 3-4 overlapping by half, 2 touching 1's neighbour only.
  std::vector<std::vector<Vec2>> floes;
  for (const double x : {0.0, 5.0, 20.0, 40.0, 45.0}) {
    floes.push_back(rectangle_polygon({x, 0}, {x + 10, 10}));
  }
  const FloeOverlapSearch all = find_overlapping_floes(floes, {0, 0}, {100, 100}, 10, 1000);
  ASSERT_EQ(all.overlaps.size(), 2u);
  EXPECT_TRUE(all.complete);
  EXPECT_EQ(all.overlaps[0].earlier, 0u);
  EXPECT_EQ(all.overlaps[0].later, 1u);
  EXPECT_NEAR(all.overlaps[0].area_m2, 50.0, 1e-9);
  EXPECT_EQ(all.overlaps[1].earlier, 3u);
  EXPECT_EQ(all.overlaps[1].later, 4u);
  const FloeOverlapSearch one = find_overlapping_floes(floes, {0, 0}, {100, 100}, 1, 1000);
  EXPECT_EQ(one.overlaps.size(), 1u);
  EXPECT_FALSE(one.complete);
  EXPECT_FALSE(one.over_budget);
  const FloeOverlapSearch none = find_overlapping_floes(floes, {0, 0}, {100, 100}, 10, 0);
  EXPECT_TRUE(none.over_budget);
  EXPECT_FALSE(none.complete);
  // 10,000 identical floes: stops after the pairs asked for, not after 5e7.
  std::vector<std::vector<Vec2>> same(10000, rectangle_polygon({1, 1}, {2, 2}));
  const FloeOverlapSearch crowd = find_overlapping_floes(same, {0, 0}, {100, 100}, 5, UINT64_MAX);
  EXPECT_EQ(crowd.overlaps.size(), 5u);
  EXPECT_LT(crowd.candidates, 100u);
}

// A run's ice domain follows from the scenario's sizes: a bad extent names the field it
// comes from, the ice field's in a moored run and the basin's in a towed one (a towed
// scenario has no ice.field_length_m or field_width_m).
TEST(IceField, ABadDomainNamesTheSizeOfItsRun) {
  Scenario moored;
  moored.ice.mean_floe_size_m = 10.0;
  const Vec2 lo{0.0, 0.0};
  const Vec2 flat{100.0, 0.0};      // no width
  const Vec2 short_hi{0.0, 100.0};  // no length
  Result<IceField> r = internal::make_field(moored, lo, flat, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().field(), FieldRef(FieldId::kIceFieldWidthM));
  r = internal::make_field(moored, lo, short_hi, nullptr);
  EXPECT_EQ(r.status().field(), FieldRef(FieldId::kIceFieldLengthM));
  Scenario towed = moored;
  towed.type = ScenarioType::kTowed;
  r = internal::make_field(towed, lo, flat, nullptr);
  EXPECT_EQ(r.status().field(), FieldRef(FieldId::kTowBasinWidthM));
  r = internal::make_field(towed, lo, short_hi, nullptr);
  EXPECT_EQ(r.status().field(), FieldRef(FieldId::kTowBasinLengthM));
  // Explicit floes are checked in the same domain, with the same fields.
  towed.ice.floes_m = {rectangle_polygon({1.0, 1.0}, {2.0, 2.0})};
  r = internal::make_field(towed, lo, flat, nullptr);
  EXPECT_EQ(r.status().field(), FieldRef(FieldId::kTowBasinWidthM));
  // Errors of other fields pass through.
  towed.ice.floes_m = {};
  towed.ice.concentration = 1.5;
  r = internal::make_field(towed, lo, {100.0, 100.0}, nullptr);
  EXPECT_EQ(r.status().field(), FieldRef(FieldId::kIceConcentration));
}

}  // namespace
}  // namespace icedem
