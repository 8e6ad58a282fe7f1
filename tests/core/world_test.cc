// Physics of the engine against theory: drift, spin-down, restitution, conservation,
// the Coulomb limit and the pressure cap (docs/model.md §2, §4, §7).
#include "core/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <tuple>

#include "core/grid_field.h"
#include "core/ice_field.h"
#include "core/polygon.h"
#include "core/spatial_order.h"
#include "core/threads/thread_pool.h"
#include "support/world_bodies.h"

namespace icedem {
namespace {

std::vector<Vec2> square(Vec2 centre, double side) {
  return rectangle_polygon(centre - Vec2{side / 2, side / 2}, centre + Vec2{side / 2, side / 2});
}

WorldParams still_water() {
  WorldParams p;
  p.water.drag = false;
  return p;
}

// Steps `world` until its time reaches `end_s`, calling `check(t)` after each step from
// `from_s` on, and stops at the first fatal failure (an ASSERT in `check`); the number of
// steps checked.
template <class Check>
int check_steps(World& world, double from_s, double end_s, const Check& check) {
  int checked = 0;
  while (world.time() < end_s && !::testing::Test::HasFatalFailure()) {
    world.step();
    const double t = world.time();
    if (t < from_s) continue;
    check(t);
    ++checked;
  }
  return checked;
}

// A floe released at rest in a current: m du/dt = -k u^2 with u = V - v, so
// v(t) = V - V / (1 + k V t / m) and x(t) = V t - (m / k) ln(1 + k V t / m).
TEST(WorldHydrodynamics, FreeDriftFollowsTheQuadraticDragSolution) {
  WorldParams p;
  p.water.current_m_s = {0.5, 0.0};
  p.water.sheltering = Sheltering::kNone;
  World world(p);
  FloeSpec f;
  f.outline = square({0, 0}, 20.0);
  const BodyId b = *world.add_floe(f);
  ASSERT_TRUE(world.set_time_step(world.stable_time_step(0.1), 0.1, false).ok());

  const double V = 0.5, m = world.mass(b);
  const double D = world.size(b), A = world.area(b), h = 1.0;
  const double k = kWaterDensity * (0.5 * 1.0 * h * D + 0.002 * A);
  EXPECT_NEAR(world.water_drag_force(b).x, k * V * V, 1e-9 * k * V * V);
  const int checked = check_steps(world, 20.0, 300.0, [&](double t) {
    const double s = 1.0 + k * V * t / m;
    const double v_exact = V - V / s;
    const double x_exact = V * t - (m / k) * std::log(s);
    // 1% of the exact value (docs/model.md §4 drift).
    ASSERT_NEAR(world.twist(b).velocity.x, v_exact, 0.01 * v_exact) << "t = " << t;
    ASSERT_NEAR(world.pose(b).position.x, x_exact, 0.01 * x_exact) << "t = " << t;
    EXPECT_NEAR(world.pose(b).position.y, 0.0, 1e-9);
  });
  EXPECT_GT(checked, 100);
}

// A spinning floe in still water: J dw/dt = -k w^2 with k = C_r rho_w h D^5 / 32
// (Eq. 11), so w(t) = w0 / (1 + k w0 t / J) and yaw(t) = (J / k) ln(1 + k w0 t / J).
TEST(WorldHydrodynamics, SpinDownFollowsTheRotationalDragSolution) {
  WorldParams p;
  World world(p);
  FloeSpec f;
  f.outline = square({0, 0}, 30.0);
  f.twist.yaw_rate = 0.2;
  const BodyId b = *world.add_floe(f);
  ASSERT_TRUE(world.set_time_step(world.stable_time_step(0.1), 0.1, false).ok());
  const double J = world.yaw_inertia(b), D = world.size(b), w0 = 0.2;
  const double k = 0.5 * 1.0 * kWaterDensity * (1.0 * D) * std::pow(D / 2, 2) * (D / 4);
  const int checked = check_steps(world, 5.0, 600.0, [&](double t) {
    const double s = 1.0 + k * w0 * t / J;
    ASSERT_NEAR(world.twist(b).yaw_rate, w0 / s, 0.01 * w0 / s) << "t = " << t;
    ASSERT_NEAR(world.pose(b).yaw, (J / k) * std::log(s), 0.01 * (J / k) * std::log(s));
  });
  EXPECT_GT(checked, 100);
  EXPECT_LT(world.twist(b).yaw_rate, 0.5 * w0);  // the test ran long enough to matter
}

// Restitution predicted by the law for an edge-on impact of a square (side a) on a
// wall. With overlap depth d: A = a d, l = 4 r1 = 2 (a - d) ~ 2a, so F_ns ~ (E h / 2) d
// and F_nd ~ zeta_n sqrt(E h m) d': a linear spring-dashpot with k = E h / 2 and
// damping ratio zeta' = zeta_n / sqrt(2). With the no-attraction clamp the floe leaves
// when k d + c d' first reaches 0, at speed |d'| there; e = |d'(t*)| / v0.
// With the normal-velocity damping, F_nd = 2 zeta_n sqrt(k_n m) d' with k_n = E h l_c / l
// ~ E h / 2 = k: the damping ratio is zeta_n itself (docs/model.md §2).
double predicted_restitution_for_ratio(double z) {
  const double wn = 1.0, wd = wn * std::sqrt(1.0 - z * z);
  auto d = [&](double t) { return std::exp(-z * wn * t) * std::sin(wd * t) / wd; };
  auto dd = [&](double t) {
    return std::exp(-z * wn * t) * (std::cos(wd * t) - z * wn / wd * std::sin(wd * t));
  };
  auto force = [&](double t) { return wn * wn * d(t) + 2.0 * z * wn * dd(t); };
  // The force is positive from t = 0+ and turns negative before t = pi / wd.
  double lo = 1e-9, hi = std::numbers::pi / wd;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (force(mid) > 0.0 ? lo : hi) = mid;
  }
  return std::abs(dd(0.5 * (lo + hi)));
}

double predicted_restitution(double zeta_n, NormalDamping damping) {
  return predicted_restitution_for_ratio(
      damping == NormalDamping::kAreaRate ? zeta_n / std::sqrt(2.0) : zeta_n);
}

class Restitution : public ::testing::TestWithParam<std::tuple<double, NormalDamping>> {};

TEST_P(Restitution, EdgeOnWallImpactMatchesTheSpringDashpotPrediction) {
  WorldParams p = still_water();
  p.contact.restitution = std::get<0>(GetParam());
  p.contact.damping = std::get<1>(GetParam());
  p.contact.pressure_cap = false;
  p.contact.friction_ice_wall = 0.0;
  World world(p);
  ASSERT_TRUE(world.add_wall({100.0, -500.0}, {200.0, 500.0}).ok());
  const double side = 10.0, v0 = 0.1;  // overlap stays below 0.5% of the side: linear
  FloeSpec f;
  f.outline = square({100.0 - side / 2 - 0.05, 0.0}, side);
  f.added_mass = 0.0;
  f.twist.velocity = {v0, 0.0};
  const BodyId b = *world.add_floe(f);
  // A small step so that the measured value is the law's, not the integrator's.
  ASSERT_TRUE(world.set_time_step(world.stable_time_step(0.005), 0.1, false).ok());
  bool touched = false;
  for (int n = 0; n < 200000; ++n) {
    world.step();
    touched |= world.stats().contacts > 0;
    if (touched && world.stats().contacts == 0) break;
  }
  ASSERT_TRUE(touched);
  ASSERT_EQ(world.stats().contacts, 0);
  const double e_measured = -world.twist(b).velocity.x / v0;
  const double e_expected =
      predicted_restitution(p.contact.normal_damping_ratio(), p.contact.damping);
  RecordProperty("e_measured", std::to_string(e_measured));
  RecordProperty("e_expected", std::to_string(e_expected));
  EXPECT_NEAR(e_measured, e_expected, 0.05 * e_expected)
      << "e input " << p.contact.restitution << ", zeta_n " << p.contact.normal_damping_ratio();
  EXPECT_NEAR(world.twist(b).velocity.y, 0.0, 1e-12);
  EXPECT_NEAR(world.twist(b).yaw_rate, 0.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(World, Restitution,
                         ::testing::Combine(::testing::Values(0.1, 0.5, 0.9),
                                            ::testing::Values(NormalDamping::kAreaRate,
                                                              NormalDamping::kNormalVelocity)));

struct Momenta {
  Vec2 linear;
  double angular = 0.0;  // about the origin
  double kinetic = 0.0;
};

Momenta momenta(const World& w) {
  Momenta m;
  for (BodyId b = w.first_floe(); b < w.body_count(); ++b) {
    const Pose p = w.pose(b);
    const Twist t = w.twist(b);
    m.linear += w.mass(b) * t.velocity;
    m.angular += w.yaw_inertia(b) * t.yaw_rate + w.mass(b) * cross(p.position, t.velocity);
    m.kinetic += 0.5 * w.mass(b) * norm_squared(t.velocity) +
                 0.5 * w.yaw_inertia(b) * t.yaw_rate * t.yaw_rate;
  }
  return m;
}

// Oblique, off-centre floe-floe impacts without water: momentum is conserved and
// kinetic energy does not grow over the contact.
TEST(WorldContact, FloeFloeCollisionsConserveMomentumAndDissipateEnergy) {
  Rng rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    WorldParams p = still_water();
    p.contact.restitution = trial % 2 ? 0.5 : 0.1;
    World world(p);
    FloeSpec a, c;
    a.outline = regular_polygon({0, 0}, 12.0, 7, rng.uniform(0, 1));
    c.outline = regular_polygon({30.0, rng.uniform(-10, 10)}, 8.0 + 4 * rng.uniform(), 6,
                                rng.uniform(0, 1));
    a.twist = {{0.3, 0.02}, 0.01};
    c.twist = {{-0.4, 0.05}, -0.02};
    c.thickness_m = 1.5;
    world.add_floe(a).value();
    world.add_floe(c).value();
    // Gear conserves momentum exactly (sum of m r_k stays 0 for k >= 2) but angular
    // momentum only to its truncation error, which the force jump at contact onset
    // dominates: about 1e-7 relative at the default factor 0.1, below 1e-12 at 0.025.
    ASSERT_TRUE(world.set_time_step(world.stable_time_step(0.025), 0.1, false).ok());
    const Momenta before = momenta(world);
    bool touched = false;
    int steps = 0;
    while (steps++ < 200000) {
      world.step();
      touched |= world.stats().contacts > 0;
      if (touched && world.stats().contacts == 0) break;
    }
    ASSERT_TRUE(touched) << "trial " << trial;
    const Momenta after = momenta(world);
    const double p_scale = norm(before.linear) + world.mass(0) * 0.3;
    EXPECT_NEAR(after.linear.x, before.linear.x, 1e-9 * p_scale) << "trial " << trial;
    EXPECT_NEAR(after.linear.y, before.linear.y, 1e-9 * p_scale) << "trial " << trial;
    EXPECT_NEAR(after.angular, before.angular, 1e-9 * std::abs(before.angular) + 1e-9 * p_scale)
        << "trial " << trial;
    EXPECT_LE(after.kinetic, before.kinetic) << "trial " << trial;
    EXPECT_LT(after.kinetic, 0.999 * before.kinetic) << "the contact dissipated nothing";
  }
}

// A floe pressed against a wall while sliding along it: the friction never exceeds
// the Coulomb limit, and it reaches it while the floe slides.
TEST(WorldContact, TangentialForceNeverExceedsTheCoulombLimit) {
  WorldParams p = still_water();
  p.contact.friction_ice_wall = 0.3;
  World world(p);
  ASSERT_TRUE(world.add_wall({100.0, -2000.0}, {200.0, 2000.0}).ok());
  FloeSpec f;
  f.outline = regular_polygon({100.0 - 10.5, 0.0}, 11.0, 8, 0.1);
  f.twist.velocity = {0.2, 1.0};
  world.add_floe(f).value();
  ASSERT_TRUE(world.set_time_step(world.stable_time_step(0.05), 0.1, false).ok());
  int contact_steps = 0, sliding_steps = 0;
  for (int n = 0; n < 5000; ++n) {
    world.step();
    for (const ContactRecord& c : world.contacts()) {
      ++contact_steps;
      const double limit = 0.3 * c.result.normal_force;
      ASSERT_LE(std::abs(c.result.tangential_force), limit * (1 + 1e-12)) << "step " << n;
      if (limit > 0 && std::abs(c.result.tangential_force) >= limit * (1 - 1e-12)) {
        ++sliding_steps;
      }
    }
  }
  EXPECT_GT(contact_steps, 20);
  EXPECT_GT(sliding_steps, 0);
}

// Two deeply overlapping squares: the law's force is far above the ISO 19906 cap,
// which must then bind exactly at C_P A_c^(1 + D_P), A_c = h l_c.
TEST(ContactLaw, PressureCapBindsAtThePressureAreaCurve) {
  const std::vector<Vec2> a = square({0, 0}, 10.0), b = square({9.0, 2.0}, 10.0);
  ContactParams params;
  params.elastic_modulus_pa = 1e9;  // a stiff contact, so that the cap matters
  const PairConstants pair{2.0, 1e5, 0.3};
  const ContactBody bi{a, {0, 0}, {0.5, 0}, 0.0, 100.0, false};
  const ContactBody bj{b, {9.0, 2.0}, {-0.5, 0}, 0.0, 100.0, false};

  ContactParams uncapped = params;
  uncapped.pressure_cap = false;
  ContactHistory h1, h2;
  const ContactResult free_law = evaluate_contact(bi, bj, pair, ContactLaw(uncapped), 0.01, &h1);
  const ContactResult capped = evaluate_contact(bi, bj, pair, ContactLaw(params), 0.01, &h2);
  const double ac = pair.thickness_m * capped.contact_length;
  const double cap = params.pressure_cp_pa * std::pow(ac, 1.0 + params.pressure_dp);
  ASSERT_GT(free_law.normal_force, cap);
  EXPECT_TRUE(capped.pressure_capped);
  EXPECT_NEAR(capped.normal_force, cap, 1e-12 * cap);
  EXPECT_NEAR(capped.pressure_pa, params.pressure_cp_pa * std::pow(ac, params.pressure_dp),
              1e-9 * capped.pressure_pa);
  // The 1 x 8 overlap's outlines cross at (5, -3) and (4, 5).
  EXPECT_NEAR(capped.contact_length, std::sqrt(65.0), 1e-9);

  // A soft contact stays below the cap and is untouched by it.
  params.elastic_modulus_pa = 1e4;
  ContactHistory h3;
  const ContactResult soft = evaluate_contact(bi, bj, pair, ContactLaw(params), 0.01, &h3);
  EXPECT_FALSE(soft.pressure_capped);
  EXPECT_LT(soft.normal_force, cap);
}

// The spring force of Eq. 2 and its direction, checked by hand on a simple overlap.
TEST(ContactLaw, NormalSpringIsEhAOverLAlongTheChordNormal) {
  const std::vector<Vec2> a = square({0, 0}, 10.0), b = square({9.0, 0.0}, 10.0);
  ContactParams params;
  params.pressure_cap = false;
  const PairConstants pair{1.0, 1e5, 0.3};
  const ContactBody bi{a, {0, 0}, {}, 0.0, 100.0, false};
  const ContactBody bj{b, {9.0, 0}, {}, 0.0, 100.0, false};
  ContactHistory h;
  h.area_prev = 10.0;  // no area change: no damping
  const ContactResult r = evaluate_contact(bi, bj, pair, ContactLaw(params), 0.01, &h);
  ASSERT_TRUE(r.touching);
  ASSERT_TRUE(r.valid);
  // Overlap 1 x 10 centred at x = 4.5: r1 = r2 = 4.5, l = 4 r1 r2 / (r1 + r2) = 9.
  EXPECT_NEAR(r.area, 10.0, 1e-9);
  EXPECT_NEAR(r.normal_force, 1e6 * 1.0 * 10.0 / 9.0, 1e-6);
  EXPECT_NEAR(r.normal.x, 1.0, 1e-12);
  EXPECT_NEAR(r.force_on_j.x, r.normal_force, 1e-9);
  EXPECT_NEAR(r.tangential_force, 0.0, 1e-12);
}

TEST(ContactLaw, ContainmentIsReportedInvalidWithACentroidNormal) {
  const std::vector<Vec2> big = square({0, 0}, 20.0), small = square({2.0, 1.0}, 4.0);
  const ContactBody bi{big, {0, 0}, {}, 0.0, 400.0, false};
  const ContactBody bj{small, {2.0, 1.0}, {}, 0.0, 16.0, false};
  ContactHistory h;
  const ContactResult r =
      evaluate_contact(bi, bj, {1.0, 1e4, 0.3}, ContactLaw(ContactParams{}), 0.01, &h);
  ASSERT_TRUE(r.touching);
  EXPECT_FALSE(r.valid);
  EXPECT_NEAR(r.normal.x, 2.0 / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(r.normal.y, 1.0 / std::sqrt(5.0), 1e-12);
  EXPECT_TRUE(std::isfinite(r.normal_force));
}

TEST(World, TimeStepAboveTheBoundIsRefusedUnlessForced) {
  World world(still_water());
  FloeSpec f;
  f.outline = square({0, 0}, 10.0);
  world.add_floe(f).value();
  const double bound = world.stable_time_step(0.1);
  // dt = 0.1 pi sqrt(m / (E h)), m = 920 * 100 * 1 * 1.1.
  EXPECT_NEAR(bound, 0.1 * std::numbers::pi * std::sqrt(920.0 * 100 * 1.1 / 1e6), 1e-12);
  const Status refused = world.set_time_step(1.5 * bound, 0.1, false);
  EXPECT_FALSE(refused.ok());
  EXPECT_EQ(refused.field(), FieldRef(FieldId::kNumericsTimeStepS));
  EXPECT_TRUE(world.set_time_step(1.5 * bound, 0.1, true).ok());
  EXPECT_TRUE(world.set_time_step(0.5 * bound, 0.1, false).ok());
}

TEST(World, StructuresAndWallsMustComeBeforeFloes) {
  World world(still_water());
  FloeSpec f;
  f.outline = square({0, 0}, 10.0);
  world.add_floe(f).value();
  EXPECT_FALSE(world.add_wall({20, 20}, {30, 30}).ok());
  StructureSpec s;
  s.outline = circle_polygon({50, 0}, 10.0);
  EXPECT_FALSE(world.add_structure(s).ok());
}

TEST(World, RemovingFloesKeepsOrderAndHistory) {
  WorldParams p = still_water();
  World world(p);
  std::vector<Vec2> centres = {{0, 0}, {30, 0}, {60, 0}, {90, 0}};
  for (Vec2 c : centres) {
    FloeSpec f;
    f.outline = square(c, 10.0);
    world.add_floe(f).value();
  }
  ASSERT_TRUE(world.set_time_step(0.05, 0.1, false).ok());
  const std::vector<uint8_t> remove = {0, 1, 0, 1};
  EXPECT_EQ(world.remove_floes(remove), 2);
  ASSERT_EQ(world.floe_count(), 2u);
  EXPECT_NEAR(world.pose(0).position.x, 0.0, 1e-12);
  EXPECT_NEAR(world.pose(1).position.x, 60.0, 1e-12);
  world.step();
  EXPECT_NEAR(world.outline(1)[0].x, 55.0, 1e-9);
}

// Every per-body accessor of body `a` of world `wa` and body `b` of world `wb`, bit for
// bit (EXPECT_EQ on doubles: the same operations on the same values).
void expect_same_body(const World& wa, BodyId a, const World& wb, BodyId b) {
  EXPECT_EQ(wa.kind(a), wb.kind(b));
  EXPECT_EQ(wa.pose(a).position.x, wb.pose(b).position.x);
  EXPECT_EQ(wa.pose(a).position.y, wb.pose(b).position.y);
  EXPECT_EQ(wa.pose(a).yaw, wb.pose(b).yaw);
  EXPECT_EQ(wa.twist(a).velocity.x, wb.twist(b).velocity.x);
  EXPECT_EQ(wa.twist(a).velocity.y, wb.twist(b).velocity.y);
  EXPECT_EQ(wa.twist(a).yaw_rate, wb.twist(b).yaw_rate);
  EXPECT_EQ(wa.mass(a), wb.mass(b));
  EXPECT_EQ(wa.yaw_inertia(a), wb.yaw_inertia(b));
  EXPECT_EQ(wa.thickness(a), wb.thickness(b));
  EXPECT_EQ(wa.area(a), wb.area(b));
  EXPECT_EQ(wa.size(a), wb.size(b));
  EXPECT_EQ(wa.contact_load(a).force.x, wb.contact_load(b).force.x);
  EXPECT_EQ(wa.contact_load(a).moment, wb.contact_load(b).moment);
  EXPECT_EQ(wa.external_load(a).force.x, wb.external_load(b).force.x);
  EXPECT_EQ(wa.external_load(a).moment, wb.external_load(b).moment);
  EXPECT_EQ(wa.water_drag_force(a).x, wb.water_drag_force(b).x);
  EXPECT_EQ(wa.water_drag_force(a).y, wb.water_drag_force(b).y);
  const auto oa = wa.outline(a), ob = wb.outline(b);
  const auto la = wa.local_outline(a), lb = wb.local_outline(b);
  ASSERT_EQ(oa.size(), ob.size());
  ASSERT_EQ(la.size(), lb.size());
  for (size_t k = 0; k < oa.size(); ++k) {
    EXPECT_EQ(oa[k].x, ob[k].x);
    EXPECT_EQ(oa[k].y, ob[k].y);
    EXPECT_EQ(la[k].x, lb[k].x);
    EXPECT_EQ(la[k].y, lb[k].y);
  }
}

// Removing a floe in the middle moves every per-body column of the floes after it:
// a world that had floe B far from the others and lost it is, bit for bit, the world
// that never had it, in every accessor right after the removal and through a later
// collision of the two that stay (which reads the columns without accessors: inverse
// mass and inertia, drag, radius, box, clipping frame, contact history). The floes
// differ in every property, so a column left unmoved shows.
TEST(World, RemovingAFloeMovesEveryColumnOfTheFloesAfterIt) {
  WorldParams p;
  p.water.current_m_s = {0.2, 0.1};
  p.water.field_concentration = 0.3;
  auto build = [&](bool with_middle) {
    World w(p);
    w.add_wall({1000, -50}, {1010, 50}).value();  // floes start at index 1
    FloeSpec a;
    a.outline = square({0, 0}, 10.0);
    a.twist = {{0.8, 0.0}, 0.05};
    w.add_floe(a).value();
    if (with_middle) {
      FloeSpec m;
      m.outline = {{0, 300}, {12, 300}, {4, 309}};
      m.thickness_m = 0.7;
      m.density_kg_m3 = 900.0;
      m.twist = {{0.0, 0.3}, -0.2};
      w.add_floe(m).value();
    }
    FloeSpec c;
    c.outline = circle_polygon({14, 0.5}, 10.0, 6);
    c.thickness_m = 1.5;
    c.added_mass = 0.3;
    c.twist = {{-0.6, 0.1}, -0.03};
    w.add_floe(c).value();
    EXPECT_TRUE(w.set_time_step(0.05, 0.1, false).ok());
    return w;
  };
  World had = build(true);
  World never = build(false);
  for (int n = 0; n < 10; ++n) {
    had.step();
    never.step();
  }
  ASSERT_EQ(had.remove_floes(std::vector<uint8_t>{0, 1, 0}), 1);
  ASSERT_EQ(had.body_count(), never.body_count());
  for (BodyId b = 0; b < had.body_count(); ++b) expect_same_body(had, b, never, b);
  int contacts = 0;
  for (int n = 0; n < 200; ++n) {
    had.step();
    never.step();
    contacts += never.stats().contacts;
  }
  EXPECT_GT(contacts, 0);  // the two floes left did collide
  for (BodyId b = 0; b < had.body_count(); ++b) expect_same_body(had, b, never, b);
}

// A structure with Eq. 19 drag released at rest in a current drifts like a floe, with
// k = 0.5 C_f rho_w h D and no skin drag.
TEST(WorldHydrodynamics, StructureDragFollowsEquation19) {
  WorldParams p;
  p.water.current_m_s = {0.0, 0.4};
  World world(p);
  StructureSpec s = test::disc_structure({0, 0}, 76.0, 1.0e8, 1.0e11, Motion::kFree);
  s.drag = {true, 0.37, 26.0, 76.0};
  const BodyId b = *world.add_structure(s);
  ASSERT_TRUE(world.set_time_step(0.5, 0.1, false).ok());
  const double k = 0.5 * 0.37 * kWaterDensity * 26.0 * 76.0, V = 0.4, m = 1.0e8;
  while (world.time() < 2000.0) world.step();
  const double t = world.time(), sc = 1.0 + k * V * t / m;
  EXPECT_NEAR(world.twist(b).velocity.y, V - V / sc, 0.01 * (V - V / sc));
  EXPECT_NEAR(world.pose(b).position.y, V * t - (m / k) * std::log(sc),
              0.01 * (V * t - (m / k) * std::log(sc)));
}

TEST(WorldStructures, DrivenStructureMovesAtItsPrescribedVelocity) {
  World world(still_water());
  StructureSpec s = test::disc_structure({0, 0}, 20.0, 1e7, 1e9, Motion::kDriven);
  s.twist = {{1.0, 0.0}, 0.0};
  const BodyId b = *world.add_structure(s);
  ASSERT_TRUE(world.set_time_step(0.1, 0.1, false).ok());
  for (int n = 0; n < 100; ++n) world.step();
  EXPECT_NEAR(world.pose(b).position.x, 10.0, 1e-9);
  ASSERT_TRUE(world.set_driven_twist(b, {{0.0, -2.0}, 0.0}).ok());
  for (int n = 0; n < 50; ++n) world.step();
  EXPECT_NEAR(world.pose(b).position.x, 10.0, 1e-9);
  EXPECT_NEAR(world.pose(b).position.y, -10.0, 1e-9);
  EXPECT_NEAR(world.twist(b).velocity.y, -2.0, 1e-12);
}

// A linear spring through the ExternalLoad interface: the structure oscillates with
// period 2 pi sqrt(m / k) and the load the world reports is the spring's.
class Spring : public ExternalLoad {
 public:
  explicit Spring(double k) : k_(k) {}
  Wrench evaluate(double, const Pose& pose, const Twist&) override {
    return {-k_ * pose.position, 0.0};
  }

 private:
  double k_;
};

TEST(WorldStructures, ExternalSpringGivesTheNaturalPeriod) {
  World world(still_water());
  const StructureSpec s = test::disc_structure({2.0, 0}, 70.0, 2.8e7, 1.64e9, Motion::kFree);
  const BodyId b = *world.add_structure(s);
  Spring spring(3.13e6);
  ASSERT_TRUE(world.set_external_load(b, &spring).ok());
  const double period = 2 * std::numbers::pi * std::sqrt(2.8e7 / 3.13e6);  // 18.8 s
  ASSERT_TRUE(world.set_time_step(period / 200, 0.1, false).ok());
  std::vector<double> upward_zero_crossings;
  double prev = world.pose(b).position.x;
  while (world.time() < 10 * period) {
    world.step();
    const double x = world.pose(b).position.x;
    if (prev < 0.0 && x >= 0.0) {
      upward_zero_crossings.push_back(world.time() - world.time_step() * x / (x - prev));
    }
    prev = x;
  }
  ASSERT_GE(upward_zero_crossings.size(), 5u);
  const double measured = (upward_zero_crossings.back() - upward_zero_crossings.front()) /
                          static_cast<double>(upward_zero_crossings.size() - 1);
  EXPECT_NEAR(measured, period, 1e-4 * period);
  EXPECT_NEAR(world.external_load(b).force.x, -3.13e6 * world.pose(b).position.x,
              1e-3 * 3.13e6 * 2.0);
  EXPECT_FALSE(world.set_external_load(static_cast<BodyId>(world.body_count()), &spring).ok());
}

// FNV-1a over the bit patterns of every pose component.
// FNV-1a over the poses' bits of `bodies` (every body, in order, when empty).
uint64_t hash_poses(const World& w, const std::vector<BodyId>& bodies = {}) {
  uint64_t h = 0xcbf29ce484222325ULL;
  auto mix = [&](double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int k = 0; k < 8; ++k) {
      h ^= (bits >> (8 * k)) & 0xff;
      h *= 0x100000001b3ULL;
    }
  };
  for (size_t k = 0; k < (bodies.empty() ? w.body_count() : bodies.size()); ++k) {
    const Pose p = w.pose(bodies.empty() ? static_cast<BodyId>(k) : bodies[k]);
    mix(p.position.x);
    mix(p.position.y);
    mix(p.yaw);
  }
  return h;
}

// Adds the outlines as floes moving with the 0.5 m/s current and sets the stable step
// (factor 0.1).
void add_drifting_floes(World* world, const std::vector<std::vector<Vec2>>& outlines) {
  for (const auto& outline : outlines) {
    FloeSpec f;
    f.outline = outline;
    f.twist.velocity = {0.5, 0.0};
    world->add_floe(f).value();
  }
  EXPECT_TRUE(world->set_time_step(world->stable_time_step(0.1), 0.1, false).ok());
}

std::vector<std::vector<Vec2>> golden_floes() {
  Rng rng(2024);
  GridFieldSpec g{{0, 0}, {450, 400}, 300, 0.55, 5, 9};
  return grid_field(g, rng);
}

// The golden scene (a fixed disc in a walled basin) with `floes` drifting in it.
World golden_world_of(const std::vector<std::vector<Vec2>>& floes) {
  WorldParams p;
  p.water.current_m_s = {0.5, 0.0};
  p.water.field_concentration = 0.5;
  World world(p);
  world.add_structure(test::disc_structure({490, 200}, 70.0, 2.8e7, 1.64e9, Motion::kFixed))
      .value();
  world.add_wall({-10, -10}, {610, 0}).value();
  world.add_wall({-10, 400}, {610, 410}).value();
  world.add_wall({600, 0}, {610, 400}).value();
  add_drifting_floes(&world, floes);
  return world;
}

World golden_world() {
  return golden_world_of(golden_floes());
}

// The same world stepped the same way gives the same bits, on every run of this
// build: a change to any of these numbers is a change to the physics and must be
// deliberate (update the constant in the same commit, saying why).
TEST(World, GoldenDeterminismHash) {
  World a = golden_world();
  World b = golden_world();
  int max_contacts = 0;
  for (int n = 0; n < 600; ++n) {
    a.step();
    b.step();
    max_contacts = std::max(max_contacts, a.stats().contacts);
  }
  EXPECT_EQ(hash_poses(a), hash_poses(b));
  EXPECT_GT(max_contacts, 10);  // the scene exercises contacts, not just drift
  EXPECT_EQ(hash_poses(a), 0xe53687228c3a2729ULL) << std::hex << hash_poses(a);
}

// prepare() is the first half of the first step(), split off so that a run can poll
// for cancellation between the two force evaluations: it must change no bit.
TEST(World, PrepareBeforeTheFirstStepChangesNoBit) {
  World plain = golden_world();
  World prepared = golden_world();
  prepared.prepare();
  prepared.prepare();  // a second call does nothing
  for (int n = 0; n < 50; ++n) {
    plain.step();
    prepared.step();
  }
  EXPECT_EQ(hash_poses(plain), hash_poses(prepared));
  EXPECT_EQ(plain.contact_load(0).force.x, prepared.contact_load(0).force.x);
}

// A dense generated pack with more contact candidates than one batch of an
// interruptible step (World::kInterruptPairs), so that the caller is asked inside it.
World dense_pack() {
  WorldParams p;
  p.water.current_m_s = {0.5, 0.0};
  p.water.field_concentration = 0.9;
  World world(p);
  IceFieldSpec spec;
  spec.lo = {0.0, 0.0};
  spec.hi = {1600.0, 200.0};
  spec.concentration = 0.9;
  spec.mean_floe_size_m = 5.0;
  spec.seed = 7;
  add_drifting_floes(&world, generate_ice_field(spec).value().floes);
  return world;
}

// An interruptible step that is never told to stop is the plain step, bit for bit,
// and it asks its caller about once per batch of candidates; told to stop, it stops
// at the first question and the world refuses every later step.
TEST(World, InterruptibleStepsAskBetweenBatchesAndOtherwiseChangeNoBit) {
  World plain = dense_pack();
  World asked = dense_pack();
  ASSERT_GT(plain.floe_count(), 10'000u);
  int calls = 0;
  const World::KeepGoing yes = [&] { return ++calls > 0; };
  EXPECT_TRUE(asked.prepare(yes));
  const int prepare_calls = calls;
  EXPECT_GE(prepare_calls, 1);  // the pack has more than one batch of candidates
  for (int n = 0; n < 3; ++n) {
    plain.step();
    EXPECT_TRUE(asked.step(yes));
  }
  EXPECT_GE(calls, 4 * prepare_calls - 3);
  EXPECT_EQ(hash_poses(plain), hash_poses(asked));
  EXPECT_EQ(plain.stats().contacts, asked.stats().contacts);

  World stopped = dense_pack();
  int stop_calls = 0;
  const World::KeepGoing no = [&] { return ++stop_calls == 0; };
  EXPECT_FALSE(stopped.step(no));  // inside the integrator's start-up evaluation
  EXPECT_EQ(stop_calls, 1);
  EXPECT_TRUE(stopped.abandoned());
  EXPECT_EQ(stopped.steps(), 0);
  EXPECT_FALSE(stopped.step(yes));
  EXPECT_FALSE(stopped.prepare(yes));
  EXPECT_EQ(stop_calls, 1);
}

// The contacts of the last step as a comparable list: pair, force and point bits.
std::vector<std::tuple<BodyId, BodyId, double, double, double, double>> contact_list(
    const World& w) {
  std::vector<std::tuple<BodyId, BodyId, double, double, double, double>> out;
  for (const ContactRecord& c : w.contacts()) {
    out.emplace_back(c.i, c.j, c.result.force_on_j.x, c.result.force_on_j.y, c.result.point.x,
                     c.result.point.y);
  }
  return out;
}

// Threads inside one step: the golden world stepped on 1, 2 and 4 threads gives the
// golden hash itself (the same constant as the serial test above), and the same
// contacts, loads and statistics at the end: the thread count is not part of a result.
TEST(World, GoldenDeterminismHashIsTheSameOnOneTwoAndFourThreads) {
  World serial = golden_world();
  for (int n = 0; n < 600; ++n) serial.step();
  for (size_t threads : {1u, 2u, 4u}) {
    ThreadPool pool(threads);
    World w = golden_world();
    w.set_task_runner(&pool, 0);  // spread although the golden world is small
    for (int n = 0; n < 600; ++n) w.step();
    EXPECT_EQ(hash_poses(w), 0xe53687228c3a2729ULL) << threads << " threads";
    EXPECT_EQ(contact_list(w), contact_list(serial)) << threads << " threads";
    EXPECT_EQ(w.contact_load(0).force.x, serial.contact_load(0).force.x);
    EXPECT_EQ(w.contact_load(0).moment, serial.contact_load(0).moment);
    EXPECT_EQ(w.stats().contacts, serial.stats().contacts);
    EXPECT_EQ(w.stats().max_pressure_pa, serial.stats().max_pressure_pa);
  }
}

// The golden world with its floes added in spatial order and ranked by the order they
// have in golden_world(): `*original` says, for each floe of it (k), which floe of the
// golden world it is.
World ranked_golden_world(std::vector<uint32_t>* original) {
  const std::vector<std::vector<Vec2>> floes = golden_floes();
  std::vector<std::vector<Vec2>> sorted;
  original->clear();
  for (const size_t k : spatial_order(floes)) {
    sorted.push_back(floes[k]);
    original->push_back(static_cast<uint32_t>(k));
  }
  World world = golden_world_of(sorted);
  EXPECT_TRUE(world.set_floe_ranks(*original).ok());
  return world;
}

// Floes added in another order and ranked by the golden world's give the golden world's
// bits, on 1, 2 and 4 threads: its poses (taken in its order, the golden hash), its
// contacts (the same pairs, roles and order once the floes are named as there), the
// structure's load. So the runs may lay the floes out in spatial order for the threads
// and still give the results of the generator's numbering.
TEST(World, RankedFloesAddedInAnotherOrderGiveTheGoldenBits) {
  World serial = golden_world();
  for (int n = 0; n < 600; ++n) serial.step();
  for (size_t threads : {1u, 2u, 4u}) {
    ThreadPool pool(threads);
    std::vector<uint32_t> original;
    World w = ranked_golden_world(&original);
    ASSERT_TRUE(w.ranked());
    if (threads > 1) w.set_task_runner(&pool, 0);
    for (int n = 0; n < 600; ++n) w.step();
    const BodyId first = w.first_floe();
    std::vector<BodyId> in_golden(w.body_count());  // this world's body -> the golden one's
    for (BodyId b = 0; b < first; ++b) in_golden[b] = b;
    for (size_t k = 0; k < original.size(); ++k) in_golden[first + k] = first + original[k];
    // The poses in the golden world's order.
    std::vector<BodyId> by_golden(w.body_count());
    for (BodyId b = 0; b < w.body_count(); ++b) by_golden[in_golden[b]] = b;
    const uint64_t h = hash_poses(w, by_golden);
    EXPECT_EQ(h, hash_poses(serial)) << threads << " threads";
    EXPECT_EQ(h, 0xe53687228c3a2729ULL) << threads << " threads";
    auto contacts = contact_list(w);
    for (auto& c : contacts) {
      std::get<0>(c) = in_golden[std::get<0>(c)];
      std::get<1>(c) = in_golden[std::get<1>(c)];
    }
    EXPECT_EQ(contacts, contact_list(serial)) << threads << " threads";
    EXPECT_EQ(w.contact_load(0).force.x, serial.contact_load(0).force.x);
    EXPECT_EQ(w.contact_load(0).moment, serial.contact_load(0).moment);
    EXPECT_EQ(w.stats().contacts, serial.stats().contacts);
  }
}

// set_floe_ranks takes a permutation of the floes, before the first step only.
TEST(World, FloeRanksMustBeAPermutationGivenBeforeTheFirstStep) {
  World w = golden_world();
  const auto n = static_cast<uint32_t>(w.floe_count());
  std::vector<uint32_t> ranks(n);
  for (uint32_t k = 0; k < n; ++k) ranks[k] = n - 1 - k;
  EXPECT_FALSE(w.set_floe_ranks(std::vector<uint32_t>(n - 1, 0)).ok());
  std::vector<uint32_t> twice = ranks;
  twice[0] = twice[1];
  EXPECT_FALSE(w.set_floe_ranks(twice).ok());
  EXPECT_TRUE(w.set_floe_ranks(ranks).ok());
  EXPECT_TRUE(w.ranked());
  w.step();
  EXPECT_FALSE(w.set_floe_ranks(ranks).ok());
}

// An outline given in a body frame placed at `centre`, turned by `yaw`.
std::vector<Vec2> placed(const std::vector<Vec2>& local, Vec2 centre, double yaw) {
  std::vector<Vec2> out;
  for (const Vec2 v : local) out.push_back(centre + rotate(v, std::cos(yaw), std::sin(yaw)));
  return out;
}

void add_moving_floe(World* world, const std::vector<Vec2>& outline, Vec2 velocity,
                     double yaw_rate) {
  FloeSpec f;
  f.outline = outline;
  f.twist = {velocity, yaw_rate};
  world->add_floe(f).value();
}

// Where the skip of pairs proven apart is tightest, 1e5 m out in still water. Turning:
// a driven 64-gon structure turning and moving among floes that close on it, some of
// them turning, and thin rods spinning past squares that their tips just miss or strike
// each half turn.
World turning_world() {
  World world(still_water());
  const Vec2 o{1.0e5, -7.0e4};
  StructureSpec s = test::disc_structure(o, 40.0, 2e6, 1e8, Motion::kDriven);
  s.twist = {{0.02, 0.0}, 0.3};
  world.add_structure(s).value();
  const std::vector<Vec2> stick = rectangle_polygon({-6.0, -1.5}, {6.0, 1.5});
  for (int k = 0; k < 8; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / 8.0;
    const Vec2 radial{std::cos(angle), std::sin(angle)};
    add_moving_floe(&world,
                    placed(stick, o + radial * (21.55 + 0.05 * k), angle + 0.5 * std::numbers::pi),
                    radial * (-0.01 * (1 + k % 3)), 0.05 * (k % 4 - 1.5));
  }
  const std::vector<Vec2> rod = rectangle_polygon({-10.0, -1.0}, {10.0, 1.0});
  for (int k = 0; k < 2; ++k) {
    // The rod's tips reach 10.05 m from its centre: the square's near edge is 10.5 m away
    // (never touched) or 9.8 m (struck each half turn).
    const Vec2 c = o + Vec2{-60.0 + 50.0 * k, -60.0};
    add_moving_floe(&world, placed(rod, c, 0.3), {}, 0.2);
    add_moving_floe(&world, square(c + Vec2{(k == 0 ? 10.5 : 9.8) + 3.0, 0.0}, 6.0), {}, 0.0);
  }
  EXPECT_TRUE(world.set_time_step(world.stable_time_step(0.1), 0.1, false).ok());
  return world;
}

// Approaching: pairs of squares face to face (turned 30 degrees, so that their boxes
// meet while they are apart) closing gaps of 1e-6 to 1 m at 1e-5 to 0.05 m/s, one of
// each pair turning slowly; a row of three (below); and two at rest 0.25 m apart, the
// second of which the test moves by set_state 0.3 m into the first (within the broad
// phase's skin: no rebuild).
World approaching_world() {
  World world(still_water());
  const Vec2 o{-1.0e5, 3.0e4};
  const double yaw = std::numbers::pi / 6.0;
  const Vec2 u{std::cos(yaw), std::sin(yaw)};
  const std::vector<Vec2> side8 = square({0.0, 0.0}, 8.0);
  const double gaps[] = {1e-6, 1e-4, 1e-2, 0.3, 1.0, 0.25};
  const double closing[] = {1e-5, 1e-4, 1e-3, 0.01, 0.05, 0.0};
  for (int k = 0; k < 6; ++k) {
    const Vec2 c = o + Vec2{30.0 * k, 0.0};
    if (k == 5) {
      // A row of three: the first two 1 m apart at rest, the third 0.01 m beyond the
      // second and closing at 1e-4 m/s (touching after 100 s). When the test removes the
      // world's first floe, the second and third take the first two's numbers: a memory
      // carried over by number would pass over their contact.
      const Vec2 r = c + Vec2{0.0, -40.0};
      add_moving_floe(&world, placed(side8, r, yaw), {}, 0.0);
      add_moving_floe(&world, placed(side8, r + u * 9.0, yaw), {}, 0.0);
      add_moving_floe(&world, placed(side8, r + u * 17.01, yaw), u * -1e-4, 0.0);
    }
    add_moving_floe(&world, placed(side8, c, yaw), u * (0.5 * closing[k]), 0.0);
    add_moving_floe(&world, placed(side8, c + u * (8.0 + gaps[k]), yaw), u * (-0.5 * closing[k]),
                    k == 5 ? 0.0 : 2e-4 * (k - 2));
  }
  EXPECT_TRUE(world.set_time_step(world.stable_time_step(0.1), 0.1, false).ok());
  return world;
}

// Steps a world with the skip of pairs proven apart and one without it `steps` times
// (`setup` called on each at step n before it is taken) and expects the same bits after
// every step: poses, contacts, loads and statistics. Returns the pairs passed over and
// the contacts summed over the steps.
struct SkipCounts {
  uint64_t passed_over = 0;
  int contacts = 0;
};
template <class Setup>
SkipCounts expect_skip_changes_no_bit(World with, World without, int steps, const Setup& setup) {
  without.set_skip_pairs_apart(false);
  int contacts = 0;
  for (int n = 0; n < steps; ++n) {
    setup(with, n);
    setup(without, n);
    with.step();
    without.step();
    const bool same = hash_poses(with) == hash_poses(without) &&
                      contact_list(with) == contact_list(without) &&
                      with.contact_load(0).force.x == without.contact_load(0).force.x &&
                      with.contact_load(0).force.y == without.contact_load(0).force.y &&
                      with.contact_load(0).moment == without.contact_load(0).moment &&
                      with.stats().max_pressure_pa == without.stats().max_pressure_pa;
    EXPECT_TRUE(same) << "step " << n;
    if (!same) break;
    contacts += with.stats().contacts;
  }
  EXPECT_EQ(without.pairs_passed_over(), 0u);
  return {with.pairs_passed_over(), contacts};
}

// The skip of pairs proven apart (World::set_skip_pairs_apart) against the plain step,
// bit for bit after every step, on the golden world, on a scene of turning bodies and
// rods whose tips sweep past or into squares, and on one of slow approaches and a body
// moved by set_state into one it was proven apart from; on one thread and on two.
TEST(World, SkippingPairsProvenApartChangesNoBit) {
  const auto none = [](World&, int) {};
  // Each scene passes over pairs, and touches (the contacts summed over the steps).
  const SkipCounts golden = expect_skip_changes_no_bit(golden_world(), golden_world(), 600, none);
  EXPECT_GT(golden.passed_over, 500u);
  EXPECT_GT(golden.contacts, 4000);
  const SkipCounts turned =
      expect_skip_changes_no_bit(turning_world(), turning_world(), 1500, none);
  EXPECT_GT(turned.passed_over, 300u);
  EXPECT_GT(turned.contacts, 200);

  const auto teleport = [](World& w, int n) {
    if (n == 600) {
      // Renumbers the floes after the first: memories of their pairs must not survive.
      std::vector<uint8_t> remove(w.floe_count(), 0);
      remove[0] = 1;
      w.remove_floes(remove);
    }
    if (n != 300) return;
    const BodyId last = static_cast<BodyId>(w.body_count() - 1);
    Pose p = w.pose(last);
    const double yaw = std::numbers::pi / 6.0;
    p.position -= Vec2{std::cos(yaw), std::sin(yaw)} * 0.3;  // from 0.25 m apart to 0.05 m in
    w.set_state(last, p, {});
  };
  const SkipCounts approached =
      expect_skip_changes_no_bit(approaching_world(), approaching_world(), 1500, teleport);
  EXPECT_GT(approached.passed_over, 5'000u);
  EXPECT_GT(approached.contacts, 50);

  ThreadPool pool(2);
  World threaded = golden_world();
  threaded.set_task_runner(&pool, 0);
  EXPECT_GT(expect_skip_changes_no_bit(std::move(threaded), golden_world(), 200, none).contacts,
            300);
}

// A runner that says it has two threads, runs every task on the caller's, and counts
// the runs it was handed.
class CountingRunner final : public TaskRunner {
 public:
  size_t concurrency() const override { return 2; }
  void run(size_t tasks, TaskFunction f) override {
    ++runs;
    for (size_t t = 0; t < tasks; ++t) f(t);
  }
  int runs = 0;
};

// Below World::kMinThreadedBodies a step keeps to the calling thread (a runner is not
// handed a single piece of it); from there on, or with the bound lowered, it spreads.
// The bits are the same either way.
TEST(World, StepsSpreadOverThreadsOnlyFromTheBodyCountSet) {
  World serial = golden_world();
  ASSERT_LT(serial.body_count(), World::kMinThreadedBodies);
  CountingRunner small_runner, lowered_runner;
  World small = golden_world();
  small.set_task_runner(&small_runner);
  World lowered = golden_world();
  lowered.set_task_runner(&lowered_runner, 0);
  for (int n = 0; n < 20; ++n) {
    serial.step();
    small.step();
    lowered.step();
  }
  EXPECT_EQ(small_runner.runs, 0);
  EXPECT_GT(lowered_runner.runs, 20);
  EXPECT_EQ(hash_poses(small), hash_poses(serial));
  EXPECT_EQ(hash_poses(lowered), hash_poses(serial));

  CountingRunner dense_runner;
  World dense = dense_pack();
  ASSERT_GE(dense.body_count(), World::kMinThreadedBodies);
  dense.set_task_runner(&dense_runner);
  dense.step();
  EXPECT_GT(dense_runner.runs, 0);
}

// The dense pack has several batches of candidates (kInterruptPairs), each split in
// chunks over the threads: an interruptible threaded step is still the plain serial
// step bit for bit, asks its caller between batches, and stops when told to.
TEST(World, ThreadedInterruptibleStepsMatchThePlainSerialStep) {
  World plain = dense_pack();
  World threaded = dense_pack();
  ThreadPool pool(2);
  threaded.set_task_runner(&pool);
  int calls = 0;
  const World::KeepGoing yes = [&] { return ++calls > 0; };
  for (int n = 0; n < 3; ++n) {
    plain.step();
    EXPECT_TRUE(threaded.step(yes));
  }
  EXPECT_GE(calls, 3);
  EXPECT_EQ(hash_poses(plain), hash_poses(threaded));
  EXPECT_EQ(contact_list(plain), contact_list(threaded));

  World stopped = dense_pack();
  stopped.set_task_runner(&pool);
  const World::KeepGoing no = [] { return false; };
  EXPECT_FALSE(stopped.step(no));
  EXPECT_TRUE(stopped.abandoned());
}

}  // namespace
}  // namespace icedem
