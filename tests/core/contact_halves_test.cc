// World evaluates a contact in its two halves (contact_overlap, then contact_law only
// for the pairs that touch) on bodies with boxes; evaluate_contact on the same bodies
// without boxes (the plain clipper) is the reference. The two must agree to the bit on
// the result and on the updated history, touching or not. (World's framed path is
// checked against the plain clipper in clip_test.cc and, whole, by the golden hash.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "core/contact.h"
#include "core/polygon.h"

namespace icedem {
namespace {

// A double in [lo, hi) from 53 random bits (the same on every standard library, unlike
// std::uniform_real_distribution).
double uniform(std::mt19937_64& g, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(g() >> 11) * 0x1p-53;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bits(Vec2 a, Vec2 b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y);
}

void expect_same(const ContactResult& a, const ContactResult& b) {
  EXPECT_EQ(a.touching, b.touching);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.pressure_capped, b.pressure_capped);
  EXPECT_TRUE(same_bits(a.point, b.point));
  EXPECT_TRUE(same_bits(a.normal, b.normal));
  EXPECT_TRUE(same_bits(a.tangent, b.tangent));
  EXPECT_TRUE(same_bits(a.area, b.area));
  EXPECT_TRUE(same_bits(a.contact_length, b.contact_length));
  EXPECT_TRUE(same_bits(a.normal_force, b.normal_force));
  EXPECT_TRUE(same_bits(a.tangential_force, b.tangential_force));
  EXPECT_TRUE(same_bits(a.pressure_pa, b.pressure_pa));
  EXPECT_TRUE(same_bits(a.force_on_j, b.force_on_j));
}

// What World::evaluate_pairs does with the halves: a pair that does not overlap gets no
// result and loses its history.
ContactResult by_halves(const ContactBody& i, const ContactBody& j, const PairConstants& pair,
                        const ContactLaw& law, double dt, ContactHistory* history) {
  const Overlap o = contact_overlap(i, j, history->area_prev > 0.0);
  if (!(o.area > 0.0)) {
    *history = {};
    return {};
  }
  return contact_law(i, j, o, pair, law, dt, history);
}

// The same with World's form of the overlap half: the bodies as the clipper's
// FramedPolygon, with the separating-edge memory World keeps for the pair.
ContactResult by_framed_halves(const ContactBody& i, const ContactBody& j, const FramedPolygon& fi,
                               const FramedPolygon& fj, const PairConstants& pair,
                               const ContactLaw& law, double dt, ContactHistory* history,
                               uint8_t* memory) {
  const Overlap o = contact_overlap(fi, fj, history->area_prev > 0.0, memory);
  if (!(o.area > 0.0)) {
    *history = {};
    return {};
  }
  return contact_law(i, j, o, pair, law, dt, history);
}

// A frame for an outline given in the world: origin at its centroid, no rotation, as
// World::add_body sets one up (local outline = world outline - centroid).
struct Framed {
  std::vector<Vec2> local;
  std::vector<double> nx, ny, offset, inverse_length;  // one element of padding each
  PolygonFrame frame;
  explicit Framed(const std::vector<Vec2>& world) {
    const Vec2 c = polygon_centroid(world);
    for (const Vec2 v : world) {
      local.push_back(v - c);
      frame.radius = std::max(frame.radius, norm(v - c));
    }
    for (auto* v : {&nx, &ny, &offset, &inverse_length}) v->assign(world.size() + 1, 0.0);
    frame.origin = c;
    frame.max_inverse_length =
        polygon_frame_edges(local, nx.data(), ny.data(), offset.data(), inverse_length.data());
    frame.normal_x = nx.data();
    frame.normal_y = ny.data();
    frame.offset = offset.data();
    frame.inverse_length = inverse_length.data();
  }
};

TEST(ContactHalves, OverlapThenLawIsEvaluateContactToTheBit) {
  std::mt19937_64 g(20261221);
  ContactParams capped;  // the defaults: pressure cap on, area-rate damping
  ContactParams velocity = capped;
  velocity.damping = NormalDamping::kNormalVelocity;
  velocity.pressure_cp_pa = 1e3;  // so that the cap acts in some of the pairs
  const ContactLaw laws[] = {ContactLaw(capped), ContactLaw(velocity)};
  constexpr int kPairs = 4000;
  int touching = 0;
  for (int k = 0; k < kPairs; ++k) {
    // Two floes some 20-60 m across, far from the origin as in a field, at distances
    // from deep overlap to a little apart.
    const Vec2 ci{uniform(g, -1e4, 1e4), uniform(g, -1e4, 1e4)};
    const double ri = uniform(g, 10.0, 30.0), rj = uniform(g, 10.0, 30.0);
    const double gap = uniform(g, 0.3, 1.1) * (ri + rj);
    const double dir = uniform(g, 0.0, 6.283185307179586);
    const Vec2 cj = ci + gap * Vec2{std::cos(dir), std::sin(dir)};
    const std::vector<Vec2> pi =
        regular_polygon(ci, ri, 3 + static_cast<int>(g() % 8), uniform(g, 0.0, 1.0));
    const std::vector<Vec2> pj =
        regular_polygon(cj, rj, 3 + static_cast<int>(g() % 8), uniform(g, 0.0, 1.0));
    const Aabb box_i = polygon_bounds(pi), box_j = polygon_bounds(pj);
    ContactBody bi{pi,
                   polygon_centroid(pi),
                   {uniform(g, -1, 1), uniform(g, -1, 1)},
                   uniform(g, -0.1, 0.1),
                   polygon_area(pi)};
    ContactBody bj{pj,
                   polygon_centroid(pj),
                   {uniform(g, -1, 1), uniform(g, -1, 1)},
                   uniform(g, -0.1, 0.1),
                   polygon_area(pj)};
    // The reference clips with the plain clipper (no boxes); the halves with the boxes
    // (the clipper's box entry), and World's form below with the framed clipper: so the
    // reference is not the code under test written again.
    ContactBody boxed_i = bi, boxed_j = bj;
    boxed_i.box = &box_i;
    boxed_j.box = &box_j;
    const PairConstants pair{1.0, uniform(g, 1e5, 1e6), 0.3};
    const ContactLaw& law = laws[k % 3 == 0 ? 1 : 0];
    // A pair new this step, or one with a history (area and spring) from the last.
    ContactHistory old;
    if (k % 4 != 0) old = {{uniform(g, -1e5, 1e5), uniform(g, -1e5, 1e5)}, uniform(g, 0.0, 50.0)};
    ContactHistory h_plain = old, h_halves = old;
    const ContactResult plain = evaluate_contact(bi, bj, pair, law, 0.01, &h_plain);
    const ContactResult halves = by_halves(boxed_i, boxed_j, pair, law, 0.01, &h_halves);
    expect_same(plain, halves);
    EXPECT_TRUE(same_bits(h_plain.tangential_spring, h_halves.tangential_spring));
    EXPECT_TRUE(same_bits(h_plain.area_prev, h_halves.area_prev));
    // World's form: framed polygons and the pair's memory, called twice (the second
    // call with what the first left in the memory and in a copy of the old history).
    const Framed fi(pi), fj(pj);
    const FramedPolygon framed_i{pi, &box_i, &fi.frame}, framed_j{pj, &box_j, &fj.frame};
    uint8_t memory = 0;
    for (int call = 0; call < 2; ++call) {
      ContactHistory h_framed = old;
      const ContactResult framed =
          by_framed_halves(bi, bj, framed_i, framed_j, pair, law, 0.01, &h_framed, &memory);
      expect_same(plain, framed);
      EXPECT_TRUE(same_bits(h_plain.tangential_spring, h_framed.tangential_spring));
      EXPECT_TRUE(same_bits(h_plain.area_prev, h_framed.area_prev));
    }
    touching += plain.touching ? 1 : 0;
  }
  // Both branches well exercised: touching pairs and pairs apart.
  EXPECT_GT(touching, kPairs / 5);
  EXPECT_LT(touching, kPairs * 4 / 5);
}

// contact_law calls pow() for the cap only where pressure_cap_may_bind says it could
// bind: wherever it says not, the force is at most the cap as std::pow computes it. Over
// areas about 1 m^2 and far from it, exponents down to a rounding below 1 (where the
// power is within an ulp of the area itself), and forces at the bound and an ulp on
// either side of it.
TEST(ContactHalves, ThePressureCapIsSkippedOnlyWhereItCannotBind) {
  std::mt19937_64 g(20261221);
  ContactParams p;
  int skipped = 0, binding = 0;
  for (int k = 0; k < 200000; ++k) {
    const double area =
        k % 4 == 0 ? std::nextafter(1.0, k % 8 == 0 ? 0.0 : 2.0) * uniform(g, 0.999999, 1.000001)
                   : std::exp(uniform(g, -20.0, 5.0));
    const double dps[] = {-0.4, -0x1p-60, -1e-9, uniform(g, -0.999, 0.0), 0.0};
    p.pressure_dp = dps[k % 5];
    p.pressure_cp_pa = uniform(g, 1e5, 1e7);
    const double edge = p.pressure_cp_pa * std::min(area, 1.0);
    const double forces[] = {edge, std::nextafter(edge, 0.0), std::nextafter(edge, 1e300),
                             uniform(g, 0.0, 2.0) * edge};
    for (const double fn : forces) {
      const double cap = p.pressure_cp_pa * std::pow(area, 1.0 + p.pressure_dp);
      if (pressure_cap_may_bind(fn, area, p)) {
        binding += fn > cap ? 1 : 0;
        continue;
      }
      ++skipped;
      ASSERT_LE(fn, cap) << "area " << area << " dp " << p.pressure_dp;
    }
  }
  EXPECT_GT(skipped, 100000);  // most forces below the bound are skipped
  EXPECT_GT(binding, 50000);   // and the cases above it do reach the cap
}

}  // namespace
}  // namespace icedem
