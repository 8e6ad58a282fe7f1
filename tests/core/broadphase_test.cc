#include "core/broadphase.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/random.h"

namespace icedem {
namespace {

constexpr double kDomainX = 1560.0;
constexpr double kDomainY = 1180.0;

struct Field {
  std::vector<Aabb> boxes;
  std::vector<uint8_t> is_large;

  void add(Aabb box, bool large = false) {
    boxes.push_back(box);
    is_large.push_back(large ? 1 : 0);
  }
  void add(double x0, double y0, double x1, double y1, bool large = false) {
    add(Aabb{{x0, y0}, {x1, y1}}, large);
  }
};

Aabb box_around(Vec2 c, double w, double h) {
  return Aabb{{c.x - 0.5 * w, c.y - 0.5 * h}, {c.x + 0.5 * w, c.y + 0.5 * h}};
}

// `n` floe boxes with sides uniform in [size_lo, size_hi), centres uniform in the
// domain (or squeezed towards x = 0 when `graded`, so density varies across the field).
void add_floes(Field* f, Rng* rng, int n, double size_lo, double size_hi, double width,
               double height, bool graded = false) {
  for (int k = 0; k < n; ++k) {
    double u = rng->uniform();
    if (graded) u = u * u;
    const Vec2 c{u * width, rng->uniform() * height};
    f->add(box_around(c, rng->uniform(size_lo, size_hi), rng->uniform(size_lo, size_hi)));
  }
}

// A 70 m structure in the middle and walls 10 m thick along the four edges.
void add_structure_and_walls(Field* f) {
  f->add(box_around({0.5 * kDomainX, 0.5 * kDomainY}, 70.0, 70.0), true);
  f->add(0.0, -10.0, kDomainX, 0.0, true);
  f->add(0.0, kDomainY, kDomainX, kDomainY + 10.0, true);
  f->add(-10.0, 0.0, 0.0, kDomainY, true);
  f->add(kDomainX, 0.0, kDomainX + 10.0, kDomainY, true);
}

// Moves the large bodies to pseudo-random positions in the index order, so that body
// indices and small/large positions do not coincide.
void shuffle(Field* f, uint64_t seed) {
  Rng rng(seed);
  for (std::size_t k = f->boxes.size(); k > 1; --k) {
    const auto j = static_cast<std::size_t>(rng.below(k));
    std::swap(f->boxes[k - 1], f->boxes[j]);
    std::swap(f->is_large[k - 1], f->is_large[j]);
  }
}

std::vector<BodyPair> grid_pairs(const Field& f) {
  BroadPhase bp;
  std::vector<BodyPair> pairs;
  bp.find_pairs(f.boxes, f.is_large, &pairs);
  return pairs;
}

void expect_well_formed(const std::vector<BodyPair>& pairs, const Field& f) {
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    ASSERT_LT(pairs[k].first, pairs[k].second);
    ASSERT_LT(pairs[k].second, f.boxes.size());
    ASSERT_FALSE(f.is_large[pairs[k].first] != 0 && f.is_large[pairs[k].second] != 0);
    if (k > 0) {
      ASSERT_TRUE(pairs[k - 1] < pairs[k]) << "unsorted or duplicate at " << k;
    }
  }
}

// find_pairs equals the brute force; returns the number of pairs.
std::size_t expect_matches_brute_force(const Field& f) {
  const std::vector<BodyPair> expected = find_pairs_brute_force(f.boxes, f.is_large);
  const std::vector<BodyPair> actual = grid_pairs(f);
  expect_well_formed(actual, f);
  EXPECT_EQ(actual.size(), expected.size());
  EXPECT_TRUE(actual == expected);
  if (actual != expected) {
    // Report the first difference to make the failure readable.
    std::vector<BodyPair> missing, extra;
    std::set_difference(expected.begin(), expected.end(), actual.begin(), actual.end(),
                        std::back_inserter(missing));
    std::set_difference(actual.begin(), actual.end(), expected.begin(), expected.end(),
                        std::back_inserter(extra));
    if (!missing.empty()) {
      ADD_FAILURE() << missing.size() << " missing, e.g. (" << missing[0].first << ", "
                    << missing[0].second << ")";
    }
    if (!extra.empty()) {
      ADD_FAILURE() << extra.size() << " extra, e.g. (" << extra[0].first << ", " << extra[0].second
                    << ")";
    }
  }
  return expected.size();
}

// ---------------------------------------------------------------- brute force itself

TEST(BroadPhaseBruteForce, SmallHandCheckedField) {
  Field f;
  f.add(0, 0, 2, 2);            // 0
  f.add(1, 1, 3, 3);            // 1: overlaps 0
  f.add(3, 0, 4, 1);            // 2: touches 1 at its corner (3, 1) only
  f.add(10, 10, 11, 11);        // 3: alone
  f.add(-5, -5, 20, -4, true);  // 4: large, touches nothing
  f.add(-5, 0, -4, 20, true);   // 5: large
  f.add(-4, 0, 0, 0.5, false);  // 6: touches 5 (x = -4) and 0 (x = 0)
  f.add(-5, -4, -4, 0, true);   // 7: large, touches 4 and 5 (large-large, not reported)
  const std::vector<BodyPair> pairs = find_pairs_brute_force(f.boxes, f.is_large);
  const std::vector<BodyPair> expected = {{0, 1}, {0, 6}, {1, 2}, {5, 6}, {6, 7}};
  EXPECT_EQ(pairs, expected);
  EXPECT_EQ(grid_pairs(f), expected);
}

// ---------------------------------------------------------------- random fields

TEST(BroadPhase, MatchesBruteForceOnFloeFieldsOfVaryingDensity) {
  uint64_t seed = 1;
  for (const int n : {200, 800, 2000, 4000}) {
    for (const bool graded : {false, true}) {
      Rng rng(seed++);
      Field f;
      add_floes(&f, &rng, n, 20.0, 80.0, kDomainX, kDomainY, graded);
      SCOPED_TRACE(testing::Message() << "n = " << n << ", graded = " << graded);
      const std::size_t count = expect_matches_brute_force(f);
      EXPECT_GT(count, 0u);
    }
  }
}

TEST(BroadPhase, MatchesBruteForceWithStructureAndWalls) {
  for (const uint64_t seed : {11u, 12u, 13u}) {
    Rng rng(seed);
    Field f;
    add_floes(&f, &rng, 2000, 20.0, 80.0, kDomainX, kDomainY);
    add_structure_and_walls(&f);
    shuffle(&f, seed + 100);
    SCOPED_TRACE(testing::Message() << "seed = " << seed);
    const std::vector<BodyPair> expected = find_pairs_brute_force(f.boxes, f.is_large);
    // Each large body must be in some pair, or the test would not exercise them.
    for (std::size_t k = 0; k < f.boxes.size(); ++k) {
      if (f.is_large[k] == 0) continue;
      const bool found = std::any_of(expected.begin(), expected.end(),
                                     [&](BodyPair p) { return p.first == k || p.second == k; });
      EXPECT_TRUE(found) << "large body " << k << " touches no floe";
    }
    expect_matches_brute_force(f);
  }
}

TEST(BroadPhase, MatchesBruteForceWithWidelyVaryingSizes) {
  for (const uint64_t seed : {21u, 22u}) {
    Rng rng(seed);
    Field f;
    for (int k = 0; k < 1500; ++k) {
      const Vec2 c{rng.uniform(0.0, kDomainX), rng.uniform(0.0, kDomainY)};
      f.add(box_around(c, rng.log_uniform(0.2, 250.0), rng.log_uniform(0.2, 250.0)));
    }
    // Long thin small bodies as well.
    f.add(100.0, 500.0, 400.0, 501.0);
    f.add(700.0, 100.0, 701.0, 900.0);
    add_structure_and_walls(&f);
    shuffle(&f, seed);
    SCOPED_TRACE(testing::Message() << "seed = " << seed);
    EXPECT_GT(expect_matches_brute_force(f), 0u);
  }
}

TEST(BroadPhase, MatchesBruteForceOnSparseHugeField) {
  Rng rng(31);
  Field f;
  // A few bodies scattered over 10^7 m, a tight cluster of overlapping ones, and two
  // tiny boxes very far apart: without the cell-count guard this grid would have
  // ~10^22 cells.
  add_floes(&f, &rng, 60, 5.0, 30.0, 1e7, 1e7);
  for (int k = 0; k < 40; ++k) {
    f.add(box_around({5e6 + rng.uniform(0.0, 50.0), 3e6 + rng.uniform(0.0, 50.0)}, 10.0, 10.0));
  }
  f.add(box_around({-1e8, -1e8}, 1e-3, 1e-3));
  f.add(box_around({1e8, 1e8}, 1e-3, 1e-3));
  shuffle(&f, 32);
  EXPECT_GT(expect_matches_brute_force(f), 0u);
}

TEST(BroadPhase, GuardKeepsGridSmallForTwoTinyFarApartBoxes) {
  Field f;
  f.add(box_around({0.0, 0.0}, 1e-6, 1e-6));
  f.add(box_around({1e12, -1e12}, 1e-6, 1e-6));
  f.add(box_around({1e12, -1e12}, 1e-6, 1e-6));  // coincides with the previous one
  const std::vector<BodyPair> expected = {{1, 2}};
  EXPECT_EQ(grid_pairs(f), expected);
}

TEST(BroadPhase, MatchesBruteForceFarFromOrigin) {
  // Large coordinates, small boxes: the cell-index rounding must not separate
  // touching neighbours.
  Rng rng(41);
  Field f;
  for (int k = 0; k < 1000; ++k) {
    const Vec2 c{3.7e6 + rng.uniform(0.0, 400.0), -2.1e6 + rng.uniform(0.0, 300.0)};
    f.add(box_around(c, rng.uniform(2.0, 8.0), rng.uniform(2.0, 8.0)));
  }
  EXPECT_GT(expect_matches_brute_force(f), 0u);
}

TEST(BroadPhase, RoundingDoesNotSeparateTouchingBoxes) {
  // Found by search: with a cell of exactly the largest box extent, rounding of the
  // centres puts the touching boxes 1 and 2 two cells apart (0 and 2).
  Field f;
  const double y0 = 0.0, y1 = 0.001;
  f.add(5337927.9073868813, y0, 5337927.9113223348, y1);  // 0: defines the grid origin
  f.add(5337927.9113223348, y0, 5337927.9152577883, y1);  // 1
  f.add(5337927.9152577883, y0, 5337927.9191932417, y1);  // 2: touches 1 at x = 5337927.91525...
  const std::vector<BodyPair> expected = {{0, 1}, {1, 2}};
  EXPECT_EQ(find_pairs_brute_force(f.boxes, f.is_large), expected);
  EXPECT_EQ(grid_pairs(f), expected);
}

// ---------------------------------------------------------------- edge cases

TEST(BroadPhase, NoBodies) {
  BroadPhase bp;
  std::vector<BodyPair> pairs = {{0, 1}};  // must be cleared
  bp.find_pairs({}, {}, &pairs);
  EXPECT_TRUE(pairs.empty());
  EXPECT_TRUE(find_pairs_brute_force({}, {}).empty());
}

TEST(BroadPhase, OneBody) {
  for (const bool large : {false, true}) {
    Field f;
    f.add(0, 0, 1, 1, large);
    EXPECT_TRUE(grid_pairs(f).empty());
    EXPECT_TRUE(find_pairs_brute_force(f.boxes, f.is_large).empty());
  }
}

TEST(BroadPhase, AllLargeGivesNoPairs) {
  Field f;
  add_structure_and_walls(&f);            // the walls touch at the corners
  f.add(0, 0, kDomainX, kDomainY, true);  // overlaps all of them
  EXPECT_TRUE(grid_pairs(f).empty());
  EXPECT_TRUE(find_pairs_brute_force(f.boxes, f.is_large).empty());
}

TEST(BroadPhase, AllSmallOverlappingEachOther) {
  Field f;
  for (int k = 0; k < 30; ++k) f.add(0.1 * k, 0.0, 0.1 * k + 5.0, 5.0);
  const std::vector<BodyPair> pairs = grid_pairs(f);
  EXPECT_EQ(pairs.size(), 30u * 29u / 2u);
  expect_matches_brute_force(f);
}

TEST(BroadPhase, IdenticalAndDegenerateBoxes) {
  Field f;
  for (int k = 0; k < 5; ++k) f.add(2, 2, 3, 3);  // identical
  for (int k = 0; k < 4; ++k) f.add(7, 7, 7, 7);  // points at the same place
  f.add(3, 3, 3, 3);                              // a point on the corner of the first five
  f.add(0, 5, 10, 5);                             // a zero-height segment
  f.add(5, 0, 5, 10);                             // a zero-width segment crossing it
  f.add(7, 0, 7, 9, true);                        // large segment through the points
  expect_matches_brute_force(f);
  const std::vector<BodyPair> pairs = grid_pairs(f);
  EXPECT_TRUE(std::find(pairs.begin(), pairs.end(), BodyPair{0, 9}) != pairs.end());
  EXPECT_TRUE(std::find(pairs.begin(), pairs.end(), BodyPair{10, 11}) != pairs.end());
  EXPECT_TRUE(std::find(pairs.begin(), pairs.end(), BodyPair{5, 12}) != pairs.end());
}

TEST(BroadPhase, AllPointsAtOrigin) {
  Field f;
  for (int k = 0; k < 4; ++k) f.add(0, 0, 0, 0);
  EXPECT_EQ(grid_pairs(f).size(), 6u);
}

TEST(BroadPhase, TilingWithSharedEdgesAndCorners) {
  // 10 x 10 squares of exactly the cell-defining size, sharing edges and corners: every
  // horizontal, vertical and diagonal neighbour counts.
  for (const double origin : {0.0, -1234.5678, 9.87e5}) {
    for (const double side : {1.0, 0.1, 37.0}) {
      Field f;
      for (int j = 0; j < 10; ++j) {
        for (int i = 0; i < 10; ++i) {
          f.add(origin + side * i, origin + side * j, origin + side * (i + 1),
                origin + side * (j + 1));
        }
      }
      SCOPED_TRACE(testing::Message() << "origin = " << origin << ", side = " << side);
      // 90 horizontal + 90 vertical + 2 x 81 diagonal neighbours. Shared coordinates are
      // computed by the same expression, so they are equal even where they round.
      EXPECT_EQ(expect_matches_brute_force(f), 342u);
    }
  }
}

TEST(BroadPhase, TouchingAcrossCellBoundaries) {
  // Two columns of boxes of the largest size touching at x = 0 exactly, and a small
  // box bridging them at the corner only.
  Field f;
  for (int k = 0; k < 20; ++k) {
    f.add(-50.0, 50.0 * k, 0.0, 50.0 * k + 50.0);
    f.add(0.0, 50.0 * k, 50.0, 50.0 * k + 50.0);
  }
  f.add(50.0, 1000.0, 51.0, 1001.0);  // touches the top-right box at its corner
  expect_matches_brute_force(f);
}

TEST(BroadPhase, LargeBodyTouchingFloeEdges) {
  Field f;
  f.add(0, 0, 100, 10, true);   // 0: wall
  f.add(0, 10, 5, 15);          // 1: on the wall's top edge
  f.add(100, -5, 105, 0);       // 2: touching the wall's corner
  f.add(20, 10.001, 25, 12);    // 3: just above: no contact
  f.add(40, 12, 45, 20, true);  // 4: large, touches only 5
  f.add(45, 20, 50, 25);        // 5: corner of 4
  const std::vector<BodyPair> expected = {{0, 1}, {0, 2}, {4, 5}};
  EXPECT_EQ(grid_pairs(f), expected);
  expect_matches_brute_force(f);
}

TEST(BroadPhase, PairsUseBodyIndicesWithLargeBodiesInterleaved) {
  Field f;
  f.add(0, 0, 10, 10, true);   // 0
  f.add(20, 0, 21, 1);         // 1: alone
  f.add(5, 5, 6, 6);           // 2: in 0
  f.add(-1, -1, 30, 0, true);  // 3: touches 0 (large-large) and 1 (bottom edge at y = 0)
  f.add(5.5, 5.5, 7, 7);       // 4: overlaps 2 and lies in 0
  const std::vector<BodyPair> expected = {{0, 2}, {0, 4}, {1, 3}, {2, 4}};
  EXPECT_EQ(grid_pairs(f), expected);
}

// ---------------------------------------------------------------- reuse, determinism

TEST(BroadPhase, ReusedObjectGivesSameAnswers) {
  std::vector<Field> fields(3);
  Rng rng(51);
  add_floes(&fields[0], &rng, 3000, 20.0, 80.0, kDomainX, kDomainY);
  add_structure_and_walls(&fields[0]);
  add_floes(&fields[1], &rng, 50, 1.0, 5.0, 1e6, 1e3);
  add_floes(&fields[2], &rng, 500, 20.0, 80.0, 400.0, 400.0);

  BroadPhase bp;
  std::vector<BodyPair> pairs;
  std::vector<std::vector<BodyPair>> first(fields.size());
  for (int round = 0; round < 3; ++round) {
    for (std::size_t k = 0; k < fields.size(); ++k) {
      bp.find_pairs(fields[k].boxes, fields[k].is_large, &pairs);
      if (round == 0) {
        first[k] = pairs;
        EXPECT_EQ(pairs, find_pairs_brute_force(fields[k].boxes, fields[k].is_large));
      } else {
        EXPECT_EQ(pairs, first[k]) << "field " << k << ", round " << round;
      }
      // The same field twice in a row, too.
      bp.find_pairs(fields[k].boxes, fields[k].is_large, &pairs);
      EXPECT_EQ(pairs, first[k]);
    }
  }
  // A fresh object agrees.
  for (std::size_t k = 0; k < fields.size(); ++k) EXPECT_EQ(grid_pairs(fields[k]), first[k]);
}

// ---------------------------------------------------------------- algorithmic cost

TEST(BroadPhase, BoxTestsPerBodyBoundedForUniformField) {
  // n equal 40 m squares, random centres, total box area half the domain. With cells of
  // ~40 m each holds ~0.5 boxes and the half neighbourhood (4.5 cells) gives ~2.3 tests
  // per body; all-pairs would give n / 2, an over-large cell several times more.
  for (const int n : {1000, 10000}) {
    const double side = 40.0;
    const double domain = std::sqrt(2.0 * n) * side;
    Rng rng(61 + static_cast<uint64_t>(n));
    Field f;
    for (int k = 0; k < n; ++k) {
      f.add(box_around({rng.uniform(0.0, domain), rng.uniform(0.0, domain)}, side, side));
    }
    BroadPhase bp;
    std::vector<BodyPair> pairs;
    bp.find_pairs(f.boxes, f.is_large, &pairs);
    SCOPED_TRACE(testing::Message() << "n = " << n);
    EXPECT_GT(bp.last_box_tests(), pairs.size());
    EXPECT_LT(bp.last_box_tests(), 5u * static_cast<uint64_t>(n));
    if (n <= 1000) {
      EXPECT_EQ(pairs, find_pairs_brute_force(f.boxes, f.is_large));
    }
    RecordProperty("box_tests_n" + std::to_string(n), std::to_string(bp.last_box_tests()));
  }
}

TEST(BroadPhase, BoxTestsCountLargeBodiesAgainstEverySmallOne) {
  Field f;
  for (int k = 0; k < 10; ++k) f.add(100.0 * k, 0, 100.0 * k + 1, 1);  // far apart
  f.add(0, -10, 1000, -5, true);
  f.add(0, 10, 1000, 15, true);
  BroadPhase bp;
  std::vector<BodyPair> pairs;
  bp.find_pairs(f.boxes, f.is_large, &pairs);
  EXPECT_TRUE(pairs.empty());
  // 2 large x 10 small, plus small-small tests only between neighbouring cells (the
  // cells here are ~1 m and the floes 100 m apart, but the cell-count guard merges
  // cells, so just bound it).
  EXPECT_GE(bp.last_box_tests(), 20u);
  EXPECT_LE(bp.last_box_tests(), 20u + 45u);
}

// ---------------------------------------------------------------- candidate list

// A drifting pack: a structure and four walls first (as World numbers them), then `n`
// floe boxes of 20-80 m, each floe moving with its own velocity and growing or
// shrinking its box a little (a turning floe), the structure drifting slowly, the
// walls fixed.
struct MovingField {
  Field field;
  std::vector<Vec2> velocity_m_s;

  MovingField(int n, uint64_t seed) {
    Rng rng(seed);
    add_structure_and_walls(&field);
    velocity_m_s = {{0.1, 0.05}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
    add_floes(&field, &rng, n, 20.0, 80.0, kDomainX, kDomainY);
    while (velocity_m_s.size() < field.boxes.size()) {
      velocity_m_s.push_back({rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)});
    }
  }
  void advance(double dt_s, Rng* rng) {
    for (std::size_t k = 0; k < field.boxes.size(); ++k) {
      Aabb& b = field.boxes[k];
      const Vec2 d = dt_s * velocity_m_s[k];
      const double turn = field.is_large[k] != 0 ? 0.0 : rng->uniform(-0.01, 0.01);
      b.lo = b.lo + d - Vec2{turn, turn};
      b.hi = b.hi + d + Vec2{turn, turn};
    }
  }
};

TEST(SkinBroadPhase, EqualsGridAndBruteForceOnEveryStepOfAMovingPack) {
  MovingField moving(1500, 71);
  Rng rng(72);
  SkinBroadPhase skin;
  BroadPhase grid;
  std::vector<BodyPair> from_skin, from_grid;
  constexpr int kSteps = 400;
  constexpr double kDt = 0.25;  // s: 0.25 m a step at 1 m/s, a margin's worth in ~10 steps
  for (int step = 0; step < kSteps; ++step) {
    moving.advance(kDt, &rng);
    const Field& f = moving.field;
    skin.find_pairs(f.boxes, f.is_large, &from_skin);
    grid.find_pairs(f.boxes, f.is_large, &from_grid);
    ASSERT_EQ(from_skin, from_grid) << "step " << step;
    if (step % 50 == 0) {
      ASSERT_EQ(from_skin, find_pairs_brute_force(f.boxes, f.is_large)) << "step " << step;
    }
  }
  // The list was both kept and rebuilt: the mean box side is 50 m, so the margin
  // (5% of it) is 2.5 m, which a floe at up to sqrt(2) m/s leaves after at least
  // 2.5 / (sqrt(2) * 0.25) ~ 7 steps; the fastest of 1,500 floes sets the pace.
  EXPECT_EQ(skin.calls(), uint64_t{kSteps});
  EXPECT_GT(skin.rebuilds(), uint64_t{kSteps / 20});
  EXPECT_LT(skin.rebuilds(), uint64_t{kSteps / 4});
  EXPECT_NEAR(skin.margin_m(), 2.5, 0.1);
  EXPECT_GT(skin.candidate_count(), from_grid.size());
}

// World's use of the halves: keeps() asked over consecutive ranges of the bodies and
// ANDed, update() given the answer, filter() run over consecutive ranges of the
// candidates and the pieces joined in order. Each step's pairs and places are the brute
// force's, including a step where one body jumps (only its range's keeps() sees it), a
// step where a mark changes while every box is kept, and one with fewer bodies. The
// pieces are filtered last first, each into its own slots, as threads may take them in
// any order: a piece's result must not depend on which ran before it.
std::vector<BodyPair> pieces(const SkinBroadPhase& skin, const Field& f, std::size_t piece,
                             std::vector<uint32_t>* places) {
  const std::size_t count = skin.candidate_count();
  const std::size_t parts = (count + piece - 1) / piece;
  std::vector<std::vector<BodyPair>> part(parts, std::vector<BodyPair>(piece));
  std::vector<std::vector<uint32_t>> part_places(parts, std::vector<uint32_t>(piece));
  for (std::size_t p = parts; p-- > 0;) {
    const std::size_t from = p * piece;
    const std::size_t n = skin.filter(f.boxes, from, std::min(count, from + piece), part[p].data(),
                                      part_places[p].data());
    part[p].resize(n);
    part_places[p].resize(n);
  }
  std::vector<BodyPair> pairs;
  places->clear();
  for (std::size_t p = 0; p < parts; ++p) {
    pairs.insert(pairs.end(), part[p].begin(), part[p].end());
    places->insert(places->end(), part_places[p].begin(), part_places[p].end());
  }
  return pairs;
}

bool kept_in_ranges(const SkinBroadPhase& skin, const Field& f, std::size_t range) {
  bool every = true;
  for (std::size_t from = 0; from < f.boxes.size(); from += range) {
    every = skin.keeps(f.boxes, from, std::min(f.boxes.size(), from + range)) && every;
  }
  return every;
}

TEST(SkinBroadPhase, RangesOfKeepsAndFilterGiveTheBruteForcePairs) {
  MovingField moving(1500, 93);
  Rng rng(94);
  SkinBroadPhase skin;
  std::vector<uint32_t> places;
  uint64_t rebuilds_seen = 0;
  for (int step = 0; step < 30; ++step) {
    moving.advance(0.25, &rng);
    Field& f = moving.field;
    if (step == 10) {
      // One floe jumps far: only the range that holds it answers false.
      const std::size_t k = f.boxes.size() / 3;
      f.boxes[k].lo = f.boxes[k].lo + Vec2{500.0, 0.0};
      f.boxes[k].hi = f.boxes[k].hi + Vec2{500.0, 0.0};
      EXPECT_FALSE(kept_in_ranges(skin, f, 256));
    }
    if (step == 20) f.is_large[f.boxes.size() - 1] = 1;  // a mark changes, boxes kept
    const uint64_t before = skin.rebuilds();
    skin.update(f.boxes, f.is_large, kept_in_ranges(skin, f, 256));
    if (step == 10 || step == 20) {
      EXPECT_EQ(skin.rebuilds(), before + 1) << "step " << step;
    }
    rebuilds_seen = skin.rebuilds();
    const std::vector<BodyPair> got = pieces(skin, f, 700, &places);
    ASSERT_EQ(got, find_pairs_brute_force(f.boxes, f.is_large)) << "step " << step;
    for (std::size_t k = 0; k < got.size(); ++k) ASSERT_EQ(skin.candidates()[places[k]], got[k]);
  }
  EXPECT_GT(rebuilds_seen, 2u);
  // A range past the boxes of the last rebuild is not kept.
  EXPECT_FALSE(skin.keeps(moving.field.boxes, 0, moving.field.boxes.size() + 1));
  // Fewer bodies than at the last rebuild: every box left is kept, and update() itself
  // sees that the count changed.
  Field fewer = moving.field;
  fewer.boxes.pop_back();
  fewer.is_large.pop_back();
  EXPECT_TRUE(kept_in_ranges(skin, fewer, 256));
  const uint64_t before = skin.rebuilds();
  skin.update(fewer.boxes, fewer.is_large, kept_in_ranges(skin, fewer, 256));
  EXPECT_EQ(skin.rebuilds(), before + 1);
  EXPECT_EQ(pieces(skin, fewer, 700, &places), find_pairs_brute_force(fewer.boxes, fewer.is_large));
}

// A pair keeps its place in the candidate list from step to step until a rebuild (what
// World's memory of separating lines relies on), and the pieces give the same pairs
// whatever their size.
TEST(SkinBroadPhase, APairKeepsItsPlaceUntilARebuild) {
  MovingField moving(4000, 91);
  Rng rng(92);
  SkinBroadPhase skin;
  std::vector<uint32_t> places, other_places;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> place_of;  // since the last rebuild
  uint64_t rebuilds = 0;
  int kept_places = 0;
  for (int step = 0; step < 40; ++step) {
    moving.advance(0.25, &rng);
    const Field& f = moving.field;
    skin.update(f.boxes, f.is_large);
    const std::vector<BodyPair> got = pieces(skin, f, skin.candidate_count() + 1, &places);
    ASSERT_EQ(pieces(skin, f, 8192, &other_places), got) << "step " << step;
    ASSERT_EQ(other_places, places) << "step " << step;
    for (std::size_t k = 0; k < got.size(); ++k) ASSERT_EQ(skin.candidates()[places[k]], got[k]);
    // The brute force on a few steps (it is quadratic in the 4,000 bodies).
    if (step % 13 == 0) {
      ASSERT_EQ(got, find_pairs_brute_force(f.boxes, f.is_large)) << "step " << step;
    }
    if (skin.rebuilds() != rebuilds) {
      place_of.clear();
      rebuilds = skin.rebuilds();
    }
    for (std::size_t k = 0; k < got.size(); ++k) {
      const auto [it, inserted] = place_of.try_emplace({got[k].first, got[k].second}, places[k]);
      if (!inserted) {
        ASSERT_EQ(it->second, places[k]) << "step " << step;
        ++kept_places;
      }
    }
  }
  EXPECT_GT(skin.candidate_count(), std::size_t{2 * 8192});  // several pieces of 8192
  EXPECT_GT(kept_places, 10000);                             // places compared across steps
  EXPECT_GT(skin.rebuilds(), 1u);
}

TEST(SkinBroadPhase, RebuildsWhenABodyJumpsOrTheBodiesChange) {
  Field f;
  f.add(0, 0, 10, 10);
  f.add(20, 0, 30, 10);
  f.add(0, 20, 10, 30);
  SkinBroadPhase skin;
  std::vector<BodyPair> pairs;
  skin.find_pairs(f.boxes, f.is_large, &pairs);
  EXPECT_TRUE(pairs.empty());
  EXPECT_EQ(skin.rebuilds(), 1u);
  EXPECT_DOUBLE_EQ(skin.margin_m(), 0.5);  // 5% of the 10 m sides

  // Beyond the margin: rebuilt, and the pair that now touches is found.
  f.boxes[1] = {{10.0, 0.0}, {20.0, 10.0}};  // was 20-30: too far, jumped 10 m
  skin.find_pairs(f.boxes, f.is_large, &pairs);
  EXPECT_EQ(skin.rebuilds(), 2u);
  EXPECT_EQ(pairs, (std::vector<BodyPair>{{0, 1}}));
  // Within the margin: kept, and the pair is found from the list.
  f.boxes[1] = {{10.4, 0.0}, {20.4, 10.0}};  // 0.4 m: inside the grown box
  skin.find_pairs(f.boxes, f.is_large, &pairs);
  EXPECT_EQ(skin.rebuilds(), 2u);
  EXPECT_TRUE(pairs.empty());
  f.boxes[1] = {{10.0, 0.0}, {20.0, 10.0}};  // back to touching (touching counts)
  skin.find_pairs(f.boxes, f.is_large, &pairs);
  EXPECT_EQ(skin.rebuilds(), 2u);
  EXPECT_EQ(pairs, (std::vector<BodyPair>{{0, 1}}));

  // Marks changed: 0 and 1 both large now, a pair never reported.
  f.is_large[0] = 1;
  f.is_large[1] = 1;
  skin.find_pairs(f.boxes, f.is_large, &pairs);
  EXPECT_EQ(skin.rebuilds(), 3u);
  EXPECT_TRUE(pairs.empty());

  // A body more (or fewer): rebuilt.
  f.add(5, 5, 25, 25);
  skin.find_pairs(f.boxes, f.is_large, &pairs);
  EXPECT_EQ(skin.rebuilds(), 4u);
  EXPECT_EQ(pairs, find_pairs_brute_force(f.boxes, f.is_large));
  EXPECT_EQ(pairs.size(), 3u);  // the new floe touches all three

  // No bodies at all.
  const Field empty;
  skin.find_pairs(empty.boxes, empty.is_large, &pairs);
  EXPECT_TRUE(pairs.empty());
}

}  // namespace
}  // namespace icedem
