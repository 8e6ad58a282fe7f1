// The Box2D peer of the walled scenes (scene_world.h, walled-50 and walled-90): the same
// floes, circle, walls and time step stepped by Box2D 2.4.1, to compare the cost of a
// body-step with another engine's (docs/performance.md, "Against Box2D").
//
//   box2d_peer [--duration S] [SCENE ...]      (no scene: walled-50 walled-90)
//
// Built only when CMake finds Box2D (Debian: apt-get install libbox2d-dev); nothing else
// needs it. Box2D is a rigid-body engine (impulses, no overlap), so the physics is not
// icedem's: the comparison is of cost per body-step on the same bodies, drift and step.
//   - Floes: the scene's outlines, as dynamic bodies of the same areal mass (ice
//     density x thickness x (1 + added mass)). Box2D takes at most 8 vertices a
//     polygon; a floe with more is split along a diagonal into two convex fixtures of
//     the same outline.
//   - Drive: each step every floe gets the same water drag icedem gives it (Eq. 10 and
//     11, read from the icedem World of the scene), F = k |u| u with u the current
//     minus the floe's velocity, and the spin drag M = -k_r |w| w.
//   - Contacts: friction 0.3, restitution 0.1 (icedem's ice-ice values); Box2D's
//     default 8 velocity and 3 position iterations.
#include <box2d/box2d.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/scene_world.h"

namespace icedem::bench {
namespace {

b2Vec2 to_b2(Vec2 v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y)};
}

// A convex outline as Box2D polygons of at most b2_maxPolygonVertices vertices, in the
// body's frame (relative to `origin`): a fan split, each piece convex as the outline is.
void add_polygon_fixtures(b2Body* body, const std::vector<Vec2>& outline, Vec2 origin,
                          float density) {
  const int n = static_cast<int>(outline.size());
  const int most = b2_maxPolygonVertices;
  for (int start = 0; start + 2 < n; start += most - 2) {
    // Vertices 0, start+1, ..., start+most-1 (or the last): a convex sub-polygon.
    std::vector<b2Vec2> piece;
    piece.push_back(to_b2(outline[0] - origin));
    for (int k = start + 1; k < n && static_cast<int>(piece.size()) < most; ++k) {
      piece.push_back(to_b2(outline[static_cast<size_t>(k)] - origin));
    }
    if (piece.size() < 3) break;
    b2PolygonShape shape;
    shape.Set(piece.data(), static_cast<int32>(piece.size()));
    b2FixtureDef fixture;
    fixture.shape = &shape;
    fixture.density = density;
    fixture.friction = 0.3f;
    fixture.restitution = 0.1f;
    body->CreateFixture(&fixture);
    if (static_cast<int>(piece.size()) < most) break;
  }
}

void run_peer(const SceneSpec& spec) {
  // The icedem world of the scene: its floes, its time step and each floe's drag.
  const World reference = make_scene_world(spec);
  const WorldParams params = scene_params(spec);
  const double dt = reference.time_step();
  const Vec2 current = params.water.current_m_s;
  const WaterParams& w = params.water;

  b2World world(b2Vec2(0.0f, 0.0f));
  for (BodyId b = 0; b < reference.first_floe(); ++b) {
    b2BodyDef def;
    def.type = b2_staticBody;
    b2Body* body = world.CreateBody(&def);
    std::vector<Vec2> outline(reference.outline(b).begin(), reference.outline(b).end());
    add_polygon_fixtures(body, outline, {0.0, 0.0}, 0.0f);
  }
  struct Floe {
    b2Body* body;
    double linear_drag;  // k of F = k |u| u, kg/m
    double spin_drag;    // k_r of M = -k_r |w| w, kg m^2
  };
  std::vector<Floe> floes;
  const double speed = norm(current);
  // The drag icedem applies to a floe at rest in the current, over |u| u.
  World still = reference;
  for (BodyId b = reference.first_floe(); b < reference.body_count(); ++b) {
    still.set_state(b, reference.pose(b), Twist{});
  }
  for (BodyId b = reference.first_floe(); b < reference.body_count(); ++b) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    const Vec2 c = reference.pose(b).position;
    def.position = to_b2(c);
    def.linearVelocity = to_b2(current);
    b2Body* body = world.CreateBody(&def);
    std::vector<Vec2> outline(reference.outline(b).begin(), reference.outline(b).end());
    const double areal_mass = reference.mass(b) / reference.area(b);
    add_polygon_fixtures(body, outline, c, static_cast<float>(areal_mass));
    const double k = speed > 0.0 ? norm(still.water_drag_force(b)) / (speed * speed) : 0.0;
    const double h = reference.thickness(b), D = reference.size(b);
    const double kr = 0.5 * w.rotational_drag * w.density_kg_m3 * (h * D) * (D / 2.0) * (D / 2.0) *
                      (D / 4.0);  // Eq. 11
    floes.push_back({body, k, kr});
  }

  const auto steps = static_cast<int64_t>(spec.duration_s / dt);
  const auto start = std::chrono::steady_clock::now();
  for (int64_t n = 0; n < steps; ++n) {
    for (const Floe& f : floes) {
      const b2Vec2 v = f.body->GetLinearVelocity();
      const double ux = current.x - static_cast<double>(v.x);
      const double uy = current.y - static_cast<double>(v.y);
      const double u = std::sqrt(ux * ux + uy * uy);
      f.body->ApplyForceToCenter(b2Vec2(static_cast<float>(f.linear_drag * u * ux),
                                        static_cast<float>(f.linear_drag * u * uy)),
                                 true);
      const auto spin = static_cast<double>(f.body->GetAngularVelocity());
      f.body->ApplyTorque(static_cast<float>(-f.spin_drag * std::abs(spin) * spin), true);
    }
    world.Step(static_cast<float>(dt), 8, 3);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double body_steps = static_cast<double>(floes.size()) * static_cast<double>(steps);
  std::printf(
      "box2d %-12s floes %6zu  steps %7lld  dt %.4f s  wall %8.3f s  body-steps/s %10.0f  "
      "contacts %d\n",
      spec.name, floes.size(), static_cast<long long>(steps), dt, wall_s, body_steps / wall_s,
      world.GetContactCount());
}

}  // namespace
}  // namespace icedem::bench

int main(int argc, char** argv) {
  std::vector<icedem::bench::SceneSpec> specs;
  if (!icedem::bench::scenes_from_args({argv + 1, argv + argc}, {"walled-50", "walled-90"},
                                       &specs)) {
    return 2;
  }
  for (const auto& spec : specs) icedem::bench::run_peer(spec);
  return 0;
}
