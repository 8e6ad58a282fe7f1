// The selectable readings of the contact law (docs/model.md §2): the length scale of
// a wall and of a structure, and the normal damping, each against a hand calculation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "core/contact.h"
#include "core/polygon.h"

namespace icedem {
namespace {

std::vector<Vec2> square(Vec2 centre, double side) {
  return rectangle_polygon(centre - Vec2{side / 2, side / 2}, centre + Vec2{side / 2, side / 2});
}

// Eq. 17 written out: zeta_n = -ln e / sqrt(pi^2 + ln^2 e).
double zeta_from_restitution(double e) {
  const double ln_e = std::log(e);
  return -ln_e / std::sqrt(std::numbers::pi * std::numbers::pi + ln_e * ln_e);
}

constexpr double kE = 1e6;       // Pa
constexpr double kH = 1.0;       // m
constexpr double kMass = 1e5;    // kg, m*
constexpr double kDt = 0.01;     // s
constexpr double kRel = 1e-12;   // relative tolerance: the hand values are exact
constexpr double kSide = 10.0;   // m, the floe's side
constexpr double kDepth = 1.0;   // m, the overlap depth
constexpr double kArea = 10.0;   // m^2, kSide * kDepth
constexpr double kChord = 10.0;  // m, l_c: the floe's face inside the wall

ContactParams bare_law() {
  ContactParams p;
  p.elastic_modulus_pa = kE;
  p.pressure_cap = false;
  return p;
}

// No area change since the last step: the area-rate damping is zero.
ContactHistory still() {
  ContactHistory h;
  h.area_prev = kArea;
  return h;
}

// The contact of i and j under `p` with no area change since the last step.
ContactResult evaluate_still(const ContactBody& i, const ContactBody& j, const PairConstants& pair,
                             const ContactParams& p) {
  ContactHistory h = still();
  return evaluate_contact(i, j, pair, ContactLaw(p), kDt, &h);
}

// An obstacle, a wall (a half-space) or a structure, and a square floe of side kSide at
// rest with its centroid at `floe_centre`, edge-on into it.
struct ObstacleCase {
  ObstacleCase(std::vector<Vec2> outline, Vec2 centroid, double area_m2, bool wall,
               Vec2 floe_centre)
      : obstacle(std::move(outline)),
        floe(square(floe_centre, kSide)),
        obstacle_body{obstacle, centroid, {}, 0.0, area_m2, wall, !wall},
        floe_body{floe, floe_centre, {}, 0.0, kSide * kSide, false} {}
  ObstacleCase(const ObstacleCase&) = delete;  // the bodies point into this case's outlines
  ObstacleCase& operator=(const ObstacleCase&) = delete;

  std::vector<Vec2> obstacle;
  std::vector<Vec2> floe;
  ContactBody obstacle_body;
  ContactBody floe_body;
  PairConstants pair{kH, kMass, 0.05};
};

// The obstacle's contact with the floe under `p`, with no area change since the last step.
ContactResult still_contact(const ObstacleCase& c, const ContactParams& p) {
  return evaluate_still(c.obstacle_body, c.floe_body, c.pair, p);
}

// The wall [0, 100] x [-50, 50] (centroid (50, 0)), and a square floe of side 10
// edge-on into it 1 m deep: centred at (-4, 0), overlap [0, 1] x [-5, 5], whose centroid
// (0.5, 0) lies r1 = 4.5 m from the floe's centroid and r2 = 49.5 m from the wall's.
struct WallCase : ObstacleCase {
  WallCase()
      : ObstacleCase(rectangle_polygon({0.0, -50.0}, {100.0, 50.0}), {50.0, 0.0}, 100.0 * 100.0,
                     true, {kDepth - kSide / 2, 0.0}) {}
};

TEST(ContactReadings, WallAsHalfSpaceUsesFourTimesTheFloesRadius) {
  ContactParams p = bare_law();
  ASSERT_EQ(p.wall_length_scale, LengthScale::kHalfSpace);  // the default
  const ContactResult r = still_contact(WallCase{}, p);
  ASSERT_TRUE(r.touching);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.area, kArea, 1e-9);
  EXPECT_NEAR(r.contact_length, kChord, 1e-9);
  const double l = 4.0 * 4.5;  // 18 m
  EXPECT_NEAR(r.normal_force, kE * kH * kArea / l, kRel * kE);
  // From the wall into the floe: -x.
  EXPECT_NEAR(r.normal.x, -1.0, 1e-12);
  EXPECT_NEAR(r.force_on_j.x, -r.normal_force, 1e-9);
}

TEST(ContactReadings, WallWithItsCentroidUsesEquationThree) {
  WallCase c;
  ContactParams p = bare_law();
  p.wall_length_scale = LengthScale::kCentroid;
  const ContactResult r = still_contact(c, p);
  ASSERT_TRUE(r.touching);
  // l = 4 r1 r2 / (r1 + r2) = 4 * 4.5 * 49.5 / 54 = 16.5 m.
  const double l = 16.5;
  EXPECT_NEAR(r.normal_force, kE * kH * kArea / l, kRel * kE);
  // The normal is still oriented by the floe, not the wall's far centroid.
  EXPECT_NEAR(r.normal.x, -1.0, 1e-12);
  // The same with the bodies the other way round: the force on j flips, not F_n.
  const ContactResult swapped = evaluate_still(c.floe_body, c.obstacle_body, c.pair, p);
  EXPECT_NEAR(swapped.normal_force, kE * kH * kArea / l, kRel * kE);
  EXPECT_NEAR(swapped.normal.x, 1.0, 1e-12);
}

// A structure 40 m square at the origin and the floe 1 m into its +x face: overlap
// [19, 20] x [-5, 5], centroid (19.5, 0); r_structure = 19.5 m, r_floe = 4.5 m.
struct StructureCase : ObstacleCase {
  StructureCase()
      : ObstacleCase(square({0.0, 0.0}, 40.0), {0.0, 0.0}, 1600.0, false,
                     {20.0 - kDepth + kSide / 2, 0.0}) {}
};

TEST(ContactReadings, StructureWithItsCentroidUsesEquationThree) {
  ContactParams p = bare_law();
  ASSERT_EQ(p.structure_length_scale, LengthScale::kCentroid);  // the default
  const ContactResult r = still_contact(StructureCase{}, p);
  ASSERT_TRUE(r.touching);
  EXPECT_NEAR(r.area, kArea, 1e-9);
  // l = 4 * 19.5 * 4.5 / 24 = 14.625 m.
  EXPECT_NEAR(r.normal_force, kE * kH * kArea / 14.625, kRel * kE);
  EXPECT_NEAR(r.normal.x, 1.0, 1e-12);
}

TEST(ContactReadings, StructureAsHalfSpaceUsesFourTimesTheFloesRadius) {
  ContactParams p = bare_law();
  p.structure_length_scale = LengthScale::kHalfSpace;
  const ContactResult r = still_contact(StructureCase{}, p);
  ASSERT_TRUE(r.touching);
  EXPECT_NEAR(r.normal_force, kE * kH * kArea / (4.0 * 4.5), kRel * kE);
  // The structure's reading leaves a wall alone, and the wall's a structure.
  const ContactResult wall = still_contact(WallCase{}, p);
  EXPECT_NEAR(wall.normal_force, kE * kH * kArea / 18.0, kRel * kE);
  p.structure_length_scale = LengthScale::kCentroid;
  p.wall_length_scale = LengthScale::kCentroid;
  const ContactResult hull = still_contact(StructureCase{}, p);
  EXPECT_NEAR(hull.normal_force, kE * kH * kArea / 14.625, kRel * kE);
}

// The floe moving at 0.3 m/s into the half-space wall (l = 18 m, l_c = 10 m).
TEST(ContactReadings, AreaRateDampingIsEquationFour) {
  WallCase c;
  c.floe_body.velocity = {0.3, 0.0};
  const ContactParams p = bare_law();
  ContactHistory h;
  const double rate = 3.0;  // m^2/s: the area grew by l_c v dt over the step
  h.area_prev = kArea - rate * kDt;
  const ContactResult r =
      evaluate_contact(c.obstacle_body, c.floe_body, c.pair, ContactLaw(p), kDt, &h);
  const double l = 18.0;
  const double spring = kE * kH * kArea / l;
  const double damp = 2.0 * zeta_from_restitution(0.1) * std::sqrt(kE * kH * kMass) / l * rate;
  EXPECT_NEAR(r.normal_force, spring + damp, 1e-9 * (spring + damp));
}

TEST(ContactReadings, NormalVelocityDampingUsesTheEdgeOnTangentStiffness) {
  WallCase c;
  ContactParams p = bare_law();
  p.damping = NormalDamping::kNormalVelocity;
  const double l = 18.0, v = 0.3;
  const double spring = kE * kH * kArea / l;
  const double k_n = kE * kH * kChord / l;  // dF_ns / dd with dA = l_c dd
  const double zeta = zeta_from_restitution(0.1);

  // Approaching at 0.3 m/s; the history's area (no change) plays no part.
  c.floe_body.velocity = {v, 0.0};
  ContactHistory h = still();
  ContactResult r = evaluate_contact(c.obstacle_body, c.floe_body, c.pair, ContactLaw(p), kDt, &h);
  const double damp = 2.0 * zeta * std::sqrt(k_n * kMass) * v;
  EXPECT_NEAR(r.normal_force, spring + damp, 1e-12 * (spring + damp));
  EXPECT_NEAR(h.area_prev, kArea, 1e-9);  // still kept, for a switch of reading

  // A moving wall counts the same (relative velocity), and a spin of the floe about
  // its centroid moves c only along the chord: no normal speed from it.
  c.floe_body.velocity = {0.1, 0.0};
  c.floe_body.yaw_rate = 0.02;
  c.obstacle_body.velocity = {-0.2, 0.0};
  h = still();
  r = evaluate_contact(c.obstacle_body, c.floe_body, c.pair, ContactLaw(p), kDt, &h);
  EXPECT_NEAR(r.normal_force, spring + damp, 1e-12 * (spring + damp));

  // Receding fast: the dashpot outweighs the spring and F_n clamps at 0 (Eq. 1a).
  c.floe_body.velocity = {-5.0, 0.0};
  c.floe_body.yaw_rate = 0.0;
  c.obstacle_body.velocity = {};
  h = still();
  r = evaluate_contact(c.obstacle_body, c.floe_body, c.pair, ContactLaw(p), kDt, &h);
  ASSERT_GT(2.0 * zeta * std::sqrt(k_n * kMass) * 5.0, spring);
  EXPECT_EQ(r.normal_force, 0.0);
}

}  // namespace
}  // namespace icedem
