// Bodies the core suites put into a World: a structure with a circular waterline (a
// regular 64-gon of that diameter) and its given mass, yaw inertia and motion.
#pragma once

#include "core/polygon.h"
#include "core/world.h"

namespace icedem::test {

inline StructureSpec disc_structure(Vec2 centre, double diameter_m, double mass_kg,
                                    double yaw_inertia_kg_m2, Motion motion) {
  StructureSpec s;
  s.outline = circle_polygon(centre, diameter_m);
  s.mass_kg = mass_kg;
  s.yaw_inertia_kg_m2 = yaw_inertia_kg_m2;
  s.motion = motion;
  return s;
}

}  // namespace icedem::test
