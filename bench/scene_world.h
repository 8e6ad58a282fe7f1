// The benchmark scenes' worlds: the list of named scenes and how each is built. Shared
// by the scene runner (scenes.cc) and the Box2D peer (box2d_peer.cc), which steps the
// same floes in another engine.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "core/grid_field.h"
#include "core/ice_field.h"
#include "core/polygon.h"
#include "core/spatial_order.h"
#include "core/world.h"

namespace icedem::bench {

enum class SceneField : uint8_t {
  kGrid,            // grid_field floes (6-10 vertices) in a walled box, circle inside
  kGeneratedOpen,   // the case study's generated field in open water, upstream of the circle
  kGeneratedWalled  // the generated field in a walled box, circle inside
};

struct SceneSpec {
  const char* name;
  const char* description;
  Vec2 domain;              // the box (walled) or the field's length and width (open), m
  int floes;                // target floe count (grid fields; generated: what the area gives)
  double coverage;          // area fraction
  double duration_s;        // simulated time
  double time_step_factor;  // of Eq. 15 (docs/model.md §7, and its note on stability)
  SceneField field = SceneField::kGrid;
  // Floes numbered along a Z-order curve (core/spatial_order.h) instead of the
  // generator's random order: the numerics.spatial_order of a run.
  bool spatial_order = false;
};

// Generated fields: core/ice_field.h with its defaults, the kulluk preset's (Voronoi
// floes of 50 m mean size, two tessellations, seed 1), so that the floe count scales
// with the area at the density of an `icedem run` of that preset.
inline const SceneSpec kScenes[] = {
    {"drift-field",
     "~600 floes (6-10 vertices, ~50 m) at 50% in a 1560 x 1180 m walled box drifting at "
     "0.5 m/s against a fixed 70 m circle, E = 1 MPa, 3000 s",
     {1560, 1180},
     600,
     0.5,
     3000.0,
     0.05},
    {"drift-field-short", "drift-field for 300 s", {1560, 1180}, 600, 0.5, 300.0, 0.05},
    {"large-field",
     "~10,000 floes (~12 m) at 50% in the same box, 100 s",
     {1560, 1180},
     10000,
     0.5,
     100.0,
     0.05},
    {"field-1k",
     "the kulluk preset's generated field (50 m floes) at 50% in open water: 1,010 floes in "
     "1900 x 1437 m upstream of a fixed 70 m circle, drifting at 0.5 m/s, 120 s",
     {1899.8, 1437.0},
     1010,
     0.5,
     120.0,
     0.05,
     SceneField::kGeneratedOpen},
    {"field-100k",
     "field-1k ten times longer and wider: 101,000 floes in 18998 x 14370 m, 120 s",
     {18998.0, 14370.0},
     101000,
     0.5,
     120.0,
     0.05,
     SceneField::kGeneratedOpen},
    {"field-100k-ordered",
     "field-100k with the floes numbered in spatial order",
     {18998.0, 14370.0},
     101000,
     0.5,
     120.0,
     0.05,
     SceneField::kGeneratedOpen,
     true},
    {"walled-50",
     "the Box2D comparison: the kulluk preset's generated field (50 m floes) at 50% in a "
     "1560 x 1180 m walled box, drifting at 0.5 m/s against a fixed 70 m circle, 1000 s",
     {1560, 1180},
     0,
     0.5,
     1000.0,
     0.05,
     SceneField::kGeneratedWalled},
    {"walled-90",
     "walled-50 at 90%",
     {1560, 1180},
     0,
     0.9,
     1000.0,
     0.05,
     SceneField::kGeneratedWalled},
};

inline const SceneSpec* find_scene(const std::string& name) {
  for (const SceneSpec& s : kScenes) {
    if (name == s.name) return &s;
  }
  return nullptr;
}

// The scenes a command line names: [--duration S] SCENE ..., or `defaults` when it
// names none; --duration S sets every scene's simulated time to S seconds. Prints the
// unknown name and returns false when there is one.
inline bool scenes_from_args(std::vector<std::string> args, std::vector<std::string> defaults,
                             std::vector<SceneSpec>* specs) {
  double duration_s = 0.0;
  if (args.size() >= 2 && args[0] == "--duration") {
    duration_s = std::stod(args[1]);
    args.erase(args.begin(), args.begin() + 2);
  }
  if (args.empty()) args = std::move(defaults);
  for (const std::string& name : args) {
    const SceneSpec* found = find_scene(name);
    if (found == nullptr) {
      std::fprintf(stderr, "unknown scene '%s' (icedem_scenes --list names them)\n", name.c_str());
      return false;
    }
    specs->push_back(*found);
    if (duration_s > 0.0) specs->back().duration_s = duration_s;
  }
  return true;
}

inline WorldParams scene_params(const SceneSpec& spec) {
  WorldParams params;
  params.water.current_m_s = {0.5, 0.0};
  params.water.field_concentration = spec.coverage;
  return params;
}

// The scene's fixed circle: 70 m across, 80% of the way down a walled box, or 10 m
// downstream of an open field (the kulluk preset's gap).
inline std::vector<Vec2> scene_circle(const SceneSpec& spec) {
  const Vec2 hi = spec.domain;
  const bool open = spec.field == SceneField::kGeneratedOpen;
  return circle_polygon(open ? Vec2{0.0, 0.0} : Vec2{0.8 * hi.x, 0.5 * hi.y}, 70.0);
}

// The walls of a walled box [0, domain]: four 20 m slabs outside it, as (lo, hi).
inline std::vector<std::pair<Vec2, Vec2>> scene_walls(const SceneSpec& spec) {
  if (spec.field == SceneField::kGeneratedOpen) return {};
  const Vec2 hi = spec.domain;
  const double wall = 20.0;
  return {{{-wall, -wall}, {hi.x + wall, 0.0}},
          {{-wall, hi.y}, {hi.x + wall, hi.y + wall}},
          {{-wall, 0.0}, {0.0, hi.y}},
          {{hi.x, 0.0}, {hi.x + wall, hi.y}}};
}

// The floe outlines, without those whose box overlaps the circle's (docs/model.md §3.6
// exclusion, by boxes).
inline std::vector<std::vector<Vec2>> scene_floes(const SceneSpec& spec) {
  const Vec2 hi = spec.domain;
  std::vector<std::vector<Vec2>> outlines;
  if (spec.field == SceneField::kGrid) {
    Rng rng(1);
    const GridFieldSpec g{{0, 0}, hi, spec.floes, spec.coverage, 6, 10};
    outlines = grid_field(g, rng);
  } else {
    IceFieldSpec field;
    const bool open = spec.field == SceneField::kGeneratedOpen;
    field.lo = open ? Vec2{-45.0 - hi.x, -0.5 * hi.y} : Vec2{0.0, 0.0};
    field.hi = open ? Vec2{-45.0, 0.5 * hi.y} : hi;
    field.concentration = spec.coverage;
    outlines = generate_ice_field(field).value().floes;
  }
  if (spec.spatial_order) sort_floes_spatially(&outlines);
  const Aabb keep_out = polygon_bounds(scene_circle(spec));
  std::vector<std::vector<Vec2>> kept;
  for (auto& outline : outlines) {
    if (!polygon_bounds(outline).overlaps(keep_out)) kept.push_back(std::move(outline));
  }
  return kept;
}

// The scene's world: circle, walls, floes moving with the current, and the time step.
inline World make_scene_world(const SceneSpec& spec) {
  const WorldParams params = scene_params(spec);
  World world(params);
  StructureSpec s;
  s.outline = scene_circle(spec);
  s.mass_kg = 2.8e7;
  s.yaw_inertia_kg_m2 = 1.64e9;
  s.motion = Motion::kFixed;
  world.add_structure(s).value();
  for (const auto& [lo, hi] : scene_walls(spec)) world.add_wall(lo, hi).value();
  for (auto& outline : scene_floes(spec)) {
    FloeSpec f;
    f.outline = std::move(outline);
    f.twist.velocity = params.water.current_m_s;
    world.add_floe(f).value();
  }
  const double dt = world.stable_time_step(spec.time_step_factor);
  if (!world.set_time_step(dt, 0.1, false).ok()) std::abort();  // factor <= 0.1: never
  return world;
}

}  // namespace icedem::bench
