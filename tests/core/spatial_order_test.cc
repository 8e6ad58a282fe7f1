// core/spatial_order: the Z-order numbering of floes (numerics.spatial_order).
#include "core/spatial_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "core/ice_field.h"
#include "core/polygon.h"
#include "core/run.h"
#include "support/moored_scenarios.h"

namespace icedem {
namespace {

std::vector<Vec2> unit_square_at(int ix, int iy) {
  const double x = ix, y = iy;
  return {{x, y}, {x + 1.0, y}, {x + 1.0, y + 1.0}, {x, y + 1.0}};
}

// Unit squares on a 4 x 4 grid (the cell is then 1 and square (ix, iy) is in cell (ix,
// iy)), given in a shuffled order: the order is the Z curve, x the low bit of each
// pair: (0,0) (1,0) (0,1) (1,1), then the block to the east, then the two above.
TEST(SpatialOrder, UnitSquaresComeInZOrder) {
  const int shuffled[16][2] = {{3, 2}, {0, 0}, {2, 1}, {1, 3}, {0, 2}, {3, 3}, {1, 0}, {2, 3},
                               {0, 1}, {3, 0}, {1, 2}, {2, 0}, {0, 3}, {1, 1}, {3, 1}, {2, 2}};
  std::vector<std::vector<Vec2>> floes;
  for (const auto& c : shuffled) floes.push_back(unit_square_at(c[0], c[1]));
  const int expected[16][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 0}, {3, 0}, {2, 1}, {3, 1},
                               {0, 2}, {1, 2}, {0, 3}, {1, 3}, {2, 2}, {3, 2}, {2, 3}, {3, 3}};
  sort_floes_spatially(&floes);
  ASSERT_EQ(floes.size(), 16u);
  for (size_t k = 0; k < 16; ++k) {
    EXPECT_EQ(floes[k][0].x, expected[k][0]) << k;
    EXPECT_EQ(floes[k][0].y, expected[k][1]) << k;
  }
}

// Floes sharing a cell keep their given order (the numbering is a pure function of
// the outlines, with no tie left to the sort).
TEST(SpatialOrder, FloesInOneCellKeepTheirOrder) {
  // One square sets the cell to 1; three small triangles all in cell (0, 0), and one
  // in cell (1, 0) listed first.
  std::vector<std::vector<Vec2>> floes = {{{1.2, 0.1}, {1.3, 0.1}, {1.2, 0.2}},
                                          {{0.5, 0.5}, {0.6, 0.5}, {0.5, 0.6}},
                                          {{0.1, 0.1}, {0.2, 0.1}, {0.1, 0.2}},
                                          unit_square_at(5, 5),
                                          {{0.3, 0.3}, {0.4, 0.3}, {0.3, 0.4}}};
  // Centres relative to the lowest (0.15, 0.15): the three triangles in cell (0, 0),
  // the first in cell (1, 0), the square in cell (5, 5).
  EXPECT_EQ(spatial_order(floes), (std::vector<size_t>{1, 2, 4, 0, 3}));
}

// On a generated field the numbering is a permutation, and consecutive floes are
// neighbours: the Z curve steps mostly to an adjacent cell (a cell being the largest
// floe's box side, about 1.7 mean floe sizes here, and within a cell less), where the generator's
// order jumps about a third of the domain (the mean distance of two random points in a square of
// side L is 0.52 L).
TEST(SpatialOrder, ConsecutiveFloesOfAGeneratedFieldAreNeighbours) {
  IceFieldSpec spec;
  spec.lo = {0.0, 0.0};
  spec.hi = {2000.0, 2000.0};
  const IceField field = generate_ice_field(spec).value();
  const size_t n = field.floes.size();
  ASSERT_GT(n, 500u);
  std::vector<size_t> order = spatial_order(field.floes);
  std::vector<size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<size_t> identity(n);
  std::iota(identity.begin(), identity.end(), size_t{0});
  EXPECT_EQ(sorted, identity);
  const auto mean_step = [&](auto index) {
    double sum = 0.0;
    for (size_t k = 1; k < n; ++k) {
      sum += norm(polygon_centroid(field.floes[index(k)]) -
                  polygon_centroid(field.floes[index(k - 1)]));
    }
    return sum / static_cast<double>(n - 1);
  };
  const double given = mean_step([](size_t k) { return k; });
  const double ordered = mean_step([&](size_t k) { return order[k]; });
  EXPECT_GT(given, 0.4 * 2000.0);                   // random: about 0.52 L
  EXPECT_LT(ordered, 4.0 * spec.mean_floe_size_m);  // Z curve: about one cell
}

// A run with numerics.spatial_order has the same floes, only numbered otherwise: its
// first frame holds the same outlines, bit for bit, in another order.
TEST(SpatialOrder, ARunHasTheSameFloesInAnotherOrder) {
  Scenario s = test::small_field_moored(400.0, 1.0);
  s.output.frames = 2;
  Result<RunResult> plain = run_scenario(s, nullptr);
  s.numerics.spatial_order = true;
  Result<RunResult> ordered = run_scenario(s, nullptr);
  ASSERT_TRUE(plain.ok() && ordered.ok());
  std::vector<std::vector<Vec2>> a = plain->frames.at(0).floes;
  std::vector<std::vector<Vec2>> b = ordered->frames.at(0).floes;
  ASSERT_GT(a.size(), 30u);
  EXPECT_NE(a, b);  // the option did renumber
  const auto by_first_vertex = [](const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
    return p[0].x != q[0].x ? p[0].x < q[0].x : p[0].y < q[0].y;
  };
  std::sort(a.begin(), a.end(), by_first_vertex);
  std::sort(b.begin(), b.end(), by_first_vertex);
  EXPECT_EQ(a, b);
  EXPECT_EQ(plain->summary.ice_field->floes, ordered->summary.ice_field->floes);
}

}  // namespace
}  // namespace icedem
