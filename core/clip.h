// Convex-convex intersection: the overlap of two bodies (MODEL.md §2, items 1-2).
//
// This is the hot path of the engine: it runs for every candidate pair at every step.
// It clips one polygon against the half-planes of the other (Sutherland-Hodgman on
// fixed-capacity stack buffers: no allocation), tracking for each edge of the
// working polygon whether it lies on an edge of `a` or of `b`. A vertex where an
// `a` edge meets a `b` edge is a crossing point of the two outlines.
//
// Boost.Geometry is the reference this is tested against (tests/core/clip_test.cc).
//
// Thread safety: pure function.
#pragma once

#include <span>

#include "core/vec2.h"

namespace icedem {

struct Overlap {
  double area = 0.0;   // area of the overlap polygon, m^2 (0 when the polygons do not overlap)
  Vec2 centroid;       // centroid of the overlap polygon (meaningful when area > 0)
  // Outline crossing points found. 2 in the normal case; more for deep or degenerate
  // overlaps; 0 when one polygon contains the other (or they do not overlap).
  int crossings = 0;
  // The two crossing points farthest apart (meaningful when crossings >= 2). The
  // contact chord is p2 - p1; its length is the contact length l_c.
  // Orientation: going counter-clockwise round the overlap, p1 is where the outline
  // passes from an edge of `a` to an edge of `b`, and p2 where it passes from `b` back
  // to `a`. So perp(p2 - p1) (the chord turned +90 degrees) points out of `a` into `b`:
  // `b` is on the left of the chord. Swapping the arguments swaps p1 and p2. If the two
  // farthest crossings are of the same kind (only possible with 4 or more crossings)
  // they are ordered so that perp(p2 - p1) has a non-negative component along the
  // vector from the vertex mean of `a` to that of `b`.
  // Degenerate contacts: when the overlap has no area (touching edges, a shared vertex,
  // no contact) everything is zero. When one polygon contains the other (identical
  // polygons included), area is the smaller polygon's and crossings is 0.
  Vec2 p1;
  Vec2 p2;
};

// Intersects convex counter-clockwise polygons `a` and `b`.
// REQUIRES: both valid (see validate_convex_polygon), each at most kMaxPolygonVertices.
Overlap intersect_convex(std::span<const Vec2> a, std::span<const Vec2> b);

// As intersect_convex, and also writes the overlap polygon (counter-clockwise) into
// `out`, returning its vertex count. REQUIRES: out.size() >= a.size() + b.size().
int intersect_convex_polygon(std::span<const Vec2> a, std::span<const Vec2> b, Overlap* overlap,
                             std::span<Vec2> out);

}  // namespace icedem
